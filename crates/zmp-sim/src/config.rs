//! The simulation's configuration: a plain serde struct, so a TOML scenario maps onto it.
//!
//! Every struct is `#[serde(deny_unknown_fields, default)]`: a field left out takes the
//! default documented on it, a misspelt field is an error.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

/// A signal of time: references, schedules and open-loop commands.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Waveform {
    /// `value` at all times.
    Constant {
        /// The value.
        value: f64,
    },
    /// `before` until `time` (s), then `after`.
    Step {
        /// Value before the step.
        before: f64,
        /// Value from the step on.
        after: f64,
        /// Time of the step, s.
        time: f64,
    },
    /// `offset + amplitude sin(2 pi frequency t + phase)`.
    Sine {
        /// Mean value.
        #[serde(default)]
        offset: f64,
        /// Amplitude.
        amplitude: f64,
        /// Frequency, Hz.
        frequency: f64,
        /// Phase, rad.
        #[serde(default)]
        phase: f64,
    },
    /// A saw-tooth rising linearly from `low` to `high` over each `period` (s), then jumping
    /// back (the ZMP reference of the paper's Fig. 4).
    Sawtooth {
        /// Value at the start of each period.
        low: f64,
        /// Value approached at the end of each period.
        high: f64,
        /// Period, s.
        period: f64,
    },
}

impl Default for Waveform {
    fn default() -> Self {
        Self::Constant { value: 0.0 }
    }
}

impl Waveform {
    /// The value at time `t` (s).
    pub fn at(&self, t: f64) -> f64 {
        match *self {
            Self::Constant { value } => value,
            Self::Step {
                before,
                after,
                time,
            } => {
                if t < time {
                    before
                } else {
                    after
                }
            }
            Self::Sine {
                offset,
                amplitude,
                frequency,
                phase,
            } => offset + amplitude * (std::f64::consts::TAU * frequency * t + phase).sin(),
            Self::Sawtooth { low, high, period } => {
                let phase = (t / period).rem_euclid(1.0);
                low + (high - low) * phase
            }
        }
    }

    /// The time derivative at `t` (0 at a step).
    pub fn rate(&self, t: f64) -> f64 {
        match *self {
            Self::Constant { .. } | Self::Step { .. } => 0.0,
            Self::Sine {
                amplitude,
                frequency,
                phase,
                ..
            } => {
                let w = std::f64::consts::TAU * frequency;
                amplitude * w * (w * t + phase).cos()
            }
            Self::Sawtooth { low, high, period } => (high - low) / period,
        }
    }

    fn check(&self, field: &str) -> Result<(), crate::SimError> {
        let finite = match *self {
            Self::Constant { value } => value.is_finite(),
            Self::Step {
                before,
                after,
                time,
            } => before.is_finite() && after.is_finite() && !time.is_nan(),
            Self::Sine {
                offset,
                amplitude,
                frequency,
                phase,
            } => [offset, amplitude, frequency, phase]
                .iter()
                .all(|v| v.is_finite()),
            Self::Sawtooth { low, high, period } => {
                if !(period > 0.0 && period.is_finite()) {
                    return Err(crate::SimError::config(
                        format!("{field}.period"),
                        "must be > 0",
                    ));
                }
                low.is_finite() && high.is_finite()
            }
        };
        if finite {
            Ok(())
        } else {
            Err(crate::SimError::config(
                field,
                "has a value that is not finite",
            ))
        }
    }
}

/// A DC servo: torque from current through a torque constant and a gear, a current limit, an
/// optional first-order current-loop lag and a reflected rotor inertia.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotorConfig {
    /// Motor torque constant, N m/A. Default 0.02.
    pub torque_constant: f64,
    /// Gear ratio (joint torque = ratio × motor torque). Default 50.
    pub gear_ratio: f64,
    /// Current limit, A. `None` (default): the URDF `<limit effort>` divided by
    /// `torque_constant × gear_ratio` (2 N m ⇒ 2 A for the leg).
    pub current_limit: Option<f64>,
    /// Time constant of the current loop, s (0, the default: the current follows at once).
    pub current_time_constant: f64,
    /// Rotor inertia, kg m² (reflected to the joint as `ratio² ×`). Default 0.
    pub rotor_inertia: f64,
}

