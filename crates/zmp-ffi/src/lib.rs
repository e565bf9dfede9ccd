//! # zmp-ffi: the momentum controller of zmp-core for C
//!
//! A C API over zmp-core's `f32` momentum controller ([`zmp_core::any::AnyController`]) for
//! planar chains of 1 to [`ZMP_MAX_LINKS`] links above the foot: `no_std`, no heap, built
//! as a static library (`libzmp_ffi.a`) for the host and for Cortex-M. The header
//! `include/zmp.h` of the repository is generated from this file by cbindgen
//! (`crates/zmp-ffi/cbindgen.toml`); `tests/header.rs` checks it is current.
//!
//! ```c
//! static zmp_controller ctl;                     /* ZMP_CONTROLLER_SIZE bytes, no heap */
//! zmp_model model = zmp_model_desktop_leg();     /* or fill a zmp_model from C */
//! zmp_config config = zmp_config_with_additions(zmp_config_default(&model));
//! if (zmp_controller_init(&ctl, &model, &config) != ZMP_OK) { /* zmp_error_str(code) */ }
//! /* every tick: */
//! zmp_controller_tick(&ctl, &input, &output);    /* never fails: output.status */
//! ```
//!
//! ## Conventions
//! SI units; REP-103 (x forward, z up, pitch about +y), the chain's origin at the ankle
//! joint, the sole at `z = -h` (see `docs/CONVENTIONS.md`). Equation numbers are those of
//! *"A new control method for walking robots based on angular momentum"*.
//!
//! ## No panic reaches C
//! Every entry point checks its pointers (null is reported, never dereferenced) and the
//! controller tick never panics (zmp-core denies `unwrap`, `expect`, `panic!` and slice
//! indexing). A panic would still need a handler in a `no_std` build:
//! - on bare-metal targets (`target_os = "none"`, e.g. `thumbv7em-none-eabihf`) the default
//!   feature `panic-handler` provides a `#[panic_handler]` that executes a permanently
//!   undefined instruction (`udf`: a HardFault the firmware's handler sees) on Arm, and spins
//!   elsewhere. Build with `--no-default-features` to link the rlib into Rust firmware that
//!   has its own handler. The C firmware of `examples/firmware-c` checks that its linked
//!   image contains no panic path at all.
//! - on hosted targets the crate links `std` and uses its handler; an unwinding panic at
//!   an `extern "C"` boundary aborts the process (Rust ≥ 1.81), so nothing unwinds into C.
//!
//! ## The state C allocates
//! The controller is opaque: [`zmp_controller`] is [`ZMP_CONTROLLER_SIZE`] bytes aligned to
//! [`ZMP_CONTROLLER_ALIGN`], checked at compile time against the Rust controller. It is not
//! thread-safe: one controller per control loop, or a lock around it.
#![no_std]
#![allow(unsafe_code)]
#![allow(non_camel_case_types)]
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::undocumented_unsafe_blocks
)]

#[cfg(not(target_os = "none"))]
extern crate std;

use core::ffi::{CStr, c_char};
use zmp_core::any::{AnyChain, AnyController, MAX_LINKS};
use zmp_core::{
    Calibration, Chain, ConfigError, ControllerConfig, EstimatorConfig, FaultConfig, FilterState,
    Foot, JointEstimate, JointFriction, Link, ModelError, ObserverConfig, PostureConfig, Sagittal,
    Sole, SolePoint, Status, TangentialForce, TickOutput,
};

/// The most links above the foot a model may have (the chain's joints; joint 0 is the ankle).
pub const ZMP_MAX_LINKS: usize = 6;
const _: () = assert!(ZMP_MAX_LINKS == MAX_LINKS);

// ---------------------------------------------------------------------------------------
// Status flags
// ---------------------------------------------------------------------------------------

/// Status of a tick: nothing to report, the law was applied as computed.
pub const ZMP_STATUS_OK: u32 = 0;
/// The wanted ZMP lay outside the sole minus its margin and was moved onto that edge.
pub const ZMP_STATUS_CLAMPED: u32 = 1 << 0;
/// The ankle torque exceeded its limit and was saturated.
pub const ZMP_STATUS_SATURATED: u32 = 1 << 1;
/// The total normal force was below the minimum: the foot is not (reliably) on the ground;
/// the ankle torque is the safe zero.
pub const ZMP_STATUS_UNLOADED: u32 = 1 << 2;
/// A joint angle or rate was not finite; the ankle torque is the safe zero.
pub const ZMP_STATUS_INVALID_JOINT: u32 = 1 << 3;
/// A corner force reading was not finite; the ankle torque is the safe zero.
pub const ZMP_STATUS_INVALID_FORCE: u32 = 1 << 4;
/// The momentum reference `K_ref` was not finite; the ankle torque is the safe zero.
pub const ZMP_STATUS_INVALID_REFERENCE: u32 = 1 << 5;
/// Finite but extreme inputs overflowed: each output that would not be finite is zero, and
/// the ankle torque is the safe zero.
pub const ZMP_STATUS_OVERFLOW: u32 = 1 << 6;
/// A joint torque of the input was not finite: the estimator predicted without the model
/// this tick. The law is still applied (not part of `ZMP_STATUS_INVALID`).
pub const ZMP_STATUS_INVALID_TORQUE: u32 = 1 << 7;
/// Fault detection: a loaded cell held a bit-identical reading for `stale_time` while another
/// cell's changed (stuck).
pub const ZMP_STATUS_CELL_STUCK: u32 = 1 << 8;
/// Fault detection: the two cells of a pair disagreed, or a cell changed by more than a
/// quarter of the weight in one tick (dead, biased, spiking, noisy); the model named the cell.
pub const ZMP_STATUS_CELL_IMPLAUSIBLE: u32 = 1 << 9;
/// Fault detection: a joint angle jumped beyond `max_angle_step`; absorbed as an offset.
pub const ZMP_STATUS_ENCODER_JUMP: u32 = 1 << 10;
/// Fault detection: a joint angle held while its rate said it moved; dead-reckoned.
pub const ZMP_STATUS_ENCODER_STALE: u32 = 1 << 11;
/// Fault detection: every reading was bit for bit the last tick's (a dropped tick); the last
/// output is repeated.
pub const ZMP_STATUS_INPUT_REPEATED: u32 = 1 << 12;
/// Fallback: a cell is excluded and its partner stands in for it. The law is applied.
pub const ZMP_STATUS_CELLS_DEGRADED: u32 = 1 << 13;
/// Fallback: both cells of a pair are excluded: `F_N` is the weight, the CoP from eq. (6).
/// The law is applied.
pub const ZMP_STATUS_SAFE_MODE: u32 = 1 << 14;
/// Fault detection: corner cell 0 is not believed this tick.
pub const ZMP_STATUS_CELL0_EXCLUDED: u32 = 1 << 16;
/// Fault detection: corner cell 1 is not believed this tick.
pub const ZMP_STATUS_CELL1_EXCLUDED: u32 = 1 << 17;
/// Fault detection: corner cell 2 is not believed this tick.
pub const ZMP_STATUS_CELL2_EXCLUDED: u32 = 1 << 18;
/// Fault detection: corner cell 3 is not believed this tick.
pub const ZMP_STATUS_CELL3_EXCLUDED: u32 = 1 << 19;
/// Fault detection: the encoder of joint 0 (the ankle) is not trusted this tick.
pub const ZMP_STATUS_ENCODER0_DISTRUSTED: u32 = 1 << 20;
/// Fault detection: the encoder of joint 1 is not trusted this tick.
pub const ZMP_STATUS_ENCODER1_DISTRUSTED: u32 = 1 << 21;
/// Fault detection: the encoder of joint 2 is not trusted this tick.
pub const ZMP_STATUS_ENCODER2_DISTRUSTED: u32 = 1 << 22;
/// Fault detection: the encoder of joint 3 is not trusted this tick.
pub const ZMP_STATUS_ENCODER3_DISTRUSTED: u32 = 1 << 23;
/// Fault detection: the encoder of joint 4 is not trusted this tick.
pub const ZMP_STATUS_ENCODER4_DISTRUSTED: u32 = 1 << 24;
/// Fault detection: the encoder of joint 5 is not trusted this tick.
pub const ZMP_STATUS_ENCODER5_DISTRUSTED: u32 = 1 << 25;
/// The flags that mean the law was not applied because an input the law needs was invalid
/// or overflowed (with `ZMP_STATUS_UNLOADED`, every flag for which the ankle torque is the
/// safe zero).
pub const ZMP_STATUS_INVALID: u32 = ZMP_STATUS_INVALID_JOINT
    | ZMP_STATUS_INVALID_FORCE
    | ZMP_STATUS_INVALID_REFERENCE
    | ZMP_STATUS_OVERFLOW;
