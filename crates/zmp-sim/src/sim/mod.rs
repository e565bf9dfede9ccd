//! The simulation loop: actuators, physics step, ground truth, sensors, controller.
//!
//! One tick of `dt` (s) is one rapier step:
//!
//! 1. **Actuators** ([`Simulation::step`]): each joint's motor turns the command held from
//!    the tick before into a torque `tau_j` (N m, current-limited), applied as `+tau_j` about
//!    the parent's +y to the child body and `-tau_j` to the parent; disturbances active at
//!    mid-tick add their forces at their named points.
//! 2. **Physics**: one rapier step (`substeps` solver iterations).
//! 3. **Truth** ([`truth`]): joint angles, rates and accelerations, contact forces, CoP,
//!    `K_Psi`, COM, `F_T` and the ZMP from motion, from the body states.
//! 4. **Sensing and control** ([`control`]): encoders and FSR cells on the new state, then
//!    zmp-core's controller ([`AnyController`], any link count) and the ankle mode give the
//!    ankle command, and each joint above the ankle its PID servo's command.
//! 5. **Fall detection** ([`fall`]).
//!
//! The joints are the model's, in chain order, named as in the URDF; joint 0 (on the foot)
//! is the ankle.

mod control;
mod fall;
mod length;
mod physics_check;
mod truth;

pub use length::DEFAULT_MAX_STEPS;

use std::path::Path;

use rapier3d_f64::prelude::Vector;
use zmp_core::Calibration;
use zmp_core::any::{AnyChain, AnyController, MAX_LINKS};

use crate::SimError;
use crate::config::{AnkleControl, SimConfig};
use crate::faults::Faults;
use crate::model::RobotModel;
use crate::sample::{Event, EventKind, Sample, SimOutput};
use crate::sensors::{Encoder, Fsr, Motor, Rng};
use crate::world::{JointPhysics, World};

use control::{Edge, Servo};

/// A disturbance resolved against the model: the body, the offset, the window, the force.
#[derive(Clone, Debug)]
struct ActiveDisturbance {
    point: String,
    body: usize,
    offset: Vector,
    start: f64,
    end: f64,
    force: Vector,
    active: bool,
}

/// A running simulation. Build with [`Simulation::new`] or [`Simulation::with_base_dir`],
/// then call [`Simulation::step`] per tick or [`Simulation::run`] to the end.
pub struct Simulation {
    config: SimConfig,
    model: RobotModel,
    /// zmp-core's chain of the model (for the ZMP from motion).
    chain: AnyChain<f64>,
    controller: AnyController<f64>,
    world: World,
    rng: Rng,
    fsrs: [Fsr; 4],
    encoders: Vec<Encoder>,
    motors: Vec<Motor>,
    /// The ankle's servo in `stiff` mode.
    ankle_servo: Option<Servo>,
    /// `servos[j - 1]` drives joint `j >= 1`.
    servos: Vec<Servo>,
    disturbances: Vec<ActiveDisturbance>,
    phi1: f64,
    /// Torque commands for the next tick.
    commands: Vec<f64>,
    tick: u64,
    ticks: u64,
    unloaded_time: [f64; 4],
    fall_time: Option<f64>,
    finished: bool,
    /// Why the physics stopped being valid, once it has (see [`Simulation::physics_invalid`]).
    invalid: Option<SimError>,
    events: Vec<Event>,
    /// Per joint: its saturation edge and source name (`<joint>_motor`).
    motor_edges: Vec<(Edge, String)>,
    law_edge: Edge,
    fsr_edges: [Edge; 4],
    last: Sample,
    faults: Faults,
}

impl Simulation {
    /// Builds a simulation, resolving a relative model path against the current directory.
    pub fn new(config: SimConfig) -> Result<Self, SimError> {
        Self::with_base_dir(config, Path::new("."))
    }

    /// Builds a simulation, resolving a relative model path against `base` (e.g. the folder
    /// of the scenario file).
    pub fn with_base_dir(config: SimConfig, base: &Path) -> Result<Self, SimError> {
        config.validate()?;
        let resolved = crate::builtin::resolve(&config.model, Some(base))?;
        Self::from_model(config, resolved.model)
    }

