//! Status flags of one controller tick.

/// Bit flags telling what happened in a controller tick. `Status::OK` is the empty set.
///
/// The flags combine: a tick can be both `CLAMPED` and `SATURATED`. Any flag of
/// [`Status::INVALID`] (the `INVALID_*` flags but `INVALID_TORQUE`, and `OVERFLOW`) or
/// `UNLOADED` means the law was not applied and the ankle torque is the safe zero.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Status(u32);

impl Status {
    /// Nothing to report: the law was applied as computed.
    pub const OK: Self = Self(0);
    /// The wanted ZMP lay outside the sole minus its margin and was moved onto that edge.
    pub const CLAMPED: Self = Self(1);
    /// The ankle torque exceeded its limit and was saturated.
    pub const SATURATED: Self = Self(1 << 1);
    /// The total normal force was below the minimum: the foot is not (reliably) on the ground.
    pub const UNLOADED: Self = Self(1 << 2);
    /// A joint angle or rate was not finite.
    pub const INVALID_JOINT: Self = Self(1 << 3);
    /// A corner force reading was not finite.
    pub const INVALID_FORCE: Self = Self(1 << 4);
    /// The momentum reference `K_ref` was not finite.
    pub const INVALID_REFERENCE: Self = Self(1 << 5);

    /// Finite but extreme inputs overflowed (a sum of cell forces, a moment, `K_Psi` from
    /// rates near the largest float, an angle sum, the `F_T` difference, the law's division
    /// by `F_N`): each output that would not be finite is zero, and the ankle torque is the
    /// safe zero.
    pub const OVERFLOW: Self = Self(1 << 6);
    /// A joint torque of the input (the last hold's, read by the estimator) was not finite:
    /// the estimator predicted without the model that tick. The law is still applied, so
    /// this flag is not part of [`Status::INVALID`].
    pub const INVALID_TORQUE: Self = Self(1 << 7);

    /// Fault detection ([`crate::faults`]): a loaded cell held a bit-identical reading for
    /// `stale_time` while another cell's changed (stuck).
    pub const CELL_STUCK: Self = Self(1 << 8);
    /// Fault detection: the two cells of a pair disagreed beyond the tolerance (a dead,
    /// biased, spiking or noisy cell); the model named the faulty one.
    pub const CELL_IMPLAUSIBLE: Self = Self(1 << 9);
    /// Fault detection: a joint angle jumped beyond `max_angle_step` in one tick; the jump
    /// was absorbed as an offset.
    pub const ENCODER_JUMP: Self = Self(1 << 10);
    /// Fault detection: a joint angle held while its rate said it moved; it is dead-reckoned.
    pub const ENCODER_STALE: Self = Self(1 << 11);
    /// Fault detection: every reading was bit for bit the last tick's (a dropped tick): the
    /// last output is repeated and nothing is updated.
    pub const INPUT_REPEATED: Self = Self(1 << 12);
    /// Fallback: a cell is excluded and its partner stands in for it (`F_N` and the CoP from
    /// the other three). The law is applied.
    pub const CELLS_DEGRADED: Self = Self(1 << 13);
    /// Fallback: both cells of a pair are excluded: `F_N` is the weight and the CoP comes
    /// from eq. (6) with the commanded torque. The law is applied.
    pub const SAFE_MODE: Self = Self(1 << 14);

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

    /// Every flag with its name, in bit order.
    pub const NAMED: [(Status, &'static str); 25] = [
        (Status::CLAMPED, "clamped"),
        (Status::SATURATED, "saturated"),
        (Status::UNLOADED, "unloaded"),
        (Status::INVALID_JOINT, "invalid_joint"),
        (Status::INVALID_FORCE, "invalid_force"),
        (Status::INVALID_REFERENCE, "invalid_reference"),
        (Status::OVERFLOW, "overflow"),
        (Status::INVALID_TORQUE, "invalid_torque"),
        (Status::CELL_STUCK, "cell_stuck"),
        (Status::CELL_IMPLAUSIBLE, "cell_implausible"),
        (Status::ENCODER_JUMP, "encoder_jump"),
        (Status::ENCODER_STALE, "encoder_stale"),
        (Status::INPUT_REPEATED, "input_repeated"),
        (Status::CELLS_DEGRADED, "cells_degraded"),
        (Status::SAFE_MODE, "safe_mode"),
        (Status::cell(0), "cell0_excluded"),
        (Status::cell(1), "cell1_excluded"),
        (Status::cell(2), "cell2_excluded"),
        (Status::cell(3), "cell3_excluded"),
        (Status::encoder(0), "encoder0_distrusted"),
        (Status::encoder(1), "encoder1_distrusted"),
        (Status::encoder(2), "encoder2_distrusted"),
        (Status::encoder(3), "encoder3_distrusted"),
        (Status::encoder(4), "encoder4_distrusted"),
        (Status::encoder(5), "encoder5_distrusted"),
    ];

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
