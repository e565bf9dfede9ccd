//! The momentum controller: the ZMP as the actuating signal of a loop on `K_Psi` (Section 4).
//!
//! Where things are: the tick as named stages in `tick.rs` (sense → screen → contact →
//! estimate → reference → law → limit → observe, with the orderings that matter), the paper's
//! law (eq. 14) and the sole and motor limits in `law.rs`, the one declaration of the tick's
//! inputs and outputs in `io.rs` ([`for_tick_outputs!`](crate::for_tick_outputs)), the
//! configuration in `config.rs`, the `F_T` source in `tangential.rs`.
//!
//! Each tick, from the joint encoders (angles, rates) and the four corner force sensors:
//!
//! 1. `K_Psi` (eq. 8) and the gravity moment `G = g sum_i m_i x_i` from the encoders;
//!    `F_N` and the measured centre of pressure from the corner forces.
//! 2. The law (eq. 14 with a gain `k` in 1/s, our sign convention):
//!    `delta'_law = (G + k (K_Psi - K_ref)) / F_N`, so that `dK_Psi/dt = G - F_N delta'`
//!    (eq. 12) becomes `dK_Psi/dt = k (K_ref - K_Psi)` (eq. 15). Because the torque is held
//!    for a tick `dt`, `G` is taken at the middle of the hold, `G + g P_x dt / 2`
//!    (`P_x = sum_i m_i x_dot_i`, the rate at which gravity's moment drifts).
//! 3. The ZMP this asks for on the ground, `p = delta' + (phi1 - h) F_T / F_N`, is clamped into
//!    the sole less a margin (a ZMP outside the sole does not exist: the foot would tip), and
//!    `delta'` recomputed from the clamped `p`.
//! 4. The ankle torque `tau = m_0 g x_0 - phi1 F_T - F_N delta'` (eq. 6 with `phi1` for `h`),
//!    saturated at the torque limit.
//!
//! ## The tangential force `F_T`
//! The corner sensors measure only normal forces, but `F_T` enters wherever `phi1 != 0`.
//! [`TangentialForce::MomentumDerivative`] (the default) estimates it as the time derivative of
//! the chain's linear momentum `P_x = sum_i m_i x_dot_i` from the encoders (`F_T = dP_x/dt`,
//! Newton), by differencing at the tick rate through a first-order low-pass filter.
//! [`TangentialForce::Zero`] takes the quasi-static `F_T = 0`.
//!
//! ## Beyond the paper's law (each optional, off by default)
//! - [`posture`](crate::posture): `K_ref` from the lean, so the leg does not creep.
//! - [`estimator`](crate::estimator): the joint state from the dynamics and the encoder counts,
//!   and `F_T` from the model ([`TangentialForce::Model`]), instead of differenced counts.
//! - [`observer`](crate::observer): the unmodelled moment `d` (friction, the foot's
//!   compliance) estimated from the momentum balance and cancelled:
//!   `delta'_law = (G + d^ + k (K_Psi - K_ref)) / F_N`.
//!
//! - [`faults`](crate::faults): sensor-fault detection; a cell not believed is replaced by
//!   its partner, a jumping or stale encoder corrected, a dropped tick answered with the last
//!   output.
//!
//! With the first three the tick is: estimate `(q, q_dot)`; `K_Psi`, `G`, `P_x`, `F_T` at the
//! estimate; `K_ref` from the posture loop; `d^` from the observer; the law as above; then the
//! clamp and saturation as for the paper's law, and the observer records the rate the
//! commanded torque implies.
//!
//! ## Safe output
//! When the foot is unloaded (`F_N` below the minimum), an input is not finite, or finite but
//! extreme inputs overflow, the law is not applied: the ankle torque is **zero** (the motor
//! lets go, so an airborne foot is not spun and a standing foot's ZMP settles under the
//! ankle), every output is finite, and the status says why. The filter state is kept across
//! such ticks only while the encoders stay valid.
//!
//! Every output is either the honest value or a substituted **zero**, and a zero is
//! substituted only with a flag that says why:
//!
//! | output | zero when |
//! |---|---|
//! | `momentum`, `gravity_moment` | `INVALID_JOINT` (a non-finite angle or rate), or `OVERFLOW` if it is not finite from finite encoders (rates near `MAX`, an angle sum beyond `MAX`) |
//! | `tangential_force` | `INVALID_JOINT`, or `OVERFLOW` if `P_x`, its difference quotient or the filter is not finite (the filter restarts) |
//! | `normal_force`, `cop_x`, `cop_y` | `INVALID_FORCE` (a non-finite cell reading), or `OVERFLOW` if finite readings overflow in the calibration, in `F_N` or in the moments; `cop_*` also when `UNLOADED` (`normal_force` then is the small measured total) |
//! | `ankle_torque`, `delta_prime_law`, `delta_prime`, `zmp_command` | the law is not applied (any flag of [`Status::INVALID`] or `UNLOADED`), or `OVERFLOW` if one of them is not finite |
//! | `momentum_reference` | `INVALID_JOINT` or `INVALID_REFERENCE`, or `OVERFLOW` if the posture term is not finite |
//! | `disturbance` | no observer, the law not applied (the observer restarts), or `OVERFLOW` if the estimate is not finite (it restarts) |
//!
//! A non-finite entry of `torques` sets `INVALID_TORQUE`: the estimator predicts without
//! the model acceleration that tick (the law is still applied). If the estimate itself is not
//! finite, it restarts from the encoders (`OVERFLOW`).