impl Default for MotorConfig {
    fn default() -> Self {
        Self {
            torque_constant: 0.02,
            gear_ratio: 50.0,
            current_limit: None,
            current_time_constant: 0.0,
            rotor_inertia: 0.0,
        }
    }
}

/// One actuated joint: its motor and its friction.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointConfig {
    /// The DC servo.
    pub motor: MotorConfig,
    /// Coulomb (dry) friction, N m. `None` (default): the URDF `<dynamics friction>`.
    pub coulomb: Option<f64>,
    /// Viscous friction, N m s/rad. `None` (default): the URDF `<dynamics damping>`.
    pub viscous: Option<f64>,
}

/// The FSR model of one corner cell (FlexiForce A101-25-like).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FsrConfig {
    /// Exact readings (no error, lag or quantisation). Default false.
    pub ideal: bool,
    /// Full-scale range, N: readings saturate there. Default 111 (25 lbf).
    pub range: f64,
    /// Standard deviation of the per-cell gain error (a fraction), drawn once from the seed.
    /// Default 0.03.
    pub gain_error: f64,
    /// Standard deviation of the per-cell offset, N, drawn once from the seed. Default 0.05.
    pub offset: f64,
    /// Standard deviation of the white noise of each reading, N. Default 0.03.
    pub noise: f64,
    /// Time constant of the first-order lag of the cell, s. Default 0.001.
    pub time_constant: f64,
    /// ADC resolution over the range, bits (0: no quantisation). Default 12.
    pub adc_bits: u32,
    /// Whether the controller knows each cell's gain and offset (a bench calibration); if
    /// false it uses unit gain and zero offset. Default true.
    pub calibrated: bool,
}

impl Default for FsrConfig {
    fn default() -> Self {
        Self {
            ideal: false,
            range: 111.0,
            gain_error: 0.03,
            offset: 0.05,
            noise: 0.03,
            time_constant: 0.001,
            adc_bits: 12,
            calibrated: true,
        }
    }
}

/// The incremental encoder of each joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EncoderConfig {
    /// Exact angle and rate. Default false.
    pub ideal: bool,
    /// Counts per joint revolution. Default 204800: a 4096-count motor encoder behind the
    /// default 50:1 gear. (A 14-bit joint encoder, 16384, makes the differenced rates, and so
    /// the `K` estimate, noisy enough to move the ZMP by ~9 mm RMS on the leg.)
    pub counts_per_rev: u32,
    /// Cut-off of the first-order low-pass on the differenced velocity, Hz. Default 100.
    pub velocity_cutoff: f64,
}

impl Default for EncoderConfig {
    fn default() -> Self {
        Self {
            ideal: false,
            counts_per_rev: 204_800,
            velocity_cutoff: 100.0,
        }
    }
}

/// The sensors, sampled once per control tick.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorConfig {
    /// Make every sensor exact (overrides `fsr.ideal` and `encoder.ideal`). Default false.
    pub ideal: bool,
    /// The corner cells.
    pub fsr: FsrConfig,
    /// The joint encoders.
    pub encoder: EncoderConfig,
}

/// How the controller gets the tangential force `F_T`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TangentialForceMode {
    /// `F_T = 0` (quasi-static).
    Zero,
    /// `F_T = dP_x/dt` from the encoders, low-pass filtered (the default).
    #[default]
    MomentumDerivative,
}

/// Parameters of zmp-core's momentum controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerParams {
    /// Gain `k` of the law, 1/s. Default 10.
    pub gain: f64,
    /// Depth `phi1` of `Psi` below the ankle, m. `None` (default): the ankle height (`Psi` on
    /// the ground, as in the paper's experiment).
    pub phi1: Option<f64>,
    /// Margin between the commanded ZMP and heel/toe, m. Default 0.005.
    pub sole_margin: f64,
    /// Ankle torque limit of the law, N m. `None` (default): the ankle motor's limit.
    pub torque_limit: Option<f64>,
    /// Normal force below which the foot counts as unloaded, N. Default 0.5.
    pub min_normal_force: f64,
    /// Source of `F_T`. Default `momentum_derivative`.
    pub tangential_force: TangentialForceMode,
    /// Cut-off of the `F_T` filter, Hz. Default 30.
    pub tangential_cutoff: f64,
}

