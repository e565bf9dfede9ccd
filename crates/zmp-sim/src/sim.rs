//! The simulation loop: physics step, ground truth, sensors, controller, actuators.

use std::path::Path;

use rapier3d_f64::prelude::{Matrix, Vector};
use serde::Serialize;
use zmp_core::{
    BodyState, Calibration, Chain, ChainState, ControllerConfig, CopReading, Foot,
    MomentumController, TangentialForce, TickInput, TickOutput, Vec2,
    ankle::{ankle_torque_for_zmp, zmp_for_ankle_torque},
    cop::center_of_pressure,
    reaction::{GroundReaction, zmp_from_motion},
};

use crate::SimError;
use crate::config::{AnkleControl, ServoConfig, SimConfig, TangentialForceMode};
use crate::model::RobotModel;
use crate::sensors::{Encoder, Fsr, Motor, Rng};
use crate::world::{JointPhysics, World, pitch_of, roll_of};

/// Everything measured, commanded and true at the end of one tick. Angles in rad, rates in
/// rad/s, forces in N, torques in N m, momenta in N m s, positions in m relative to the ankle
/// (x forward, z up). Joint 1 (`knee_*`) is 0 for a 1-joint model.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Sample {
    /// Time at the end of the tick, s.
    pub time: f64,
    /// Ankle angle from the encoder.
    pub ankle_angle: f64,
    /// True ankle angle.
    pub ankle_angle_true: f64,
    /// Ankle rate from the encoder.
    pub ankle_rate: f64,
    /// True ankle rate.
    pub ankle_rate_true: f64,
    /// True ankle acceleration over the tick, rad/s².
    pub ankle_acc_true: f64,
    /// Knee angle from the encoder.
    pub knee_angle: f64,
    /// True knee angle.
    pub knee_angle_true: f64,
    /// Knee rate from the encoder.
    pub knee_rate: f64,
    /// True knee rate.
    pub knee_rate_true: f64,
    /// True knee acceleration over the tick, rad/s².
    pub knee_acc_true: f64,
    /// Knee reference angle.
    pub knee_reference: f64,
    /// Raw corner cell readings (sensor units, N after the factory scale), in the model's
    /// corner order.
    pub corner_raw: [f64; 4],
    /// Calibrated corner forces, N.
    pub corner_force: [f64; 4],
    /// True corner normal forces from the contact solver, N.
    pub corner_force_true: [f64; 4],
    /// Measured total normal force `F_N`.
    pub normal_force: f64,
    /// True total normal force.
    pub normal_force_true: f64,
    /// The controller's estimate of the tangential force `F_T`.
    pub tangential_force: f64,
    /// True tangential force `F_T = sum_i m_i x_ddot_i` (Newton, from the body states over
    /// the tick; the foot included).
    pub tangential_force_true: f64,
    /// Measured CoP x (0 when unloaded).
    pub cop_x: f64,
    /// Measured CoP y.
    pub cop_y: f64,
    /// True CoP x from the contact forces, in the foot frame.
    pub cop_x_true: f64,
    /// True CoP y.
    pub cop_y_true: f64,
    /// The ZMP the ankle command asks for (0 when unloaded).
    pub zmp_command: f64,
    /// ZMP from the body motion: zmp-core's `zmp_from_motion` on the true states of the
    /// links (mid-tick positions, accelerations over the tick), about the ankle.
    pub zmp_motion_true: f64,
    /// `K_Psi` estimated by the controller from the encoders.
    pub momentum: f64,
    /// True `K_Psi` from the body states (foot included), about `Psi` fixed to the foot.
    pub momentum_true: f64,
    /// The reference `K_ref`.
    pub momentum_reference: f64,
    /// True COM x relative to the ankle.
    pub com_x_true: f64,
    /// True COM z relative to the ankle.
    pub com_z_true: f64,
    /// True foot (ankle) position x in the world.
    pub foot_x: f64,
    /// True foot (ankle) position z in the world.
    pub foot_z: f64,
    /// True foot pitch about +y.
    pub foot_pitch: f64,
    /// Ankle torque commanded (on the shank, about +y).
    pub ankle_torque_command: f64,
    /// Ankle torque the motor applied over the tick.
    pub ankle_torque_applied: f64,
    /// Knee torque commanded.
    pub knee_torque_command: f64,
    /// Knee torque the motor applied over the tick.
    pub knee_torque_applied: f64,
    /// The controller's status bits (zmp-core `Status::bits`).
    pub status: u8,
    /// Whether a fall has been detected (now or earlier).
    pub fallen: bool,
}

