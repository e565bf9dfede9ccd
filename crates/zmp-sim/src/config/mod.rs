//! The simulation's configuration: a plain serde struct, so a TOML scenario maps onto it.
//!
//! Every struct is `#[serde(deny_unknown_fields, default)]`: a field left out takes the
//! default documented on it, a misspelt field is an error. A configuration that names only a
//! model and a duration runs with the defaults of every joint. Units are SI (s, m, kg, N,
//! N m, N m s, rad); [`SimConfig::validate`] checks every number that does not need the
//! model, [`SimConfig::validate_for`] the joint names and angles against the model, and
//! [`crate::Simulation`] the motor limit of a joint without `<limit effort>`.
//!
//! - [`waveform`]: [`Waveform`], signals of time;
//! - [`joints`]: per-joint motor, friction, initial angle and servo ([`JointConfig`]);
//! - [`sensors`]: FSR cells and encoders;
//! - [`control`]: what drives the ankle;
//! - [`scene`]: ground, disturbances, fall detection;
//! - `joint_limits`: [`SimConfig::validate_for`], the configuration against the model's
//!   joints and their limits.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use zmp_core::{ControllerSettings, TangentialForce};

pub mod control;
pub mod faults;
mod joint_limits;
pub mod joints;
pub mod scene;
pub mod sensors;
pub mod waveform;

pub use control::{AnkleControl, ZmpMode};
pub use faults::{FaultKind, SensorFault};
pub use joints::{JointConfig, MotorConfig, ServoConfig};
pub use scene::{Disturbance, FallConfig, GroundConfig};
pub use sensors::{EncoderConfig, FsrConfig, SensorConfig};
pub use waveform::Waveform;

/// The whole simulation. Build one with [`crate::Simulation::new`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// The URDF model: a built-in one (`builtin:leg`, `builtin:leg3`, `builtin:pendulum`, see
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
    /// Ground contact.
    pub ground: GroundConfig,
    /// The actuated joints by URDF joint name (`[sim.joints.knee]`): motor, friction,
    /// initial angle and servo. A joint left out takes [`JointConfig::default`]; a name that
    /// is not a joint of the model is a [`crate::SimError::MissingJoint`]. Default empty.
    pub joints: BTreeMap<String, JointConfig>,
    /// Sensor models.
    pub sensors: SensorConfig,
    /// What drives the ankle (joint 0, on the foot). Default `momentum`.
    pub ankle_control: AnkleControl,
    /// The momentum controller's parameters (zmp-core's settings, every key optional):
    /// `gain`, `phi1`, `sole_margin`, `torque_limit`, `min_normal_force`,
    /// `tangential_force = { kind = "momentum_derivative", cutoff = 30.0 }` or
    /// `{ kind = "zero" }`. `phi1` defaults to the ankle height, `torque_limit` to the ankle
    /// motor's limit.
    pub controller: ControllerSettings<f64>,
    /// The momentum reference `K_ref`, N m s. Default constant 0.
    pub k_ref: Waveform,
    /// Scheduled disturbances. Default none.
    pub disturbances: Vec<Disturbance>,
    /// Fall detection.
    pub fall: FallConfig,
    /// Sensor faults to inject (`[[sim.faults]]`, see [`faults`]). Default none.
    pub faults: Vec<SensorFault>,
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
            ground: GroundConfig::default(),
            joints: BTreeMap::new(),
            sensors: SensorConfig::default(),
            ankle_control: AnkleControl::default(),
            controller: ControllerSettings::default(),
            k_ref: Waveform::default(),
            disturbances: Vec::new(),
            fall: FallConfig::default(),
            faults: Vec::new(),
        }
    }
}

impl SimConfig {
    /// The configuration of joint `name` (the default if it is not given).
    pub fn joint(&self, name: &str) -> JointConfig {
        self.joints.get(name).cloned().unwrap_or_default()
    }