    /// Builds a simulation of an already loaded model (`config.model` is not read), with the
    /// default bound on its length ([`DEFAULT_MAX_STEPS`]).
    pub fn from_model(config: SimConfig, model: RobotModel) -> Result<Self, SimError> {
        Self::from_model_limited(config, model, DEFAULT_MAX_STEPS)
    }

    /// [`Simulation::from_model`] with a run of at most `max_steps` physics steps
    /// (ticks × substeps); a run of no tick, or of more steps, is a configuration error.
    pub fn from_model_limited(
        config: SimConfig,
        model: RobotModel,
        max_steps: u64,
    ) -> Result<Self, SimError> {
        config.validate()?;
        let ticks = length::ticks(&config, max_steps)?;
        let chain = model.any_chain(config.gravity)?;
        let dof = model.dof();
        config.validate_for(&model)?;
        let faults = Faults::new(
            &config.faults,
            config.dt,
            config.duration,
            config.seed,
            |name| model.joint_index(name),
        )?;
        let joint_cfgs: Vec<_> = model.joints.iter().map(|j| config.joint(&j.name)).collect();

        let dt = config.dt;
        let mut motors = Vec::with_capacity(dof);
        let mut physics = Vec::with_capacity(dof);
        for (spec, jc) in model.joints.iter().zip(&joint_cfgs) {
            let m = &jc.motor;
            let per_amp = m.torque_constant * m.gear_ratio;
            let limit = match m.current_limit {
                Some(limit) => limit,
                // A torque limit from the model is bounded as one from the scenario is.
                None if spec.effort > crate::config::MAX_TORQUE => {
                    return Err(SimError::config(
                        format!("joints.{}.motor.current_limit", spec.name),
                        format!(
                            "is needed: joint `{}`'s <limit effort> of {:e} N m is over the \
                             bound of {:e} N m on a torque a scenario may apply",
                            spec.name,
                            spec.effort,
                            crate::config::MAX_TORQUE
                        ),
                    ));
                }
                None if spec.effort > 0.0 => spec.effort / per_amp,
                None => {
                    return Err(SimError::config(
                        format!("joints.{}.motor.current_limit", spec.name),
                        format!("is needed: joint `{}` has no <limit effort>", spec.name),
                    ));
                }
            };
            motors.push(Motor::new(per_amp, limit, m.current_time_constant, dt));
            physics.push(JointPhysics {
                coulomb: jc.coulomb.unwrap_or(spec.friction),
                viscous: jc.viscous.unwrap_or(spec.damping),
                armature: m.rotor_inertia * m.gear_ratio * m.gear_ratio,
            });
        }
        if let Some(p) = physics
            .iter()
            .find(|p| !(p.coulomb >= 0.0 && p.viscous >= 0.0))
        {
            return Err(SimError::config(
                "friction",
                format!("the URDF friction must be >= 0 (got {p:?})"),
            ));
        }

        // The random draws, in a fixed order: each cell's gain and offset, then (per tick)
        // the cells' noise.
        let mut rng = Rng::new(config.seed);
        let sensors = &config.sensors;
        let fsrs = core::array::from_fn(|_| {
            Fsr::new(
                &sensors.fsr,
                sensors.ideal || sensors.fsr.ideal,
                dt,
                &mut rng,
            )
        });
        let encoders = (0..dof)
            .map(|_| Encoder::new(&sensors.encoder, sensors.ideal || sensors.encoder.ideal, dt))
            .collect();

        let c = &config.controller;
        let calibration = if sensors.fsr.calibrated {
            Calibration {
                gain: fsrs.each_ref().map(|f: &Fsr| 1.0 / f.gain),
                offset: fsrs.each_ref().map(|f: &Fsr| f.offset),
            }
        } else {
            Calibration::identity()
        };
        // phi1 defaults to the ankle height, the torque limit to the ankle motor's.
        let mut controller_config =
            c.resolve(chain.foot(), dt, calibration, motors[0].torque_limit());
        // The estimator's model knows the joints' friction as declared (the URDF's
        // <dynamics friction damping>, or [sim.joints.<name>] coulomb / viscous) unless the
        // scenario gives its own.
        if let Some(e) = controller_config.estimator.as_mut() {
            e.friction.get_or_insert_with(|| {
                let mut f = zmp_core::JointFriction::default();
                let slots = f.coulomb.iter_mut().zip(f.viscous.iter_mut());
                for ((c, v), p) in slots.zip(&physics) {
                    (*c, *v) = (p.coulomb, p.viscous);
                }
                f
            });
        }
        let phi1 = controller_config.phi1;
        let controller =
            AnyController::new(chain, controller_config).map_err(SimError::Controller)?;

        let mut disturbances = Vec::new();
        for d in &config.disturbances {
            let point = model.point(d.point())?;
            let (start, end, force) = d.window(dt);
            disturbances.push(ActiveDisturbance {
                point: point.name.clone(),
                body: point.body,
                offset: Vector::from_array(point.offset),
                start,
                end,
                force: Vector::from_array(force),
                active: false,
            });
        }

        let initial: Vec<f64> = joint_cfgs.iter().map(|j| j.initial).collect();
        let world = World::build(&model, &config, &initial, &physics)?;
        let ankle_servo = match &config.ankle_control {
            AnkleControl::Stiff(s) => Some(Servo::new(s, initial[0])),
            _ => None,
        };
        let servos = joint_cfgs
            .iter()
            .zip(&initial)
            .skip(1)
            .map(|(j, q0)| Servo::new(&j.servo, *q0))
            .collect();
        let motor_edges = model
            .joints
            .iter()
            .map(|j| (Edge::default(), format!("{}_motor", j.name)))
            .collect();
        let mut sim = Self {
            chain,
            controller,
            world,
            rng,
            fsrs,
            encoders,
            motors,
            ankle_servo,
            servos,
            disturbances,
            phi1,
            commands: vec![0.0; dof],
            tick: 0,
            ticks,
            unloaded_time: [0.0; 4],
            fall_time: None,
            finished: false,
            invalid: None,
            events: Vec::new(),
            motor_edges,
            law_edge: Edge::default(),
            fsr_edges: Default::default(),
            faults,
            last: Sample::default(),
            model,
            config,
        };
        // Sensors and controller on the initial state (no contact force has acted yet).
        let mut first = Sample {
            joint_count: dof,
            ..Sample::default()
        };
        sim.truth(&mut first, &[0.0; MAX_LINKS], &[]);
        first.corner_force_true = [0.0; 4];
        sim.sense_and_control(&mut first);
        sim.last = first;
        Ok(sim)
    }

