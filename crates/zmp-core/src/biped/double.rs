//! Double support: the net centre of pressure of the eight cells, the law on the net ZMP, and
//! the two ankle torques that realise it.
//!
//! Everything is in the frame of the chain from the **reference foot** `s` (the foot the
//! sequencer names: [`crate::biped::sequencer`]): its ankle is the origin, the ground is
//! `z = -h_s`, and `K` is about its `Psi = (0, -phi1)`. Foot `j`'s ankle is at `x = a_j`
//! (`a_s = 0`; the other from the chain's kinematics), its cells at `a_j + x_jk`.
//!
//! **The law.** With both feet flat and still, Newton–Euler about `Psi` for the whole robot,
//! each foot's reaction `(F_Tj, F_Nj)` at its CoP `(a_j + p_j, -h_s)`:
//!
//! ```text
//! dK_Psi/dt = G + sum_j [ (phi1 - h_s) F_Tj - (a_j + p_j) F_Nj ] = G - p F_N + (phi1 - h_s) F_T
//! ```
//!
//! with `F_N = sum_j F_Nj`, `F_T = sum_j F_Tj` and `p = sum_j F_Nj (a_j + p_j) / F_N` the net
//! CoP: eq. 12 of one foot, with the net CoP for the ZMP. So the law is eqs. 13–14 unchanged:
//! `delta' = (G + k (K - K_ref)) / F_N`, the net ZMP `p = delta' + (phi1 - h_s) F_T / F_N`.
//!
//! **The split.** Eq. 5 per foot, in its own frame (`p_j` from its ankle):
//! `tau_j = m_0j g x_0j - h_j F_Tj - F_Nj p_j`. The loads `F_Nj` are measured, not chosen: the
//! net CoP is `p = abar + sum_j w_j p_j` with the shares `w_j = F_Nj / F_N` and
//! `abar = sum_j w_j a_j`, so whatever the torques, `p - abar` is a convex combination of the
//! local CoPs and lies in the sole. We give every loaded foot the **same** local CoP
//! `p_j = p - abar`: it realises `p` exactly, it keeps every foot as far from its edges as any
//! split can (the least margin of a convex combination is largest when all are equal), and
//! friction is taken as shared like the load, `F_Tj = w_j F_T`. Then
//!
//! ```text
//! tau_j = m_0j g x_0j - w_j [ h_j F_T + F_N (p - abar) ]
//!       = m_0j g x_0j - w_j [ phi1 F_T + F_N (delta' - abar) ]       (h_j = h_s)
//! ```
//!
//! each foot takes its share `w_j` of the moment; with one foot (`w = 1`, `abar = 0`) it is
//! eq. 6 through P. An unloaded foot (below `min_foot_force`) has `w_j = 0` and torque 0 (its
//! ankle is the swing servo's), and the other takes it all.

use crate::biped::model::{Biped, Side};
use crate::{ConfigError, Foot, Real, Status, scalar::all_finite};

/// The net centre of pressure of both feet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NetCop<T> {
    /// x of the net centre of pressure in the reference foot's frame, m.
    pub x: T,
    /// The total normal force of the eight cells `F_N`, N.
    pub normal_force: T,
    /// Each foot's normal force `F_Nj` (`[left, right]`), N.
    pub foot_force: [T; 2],
}

/// What the eight cells say.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NetCopReading<T> {
    /// The robot stands: a net centre of pressure exists.
    Loaded(NetCop<T>),
    /// The total normal force (N, finite) is below the minimum.
    Unloaded {
        /// The total normal force, N.
        normal_force: T,
    },
    /// A force or a position was NaN or infinite, or a sum overflowed.
    Invalid,
}

/// The net centre of pressure of the eight cells (Section 3 of the paper over both feet):
///
/// ```text
/// F_N = sum_j sum_k f_jk        p = sum_j sum_k f_jk (a_j + x_jk) / F_N
/// ```
///
/// `feet`, `ankle_x` (each ankle's x in the reference foot's frame, m) and `forces`
/// (calibrated, N) are indexed `[left, right]`. Negative forces count as zero; below
/// `min_normal_force` (N) the reading is unloaded, never a division by ~0.
pub fn net_center_of_pressure<T: Real>(
    feet: [&Foot<T>; 2],
    ankle_x: [T; 2],
    forces: &[[T; 4]; 2],
    min_normal_force: T,
) -> NetCopReading<T> {
    let finite = forces.iter().all(|f| all_finite(*f)) && all_finite(ankle_x);
    if !finite {
        return NetCopReading::Invalid;
    }
    let (mut total, mut moment) = (T::zero(), T::zero());
    let mut foot_force = [T::zero(); 2];
    let per_foot = feet.iter().zip(ankle_x.iter()).zip(forces.iter());
    for (((foot, &a), cells), out) in per_foot.zip(foot_force.iter_mut()) {
        for (&f, c) in cells.iter().zip(foot.corners.iter()) {
            let f = if f < T::zero() { T::zero() } else { f };
            *out += f;
            moment += f * (a + c.x);
        }
        total += *out;
    }
    if !all_finite([total, moment]) {
        return NetCopReading::Invalid;
    }
    if !(total >= min_normal_force && total > T::zero()) {
        return NetCopReading::Unloaded {
            normal_force: total,
        };
    }
    let x = moment / total;
    if !x.is_finite() {
        return NetCopReading::Invalid;
    }
    NetCopReading::Loaded(NetCop {
        x,
        normal_force: total,
        foot_force,
    })
}

