//! `K_Psi` (eq. 8) and the ZMP from motion (eqs. 3–4) of `L` samples at once, in lockstep.
//!
//! One sample of [`forward_kinematics`](crate::forward_kinematics) with
//! [`angular_momentum_about`](crate::momentum::angular_momentum_about) and
//! [`zmp_from_motion`](crate::reaction::zmp_from_motion) is a few hundred dependent
//! floating-point operations; run sample after sample, the processor overlaps little of one
//! sample with the next. Here every quantity is an array of `L` lanes, one sample each, and
//! every step is done for all lanes before the next (the compiler keeps two lanes in one
//! vector register): the same recursion
//!
//! ```text
//! theta_i = theta_{i-1} + q_i      omega_i = omega_{i-1} + qd_i      alpha_i = alpha_{i-1} + qdd_i
//! j   = R(theta_{i-1}) joint_i                         joint_i = o + j
//! v_j = v_o + omega_{i-1} × j                          a_j = a_o + alpha_{i-1} × j - omega_{i-1}² j
//! c   = R(theta_i) com_i        x_i = joint_i + c      v_i = v_j + omega_i × c
//! a_i = a_j + alpha_i × c - omega_i² c
//! K_Psi = sum_i [ I_i omega_i + m_i (x_i - Psi) × v_i ]
//! F_N   = m_0 g + sum_i m_i (a_i,z + g)
//! p     = -( sum_i [ I_i alpha_i + m_i (x_i - O) × a_i ] - g (m_0 x_0 + sum_i m_i x_i,x) ) / F_N
//! ```
//!
//! (`O = (0, -h)`, `p` NaN where `F_N <= 0` or is not finite), each lane's operations the
//! scalar path's operations in the same order (no fused multiply-add, no reassociation): the
//! results are those of the scalar path bit for bit, which the tests check on random and
//! edge-case states. The sines and cosines are [`Real::sin_cos_rad`](crate::Real)'s for
//! `f64`, lane by lane.

use core::ops::{Add, Mul, Neg, Sub};

use crate::scalar::sin_cos_lanes;
use crate::{Chain, Sagittal};

/// `L` numbers, one per sample; arithmetic is lane by lane.
#[derive(Clone, Copy)]
struct Lanes<const L: usize>([f64; L]);

impl<const L: usize> Lanes<L> {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        Self([v; L])
    }

    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut out = self.0;
        for (a, b) in out.iter_mut().zip(o.0) {
            *a = f(*a, b);
        }
        Self(out)
    }

    /// Joint `i`'s coordinate of each lane, for every `i`: `[[f64; N]; L]` to `[Lanes; N]`.
    #[inline(always)]
    fn columns<const N: usize>(rows: &[[f64; N]; L]) -> [Self; N] {
        let mut columns = [Self::splat(0.0); N];
        for (l, row) in rows.iter().enumerate() {
            for (column, &v) in columns.iter_mut().zip(row) {
                if let Some(lane) = column.0.get_mut(l) {
                    *lane = v;
                }
            }
        }
        columns
    }
}

impl<const L: usize> Add for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self.zip(o, |a, b| a + b)
    }
}

impl<const L: usize> Sub for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self.zip(o, |a, b| a - b)
    }
}

impl<const L: usize> Mul for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        self.zip(o, |a, b| a * b)
    }
}

impl<const L: usize> Neg for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self(self.0.map(|a| -a))
    }
}

/// A [`Sagittal`] of lanes, with its operations in its order (`x` first).
#[derive(Clone, Copy)]
struct Pair<const L: usize> {
    x: Lanes<L>,
    z: Lanes<L>,
}

impl<const L: usize> Pair<L> {
    #[inline(always)]
    fn zeros() -> Self {
        Self::splat(Sagittal::new(0.0, 0.0))
    }

    #[inline(always)]
    fn splat(v: Sagittal<f64>) -> Self {
        Self {
            x: Lanes::splat(v.x),
            z: Lanes::splat(v.z),
        }
    }

    /// [`Sagittal::rotated`].
    #[inline(always)]
    fn rotated(self, sin: Lanes<L>, cos: Lanes<L>) -> Self {
        Self {
            x: cos * self.x + sin * self.z,
            z: cos * self.z - sin * self.x,
        }
    }

    /// [`Sagittal::turned_by`].
    #[inline(always)]
    fn turned_by(self, omega: Lanes<L>) -> Self {
        Self {
            x: self.z * omega,
            z: -self.x * omega,
        }
    }