    /// The configuration in force.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The loaded model.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// The names of the model's actuated joints in chain order (joint 0, the ankle, first):
    /// the per-joint names of [`crate::signals::columns`].
    pub fn joint_names(&self) -> Vec<String> {
        self.model.joint_names()
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.tick as f64 * self.config.dt
    }

    /// The number of ticks the run lasts if no fall stops it, `round(duration / dt)`.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Whether the run reached its duration or stopped at a fall.
    pub fn is_finished(&self) -> bool {
        self.finished || self.tick >= self.ticks
    }

    /// The events so far.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// Time of the first fall, if any, s.
    pub fn fall_time(&self) -> Option<f64> {
        self.fall_time
    }

    /// Why the run stopped with a state that is not finite ([`SimError::PhysicsInvalid`]),
    /// if it did: from the tick a body's position, orientation or velocity is NaN or
    /// infinite, nothing the simulation computes means anything, so the run is finished
    /// there ([`Simulation::is_finished`]) with a `physics_invalid` event, and a front end
    /// reports it as a simulation error instead of a summary of NaNs.
    pub fn physics_invalid(&self) -> Option<&SimError> {
        self.invalid.as_ref()
    }

    /// The most recent sample (the initial state before the first step).
    pub fn last_sample(&self) -> &Sample {
        &self.last
    }

