//! Centre of pressure from the four corner force sensors of the sole (paper Section 3).
//!
//! With calibrated normal forces `f_k >= 0` at the corners `(x_k, y_k)`:
//!
//! ```text
//! F_N = sum_k f_k        p_x = sum_k f_k x_k / F_N        p_y = sum_k f_k y_k / F_N
//! ```
//!
//! With the foot flat this centre of pressure *is* the ZMP (paper Section 2).

use crate::{Foot, Real, scalar::all_finite};

/// Per-cell linear calibration of the corner sensors: `f_k = gain_k (raw_k - offset_k)`,
/// with `raw` in the sensor's units (N after the factory scale) and `f` in N.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Calibration<T> {
    /// Gain of each cell, N per raw unit.
    pub gain: [T; 4],
    /// Offset of each cell (the raw reading at zero load), raw units.
    pub offset: [T; 4],
}

impl<T: Real> Calibration<T> {
    /// Unit gain, zero offset.
    pub fn identity() -> Self {
        Self {
            gain: [T::one(); 4],
            offset: [T::zero(); 4],
        }
    }

    /// The calibrated corner forces, N. A cell can only push, so a calibrated value below
    /// zero (noise around an unloaded cell) is taken as zero. Non-finite values pass through
    /// so the caller can flag them.
    pub fn apply(&self, raw: &[T; 4]) -> [T; 4] {
        // `all_finite([f])` is `f.is_finite()`; `is_finite() && < 0` compiles to integer
        // range tests of the bits (~8 instructions a cell more on a Cortex-M4F).
        self.products(raw).map(|f| {
            if f < T::zero() && all_finite([f]) {
                T::zero()
            } else {
                f
            }
        })
    }

    /// [`Self::apply`] for the controller's tick: the calibrated forces (N, each `>= 0`) if
    /// every one is finite, `None` otherwise. One finiteness test for the four cells instead
    /// of one per negative cell; the values are [`Self::apply`]'s bit for bit.
    #[inline]
    pub(crate) fn apply_finite(&self, raw: &[T; 4]) -> Option<[T; 4]> {
        let f = self.products(raw);
        all_finite(f).then(|| f.map(|f| if f < T::zero() { T::zero() } else { f }))
    }

    /// `gain_k (raw_k - offset_k)` of each cell, N, not clamped.
    #[inline]
    fn products(&self, raw: &[T; 4]) -> [T; 4] {
        let mut out = [T::zero(); 4];
        let cells = self.gain.iter().zip(self.offset.iter()).zip(raw.iter());
        for (o, ((gain, offset), raw)) in out.iter_mut().zip(cells) {
            *o = *gain * (*raw - *offset);
        }
        out
    }

    /// `true` if every gain and offset is finite.
    pub fn is_finite(&self) -> bool {
        self.gain
            .iter()
            .chain(self.offset.iter())
            .all(|v| v.is_finite())
    }
}

/// A centre of pressure on a loaded foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CenterOfPressure<T> {
    /// x of the centre of pressure relative to the ankle, m (the ZMP `p`).
    pub x: T,
    /// y of the centre of pressure relative to the ankle, m.
    pub y: T,
    /// Total normal force `F_N`, N.
    pub normal_force: T,
}

/// What the four sensors say about the ground contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CopReading<T> {
    /// The foot is loaded: a centre of pressure exists.
    Loaded(CenterOfPressure<T>),
    /// The total normal force `normal_force` (N, finite, possibly 0) is below the minimum: the
    /// foot is off the ground or barely touching it, and no centre of pressure is computed.
    Unloaded {
        /// The total normal force that was measured, N.
        normal_force: T,
    },
    /// A reading was NaN or infinite, or finite readings overflowed on the way (a calibrated
    /// force, the sum `F_N` or a moment `sum f_k x_k` beyond the largest finite value).
    Invalid,
}

impl<T: Real> CopReading<T> {
    /// The centre of pressure, if the foot is loaded.
    pub fn loaded(self) -> Option<CenterOfPressure<T>> {
        match self {
            Self::Loaded(cop) => Some(cop),
            _ => None,
        }
    }
}

