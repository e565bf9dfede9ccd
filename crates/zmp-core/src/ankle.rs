//! The ankle torque that places the ground reaction (paper eqs. 5–7).
//!
//! Moments about the ankle on the still foot: the ground reaction `(F_T, F_N)` at `(p, -h)`,
//! the foot's weight at `x_0`, and the reaction `-tau` of the ankle torque `tau` that the foot
//! applies to the shank (about +y):
//!
//! ```text
//! 0 = -h F_T - p F_N + m_0 g x_0 - tau     =>     tau = m_0 g x_0 - h F_T - p F_N
//! ```
//!
//! This is eq. (5) `F_N delta_ZMP - F_T h + tau = 0` in our convention (the paper's torque is
//! counter-clockwise and it neglects the foot's weight). Writing `p` through point P at depth
//! `phi1` (`p = delta' + (phi1 - h) F_T / F_N`) gives eq. (6) "with phi1 for h":
//! `tau = m_0 g x_0 - phi1 F_T - F_N delta'`; with `h = phi1 = 0` it is eq. (7).

use crate::{Foot, Real, reaction::GroundReaction};

/// Ankle joint torque on the shank (about +y, N m) that puts the ground reaction through
/// the ZMP `zmp` on the ground (m), given the reaction `(F_T, F_N)` (N) and gravity `g` (m/s²):
/// `tau = m_0 g x_0 - h F_T - F_N p` (paper eq. 6, foot weight included).
pub fn ankle_torque_for_zmp<T: Real>(
    foot: &Foot<T>,
    gravity: T,
    reaction: GroundReaction<T>,
    zmp: T,
) -> T {
    foot.mass * gravity * foot.com.x
        - foot.ankle_height * reaction.tangential
        - reaction.normal * zmp
}

/// Ankle joint torque (N m) that puts the reaction's line of action through point P
/// `(delta', -phi1)`: `tau = m_0 g x_0 - phi1 F_T - F_N delta'` (paper eq. 6 with `phi1` for
/// `h`, as Section 4 prescribes).
pub fn ankle_torque_for_point_p<T: Real>(
    foot: &Foot<T>,
    gravity: T,
    reaction: GroundReaction<T>,
    delta_prime: T,
    phi1: T,
) -> T {
    let foot_moment = foot.mass * gravity * foot.com.x;
    ankle_torque_for_point_p_with(foot_moment, reaction, delta_prime, phi1)
}

/// [`ankle_torque_for_point_p`] with the foot's own gravity moment `m_0 g x_0` (N m) given
/// (a controller computes it once, not every tick).
pub fn ankle_torque_for_point_p_with<T: Real>(
    foot_moment: T,
    reaction: GroundReaction<T>,
    delta_prime: T,
    phi1: T,
) -> T {
    foot_moment - phi1 * reaction.tangential - reaction.normal * delta_prime
}

/// The ZMP (m) that an ankle torque `tau` (N m) produces for a reaction `(F_T, F_N)`, the
/// inverse of [`ankle_torque_for_zmp`] (eq. 5 solved for `delta_ZMP`). `F_N` must be > 0.
pub fn zmp_for_ankle_torque<T: Real>(
    foot: &Foot<T>,
    gravity: T,
    reaction: GroundReaction<T>,
    tau: T,
) -> T {
    (foot.mass * gravity * foot.com.x - foot.ankle_height * reaction.tangential - tau)
        / reaction.normal
}
