//! One tick in named stages: **sense → screen → contact → estimate → reference → law →
//! limit → observe**.
//!
//! [`MomentumController::compute`] is the sequence; each stage takes and returns a small
//! struct. The paper's law is [`momentum_law`](super::law::momentum_law) (eq. 14) and [`limit`](super::law::limit) (the sole and the
//! motor); everything else is either an input the law needs (the sensing and the estimate)
//! or an optional addition beside it:
//!
//! | stage | paper | addition (off by default) |
//! |---|---|---|
//! | [`sense`](MomentumController::sense): validity of every input, the calibrated cells | §3 | |
//! | [`screen`](MomentumController::screen): faulty cells and encoders replaced | | [`faults`](crate::faults) |
//! | [`contact`]: `F_N` and the CoP, or why there is none | §3, eq. 7 | |
//! | [`estimate`](MomentumController::estimate): `(q, q_dot)`, `K_Psi`, `G`, `P_x`, `F_T` | eq. 8, 12 | [`estimator`](crate::estimator) |
//! | [`reference`](MomentumController::reference): `K_ref` | | [`posture`](crate::posture) |
//! | [`disturbance`](MomentumController::disturbance): `d^` | | [`observer`](crate::observer) |
//! | [`momentum_law`]: `delta'` | eq. 14 | |
//! | [`limit`]: the ZMP into the sole, the torque into its limit | eqs. 5–7 | |
//! | [`observe`](MomentumController::observe): the observer's record of the tick | | [`observer`](crate::observer) |
//!
//! **Orderings that matter.** Only these: the screen runs before anything reads the cells or
//! encoders; the estimate before the reference (the posture loop reads the COM at the
//! estimate); the observer's estimate before the law (the law cancels it) and its record after
//! the limit (it records the rate the *commanded* torque implies). The remaining order inside
//! each stage is the order the values become ready, which is free.

use super::law::{Limited, limit, momentum_law};
use super::{MomentumController, TangentialForce, TickInput, TickOutput};
use crate::{
    CenterOfPressure, Chain, CopReading, JointState, Real, Status,
    cop::calibrated_center_of_pressure,
    forward_kinematics,
    kinematics::ChainState,
    momentum::{angular_momentum_psi, center_of_mass, gravity_moment, linear_momentum},
    observer::DisturbanceObserver,
    posture::posture_reference,
};

/// What the sensors said, and which of them may be used (stage `sense`). (The encoders'
/// readings stay in the input: a copy here would be stored and reloaded every tick.)
struct Sensed<T> {
    /// Every angle and rate finite.
    joints_ok: bool,
    /// The estimator is on and every commanded torque of the hold is finite.
    torques_ok: bool,
    /// The cells through the calibration, N (`None` if a reading or the calibration is not
    /// finite).
    forces: Option<[T; 4]>,
    /// The centre of pressure from `forces`.
    cop: CopReading<T>,
}

/// What the fault screen made of the readings (stage `screen`).
struct Screened<T, const N: usize> {
    /// The encoders' angles and rates as corrected (rad, rad/s), `None`: as they came.
    joints: Option<([T; N], [T; N])>,
    /// The centre of pressure from the cells believed.
    cop: CopReading<T>,
}

/// The foot's contact as measured (stage `contact`): the outputs the cells give.
#[derive(Clone, Copy)]
struct Contact<T> {
    cop_x: T,
    cop_y: T,
    /// `F_N`, N: the loaded total, or the small total of an unloaded foot, or zero if invalid.
    normal_force: T,
}