/// Set by this C API only (zmp-core never sets bit 31): the tick was not run because the
/// controller was not initialised by a successful `zmp_controller_init` or the input was
/// null. Every output is zero, the ankle torque too.
pub const ZMP_STATUS_NOT_RUN: u32 = 0x8000_0000;

/// Each exported flag with zmp-core's flag and its name: the tests check that this table
/// names every bit zmp-core names, so a new core flag fails them until its constant is
/// added above and here.
pub const STATUS_FLAGS: [(u32, Status, &str); 25] = [
    (ZMP_STATUS_CLAMPED, Status::CLAMPED, "ZMP_STATUS_CLAMPED"),
    (
        ZMP_STATUS_SATURATED,
        Status::SATURATED,
        "ZMP_STATUS_SATURATED",
    ),
    (ZMP_STATUS_UNLOADED, Status::UNLOADED, "ZMP_STATUS_UNLOADED"),
    (
        ZMP_STATUS_INVALID_JOINT,
        Status::INVALID_JOINT,
        "ZMP_STATUS_INVALID_JOINT",
    ),
    (
        ZMP_STATUS_INVALID_FORCE,
        Status::INVALID_FORCE,
        "ZMP_STATUS_INVALID_FORCE",
    ),
    (
        ZMP_STATUS_INVALID_REFERENCE,
        Status::INVALID_REFERENCE,
        "ZMP_STATUS_INVALID_REFERENCE",
    ),
    (ZMP_STATUS_OVERFLOW, Status::OVERFLOW, "ZMP_STATUS_OVERFLOW"),
    (
        ZMP_STATUS_INVALID_TORQUE,
        Status::INVALID_TORQUE,
        "ZMP_STATUS_INVALID_TORQUE",
    ),
    (
        ZMP_STATUS_CELL_STUCK,
        Status::CELL_STUCK,
        "ZMP_STATUS_CELL_STUCK",
    ),
    (
        ZMP_STATUS_CELL_IMPLAUSIBLE,
        Status::CELL_IMPLAUSIBLE,
        "ZMP_STATUS_CELL_IMPLAUSIBLE",
    ),
    (
        ZMP_STATUS_ENCODER_JUMP,
        Status::ENCODER_JUMP,
        "ZMP_STATUS_ENCODER_JUMP",
    ),
    (
        ZMP_STATUS_ENCODER_STALE,
        Status::ENCODER_STALE,
        "ZMP_STATUS_ENCODER_STALE",
    ),
    (
        ZMP_STATUS_INPUT_REPEATED,
        Status::INPUT_REPEATED,
        "ZMP_STATUS_INPUT_REPEATED",
    ),
    (
        ZMP_STATUS_CELLS_DEGRADED,
        Status::CELLS_DEGRADED,
        "ZMP_STATUS_CELLS_DEGRADED",
    ),
    (
        ZMP_STATUS_SAFE_MODE,
        Status::SAFE_MODE,
        "ZMP_STATUS_SAFE_MODE",
    ),
    (
        ZMP_STATUS_CELL0_EXCLUDED,
        Status::cell(0),
        "ZMP_STATUS_CELL0_EXCLUDED",
    ),
    (
        ZMP_STATUS_CELL1_EXCLUDED,
        Status::cell(1),
        "ZMP_STATUS_CELL1_EXCLUDED",
    ),
    (
        ZMP_STATUS_CELL2_EXCLUDED,
        Status::cell(2),
        "ZMP_STATUS_CELL2_EXCLUDED",
    ),
    (
        ZMP_STATUS_CELL3_EXCLUDED,
        Status::cell(3),
        "ZMP_STATUS_CELL3_EXCLUDED",
    ),
    (
        ZMP_STATUS_ENCODER0_DISTRUSTED,
        Status::encoder(0),
        "ZMP_STATUS_ENCODER0_DISTRUSTED",
    ),
    (
        ZMP_STATUS_ENCODER1_DISTRUSTED,
        Status::encoder(1),
        "ZMP_STATUS_ENCODER1_DISTRUSTED",
    ),
    (
        ZMP_STATUS_ENCODER2_DISTRUSTED,
        Status::encoder(2),
        "ZMP_STATUS_ENCODER2_DISTRUSTED",
    ),
    (
        ZMP_STATUS_ENCODER3_DISTRUSTED,
        Status::encoder(3),
        "ZMP_STATUS_ENCODER3_DISTRUSTED",
    ),
    (
        ZMP_STATUS_ENCODER4_DISTRUSTED,
        Status::encoder(4),
        "ZMP_STATUS_ENCODER4_DISTRUSTED",
    ),
    (
        ZMP_STATUS_ENCODER5_DISTRUSTED,
        Status::encoder(5),
        "ZMP_STATUS_ENCODER5_DISTRUSTED",
    ),
];

#[allow(clippy::indexing_slicing)] // compile time only: an out-of-range index fails the build
const fn flags_match() -> bool {
    let mut i = 0;
    while i < STATUS_FLAGS.len() {
        if STATUS_FLAGS[i].0 != STATUS_FLAGS[i].1.bits() {
            return false;
        }
        i += 1;
    }
    ZMP_STATUS_INVALID == Status::INVALID.bits()
}
const _: () = assert!(
    flags_match(),
    "a ZMP_STATUS_* constant differs from zmp-core's flag"
);

// ---------------------------------------------------------------------------------------
// Error codes
// ---------------------------------------------------------------------------------------

/// Success.
pub const ZMP_OK: i32 = 0;
/// A pointer argument was null.
pub const ZMP_ERR_NULL_POINTER: i32 = 1;
/// The controller was not initialised by a successful `zmp_controller_init`.
pub const ZMP_ERR_NOT_INITIALIZED: i32 = 2;
/// `zmp_config.tangential.kind` is none of the `ZMP_TANGENTIAL_*` values.
pub const ZMP_ERR_TANGENTIAL_KIND: i32 = 3;
/// Model: a number in the model is NaN or infinite.
pub const ZMP_ERR_MODEL_NOT_FINITE: i32 = 10;
/// Model: a link (the foot or one above it) has a mass that is not positive.
pub const ZMP_ERR_MODEL_NON_POSITIVE_MASS: i32 = 11;
/// Model: a link has a negative moment of inertia.
pub const ZMP_ERR_MODEL_NEGATIVE_INERTIA: i32 = 12;
/// Model: the sole's heel is not behind its toe, or its right edge not right of its left.
pub const ZMP_ERR_MODEL_EMPTY_SOLE: i32 = 13;
/// Model: a corner sensor lies outside the sole rectangle.
pub const ZMP_ERR_MODEL_CORNER_OUTSIDE_SOLE: i32 = 14;
/// Model: the four corners do not span the sole (the centre of pressure is undetermined).
pub const ZMP_ERR_MODEL_DEGENERATE_CORNERS: i32 = 15;
/// Model: the ankle height is negative.
pub const ZMP_ERR_MODEL_NEGATIVE_ANKLE_HEIGHT: i32 = 16;
/// Model: the first link's joint is not at the ankle, `(0, 0)`.
pub const ZMP_ERR_MODEL_FIRST_JOINT_NOT_AT_ANKLE: i32 = 17;
/// Model: gravity is not positive.
pub const ZMP_ERR_MODEL_NON_POSITIVE_GRAVITY: i32 = 18;
/// Model: `n_links` is not 1 to `ZMP_MAX_LINKS`.
pub const ZMP_ERR_MODEL_LINK_COUNT: i32 = 19;
/// Configuration: the gain `k` is negative or not finite.
pub const ZMP_ERR_GAIN: i32 = 30;
/// Configuration: `phi1` is not finite.
pub const ZMP_ERR_PHI1: i32 = 31;
/// Configuration: the sole margin is negative, not finite, or leaves no room on the sole.
pub const ZMP_ERR_SOLE_MARGIN: i32 = 32;
/// Configuration: the torque limit is not positive and finite.
pub const ZMP_ERR_TORQUE_LIMIT: i32 = 33;
/// Configuration: the minimum normal force is not positive and finite.
pub const ZMP_ERR_MIN_NORMAL_FORCE: i32 = 34;
/// Configuration: the tick period is not positive and finite, or `1/dt` overflows.
pub const ZMP_ERR_DT: i32 = 35;
/// Configuration: the `F_T` filter cut-off is not positive and finite.
pub const ZMP_ERR_CUTOFF: i32 = 36;
/// Configuration: a calibration gain or offset is not finite.
pub const ZMP_ERR_CALIBRATION: i32 = 37;
/// Configuration: the posture loop's `x_ref` is not finite or its rate negative or not
/// finite.
pub const ZMP_ERR_POSTURE: i32 = 38;
/// Configuration: the estimator's noise levels are not positive and finite.
pub const ZMP_ERR_ESTIMATOR: i32 = 39;
/// Configuration: the observer's rate is negative or not finite.
pub const ZMP_ERR_OBSERVER: i32 = 40;
/// Configuration: `F_T` from the model (`ZMP_TANGENTIAL_MODEL`) needs the estimator.
pub const ZMP_ERR_MODEL_NEEDS_ESTIMATOR: i32 = 41;

