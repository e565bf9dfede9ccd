//! # zmp-core
//!
//! The physics and the control law of *"A new control method for walking robots based on
//! angular momentum"*: the zero moment point (ZMP) is the **actuating signal** of a feedback
//! loop on the body's angular momentum `K` about a point `Psi` a depth `phi1` below the ankle.
//! The ankle motor puts the ZMP where the law asks, and `dK/dt = k (K_ref - K)` (paper eq. 15).
//!
//! Everything here is `no_std`, allocation-free and generic over `f32` and `f64` through
//! [`Real`]. The planar chain has a number of links fixed at compile time (`N`, the links
//! above the foot), so a model lives in a `static` and the controller tick runs on a
//! microcontroller.
//!
//! ## Convention (see `docs/CONVENTIONS.md` in the repository)
//! REP-103: x forward, y left, z up; motion in the sagittal x–z plane; pitch angles, rates,
//! torques and angular momenta about **+y** (a positive pitch tilts an upright link forward).
//! The paper's counter-clockwise quantities are our *negative* about-+y ones. The origin of the
//! planar chain is the ankle joint; the sole is at `z = -h`; `Psi = (0, -phi1)`. SI units.
//!
//! ## Map
//! - [`sagittal`]: [`Sagittal`] `{ x, z }` for the sagittal plane, [`SolePoint`] `(x, y)` for
//!   the sole plane.
//! - [`model`]: the chain (foot, links, sole, corner sensors), constructible in `const` code.
//! - [`kinematics`]: forward kinematics with the foot flat and still.
//! - [`momentum`]: total mass, centre of mass, linear momentum, angular momentum (eq. 8).
//! - [`reaction`]: moments of eqs. 1–4, the ground reaction, the ZMP from motion, point P.
//! - [`cop`]: centre of pressure from four corner force sensors, with calibration.
//! - [`ankle`]: the ankle torque that puts the reaction through a wanted point (eqs. 5–7).
//! - [`controller`]: the momentum controller (eq. 14 with gain `k`), per-tick, with status.
//! - [`posture`], [`estimator`], [`observer`]: the optional additions to the law (a posture
//!   outer loop, a model-based joint-state estimator, a disturbance observer).
//! - [`reference`](mod@reference): the desktop leg of `models/leg.urdf` as a `const`.
//! - [`any`]: one type for every link count 1..=6 ([`any::AnyChain`], [`any::AnyController`],
//!   [`any::AnyRig`]) for hosts that read the model at run time.
//! - [`dynamics`]: forward and inverse dynamics of the chain on a fixed foot (for closed-loop
//!   checks and host-side simulation without a physics engine).
//! - [`faults`]: sensor-fault detection, which corner cells and encoders a tick believes and
//!   what stands in for the others.
//! - [`batch`]: `K_Psi` and the ZMP from motion of several f64 samples side by side, bit for
//!   bit the scalar path (the kernel of the Python batch `Leg.momentum_and_zmp`).
//! - [`biped`]: the planar biped seen from either foot (both stance chains, the hand-over of
//!   `K`, the law on two feet, the swing leg, the support sequencer).
//! - `status`: [`Status`], the flags of one tick.
//! - `scalar` (private): [`Real`], the scalar trait, with zmp-core's own inline `sin_cos` and
//!   the finiteness tests the tick uses.
//! - `ldl` (private): the square-root-free Cholesky factor of the chain's mass matrix, for the
//!   estimator.
//! - `serde_array` (feature `serde`): const-generic arrays through serde.
//!
//! ## One tick
//!
//! The controller of the paper's desktop leg, one tick with the leg upright and still, its
//! weight evenly on the four corner cells and `K_ref = 0`:
//!
//! ```
//! use zmp_core::{ControllerConfig, MomentumController, TickInput, reference::DESKTOP_LEG};
//!
//! let config = ControllerConfig::for_chain(&DESKTOP_LEG);
//! let mut controller = MomentumController::new(DESKTOP_LEG, config)?;
//! let cell = DESKTOP_LEG.total_mass() * 9.81 / 4.0;
//! let input = TickInput {
//!     q: [0.0; 2],              // encoder angles, rad (joint 0 the ankle)
//!     qd: [0.0; 2],             // encoder rates, rad/s
//!     corner_forces: [cell; 4], // raw corner cells, N
//!     k_ref: 0.0,               // momentum reference, N m s
//!     torques: [0.0; 2],        // last commanded torques (read by the estimator only)
//! };
//! let out = controller.tick(&input);
//! assert_eq!(out.momentum, 0.0); // a still chain has no angular momentum
//! // The ZMP asked for is the centre of pressure's, inside the sole.
//! let sole = DESKTOP_LEG.foot.sole;
//! assert!(sole.heel < out.zmp_command && out.zmp_command < sole.toe);
//! assert!(out.ankle_torque.is_finite());
//! # Ok::<(), zmp_core::ConfigError>(())
//! ```
//!
//! [`MomentumController::tick`] documents each output and status flag.
//!
//! ## Features
//! - `std` (default): the standard library's float functions instead of libm (the
//!   kinematics' `sin_cos` is zmp-core's own either way).
//! - `serde`: `Serialize` and `Deserialize` (no_std, no allocation) on the model
//!   ([`Chain`], [`Foot`], [`Link`], [`Sole`], [`Sagittal`]), the configuration
//!   ([`ControllerSettings`], [`ControllerConfig`], [`TangentialForce`], [`Calibration`]),
//!   [`Status`] (as its bits) and [`FilterState`]. Const-generic arrays go through
//!   the module `serde_array`.
#![cfg_attr(not(any(test, feature = "std")), no_std)]
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

pub mod ankle;
pub mod any;
pub mod batch;
pub mod biped;
pub mod controller;
pub mod cop;
pub mod dynamics;
pub mod estimator;
pub mod faults;
pub mod kinematics;
mod ldl;
pub mod model;
pub mod momentum;
pub mod observer;
pub mod posture;
pub mod reaction;
pub mod reference;
pub mod sagittal;
mod scalar;
#[cfg(feature = "serde")]
pub mod serde_array;
mod status;

pub use controller::{
    ConfigError, ControllerConfig, ControllerSettings, FilterState, JointEstimate,
    MomentumController, OutputSpec, TICK_OUTPUTS, TangentialForce, TickInput, TickOutput,
};
pub use cop::{Calibration, CenterOfPressure, CopReading};
pub use estimator::{EstimatorConfig, JointFriction};
pub use faults::FaultConfig;
pub use kinematics::{BodyState, ChainState, JointState, forward_kinematics};
pub use model::{Chain, Foot, Link, ModelError, Sole};
pub use observer::ObserverConfig;
pub use posture::PostureConfig;
pub use sagittal::{Sagittal, SolePoint};
pub use scalar::Real;
pub use status::{FlagSpec, Status};