    /// [`Sagittal::cross`].
    #[inline(always)]
    fn cross(self, o: Self) -> Lanes<L> {
        self.z * o.x - self.x * o.z
    }

    #[inline(always)]
    fn scaled(self, s: Lanes<L>) -> Self {
        Self {
            x: self.x * s,
            z: self.z * s,
        }
    }
}

impl<const L: usize> Add for Pair<L> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self {
            x: self.x + o.x,
            z: self.z + o.z,
        }
    }
}

impl<const L: usize> Sub for Pair<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self {
            x: self.x - o.x,
            z: self.z - o.z,
        }
    }
}

/// `(K, p)` of `L` samples: `K` about `psi` (N m s; the paper's `K_Psi` for
/// `psi = (0, -phi1)`) and the ZMP from motion (m, NaN where `F_N <= 0` or is not finite),
/// each bit for bit `angular_momentum_about(chain, &s, psi)` and
/// `zmp_from_motion(chain, &s).unwrap_or(NaN)` of `s = forward_kinematics(chain, &joints)`
/// for its sample's `q` (rad), `qd` (rad/s), `qdd` (rad/s²).
#[inline]
pub fn momentum_and_zmp<const N: usize, const L: usize>(
    chain: &Chain<f64, N>,
    q: &[[f64; N]; L],
    qd: &[[f64; N]; L],
    qdd: &[[f64; N]; L],
    psi: Sagittal<f64>,
) -> ([f64; L], [f64; L]) {
    let g = Lanes::splat(chain.gravity);
    // The kinematics (`kinematics::<f64, N, true>`), with the sums of K and of the ZMP
    // accumulated link by link in their scalar order.
    let (mut sin, mut cos) = (Lanes::splat(0.0), Lanes::splat(1.0));
    let (mut pitch, mut rate, mut acc) = (Lanes::splat(0.0), Lanes::splat(0.0), Lanes::splat(0.0));
    let (mut origin, mut origin_vel, mut origin_acc) =
        (Pair::zeros(), Pair::zeros(), Pair::zeros());
    let h = chain.foot.ankle_height;
    let (psi, below) = (Pair::splat(psi), Pair::splat(Sagittal::new(0.0, -h)));
    let mut k = Lanes::splat(0.0);
    let mut normal = Lanes::splat(chain.foot.mass) * g;
    let mut gravity = Lanes::splat(chain.foot.mass) * (Lanes::splat(chain.foot.com.x) - below.x);
    let mut inertial = Lanes::splat(0.0);
    let coords = Lanes::columns(q)
        .into_iter()
        .zip(Lanes::columns(qd))
        .zip(Lanes::columns(qdd));
    for (link, ((q, qd), qdd)) in chain.links.iter().zip(coords) {
        let j = Pair::splat(link.joint).rotated(sin, cos);
        let joint = origin + j;
        let joint_vel = origin_vel + j.turned_by(rate);
        let joint_acc = origin_acc + j.turned_by(acc) - j.scaled(rate * rate);
        pitch = pitch + q;
        rate = rate + qd;
        acc = acc + qdd;
        (sin, cos) = {
            let (s, c) = sin_cos_lanes(pitch.0);
            (Lanes(s), Lanes(c))
        };
        let c = Pair::splat(link.com).rotated(sin, cos);
        let com = joint + c;
        let com_vel = joint_vel + c.turned_by(rate);
        let com_acc = joint_acc + c.turned_by(acc) - c.scaled(rate * rate);
        let (mass, inertia) = (Lanes::splat(link.mass), Lanes::splat(link.inertia));
        // angular_momentum_about
        k = k + inertia * rate + mass * (com - psi).cross(com_vel);
        // ground_reaction's F_N
        normal = normal + mass * (com_acc.z + g);
        // reaction_moment_about's gravity and inertial_moment_about, about `below`
        gravity = gravity + mass * (com.x - below.x);
        inertial = inertial + inertia * acc + mass * (com - below).cross(com_acc);
        (origin, origin_vel, origin_acc) = (joint, joint_vel, joint_acc);
    }
    let moment = inertial - gravity * g;
    let mut p = moment.0;
    for (p, n) in p.iter_mut().zip(normal.0) {
        *p = if n <= 0.0 || !n.is_finite() {
            f64::NAN
        } else {
            -*p / n
        };
    }
    (k.0, p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::momentum::angular_momentum_about;
    use crate::reaction::zmp_from_motion;
    use crate::reference::DESKTOP_LEG;
    use crate::{JointState, Link, forward_kinematics};

    /// A xorshift generator: uniform in `[-1, 1)`.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// The scalar path: `(K, p)` of one sample.
    fn scalar<const N: usize>(
        chain: &Chain<f64, N>,
        joints: &JointState<f64, N>,
        psi: Sagittal<f64>,
    ) -> (f64, f64) {
        let s = forward_kinematics(chain, joints);
        (
            angular_momentum_about(chain, &s, psi),
            zmp_from_motion(chain, &s).unwrap_or(f64::NAN),
        )
    }

    /// A value for a joint coordinate: mostly uniform in `±scale`, sometimes an edge case
    /// (zeros of both signs, tiny, at the inline sine's bounds, beyond pi, large).
    fn value(rng: &mut Rng, scale: f64) -> f64 {
        let edge = [
            0.0,
            -0.0,
            1e-300,
            -3e-9,
            core::f64::consts::FRAC_PI_4,
            -f64::from_bits(core::f64::consts::FRAC_PI_4.to_bits() + 1),
            core::f64::consts::PI,
            -7.5,
            1e6,
        ];
        let u = rng.next();
        if u > 0.8 {
            let pick = ((u - 0.8) * 5.0 * edge.len() as f64) as usize;
            edge.get(pick).copied().unwrap_or(-0.0)
        } else {
            rng.next() * scale
        }
    }

    /// Bit for bit the scalar path, for `L` = 1, 2, 3, 4, 8 and 16 lanes, on random chains of 1 to
    /// 6 links (and the desktop leg) and random states with edge cases mixed into the lanes:
    /// angles beyond the inline sine's range, zeros of both signs, lift-off (`F_N <= 0`, NaN),
    /// overflowing accelerations (infinite and NaN results).
    #[test]
    fn lanes_equal_the_scalar_path_bit_for_bit() {
        fn check<const N: usize, const L: usize>(chain: &Chain<f64, N>, rng: &mut Rng) {
            for _ in 0..2000 {
                let mut draw = |scale| -> [[f64; N]; L] {
                    core::array::from_fn(|_| core::array::from_fn(|_| value(rng, scale)))
                };
                let (q, qd, qdd) = (draw(1.5), draw(8.0), draw(60.0));
                let psi = Sagittal::new(0.0, -0.04 * (1.0 + rng.next()));
                let (k, p) = momentum_and_zmp(chain, &q, &qd, &qdd, psi);
                let lanes = q.iter().zip(&qd).zip(&qdd).zip(k.iter().zip(&p));
                for (l, (((&q, &qd), &qdd), (&k, &p))) in lanes.enumerate() {
                    let joints = JointState { q, qd, qdd };
                    let (ks, ps) = scalar(chain, &joints, psi);
                    assert_eq!(k.to_bits(), ks.to_bits(), "K, lane {l}: {joints:?}");
                    assert!(
                        p.to_bits() == ps.to_bits() || (p.is_nan() && ps.is_nan()),
                        "p, lane {l}: {p} vs {ps}, {joints:?}"
                    );
                }
            }
        }
        fn chain<const N: usize>(rng: &mut Rng) -> Chain<f64, N> {
            let mut c = Chain {
                gravity: DESKTOP_LEG.gravity,
                foot: DESKTOP_LEG.foot,
                links: [DESKTOP_LEG.links[0]; N],
            };
            for (i, link) in c.links.iter_mut().enumerate() {
                *link = Link {
                    mass: 0.05 + 0.5 * (1.0 + rng.next()),
                    inertia: 1e-3 * (1.0 + rng.next()),
                    com: Sagittal::new(0.02 * rng.next(), 0.1 * (1.0 + rng.next())),
                    joint: if i == 0 {
                        Sagittal::new(0.0, 0.0)
                    } else {
                        Sagittal::new(0.01 * rng.next(), 0.2 * (1.0 + rng.next()))
                    },
                };
            }
            c
        }
        fn lanes<const N: usize>(chain: &Chain<f64, N>, rng: &mut Rng) {
            check::<N, 1>(chain, rng);
            check::<N, 2>(chain, rng);
            check::<N, 3>(chain, rng);
            check::<N, 4>(chain, rng);
            check::<N, 8>(chain, rng);
            check::<N, 16>(chain, rng);
        }
        let rng = &mut Rng(0x9e37_79b9_7f4a_7c15);
        lanes(&DESKTOP_LEG, rng);
        lanes(&chain::<1>(rng), rng);
        lanes(&chain::<2>(rng), rng);
        lanes(&chain::<3>(rng), rng);
        lanes(&chain::<4>(rng), rng);
        lanes(&chain::<5>(rng), rng);
        lanes(&chain::<6>(rng), rng);
    }
}