/// Configuration: a fault-detection threshold is not positive and finite.
pub const ZMP_ERR_FAULT_DETECTION: i32 = 42;
/// Configuration: fault detection needs the four corners in two pairs of equal `x` (heel,
/// toe), mirrored in `y`.
pub const ZMP_ERR_CORNER_PAIRS: i32 = 43;

/// Every error code with its name and meaning, as `zmp_error_str` gives it.
pub const ERRORS: [(i32, &CStr); 28] = [
    (ZMP_OK, c"ZMP_OK: success"),
    (ZMP_ERR_NULL_POINTER, c"ZMP_ERR_NULL_POINTER: a pointer argument is null"),
    (
        ZMP_ERR_NOT_INITIALIZED,
        c"ZMP_ERR_NOT_INITIALIZED: the controller was not initialised by zmp_controller_init",
    ),
    (
        ZMP_ERR_TANGENTIAL_KIND,
        c"ZMP_ERR_TANGENTIAL_KIND: tangential.kind is not a ZMP_TANGENTIAL_* value",
    ),
    (
        ZMP_ERR_MODEL_NOT_FINITE,
        c"ZMP_ERR_MODEL_NOT_FINITE: a model parameter is NaN or infinite",
    ),
    (
        ZMP_ERR_MODEL_NON_POSITIVE_MASS,
        c"ZMP_ERR_MODEL_NON_POSITIVE_MASS: a link (or the foot) has a mass that is not > 0",
    ),
    (
        ZMP_ERR_MODEL_NEGATIVE_INERTIA,
        c"ZMP_ERR_MODEL_NEGATIVE_INERTIA: a link has a negative inertia",
    ),
    (
        ZMP_ERR_MODEL_EMPTY_SOLE,
        c"ZMP_ERR_MODEL_EMPTY_SOLE: the sole rectangle is empty (heel >= toe or right >= left)",
    ),
    (
        ZMP_ERR_MODEL_CORNER_OUTSIDE_SOLE,
        c"ZMP_ERR_MODEL_CORNER_OUTSIDE_SOLE: a corner sensor lies outside the sole",
    ),
    (
        ZMP_ERR_MODEL_DEGENERATE_CORNERS,
        c"ZMP_ERR_MODEL_DEGENERATE_CORNERS: the corner sensors do not span the sole in x and y",
    ),
    (
        ZMP_ERR_MODEL_NEGATIVE_ANKLE_HEIGHT,
        c"ZMP_ERR_MODEL_NEGATIVE_ANKLE_HEIGHT: the ankle height is negative",
    ),
    (
        ZMP_ERR_MODEL_FIRST_JOINT_NOT_AT_ANKLE,
        c"ZMP_ERR_MODEL_FIRST_JOINT_NOT_AT_ANKLE: the first link's joint must be at the ankle, (0, 0)",
    ),
    (
        ZMP_ERR_MODEL_NON_POSITIVE_GRAVITY,
        c"ZMP_ERR_MODEL_NON_POSITIVE_GRAVITY: gravity must be > 0",
    ),
    (
        ZMP_ERR_MODEL_LINK_COUNT,
        c"ZMP_ERR_MODEL_LINK_COUNT: n_links must be 1 to ZMP_MAX_LINKS",
    ),
    (ZMP_ERR_GAIN, c"ZMP_ERR_GAIN: gain k must be finite and >= 0"),
    (ZMP_ERR_PHI1, c"ZMP_ERR_PHI1: phi1 must be finite"),
    (
        ZMP_ERR_SOLE_MARGIN,
        c"ZMP_ERR_SOLE_MARGIN: sole margin must be finite, >= 0 and less than half the sole length",
    ),
    (
        ZMP_ERR_TORQUE_LIMIT,
        c"ZMP_ERR_TORQUE_LIMIT: torque limit must be finite and > 0",
    ),
    (
        ZMP_ERR_MIN_NORMAL_FORCE,
        c"ZMP_ERR_MIN_NORMAL_FORCE: minimum normal force must be finite and > 0",
    ),
    (
        ZMP_ERR_DT,
        c"ZMP_ERR_DT: dt must be finite and > 0, with a finite 1/dt",
    ),
    (
        ZMP_ERR_CUTOFF,
        c"ZMP_ERR_CUTOFF: F_T filter cut-off must be finite and > 0",
    ),
    (
        ZMP_ERR_CALIBRATION,
        c"ZMP_ERR_CALIBRATION: calibration gains and offsets must be finite",
    ),
    (
        ZMP_ERR_POSTURE,
        c"ZMP_ERR_POSTURE: posture x_ref must be finite and its rate finite and >= 0",
    ),
    (
        ZMP_ERR_ESTIMATOR,
        c"ZMP_ERR_ESTIMATOR: estimator angle and acceleration noise must be finite and > 0",
    ),
    (
        ZMP_ERR_OBSERVER,
        c"ZMP_ERR_OBSERVER: observer rate must be finite and >= 0",
    ),
    (
        ZMP_ERR_MODEL_NEEDS_ESTIMATOR,
        c"ZMP_ERR_MODEL_NEEDS_ESTIMATOR: tangential kind ZMP_TANGENTIAL_MODEL needs the estimator",
    ),
    (
        ZMP_ERR_FAULT_DETECTION,
        c"ZMP_ERR_FAULT_DETECTION: fault detection thresholds must be finite and > 0",
    ),
    (
        ZMP_ERR_CORNER_PAIRS,
        c"ZMP_ERR_CORNER_PAIRS: fault detection needs the corners in two pairs of equal x, mirrored in y",
    ),
];

/// The code of a model error (an exhaustive match: a new `ModelError` kind does not
/// compile until it has a code).
pub const fn model_error_code(e: ModelError) -> i32 {
    match e {
        ModelError::NotFinite => ZMP_ERR_MODEL_NOT_FINITE,
        ModelError::NonPositiveMass { .. } => ZMP_ERR_MODEL_NON_POSITIVE_MASS,
        ModelError::NegativeInertia { .. } => ZMP_ERR_MODEL_NEGATIVE_INERTIA,
        ModelError::EmptySole => ZMP_ERR_MODEL_EMPTY_SOLE,
        ModelError::CornerOutsideSole => ZMP_ERR_MODEL_CORNER_OUTSIDE_SOLE,
        ModelError::DegenerateCorners => ZMP_ERR_MODEL_DEGENERATE_CORNERS,
        ModelError::NegativeAnkleHeight => ZMP_ERR_MODEL_NEGATIVE_ANKLE_HEIGHT,
        ModelError::FirstJointNotAtAnkle => ZMP_ERR_MODEL_FIRST_JOINT_NOT_AT_ANKLE,
        ModelError::NonPositiveGravity => ZMP_ERR_MODEL_NON_POSITIVE_GRAVITY,
        ModelError::LinkCount { .. } => ZMP_ERR_MODEL_LINK_COUNT,
    }
}