mod config;
mod io;
mod law;
mod tangential;
mod tick;

pub use config::{ConfigError, ControllerConfig, ControllerSettings};
pub use io::{OutputSpec, TICK_OUTPUTS, TickInput, TickOutput};
pub use tangential::TangentialForce;

use config::validate_config;
use tangential::TangentialEstimate;

use crate::{
    Chain, JointState, Real, Status, cop::unloaded_below, estimator::JointEstimator,
    faults::FaultDetector, forward_kinematics, observer::DisturbanceObserver,
};

/// The state the controller carries from tick to tick: the `F_T` filter, the estimator's
/// joint state and the observer's. Read it with [`MomentumController::filter_state`] and
/// restore it with [`MomentumController::set_filter_state`] to move a running controller
/// (e.g. pickling it). The estimator's model (`M`, `b`) is not part of it: it is recomputed
/// from the joint estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        deny_unknown_fields,
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct FilterState<T, const N: usize> {
    /// `P_x` of the previous valid tick, kg m/s (`None` right after power-up or a gap).
    pub previous_momentum: Option<T>,
    /// The filtered `F_T`, N.
    pub tangential_force: T,
    /// The estimator's `(q^, q_dot^)` (rad, rad/s), if it has started.
    #[cfg_attr(feature = "serde", serde(default))]
    pub joint_estimate: Option<JointEstimate<T, N>>,
    /// The observer's last `(K, r)` (N m s, N m), if the last tick applied the law.
    #[cfg_attr(feature = "serde", serde(default))]
    pub observer_previous: Option<(T, T)>,
    /// The observer's estimate `d^`, N m.
    #[cfg_attr(feature = "serde", serde(default = "zero"))]
    pub disturbance: T,
}

#[cfg(feature = "serde")]
fn zero<T: Real>() -> T {
    T::zero()
}

/// The estimator's joint state, part of [`FilterState`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        deny_unknown_fields,
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct JointEstimate<T, const N: usize> {
    /// Estimated angles, rad.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub q: [T; N],
    /// Estimated rates, rad/s.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub qd: [T; N],
}

/// The momentum controller for a chain of `N` links above the foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MomentumController<T, const N: usize> {
    chain: Chain<T, N>,
    config: ControllerConfig<T>,
    inv_dt: T,
    tangential: TangentialEstimate<T>,
    estimator: Option<JointEstimator<T, N>>,
    observer: Option<(DisturbanceObserver<T>, T)>,
    faults: Option<FaultDetector<T, N>>,
    /// The joint state the last tick used, `(q, q_dot)` (rad, rad/s).
    joints: ([T; N], [T; N]),
    derived: Derived<T>,
}

