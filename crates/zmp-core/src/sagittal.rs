//! Points and vectors of the sagittal plane `(x, z)`, and of the sole plane `(x, y)`.
//!
//! The chain moves in the sagittal x–z plane (x forward, z up, rotations about +y); the
//! corner sensors and the centre of pressure lie on the sole's x–y plane. The two planes get
//! two types so that a sagittal `z` can never be read as a sole `y`:
//!
//! - [`Sagittal`] `{ x, z }`: positions (m), velocities (m/s), accelerations (m/s²) and
//!   momenta (kg m/s) of the chain, and points such as `Psi = (0, -phi1)` (paper Fig. 5).
//! - [`SolePoint`]: `(x, y)` on the sole plane, m (nalgebra's `Vector2`).
//!
//! Every operation of [`Sagittal`] is written out component by component (`x` first), so the
//! floating-point results are those of the obvious formula and do not depend on a linear
//! algebra library's evaluation order: the f32 tick is checked bit for bit on the target.

use crate::Real;
use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// A point `(x, y)` on the sole plane (corner sensors, centre of pressure), m, relative to the
/// point below the ankle. Not for the sagittal plane: that is [`Sagittal`].
pub type SolePoint<T> = nalgebra::Vector2<T>;

/// A vector `(x, z)` of the sagittal plane: x forward, z up (REP-103), in the ankle frame
/// unless said otherwise. Units are those of the quantity (m for positions, m/s, m/s²,
/// kg m/s); the type carries the plane, not the unit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Sagittal<T> {
    /// Forward component.
    pub x: T,
    /// Upward component.
    pub z: T,
}

impl<T> Sagittal<T> {
    /// The vector `(x, z)`.
    pub const fn new(x: T, z: T) -> Self {
        Self { x, z }
    }
}

impl<T: Real> Sagittal<T> {
    /// `(0, 0)`.
    #[inline]
    pub fn zeros() -> Self {
        Self::new(T::zero(), T::zero())
    }

    /// `R(theta) self` for `(sin theta, cos theta)`: the vector rotated by the pitch `theta`
    /// about +y, `(cos theta x + sin theta z, cos theta z - sin theta x)`. A positive pitch
    /// turns `+z` toward `+x` (see [`crate::kinematics`]).
    #[inline]
    pub fn rotated(self, sin: T, cos: T) -> Self {
        Self::new(cos * self.x + sin * self.z, cos * self.z - sin * self.x)
    }

    /// The +y component of the cross product `self × other` of the two vectors of the x–z
    /// plane: `z_self x_other - x_self z_other`. For a lever arm `r` and a force (momentum)
    /// `f`, the moment (angular momentum) of `f` about +y, as in eqs. (1a), (2) and (8).
    #[inline]
    pub fn cross(self, other: Self) -> T {
        self.z * other.x - self.x * other.z
    }

    /// `omega × self` for an angular velocity `omega` about +y: `(z omega, -x omega)`
    /// (the velocity of a point at `self` on a link turning at `omega`).
    #[inline]
    pub fn turned_by(self, omega: T) -> Self {
        Self::new(self.z * omega, -self.x * omega)
    }

    /// The squared length `x² + z²`.
    #[inline]
    pub fn norm_squared(self) -> T {
        self.x * self.x + self.z * self.z
    }

    /// `true` if both components are finite.
    #[inline]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.z.is_finite()
    }
}

impl<T: Real> Add for Sagittal<T> {
    type Output = Self;
    #[inline]
    fn add(self, rhs: Self) -> Self {
        Self::new(self.x + rhs.x, self.z + rhs.z)
    }
}

impl<T: Real> Sub for Sagittal<T> {
    type Output = Self;
    #[inline]
    fn sub(self, rhs: Self) -> Self {
        Self::new(self.x - rhs.x, self.z - rhs.z)
    }
}

impl<T: Real> Neg for Sagittal<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.x, -self.z)
    }
}

/// Scaling by a scalar, each component `c * s`.
impl<T: Real> Mul<T> for Sagittal<T> {
    type Output = Self;
    #[inline]
    fn mul(self, s: T) -> Self {
        Self::new(self.x * s, self.z * s)
    }
}

/// Division by a scalar, each component `c / s` (not a multiplication by `1 / s`).
impl<T: Real> Div<T> for Sagittal<T> {
    type Output = Self;
    #[inline]
    fn div(self, s: T) -> Self {
        Self::new(self.x / s, self.z / s)
    }
}

impl<T: Real> AddAssign for Sagittal<T> {
    #[inline]
    fn add_assign(&mut self, rhs: Self) {
        *self = *self + rhs;
    }
}

impl<T: Real> SubAssign for Sagittal<T> {
    #[inline]
    fn sub_assign(&mut self, rhs: Self) {
        *self = *self - rhs;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_is_componentwise() {
        let a = Sagittal::new(1.0_f64, 2.0);
        let b = Sagittal::new(0.5, -3.0);
        assert_eq!(a + b, Sagittal::new(1.5, -1.0));
        assert_eq!(a - b, Sagittal::new(0.5, 5.0));
        assert_eq!(-a, Sagittal::new(-1.0, -2.0));
        assert_eq!(a * 2.0, Sagittal::new(2.0, 4.0));
        assert_eq!(a / 2.0, Sagittal::new(0.5, 1.0));
        let mut c = a;
        c += b;
        c -= a;
        assert_eq!(c, b);
        assert_eq!(Sagittal::<f64>::zeros(), Sagittal::new(0.0, 0.0));
        assert_eq!(a.norm_squared(), 5.0);
    }

    #[test]
    fn rotation_and_cross_follow_the_plus_y_convention() {
        // A quarter turn about +y takes +z to +x and +x to -z.
        let (s, c) = (1.0_f64, 0.0);
        assert_eq!(
            Sagittal::new(0.0, 1.0).rotated(s, c),
            Sagittal::new(1.0, 0.0)
        );
        assert_eq!(
            Sagittal::new(1.0, 0.0).rotated(s, c),
            Sagittal::new(0.0, -1.0)
        );
        // z × x = +y; a point above the axis turning at +omega moves toward +x.
        let (x, z) = (Sagittal::new(1.0_f64, 0.0), Sagittal::new(0.0, 1.0));
        assert_eq!(z.cross(x), 1.0);
        assert_eq!(x.cross(z), -1.0);
        assert_eq!(z.turned_by(2.0), Sagittal::new(2.0, -0.0));
    }
}