/// The law's settings in double support (those of the single-foot law, and the load below
/// which a foot counts as off the ground).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct DoubleSupportConfig<T> {
    /// The gain `k` of eq. 15, 1/s (≥ 0).
    pub gain: T,
    /// The depth `phi1` of `Psi` below the reference ankle, m.
    pub phi1: T,
    /// Margin kept from the heel and toe of each loaded sole, m.
    pub sole_margin: T,
    /// Each ankle's torque limit, N m.
    pub torque_limit: T,
    /// Total normal force below which the robot counts as unloaded (no torque), N.
    pub min_normal_force: T,
    /// A foot's normal force below which it counts as off the ground (share 0), N.
    pub min_foot_force: T,
}

impl<T: Real> DoubleSupportConfig<T> {
    /// Checks every value, with the error kinds of the single-foot law's configuration: the
    /// gain `k >= 0`, `phi1` finite, the margin `>= 0` and leaving room on both soles, the
    /// torque limit and both minimum forces `> 0`.
    pub fn validate(&self, biped: &Biped<T>) -> Result<(), ConfigError> {
        if !(self.gain.is_finite() && self.gain >= T::zero()) {
            return Err(ConfigError::Gain);
        }
        if !self.phi1.is_finite() {
            return Err(ConfigError::Phi1);
        }
        let room = biped
            .legs
            .iter()
            .all(|leg| self.sole_margin * T::lit(2.0) < leg.foot.sole.length());
        if !(self.sole_margin.is_finite() && self.sole_margin >= T::zero() && room) {
            return Err(ConfigError::SoleMargin);
        }
        if !(self.torque_limit.is_finite() && self.torque_limit > T::zero()) {
            return Err(ConfigError::TorqueLimit);
        }
        let positive = |v: T| v.is_finite() && v > T::zero();
        if !(positive(self.min_normal_force) && positive(self.min_foot_force)) {
            return Err(ConfigError::MinNormalForce);
        }
        Ok(())
    }
}

/// One tick's inputs of the double-support law, in the reference foot's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubleSupportInput<T> {
    /// `K` about the reference foot's `Psi`, from its chain (eq. 8), N m s.
    pub momentum: T,
    /// `K_ref`, N m s.
    pub momentum_ref: T,
    /// `G = g sum m_i x_i` over the seven bodies, about the reference ankle's z axis, N m
    /// (with the hold correction `g P_x dt / 2` added if wanted, as the single-foot tick).
    pub gravity_moment: T,
    /// The total tangential force `F_T` (`dP_x/dt`), N.
    pub tangential_force: T,
    /// Each ankle's x in the reference frame (`[left, right]`, the reference one 0), m.
    pub ankle_x: [T; 2],
    /// The calibrated cells of each foot (`[left, right]`), N.
    pub forces: [[T; 4]; 2],
}

/// One tick's outputs of the double-support law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubleSupportOutput<T> {
    /// Each ankle's torque of the foot on its shank about +y (`[left, right]`, the sign of
    /// the single-foot law's `ankle_torque`; the URDF motor torque is its negative), N m.
    pub ankle_torques: [T; 2],
    /// `delta'` as the law asks (eq. 14 with gain `k`), m.
    pub delta_prime_law: T,
    /// The net ZMP the torques produce (after clamp and saturation, eq. 5 per foot), m.
    pub zmp_command: T,
    /// The measured net CoP of the eight cells, m (0 when there is none).
    pub cop_x: T,
    /// The total normal force, N.
    pub normal_force: T,
    /// Each foot's share of the load `w_j` (`[left, right]`, 0 for an unloaded foot).
    pub share: [T; 2],
    /// What happened (`CLAMPED`, `SATURATED`, `UNLOADED`, `INVALID_*`, `OVERFLOW`).
    pub status: Status,
}

impl<T: Real> DoubleSupportOutput<T> {
    fn safe(status: Status, cop_x: T, normal_force: T) -> Self {
        Self {
            ankle_torques: [T::zero(); 2],
            delta_prime_law: T::zero(),
            zmp_command: T::zero(),
            cop_x,
            normal_force,
            share: [T::zero(); 2],
            status,
        }
    }
}