/// What the tick needs of the model and the configuration that does not change between
/// ticks, computed once in [`MomentumController::new`] and
/// [`MomentumController::set_config`] (the same expressions the tick would evaluate, so the
/// same bits).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Derived<T> {
    /// The foot's own gravity moment about the ankle, `m_0 g x_0`, N m (eq. 6).
    foot_moment: T,
    /// The ZMP range the law may ask for, heel + margin to toe - margin, m.
    zmp_range: (T, T),
    /// The chain's total mass `M`, kg (the posture loop's).
    total_mass: T,
    /// The posture loop's rate `lambda` for the gain in force, 1/s (0 without the loop).
    posture_rate: T,
    /// `g dt / 2`, m/s: the drift of gravity's moment over half a hold is this times `P_x`.
    half_hold_gravity: T,
    /// `phi1 - h`, m: the depth of `Psi` below the sole, which `F_T` acts over.
    psi_below_sole: T,
    /// The normal force below which the foot is unloaded, N: the configuration's minimum, at
    /// least the smallest normal number.
    unloaded_below: T,
}

impl<T: Real> Derived<T> {
    fn new<const N: usize>(chain: &Chain<T, N>, config: &ControllerConfig<T>) -> Self {
        let sole = &chain.foot.sole;
        Self {
            foot_moment: chain.foot.mass * chain.gravity * chain.foot.com.x,
            zmp_range: (
                sole.heel + config.sole_margin,
                sole.toe - config.sole_margin,
            ),
            total_mass: chain.total_mass(),
            posture_rate: config
                .posture
                .map_or(T::zero(), |p| p.rate_for(config.gain)),
            half_hold_gravity: chain.gravity * config.dt * T::lit(0.5),
            psi_below_sole: config.phi1 - chain.foot.ankle_height,
            unloaded_below: unloaded_below(config.min_normal_force),
        }
    }
}

fn finite_all<T: Real>(values: &[T]) -> bool {
    crate::scalar::all_finite(values.iter().copied())
}

impl<T: Real, const N: usize> MomentumController<T, N> {
    /// A controller for `chain` with `config`, both validated.
    pub fn new(chain: Chain<T, N>, config: ControllerConfig<T>) -> Result<Self, ConfigError> {
        chain.validate().map_err(ConfigError::Model)?;
        validate_config(&chain, &config)?;
        let mut ctl = Self {
            chain,
            inv_dt: T::one() / config.dt,
            tangential: TangentialEstimate::new(config.tangential_force, config.dt),
            estimator: None,
            observer: None,
            faults: None,
            joints: ([T::zero(); N], [T::zero(); N]),
            derived: Derived::new(&chain, &config),
            config,
        };
        ctl.reset();
        Ok(ctl)
    }

    /// The model the controller uses.
    pub fn chain(&self) -> &Chain<T, N> {
        &self.chain
    }

    /// The configuration in force.
    pub fn config(&self) -> &ControllerConfig<T> {
        &self.config
    }

    /// Replaces the configuration (gain, phi1, limits, additions...) between ticks. On error
    /// the old one stays in force. Each filter keeps its state unless its own settings or the
    /// tick period changed (then it restarts, as after power-up).
    pub fn set_config(&mut self, config: ControllerConfig<T>) -> Result<(), ConfigError> {
        validate_config(&self.chain, &config)?;
        let old = self.config;
        let dt_changed = config.dt != old.dt;
        self.inv_dt = T::one() / config.dt;
        self.config = config;
        self.derived = Derived::new(&self.chain, &config);
        if config.tangential_force != old.tangential_force || dt_changed {
            self.tangential = TangentialEstimate::new(config.tangential_force, config.dt);
        }
        if config.estimator != old.estimator || dt_changed {
            self.estimator = config.estimator.map(|e| JointEstimator::new(&e, config.dt));
        }
        if config.fault_detection != old.fault_detection || dt_changed {
            self.faults = self.fresh_faults();
        }
        match (config.observer, self.observer.as_mut()) {
            (Some(o), Some((_, a))) if o == old.observer.unwrap_or(o) && !dt_changed => {
                *a = o.coefficient(config.gain, config.dt);
            }
            (o, _) => self.observer = o.map(|o| self.fresh_observer(&o)),
        }
        Ok(())
    }

    fn fresh_observer(
        &self,
        o: &crate::observer::ObserverConfig<T>,
    ) -> (DisturbanceObserver<T>, T) {
        (
            DisturbanceObserver::new(),
            o.coefficient(self.config.gain, self.config.dt),
        )
    }