impl Default for ControllerParams {
    fn default() -> Self {
        Self {
            gain: 10.0,
            phi1: None,
            sole_margin: 0.005,
            torque_limit: None,
            min_normal_force: 0.5,
            tangential_force: TangentialForceMode::MomentumDerivative,
            tangential_cutoff: 30.0,
        }
    }
}

/// A position servo (PID on the encoder) following a reference angle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ServoConfig {
    /// Proportional gain, N m/rad. Default 20.
    pub kp: f64,
    /// Integral gain, N m/(rad s). Default 0.
    pub ki: f64,
    /// Derivative gain (on the rate error, with the reference's rate as feed-forward),
    /// N m s/rad. Default 0.5.
    pub kd: f64,
    /// Reference angle, rad. Default constant 0.
    pub reference: Waveform,
}

impl Default for ServoConfig {
    fn default() -> Self {
        Self {
            kp: 20.0,
            ki: 0.0,
            kd: 0.5,
            reference: Waveform::default(),
        }
    }
}

/// The ZMP-reference mode (paper Section 3, Figs. 3–4): the ankle torque of zmp-core's
/// `ankle_torque_for_zmp` for a reference ZMP, with the measured `F_N` (and `F_T = 0`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ZmpMode {
    /// The reference ZMP `x`, m (relative to the ankle). Default constant 0.
    pub reference: Waveform,
    /// Optional balance term added to the reference: `lean_gain × ankle angle`, m/rad
    /// (a ZMP ahead of a forward-leaning inverted pendulum pushes it back). Default 0: the
    /// pure open-loop ZMP command of the paper.
    pub lean_gain: f64,
    /// Optional balance term `lean_rate_gain × ankle rate`, m s/rad. Default 0.
    pub lean_rate_gain: f64,
}

/// What drives the ankle motor.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum AnkleControl {
    /// zmp-core's momentum controller (paper eq. 14) on the encoders and the corner cells,
    /// following the `k_ref` schedule (the default).
    #[default]
    Momentum,
    /// A commanded ZMP through zmp-core's `ankle_torque_for_zmp` (the saw-tooth experiment).
    Zmp(ZmpMode),
    /// The stiff-ankle baseline: the ankle as a PID position servo.
    Stiff(ServoConfig),
    /// An open-loop torque command, N m.
    Torque {
        /// The torque on the shank about +y, N m.
        torque: Waveform,
    },
    /// The motor is off (zero torque).
    Off,
}

/// A disturbance at a named point of the model (`A`, `B`, `C` on the leg's upper link).
/// Forces are world-frame vectors `[x, y, z]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Disturbance {
    /// An impulse (N s), delivered as a force `impulse / dt` over the one tick from `time` (s).
    Impulse {
        /// The named point.
        point: String,
        /// Start time, s.
        time: f64,
        /// The impulse, N s.
        impulse: [f64; 3],
    },
    /// A force pulse of `force` (N) from `time` for `duration` (s): a tap.
    Pulse {
        /// The named point.
        point: String,
        /// Start time, s.
        time: f64,
        /// Duration, s.
        duration: f64,
        /// The force, N.
        force: [f64; 3],
    },
    /// A constant push `force` (N) from `start` until `end` (s; `None`: to the end).
    Push {
        /// The named point.
        point: String,
        /// Start time, s.
        #[serde(default)]
        start: f64,
        /// End time, s.
        #[serde(default)]
        end: Option<f64>,
        /// The force, N.
        force: [f64; 3],
    },
}

impl Disturbance {
    /// The named point the disturbance acts at.
    pub fn point(&self) -> &str {
        match self {
            Self::Impulse { point, .. } | Self::Pulse { point, .. } | Self::Push { point, .. } => {
                point
            }
        }
    }

    /// The active interval `[start, end)` (s) and the force (N) over it, for a tick `dt`.
    pub fn window(&self, dt: f64) -> (f64, f64, [f64; 3]) {
        match *self {
            Self::Impulse { time, impulse, .. } => (time, time + dt, impulse.map(|j| j / dt)),
            Self::Pulse {
                time,
                duration,
                force,
                ..
            } => (time, time + duration, force),
            Self::Push {
                start, end, force, ..
            } => (start, end.unwrap_or(f64::INFINITY), force),
        }
    }
}

