//! Status flags of one controller tick.

/// Bit flags telling what happened in a controller tick. `Status::OK` is the empty set.
///
/// The flags combine: a tick can be both `CLAMPED` and `SATURATED`. Any flag of
/// [`Status::INVALID`] (the `INVALID_*` flags but `INVALID_TORQUE`, and `OVERFLOW`) or
/// `UNLOADED` means the law was not applied and the ankle torque is the safe zero.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Status(u32);

/// One declaration of every status flag: its bit, its name (lower case; the C constant is
/// `ZMP_STATUS_` and the Python member the name in upper case) and its documentation, from
/// which the constants, [`Status::FLAGS`] and [`Status::NAMED`] follow here, and the C API's
/// constants, the Python `zmp.Status` members and their documentation are generated
/// (`tests/tick_io.rs` of the workspace checks them).
macro_rules! status_flags {
    (
        flags { $( $(#[doc = $doc:literal])+ $name:ident = $bit:expr, $label:literal; )* }
        sensors { $( $(#[doc = $sdoc:literal])+ $sflag:expr, $slabel:literal; )* }
    ) => {
        impl Status {
            $( $(#[doc = $doc])+ pub const $name: Self = Self(1 << $bit); )*

            /// Every flag with its name and documentation, in bit order.
            pub const FLAGS: [FlagSpec; status_flags!(@count $($label)* $($slabel)*)] = [
                $( FlagSpec { flag: Status::$name, name: $label, doc: concat!($($doc, "\n"),+) }, )*
                $( FlagSpec { flag: $sflag, name: $slabel, doc: concat!($($sdoc, "\n"),+) }, )*
            ];

            /// Every flag with its name, in bit order ([`Status::FLAGS`] without the
            /// documentation).
            pub const NAMED: [(Status, &'static str); Self::FLAGS.len()] =
                [$( (Status::$name, $label), )* $( ($sflag, $slabel), )*];
        }
    };
    (@count $($label:literal)*) => { [$($label),*].len() };
}

/// A status flag as [`Status::FLAGS`] declares it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FlagSpec {
    /// The flag.
    pub flag: Status,
    /// Its name, lower case (`"clamped"`).
    pub name: &'static str,
    /// Its documentation, one line of the declaration per line (each with a leading space).
    pub doc: &'static str,
}

status_flags! {
    flags {
        /// The wanted ZMP lay outside the sole minus its margin and was moved onto that edge.
        CLAMPED = 0, "clamped";
        /// The ankle torque exceeded its limit and was saturated.
        SATURATED = 1, "saturated";
        /// The total normal force was below the minimum: the foot is not (reliably) on the ground.
        UNLOADED = 2, "unloaded";
        /// A joint angle or rate was not finite.
        INVALID_JOINT = 3, "invalid_joint";
        /// A corner force reading was not finite.
        INVALID_FORCE = 4, "invalid_force";
        /// The momentum reference `K_ref` was not finite.
        INVALID_REFERENCE = 5, "invalid_reference";
        /// Finite but extreme inputs overflowed (a sum of cell forces, a moment, `K_Psi` from
        /// rates near the largest float, an angle sum, the `F_T` difference, the law's division
        /// by `F_N`): each output that would not be finite is zero, and the ankle torque is the
        /// safe zero.
        OVERFLOW = 6, "overflow";
        /// A joint torque of the input (the last hold's, read by the estimator) was not finite:
        /// the estimator predicted without the model that tick. The law is still applied, so
        /// this flag is not part of [`Status::INVALID`].
        INVALID_TORQUE = 7, "invalid_torque";
        /// Fault detection ([`faults`](crate::faults)): a loaded cell held a bit-identical reading for
        /// `stale_time` while another cell's changed (stuck).
        CELL_STUCK = 8, "cell_stuck";
        /// Fault detection: the two cells of a pair disagreed beyond the tolerance (a dead,
        /// biased, spiking or noisy cell); the model named the faulty one.
        CELL_IMPLAUSIBLE = 9, "cell_implausible";
        /// Fault detection: a joint angle jumped beyond `max_angle_step` in one tick; the jump
        /// was absorbed as an offset.
        ENCODER_JUMP = 10, "encoder_jump";
        /// Fault detection: a joint angle held while its rate said it moved; it is dead-reckoned.
        ENCODER_STALE = 11, "encoder_stale";
        /// Fault detection: every reading was bit for bit the last tick's (a dropped tick): the
        /// last output is repeated and nothing is updated.
        INPUT_REPEATED = 12, "input_repeated";
        /// Fallback: a cell is excluded and its partner stands in for it (`F_N` and the CoP from
        /// the other three). The law is applied.
        CELLS_DEGRADED = 13, "cells_degraded";
        /// Fallback: both cells of a pair are excluded: `F_N` is the weight and the CoP comes
        /// from eq. (6) with the commanded torque. The law is applied.
        SAFE_MODE = 14, "safe_mode";
    }
    sensors {
        /// Fault detection: corner cell 0 is not believed this tick.
        Status::cell(0), "cell0_excluded";
        /// Fault detection: corner cell 1 is not believed this tick.
        Status::cell(1), "cell1_excluded";
        /// Fault detection: corner cell 2 is not believed this tick.
        Status::cell(2), "cell2_excluded";
        /// Fault detection: corner cell 3 is not believed this tick.
        Status::cell(3), "cell3_excluded";
        /// Fault detection: the encoder of joint 0 (the ankle) is not trusted this tick.
        Status::encoder(0), "encoder0_distrusted";
        /// Fault detection: the encoder of joint 1 is not trusted this tick.
        Status::encoder(1), "encoder1_distrusted";
        /// Fault detection: the encoder of joint 2 is not trusted this tick.
        Status::encoder(2), "encoder2_distrusted";
        /// Fault detection: the encoder of joint 3 is not trusted this tick.
        Status::encoder(3), "encoder3_distrusted";
        /// Fault detection: the encoder of joint 4 is not trusted this tick.
        Status::encoder(4), "encoder4_distrusted";
        /// Fault detection: the encoder of joint 5 is not trusted this tick.
        Status::encoder(5), "encoder5_distrusted";
    }
}

impl Status {
    /// Nothing to report: the law was applied as computed.
    pub const OK: Self = Self(0);

    /// Bit of the first per-cell flag ([`Status::cell`]).
    const CELL_BIT: u32 = 16;
    /// Bit of the first per-encoder flag ([`Status::encoder`]).
    const ENCODER_BIT: u32 = 20;

    /// Fault detection: corner cell `k` (0..4) is not believed this tick. Other `k` give
    /// [`Status::OK`].
    pub const fn cell(k: usize) -> Self {
        if k < 4 {
            Self(1 << (Self::CELL_BIT + k as u32))
        } else {
            Self::OK
        }
    }

    /// [`Status::cell`] of every cell `k` whose bit `k` is set in `mask`.
    pub const fn cells(mask: u8) -> Self {
        Self(((mask & 0xf) as u32) << Self::CELL_BIT)
    }

    /// Fault detection: the encoder of joint `j` (0..6, the ankle 0) is not trusted this
    /// tick (its angle corrected or dead-reckoned, its rate the detector's). Other `j` give
    /// [`Status::OK`].
    pub const fn encoder(j: usize) -> Self {
        if j < crate::any::MAX_LINKS {
            Self(1 << (Self::ENCODER_BIT + j as u32))
        } else {
            Self::OK
        }
    }

    /// Every flag of fault detection and its fallbacks, the per-sensor bits included.
    pub const FAULTS: Self = Self(
        Self::CELL_STUCK.0
            | Self::CELL_IMPLAUSIBLE.0
            | Self::ENCODER_JUMP.0
            | Self::ENCODER_STALE.0
            | Self::INPUT_REPEATED.0
            | Self::CELLS_DEGRADED.0
            | Self::SAFE_MODE.0
            | (0xf << Self::CELL_BIT)
            | (0x3f << Self::ENCODER_BIT),
    );

    /// All `INVALID_*` flags of the inputs the law needs and `OVERFLOW`. (cargo-mutants'
    /// `|` → `^` here, and in `law_applied`, is an equivalent mutant: the flags are distinct
    /// single bits, so their exclusive or is their or.)
    pub const INVALID: Self = Self(
        Self::INVALID_JOINT.0
            | Self::INVALID_FORCE.0
            | Self::INVALID_REFERENCE.0
            | Self::OVERFLOW.0,
    );

    /// The raw bits.
    pub const fn bits(self) -> u32 {
        self.0
    }

    /// Flags from raw bits (bits without a flag are kept and named by nothing).
    pub const fn from_bits(bits: u32) -> Self {
        Self(bits)
    }

    /// `true` if every flag of `other` is set in `self`.
    pub const fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// `true` if any flag of `other` is set in `self`.
    pub const fn intersects(self, other: Self) -> bool {
        self.0 & other.0 != 0
    }

    /// `true` if no flag is set.
    pub const fn is_ok(self) -> bool {
        self.0 == 0
    }

    /// `true` if the law was applied (no invalid input and the foot loaded).
    pub const fn law_applied(self) -> bool {
        !self.intersects(Self(Self::INVALID.0 | Self::UNLOADED.0))
    }

    /// Sets the flags of `other`.
    pub fn insert(&mut self, other: Self) {
        self.0 |= other.0;
    }

    /// Clears the flags of `other`.
    pub fn remove(&mut self, other: Self) {
        self.0 &= !other.0;
    }

    /// The names of the set flags, in bit order.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        Self::NAMED
            .into_iter()
            .filter(move |(flag, _)| self.contains(*flag))
            .map(|(_, name)| name)
    }
}

impl core::ops::BitOr for Status {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        Self(self.0 | rhs.0)
    }
}

impl core::fmt::Debug for Status {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.is_ok() {
            return f.write_str("Status(OK)");
        }
        f.write_str("Status(")?;
        for (i, name) in self.names().enumerate() {
            if i > 0 {
                f.write_str(" | ")?;
            }
            f.write_str(name)?;
        }
        f.write_str(")")
    }
}

/// With the `serde` feature, a status is its bits ([`Status::bits`]), a `u32`.
#[cfg(feature = "serde")]
impl serde::Serialize for Status {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_u32(self.0)
    }
}

/// Reads the bits of [`Status::bits`] (a number outside the `u32` range is an error).
#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for Status {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        <u32 as serde::Deserialize>::deserialize(deserializer).map(Self::from_bits)
    }
}
