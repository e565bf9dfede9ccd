//! The model-based estimator of the joint state: angles and rates from the encoder counts and
//! the torques commanded, through the chain's dynamics, instead of differencing the counts.
//!
//! Differencing a quantised angle at 1 kHz turns one count into a rate step of
//! `count / dt`, and differencing the linear momentum once more for `F_T` amplifies it again:
//! on the desktop leg these made the ankle torque chatter (tick-to-tick jitter ~170× that of
//! exact sensors). The dynamics already know how the chain moves under the torques applied;
//! the encoders only have to correct the model's drift.
//!
//! ## The filter
//! Each joint is a Kalman filter on `(q_j, q_dot_j)` whose prediction is driven by the model
//! acceleration of the fixed-foot dynamics (`tau = M(q) q_ddot + b(q, q_dot)`,
//! [`crate::dynamics`]) under the torques `tau` of the hold that just ended:
//!
//! ```text
//! q_ddot = M(q^)^-1 (tau - b(q^, q_dot^))                      (at the last estimate)
//! q-     = q^ + dt q_dot^ + dt²/2 q_ddot,    q_dot- = q_dot^ + dt q_ddot     (predict)
//! nu     = q_enc - q-
//! q^     = q- + alpha nu,                    q_dot^ = q_dot- + (beta / dt) nu  (correct)
//! ```
//!
//! The torques `tau` are the ones commanded less the joints' friction, if the configuration
//! gives it ([`JointFriction`], Coulomb and viscous per joint, at the estimated rate): the
//! desktop leg's joints lose 2–4 mN m to dry friction, and without it in the model the rate
//! estimate lagged the swinging knee by enough to miss `K_Psi` by ~4% of its peak with exact
//! encoders.
//!
//! What the model misses (the foot's compliance, a push, friction not given) is a white acceleration
//! error of standard deviation `sigma_a` (rad/s²); the encoder's angle error has standard
//! deviation `sigma_q` (rad; quantisation gives `count / sqrt(12)`). For that model the
//! Kalman gains converge to constants that depend only on the tracking index
//! `Lambda = sigma_a dt² / sigma_q` (Kalata, "The tracking index", IEEE T-AES 20(2), 1984):
//!
//! ```text
//! alpha = -(Lambda² + 8 Lambda - (Lambda + 4) sqrt(Lambda² + 8 Lambda)) / 8
//! beta  =  (Lambda² + 4 Lambda - Lambda sqrt(Lambda² + 8 Lambda)) / 4
//! ```
//!
//! so the tick uses them directly (a steady-state Kalman filter: no covariance to
//! propagate, a few multiplications per joint). The model couples the joints only through
//! the prediction; the corrections are per joint, which is the steady-state filter exactly
//! when the joints' errors are independent.
//!
//! An innovation beyond [`MAX_INNOVATION`], or one that is not finite (a model acceleration
//! that overflowed), restarts the filter from the encoders.
//!
//! `F_T` follows from the same model without differencing: `F_T = dP_x/dt =
//! sum_i m_i x_ddot_i` at the estimate under `q_ddot`
//! ([`linear_momentum_rate`](crate::dynamics::linear_momentum_rate);
//! [`TangentialForce::Model`](crate::TangentialForce::Model)).

use crate::{
    Chain, ChainState, Real,
    any::MAX_LINKS,
    dynamics::{centripetal_momentum_rate, linear_momentum_jacobian, mass_matrix_and_bias_at},
    ldl::Ldl,
    scalar::all_finite,
};
use nalgebra::SVector;

/// The estimator's settings: the noise levels that set its gains. With the `serde` feature
/// every field may be left out, and an empty table (`[estimator]`) turns it on at its
/// defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        default,
        deny_unknown_fields,
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct EstimatorConfig<T> {
    /// Standard deviation of an encoder's angle error `sigma_q`, rad. Default 1e-5 (the
    /// quantisation of a 204,800-count joint encoder, `2 pi / 204800 / sqrt(12)` = 8.9e-6).
    pub angle_noise: T,
    /// Standard deviation of the model's acceleration error `sigma_a`, rad/s². Default 0.1,
    /// which assumes the joints' friction is in the model (`friction`): without it the model
    /// misses ~0.1 rad/s² whenever a joint moves, and ~1 suits better. (Measured on zmp-sim's
    /// `momentum-zero` with the default sensors: the RMS error of `K_Psi` is 2.3% of its peak
    /// at 0.1 with the friction, 11% at 0.1 and 7.1% at 1 without.)
    pub acceleration_noise: T,
    /// The joints' friction in the model, subtracted from the torques commanded. `None`
    /// (default): none. (zmp-sim fills in the joints' declared friction when a scenario
    /// leaves it out; see its controller settings.)
    pub friction: Option<JointFriction<T>>,
}

