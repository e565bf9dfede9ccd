//! The swing foot's trajectory and the swing leg's inverse kinematics.
//!
//! **Trajectory (Cartesian).** The swing ankle moves on a straight line in the stance chain's
//! frame from `start` to `end` with the minimum-jerk timing
//! `s(u) = 10 u³ - 15 u⁴ + 6 u⁵`, `u = t / T` (zero velocity and acceleration at both ends,
//! so lift-off and touchdown start and end softly), the foot kept flat (pitch 0).
//!
//! **Inverse kinematics.** The swing hip is at `o = links[3].joint` of the stance chain and
//! the pelvis at pitch `theta_p = links[2].pitch`. Write the thigh's knee vector and the
//! shank's ankle vector by length and angle from +z toward +x, `k = L1 (sin phi_k, cos phi_k)`,
//! `n = L2 (sin phi_n, cos phi_n)`; a pitch `theta` adds to the angle
//! (`R(theta) k = L1 (sin(phi_k + theta), cos(phi_k + theta))`). For the target `t`, with
//! `d = t - o = D (sin gamma, cos gamma)`, the law of cosines gives the angle at the hip,
//! `eps = acos((L1² + D² - L2²) / (2 L1 D))`, and the thigh's direction `alpha = gamma - eps`
//! (knee forward: for a leg hanging down, a smaller angle from +z is toward +x) or
//! `gamma + eps` (knee back). The shank's direction is
//! `beta = atan2(d_x - L1 sin alpha, d_z - L1 cos alpha)`. Then the absolute pitches are
//! `theta_thigh = alpha - phi_k`, `theta_shank = beta - phi_n`, the foot's is 0, and the
//! swing leg's angles (chain = URDF, same sign) are
//! `hip = theta_thigh - theta_p`, `knee = theta_shank - theta_thigh`, `ankle = -theta_shank`.

use crate::{Chain, ChainState, Real, Sagittal};

/// The minimum-jerk blend `s(u) = 10 u³ - 15 u⁴ + 6 u⁵` of `u` clamped to `[0, 1]`, and its
/// derivative `ds/du = 30 u² (1 - u)²`. A NaN `u` gives `(0, 0)`.
pub fn minimum_jerk<T: Real>(u: T) -> (T, T) {
    let u = if u > T::one() {
        T::one()
    } else if u > T::zero() {
        u
    } else {
        T::zero()
    };
    let u2 = u * u;
    let s = u2 * u * (T::lit(10.0) + u * (T::lit(-15.0) + u * T::lit(6.0)));
    let v = T::one() - u;
    (s, T::lit(30.0) * u2 * v * v)
}

/// A straight line from `start` to `end` (m, stance frame) in `duration` (s) with the
/// minimum-jerk timing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwingTrajectory<T> {
    /// Where the swing ankle starts, m.
    pub start: Sagittal<T>,
    /// Where it ends, m.
    pub end: Sagittal<T>,
    /// How long it takes, s (≤ 0: a step to `end`).
    pub duration: T,
}

impl<T: Real> SwingTrajectory<T> {
    /// Position (m) and velocity (m/s) at time `t` (s) after the start; held at the ends.
    pub fn at(&self, t: T) -> (Sagittal<T>, Sagittal<T>) {
        if self.duration > T::zero() {
            let (s, ds) = minimum_jerk(t / self.duration);
            let d = self.end - self.start;
            (self.start + d * s, d * (ds / self.duration))
        } else {
            (self.end, Sagittal::zeros())
        }
    }
}

/// Why the swing leg cannot reach a target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SwingError {
    /// The target is farther from the hip than the stretched leg (or nearer than the folded
    /// one); for a lift, the foot is lifted higher than the leg reaches.
    Unreachable,
    /// A number was NaN or infinite, or a leg segment has zero length.
    Invalid,
}

impl core::fmt::Display for SwingError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::Unreachable => "the swing foot's target is out of the leg's reach",
            Self::Invalid => "the swing leg's target or model is not finite",
        })
    }
}

impl core::error::Error for SwingError {}

/// The swing leg's angles `[hip, knee, ankle]` (rad, the URDF's and the chain's `q[3..6]`)
/// that put the swing ankle at `target` (m, the stance chain's frame) with the swing foot
/// flat, for the stance chain `chain` in the state `state` (its forward kinematics: only the
/// stance leg's links, 0..3, are read). `knee_forward` picks the branch with the knee in
/// front of the hip–ankle line (the module's derivation).
pub fn swing_leg_angles<T: Real>(
    chain: &Chain<T, 6>,
    state: &ChainState<T, 6>,
    target: Sagittal<T>,
    knee_forward: bool,
) -> Result<[T; 3], SwingError> {
    let [_, _, pelvis, thigh, ..] = state.links;
    let [.., shank_link, foot_link] = chain.links;
    let (k, n) = (shank_link.joint, foot_link.joint);
    let d = target - thigh.joint;
    let (l1, l2) = (k.norm_squared().sqrt(), n.norm_squared().sqrt());
    let dist = d.norm_squared().sqrt();
    let finite = [l1, l2, dist, pelvis.pitch].iter().all(|v| v.is_finite());
    if !finite || l1 <= T::zero() || l2 <= T::zero() {
        return Err(SwingError::Invalid);
    }
    if dist > l1 + l2 || dist < (l1 - l2).abs() || dist <= T::zero() {
        return Err(SwingError::Unreachable);
    }
    let cos_eps = (l1 * l1 + dist * dist - l2 * l2) / (T::lit(2.0) * l1 * dist);
    let cos_eps = cos_eps.min(T::one()).max(-T::one());
    let eps = cos_eps.acos();
    let gamma = d.x.atan2(d.z);
    let alpha = if knee_forward {
        gamma - eps
    } else {
        gamma + eps
    };
    let (sa, ca) = alpha.sin_cos_rad();
    let beta = (d.x - l1 * sa).atan2(d.z - l1 * ca);
    let theta_thigh = alpha - k.x.atan2(k.z);
    let theta_shank = beta - n.x.atan2(n.z);
    let angles = [
        wrap(theta_thigh - pelvis.pitch),
        wrap(theta_shank - theta_thigh),
        wrap(-theta_shank),
    ];
    if angles.iter().all(|v| v.is_finite()) {
        Ok(angles)
    } else {
        Err(SwingError::Invalid)
    }
}

/// The angle `a` (rad) moved into `[-pi, pi]` by whole turns (no loop, so a huge finite
/// angle costs the same).
fn wrap<T: Real>(a: T) -> T {
    let two_pi = T::two_pi();
    a - two_pi * (a / two_pi).round()
}
