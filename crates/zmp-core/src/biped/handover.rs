//! The hand-over: `K` about the new stance foot's `Psi` from `K` about the old one.
//!
//! For any two fixed points `A`, `B` of the sagittal plane,
//!
//! ```text
//! K_B = sum_i [ I_i omega_i + m_i (r_i - B) × v_i ]
//!     = sum_i [ I_i omega_i + m_i (r_i - A) × v_i ] + (A - B) × sum_i m_i v_i
//!     = K_A + ((A - B) × P)_y
//! ```
//!
//! with `a × b = a_z b_x - a_x b_z` the +y component ([`Sagittal::cross`]) and `P` the
//! linear momentum. At a change of support both feet are on the ground and still, so the old
//! chain's frame and the new one differ by a translation along the ground (and a rotation
//! about y, which leaves a planar `K` unchanged): the new chain's `K` about its own `Psi` is
//! the old chain's `K` about that point. With both ankles at one height, `A - B = (dx, 0)`
//! and the jump is `-dx P_z`: zero for feet side by side (`dx = 0`) and small while the robot
//! stands (`P_z ≈ 0`).

use crate::{Chain, ChainState, Real, Sagittal, momentum::linear_momentum};

/// `K` about `b` from `K` (N m s) about `a` and the linear momentum `p` (kg m/s):
/// `K_B = K_A + ((A - B) × P)_y` (the module's derivation).
#[inline]
pub fn shift_momentum<T: Real>(k_a: T, a: Sagittal<T>, b: Sagittal<T>, p: Sagittal<T>) -> T {
    k_a + (a - b).cross(p)
}

/// The result of a hand-over from the chain of the old stance foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Handover<T> {
    /// The new foot's `Psi` in the old chain's frame, m.
    pub psi: Sagittal<T>,
    /// `K` about the new `Psi`, N m s.
    pub momentum: T,
    /// `momentum - K_old`: the jump of the loop's measured `K` at the hand-over, N m s. A
    /// reference shifted by [`shift_momentum`] with the same `P` jumps by as much, so
    /// `K - K_ref` is continuous.
    pub jump: T,
}

/// The hand-over from the chain `chain` of the old stance foot, in the state `state` (its
/// forward kinematics), where `k_old` is `K` (N m s) about the old `Psi = (0, -phi1)`: `K`
/// about the new foot's `Psi`, the point `phi1` (m) below its ankle along its own z axis
/// (the last link's joint and pitch give the new foot's pose).
pub fn handover_momentum<T: Real>(
    chain: &Chain<T, 6>,
    state: &ChainState<T, 6>,
    k_old: T,
    phi1: T,
) -> Handover<T> {
    let [.., foot] = state.links;
    let (sin, cos) = foot.pitch.sin_cos_rad();
    let below = Sagittal::new(T::zero(), -phi1).rotated(sin, cos);
    let psi = foot.joint + below;
    let p = linear_momentum(chain, state);
    let old = Sagittal::new(T::zero(), -phi1);
    let momentum = shift_momentum(k_old, old, psi, p);
    Handover {
        psi,
        momentum,
        jump: momentum - k_old,
    }
}
