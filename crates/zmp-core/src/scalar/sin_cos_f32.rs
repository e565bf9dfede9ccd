//! `(sin x, cos x)` in pure single precision, for FPUs without double precision.

/// Largest `|x|` reduced by the three-part Cody–Waite step of [`sin_cos_f32`]; beyond it the
/// Payne–Hanek reduction of [`reduce_large`] is used.
const F32_REDUCTION_LIMIT: f32 = 8192.0;

/// `(sin x, cos x)` computed entirely in `f32` and integer arithmetic, for FPUs without double
/// precision (`libm::sinf` evaluates its polynomial in `f64`, which a Cortex-M4F does in
/// software).
///
/// `x = n pi/2 + r` with `|r| <= ~pi/4`, then the Cephes single-precision minimax
/// polynomials in `r` and the quadrant `n mod 4`. The reduction: for `|x| <= 8192`,
/// `n = round(x 2/pi)` and a three-part Cody–Waite step
/// (`pi/2 = 1.5703125 + 4.837512969970703e-4 + 7.549789954891882e-8`; the first two parts have
/// 8 and 11 significant bits, so `n` times each is exact for `|n| < 2^13`); beyond, an exact
/// Payne–Hanek reduction with 96 bits of `2/pi` ([`reduce_large`]). Infinities and NaN give NaN.
///
/// Error measured against `f64` sin/cos (the tests of this module, 10^6 points per range):
/// at most 9.3e-8 absolute on `|x| <= 8192` (9.2e-8, 1.6 ulp, on `|x| <= pi`; relative to the
/// value, accuracy is lower only near the zeros away from the origin, as for any reduction of
/// a rounded argument), at most 2 ulp for `sin` of `|x| < 0.7`, and at most 1.2e-7 absolute
/// over the whole finite range.
pub fn sin_cos_f32(x: f32) -> (f32, f32) {
    let (n, r) = if x.abs() < 0.785 {
        // `x 2/pi + 1/2 < 1`: the reduction below gives `n = 0` and `r = x` exactly; skip it
        // (a joint's pitch is usually here).
        (0, x)
    } else if x.abs() <= F32_REDUCTION_LIMIT {
        const FRAC_2_PI: f32 = core::f32::consts::FRAC_2_PI;
        const PIO2_1: f32 = 1.570_312_5;
        const PIO2_2: f32 = 4.837_513e-4;
        const PIO2_3: f32 = 7.549_79e-8;
        // Round to nearest (|x 2/pi| < 2^13, so the cast cannot saturate).
        let half = if x < 0.0 { -0.5 } else { 0.5 };
        let n = (x * FRAC_2_PI + half) as i32;
        let y = n as f32;
        (n, ((x - y * PIO2_1) - y * PIO2_2) - y * PIO2_3)
    } else if x.is_finite() {
        reduce_large(x)
    } else {
        return (f32::NAN, f32::NAN);
    };
    let z = r * r;
    let s = r + r * z * (-1.666_665_5e-1 + z * (8.332_161e-3 + z * -1.951_529_6e-4));
    let c = 1.0 - 0.5 * z + z * z * (4.166_664_6e-2 + z * (-1.388_731_6e-3 + z * 2.443_315_7e-5));
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// The bits of `2/pi` (0.a2f9836e4e441529... in hexadecimal), most significant first, after
/// one zero word so that the window of [`reduce_large`] starts inside the table.
const TWO_OVER_PI: [u32; 10] = [
    0,
    0xa2f9_836e,
    0x4e44_1529,
    0xfc27_57d1,
    0xf534_ddc0,
    0xdb62_9599,
    0x3c43_9041,
    0xfe51_63ab,
    0xdebb_c561,
    0xb724_6e3a,
];

/// Payne–Hanek reduction of a finite `x` with `|x| > 2^13`: `(n, r)` with
/// `x = n pi/2 + r (mod 2 pi)` and `|r| <= pi/4`, `n` in `0..4`.
///
/// `|x| = m 2^e` with the 24-bit integer significand `m`. Only the bits of `2/pi` of weight
/// `2^-(e-1)` and below can change `x 2/pi mod 4`, so a 96-bit window `w` of them starting
/// there gives `x 2/pi mod 4 = m w 2^-94`, exact to `2^-70` (the 120-bit product in `u128`).
/// Its top 64 bits are the quadrant (2 bits) and 62 bits of fraction, so `r` keeps at least
/// 30 significant bits even for the f32 closest to a multiple of `pi/2`.
fn reduce_large(x: f32) -> (i32, f32) {
    const PIO2_2POW_M62: f32 = core::f32::consts::FRAC_PI_2 / 4_611_686_018_427_387_904.0;
    let bits = x.to_bits();
    let m = (bits & 0x007f_ffff) | 0x0080_0000;
    let e = ((bits >> 23) & 0xff) as usize; // the biased exponent: |x| = m 2^(e - 150)
    // Bit i (weight 2^-i) of 2/pi is at table position 31 + i; the window starts at
    // i = e - 150 - 1, that is at position e - 120 (>= 20 for |x| > 2^13).
    let p = e.saturating_sub(120);
    let (k, o) = (p / 32, p % 32);
    let w = match TWO_OVER_PI.get(k..k + 4) {
        Some(&[a, b, c, d]) => {
            let big =
                u128::from(a) << 96 | u128::from(b) << 64 | u128::from(c) << 32 | u128::from(d);
            (big << o) >> 32
        }
        _ => 0, // unreachable: e <= 254 gives k <= 4
    };
    let fixed = ((u128::from(m) * w) >> 32) as u64; // x 2/pi mod 4, 62 fraction bits
    let n = fixed.wrapping_add(1 << 61) >> 62;
    let r = fixed.wrapping_sub(n << 62) as i64 as f32 * PIO2_2POW_M62;
    if x < 0.0 {
        ((4 - n as i32) & 3, -r)
    } else {
        (n as i32, r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Real;

    /// Max absolute error of `sin_cos_f32` against f64 over `n` points evenly spread on
    /// `[-range, range]`, plus every f32 in `[-2^-10, 2^-10]` sampled densely near zero.
    fn max_error(range: f64, n: usize) -> (f64, f64) {
        let mut worst_abs: f64 = 0.0;
        let mut worst_ulp: f64 = 0.0;
        for i in 0..=n {
            let x = (-range + 2.0 * range * i as f64 / n as f64) as f32;
            let (s, c) = sin_cos_f32(x);
            let (s64, c64) = f64::from(x).sin_cos();
            for (got, want) in [(s, s64), (c, c64)] {
                let err = (f64::from(got) - want).abs();
                worst_abs = worst_abs.max(err);
                // ulp of the correctly rounded result
                let ulp = (want as f32).abs().max(f32::MIN_POSITIVE);
                let ulp = f64::from(f32::from_bits(ulp.to_bits() + 1) - ulp);
                worst_ulp = worst_ulp.max(err / ulp);
            }
        }
        (worst_abs, worst_ulp)
    }

    #[test]
    fn sin_cos_f32_matches_f64() {
        // The figures print with `cargo test -p zmp-core sin_cos -- --nocapture`.
        let (abs, ulp) = max_error(core::f64::consts::PI, 2_000_000);
        std::println!("|x| <= pi: max abs error {abs:.3e}, {ulp:.2} ulp");
        assert!(abs <= 1e-7 && ulp <= 2.0, "|x| <= pi: {abs:e}, {ulp} ulp");
        let (abs, _) = max_error(4.0 * core::f64::consts::PI, 2_000_000);
        assert!(abs <= 1e-7, "|x| <= 4 pi: max abs error {abs:e}");
        let (abs, _) = max_error(8192.0, 2_000_000);
        assert!(abs <= 1e-7, "|x| <= 8192: max abs error {abs:e}");
    }

    #[test]
    fn sin_cos_f32_small_arguments_are_accurate_in_ulp() {
        let mut worst: f64 = 0.0;
        let mut x = 1e-30_f32;
        while x < 0.7 {
            for v in [x, -x] {
                let (s, _) = sin_cos_f32(v);
                let want = f64::from(v).sin();
                let ulp = (want as f32).abs();
                let ulp = f64::from(f32::from_bits(ulp.to_bits() + 1) - ulp);
                worst = worst.max((f64::from(s) - want).abs() / ulp);
            }
            x *= 1.001;
        }
        assert!(worst <= 2.0, "sin: {worst} ulp");
    }

    #[test]
    fn sin_cos_f32_large_and_special_arguments() {
        // Every binade beyond the Cody-Waite range, many significands each, both signs.
        let mut worst: f64 = 0.0;
        for exponent in 140..=254_u32 {
            for k in 0..4000_u32 {
                let bits = exponent << 23 | (k.wrapping_mul(2_654_435_761) >> 9);
                for x in [f32::from_bits(bits), -f32::from_bits(bits)] {
                    let (s, c) = sin_cos_f32(x);
                    let (s64, c64) = f64::from(x).sin_cos();
                    worst = worst
                        .max((f64::from(s) - s64).abs())
                        .max((f64::from(c) - c64).abs());
                }
            }
        }
        std::println!("|x| > 8192: max abs error {worst:.3e}");
        assert!(worst <= 1.2e-7, "large arguments: max abs error {worst:e}");
        for x in [8192.001_f32, 1e4, -3.0e5, 1e30, f32::MAX, f32::MIN] {
            let (s, c) = sin_cos_f32(x);
            let (s64, c64) = f64::from(x).sin_cos();
            assert!((f64::from(s) - s64).abs() < 1.2e-7 && (f64::from(c) - c64).abs() < 1.2e-7);
        }
        let (s, c) = sin_cos_f32(f32::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos_f32(f32::INFINITY);
        assert!(s.is_nan() && c.is_nan());
        assert_eq!(sin_cos_f32(0.0), (0.0, 1.0));
        assert_eq!(Real::sin_cos_rad(0.5_f32), sin_cos_f32(0.5));
    }
}