impl Sample {
    /// Column names of [`Sample::values`], for tables, plots and MCAP schemas.
    pub const COLUMNS: [&'static str; 48] = [
        "time",
        "ankle_angle",
        "ankle_angle_true",
        "ankle_rate",
        "ankle_rate_true",
        "ankle_acc_true",
        "knee_angle",
        "knee_angle_true",
        "knee_rate",
        "knee_rate_true",
        "knee_acc_true",
        "knee_reference",
        "corner_raw_0",
        "corner_raw_1",
        "corner_raw_2",
        "corner_raw_3",
        "corner_force_0",
        "corner_force_1",
        "corner_force_2",
        "corner_force_3",
        "corner_force_true_0",
        "corner_force_true_1",
        "corner_force_true_2",
        "corner_force_true_3",
        "normal_force",
        "normal_force_true",
        "tangential_force",
        "tangential_force_true",
        "cop_x",
        "cop_y",
        "cop_x_true",
        "cop_y_true",
        "zmp_command",
        "zmp_motion_true",
        "momentum",
        "momentum_true",
        "momentum_reference",
        "com_x_true",
        "com_z_true",
        "foot_x",
        "foot_z",
        "foot_pitch",
        "ankle_torque_command",
        "ankle_torque_applied",
        "knee_torque_command",
        "knee_torque_applied",
        "status",
        "fallen",
    ];

    /// Every field as an `f64`, in the order of [`Sample::COLUMNS`].
    pub fn values(&self) -> Vec<f64> {
        let mut v = vec![
            self.time,
            self.ankle_angle,
            self.ankle_angle_true,
            self.ankle_rate,
            self.ankle_rate_true,
            self.ankle_acc_true,
            self.knee_angle,
            self.knee_angle_true,
            self.knee_rate,
            self.knee_rate_true,
            self.knee_acc_true,
            self.knee_reference,
        ];
        v.extend(self.corner_raw);
        v.extend(self.corner_force);
        v.extend(self.corner_force_true);
        v.extend([
            self.normal_force,
            self.normal_force_true,
            self.tangential_force,
            self.tangential_force_true,
            self.cop_x,
            self.cop_y,
            self.cop_x_true,
            self.cop_y_true,
            self.zmp_command,
            self.zmp_motion_true,
            self.momentum,
            self.momentum_true,
            self.momentum_reference,
            self.com_x_true,
            self.com_z_true,
            self.foot_x,
            self.foot_z,
            self.foot_pitch,
            self.ankle_torque_command,
            self.ankle_torque_applied,
            self.knee_torque_command,
            self.knee_torque_applied,
            f64::from(self.status),
            f64::from(u8::from(self.fallen)),
        ]);
        v
    }
}

/// Why a fall was declared.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum FallReason {
    /// Corner `corner` carried less than `fall.unloaded_force` for longer than
    /// `fall.unloaded_time`.
    CornerUnloaded {
        /// The corner index.
        corner: usize,
    },
    /// The foot pitched (or rolled) beyond `fall.pitch_limit`.
    FootTilted {
        /// The tilt angle, rad.
        angle: f64,
    },
}