/// The chain's momentum and forces at the joint state used (stage `estimate`).
struct Estimate<T, const N: usize> {
    /// The links' positions and velocities at the state used.
    state: ChainState<T, N>,
    /// `K_Psi` (eq. 8), N m s.
    momentum: T,
    /// `G = g sum_i m_i x_i`, N m (eq. 12).
    gravity: T,
    /// `P_x = sum_i m_i x_dot_i`, kg m/s.
    momentum_x: T,
    /// `F_T`, N (`None` if it overflowed).
    tangential: Option<T>,
    /// With [`TangentialForce::Model`], `F_T = f0 + c tau_0`: `(f0, c)`.
    tangential_model: Option<(T, T)>,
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

fn finite_all<T: Real>(values: &[T]) -> bool {
    crate::scalar::all_finite(values.iter().copied())
}

/// Stage **contact**: `F_N` and the centre of pressure of a loaded foot (§3, the corner
/// cells' moments), or the flag that says why there is none.
fn contact<T: Real>(cop: CopReading<T>, raw: &[T; 4], status: &mut Status) -> Contact<T> {
    let z = T::zero();
    let (cop_x, cop_y, normal_force) = match cop {
        CopReading::Loaded(c) => (c.x, c.y, c.normal_force),
        CopReading::Unloaded { normal_force } => {
            status.insert(Status::UNLOADED);
            (z, z, normal_force)
        }
        // Finite readings that the calibration, the sum or the moments overflowed.
        CopReading::Invalid if finite_all(raw) => {
            status.insert(Status::OVERFLOW);
            (z, z, z)
        }
        CopReading::Invalid => {
            status.insert(Status::INVALID_FORCE);
            (z, z, z)
        }
    };
    Contact {
        cop_x,
        cop_y,
        normal_force,
    }
}

impl<T: Real, const N: usize> MomentumController<T, N> {
    /// The tick but the dropped-tick check: the stages in order (module documentation).
    pub(super) fn compute(&mut self, input: &TickInput<T, N>) -> TickOutput<T> {
        let mut status = Status::OK;
        let sensed = self.sense(input, &mut status);
        let screened = self.screen(input, &sensed, &mut status);
        let contact = contact(screened.cop, &input.corner_forces, &mut status);
        // The outputs measured from the cells; the rest is assembled at each return (one
        // store per field, not a zeroed output filled in).
        let measured = TickOutput {
            cop_x: contact.cop_x,
            cop_y: contact.cop_y,
            normal_force: contact.normal_force,
            ..TickOutput::safe(status)
        };
        if !sensed.joints_ok {
            self.forget_motion();
            return measured;
        }
        let (q, qd) = match &screened.joints {
            Some((q, qd)) => (q, qd),
            None => (&input.q, &input.qd),
        };
        let est = self.estimate(q, qd, sensed.torques_ok, input, &mut status);
        // One test for both in the common tick.
        let (momentum_out, gravity_out) = if finite_all(&[est.momentum, est.gravity]) {
            (est.momentum, est.gravity)
        } else {
            (
                finite_or_zero(est.momentum, &mut status),
                finite_or_zero(est.gravity, &mut status),
            )
        };
        let tangential_out = est.tangential.unwrap_or_else(|| {
            status.insert(Status::OVERFLOW);
            T::zero()
        });
        let momentum_reference = self.reference(input.k_ref, &est.state, &mut status);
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
            self.restart_observer();
            return unapplied(status, tangential_out);
        }
        let disturbance = self.disturbance(est.momentum, &mut status);

        let cfg = &self.config;
        let normal = contact.normal_force;
        // One division, known from the cells long before the law's numerator (which waits on
        // the kinematics). A loaded `F_N` is at least the unloaded threshold (the smallest
        // normal number or more) or, in the fault detector's safe mode, the weight; an extreme
        // one still ends in the finiteness test below.
        let inv_normal = T::one() / normal;
        // The torque is held for one tick while the body moves on and gravity's moment
        // drifts at dG/dt = g P_x: the law takes its mean over the hold, G + g P_x dt / 2
        // (with G alone the loop settles off K_ref by about g dt / (2 z_com) K_ref).
        let gravity_hold = est.gravity + est.momentum_x * self.derived.half_hold_gravity;
        let delta_law = momentum_law(
            gravity_hold + disturbance,
            cfg.gain,
            est.momentum,
            momentum_reference,
            inv_normal,
        );
        let limited = limit(
            delta_law,
            normal,
            inv_normal,
            tangential_out,
            est.tangential_model,
            cfg.phi1,
            cfg.torque_limit,
            &self.derived,
            &mut status,
        );