/// The code of a configuration error (exhaustive, as `model_error_code`).
pub const fn config_error_code(e: ConfigError) -> i32 {
    match e {
        ConfigError::Model(m) => model_error_code(m),
        ConfigError::Gain => ZMP_ERR_GAIN,
        ConfigError::Phi1 => ZMP_ERR_PHI1,
        ConfigError::SoleMargin => ZMP_ERR_SOLE_MARGIN,
        ConfigError::TorqueLimit => ZMP_ERR_TORQUE_LIMIT,
        ConfigError::MinNormalForce => ZMP_ERR_MIN_NORMAL_FORCE,
        ConfigError::Dt => ZMP_ERR_DT,
        ConfigError::Cutoff => ZMP_ERR_CUTOFF,
        ConfigError::Calibration => ZMP_ERR_CALIBRATION,
        ConfigError::Posture => ZMP_ERR_POSTURE,
        ConfigError::Estimator => ZMP_ERR_ESTIMATOR,
        ConfigError::Observer => ZMP_ERR_OBSERVER,
        ConfigError::ModelNeedsEstimator => ZMP_ERR_MODEL_NEEDS_ESTIMATOR,
        ConfigError::FaultDetection => ZMP_ERR_FAULT_DETECTION,
        ConfigError::CornerPairs => ZMP_ERR_CORNER_PAIRS,
    }
}

/// The name and meaning of an error code, a static NUL-terminated string
/// (`"ZMP_ERR_GAIN: gain k must be finite and >= 0"`); `"unknown zmp error code"` for a
/// number that is no code. Never null.
#[unsafe(no_mangle)]
pub extern "C" fn zmp_error_str(code: i32) -> *const c_char {
    ERRORS
        .iter()
        .find(|(c, _)| *c == code)
        .map_or(c"unknown zmp error code", |(_, s)| *s)
        .as_ptr()
}

// ---------------------------------------------------------------------------------------
// The model
// ---------------------------------------------------------------------------------------

/// A point or vector `(x, z)` of the sagittal plane, m (x forward, z up).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_sagittal {
    /// Forward component, m.
    pub x: f32,
    /// Upward component, m.
    pub z: f32,
}

/// A point `(x, y)` of the sole plane, m, relative to the point below the ankle.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_sole_point {
    /// Forward, m.
    pub x: f32,
    /// Left, m.
    pub y: f32,
}

/// The sole rectangle, the support region of the ZMP, m, relative to the point below the
/// ankle.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_sole {
    /// x of the heel edge, m (negative: behind the ankle).
    pub heel: f32,
    /// x of the toe edge, m.
    pub toe: f32,
    /// y of the right edge, m (usually negative).
    pub right: f32,
    /// y of the left edge, m.
    pub left: f32,
}

/// Link 0: the foot, flat and still on the ground while the controller runs.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_foot {
    /// Mass `m_0` of the foot, kg (its weight enters the ankle torque, eq. 6).
    pub mass: f32,
    /// Centre of mass `(x_0, z_0)` relative to the ankle, m.
    pub com: zmp_sagittal,
    /// Height `h` of the ankle axis above the sole, m (the sole is at `z = -h`).
    pub ankle_height: f32,
    /// The sole rectangle.
    pub sole: zmp_sole,
    /// Positions of the four corner force sensors on the sole plane, m; the order is the
    /// order of `zmp_input.corner_forces`.
    pub corners: [zmp_sole_point; 4],
}

/// A rigid link above the foot, attached to its parent by a revolute joint about +y.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_link {
    /// Mass, kg.
    pub mass: f32,
    /// Moment of inertia about the axis through the centre of mass parallel to y, kg m².
    pub inertia: f32,
    /// Centre of mass `(x, z)` in the link frame (origin at this link's joint, axes rotated
    /// by the link's absolute pitch), m.
    pub com: zmp_sagittal,
    /// Position `(x, z)` of this link's joint in the parent's frame, m; `(0, 0)` for the
    /// first link (its parent is the foot, whose origin is the ankle joint).
    pub joint: zmp_sagittal,
}

/// The planar chain: the foot and `n_links` links above it (joint `i` connects link `i - 1`,
/// or the foot for `i = 0`, to link `i`; joint 0 is the ankle). Entries of `links` past
/// `n_links` are ignored.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_model {
    /// Gravitational acceleration `g`, m/s², acting along -z.
    pub gravity: f32,
    /// The foot (link 0 of the paper).
    pub foot: zmp_foot,
    /// The number of links above the foot, 1 to `ZMP_MAX_LINKS`.
    pub n_links: u32,
    /// Links 1..=n of the paper (index 0 is the shank on the ankle).
    pub links: [zmp_link; ZMP_MAX_LINKS],
}

impl From<Sagittal<f32>> for zmp_sagittal {
    fn from(Sagittal { x, z }: Sagittal<f32>) -> Self {
        Self { x, z }
    }
}

impl From<zmp_sagittal> for Sagittal<f32> {
    fn from(zmp_sagittal { x, z }: zmp_sagittal) -> Self {
        Sagittal::new(x, z)
    }
}

impl From<SolePoint<f32>> for zmp_sole_point {
    fn from(p: SolePoint<f32>) -> Self {
        Self { x: p.x, y: p.y }
    }
}

impl From<zmp_sole_point> for SolePoint<f32> {
    fn from(zmp_sole_point { x, y }: zmp_sole_point) -> Self {
        SolePoint::new(x, y)
    }
}

impl From<Link<f32>> for zmp_link {
    fn from(l: Link<f32>) -> Self {
        let Link {
            mass,
            inertia,
            com,
            joint,
        } = l;
        Self {
            mass,
            inertia,
            com: com.into(),
            joint: joint.into(),
        }
    }
}

impl From<zmp_link> for Link<f32> {
    fn from(l: zmp_link) -> Self {
        Link {
            mass: l.mass,
            inertia: l.inertia,
            com: l.com.into(),
            joint: l.joint.into(),
        }
    }
}

impl From<Foot<f32>> for zmp_foot {
    fn from(f: Foot<f32>) -> Self {
        let Foot {
            mass,
            com,
            ankle_height,
            sole,
            corners,
        } = f;
        let Sole {
            heel,
            toe,
            right,
            left,
        } = sole;
        Self {
            mass,
            com: com.into(),
            ankle_height,
            sole: zmp_sole {
                heel,
                toe,
                right,
                left,
            },
            corners: corners.map(Into::into),
        }
    }
}

impl From<zmp_foot> for Foot<f32> {
    fn from(f: zmp_foot) -> Self {
        Foot {
            mass: f.mass,
            com: f.com.into(),
            ankle_height: f.ankle_height,
            sole: Sole {
                heel: f.sole.heel,
                toe: f.sole.toe,
                right: f.sole.right,
                left: f.sole.left,
            },
            corners: f.corners.map(Into::into),
        }
    }
}

impl zmp_model {
    /// The model of a Rust chain of any link count.
    pub fn from_chain(chain: &AnyChain<f32>) -> Self {
        let mut links = [zmp_link::default(); ZMP_MAX_LINKS];
        for (slot, link) in links.iter_mut().zip(chain.links()) {
            *slot = (*link).into();
        }
        Self {
            gravity: chain.gravity(),
            foot: (*chain.foot()).into(),
            n_links: chain.n() as u32,
            links,
        }
    }

    /// The Rust chain, validated (`Chain::validate`).
    pub fn to_chain(&self) -> Result<AnyChain<f32>, ModelError> {
        let n = self.n_links as usize;
        let links = self.links.map(Link::from);
        let links = links.get(..n).ok_or(ModelError::LinkCount { links: n })?;
        AnyChain::new(self.gravity, self.foot.into(), links)
    }
}