/// What happened.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum EventKind {
    /// Disturbance `index` of the configuration started acting at `point`.
    DisturbanceStart {
        /// Index in `SimConfig::disturbances`.
        index: usize,
        /// The named point.
        point: String,
    },
    /// Disturbance `index` stopped acting.
    DisturbanceEnd {
        /// Index in `SimConfig::disturbances`.
        index: usize,
        /// The named point.
        point: String,
    },
    /// The leg fell.
    Fall(FallReason),
    /// A limit started clipping: `source` is `ankle_motor`, `knee_motor` (current limit),
    /// `ankle_law` (the controller's torque limit or ZMP clamp) or `fsr_<k>` (cell range).
    SaturationStart {
        /// What saturated.
        source: String,
    },
    /// A limit stopped clipping.
    SaturationEnd {
        /// What saturated.
        source: String,
    },
}

/// A timed event.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Event {
    /// Time, s (the end of the tick in which it was seen).
    pub time: f64,
    /// What happened.
    #[serde(flatten)]
    pub kind: EventKind,
}

/// The result of [`Simulation::run`].
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SimOutput {
    /// One sample per tick.
    pub samples: Vec<Sample>,
    /// The events in time order.
    pub events: Vec<Event>,
    /// Time of the first fall, if any, s.
    pub fall_time: Option<f64>,
}

/// zmp-core's chain and controller for `N` joints.
#[derive(Clone, Debug)]
struct CoreN<const N: usize> {
    chain: Chain<f64, N>,
    controller: MomentumController<f64, N>,
}

fn arr<const N: usize>(s: &[f64]) -> [f64; N] {
    core::array::from_fn(|i| s.get(i).copied().unwrap_or(0.0))
}

impl<const N: usize> CoreN<N> {
    fn new(model: &RobotModel, config: &ControllerConfig<f64>, g: f64) -> Result<Self, SimError> {
        let chain = model.chain::<N>(g)?;
        let controller = MomentumController::new(chain, *config).map_err(SimError::Controller)?;
        Ok(Self { chain, controller })
    }

    fn tick(&mut self, q: &[f64], qd: &[f64], raw: [f64; 4], k_ref: f64) -> TickOutput<f64> {
        self.controller.tick(&TickInput {
            q: arr(q),
            qd: arr(qd),
            corner_forces: raw,
            k_ref,
        })
    }

    fn zmp_from_bodies(&self, bodies: &[BodyState<f64>]) -> Option<f64> {
        let state = ChainState {
            links: core::array::from_fn(|i| bodies.get(i).copied().unwrap_or(bodies[0])),
        };
        zmp_from_motion(&self.chain, &state)
    }
}

#[derive(Clone, Debug)]
enum Core {
    One(Box<CoreN<1>>),
    Two(Box<CoreN<2>>),
}

macro_rules! dispatch {
    ($self:expr, $c:ident => $e:expr) => {
        match $self {
            Core::One($c) => $e,
            Core::Two($c) => $e,
        }
    };
}

impl Core {
    fn foot(&self) -> &Foot<f64> {
        dispatch!(self, c => &c.chain.foot)
    }
    fn tick(&mut self, q: &[f64], qd: &[f64], raw: [f64; 4], k_ref: f64) -> TickOutput<f64> {
        dispatch!(self, c => c.tick(q, qd, raw, k_ref))
    }
    fn zmp_from_bodies(&self, bodies: &[BodyState<f64>]) -> Option<f64> {
        dispatch!(self, c => c.zmp_from_bodies(bodies))
    }
    fn calibration(&self) -> Calibration<f64> {
        dispatch!(self, c => c.controller.config().calibration)
    }
    fn min_normal_force(&self) -> f64 {
        dispatch!(self, c => c.controller.config().min_normal_force)
    }
}

/// A PID position servo on an encoder.
#[derive(Clone, Debug)]
struct Servo {
    config: ServoConfig,
    integral: f64,
}

