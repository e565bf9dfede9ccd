//! The square-root-free Cholesky factor `M = L D L'` of a small symmetric positive definite
//! matrix (the chain's mass matrix), and solves with it, for the estimator's model
//! accelerations `M^-1 (tau - b)`.
//!
//! `L L'` needs one square root per row, a ~50-instruction library call on a Cortex-M4F
//! (libm's `sqrtf` is not the FPU's); `L D L'` needs none, and storing `1 / D_i` makes each
//! solve multiplications only.

use crate::Real;
use nalgebra::{SMatrix, SVector};

/// `L` (unit lower triangular) below the diagonal and `1 / D_i` on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Ldl<T, const N: usize>(SMatrix<T, N, N>);

impl<T: Real, const N: usize> Ldl<T, N> {
    /// The factor of `m` (its lower triangle is read) by the recursion of Golub & Van Loan,
    /// *Matrix Computations*, 4th ed., Alg. 4.1.2: for each row `i`,
    ///
    /// ```text
    /// t_j  = M_ij - sum_{k<j} t_k L_jk          (j < i; t_j = L_ij D_j)
    /// L_ij = t_j / D_j
    /// D_i  = M_ii - sum_{k<i} t_k L_ik
    /// ```
    ///
    /// `None` if a pivot `D_i` is not positive and finite (`m` not positive definite, or
    /// overflowed) or its reciprocal overflows (a subnormal pivot).
    #[allow(clippy::indexing_slicing)] // indices below N by the loop bounds
    pub(crate) fn new(m: &SMatrix<T, N, N>) -> Option<Self> {
        let mut f = SMatrix::<T, N, N>::zeros();
        let mut t = [T::zero(); N];
        for i in 0..N {
            let mut pivot = m[(i, i)];
            for j in 0..i {
                let mut tj = m[(i, j)];
                for k in 0..j {
                    tj -= t[k] * f[(j, k)];
                }
                t[j] = tj;
                let lij = tj * f[(j, j)];
                f[(i, j)] = lij;
                pivot -= tj * lij;
            }
            // Positive (NaN is not), finite, with a finite reciprocal: `r D_i` is NaN for an
            // infinite pivot (`r = 0`) and infinite for a subnormal one (`r = inf`). On the
            // M4F this is ~10 instructions a pivot fewer than `is_finite() && > 0`, which
            // compiles to integer range tests of the bits.
            let r = T::one() / pivot;
            if !(pivot > T::zero() && (r * pivot).is_finite()) {
                return None;
            }
            f[(i, i)] = r;
        }
        Some(Self(f))
    }

    /// `M^-1 rhs`: `L y = rhs` forward, then `L' x = D^-1 y` back, in place. Not checked for
    /// finiteness (a pivot near the smallest normal gives an infinite `1 / D_i`).
    #[allow(clippy::indexing_slicing)] // indices below N by the loop bounds
    pub(crate) fn solve(&self, rhs: SVector<T, N>) -> SVector<T, N> {
        let f = &self.0;
        let mut x = rhs;
        for i in 0..N {
            for k in 0..i {
                let d = f[(i, k)] * x[k];
                x[i] -= d;
            }
        }
        for i in (0..N).rev() {
            x[i] *= f[(i, i)];
            for k in (i + 1)..N {
                let d = f[(k, i)] * x[k];
                x[i] -= d;
            }
        }
        x
    }
}

#[cfg(test)]
#[allow(clippy::expect_used, clippy::indexing_slicing)] // a test fails loudly
mod tests {
    use super::*;

    /// A deterministic symmetric positive definite `A A' + I / 10` with entries of `A` in
    /// `[-1, 1)` from a linear congruential sequence seeded by `seed`.
    fn spd<const N: usize>(seed: u64) -> SMatrix<f64, N, N> {
        let mut s = seed;
        let a = SMatrix::<f64, N, N>::from_fn(|_, _| {
            s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        });
        a * a.transpose() + SMatrix::identity() * 0.1
    }

    /// `M x = rhs` for the solve of the factor (the residual, an independent check), and
    /// the same `x` as nalgebra's `L L'` Cholesky solve, for every size up to six links.
    fn solves_like_cholesky<const N: usize>() {
        for seed in 1..50 {
            let m = spd::<N>(seed);
            let rhs = SVector::<f64, N>::from_fn(|i, _| (i as f64 + 1.0) * 0.7 - 1.3);
            let x = Ldl::new(&m).expect("positive definite").solve(rhs);
            let residual = (m * x - rhs).norm();
            assert!(
                residual <= 1e-11 * rhs.norm(),
                "N = {N}: residual {residual:e}"
            );
            let want = m.cholesky().expect("positive definite").solve(&rhs);
            assert!(
                (x - want).norm() <= 1e-10 * want.norm(),
                "N = {N}: {x} vs {want}"
            );
        }
    }

    #[test]
    fn solve_matches_the_cholesky_solve_for_every_size() {
        solves_like_cholesky::<1>();
        solves_like_cholesky::<2>();
        solves_like_cholesky::<3>();
        solves_like_cholesky::<4>();
        solves_like_cholesky::<5>();
        solves_like_cholesky::<6>();
    }

    /// A matrix that is not positive definite (an indefinite one, a singular one, a negative
    /// diagonal), not finite, or with a pivot whose reciprocal overflows has no factor.
    #[test]
    fn refuses_matrices_that_are_not_positive_definite() {
        let indefinite = SMatrix::<f64, 2, 2>::new(1.0, 2.0, 2.0, 1.0);
        let singular = SMatrix::<f64, 2, 2>::new(1.0, 1.0, 1.0, 1.0);
        let negative = SMatrix::<f64, 2, 2>::new(-1.0, 0.0, 0.0, 1.0);
        let nan = SMatrix::<f64, 2, 2>::new(1.0, 0.0, 0.0, f64::NAN);
        let inf = SMatrix::<f64, 2, 2>::new(f64::INFINITY, 0.0, 0.0, 1.0);
        let subnormal = SMatrix::<f64, 2, 2>::new(1.0, 0.0, 0.0, 1e-310);
        for m in [indefinite, singular, negative, nan, inf, subnormal] {
            assert!(Ldl::new(&m).is_none(), "{m}");
        }
        let m = spd::<3>(7);
        assert!(Ldl::new(&(-m)).is_none());
    }
}