/// The desktop leg of `models/leg.urdf` (zmp-core's `reference::DESKTOP_LEG`, rounded to
/// f32): a 0.25 kg foot with a 160 × 80 mm sole and the ankle 40 mm above it, a 0.35 kg
/// shank of 160 mm and a 0.45 kg upper link; `n_links` = 2 (ankle, knee).
#[unsafe(no_mangle)]
pub extern "C" fn zmp_model_desktop_leg() -> zmp_model {
    zmp_model::from_chain(&AnyChain::N2(
        zmp_core::reference::DESKTOP_LEG.cast::<f32>(),
    ))
}

// ---------------------------------------------------------------------------------------
// The configuration
// ---------------------------------------------------------------------------------------

/// `zmp_tangential.kind`: quasi-static, `F_T = 0`.
pub const ZMP_TANGENTIAL_ZERO: u32 = 0;
/// `zmp_tangential.kind`: `F_T = dP_x/dt` by differencing the encoders' linear momentum,
/// low-pass filtered at `cutoff` Hz (the default, 30 Hz).
pub const ZMP_TANGENTIAL_MOMENTUM_DERIVATIVE: u32 = 1;
/// `zmp_tangential.kind`: `F_T = dP_x/dt` from the chain's dynamics under the last hold's
/// torques; needs the estimator.
pub const ZMP_TANGENTIAL_MODEL: u32 = 2;

/// Where the controller takes the tangential ground force `F_T` from (it enters the ankle
/// torque wherever `phi1 != 0`, eq. 6).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_tangential {
    /// One of `ZMP_TANGENTIAL_ZERO`, `ZMP_TANGENTIAL_MOMENTUM_DERIVATIVE`,
    /// `ZMP_TANGENTIAL_MODEL`.
    pub kind: u32,
    /// Cut-off of the low-pass filter, Hz (read with `ZMP_TANGENTIAL_MOMENTUM_DERIVATIVE`
    /// only).
    pub cutoff: f32,
}

/// Per-cell linear calibration of the corner sensors: `f_k = gain_k (raw_k - offset_k)`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_calibration {
    /// Gain of each cell, N per raw unit.
    pub gain: [f32; 4],
    /// Offset of each cell (the raw reading at zero load), raw units.
    pub offset: [f32; 4],
}

/// The posture outer loop: `K_ref = K_user - M z~ lambda (x_c - x_ref)`, so the centre of
/// mass returns over `x_ref` instead of creeping.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_posture {
    /// Non-zero: the loop is on.
    pub enabled: u32,
    /// Where the whole centre of mass is held, x relative to the ankle, m.
    pub x_ref: f32,
    /// Non-zero: `rate` is used; zero: the critically damped `lambda = k / 4`.
    pub has_rate: u32,
    /// Rate `lambda` of the return, 1/s.
    pub rate: f32,
}

/// The model-based estimator of the joint state (a steady-state Kalman filter per joint,
/// driven by the chain's dynamics under the last hold's torques).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_estimator {
    /// Non-zero: the estimator is on.
    pub enabled: u32,
    /// Standard deviation `sigma_q` of an encoder's angle error, rad.
    pub angle_noise: f32,
    /// Standard deviation `sigma_a` of the model's acceleration error, rad/s².
    pub acceleration_noise: f32,
    /// Non-zero: the joints' friction below is in the model (zmp-core's `JointFriction`).
    pub has_friction: u32,
    /// Coulomb friction per joint, N m (>= 0), joint 0 (the ankle) first; the entries
    /// beyond the chain's joints are ignored.
    pub coulomb: [f32; ZMP_MAX_LINKS],
    /// Viscous friction per joint, N m s/rad (>= 0).
    pub viscous: [f32; ZMP_MAX_LINKS],
    /// The rate over which the Coulomb term ramps from 0 to its value, rad/s (> 0).
    pub stiction_rate: f32,
}

/// The disturbance observer on the momentum balance `dK/dt = G - F_N delta' + d`: the
/// unmodelled moment `d` (friction, contact compliance) estimated and cancelled.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_observer {
    /// Non-zero: the observer is on.
    pub enabled: u32,
    /// Non-zero: `rate` is used; zero: four times the gain `k`.
    pub has_rate: u32,
    /// Rate `lambda_d` at which the estimate follows the disturbance, 1/s.
    pub rate: f32,
}

/// Sensor-fault detection (zmp-core's `FaultConfig`): cells checked against their pair
/// partner and the model, encoders against their rate, dropped ticks.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_fault_detection {
    /// Non-zero: detection is on.
    pub enabled: u32,
    /// Disagreement allowed between the two cells of a pair, N.
    pub cell_tolerance: f32,
    /// The part of the pair's mean load the two cells may differ by.
    pub cell_relative: f32,
    /// How long a loaded cell may hold a bit-identical reading before it is stuck, s.
    pub stale_time: f32,
    /// How long a faulty sensor must read plausibly before it is believed again, s.
    pub clear_time: f32,
    /// Largest change of a joint angle in one tick beyond `q + q_dot dt`, rad.
    pub max_angle_step: f32,
    /// The motion the trusted rate must predict before an unchanged angle is stale, rad.
    pub stale_motion: f32,
    /// Cut-off of the detector's own rate of a distrusted joint, Hz.
    pub rate_cutoff: f32,
}

/// The controller's parameters (zmp-core's `ControllerConfig`): the law is
/// `delta'_law = (G + d + k (K_Psi - K_ref)) / F_N` (eq. 14 with gain `k`), so that
/// `dK_Psi/dt = k (K_ref - K_Psi)` (eq. 15).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_config {
    /// Gain `k` of the law, 1/s (`k = 1` is the paper's eq. 14).
    pub gain: f32,
    /// Depth `phi1` of the reference point `Psi` below the ankle, m (`h` puts it on the
    /// ground).
    pub phi1: f32,
    /// Margin kept between the commanded ZMP and the heel and toe edges, m.
    pub sole_margin: f32,
    /// Limit of the ankle torque magnitude, N m.
    pub torque_limit: f32,
    /// Normal force below which the foot counts as unloaded, N.
    pub min_normal_force: f32,
    /// Tick period, s.
    pub dt: f32,
    /// Source of the tangential force `F_T`.
    pub tangential: zmp_tangential,
    /// Calibration of the four corner cells.
    pub calibration: zmp_calibration,
    /// The posture outer loop.
    pub posture: zmp_posture,
    /// The joint-state estimator.
    pub estimator: zmp_estimator,
    /// The disturbance observer.
    pub observer: zmp_observer,
    /// Sensor-fault detection.
    pub fault_detection: zmp_fault_detection,
}

impl zmp_config {
    /// The C configuration of a Rust one. An addition that is off keeps its default
    /// parameters, so setting its `enabled` from C turns it on at its defaults.
    pub fn from_rust(config: &ControllerConfig<f32>) -> Self {
        let ControllerConfig {
            gain,
            phi1,
            sole_margin,
            torque_limit,
            min_normal_force,
            dt,
            tangential_force,
            calibration: Calibration { gain: cg, offset },
            posture,
            estimator,
            observer,
            fault_detection,
        } = *config;
        let default_cutoff = match TangentialForce::<f32>::default() {
            TangentialForce::MomentumDerivative { cutoff } => cutoff,
            TangentialForce::Zero | TangentialForce::Model => 30.0,
        };
        let tangential = match tangential_force {
            TangentialForce::Zero => (ZMP_TANGENTIAL_ZERO, default_cutoff),
            TangentialForce::MomentumDerivative { cutoff } => {
                (ZMP_TANGENTIAL_MOMENTUM_DERIVATIVE, cutoff)
            }
            TangentialForce::Model => (ZMP_TANGENTIAL_MODEL, default_cutoff),
        };
        let flag = |on: bool| u32::from(on);
        let PostureConfig {
            x_ref,
            rate: p_rate,
        } = posture.unwrap_or_default();
        let EstimatorConfig {
            angle_noise,
            acceleration_noise,
            friction,
        } = estimator.unwrap_or_default();
        let JointFriction {
            coulomb,
            viscous,
            stiction_rate,
        } = friction.unwrap_or_default();
        let ObserverConfig { rate: o_rate } = observer.unwrap_or_default();
        let FaultConfig {
            cell_tolerance,
            cell_relative,
            stale_time,
            clear_time,
            max_angle_step,
            stale_motion,
            rate_cutoff,
        } = fault_detection.unwrap_or_default();
        Self {
            gain,
            phi1,
            sole_margin,
            torque_limit,
            min_normal_force,
            dt,
            tangential: zmp_tangential {
                kind: tangential.0,
                cutoff: tangential.1,
            },
            calibration: zmp_calibration { gain: cg, offset },
            posture: zmp_posture {
                enabled: flag(posture.is_some()),
                x_ref,
                has_rate: flag(p_rate.is_some()),
                rate: p_rate.unwrap_or(0.0),
            },
            estimator: zmp_estimator {
                enabled: flag(estimator.is_some()),
                angle_noise,
                acceleration_noise,
                has_friction: flag(friction.is_some()),
                coulomb,
                viscous,
                stiction_rate,
            },
            observer: zmp_observer {
                enabled: flag(observer.is_some()),
                has_rate: flag(o_rate.is_some()),
                rate: o_rate.unwrap_or(0.0),
            },
            fault_detection: zmp_fault_detection {
                enabled: flag(fault_detection.is_some()),
                cell_tolerance,
                cell_relative,
                stale_time,
                clear_time,
                max_angle_step,
                stale_motion,
                rate_cutoff,
            },
        }
    }