impl<T: Real> Default for EstimatorConfig<T> {
    fn default() -> Self {
        Self {
            angle_noise: T::lit(1e-5),
            acceleration_noise: T::lit(0.1),
            friction: None,
        }
    }
}

/// The friction torque each joint loses, in the estimator's model: at the joint rate
/// `q_dot_j` (rad/s),
///
/// ```text
/// tau_f,j = c_j q_dot_j / (|q_dot_j| + v_s) + b_j q_dot_j
/// ```
///
/// Coulomb's `c_j sign(q_dot_j)` with its jump smoothed over `|q_dot| ~ v_s` (the model has
/// no stick state; a joint at rest under a torque below `c_j` is left to the encoder
/// correction), plus viscous friction. (Branch-free, one division per joint: a clamp of
/// `q_dot / v_s` costs four compares on a Cortex-M4F, and a square root there is a library
/// call.) Joint 0 (the ankle)
/// first; the entries beyond the chain's joints are ignored. With the `serde` feature a list
/// shorter than [`MAX_LINKS`] leaves the joints after it frictionless.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        default,
        deny_unknown_fields,
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct JointFriction<T> {
    /// Coulomb friction `c_j` per joint, N m (>= 0).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array::padded"))]
    pub coulomb: [T; MAX_LINKS],
    /// Viscous friction `b_j` per joint, N m s/rad (>= 0).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array::padded"))]
    pub viscous: [T; MAX_LINKS],
    /// The rate `v_s` over which the Coulomb term rises from 0 to `c_j` (to `c_j / 2` at
    /// `v_s`, `0.9 c_j` at `9 v_s`), rad/s (> 0).
    /// Default [`DEFAULT_STICTION_RATE`].
    pub stiction_rate: T,
}

/// [`JointFriction::stiction_rate`]'s default, rad/s.
pub const DEFAULT_STICTION_RATE: f64 = 0.002;

impl<T: Real> Default for JointFriction<T> {
    fn default() -> Self {
        Self {
            coulomb: [T::zero(); MAX_LINKS],
            viscous: [T::zero(); MAX_LINKS],
            stiction_rate: T::lit(DEFAULT_STICTION_RATE),
        }
    }
}

impl<T: Real> JointFriction<T> {
    /// The same coefficients in another precision (e.g. the f64 reference for an f32
    /// controller).
    pub fn cast<U: Real>(&self) -> JointFriction<U> {
        let c = |x: T| U::lit(nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN));
        JointFriction {
            coulomb: self.coulomb.map(c),
            viscous: self.viscous.map(c),
            stiction_rate: c(self.stiction_rate),
        }
    }

    /// Every coefficient finite and non-negative, `v_s` finite and positive.
    pub fn is_valid(&self) -> bool {
        let non_negative = |v: &T| v.is_finite() && *v >= T::zero();
        self.coulomb
            .iter()
            .chain(self.viscous.iter())
            .all(non_negative)
            && self.stiction_rate.is_finite()
            && self.stiction_rate > T::zero()
    }
}

/// [`JointFriction`] for the `N` joints of a chain, as the tick uses it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct ChainFriction<T, const N: usize> {
    coulomb: [T; N],
    viscous: [T; N],
    /// `v_s`, rad/s.
    stiction_rate: T,
}

impl<T: Real, const N: usize> ChainFriction<T, N> {
    fn new(f: &JointFriction<T>) -> Self {
        let pick =
            |a: &[T; MAX_LINKS]| core::array::from_fn(|j| a.get(j).copied().unwrap_or(T::zero()));
        Self {
            coulomb: pick(&f.coulomb),
            viscous: pick(&f.viscous),
            stiction_rate: f.stiction_rate,
        }
    }

