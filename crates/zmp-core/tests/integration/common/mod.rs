//! Shared helpers of the zmp-core tests: models, smooth trajectories, tolerances, and the
//! macro that runs one generic test body for f32 and f64 (as nalgebra does).
#![allow(dead_code)]

use zmp_core::{Chain, JointState, Real, reference::DESKTOP_LEG};

/// Runs `body::<f32>()` and `body::<f64>()` as two tests named `<name>::f32` / `<name>::f64`.
#[macro_export]
macro_rules! for_f32_f64 {
    ($($name:ident),* $(,)?) => {
        $(
            mod $name {
                #[test]
                fn f32() {
                    super::$name::<f32>();
                }
                #[test]
                fn f64() {
                    super::$name::<f64>();
                }
            }
        )*
    };
}

/// The desktop leg in the precision under test.
pub fn leg<T: Real>() -> Chain<T, 2> {
    DESKTOP_LEG.cast::<T>()
}

/// Relative tolerance for results of a few hundred flops: 1e-12 in f64, 2e-5 in f32.
pub fn tol<T: Real>() -> f64 {
    if is_f32::<T>() { 2e-5 } else { 1e-12 }
}

/// `true` for f32.
pub fn is_f32<T: Real>() -> bool {
    T::default_epsilon() > T::lit(1e-10)
}

/// Back to f64 for comparisons.
pub fn f<T: Real>(x: T) -> f64 {
    nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN)
}

/// Asserts `|a - b| <= rel * max(|b|, scale)`.
#[track_caller]
pub fn assert_close(a: f64, b: f64, rel: f64, scale: f64, what: &str) {
    let bound = rel * b.abs().max(scale);
    assert!(
        (a - b).abs() <= bound,
        "{what}: {a:e} vs {b:e} (diff {:e} > bound {bound:e})",
        (a - b).abs()
    );
}

/// A smooth joint trajectory: a sum of two sinusoids per joint, with exact derivatives.
#[derive(Clone, Copy, Debug)]
pub struct Trajectory<const N: usize> {
    /// `(amplitude rad, angular frequency rad/s, phase rad)` per joint and term.
    pub terms: [[(f64, f64, f64); 2]; N],
    /// Offset angle per joint, rad.
    pub offset: [f64; N],
}

impl<const N: usize> Trajectory<N> {
    /// A deterministic trajectory from a seed (a splitmix64 sequence).
    pub fn from_seed(seed: u64) -> Self {
        let mut s = seed;
        let mut next = || {
            s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut terms = [[(0.0, 0.0, 0.0); 2]; N];
        let mut offset = [0.0; N];
        for (t, o) in terms.iter_mut().zip(offset.iter_mut()) {
            *o = 0.6 * (next() - 0.5);
            for term in t.iter_mut() {
                *term = (
                    0.3 * next(),
                    1.0 + 6.0 * next(),
                    std::f64::consts::TAU * next(),
                );
            }
        }
        Self { terms, offset }
    }

    /// The joint state at time `t` (s).
    pub fn at<T: Real>(&self, t: f64) -> JointState<T, N> {
        let mut q = [T::zero(); N];
        let mut qd = [T::zero(); N];
        let mut qdd = [T::zero(); N];
        for (((terms, o), (q, qd)), qdd) in self
            .terms
            .iter()
            .zip(self.offset.iter())
            .zip(q.iter_mut().zip(qd.iter_mut()))
            .zip(qdd.iter_mut())
        {
            let (mut a, mut b, mut c) = (*o, 0.0, 0.0);
            for &(amp, w, phase) in terms {
                let (s, co) = (w * t + phase).sin_cos();
                a += amp * s;
                b += amp * w * co;
                c -= amp * w * w * s;
            }
            (*q, *qd, *qdd) = (T::lit(a), T::lit(b), T::lit(c));
        }
        JointState { q, qd, qdd }
    }
}
