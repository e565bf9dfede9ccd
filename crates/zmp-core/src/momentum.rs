//! Mass properties and momenta of the whole chain, foot included.

use crate::{Chain, ChainState, Real, Sagittal};

/// Centre of mass `(x, z)` of foot and links in the ankle frame, m.
pub fn center_of_mass<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
) -> Sagittal<T> {
    let first = chain.foot.com * chain.foot.mass;
    let moment = chain
        .links
        .iter()
        .zip(state.links.iter())
        .fold(first, |acc, (link, body)| acc + body.com * link.mass);
    moment / chain.total_mass()
}

/// Velocity of the centre of mass, m/s.
pub fn com_velocity<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
) -> Sagittal<T> {
    linear_momentum(chain, state) / chain.total_mass()
}

/// Linear momentum `(P_x, P_z) = sum_i m_i (x_dot_i, z_dot_i)`, kg m/s (the foot is still);
/// `dP/dt` is the ground reaction `(F_T, F_N - M g)`.
pub fn linear_momentum<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
) -> Sagittal<T> {
    chain
        .links
        .iter()
        .zip(state.links.iter())
        .fold(Sagittal::zeros(), |acc, (link, body)| {
            acc + body.com_vel * link.mass
        })
}

/// Angular momentum about the +y axis through the sagittal point `point = (px, pz)`, N m s:
///
/// `K = sum_i [ I_i omega_i + m_i ((z_i - pz) x_dot_i - (x_i - px) z_dot_i) ]`.
///
/// Its time derivative for a fixed point is the moment of the inertial forces of the paper's
/// eq. (1a)/(8) (`M_Psi^*`, eq. 10), in our sign convention.
pub fn angular_momentum_about<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
    point: Sagittal<T>,
) -> T {
    chain
        .links
        .iter()
        .zip(state.links.iter())
        .fold(T::zero(), |acc, (link, body)| {
            let r = body.com - point;
            acc + link.inertia * body.pitch_rate + link.mass * r.cross(body.com_vel)
        })
}

/// The paper's `K_Psi`: angular momentum about `Psi = (0, -phi1)`, a point `phi1` (m) below
/// the ankle (`phi1 = h` puts it on the ground), N m s. Paper Section 4, Fig. 5, eq. (8).
pub fn angular_momentum_psi<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
    phi1: T,
) -> T {
    angular_momentum_about(chain, state, Sagittal::new(T::zero(), -phi1))
}

/// Gravity's moment about any point on the z axis, `g sum_i m_i x_i` (foot included), N m:
/// the term `sum_{i=0}^n m_i x_i g` of the paper's eqs. (8)–(14).
pub fn gravity_moment<T: Real, const N: usize>(chain: &Chain<T, N>, state: &ChainState<T, N>) -> T {
    let first = chain.foot.mass * chain.foot.com.x;
    let sum = chain
        .links
        .iter()
        .zip(state.links.iter())
        .fold(first, |acc, (link, body)| acc + link.mass * body.com.x);
    sum * chain.gravity
}