    /// Adds `tau_f(q_dot)` (see [`JointFriction`]) to `bias`, N m.
    fn add_to(&self, qd: &[T; N], bias: &mut SVector<T, N>) {
        let rows = bias
            .iter_mut()
            .zip(qd)
            .zip(self.coulomb.iter().zip(&self.viscous));
        for ((b, rate), (c, v)) in rows {
            let coulomb = *c / (rate.abs() + self.stiction_rate);
            *b += *rate * (coulomb + *v);
        }
    }
}

impl<T: Real> EstimatorConfig<T> {
    /// Both noise levels positive and finite, and gains finite for the tick `dt` (s).
    pub fn is_valid(&self, dt: T) -> bool {
        let positive = |v: T| v.is_finite() && v > T::zero();
        positive(self.angle_noise)
            && positive(self.acceleration_noise)
            && self.friction.is_none_or(|f| f.is_valid())
            && self
                .gains(dt)
                .is_some_and(|(a, b)| a.is_finite() && b.is_finite())
    }

    /// The tracking index `Lambda = sigma_a dt² / sigma_q` for the tick `dt` (s).
    pub fn tracking_index(&self, dt: T) -> T {
        self.acceleration_noise * dt * dt / self.angle_noise
    }

    /// The steady-state gains `(alpha, beta)` for the tick `dt` (s); `None` if the tracking
    /// index is not positive and finite.
    pub fn gains(&self, dt: T) -> Option<(T, T)> {
        steady_state_gains(self.tracking_index(dt))
    }
}

/// Kalata's steady-state gains `(alpha, beta)` of the position–velocity Kalman filter for
/// the tracking index `lambda` (see the module documentation); `None` unless `lambda` is
/// positive and `lambda² + 8 lambda` finite.
pub fn steady_state_gains<T: Real>(lambda: T) -> Option<(T, T)> {
    let disc = lambda * lambda + T::lit(8.0) * lambda;
    if !(lambda > T::zero() && disc.is_finite()) {
        return None;
    }
    let root = disc.sqrt();
    let alpha = -(disc - (lambda + T::lit(4.0)) * root) / T::lit(8.0);
    let beta = (lambda * lambda + T::lit(4.0) * lambda - lambda * root) / T::lit(4.0);
    Some((alpha, beta))
}

/// The largest innovation `|q_enc - q-|` the filter corrects, rad: a larger one is no noise
/// but a jump (a glitch, a re-homed encoder, a restart), and the filter restarts from the
/// encoders instead of carrying the jump into its rate for many ticks.
pub const MAX_INNOVATION: f64 = 0.5;

/// The estimator's state between ticks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct JointEstimator<T, const N: usize> {
    alpha: T,
    beta_over_dt: T,
    /// The estimate `(q^, q_dot^)`, if the filter has started.
    pub(crate) estimate: Option<([T; N], [T; N])>,
    /// The factor `L D L'` of `M(q^)` (`None` if `M` is not positive definite) and
    /// `b(q^, q_dot^)` at the estimate, for the next prediction and `F_T`: factored once per
    /// tick, solved up to twice. The friction at the estimate's rate is part of `b`.
    model: (Option<Ldl<T, N>>, SVector<T, N>),
    friction: Option<ChainFriction<T, N>>,
}

impl<T: Real, const N: usize> JointEstimator<T, N> {
    /// A filter that has not started, with the gains of `config` at tick `dt` (valid).
    pub(crate) fn new(config: &EstimatorConfig<T>, dt: T) -> Self {
        let (alpha, beta) = config.gains(dt).unwrap_or((T::one(), T::zero()));
        Self {
            alpha,
            beta_over_dt: beta / dt,
            estimate: None,
            model: (None, SVector::zeros()),
            friction: config.friction.as_ref().map(ChainFriction::new),
        }
    }

    /// Forgets the estimate (the next tick starts from the encoders).
    pub(crate) fn reset(&mut self) {
        self.estimate = None;
    }

