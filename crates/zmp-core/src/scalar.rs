//! The scalar type every function is generic over.

use nalgebra::RealField;

/// A real scalar: `f32` or `f64`.
///
/// A thin layer over [`nalgebra::RealField`] that adds conversion of literal constants and
/// the one trigonometric call the kinematics needs, so a target can give that call its own
/// implementation.
pub trait Real: RealField + Copy {
    /// Converts an `f64` constant to this type (rounding for `f32`).
    fn lit(x: f64) -> Self;

    /// `(sin x, cos x)` of an angle in rad.
    #[inline]
    fn sin_cos_rad(self) -> (Self, Self) {
        self.sin_cos()
    }
}

impl Real for f32 {
    #[inline]
    fn lit(x: f64) -> Self {
        x as f32
    }
}

impl Real for f64 {
    #[inline]
    fn lit(x: f64) -> Self {
        x
    }
}
