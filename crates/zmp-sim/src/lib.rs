//! # zmp-sim
//!
//! Any planar chain of 1 to 6 revolute joints about +y as a rapier3d-f64 simulation: the
//! paper's desktop leg (Fig. 8) and pendulum rig (Fig. 3) and a 3-joint leg are built in
//! ([`builtin`]: `builtin:leg`, `builtin:pendulum`, `builtin:leg3`), any URDF following their
//! conventions loads ([`model`]). The planar desktop biped (`builtin:biped`) loads as a
//! [`model::BipedModel`] but is not simulated yet: a scenario on it is refused. Its rapier
//! world (module `biped_world`), planar and with every joint held at its angle, is
//! [`BipedWorld`]. The joint on the foot is the ankle, driven by the momentum law (or another
//! [`AnkleControl`]); every other joint is a position servo configured by its URDF name
//! ([`JointConfig`]). The foot is a free dynamic body that
//! touches the ground only through four small corner balls, whose normal forces are read from
//! the contact solver every step. DC servos with current limits drive the joints, with
//! Coulomb and viscous friction; FSR and encoder models give the controller what real sensors
//! would; zmp-core's momentum controller runs in the loop on those readings only. Each tick
//! produces a [`Sample`] of every measured, commanded and true signal, and [`Event`]s mark
//! taps, falls and saturations; [`signals`] declares every logged signal once. The crates'
//! layout and data flow: `docs/ARCHITECTURE.md`; frames and signs: `docs/CONVENTIONS.md`.
//!
//! ## Design
//! - **Multibody joints.** The foot is the free root of one rapier multibody (reduced
//!   coordinates) and the links above it (1 to 6, any planar chain zmp-core takes) hang on
//!   revolute multibody joints. The joints
//!   are then exact (no constraint drift or joint compliance to pollute the ZMP to the
//!   hundredth of a millimetre), joint friction is rapier's per-DoF dry friction
//!   (`frictionloss`, a stick–slip constraint) plus implicit viscous damping, and the
//!   momentum of the chain is carried by its generalised velocities. rapier's default damping
//!   of 0.1 on every DoF, the free root's six included, is zeroed; joint torques enter as
//!   equal and opposite torques on the two bodies of a joint.
//! - **Corner forces.** Each corner is a 2 mm ball collider on the foot; its normal force is
//!   the sum of the normal impulses of its contact manifolds with the ground, divided by the
//!   full step `dt` (the impulses accumulate over the substeps). At rest the four sum to the
//!   weight to better than 1e-5.
//! - **Timing.** One physics step (default 1 ms, 4 solver substeps) per control tick. Each
//!   tick applies the torques commanded at the end of the tick before, steps, then reads the
//!   sensors on the new state and computes the next command: one tick of delay, as on a robot.
//! - **Integration.** Each substep moves the chain and solves the contacts and the joint
//!   limits and friction; the chain's mass matrix and its gravity, coriolis and applied
//!   forces are those of the step's first substep (as rapier's contact constraints' `M⁻¹·Jᵀ`
//!   always were), the joints' viscous damping stays implicit at every substep, and the
//!   bodies' velocities are those of the step's end (the vendored rapier's change 9,
//!   `vendor/rapier3d-f64/PATCHES.md`; built against upstream rapier, the dynamics are rebuilt
//!   at every substep).
//! - **Gravity** is set to −z (REP-103; rapier's default is −y).
//!
//! ## A simulation
//!
//! The built-in leg on every default (the knee holding its initial angle, the ankle on the
//! momentum law with `K_ref = 0`) for a fifth of a second:
//!
//! ```
//! use zmp_sim::{SimConfig, Simulation};
//!
//! let config = SimConfig { duration: 0.2, ..SimConfig::default() };
//! let output = Simulation::new(config)?.run();
//! assert_eq!(output.samples.len(), 200); // one per 1 ms tick
//! let last = output.samples.last().expect("a sample per tick");
//! assert!(last.momentum_true.abs() < 1e-2, "K = {} N m s", last.momentum_true);
//! assert_eq!(output.fall_time, None);
//! # Ok::<(), zmp_sim::SimError>(())
//! ```
//!
//! ## Modules
//! - [`builtin`]: the models compiled in and the resolution of a model reference.
//! - [`model`]: the URDF loader (the rapier bodies and zmp-core's chain from one file, hostile
//!   files refused).
//! - [`config`]: [`SimConfig`], every key of a scenario's `[sim]`, documented and defaulted.
//! - [`sensors`]: the force cells, encoders and DC motors.
//! - [`signals`]: the signal table, every logged signal declared once.
//! - `sim` (private): [`Simulation`], the loop (construction, step, truth, control, falls).
//! - `world` (private): the rapier world, a free foot on four corner balls and the chain as one
//!   multibody.
//! - `faults` (private): the injected sensor faults of `[[sim.faults]]`.
//! - `sample` (private): [`Sample`], [`Event`], [`SimOutput`].
//! - `error` (private): [`SimError`].

pub mod biped_world;
pub mod builtin;
pub mod config;
mod error;
mod faults;
pub mod model;
mod sample;
pub mod sensors;
pub mod signals;
mod sim;
mod world;

pub use biped_world::{BipedWorld, JointHold};
pub use builtin::ResolvedModel;
pub use config::{
    AnkleControl, Disturbance, EncoderConfig, FallConfig, FaultKind, FsrConfig, GroundConfig,
    JointConfig, MAX_FORCE, MAX_TORQUE, MotorConfig, SensorConfig, SensorFault, ServoConfig,
    SimConfig, Waveform, ZmpMode,
};
pub use error::SimError;
pub use model::RobotModel;
pub use sample::{Event, EventKind, FallReason, JointSample, Sample, SimOutput};
pub use sim::{DEFAULT_MAX_STEPS, Simulation};
