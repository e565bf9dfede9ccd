//! The paper's law and what the sole and the motor allow of it: [`momentum_law`] (eq. 14)
//! and [`limit`] (eqs. 5–7 through the point P).

use super::Derived;
use crate::{Real, Status, ankle::ankle_torque_for_point_p_with, reaction::GroundReaction};

/// The ZMP and the torque that realise the law within the sole and the motor (stage `limit`).
pub(super) struct Limited<T> {
    /// `F_T` as the law used it, N.
    pub tangential: T,
    /// Point P after the sole clamp, `delta'`, m.
    pub delta: T,
    /// The ankle torque after saturation, N m.
    pub torque: T,
    /// The ZMP the saturated torque puts on the ground, m.
    pub zmp_command: T,
}

/// **The paper's law, eq. (14)** in our convention (CONVENTIONS.md): the point P on the line
/// `z = -phi1` through which the ground reaction must act so that `dK_Psi/dt = G - F_N delta'`
/// (eq. 12) becomes `dK_Psi/dt = k (K_ref - K_Psi)` (eq. 15):
///
/// ```text
///     delta' = ( G + k (K_Psi - K_ref) ) / F_N
/// ```
///
/// `gravity` is `G` as the tick takes it (its mean over the hold, plus the observer's `d^` if
/// on), `gain` is `k` (1/s), and `inv_normal` is `1 / F_N` (1/N): the tick divides once, and
/// multiplies here and in [`limit`], so no division sits on the path from the encoders to the
/// torque (a product may differ from the quotient in the last bit).
#[inline]
pub(super) fn momentum_law<T: Real>(
    gravity: T,
    gain: T,
    momentum: T,
    momentum_reference: T,
    inv_normal: T,
) -> T {
    (gravity + gain * (momentum - momentum_reference)) * inv_normal
}

/// `value` clamped into `[lo, hi]`, with `flag` set in `status` if it was outside.
#[inline]
fn clamp_flagged<T: Real>(value: T, lo: T, hi: T, flag: Status, status: &mut Status) -> T {
    if value < lo {
        status.insert(flag);
        lo
    } else if value > hi {
        status.insert(flag);
        hi
    } else {
        value
    }
}

/// Stage **limit** (eqs. 5–7 through P): the ZMP the law asks for on the ground,
/// `p = delta' + (phi1 - h) F_T / F_N`, clamped into the sole less its margin (a ZMP outside
/// the sole does not exist: the foot would tip), `delta'` again from the clamped `p`, the
/// ankle torque `tau = m_0 g x_0 - phi1 F_T - F_N delta'` (eq. 6 with `phi1` for `h`) and its
/// saturation, with the ZMP the saturated torque produces, `p + (tau_raw - tau) / F_N`.
///
/// With [`TangentialForce::Model`](super::TangentialForce::Model) (`F_T = f0 + c tau`), `F_T` is first re-solved at the law's
/// point: `tau = (m_0 g x_0 - phi1 f0 - F_N delta') / (1 + phi1 c)`.
#[allow(clippy::too_many_arguments)] // the law's symbols, each named once
#[inline]
pub(super) fn limit<T: Real>(
    delta_law: T,
    normal: T,
    inv_normal: T,
    tangential: T,
    tangential_model: Option<(T, T)>,
    phi1: T,
    torque_limit: T,
    derived: &Derived<T>,
    status: &mut Status,
) -> Limited<T> {
    let foot_moment = derived.foot_moment;
    let tangential = match tangential_model {
        Some((f0, c)) => {
            let torque = (foot_moment - phi1 * f0 - normal * delta_law) / (T::one() + phi1 * c);
            let ft = f0 + c * torque;
            if ft.is_finite() { ft } else { tangential }
        }
        None => tangential,
    };
    let reaction = GroundReaction { tangential, normal };
    let shift = derived.psi_below_sole * tangential * inv_normal;
    let (lo, hi) = derived.zmp_range;
    // Each clamp flags itself from its own comparisons (a NaN passes unflagged: the
    // finiteness test of the tick then withholds the law).
    let zmp = clamp_flagged(delta_law + shift, lo, hi, Status::CLAMPED, status);
    let delta = zmp - shift;
    let raw_torque = ankle_torque_for_point_p_with(foot_moment, reaction, delta, phi1);
    // The excess is zero unless saturated, and `zmp + 0 (1 / F_N)` is `zmp + 0`: the
    // product is skipped in the common tick, to the same bits.
    let (torque, zmp_command) = if raw_torque < -torque_limit {
        status.insert(Status::SATURATED);
        (
            -torque_limit,
            zmp + (raw_torque - -torque_limit) * inv_normal,
        )
    } else if raw_torque > torque_limit {
        status.insert(Status::SATURATED);
        (torque_limit, zmp + (raw_torque - torque_limit) * inv_normal)
    } else {
        (raw_torque, zmp + T::zero())
    };
    Limited {
        tangential,
        delta,
        torque,
        zmp_command,
    }
}
