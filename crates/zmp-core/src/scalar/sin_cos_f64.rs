//! `(sin x, cos x)` in double precision, inlined for the joint pitches the kinematics meets.

/// The inline path is taken below this `|x|`, just above `pi/4`: fdlibm's test
/// `high word of |x| <= 0x3fe9_21fb`.
const KERNEL_LIMIT: f64 = f64::from_bits(0x3fe9_21fc_0000_0000);

/// Below this `|x|` (~`2^-27 sqrt 2`, fdlibm's `0x3e46_a09e` on the high word) `sin x` rounds
/// to `x` and `cos x` to 1.
const TINY: f64 = f64::from_bits(0x3e46_a09e_0000_0000);

/// `(sin x, cos x)` of an angle in rad, equal bit for bit to `libm::sincos` (FreeBSD's msun,
/// error < 1 ulp) for every `x`, and fast where the chain's pitches are.
///
/// For `|x| <= ~pi/4` no reduction is needed, and the two fdlibm kernels are evaluated
/// inline (`__kernel_sin(x, 0, 0)`, `__kernel_cos(x, 0)`, the same coefficients and the same
/// order of operations as `libm`):
///
/// ```text
/// sin x = x + x³ (S1 + z r_s(z)),   z = x², r_s = S2 + z S3 + z² S4 + z³ (S5 + z S6)
/// cos x = (1 - z/2) + ((1 - (1 - z/2)) - z/2) + z r_c(z),
///         r_c = z (C1 + z C2 + z² C3) + z⁴ (C4 + z C5 + z² C6)
/// ```
///
/// (the middle term recovers the rounding of `1 - z/2`). Otherwise `libm::sincos` reduces
/// the argument by `pi/2` (Cody–Waite, or Payne–Hanek for huge `x`) and calls the same
/// kernels; infinities and NaN give NaN.
///
/// Why not the standard library: Rust's `f64::sin_cos` becomes one out-of-line call of the
/// platform's `sincos` (glibc on Linux; LLVM merges the `sin` and `cos` calls), with its own
/// range reduction and the caller's registers spilled around it: ~100 instructions a call on
/// x86-64, where the inline kernels take ~50 (callgrind, the f64 tick of the paper's law,
/// two calls: 748 -> 627 instructions).
/// The result also no longer depends on the platform's libm: f64 gives the same bits on
/// every target, with or without `std`.
#[inline]
pub fn sin_cos_f64(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax < KERNEL_LIMIT {
        if ax < TINY {
            return (x, 1.0);
        }
        (kernel_sin(x), kernel_cos(x))
    } else {
        libm::sincos(x)
    }
}

/// [`sin_cos_f64`] of each of `L` lanes, bit for bit: the inline kernels on every lane (no
/// branch between them, so the compiler can evaluate the lanes side by side in vector
/// registers), then each lane outside their range (`|x| >= ~pi/4`, or tiny) computed again by
/// [`sin_cos_f64`] itself.
#[inline]
pub(crate) fn sin_cos_lanes<const L: usize>(x: [f64; L]) -> ([f64; L], [f64; L]) {
    let mut sin = x.map(kernel_sin);
    let mut cos = x.map(kernel_cos);
    for ((&v, s), c) in x.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
        if !(TINY..KERNEL_LIMIT).contains(&v.abs()) {
            (*s, *c) = sin_cos_f64(v);
        }
    }
    (sin, cos)
}

/// fdlibm's `__kernel_sin(x, 0, 0)` on `|x| <= ~pi/4` (its coefficients, shortest decimals).
#[inline]
fn kernel_sin(x: f64) -> f64 {
    const S1: f64 = -1.666_666_666_666_663_2e-1;
    const S2: f64 = 8.333_333_333_322_49e-3;
    const S3: f64 = -1.984_126_982_985_795e-4;
    const S4: f64 = 2.755_731_370_707_006_8e-6;
    const S5: f64 = -2.505_076_025_340_686_3e-8;
    const S6: f64 = 1.589_690_995_211_55e-10;
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x + v * (S1 + z * r)
}

/// fdlibm's `__kernel_cos(x, 0)` on `|x| <= ~pi/4` (its coefficients, shortest decimals).
#[inline]
fn kernel_cos(x: f64) -> f64 {
    const C1: f64 = 4.166_666_666_666_66e-2;
    const C2: f64 = -1.388_888_888_887_411e-3;
    const C3: f64 = 2.480_158_728_947_673e-5;
    const C4: f64 = -2.755_731_435_139_066_3e-7;
    const C5: f64 = 2.087_572_321_298_175e-9;
    const C6: f64 = -1.135_964_755_778_819_5e-11;
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus_hz = 1.0 - hz;
    one_minus_hz + (((1.0 - one_minus_hz) - hz) + z * r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Real;

    /// The inline path and `libm::sincos` agree bit for bit: densely over the inline range,
    /// across its bounds, near zero down to the subnormals, and at the special values.
    #[test]
    fn sin_cos_f64_is_libm_sincos_bit_for_bit() {
        let check = |x: f64| {
            let (s, c) = sin_cos_f64(x);
            let (ls, lc) = libm::sincos(x);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (ls.to_bits(), lc.to_bits()),
                "x = {x:e}"
            );
        };
        let n = 2_000_000;
        for i in 0..=n {
            check(-1.0 + 2.0 * f64::from(i) / f64::from(n));
        }
        for bound in [KERNEL_LIMIT, TINY] {
            let mut x = bound;
            let mut y = bound;
            for _ in 0..10_000 {
                for v in [x, -x, y, -y] {
                    check(v);
                }
                x = f64::from_bits(x.to_bits() + 1);
                y = f64::from_bits(y.to_bits() - 1);
            }
        }
        // From the smallest subnormal up to 1, the bit patterns growing by 1/64 a step (every
        // binade, about 2,800 points).
        let mut bits: u64 = 1;
        while bits < 1.0_f64.to_bits() {
            check(f64::from_bits(bits));
            check(-f64::from_bits(bits));
            bits += bits / 64 + 1;
        }
        for x in [
            0.0,
            -0.0,
            3.0,
            -100.0,
            1e22,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
        ] {
            check(x);
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos_f64(x);
            assert!(s.is_nan() && c.is_nan());
        }
        assert_eq!(sin_cos_f64(-0.0).0.to_bits(), (-0.0_f64).to_bits());
        assert_eq!(Real::sin_cos_rad(0.5_f64), sin_cos_f64(0.5));
    }

    /// Within one ulp of the platform's `sin` and `cos` (an independent implementation) on
    /// `|x| <= 4 pi`.
    #[test]
    fn sin_cos_f64_is_within_an_ulp_of_std() {
        let ulp = |v: f64| f64::from_bits(v.abs().to_bits() + 1) - v.abs();
        let mut worst: f64 = 0.0;
        let n = 1_000_000;
        for i in 0..=n {
            let x = 4.0 * core::f64::consts::PI * (-1.0 + 2.0 * f64::from(i) / f64::from(n));
            let (s, c) = sin_cos_f64(x);
            worst = worst
                .max((s - x.sin()).abs() / ulp(x.sin()).max(f64::MIN_POSITIVE))
                .max((c - x.cos()).abs() / ulp(x.cos()).max(f64::MIN_POSITIVE));
        }
        std::println!("|x| <= 4 pi: at most {worst:.2} ulp from std");
        assert!(worst <= 1.0, "{worst} ulp");
    }
}