    /// The Rust configuration (not validated: the controller does that), or
    /// `ZMP_ERR_TANGENTIAL_KIND`.
    pub fn to_rust(&self) -> Result<ControllerConfig<f32>, i32> {
        let tangential_force = match self.tangential.kind {
            ZMP_TANGENTIAL_ZERO => TangentialForce::Zero,
            ZMP_TANGENTIAL_MOMENTUM_DERIVATIVE => TangentialForce::MomentumDerivative {
                cutoff: self.tangential.cutoff,
            },
            ZMP_TANGENTIAL_MODEL => TangentialForce::Model,
            _ => return Err(ZMP_ERR_TANGENTIAL_KIND),
        };
        let on = |flag: u32| flag != 0;
        let p = self.posture;
        let e = self.estimator;
        let o = self.observer;
        let fd = self.fault_detection;
        Ok(ControllerConfig {
            gain: self.gain,
            phi1: self.phi1,
            sole_margin: self.sole_margin,
            torque_limit: self.torque_limit,
            min_normal_force: self.min_normal_force,
            dt: self.dt,
            tangential_force,
            calibration: Calibration {
                gain: self.calibration.gain,
                offset: self.calibration.offset,
            },
            posture: on(p.enabled).then_some(PostureConfig {
                x_ref: p.x_ref,
                rate: on(p.has_rate).then_some(p.rate),
            }),
            estimator: on(e.enabled).then_some(EstimatorConfig {
                angle_noise: e.angle_noise,
                acceleration_noise: e.acceleration_noise,
                friction: on(e.has_friction).then_some(JointFriction {
                    coulomb: e.coulomb,
                    viscous: e.viscous,
                    stiction_rate: e.stiction_rate,
                }),
            }),
            observer: on(o.enabled).then_some(ObserverConfig {
                rate: on(o.has_rate).then_some(o.rate),
            }),
            fault_detection: on(fd.enabled).then_some(FaultConfig {
                cell_tolerance: fd.cell_tolerance,
                cell_relative: fd.cell_relative,
                stale_time: fd.stale_time,
                clear_time: fd.clear_time,
                max_angle_step: fd.max_angle_step,
                stale_motion: fd.stale_motion,
                rate_cutoff: fd.rate_cutoff,
            }),
        })
    }
}

/// The default configuration for `model` (zmp-core's `ControllerConfig::for_chain`): the
/// paper's law with `k = 10 /s`, `phi1 = h` (the model's ankle height: `Psi` on the ground),
/// a 5 mm sole margin, a 0.5 N minimum load, `F_T` from the momentum derivative filtered at
/// 30 Hz, `dt = 1 ms`, a torque limit of 2 N m and unit calibration; every addition off (at
/// its default parameters). Only `model->foot.ankle_height` is read. A null `model` gives
/// `phi1` = NaN, which `zmp_controller_init` refuses (`ZMP_ERR_PHI1`).
///
/// # Safety
/// `model` is null or points to a readable `zmp_model`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn zmp_config_default(model: *const zmp_model) -> zmp_config {
    // SAFETY: the caller passes null or a pointer to a readable zmp_model; every bit
    // pattern of its f32 and u32 fields is a valid value.
    let foot = unsafe { model.as_ref() }.map(|m| m.foot.into());
    let mut foot: Foot<f32> = foot.unwrap_or_else(|| Foot::from(zmp_foot::default()));
    if model.is_null() {
        foot.ankle_height = f32::NAN;
    }
    // `for_chain` reads the foot only; the link is a placeholder.
    let chain = Chain {
        gravity: 0.0,
        foot,
        links: [Link::from(zmp_link::default())],
    };
    zmp_config::from_rust(&ControllerConfig::for_chain(&chain))
}

/// `config` with every addition on at its defaults (zmp-core's
/// `ControllerConfig::with_additions`): the posture loop, the estimator with `F_T` from its
/// model (`ZMP_TANGENTIAL_MODEL`) and the disturbance observer. A `config` whose
/// `tangential.kind` is unknown is returned unchanged.
#[unsafe(no_mangle)]
pub extern "C" fn zmp_config_with_additions(config: zmp_config) -> zmp_config {
    match config.to_rust() {
        Ok(c) => zmp_config::from_rust(&c.with_additions()),
        Err(_) => config,
    }
}

// ---------------------------------------------------------------------------------------
// One tick
// ---------------------------------------------------------------------------------------

/// The sensor readings and the reference of one tick. Entries past the model's `n_links`
/// are ignored.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_input {
    /// Encoder joint angles, rad, about +y (joint 0 = ankle).
    pub q: [f32; ZMP_MAX_LINKS],
    /// Encoder joint rates, rad/s.
    pub qd: [f32; ZMP_MAX_LINKS],
    /// Raw readings of the four corner cells, in the order of the model's corners (raw
    /// units; newtons after `zmp_config.calibration`).
    pub corner_forces: [f32; 4],
    /// Momentum reference `K_ref`, N m s (the posture loop, if on, adds to it).
    pub k_ref: f32,
    /// The joint torques commanded over the hold that ends at this tick, N m (the ankle
    /// torque this controller asked for last tick, or what was applied). Only the estimator
    /// reads them; zeros are fine without it.
    pub torques: [f32; ZMP_MAX_LINKS],
}

/// What one tick computed. Every field is finite whatever the input; a zero substituted for
/// a value that could not be computed always comes with a status flag saying why.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_output {
    /// Ankle torque to command (on the shank, about +y), after saturation, N m:
    /// `tau = m_0 g x_0 - phi1 F_T - F_N delta'` (eq. 6 with `phi1` for `h`).
    pub ankle_torque: f32,
    /// `K_Psi`, the angular momentum about `Psi` from the encoders (eq. 8), N m s.
    pub momentum: f32,
    /// Point P from the law before clamping, `delta'_law` (eq. 14), m.
    pub delta_prime_law: f32,
    /// Point P after clamping, `delta'`, m.
    pub delta_prime: f32,
    /// The ZMP on the ground the commanded torque produces (after clamp and saturation), m.
    pub zmp_command: f32,
    /// Measured centre of pressure x, m (0 when unloaded or invalid).
    pub cop_x: f32,
    /// Measured centre of pressure y, m (0 when unloaded or invalid).
    pub cop_y: f32,
    /// Measured total normal force `F_N`, N (0 when invalid).
    pub normal_force: f32,
    /// Estimated tangential force `F_T`, N.
    pub tangential_force: f32,
    /// Gravity moment `G = g sum_i m_i x_i`, N m.
    pub gravity_moment: f32,
    /// The momentum reference the law followed, N m s: the input's `K_ref` plus the
    /// posture loop's term.
    pub momentum_reference: f32,
    /// The disturbance observer's estimate of the unmodelled moment `d`, N m (0 without
    /// the observer).
    pub disturbance: f32,
    /// What happened: a set of `ZMP_STATUS_*` flags (`ZMP_STATUS_OK` = 0).
    pub status: u32,
}