        // In the order the values are ready (the test's sum is a chain; its answer is the
        // same in any order): the torque, the end of the tick's longest chain, last.
        let ready = [
            delta_law,
            limited.zmp_command,
            limited.delta,
            limited.torque,
        ];
        if !finite_all(&ready) || !status.law_applied() {
            // Only extreme (finite) inputs get here, e.g. a `K_ref` of 1e38 N m s in f32 or a
            // gravity moment over a subnormal `F_N`; no combination of them may command a
            // non-finite torque. The law is not applied, so it neither clamped nor saturated.
            status.insert(Status::OVERFLOW);
            status.remove(Status::CLAMPED | Status::SATURATED);
            self.restart_observer();
            return unapplied(status, limited.tangential);
        }
        let disturbance_out = self.observe(est.momentum, gravity_hold, &limited, disturbance);
        TickOutput {
            ankle_torque: limited.torque,
            momentum: momentum_out,
            delta_prime_law: delta_law,
            delta_prime: limited.delta,
            zmp_command: limited.zmp_command,
            cop_x: contact.cop_x,
            cop_y: contact.cop_y,
            normal_force: contact.normal_force,
            tangential_force: limited.tangential,
            gravity_moment: gravity_out,
            momentum_reference,
            disturbance: disturbance_out,
            status,
        }
    }

    /// Stage **sense**: which inputs are finite, the cells through the calibration and their
    /// centre of pressure.
    fn sense(&self, input: &TickInput<T, N>, status: &mut Status) -> Sensed<T> {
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
        let forces = self.config.calibration.apply_finite(&input.corner_forces);
        let cop = match &forces {
            Some(f) => {
                calibrated_center_of_pressure(&self.chain.foot, f, self.derived.unloaded_below)
            }
            None => CopReading::Invalid,
        };
        Sensed {
            joints_ok,
            torques_ok,
            forces,
            cop,
        }
    }

    /// Stage **screen** (addition: [`faults`](crate::faults)): a jumping or stale encoder
    /// corrected, a cell not believed replaced by its partner, or, with both of a pair out,
    /// the CoP from eq. (6) at the weight. Only a loaded foot's cells are judged: readings
    /// that overflow are flagged as such, and an unloaded foot stays unloaded whatever the
    /// cells' history.
    fn screen(
        &mut self,
        input: &TickInput<T, N>,
        sensed: &Sensed<T>,
        status: &mut Status,
    ) -> Screened<T, N> {
        let unscreened = Screened {
            joints: None,
            cop: sensed.cop,
        };
        // `forces` by value: a reference into `sensed` would keep all of it in memory on
        // every tick, fault detection or not (13 stores on the M4F).
        let (Some(d), Some(forces)) = (self.faults.as_mut(), sensed.forces) else {
            return unscreened;
        };
        if !sensed.joints_ok || !matches!(sensed.cop, CopReading::Loaded(_)) {
            return unscreened;
        }
        // The first moment eq. (6) expects, sum f x = m_0 g x_0 - phi1 F_T - tau_0, with the
        // last tick's F_T and the torque commanded over the hold.
        let ft = d.held.as_ref().map_or(T::zero(), |o| o.tangential_force);
        let foot_moment = self.derived.foot_moment;
        let phi1 = self.config.phi1;
        let moment = input
            .torques
            .first()
            .filter(|t| t.is_finite())
            .map(|t| foot_moment - phi1 * ft - *t);
        let s = d.screen(
            &input.q,
            &input.qd,
            &input.corner_forces,
            &forces,
            moment,
            status,
        );
        let cop = match s.safe {
            Some((x, normal_force)) => CopReading::Loaded(CenterOfPressure {
                x,
                y: T::zero(),
                normal_force,
            }),
            None => match s.forces {
                Some(used) => calibrated_center_of_pressure(
                    &self.chain.foot,
                    &used,
                    self.derived.unloaded_below,
                ),
                None => sensed.cop,
            },
        };
        Screened {
            joints: Some((s.q, s.qd)),
            cop,
        }
    }