    /// One tick: the encoder angles `q_enc` and rates `qd_enc` (rad, rad/s; the rates only
    /// start the filter) and the torques of the last hold (`None` if not finite: the
    /// prediction then has no model acceleration). Returns `(q^, q_dot^)`, or `None` (state
    /// reset) if the estimate is not finite.
    pub(crate) fn update(
        &mut self,
        q_enc: &[T; N],
        qd_enc: &[T; N],
        torques: Option<&[T; N]>,
        dt: T,
    ) -> Option<([T; N], [T; N])> {
        let Some((q, qd)) = self.estimate else {
            self.estimate = Some((*q_enc, *qd_enc));
            return Some((*q_enc, *qd_enc));
        };
        let qdd = torques
            .and_then(|tau| self.accelerations(tau))
            .unwrap_or([T::zero(); N]);
        // Predict, and the innovation, per joint.
        let (mut q_new, mut qd_new, mut nu) = ([T::zero(); N], [T::zero(); N], [T::zero(); N]);
        let half_dt2 = T::lit(0.5) * dt * dt;
        let prior = q.iter().zip(qd.iter()).zip(qdd.iter()).zip(q_enc.iter());
        let predicted = q_new.iter_mut().zip(qd_new.iter_mut()).zip(nu.iter_mut());
        for ((((qj, qdj), aj), qe), ((qn, qdn), nj)) in prior.zip(predicted) {
            *qn = *qj + dt * *qdj + half_dt2 * *aj;
            *qdn = *qdj + dt * *aj;
            *nj = *qe - *qn;
        }
        if !nu.iter().all(|n| n.abs() <= T::lit(MAX_INNOVATION)) {
            self.estimate = Some((*q_enc, *qd_enc));
            return Some((*q_enc, *qd_enc));
        }
        // Correct.
        for ((qn, qdn), nj) in q_new.iter_mut().zip(qd_new.iter_mut()).zip(nu.iter()) {
            *qn += self.alpha * *nj;
            *qdn += self.beta_over_dt * *nj;
        }
        let finite = all_finite(q_new.iter().chain(qd_new.iter()).copied());
        if finite {
            self.estimate = Some((q_new, qd_new));
            Some((q_new, qd_new))
        } else {
            self.reset();
            None
        }
    }

    /// The model accelerations `M^-1 (tau - b)` (rad/s²) under the joint torques `tau`
    /// (N m) at the stored model; `None` if `M` is not positive definite. Not checked for
    /// finiteness here: a non-finite acceleration makes the prediction non-finite, which
    /// [`Self::update`] tests once (and restarts).
    pub(crate) fn accelerations(&self, tau: &[T; N]) -> Option<[T; N]> {
        self.solve(SVector::from(*tau) - self.model.1)
    }

    /// `M^-1 rhs` by the stored factor; `None` without a factor. (Each caller tests what it
    /// computes from the result for finiteness, which covers the result's.)
    fn solve(&self, rhs: SVector<T, N>) -> Option<[T; N]> {
        Some(self.model.0.as_ref()?.solve(rhs).into())
    }

    /// `F_T` as an affine function of the ankle torque of the coming hold,
    /// `F_T = f0 + c tau_0` (N, N/(N m)), at the estimate's kinematics `state` (zero
    /// accelerations) with the other joints' torques `torques[1..]` (N m) held from the last
    /// hold: `f0` is `dP_x/dt` under `tau_0 = 0`, `c` the `dP_x/dt` of a unit ankle torque
    /// without bias. The tick solves it together with eq. (6), whose torque depends on `F_T`,
    /// so that the `F_T` it uses is the one its own torque will cause. `None` without a
    /// factor of `M`; not tested for finiteness here (the tick tests each `F_T` it computes
    /// from it, and falls back to zero with `OVERFLOW`).
    ///
    /// With the [`linear_momentum_jacobian`]'s x row `J_x` and the centripetal part `a0_x`
    /// ([`centripetal_momentum_rate`]), `dP_x/dt = a0_x + J_x M^-1 (tau - b)`, and
    /// `J_x M^-1 = w'` with `w = M^-1 J_x'` (`M` is symmetric), so one solve gives both:
    ///
    /// ```text
    /// f0 = a0_x + sum_{j >= 1} w_j tau_j - w . b,      c = w_0
    /// ```
    pub(crate) fn tangential_model(
        &self,
        chain: &Chain<T, N>,
        state: &ChainState<T, N>,
        torques: &[T; N],
    ) -> Option<(T, T)> {
        let jac_x = linear_momentum_jacobian(chain, state).map(|j| j.x);
        let w = self.solve(SVector::from(jac_x))?;
        let mut others = *torques;
        if let Some(t0) = others.first_mut() {
            *t0 = T::zero();
        }
        let centripetal = centripetal_momentum_rate(chain, state).x;
        let driven = w.iter().zip(others.iter()).zip(self.model.1.iter());
        let f0 = driven.fold(centripetal, |acc, ((w, tau), b)| acc + *w * (*tau - *b));
        let c = w.first().copied().unwrap_or(T::zero());
        Some((f0, c))
    }