impl From<TickOutput<f32>> for zmp_output {
    fn from(out: TickOutput<f32>) -> Self {
        // Destructured without `..`: a new output of zmp-core does not compile until it is
        // here (and the header test then asks for the header to be regenerated).
        let TickOutput {
            ankle_torque,
            momentum,
            delta_prime_law,
            delta_prime,
            zmp_command,
            cop_x,
            cop_y,
            normal_force,
            tangential_force,
            gravity_moment,
            momentum_reference,
            disturbance,
            status,
        } = out;
        Self {
            ankle_torque,
            momentum,
            delta_prime_law,
            delta_prime,
            zmp_command,
            cop_x,
            cop_y,
            normal_force,
            tangential_force,
            gravity_moment,
            momentum_reference,
            disturbance,
            status: status.bits(),
        }
    }
}

impl zmp_output {
    /// The numeric outputs in the order of zmp-core's `TickOutput::NAMES` (the status
    /// apart).
    pub fn values(&self) -> [f32; 12] {
        [
            self.ankle_torque,
            self.momentum,
            self.delta_prime_law,
            self.delta_prime,
            self.zmp_command,
            self.cop_x,
            self.cop_y,
            self.normal_force,
            self.tangential_force,
            self.gravity_moment,
            self.momentum_reference,
            self.disturbance,
        ]
    }

    fn not_run() -> Self {
        Self {
            status: ZMP_STATUS_NOT_RUN,
            ..Self::default()
        }
    }
}

// ---------------------------------------------------------------------------------------
// The controller
// ---------------------------------------------------------------------------------------

/// 64-bit words of `zmp_controller`: the Rust controller for six links with its tag is 1,244
/// bytes (every addition's state and the fault detector's included), rounded up to 1,280 so
/// that a few more bytes of state in zmp-core need no change of this ABI.
pub const ZMP_CONTROLLER_WORDS: usize = 160;
/// Size of a `zmp_controller`, bytes.
pub const ZMP_CONTROLLER_SIZE: usize = ZMP_CONTROLLER_WORDS * 8;
/// Alignment of a `zmp_controller`, bytes.
pub const ZMP_CONTROLLER_ALIGN: usize = 8;

/// The controller's state, opaque to C: allocate it statically (`static zmp_controller
/// ctl;`) or on the stack, and hand it to `zmp_controller_init` before anything else. It may
/// be copied with `memcpy` once initialised (a copy is an independent controller).
#[repr(C)]
pub struct zmp_controller {
    /// Storage; not to be read or written by C.
    pub opaque: [u64; ZMP_CONTROLLER_WORDS],
}

/// What a `zmp_controller` holds: a tag that says it was initialised, and the controller.
#[repr(C)]
struct Slot {
    magic: u32,
    controller: AnyController<f32>,
}

/// The tag of an initialised controller ("ZMP1" in ASCII).
const MAGIC: u32 = 0x5a4d_5031;

const _: () = assert!(
    core::mem::size_of::<Slot>() <= ZMP_CONTROLLER_SIZE,
    "the Rust controller outgrew ZMP_CONTROLLER_WORDS: raise it and regenerate include/zmp.h"
);
const _: () = assert!(core::mem::align_of::<Slot>() <= ZMP_CONTROLLER_ALIGN);
const _: () = assert!(core::mem::size_of::<zmp_controller>() == ZMP_CONTROLLER_SIZE);
const _: () = assert!(core::mem::align_of::<zmp_controller>() == ZMP_CONTROLLER_ALIGN);

/// The controller behind `ctl` if it is initialised.
///
/// # Safety
/// `ctl` is null or points to a `zmp_controller` that is zero-filled or was handed to
/// `zmp_controller_init` (its first word readable), not aliased for the returned lifetime.
unsafe fn slot<'a>(ctl: *mut zmp_controller) -> Option<&'a mut Slot> {
    if ctl.is_null() {
        return None;
    }
    let slot = ctl.cast::<Slot>();
    // SAFETY: non-null, aligned (zmp_controller's alignment is at least Slot's) and
    // readable by the caller's contract; `magic` is the first field of the repr(C) Slot.
    let magic = unsafe { (&raw const (*slot).magic).read() };
    if magic != MAGIC {
        return None;
    }
    // SAFETY: the tag is written only by `zmp_controller_init` together with a valid
    // controller, so the storage holds an initialised Slot; exclusive by the contract.
    Some(unsafe { &mut *slot })
}

/// Checks the model and the configuration and sets up the controller in `ctl` with every
/// filter at its power-up state. Returns `ZMP_OK`, or the code of the first problem found
/// (the model first: `ZMP_ERR_MODEL_*`, then the configuration); on error `ctl` is left
/// uninitialised (a tick on it reports `ZMP_STATUS_NOT_RUN`). `model` and `config` are
/// copied: they need not outlive the call.
///
/// # Safety
/// Each pointer is null (reported as `ZMP_ERR_NULL_POINTER`) or valid: `ctl` writable and
/// aligned to `ZMP_CONTROLLER_ALIGN`, `model` and `config` readable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn zmp_controller_init(
    ctl: *mut zmp_controller,
    model: *const zmp_model,
    config: *const zmp_config,
) -> i32 {
    if ctl.is_null() {
        return ZMP_ERR_NULL_POINTER;
    }
    // SAFETY: non-null, aligned and writable by the contract; writing the first word of
    // the storage (Slot's `magic`) marks it uninitialised until the end.
    unsafe { ctl.cast::<u32>().write(0) };
    // SAFETY: null or readable by the contract; all bit patterns of the plain f32/u32
    // fields are valid.
    let (Some(model), Some(config)) = (unsafe { model.as_ref() }, unsafe { config.as_ref() })
    else {
        return ZMP_ERR_NULL_POINTER;
    };
    let chain = match model.to_chain() {
        Ok(c) => c,
        Err(e) => return model_error_code(e),
    };
    let config = match config.to_rust() {
        Ok(c) => c,
        Err(code) => return code,
    };
    match AnyController::new(chain, config) {
        Ok(controller) => {
            // SAFETY: as above; the whole Slot fits the storage (checked at compile time).
            unsafe {
                ctl.cast::<Slot>().write(Slot {
                    magic: MAGIC,
                    controller,
                });
            }
            ZMP_OK
        }
        Err(e) => config_error_code(e),
    }
}

/// One control tick (zmp-core's `MomentumController::tick`, Section 4 of the paper): from
/// the encoders and the corner cells, `K_Psi` (eq. 8), the law (eq. 14 with gain `k`), the
/// clamp into the sole and the ankle torque (eq. 6), saturated. Never fails: every output
/// is finite and the status says what happened; the ankle torque is zero when the law was
/// not applied. With `ctl` uninitialised or `input` null the output is all zero with
/// `ZMP_STATUS_NOT_RUN`; with `output` null nothing is done.
///
/// # Safety
/// Each pointer is null or valid: `ctl` initialised by `zmp_controller_init` or zero-filled,
/// not used by another thread during the call; `input` readable, `output` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn zmp_controller_tick(
    ctl: *mut zmp_controller,
    input: *const zmp_input,
    output: *mut zmp_output,
) {
    // SAFETY: the caller's contract on `ctl` is slot's.
    let controller = unsafe { slot(ctl) };
    // SAFETY: null or readable by the contract; any bits are valid f32s.
    let input = unsafe { input.as_ref() };
    let out = match (controller, input) {
        (Some(s), Some(i)) => zmp_core::any_n!(&mut s.controller, c => tick_n(c, i)).into(),
        _ => zmp_output::not_run(),
    };
    // SAFETY: null or writable by the contract.
    if let Some(output) = unsafe { output.as_mut() } {
        *output = out;
    }
}