    /// Stage **estimate**: the joint state (the encoders as they come, or the
    /// [estimator](crate::estimator)'s), and at it `K_Psi` (eq. 8), `G` (eq. 12), `P_x` and
    /// `F_T` (see [`TangentialForce`]).
    fn estimate(
        &mut self,
        q_in: &[T; N],
        qd_in: &[T; N],
        torques_ok: bool,
        input: &TickInput<T, N>,
        status: &mut Status,
    ) -> Estimate<T, N> {
        let chain: &Chain<T, N> = &self.chain;
        let cfg = &self.config;
        let (mut q, mut qd) = (*q_in, *qd_in);
        let torques = torques_ok.then_some(&input.torques);
        if let Some(e) = self.estimator.as_mut() {
            match e.update(q_in, qd_in, torques, cfg.dt) {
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
        // `F_T = f0 + c tau_0` from the model (TangentialForce::Model), with the last hold's
        // torques.
        let mut model = None;
        if let Some(e) = self.estimator.as_mut() {
            e.set_model(chain, &state, &qd);
            if cfg.tangential_force == TangentialForce::Model {
                let held = torques.copied().unwrap_or([T::zero(); N]);
                model = e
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
            // Reported at the last hold's ankle torque; `limit` re-solves it with its own.
            TangentialForce::Model => model.and_then(|((f0, c), held)| {
                let ft = f0 + c * held.first().copied().unwrap_or(T::zero());
                ft.is_finite().then_some(ft)
            }),
        };
        Estimate {
            state,
            momentum,
            gravity,
            momentum_x,
            tangential,
            tangential_model: model.map(|(fc, _)| fc),
        }
    }

    /// Stage **reference**: the `K_ref` the law follows, the input's plus, with the
    /// [posture](crate::posture) loop, the term that brings the COM back over `x_ref`. Zero
    /// (flagged by `sense`) if the input's is not finite.
    fn reference(&self, k_ref: T, state: &ChainState<T, N>, status: &mut Status) -> T {
        if !k_ref.is_finite() {
            return T::zero();
        }
        let reference = match self.config.posture {
            Some(p) => {
                let com = center_of_mass(&self.chain, state);
                let (mass, rate) = (self.derived.total_mass, self.derived.posture_rate);
                posture_reference(k_ref, mass, com, self.config.phi1, p.x_ref, rate)
            }
            None => k_ref,
        };
        finite_or_zero(reference, status)
    }

    /// Stage **disturbance** (addition: [`observer`](crate::observer)): the estimate `d^` of
    /// the unmodelled moment in `dK/dt = G - F_N delta' + d`, which the law cancels. Zero
    /// without the observer.
    fn disturbance(&mut self, momentum: T, status: &mut Status) -> T {
        let Some((o, a)) = self.observer.as_mut() else {
            return T::zero();
        };
        match o.update(momentum, self.inv_dt, *a, self.config.torque_limit) {
            Some(d) => d,
            None => {
                status.insert(Status::OVERFLOW);
                T::zero()
            }
        }
    }

    /// Stage **observe** (addition: [`observer`](crate::observer)): records the rate the
    /// model predicts under the torque commanded, `G - F_N delta'_actual` with
    /// `F_N delta'_actual = m_0 g x_0 - phi1 F_T - tau` (eq. 6). Returns the disturbance
    /// output (zero without the observer).
    fn observe(&mut self, momentum: T, gravity_hold: T, limited: &Limited<T>, disturbance: T) -> T {
        let Some((o, _)) = self.observer.as_mut() else {
            return T::zero();
        };
        let moment =
            self.derived.foot_moment - self.config.phi1 * limited.tangential - limited.torque;
        let rate = gravity_hold - moment;
        if rate.is_finite() {
            o.record(momentum, rate);
        } else {
            *o = DisturbanceObserver::new();
        }
        disturbance
    }

    /// The observer starts afresh (a tick whose law is not applied).
    fn restart_observer(&mut self) {
        if let Some((o, _)) = self.observer.as_mut() {
            *o = DisturbanceObserver::new();
        }
    }
}