/// The momentum law on two feet (the module's derivation): `delta'` from eq. 14 with the
/// eight cells' `F_N`, the net ZMP clamped so that the common local CoP stays inside every
/// loaded sole less the margin, and the ankle torques split by each foot's share of the load
/// (eq. 5 per foot), each saturated at the limit. `reference` is the foot whose chain gave
/// `momentum` and `gravity_moment`. Any non-finite input or intermediate gives zero torques
/// and a flag; it never panics.
pub fn double_support_law<T: Real>(
    biped: &Biped<T>,
    reference: Side,
    config: &DoubleSupportConfig<T>,
    input: &DoubleSupportInput<T>,
) -> DoubleSupportOutput<T> {
    let zero = T::zero();
    let mut status = Status::OK;
    let joints = [input.momentum, input.gravity_moment, input.tangential_force];
    if !all_finite(joints) || !all_finite(input.ankle_x) {
        status.insert(Status::INVALID_JOINT);
    }
    if !input.momentum_ref.is_finite() {
        status.insert(Status::INVALID_REFERENCE);
    }
    let feet = Side::BOTH.map(|side| &biped.leg(side).foot);
    let net =
        match net_center_of_pressure(feet, input.ankle_x, &input.forces, config.min_normal_force) {
            NetCopReading::Loaded(net) => net,
            NetCopReading::Unloaded { normal_force } => {
                status.insert(Status::UNLOADED);
                return DoubleSupportOutput::safe(status, zero, normal_force);
            }
            NetCopReading::Invalid => {
                if !input.forces.iter().all(|f| all_finite(*f)) {
                    status.insert(Status::INVALID_FORCE);
                } else if status.is_ok() {
                    status.insert(Status::OVERFLOW);
                }
                return DoubleSupportOutput::safe(status, zero, zero);
            }
        };
    if !status.is_ok() {
        return DoubleSupportOutput::safe(status, net.x, net.normal_force);
    }
    // The shares of the loaded feet, and the load-weighted ankle position `abar`.
    let loaded = net.foot_force.map(|f| f >= config.min_foot_force);
    let carried = net
        .foot_force
        .iter()
        .zip(loaded.iter())
        .fold(zero, |acc, (&f, &on)| if on { acc + f } else { acc });
    if carried <= zero {
        status.insert(Status::UNLOADED);
        return DoubleSupportOutput::safe(status, net.x, net.normal_force);
    }
    let mut share = [zero; 2];
    for ((w, &f), &on) in share
        .iter_mut()
        .zip(net.foot_force.iter())
        .zip(loaded.iter())
    {
        if on {
            *w = f / carried;
        }
    }
    let abar = share
        .iter()
        .zip(input.ankle_x.iter())
        .fold(zero, |acc, (&w, &a)| acc + w * a);
    // Eq. 14 with gain k, and the net ZMP on the reference foot's ground.
    let f_n = net.normal_force;
    let f_t = input.tangential_force;
    let h_s = biped.leg(reference).foot.ankle_height;
    let delta_prime_law =
        (input.gravity_moment + config.gain * (input.momentum - input.momentum_ref)) / f_n;
    let zmp_law = delta_prime_law + (config.phi1 - h_s) * f_t / f_n;
    // The common local CoP, inside every loaded sole less the margin.
    let (mut lo, mut hi) = (
        T::min_value().unwrap_or(zero),
        T::max_value().unwrap_or(zero),
    );
    for (foot, &on) in feet.iter().zip(loaded.iter()) {
        if on {
            lo = lo.max(foot.sole.heel + config.sole_margin);
            hi = hi.min(foot.sole.toe - config.sole_margin);
        }
    }
    if lo > hi {
        let mid = (lo + hi) * T::lit(0.5);
        (lo, hi) = (mid, mid);
    }
    let wanted = zmp_law - abar;
    let local = if wanted < lo {
        lo
    } else if wanted > hi {
        hi
    } else {
        wanted
    };
    if local != wanted {
        status.insert(Status::CLAMPED);
    }
    // Eq. 5 per foot with the common local CoP, saturated; then the net ZMP they produce.
    let g = biped.gravity;
    let mut ankle_torques = [zero; 2];
    let mut produced = zero;
    for ((tau, foot), (&w, &a)) in ankle_torques
        .iter_mut()
        .zip(feet.iter())
        .zip(share.iter().zip(input.ankle_x.iter()))
    {
        if w <= zero {
            continue;
        }
        let own = foot.mass * g * foot.com.x;
        let want = own - w * (foot.ankle_height * f_t + f_n * local);
        let limit = config.torque_limit;
        *tau = if want > limit {
            limit
        } else if want < -limit {
            -limit
        } else {
            want
        };
        if *tau != want {
            status.insert(Status::SATURATED);
        }
        let p_j = (own - w * foot.ankle_height * f_t - *tau) / (w * f_n);
        produced += w * (a + p_j);
    }
    let out = DoubleSupportOutput {
        ankle_torques,
        delta_prime_law,
        zmp_command: produced,
        cop_x: net.x,
        normal_force: f_n,
        share,
        status,
    };
    let values = [
        ankle_torques[0],
        ankle_torques[1],
        delta_prime_law,
        produced,
        share[0],
        share[1],
    ];
    if all_finite(values) {
        out
    } else {
        DoubleSupportOutput::safe(status | Status::OVERFLOW, net.x, f_n)
    }
}