/// `MomentumController::tick` for `N` links with the first `N` entries of the C input's
/// per-joint arrays (the rest ignored), as `AnyController::tick` but without going through
/// slices.
#[inline(always)]
fn tick_n<const N: usize>(
    c: &mut zmp_core::MomentumController<f32, N>,
    i: &zmp_input,
) -> TickOutput<f32> {
    let first = |v: &[f32; ZMP_MAX_LINKS]| -> [f32; N] {
        core::array::from_fn(|j| v.get(j).copied().unwrap_or(f32::NAN))
    };
    c.tick(&zmp_core::TickInput {
        q: first(&i.q),
        qd: first(&i.qd),
        corner_forces: i.corner_forces,
        k_ref: i.k_ref,
        torques: first(&i.torques),
    })
}

/// Replaces the configuration between ticks (zmp-core's `MomentumController::set_config`):
/// each filter keeps its state unless its own settings or the tick period changed. On error
/// the old configuration stays in force.
///
/// # Safety
/// As `zmp_controller_init`; `ctl` initialised.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn zmp_controller_set_config(
    ctl: *mut zmp_controller,
    config: *const zmp_config,
) -> i32 {
    // SAFETY: the caller's contract on `ctl` is slot's; `config` null or readable.
    let (slot, config) = unsafe { (slot(ctl), config.as_ref()) };
    let (Some(slot), Some(config)) = (slot, config) else {
        return if ctl.is_null() || config.is_none() {
            ZMP_ERR_NULL_POINTER
        } else {
            ZMP_ERR_NOT_INITIALIZED
        };
    };
    match config.to_rust() {
        Ok(c) => slot
            .controller
            .set_config(c)
            .map_or_else(config_error_code, |()| ZMP_OK),
        Err(code) => code,
    }
}

/// Forgets every filter's state, as after power-up (zmp-core's `MomentumController::reset`).
///
/// # Safety
/// `ctl` is null (nothing is done) or as for `zmp_controller_tick`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn zmp_controller_reset(ctl: *mut zmp_controller) {
    // SAFETY: the caller's contract on `ctl` is slot's.
    if let Some(s) = unsafe { slot(ctl) } {
        s.controller.reset();
    }
}

// ---------------------------------------------------------------------------------------
// Filter state
// ---------------------------------------------------------------------------------------

/// The state a controller carries from tick to tick (zmp-core's `FilterState`): the `F_T`
/// filter, the estimator's joint state and the observer's. Read it with
/// `zmp_controller_filter_state` and restore it with `zmp_controller_set_filter_state` to
/// move a running controller (e.g. across a reset of the processor, from battery-backed
/// RAM). A plain struct of `ZMP_FILTER_STATE_SIZE` bytes, no padding.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct zmp_filter_state {
    /// Non-zero: `previous_momentum` holds the previous valid tick's `P_x`.
    pub has_previous_momentum: u32,
    /// `P_x` of the previous valid tick, kg m/s.
    pub previous_momentum: f32,
    /// The filtered `F_T`, N.
    pub tangential_force: f32,
    /// Non-zero: the estimator has started and `estimate_q`, `estimate_qd` hold its state.
    pub has_joint_estimate: u32,
    /// The estimator's angles, rad (entries past the model's `n_links` are zero).
    pub estimate_q: [f32; ZMP_MAX_LINKS],
    /// The estimator's rates, rad/s.
    pub estimate_qd: [f32; ZMP_MAX_LINKS],
    /// Non-zero: `observer_momentum` and `observer_rate` hold the observer's last `(K, r)`.
    pub has_observer_previous: u32,
    /// The observer's last `K`, N m s.
    pub observer_momentum: f32,
    /// The observer's last predicted rate `r`, N m.
    pub observer_rate: f32,
    /// The observer's estimate `d`, N m.
    pub disturbance: f32,
}

/// Size of a `zmp_filter_state`, bytes.
pub const ZMP_FILTER_STATE_SIZE: usize = 80;
const _: () = assert!(core::mem::size_of::<zmp_filter_state>() == ZMP_FILTER_STATE_SIZE);

impl From<FilterState<f32, ZMP_MAX_LINKS>> for zmp_filter_state {
    fn from(s: FilterState<f32, ZMP_MAX_LINKS>) -> Self {
        let FilterState {
            previous_momentum,
            tangential_force,
            joint_estimate,
            observer_previous,
            disturbance,
        } = s;
        let flag = |on: bool| u32::from(on);
        let estimate = joint_estimate.unwrap_or(JointEstimate {
            q: [0.0; ZMP_MAX_LINKS],
            qd: [0.0; ZMP_MAX_LINKS],
        });
        let (k, r) = observer_previous.unwrap_or((0.0, 0.0));
        Self {
            has_previous_momentum: flag(previous_momentum.is_some()),
            previous_momentum: previous_momentum.unwrap_or(0.0),
            tangential_force,
            has_joint_estimate: flag(joint_estimate.is_some()),
            estimate_q: estimate.q,
            estimate_qd: estimate.qd,
            has_observer_previous: flag(observer_previous.is_some()),
            observer_momentum: k,
            observer_rate: r,
            disturbance,
        }
    }
}

impl From<zmp_filter_state> for FilterState<f32, ZMP_MAX_LINKS> {
    fn from(s: zmp_filter_state) -> Self {
        let on = |flag: u32| flag != 0;
        FilterState {
            previous_momentum: on(s.has_previous_momentum).then_some(s.previous_momentum),
            tangential_force: s.tangential_force,
            joint_estimate: on(s.has_joint_estimate).then_some(JointEstimate {
                q: s.estimate_q,
                qd: s.estimate_qd,
            }),
            observer_previous: on(s.has_observer_previous)
                .then_some((s.observer_momentum, s.observer_rate)),
            disturbance: s.disturbance,
        }
    }
}

/// Reads the controller's filter state into `state`. Returns `ZMP_OK`,
/// `ZMP_ERR_NULL_POINTER` or `ZMP_ERR_NOT_INITIALIZED` (then `state` is not written).
///
/// # Safety
/// `ctl` as for `zmp_controller_tick` (it is only read); `state` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn zmp_controller_filter_state(
    ctl: *const zmp_controller,
    state: *mut zmp_filter_state,
) -> i32 {
    // SAFETY: the caller's contract on `ctl` is slot's (the controller is only read
    // through the reference); `state` null or writable.
    let (slot, state) = unsafe { (slot(ctl.cast_mut()), state.as_mut()) };
    match (slot, state) {
        (Some(s), Some(state)) => {
            *state = s.controller.filter_state().into();
            ZMP_OK
        }
        (None, Some(_)) if !ctl.is_null() => ZMP_ERR_NOT_INITIALIZED,
        _ => ZMP_ERR_NULL_POINTER,
    }
}

/// Restores a filter state read with `zmp_controller_filter_state` (zmp-core's
/// `MomentumController::set_filter_state`): a non-finite value resets every filter instead,
/// as after power-up; the parts for an addition that is off are ignored. Returns `ZMP_OK`,
/// `ZMP_ERR_NULL_POINTER` or `ZMP_ERR_NOT_INITIALIZED`.
///
/// # Safety
/// `ctl` as for `zmp_controller_tick`; `state` null or readable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn zmp_controller_set_filter_state(
    ctl: *mut zmp_controller,
    state: *const zmp_filter_state,
) -> i32 {
    // SAFETY: the caller's contract on `ctl` is slot's; `state` null or readable.
    let (slot, state) = unsafe { (slot(ctl), state.as_ref()) };
    match (slot, state) {
        (Some(s), Some(state)) => {
            s.controller.set_filter_state((*state).into());
            ZMP_OK
        }
        (None, Some(_)) if !ctl.is_null() => ZMP_ERR_NOT_INITIALIZED,
        _ => ZMP_ERR_NULL_POINTER,
    }
}

// ---------------------------------------------------------------------------------------
// The panic handler of bare-metal builds
// ---------------------------------------------------------------------------------------

/// A panic (none is reachable: see the crate documentation) stops the processor on a
/// permanently undefined instruction (a HardFault) on Arm, or spins elsewhere.
#[cfg(all(target_os = "none", feature = "panic-handler"))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    #[cfg(target_arch = "arm")]
    // SAFETY: `udf` only raises the undefined-instruction exception; it touches no memory.
    unsafe {
        core::arch::asm!("udf #0", options(noreturn, nomem, nostack));
    }
    #[cfg(not(target_arch = "arm"))]
    loop {
        core::hint::spin_loop();
    }
}