/// Fall detection (on the true contact forces and foot pose).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FallConfig {
    /// A corner whose true force stays below this (N) counts as unloaded. Default 0.02.
    pub unloaded_force: f64,
    /// A corner unloaded longer than this (s) is a fall. Default 0.05.
    pub unloaded_time: f64,
    /// A foot pitch (or roll) beyond this (rad) is a fall. Default 0.15.
    pub pitch_limit: f64,
    /// End the run at a fall. Default true.
    pub stop_on_fall: bool,
}

impl Default for FallConfig {
    fn default() -> Self {
        Self {
            unloaded_force: 0.02,
            unloaded_time: 0.05,
            pitch_limit: 0.15,
            stop_on_fall: true,
        }
    }
}

/// The ground and the corner contacts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GroundConfig {
    /// Coulomb friction coefficient between the corners and the ground. Default 0.8.
    pub friction: f64,
    /// Radius of the ball collider at each corner, m (its bottom is on the sole plane).
    /// Default 0.002.
    pub corner_radius: f64,
}

impl Default for GroundConfig {
    fn default() -> Self {
        Self {
            friction: 0.8,
            corner_radius: 0.002,
        }
    }
}

/// Initial joint angles, rad (the body starts at rest, the foot flat on the ground).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialState {
    /// Ankle angle, rad. Default 0.
    pub ankle: f64,
    /// Knee angle, rad (ignored by a 1-joint model). Default 0.
    pub knee: f64,
}

/// The whole simulation. Build one with [`crate::Simulation::new`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// The URDF model: a built-in one (`builtin:leg`, `builtin:pendulum`, see
    /// [`crate::builtin`]) or a path, resolved against the base directory given to
    /// [`crate::Simulation::with_base_dir`] (the current directory for `new`). Default
    /// `builtin:leg`.
    pub model: PathBuf,
    /// Physics step and control period, s. Default 0.001 (1 kHz).
    pub dt: f64,
    /// Solver substeps per physics step (rapier's `num_solver_iterations`). Default 4.
    pub substeps: usize,
    /// Length of the run, s. Default 5.
    pub duration: f64,
    /// Seed of every random draw (sensor errors and noise). Default 0.
    pub seed: u64,
    /// Gravitational acceleration, m/s², along −z. Default 9.81.
    pub gravity: f64,
    /// Name of the ankle joint in the URDF. Default `ankle`.
    pub ankle_joint: String,
    /// Name of the knee joint in the URDF (2-joint models). Default `knee`.
    pub knee_joint: String,
    /// Initial joint angles.
    pub initial: InitialState,
    /// Ground contact.
    pub ground: GroundConfig,
    /// Ankle motor and friction.
    pub ankle: JointConfig,
    /// Knee motor and friction.
    pub knee: JointConfig,
    /// Sensor models.
    pub sensors: SensorConfig,
    /// What drives the ankle. Default `momentum`.
    pub ankle_control: AnkleControl,
    /// The momentum controller's parameters.
    pub controller: ControllerParams,
    /// The knee position servo and its reference.
    pub knee_servo: ServoConfig,
    /// The momentum reference `K_ref`, N m s. Default constant 0.
    pub k_ref: Waveform,
    /// Scheduled disturbances. Default none.
    pub disturbances: Vec<Disturbance>,
    /// Fall detection.
    pub fall: FallConfig,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            model: PathBuf::from("builtin:leg"),
            dt: 0.001,
            substeps: 4,
            duration: 5.0,
            seed: 0,
            gravity: 9.81,
            ankle_joint: "ankle".into(),
            knee_joint: "knee".into(),
            initial: InitialState::default(),
            ground: GroundConfig::default(),
            ankle: JointConfig::default(),
            knee: JointConfig::default(),
            sensors: SensorConfig::default(),
            ankle_control: AnkleControl::default(),
            controller: ControllerParams::default(),
            knee_servo: ServoConfig::default(),
            k_ref: Waveform::default(),
            disturbances: Vec::new(),
            fall: FallConfig::default(),
        }
    }
}

fn positive(field: &str, v: f64) -> Result<(), crate::SimError> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(crate::SimError::config(
            field,
            format!("must be > 0 and finite (got {v})"),
        ))
    }
}

fn non_negative(field: &str, v: f64) -> Result<(), crate::SimError> {
    if v >= 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(crate::SimError::config(
            field,
            format!("must be >= 0 and finite (got {v})"),
        ))
    }
}