impl Servo {
    fn torque(&mut self, t: f64, dt: f64, q: f64, qd: f64) -> f64 {
        let c = &self.config;
        let error = c.reference.at(t) - q;
        self.integral += error * dt;
        c.kp * error + c.ki * self.integral + c.kd * (c.reference.rate(t) - qd)
    }
}

/// A saturation flag that reports its edges as events.
#[derive(Clone, Debug, Default)]
struct Edge {
    on: bool,
}

impl Edge {
    fn update(&mut self, on: bool, time: f64, source: &str, events: &mut Vec<Event>) {
        if on != self.on {
            let source = source.to_string();
            events.push(Event {
                time,
                kind: if on {
                    EventKind::SaturationStart { source }
                } else {
                    EventKind::SaturationEnd { source }
                },
            });
            self.on = on;
        }
    }
}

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
    core: Core,
    world: World,
    rng: Rng,
    fsrs: [Fsr; 4],
    encoders: Vec<Encoder>,
    motors: Vec<Motor>,
    ankle_servo: Option<Servo>,
    knee_servo: Servo,
    disturbances: Vec<ActiveDisturbance>,
    phi1: f64,
    /// Torque commands for the next tick.
    commands: Vec<f64>,
    tick: u64,
    ticks: u64,
    unloaded_time: [f64; 4],
    fall_time: Option<f64>,
    finished: bool,
    events: Vec<Event>,
    motor_edges: Vec<Edge>,
    law_edge: Edge,
    fsr_edges: [Edge; 4],
    last: Sample,
}

