//! The scalar type every function is generic over.

use nalgebra::RealField;

mod sin_cos_f32;
mod sin_cos_f64;

use sin_cos_f32::sin_cos_f32;
use sin_cos_f64::sin_cos_f64;
pub(crate) use sin_cos_f64::sin_cos_lanes;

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

    /// Pure single precision: this module's `sin_cos_f32` (its documentation gives the accuracy).
    #[inline]
    fn sin_cos_rad(self) -> (Self, Self) {
        sin_cos_f32(self)
    }
}

impl Real for f64 {
    #[inline]
    fn lit(x: f64) -> Self {
        x
    }

    /// fdlibm's kernels inline for `|x| <= ~pi/4`, `libm::sincos` beyond (this module's
    /// `sin_cos_f64`, bit for bit `libm::sincos`).
    #[inline]
    fn sin_cos_rad(self) -> (Self, Self) {
        sin_cos_f64(self)
    }
}

/// `true` if every value is finite, by one floating-point test: `v * 0` is `±0` for a finite
/// `v` and NaN for an infinite or NaN one, so the sum of the products is zero exactly when
/// every value is finite. On a Cortex-M4F each value costs one multiply-accumulate, where
/// `is_finite` moves it to the integer unit for a range test of its bits. The sum starts at
/// the first product, not at `0` (which the compiler may not drop: `0 + -0` is `+0`).
#[inline]
pub(crate) fn all_finite<T: Real>(values: impl IntoIterator<Item = T>) -> bool {
    let mut values = values.into_iter();
    values.next().is_none_or(|first| {
        values.fold(first * T::zero(), |acc, v| acc + v * T::zero()) == T::zero()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `all_finite` agrees with `iter().all(is_finite)` on every pair and triple of the
    /// special values (zeros of both signs, subnormals, the extremes, infinities, NaN) and
    /// on the empty list, in f32 and f64.
    #[test]
    fn all_finite_is_is_finite_of_each() {
        fn check<T: Real>(specials: &[T]) {
            assert!(all_finite::<T>([]));
            for &a in specials {
                assert_eq!(all_finite([a]), a.is_finite());
                for &b in specials {
                    for &c in specials {
                        let want = a.is_finite() && b.is_finite() && c.is_finite();
                        assert_eq!(all_finite([a, b, c]), want, "{a:?} {b:?} {c:?}");
                    }
                }
            }
        }
        let f = [
            0.0,
            -0.0,
            1.0,
            -2.5,
            f32::MIN_POSITIVE / 4.0,
            f32::MAX,
            f32::MIN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ];
        check(&f);
        check(&f.map(f64::from));
        check(&[f64::MAX, f64::MIN, 5e-324, -5e-324]);
    }
}