impl SimConfig {
    /// Checks every number that does not need the model. [`crate::Simulation::new`] calls it.
    pub fn validate(&self) -> Result<(), crate::SimError> {
        positive("dt", self.dt)?;
        if self.substeps == 0 {
            return Err(crate::SimError::config("substeps", "must be at least 1"));
        }
        non_negative("duration", self.duration)?;
        positive("gravity", self.gravity)?;
        if !(self.initial.ankle.is_finite() && self.initial.knee.is_finite()) {
            return Err(crate::SimError::config("initial", "angles must be finite"));
        }
        non_negative("ground.friction", self.ground.friction)?;
        positive("ground.corner_radius", self.ground.corner_radius)?;
        for (name, joint) in [("ankle", &self.ankle), ("knee", &self.knee)] {
            let m = &joint.motor;
            positive(&format!("{name}.motor.torque_constant"), m.torque_constant)?;
            positive(&format!("{name}.motor.gear_ratio"), m.gear_ratio)?;
            if let Some(limit) = m.current_limit {
                positive(&format!("{name}.motor.current_limit"), limit)?;
            }
            non_negative(
                &format!("{name}.motor.current_time_constant"),
                m.current_time_constant,
            )?;
            non_negative(&format!("{name}.motor.rotor_inertia"), m.rotor_inertia)?;
            if let Some(c) = joint.coulomb {
                non_negative(&format!("{name}.coulomb"), c)?;
            }
            if let Some(v) = joint.viscous {
                non_negative(&format!("{name}.viscous"), v)?;
            }
        }
        let fsr = &self.sensors.fsr;
        positive("sensors.fsr.range", fsr.range)?;
        non_negative("sensors.fsr.gain_error", fsr.gain_error)?;
        non_negative("sensors.fsr.offset", fsr.offset)?;
        non_negative("sensors.fsr.noise", fsr.noise)?;
        non_negative("sensors.fsr.time_constant", fsr.time_constant)?;
        if fsr.adc_bits > 32 {
            return Err(crate::SimError::config(
                "sensors.fsr.adc_bits",
                "must be <= 32",
            ));
        }
        let enc = &self.sensors.encoder;
        if enc.counts_per_rev == 0 {
            return Err(crate::SimError::config(
                "sensors.encoder.counts_per_rev",
                "must be at least 1",
            ));
        }
        positive("sensors.encoder.velocity_cutoff", enc.velocity_cutoff)?;
        let c = &self.controller;
        if let Some(limit) = c.torque_limit {
            positive("controller.torque_limit", limit)?;
        }
        positive("controller.tangential_cutoff", c.tangential_cutoff)?;
        let servo = |field: &str, s: &ServoConfig| -> Result<(), crate::SimError> {
            non_negative(&format!("{field}.kp"), s.kp)?;
            non_negative(&format!("{field}.ki"), s.ki)?;
            non_negative(&format!("{field}.kd"), s.kd)?;
            s.reference.check(&format!("{field}.reference"))
        };
        servo("knee_servo", &self.knee_servo)?;
        match &self.ankle_control {
            AnkleControl::Stiff(s) => servo("ankle_control", s)?,
            AnkleControl::Zmp(z) => {
                z.reference.check("ankle_control.reference")?;
                if !(z.lean_gain.is_finite() && z.lean_rate_gain.is_finite()) {
                    return Err(crate::SimError::config(
                        "ankle_control",
                        "gains must be finite",
                    ));
                }
            }
            AnkleControl::Torque { torque } => torque.check("ankle_control.torque")?,
            AnkleControl::Momentum | AnkleControl::Off => {}
        }
        self.k_ref.check("k_ref")?;
        for (i, d) in self.disturbances.iter().enumerate() {
            let (start, end, force) = d.window(self.dt);
            if start.is_nan() || end.is_nan() || end < start || !force.iter().all(|f| f.is_finite())
            {
                return Err(crate::SimError::config(
                    format!("disturbances[{i}]"),
                    "needs finite forces and an end not before its start",
                ));
            }
        }
        non_negative("fall.unloaded_force", self.fall.unloaded_force)?;
        non_negative("fall.unloaded_time", self.fall.unloaded_time)?;
        positive("fall.pitch_limit", self.fall.pitch_limit)?;
        Ok(())
    }
}