const MOTOR_SOURCES: [&str; 2] = ["ankle_motor", "knee_motor"];
const FSR_SOURCES: [&str; 4] = ["fsr_0", "fsr_1", "fsr_2", "fsr_3"];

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

    /// Builds a simulation of an already loaded model (`config.model` is not read).
    pub fn from_model(config: SimConfig, model: RobotModel) -> Result<Self, SimError> {
        config.validate()?;
        let dof = model.dof();
        if !(1..=2).contains(&dof) {
            return Err(SimError::Model {
                path: model.path.clone(),
                message: format!(
                    "{dof} actuated joints: zmp-sim supports 1 (pendulum rig) or 2 (leg)"
                ),
            });
        }
        // The joints the controller needs, in chain order.
        if model.joint_index(&config.ankle_joint)? != 0 {
            return Err(SimError::Model {
                path: model.path.clone(),
                message: format!("`{}` must be the joint on the foot", config.ankle_joint),
            });
        }
        if dof == 2 && model.joint_index(&config.knee_joint)? != 1 {
            return Err(SimError::Model {
                path: model.path.clone(),
                message: format!("`{}` must be the second joint", config.knee_joint),
            });
        }

        let dt = config.dt;
        let joint_cfgs = [&config.ankle, &config.knee];
        let mut motors = Vec::with_capacity(dof);
        let mut physics = Vec::with_capacity(dof);
        for (i, spec) in model.joints.iter().enumerate() {
            let jc = joint_cfgs[i];
            let m = &jc.motor;
            let per_amp = m.torque_constant * m.gear_ratio;
            let limit = match m.current_limit {
                Some(limit) => limit,
                None if spec.effort > 0.0 => spec.effort / per_amp,
                None => {
                    return Err(SimError::config(
                        format!("{}.motor.current_limit", ["ankle", "knee"][i]),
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
        let phi1 = c.phi1.unwrap_or(model.ankle_height);
        let controller_config = ControllerConfig {
            gain: c.gain,
            phi1,
            sole_margin: c.sole_margin,
            torque_limit: c.torque_limit.unwrap_or(motors[0].torque_limit()),
            min_normal_force: c.min_normal_force,
            dt,
            tangential_force: match c.tangential_force {
                TangentialForceMode::Zero => TangentialForce::Zero,
                TangentialForceMode::MomentumDerivative => TangentialForce::MomentumDerivative {
                    cutoff: c.tangential_cutoff,
                },
            },
            calibration,
        };
        let core = if dof == 1 {
            Core::One(Box::new(CoreN::new(
                &model,
                &controller_config,
                config.gravity,
            )?))
        } else {
            Core::Two(Box::new(CoreN::new(
                &model,
                &controller_config,
                config.gravity,
            )?))
        };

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

        let initial = [config.initial.ankle, config.initial.knee];
        let world = World::build(&model, &config, &initial[..dof], &physics)?;
        let ankle_servo = match &config.ankle_control {
            AnkleControl::Stiff(s) => Some(Servo {
                config: s.clone(),
                integral: 0.0,
            }),
            _ => None,
        };
        let knee_servo = Servo {
            config: config.knee_servo.clone(),
            integral: 0.0,
        };
        let ticks = (config.duration / dt).round() as u64;
        let mut sim = Self {
            core,
            world,
            rng,
            fsrs,
            encoders,
            motors,
            ankle_servo,
            knee_servo,
            disturbances,
            phi1,
            commands: vec![0.0; dof],
            tick: 0,
            ticks,
            unloaded_time: [0.0; 4],
            fall_time: None,
            finished: false,
            events: Vec::new(),
            motor_edges: vec![Edge::default(); dof],
            law_edge: Edge::default(),
            fsr_edges: Default::default(),
            last: Sample::default(),
            model,
            config,
        };
        // Sensors and controller on the initial state (no contact force has acted yet).
        let mut first = Sample::default();
        sim.truth(&mut first, &[0.0; 2], &[]);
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

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.tick as f64 * self.config.dt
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
        let mut sample = Sample::default();

        // Actuators.
        let mut applied = [0.0; 2];
        for j in 0..dof {
            let (torque, saturated) = self.motors[j].update(self.commands[j]);
            applied[j] = torque;
            self.motor_edges[j].update(saturated, t0, MOTOR_SOURCES[j], &mut self.events);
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

        let rates_before: Vec<f64> = (0..dof).map(|j| self.world.joint_state(j).1).collect();
        let velocities_before: Vec<(Vector, f64)> = (0..self.world.bodies.len())
            .map(|i| {
                let rb = self.world.body(i);
                (rb.linvel(), rb.angvel().y)
            })
            .collect();
        self.world.pw.step();
        self.tick += 1;

        sample.time = self.time();
        sample.ankle_torque_applied = applied[0];
        sample.knee_torque_applied = applied[1];
        self.truth(&mut sample, &rates_before, &velocities_before);
        self.sense_and_control(&mut sample);
        self.detect_fall(&mut sample);
        self.last = sample;
        &self.last
    }

    /// Fills the ground truth of `s` from the physics state.
    fn truth(&self, s: &mut Sample, rates_before: &[f64], velocities_before: &[(Vector, f64)]) {
        let dt = self.config.dt;
        let dof = self.motors.len();
        let mut q = [0.0; 2];
        let mut qd = [0.0; 2];
        let mut qdd = [0.0; 2];
        for j in 0..dof {
            (q[j], qd[j]) = self.world.joint_state(j);
            qdd[j] = (qd[j] - rates_before.get(j).copied().unwrap_or(0.0)) / dt;
        }
        s.ankle_angle_true = q[0];
        s.ankle_rate_true = qd[0];
        s.ankle_acc_true = qdd[0];
        s.knee_angle_true = q[1];
        s.knee_rate_true = qd[1];
        s.knee_acc_true = qdd[1];

        let forces = self.world.corner_forces(dt);
        s.corner_force_true = forces;
        let total: f64 = forces.iter().sum();
        s.normal_force_true = total;
        if total > 0.0 {
            let corners = &self.model.corners;
            s.cop_x_true = forces
                .iter()
                .zip(corners)
                .map(|(f, c)| f * c.x)
                .sum::<f64>()
                / total;
            s.cop_y_true = forces
                .iter()
                .zip(corners)
                .map(|(f, c)| f * c.y)
                .sum::<f64>()
                / total;
        }
        // Body states: COM and K about Psi (fixed to the foot, phi1 below the ankle).
        let foot = self.world.body(0);
        let ankle = foot.position().translation;
        let foot_rot = *foot.rotation();
        s.foot_x = ankle.x;
        s.foot_z = ankle.z;
        s.foot_pitch = pitch_of(foot_rot);
        let psi = ankle + foot_rot * Vector::new(0.0, 0.0, -self.phi1);
        let (mut mass, mut moment, mut k) = (0.0, Vector::ZERO, 0.0);
        for (i, spec) in self.model.bodies.iter().enumerate() {
            let rb = self.world.body(i);
            let com = rb.center_of_mass();
            mass += spec.mass;
            moment += com * spec.mass;
            let r = Matrix::from_quat(*rb.rotation());
            let inertia = r * Matrix::from_cols_array_2d(&spec.inertia) * r.transpose();
            let spin = (inertia * rb.angvel()).y;
            let arm = com - psi;
            let v = rb.linvel();
            k += spin + spec.mass * (arm.z * v.x - arm.x * v.z);
        }
        let com = moment / mass - ankle;
        // ZMP from motion: zmp-core's `zmp_from_motion` on the true states of the links above
        // the foot, in world axes about the ankle: mid-tick COM positions, end-of-tick
        // velocities, accelerations over the tick (consistent with the contact impulses).
        if velocities_before.len() == self.world.bodies.len() {
            let bodies: Vec<BodyState<f64>> = (1..self.world.bodies.len())
                .map(|i| {
                    let rb = self.world.body(i);
                    let (v0, w0) = velocities_before[i];
                    let v = rb.linvel();
                    let w = rb.angvel().y;
                    let c = rb.center_of_mass() - 0.5 * dt * v - ankle;
                    let planar = |x: Vector| Vec2::new(x.x, x.z);
                    BodyState {
                        joint: planar(rb.position().translation - ankle),
                        com: planar(c),
                        com_vel: planar(0.5 * (v + v0)),
                        com_acc: planar((v - v0) / dt),
                        pitch: pitch_of(*rb.rotation()),
                        pitch_rate: 0.5 * (w + w0),
                        pitch_acc: (w - w0) / dt,
                    }
                })
                .collect();
            s.zmp_motion_true = self.core.zmp_from_bodies(&bodies).unwrap_or(0.0);
            s.tangential_force_true = self
                .model
                .bodies
                .iter()
                .enumerate()
                .map(|(i, spec)| {
                    spec.mass * (self.world.body(i).linvel().x - velocities_before[i].0.x) / dt
                })
                .sum();
        }
        s.com_x_true = com.x;
        s.com_z_true = com.z;
        s.momentum_true = k;
    }

    /// Reads the sensors for `s` (true values already in it) and computes the next commands.
    fn sense_and_control(&mut self, s: &mut Sample) {
        let dt = self.config.dt;
        let t = s.time;
        let dof = self.motors.len();
        let true_q = [s.ankle_angle_true, s.knee_angle_true];
        let true_qd = [s.ankle_rate_true, s.knee_rate_true];
        let mut q = [0.0; 2];
        let mut qd = [0.0; 2];
        for j in 0..dof {
            (q[j], qd[j]) = self.encoders[j].read(true_q[j], true_qd[j], dt);
        }
        s.ankle_angle = q[0];
        s.ankle_rate = qd[0];
        s.knee_angle = q[1];
        s.knee_rate = qd[1];
        for (k, (fsr, edge)) in self.fsrs.iter_mut().zip(&mut self.fsr_edges).enumerate() {
            let (raw, saturated) = fsr.read(s.corner_force_true[k], &mut self.rng);
            s.corner_raw[k] = raw;
            edge.update(saturated, t, FSR_SOURCES[k], &mut self.events);
        }
        s.corner_force = self.core.calibration().apply(&s.corner_raw);

        let k_ref = self.config.k_ref.at(t);
        s.momentum_reference = k_ref;
        let out = self.core.tick(&q[..dof], &qd[..dof], s.corner_raw, k_ref);
        s.momentum = out.momentum;
        s.cop_x = out.cop_x;
        s.cop_y = out.cop_y;
        s.normal_force = out.normal_force;
        s.tangential_force = out.tangential_force;
        s.status = out.status.bits();

        let foot = *self.core.foot();
        let g = self.config.gravity;
        let loaded = matches!(
            center_of_pressure(&foot, &s.corner_force, self.core.min_normal_force()),
            CopReading::Loaded(_)
        );
        let reaction = GroundReaction {
            tangential: 0.0,
            normal: out.normal_force,
        };
        let mut law_limited = false;
        let ankle = match &self.config.ankle_control {
            AnkleControl::Momentum => {
                s.zmp_command = out.zmp_command;
                law_limited = out
                    .status
                    .intersects(zmp_core::Status::CLAMPED | zmp_core::Status::SATURATED);
                out.ankle_torque
            }
            AnkleControl::Zmp(z) => {
                if loaded {
                    let p = z.reference.at(t) + z.lean_gain * q[0] + z.lean_rate_gain * qd[0];
                    s.zmp_command = p;
                    ankle_torque_for_zmp(&foot, g, reaction, p)
                } else {
                    0.0
                }
            }
            AnkleControl::Stiff(_) => match self.ankle_servo.as_mut() {
                Some(servo) => servo.torque(t, dt, q[0], qd[0]),
                None => 0.0,
            },
            AnkleControl::Torque { torque } => torque.at(t),
            AnkleControl::Off => 0.0,
        };
        if !matches!(
            self.config.ankle_control,
            AnkleControl::Momentum | AnkleControl::Zmp(_)
        ) && loaded
        {
            s.zmp_command = zmp_for_ankle_torque(&foot, g, reaction, ankle);
        }
        self.law_edge
            .update(law_limited, t, "ankle_law", &mut self.events);
        s.ankle_torque_command = ankle;
        self.commands[0] = ankle;
        if dof == 2 {
            s.knee_reference = self.knee_servo.config.reference.at(t);
            let knee = self.knee_servo.torque(t, dt, q[1], qd[1]);
            s.knee_torque_command = knee;
            self.commands[1] = knee;
        }
    }

    fn detect_fall(&mut self, s: &mut Sample) {
        let dt = self.config.dt;
        let fall = &self.config.fall;
        let mut reason = None;
        for (k, f) in s.corner_force_true.iter().enumerate() {
            if *f < fall.unloaded_force {
                self.unloaded_time[k] += dt;
                if self.unloaded_time[k] > fall.unloaded_time + 0.5 * dt && reason.is_none() {
                    reason = Some(FallReason::CornerUnloaded { corner: k });
                }
            } else {
                self.unloaded_time[k] = 0.0;
            }
        }
        let rot = *self.world.body(0).rotation();
        let tilt = if s.foot_pitch.abs() >= roll_of(rot).abs() {
            s.foot_pitch
        } else {
            roll_of(rot)
        };
        if tilt.abs() > fall.pitch_limit {
            reason = Some(FallReason::FootTilted { angle: tilt });
        }
        if let Some(reason) = reason {
            if self.fall_time.is_none() {
                self.fall_time = Some(s.time);
                self.events.push(Event {
                    time: s.time,
                    kind: EventKind::Fall(reason),
                });
                if fall.stop_on_fall {
                    self.finished = true;
                }
            }
        }
        s.fallen = self.fall_time.is_some();
    }

    /// Runs to the end (the duration, or a fall when `fall.stop_on_fall`), collecting every
    /// sample and event.
    pub fn run(mut self) -> SimOutput {
        let mut samples = Vec::with_capacity(self.ticks.saturating_sub(self.tick) as usize);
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