    /// Stores `M` and `b` at the estimate, from its kinematics `state` (computed with zero
    /// accelerations) and its rates `qd` (rad/s, for the friction), for the next tick's
    /// prediction: `b` holds the friction too, so `M^-1 (tau - b)` is the acceleration under
    /// the torques commanded less the friction.
    pub(crate) fn set_model(&mut self, chain: &Chain<T, N>, state: &ChainState<T, N>, qd: &[T; N]) {
        let (mass, mut bias) = mass_matrix_and_bias_at(chain, state);
        if let Some(f) = &self.friction {
            f.add_to(qd, &mut bias);
        }
        self.model = (Ldl::new(&mass), bias);
    }
}

#[cfg(test)]
#[allow(clippy::expect_used, clippy::indexing_slicing)] // a test fails loudly
mod tests {
    use super::*;
    use crate::{
        JointState, Link, Sagittal,
        dynamics::{forward_dynamics, linear_momentum_rate},
        forward_kinematics,
        reference::DESKTOP_LEG,
    };

    /// `F_T = f0 + c tau_0` of [`JointEstimator::tangential_model`] (one solve with the
    /// `L D L'` factor and the momentum Jacobian) is `dP_x/dt` by `linear_momentum_rate`
    /// under the accelerations of `forward_dynamics` (nalgebra's Cholesky) for the torques
    /// `(tau_0, torques[1..])`, at each state of `cases` and several ankle torques `tau_0`.
    fn model_matches_forward_dynamics<const N: usize>(
        chain: &Chain<f64, N>,
        cases: &[([f64; N], [f64; N], [f64; N])],
    ) {
        let mut e = JointEstimator::new(&EstimatorConfig::default(), 1e-3);
        for (q, qd, torques) in cases {
            let state = forward_kinematics(chain, &JointState::at_rest(*q).with_rates(*qd));
            e.set_model(chain, &state, qd);
            let (f0, c) = e.tangential_model(chain, &state, torques).expect("finite");
            for tau0 in [0.0, 0.8, -1.5] {
                let mut tau = *torques;
                tau[0] = tau0;
                let qdd = forward_dynamics(chain, q, qd, &tau).expect("positive definite");
                let want = linear_momentum_rate(chain, &state, &qdd).x;
                let got = f0 + c * tau0;
                assert!(
                    (got - want).abs() <= 1e-10 * (1.0 + want.abs()),
                    "N = {N}, q = {q:?}, tau0 = {tau0}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn tangential_model_is_the_momentum_rate_of_the_forward_dynamics() {
        model_matches_forward_dynamics(
            &DESKTOP_LEG,
            &[
                ([0.1, -0.3], [0.5, 1.0], [0.3, -0.2]),
                ([-0.4, 0.8], [-1.5, 0.2], [0.0, 0.6]),
                ([0.0, 0.0], [0.0, 0.0], [0.0, 0.0]),
            ],
        );
        // Three links with every COM and joint off the link axes.
        let [shank, thigh] = DESKTOP_LEG.links;
        let link = |l: Link<f64>, com: (f64, f64), joint: (f64, f64)| Link {
            com: Sagittal::new(com.0, com.1),
            joint: Sagittal::new(joint.0, joint.1),
            ..l
        };
        let chain = Chain {
            gravity: DESKTOP_LEG.gravity,
            foot: DESKTOP_LEG.foot,
            links: [
                link(shank, (0.012, 0.09), (0.0, 0.0)),
                link(thigh, (-0.015, 0.11), (0.01, 0.18)),
                link(thigh, (0.02, 0.12), (-0.008, 0.21)),
            ],
        };
        model_matches_forward_dynamics(
            &chain,
            &[
                ([0.2, -0.5, 0.3], [0.4, -1.1, 0.7], [0.1, 0.4, -0.3]),
                ([-0.3, 0.9, -0.6], [-0.8, 0.3, 1.2], [-0.2, 0.0, 0.5]),
            ],
        );
    }
}