    /// A fault detector for the configuration (validated, so the corners pair up).
    fn fresh_faults(&self) -> Option<FaultDetector<T, N>> {
        let cfg = &self.config;
        cfg.fault_detection
            .and_then(|f| FaultDetector::new(&self.chain, &f, cfg.dt))
    }

    /// The joint angles (rad) and rates (rad/s) the last tick used: the encoders' readings
    /// after fault detection (a jump absorbed, a stale count dead-reckoned) and the
    /// estimator, if on. A host's joint servos can read them instead of the raw encoders, so
    /// a sensor fault does not reach them either. Zero before the first valid tick.
    pub fn joint_state(&self) -> ([T; N], [T; N]) {
        self.joints
    }

    /// The state carried between ticks. (The fault detector's is not part of it: after
    /// [`Self::set_filter_state`] it starts afresh and judges each sensor again within
    /// its `stale_time`.)
    pub fn filter_state(&self) -> FilterState<T, N> {
        let observer = self.observer.map(|(o, _)| o);
        FilterState {
            previous_momentum: self.tangential.previous,
            tangential_force: self.tangential.value,
            joint_estimate: self
                .estimator
                .and_then(|e| e.estimate)
                .map(|(q, qd)| JointEstimate { q, qd }),
            observer_previous: observer.and_then(|o| o.previous),
            disturbance: observer.map_or(T::zero(), |o| o.estimate),
        }
    }

    /// Restores a state read with [`Self::filter_state`]. A non-finite value resets every
    /// filter instead, as after power-up; the parts of the state for an addition that is off
    /// are ignored.
    pub fn set_filter_state(&mut self, state: FilterState<T, N>) {
        let estimate_finite = state
            .joint_estimate
            .is_none_or(|e| finite_all(&e.q) && finite_all(&e.qd));
        let finite = state.tangential_force.is_finite()
            && state.previous_momentum.is_none_or(|p| p.is_finite())
            && estimate_finite
            && state
                .observer_previous
                .is_none_or(|(k, r)| k.is_finite() && r.is_finite())
            && state.disturbance.is_finite();
        self.reset();
        if !finite {
            return;
        }
        self.tangential.previous = state.previous_momentum;
        self.tangential.value = state.tangential_force;
        if let (Some(e), Some(JointEstimate { q, qd })) =
            (self.estimator.as_mut(), state.joint_estimate)
        {
            let kinematics =
                forward_kinematics(&self.chain, &JointState::at_rest(q).with_rates(qd));
            e.estimate = Some((q, qd));
            e.set_model(&self.chain, &kinematics, &qd);
        }
        if let Some((o, _)) = self.observer.as_mut() {
            o.previous = state.observer_previous;
            o.estimate = state.disturbance;
        }
    }

    /// Forgets every filter's state, as after power-up.
    pub fn reset(&mut self) {
        let cfg = self.config;
        self.tangential = TangentialEstimate::new(cfg.tangential_force, cfg.dt);
        self.estimator = cfg.estimator.map(|e| JointEstimator::new(&e, cfg.dt));
        self.observer = cfg.observer.map(|o| self.fresh_observer(&o));
        self.faults = self.fresh_faults();
    }

    /// Forgets what depends on the motion (after invalid encoders).
    fn forget_motion(&mut self) {
        self.tangential.previous = None;
        if let Some(e) = self.estimator.as_mut() {
            e.reset();
        }
        if let Some((o, _)) = self.observer.as_mut() {
            *o = DisturbanceObserver::new();
        }
        if let Some(d) = self.faults.as_mut() {
            d.forget_motion();
        }
    }

    /// One control tick (see the module documentation). Never panics, never allocates; every
    /// output is finite.
    pub fn tick(&mut self, input: &TickInput<T, N>) -> TickOutput<T> {
        if let Some(d) = self.faults.as_mut()
            && d.repeated(input)
            && let Some(mut held) = d.held
        {
            held.status.insert(Status::INPUT_REPEATED);
            return held;
        }
        let out = self.compute(input);
        if let Some(d) = self.faults.as_mut() {
            d.held = Some(out);
        }
        out
    }
}
