//! # zmp-sim
//!
//! The paper's two rigs as a rapier3d-f64 simulation: the desktop leg (Fig. 8) and the
//! pendulum rig (Fig. 3), loaded from `models/*.urdf`. The foot is a free dynamic body that
//! touches the ground only through four small corner balls, whose normal forces are read from
//! the contact solver every step. DC servos with current limits drive the joints, with
//! Coulomb and viscous friction; FSR and encoder models give the controller what real sensors
//! would; zmp-core's momentum controller runs in the loop on those readings only. Each tick
//! produces a [`Sample`] of every measured, commanded and true signal, and [`Event`]s mark
//! taps, falls and saturations.
//!
//! ```no_run
//! use zmp_sim::{SimConfig, Simulation};
//! let config = SimConfig { duration: 1.0, ..SimConfig::default() };
//! let output = Simulation::new(config)?.run();
//! println!("{} samples, final K = {}", output.samples.len(), output.samples.last().unwrap().momentum_true);
//! # Ok::<(), zmp_sim::SimError>(())
//! ```

pub mod config;
mod error;
pub mod model;
pub mod sensors;
mod sim;
mod world;

pub use config::{
    AnkleControl, ControllerParams, Disturbance, EncoderConfig, FallConfig, FsrConfig,
    GroundConfig, InitialState, JointConfig, MotorConfig, SensorConfig, ServoConfig, SimConfig,
    TangentialForceMode, Waveform, ZmpMode,
};
pub use error::SimError;
pub use model::RobotModel;
pub use sim::{Event, EventKind, FallReason, Sample, SimOutput, Simulation};