/// Centre of pressure and total normal force from four calibrated corner forces `forces`
/// (N, in the order of `foot.corners`). Below `min_normal_force` (N, clamped to at least the
/// smallest positive normal number) the result is [`CopReading::Unloaded`]: never a NaN,
/// never a division by ~0. Negative cell forces count as zero. A non-finite force, and finite
/// forces whose sum or moments overflow (e.g. four cells at `f64::MAX`), give
/// [`CopReading::Invalid`]: every field of a reading is finite.
#[inline]
pub fn center_of_pressure<T: Real>(
    foot: &Foot<T>,
    forces: &[T; 4],
    min_normal_force: T,
) -> CopReading<T> {
    // Checked before the clamp, which would turn -inf into 0.
    if !all_finite(*forces) {
        return CopReading::Invalid;
    }
    let clamped = forces.map(|f| if f < T::zero() { T::zero() } else { f });
    calibrated_center_of_pressure(foot, &clamped, unloaded_below(min_normal_force))
}

/// The normal force (N) below which [`center_of_pressure`] finds the foot unloaded:
/// `min_normal_force`, but at least the smallest normal number; a NaN minimum gives it too,
/// so the threshold is never NaN. (A comparison, not `max`: that is a libm call on a
/// Cortex-M4F.)
#[inline]
pub(crate) fn unloaded_below<T: Real>(min_normal_force: T) -> T {
    let floor = T::lit(f64::from(f32::MIN_POSITIVE));
    if min_normal_force > floor {
        min_normal_force
    } else {
        floor
    }
}

/// [`center_of_pressure`] of forces already checked finite and clamped at zero, as
/// [`Calibration::apply_finite`] gives them, with the threshold `threshold` (N) of
/// [`unloaded_below`]: the controller's tick, which skips the second test and clamp and
/// computes the threshold once per configuration. (`Invalid` still comes out when the sum or
/// the moments overflow.)
#[inline]
pub(crate) fn calibrated_center_of_pressure<T: Real>(
    foot: &Foot<T>,
    forces: &[T; 4],
    threshold: T,
) -> CopReading<T> {
    let (mut total, mut mx, mut my) = (T::zero(), T::zero(), T::zero());
    for (&f, c) in forces.iter().zip(foot.corners.iter()) {
        total += f;
        mx += f * c.x;
        my += f * c.y;
    }
    if !total.is_finite() {
        return CopReading::Invalid;
    }
    if total < threshold {
        return CopReading::Unloaded {
            normal_force: total,
        };
    }
    let (x, y) = (mx / total, my / total);
    if !all_finite([x, y]) {
        return CopReading::Invalid;
    }
    CopReading::Loaded(CenterOfPressure {
        x,
        y,
        normal_force: total,
    })
}

/// The inverse of [`center_of_pressure`] for a rectangle of sensors: the four corner forces
/// (N) that a normal force `normal` (N) acting at `(x, y)` (m) puts on corners at the corners
/// of an axis-aligned rectangle, by bilinear interpolation. A stand-in for real sensors in
/// closed-loop checks and for generating test data; forces are negative where `(x, y)` lies
/// outside the rectangle of the sensors (the foot would tip there).
pub fn corner_forces_for<T: Real>(foot: &Foot<T>, normal: T, x: T, y: T) -> [T; 4] {
    let [first, ..] = foot.corners;
    let (mut x0, mut x1, mut y0, mut y1) = (first.x, first.x, first.y, first.y);
    for c in &foot.corners {
        x0 = x0.min(c.x);
        x1 = x1.max(c.x);
        y0 = y0.min(c.y);
        y1 = y1.max(c.y);
    }
    let u = (x - x0) / (x1 - x0);
    let v = (y - y0) / (y1 - y0);
    let half = T::lit(0.5);
    foot.corners.map(|c| {
        let wx = if c.x - x0 > (x1 - x0) * half {
            u
        } else {
            T::one() - u
        };
        let wy = if c.y - y0 > (y1 - y0) * half {
            v
        } else {
            T::one() - v
        };
        normal * wx * wy
    })
}
