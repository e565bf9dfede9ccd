//! The ground reaction, its moments and the ZMP from body motion (paper eqs. 1–4, 11).
//!
//! Foot flat and still; the reaction `(F_T, F_N)` acts at the ZMP `(p, -h)`. Newton–Euler for
//! the whole chain about a fixed point `Omega = (delta, zeta)` (our `zeta` is the paper's
//! `-phi`):
//!
//! ```text
//! F_T = sum_i m_i x_ddot_i        F_N = sum_i m_i (z_ddot_i + g)
//! dK_Omega/dt = M_inertial(Omega) = sum_i [I_i omega_dot_i + m_i ((z_i - zeta) x_ddot_i - (x_i - delta) z_ddot_i)]
//!             = gravity moment + reaction moment about Omega
//! ```

use crate::{Chain, ChainState, Real, Sagittal, momentum::gravity_moment};

/// The ground reaction on the sole: `F_T` along x and `F_N` along z, N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundReaction<T> {
    /// Tangential (friction) force `F_T = sum_i m_i x_ddot_i`, N (positive toward +x).
    pub tangential: T,
    /// Normal force `F_N = sum_i m_i (z_ddot_i + g)`, N (positive pushing up).
    pub normal: T,
}

/// The ground reaction from body motion (the force balance behind the paper's eqs. 3–4), N.
pub fn ground_reaction<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
) -> GroundReaction<T> {
    let g = chain.gravity;
    let (tangential, normal) = chain.links.iter().zip(state.links.iter()).fold(
        (T::zero(), chain.foot.mass * g),
        |(t, n), (link, body)| {
            (
                t + link.mass * body.com_acc.x,
                n + link.mass * (body.com_acc.z + g),
            )
        },
    );
    GroundReaction { tangential, normal }
}

/// Moment of the inertial forces about the fixed point `omega_point = (delta, zeta)`, N m:
/// the rate of change of the angular momentum about that point (paper eq. 1a, our sign).
pub fn inertial_moment_about<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
    omega_point: Sagittal<T>,
) -> T {
    chain
        .links
        .iter()
        .zip(state.links.iter())
        .fold(T::zero(), |acc, (link, body)| {
            let r = body.com - omega_point;
            acc + link.inertia * body.pitch_acc + link.mass * r.cross(body.com_acc)
        })
}

/// Moment about +y of the ground reaction about the point `omega_point = (delta, zeta)`,
/// N m: the paper's `M_Omega` of eq. (1), `M_I + M_G`, with our sign (it is the moment the
/// ground must supply, `dK/dt - gravity moment`). It vanishes at the ZMP `(p, -h)`.
pub fn reaction_moment_about<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
    omega_point: Sagittal<T>,
) -> T {
    let g = chain.gravity;
    let gravity = chain.links.iter().zip(state.links.iter()).fold(
        chain.foot.mass * (chain.foot.com.x - omega_point.x),
        |acc, (link, body)| acc + link.mass * (body.com.x - omega_point.x),
    ) * g;
    inertial_moment_about(chain, state, omega_point) - gravity
}

/// The moment about the ankle joint, paper eq. (2): the ground reaction's moment about the
/// origin, N m (`M_A = reaction_moment_about(0, 0)`).
pub fn ankle_moment<T: Real, const N: usize>(chain: &Chain<T, N>, state: &ChainState<T, N>) -> T {
    reaction_moment_about(chain, state, Sagittal::zeros())
}

/// ZMP from body motion, paper eqs. (3)–(4), m along x:
///
/// `p = [ sum m_i x_i (z_ddot_i + g) - sum m_i (z_i + h) x_ddot_i - sum I_i omega_dot_i ] / F_N`
///
/// Returns `None` when `F_N` is not positive (the foot would lift off: no ZMP exists).
pub fn zmp_from_motion<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
) -> Option<T> {
    let h = chain.foot.ankle_height;
    let reaction = ground_reaction(chain, state);
    if reaction.normal <= T::zero() || !reaction.normal.is_finite() {
        return None;
    }
    // Moment about the point below the ankle on the ground, (0, -h): M(0) = -p F_N there.
    let m = reaction_moment_about(chain, state, Sagittal::new(T::zero(), -h));
    Some(-m / reaction.normal)
}

/// Point P of paper eq. (11): the x where the line of the ground reaction crosses `z = -phi1`,
/// for a ZMP `p` and reaction `(F_T, F_N)`: `delta' = p - (phi1 - h) F_T / F_N`, m.
pub fn point_p<T: Real>(zmp: T, reaction: GroundReaction<T>, phi1: T, ankle_height: T) -> T {
    zmp - (phi1 - ankle_height) * reaction.tangential / reaction.normal
}

/// The ZMP on the ground for a point P at depth `phi1`: the inverse of [`point_p`], m.
pub fn zmp_of_point_p<T: Real>(
    delta_prime: T,
    reaction: GroundReaction<T>,
    phi1: T,
    ankle_height: T,
) -> T {
    delta_prime + (phi1 - ankle_height) * reaction.tangential / reaction.normal
}

/// Rate of change of `K_Psi` from the external forces, N m (paper eq. 12 in our convention):
///
/// `dK_Psi/dt = g sum_i m_i x_i - p F_N + (phi1 - h) F_T = g sum_i m_i x_i - delta' F_N`.
pub fn momentum_rate<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
    zmp: T,
    reaction: GroundReaction<T>,
    phi1: T,
) -> T {
    gravity_moment(chain, state) - zmp * reaction.normal
        + (phi1 - chain.foot.ankle_height) * reaction.tangential
}