    /// The damping rapier applies to each generalised coordinate of the multibody (the six of
    /// the free foot first, then the joints): the joints' viscous friction, zero elsewhere.
    pub fn multibody_damping(&self) -> Vec<f64> {
        self.world.multibody_damping()
    }

    /// Runs one tick: actuators and disturbances over `[t, t + dt]`, the physics step, the
    /// ground truth, the sensors and the controller's next command. Steps even past the
    /// duration or a fall (use [`Simulation::is_finished`] to stop).
    pub fn step(&mut self) -> &Sample {
        let dt = self.config.dt;
        let t0 = self.time();
        let dof = self.motors.len();
        let mut sample = Sample {
            joint_count: dof,
            ..Sample::default()
        };

        // Actuators.
        let mut applied = [0.0; MAX_LINKS];
        for (j, slot) in applied.iter_mut().enumerate().take(dof) {
            let (torque, saturated) = self.motors[j].update(self.commands[j]);
            *slot = torque;
            let (edge, source) = &mut self.motor_edges[j];
            edge.update(saturated, t0, source, &mut self.events);
        }
        for i in 0..self.world.bodies.len() {
            let rb = self.world.body_mut(i);
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
        for (j, tau) in applied.iter().enumerate().take(dof) {
            let axis = *self.world.body(j).rotation() * Vector::Y;
            self.world.body_mut(j + 1).add_torque(axis * *tau, true);
            self.world.body_mut(j).add_torque(-axis * *tau, true);
        }
        // Disturbances acting over [t0, t0 + dt).
        let mid = t0 + 0.5 * dt;
        for (index, d) in self.disturbances.iter_mut().enumerate() {
            let on = mid >= d.start && mid < d.end;
            if on != d.active {
                let point = d.point.clone();
                self.events.push(Event {
                    time: t0,
                    kind: if on {
                        EventKind::DisturbanceStart { index, point }
                    } else {
                        EventKind::DisturbanceEnd { index, point }
                    },
                });
                d.active = on;
            }
            if on {
                let rb = &mut self.world.pw.bodies[self.world.bodies[d.body]];
                let point = rb.position().transform_point(d.offset);
                rb.add_force_at_point(d.force, point, true);
            }
        }

        let mut rates_before = [0.0; MAX_LINKS];
        for (j, rate) in rates_before.iter_mut().enumerate().take(dof) {
            *rate = self.world.joint_state(j).1;
        }
        // The bodies' (linear velocity, pitch rate) before the step, on the stack: the foot and
        // at most MAX_LINKS links.
        let bodies = self.world.bodies.len();
        let mut velocities_before = [(Vector::ZERO, 0.0); MAX_LINKS + 1];
        for (i, slot) in velocities_before.iter_mut().enumerate().take(bodies) {
            let rb = self.world.body(i);
            *slot = (rb.linvel(), rb.angvel().y);
        }
        self.world.pw.step();
        self.tick += 1;
        self.check_physics();

        sample.time = self.time();
        for (joint, tau) in sample.joints.iter_mut().zip(applied) {
            joint.torque_applied = tau;
        }
        self.truth(&mut sample, &rates_before, &velocities_before[..bodies]);
        self.sense_and_control(&mut sample);
        self.detect_fall(&mut sample);
        self.last = sample;
        &self.last
    }

    /// Runs to the end (the duration, or a fall when `fall.stop_on_fall`), collecting every
    /// sample and event: memory grows with the duration (about 370 B per tick), so long runs
    /// should step and observe instead (zmp-scenario's runner does).
    pub fn run(mut self) -> SimOutput {
        // Grown as it fills: a reservation of the whole run could be refused by the allocator.
        let mut samples = Vec::new();
        while !self.is_finished() {
            samples.push(self.step().clone());
        }
        SimOutput {
            samples,
            events: self.events,
            fall_time: self.fall_time,
        }
    }
}