    /// The configuration of joint `name` to modify, inserting the default first.
    pub fn joint_mut(&mut self, name: &str) -> &mut JointConfig {
        self.joints.entry(name.to_string()).or_default()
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

/// The largest force a scenario may apply (a disturbance's `|force|`, an impulse's
/// `|impulse| / dt`), N.
///
/// Why a bound: the simulator integrates in f64, and a force enters the state as a velocity
/// increment `F dt / m` that the contact model then squares and multiplies by stiffnesses of
/// ~1e5 N/m; a tap of 1e308 N overflows to infinity in its first tick and turns every state
/// after it to NaN (the run used to end "fell at 0.551 s" with exit 0). 1e6 N is a thousand
/// times the weight of a 100 kg robot, far beyond any force the robots zmp simulates meet,
/// and far enough below the f64 range that the state stays finite. The state is also
/// checked at every tick ([`crate::Simulation::physics_invalid`]) for what a bound cannot
/// foresee.
pub const MAX_FORCE: f64 = 1e6;

/// The largest torque a scenario may apply (an open-loop ankle torque, a motor's
/// `current_limit × torque_constant × gear_ratio`), N m: [`MAX_FORCE`] at a lever of 1 m,
/// for the same reason.
pub const MAX_TORQUE: f64 = 1e6;

impl SimConfig {
    /// Checks every number that does not need the model. [`crate::Simulation::new`] calls it.
    pub fn validate(&self) -> Result<(), crate::SimError> {
        positive("dt", self.dt)?;
        if self.substeps == 0 {
            return Err(crate::SimError::config("substeps", "must be at least 1"));
        }
        non_negative("duration", self.duration)?;
        positive("gravity", self.gravity)?;
        non_negative("ground.friction", self.ground.friction)?;
        positive("ground.corner_radius", self.ground.corner_radius)?;
        positive("ground.contact_frequency", self.ground.contact_frequency)?;
        positive(
            "ground.contact_damping_ratio",
            self.ground.contact_damping_ratio,
        )?;
        for (name, joint) in &self.joints {
            let name = format!("joints.{name}");
            if !joint.initial.is_finite() {
                return Err(crate::SimError::config(
                    format!("{name}.initial"),
                    "must be finite",
                ));
            }
            let m = &joint.motor;
            positive(&format!("{name}.motor.torque_constant"), m.torque_constant)?;
            positive(&format!("{name}.motor.gear_ratio"), m.gear_ratio)?;
            if let Some(limit) = m.current_limit {
                positive(&format!("{name}.motor.current_limit"), limit)?;
                let torque = limit * m.torque_constant * m.gear_ratio;
                if torque > MAX_TORQUE {
                    return Err(crate::SimError::config(
                        format!("{name}.motor.current_limit"),
                        format!(
                            "lets the motor apply {torque:e} N m (current_limit × \
                             torque_constant × gear_ratio), over the bound of {MAX_TORQUE:e} N m \
                             on a torque a scenario may apply"
                        ),
                    ));
                }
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
        if let TangentialForce::MomentumDerivative { cutoff } = c.tangential_force {
            positive("controller.tangential_force.cutoff", cutoff)?;
        }
        let servo = |field: &str, s: &ServoConfig| -> Result<(), crate::SimError> {
            non_negative(&format!("{field}.kp"), s.kp)?;
            non_negative(&format!("{field}.ki"), s.ki)?;
            non_negative(&format!("{field}.kd"), s.kd)?;
            match &s.reference {
                Some(reference) => reference.check(&format!("{field}.reference")),
                None => Ok(()),
            }
        };
        for (name, joint) in &self.joints {
            servo(&format!("joints.{name}.servo"), &joint.servo)?;
        }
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
            AnkleControl::Torque { torque } => {
                torque.check("ankle_control.torque")?;
                for (value, key) in torque.extremes() {
                    if value.abs() > MAX_TORQUE {
                        return Err(crate::SimError::config(
                            format!("ankle_control.torque.{key}"),
                            format!(
                                "makes a torque of {value:e} N m, over the bound of \
                                 {MAX_TORQUE:e} N m on a torque a scenario may apply"
                            ),
                        ));
                    }
                }
            }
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
            // hypot: no overflow to inf on the way to a magnitude near f64::MAX.
            let magnitude = force.iter().fold(0.0_f64, |m, f| m.hypot(*f));
            if magnitude > MAX_FORCE {
                let (key, what) = match d {
                    Disturbance::Impulse { .. } => ("impulse", "impulse / dt"),
                    _ => ("force", "|force|"),
                };
                return Err(crate::SimError::config(
                    format!("disturbances[{i}].{key}"),
                    format!(
                        "is too large: {what} = {magnitude:e} N, over the bound of {MAX_FORCE:e} \
                         N on a force a scenario may apply (a larger one drives the physics to \
                         NaN or to numbers that mean nothing)"
                    ),
                ));
            }
        }
        non_negative("fall.unloaded_force", self.fall.unloaded_force)?;
        non_negative("fall.unloaded_time", self.fall.unloaded_time)?;
        positive("fall.pitch_limit", self.fall.pitch_limit)?;
        for (i, fault) in self.faults.iter().enumerate() {
            fault.check(&format!("faults[{i}]"))?;
        }
        Ok(())
    }
}
