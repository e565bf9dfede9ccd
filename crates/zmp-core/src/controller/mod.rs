//! The momentum controller: the ZMP as the actuating signal of a loop on `K_Psi` (Section 4).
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
mod tangential;

pub use config::{ConfigError, ControllerConfig, ControllerSettings};
pub use io::{TickInput, TickOutput};
pub use tangential::TangentialForce;

use config::validate_config;
use tangential::TangentialEstimate;

use crate::{
    CenterOfPressure, Chain, CopReading, JointState, Real, Status,
    ankle::ankle_torque_for_point_p_with,
    cop::{calibrated_center_of_pressure, unloaded_below},
    estimator::JointEstimator,
    faults::FaultDetector,
    forward_kinematics,
    momentum::{angular_momentum_psi, gravity_moment, linear_momentum},
    observer::DisturbanceObserver,
    posture::posture_reference,
    reaction::GroundReaction,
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

/// `value` if finite; otherwise zero, with [`Status::OVERFLOW`] set in `status`.
fn finite_or_zero<T: Real>(value: T, status: &mut Status) -> T {
    if crate::scalar::all_finite([value]) {
        value
    } else {
        status.insert(Status::OVERFLOW);
        T::zero()
    }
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
        if let Some(d) = self.faults.as_mut() {
            if d.repeated(input) {
                if let Some(mut held) = d.held {
                    held.status.insert(Status::INPUT_REPEATED);
                    return held;
                }
            }
        }
        let out = self.compute(input);
        if let Some(d) = self.faults.as_mut() {
            d.held = Some(out);
        }
        out
    }

    /// The tick but the dropped-tick check.
    fn compute(&mut self, input: &TickInput<T, N>) -> TickOutput<T> {
        let mut status = Status::OK;
        let chain = &self.chain;
        let cfg = &self.config;

        let joints_ok = finite_all(&input.q) && finite_all(&input.qd);
        if !joints_ok {
            status.insert(Status::INVALID_JOINT);
        }
        // Only the estimator reads the commanded torques (the fault screen checks its own).
        let torques_ok = self.estimator.is_some() && finite_all(&input.torques);
        if !torques_ok && self.estimator.is_some() {
            status.insert(Status::INVALID_TORQUE);
        }
        if !input.k_ref.is_finite() {
            status.insert(Status::INVALID_REFERENCE);
        }
        let foot_moment = self.derived.foot_moment;
        let (mut q_in, mut qd_in) = (input.q, input.qd);
        let forces = cfg.calibration.apply_finite(&input.corner_forces);
        let mut cop = match &forces {
            Some(f) => calibrated_center_of_pressure(&chain.foot, f, self.derived.unloaded_below),
            None => CopReading::Invalid,
        };
        if let (Some(d), Some(forces)) = (self.faults.as_mut(), &forces) {
            // Only a loaded foot's cells are judged: readings that overflow are flagged as
            // such, and an unloaded foot stays unloaded whatever the cells' history.
            if joints_ok && matches!(cop, CopReading::Loaded(_)) {
                // The first moment eq. (6) expects, sum f x = m_0 g x_0 - phi1 F_T - tau_0,
                // with the last tick's F_T and the torque commanded over the hold.
                let ft = d.held.as_ref().map_or(T::zero(), |o| o.tangential_force);
                let moment = input
                    .torques
                    .first()
                    .filter(|t| t.is_finite())
                    .map(|t| foot_moment - cfg.phi1 * ft - *t);
                let s = d.screen(
                    &input.q,
                    &input.qd,
                    &input.corner_forces,
                    forces,
                    moment,
                    &mut status,
                );
                (q_in, qd_in) = (s.q, s.qd);
                cop = match s.safe {
                    Some((x, normal_force)) => CopReading::Loaded(CenterOfPressure {
                        x,
                        y: T::zero(),
                        normal_force,
                    }),
                    None => match s.forces {
                        Some(used) => calibrated_center_of_pressure(
                            &chain.foot,
                            &used,
                            self.derived.unloaded_below,
                        ),
                        None => cop,
                    },
                };
            }
        }
        let z = T::zero();
        let (cop_x, cop_y, normal_force) = match cop {
            CopReading::Loaded(c) => (c.x, c.y, c.normal_force),
            CopReading::Unloaded { normal_force } => {
                status.insert(Status::UNLOADED);
                (z, z, normal_force)
            }
            // Finite readings that the calibration, the sum or the moments overflowed.
            CopReading::Invalid if finite_all(&input.corner_forces) => {
                status.insert(Status::OVERFLOW);
                (z, z, z)
            }
            CopReading::Invalid => {
                status.insert(Status::INVALID_FORCE);
                (z, z, z)
            }
        };
        // The outputs measured from the cells; the rest is assembled at each return (one
        // store per field, not a zeroed output filled in).
        let measured = TickOutput {
            cop_x,
            cop_y,
            normal_force,
            ..TickOutput::safe(status)
        };
        if !joints_ok {
            self.forget_motion();
            return measured;
        }

        // The joint state: the encoders as they come, or the estimator's.
        let (mut q, mut qd) = (q_in, qd_in);
        let torques = torques_ok.then_some(&input.torques);
        if let Some(e) = self.estimator.as_mut() {
            match e.update(&q_in, &qd_in, torques, cfg.dt) {
                Some(estimate) => (q, qd) = estimate,
                None => status.insert(Status::OVERFLOW),
            }
        }
        self.joints = (q, qd);
        // The estimator's model (`M`, `b`) needs the centripetal accelerations; `K_Psi`, `G`
        // and `P_x` need only positions and velocities.
        let state = if self.estimator.is_some() {
            forward_kinematics(chain, &JointState::at_rest(q).with_rates(qd))
        } else {
            crate::kinematics::forward_velocities(chain, &q, &qd)
        };
        // `F_T = f0 + c tau_0` from the model (TangentialForce::Model).
        let mut model_tangential = None;
        if let Some(e) = self.estimator.as_mut() {
            e.set_model(chain, &state, &qd);
            if cfg.tangential_force == TangentialForce::Model {
                let held = torques.copied().unwrap_or([T::zero(); N]);
                model_tangential = e
                    .tangential_model(chain, &state, &held)
                    .map(|fc| (fc, held));
            }
        }
        let momentum = angular_momentum_psi(chain, &state, cfg.phi1);
        let gravity = gravity_moment(chain, &state);
        let momentum_x = linear_momentum(chain, &state).x;
        let tangential = match cfg.tangential_force {
            TangentialForce::Zero => Some(T::zero()),
            TangentialForce::MomentumDerivative { .. } => {
                self.tangential.update(momentum_x, self.inv_dt)
            }
            // Reported at the last hold's ankle torque; the law re-solves it with its own.
            TangentialForce::Model => model_tangential.and_then(|((f0, c), held)| {
                let ft = f0 + c * held.first().copied().unwrap_or(T::zero());
                ft.is_finite().then_some(ft)
            }),
        };
        // One test for both in the common tick.
        let (momentum_out, gravity_out) = if finite_all(&[momentum, gravity]) {
            (momentum, gravity)
        } else {
            (
                finite_or_zero(momentum, &mut status),
                finite_or_zero(gravity, &mut status),
            )
        };
        let tangential_out = tangential.unwrap_or_else(|| {
            status.insert(Status::OVERFLOW);
            T::zero()
        });
        let k_ref = match cfg.posture {
            Some(p) if input.k_ref.is_finite() => {
                let com = crate::momentum::center_of_mass(chain, &state);
                let (mass, rate) = (self.derived.total_mass, self.derived.posture_rate);
                posture_reference(input.k_ref, mass, com, cfg.phi1, p.x_ref, rate)
            }
            _ => input.k_ref,
        };
        let momentum_reference = if input.k_ref.is_finite() {
            finite_or_zero(k_ref, &mut status)
        } else {
            T::zero()
        };
        // The outputs of a tick whose law is not applied, with the tangential force given.
        let unapplied = |status: Status, tangential_force: T| TickOutput {
            momentum: momentum_out,
            gravity_moment: gravity_out,
            tangential_force,
            momentum_reference,
            status,
            ..measured
        };
        if !status.law_applied() {
            if let Some((o, _)) = self.observer.as_mut() {
                *o = DisturbanceObserver::new();
            }
            return unapplied(status, tangential_out);
        }
        let disturbance = match self.observer.as_mut() {
            Some((o, a)) => match o.update(momentum, self.inv_dt, *a, cfg.torque_limit) {
                Some(d) => d,
                None => {
                    status.insert(Status::OVERFLOW);
                    T::zero()
                }
            },
            None => T::zero(),
        };

        let normal = normal_force;
        // The law (eq. 14), the shift `(phi1 - h) F_T / F_N` and a saturated torque's ZMP
        // each divide by `F_N`: one division, known from the cells long before the law's
        // numerator (which waits on the kinematics), and a product in each, so no division
        // sits on the chain from the encoders to the torque (a product may differ from the
        // quotient in the last bit). A loaded `F_N` is at least the unloaded threshold (the
        // smallest normal f32 or more) or, in the fault detector's safe mode, the weight; an
        // extreme one still ends in the finiteness test below, as the quotients did.
        let inv_normal = T::one() / normal;
        // The torque is held for one tick while the body moves on and gravity's moment
        // drifts at dG/dt = g P_x. The law uses its mean over the hold, G + g P_x dt / 2;
        // with G alone the loop settles off K_ref by about g dt / (2 z_com) K_ref.
        let gravity_hold = gravity + momentum_x * self.derived.half_hold_gravity;
        let delta_law =
            (gravity_hold + disturbance + cfg.gain * (momentum - momentum_reference)) * inv_normal;
        let tangential = match model_tangential {
            // eq. (6) at the law's point, tau = m_0 g x_0 - phi1 F_T - F_N delta', with
            // F_T = f0 + c tau: tau = (m_0 g x_0 - phi1 f0 - F_N delta') / (1 + phi1 c).
            Some(((f0, c), _)) => {
                let torque =
                    (foot_moment - cfg.phi1 * f0 - normal * delta_law) / (T::one() + cfg.phi1 * c);
                let ft = f0 + c * torque;
                if ft.is_finite() { ft } else { tangential_out }
            }
            None => tangential_out,
        };
        let reaction = GroundReaction { tangential, normal };
        let shift = self.derived.psi_below_sole * tangential * inv_normal;
        let (lo, hi) = self.derived.zmp_range;
        let zmp_law = delta_law + shift;
        // Each clamp flags itself from its own comparisons (a NaN passes unflagged: the
        // finiteness test below then withholds the law).
        let zmp = clamp_flagged(zmp_law, lo, hi, Status::CLAMPED, &mut status);
        let delta = zmp - shift;
        let raw_torque = ankle_torque_for_point_p_with(foot_moment, reaction, delta, cfg.phi1);
        // The ZMP the saturated torque puts on the ground, `zmp + (tau_raw - tau) / F_N`; the
        // excess is zero unless saturated, and `zmp + 0 (1 / F_N)` is `zmp + 0`, so the
        // product is skipped in the common tick to the same bits.
        let limit = cfg.torque_limit;
        let (torque, zmp_command) = if raw_torque < -limit {
            status.insert(Status::SATURATED);
            (-limit, zmp + (raw_torque - -limit) * inv_normal)
        } else if raw_torque > limit {
            status.insert(Status::SATURATED);
            (limit, zmp + (raw_torque - limit) * inv_normal)
        } else {
            (raw_torque, zmp + T::zero())
        };

        // In the order they are ready (the test's sum is a chain; its answer is the same in
        // any order), the torque, the end of the tick's longest chain, last.
        let all_finite = finite_all(&[delta_law, zmp_command, delta, torque]);
        if !all_finite || !status.law_applied() {
            // Only extreme (finite) inputs get here, e.g. a `K_ref` of 1e38 N m s in f32 or a
            // gravity moment over a subnormal `F_N`; no combination of them may command a
            // non-finite torque. The law is not applied, so it neither clamped nor saturated.
            status.insert(Status::OVERFLOW);
            status.remove(Status::CLAMPED | Status::SATURATED);
            if let Some((o, _)) = self.observer.as_mut() {
                *o = DisturbanceObserver::new();
            }
            return unapplied(status, tangential);
        }
        let mut disturbance_out = T::zero();
        if let Some((o, _)) = self.observer.as_mut() {
            // The rate the model predicts under the torque commanded: G - F_N delta'_actual,
            // with F_N delta'_actual = m_0 g x_0 - phi1 F_T - tau (eq. 6).
            let moment = foot_moment - cfg.phi1 * tangential - torque;
            let rate = gravity_hold - moment;
            if rate.is_finite() {
                o.record(momentum, rate);
            } else {
                *o = DisturbanceObserver::new();
            }
            disturbance_out = disturbance;
        }
        TickOutput {
            ankle_torque: torque,
            momentum: momentum_out,
            delta_prime_law: delta_law,
            delta_prime: delta,
            zmp_command,
            cop_x,
            cop_y,
            normal_force,
            tangential_force: tangential,
            gravity_moment: gravity_out,
            momentum_reference,
            disturbance: disturbance_out,
            status,
        }
    }
}
