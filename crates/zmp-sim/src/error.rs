//! Errors of the simulator: every bad model or configuration is one of these, never a panic.

use std::path::PathBuf;

/// Why a simulation could not be built (or a model loaded). Each variant names the thing at
/// fault so the CLI can print it as is.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The URDF file does not exist.
    #[error("model file not found: {path}")]
    ModelNotFound {
        /// The path that was tried (after resolving it against the base directory).
        path: PathBuf,
    },
    /// The model path is not a regular file (a directory, a FIFO, a device), or it is
    /// larger than [`crate::model::MAX_BYTES`]: it is not read.
    #[error("model file {path}: {problem}")]
    ModelFile {
        /// The path (after resolving it against the base directory).
        path: PathBuf,
        /// What it is instead, or how large.
        problem: String,
    },
    /// The URDF file could not be read or parsed.
    #[error("cannot parse URDF {path}: {message}")]
    Urdf {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// The URDF parsed but does not describe a chain the simulator supports.
    #[error("model {path}: {message}")]
    Model {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// A joint that the configuration names (or the controller needs) is not in the model.
    #[error("joint `{name}` not found in the model (its actuated joints are: {available})")]
    MissingJoint {
        /// The joint that was asked for.
        name: String,
        /// The actuated joints the model has, comma-separated.
        available: String,
    },
    /// A named point (disturbance target) is not in the model.
    #[error("named point `{name}` not found in the model (its points are: {available})")]
    MissingPoint {
        /// The point that was asked for.
        name: String,
        /// The points the model has, comma-separated.
        available: String,
    },
    /// A configuration value is out of range.
    #[error("invalid configuration: `{field}` {reason}")]
    Config {
        /// The field, as a dotted path in the configuration (e.g. `sensors.fsr.range`).
        field: String,
        /// Why it is refused.
        reason: String,
    },
    /// zmp-core refused the chain built from the model.
    #[error("the chain built from the model is not physical: {0}")]
    Chain(zmp_core::ModelError),
    /// zmp-core refused the controller configuration.
    #[error("the controller configuration is refused: {0}")]
    Controller(zmp_core::ConfigError),
    /// The physics engine refused to build a joint.
    #[error("the physics engine refused joint `{0}` (would it close a loop?)")]
    Physics(String),
    /// The simulated state became NaN or infinite at `time` (see
    /// [`crate::Simulation::physics_invalid`]).
    #[error(
        "the physics became invalid at t = {time:.3} s ({what} is not finite): the run stopped \
         at that tick, and nothing after it would mean anything"
    )]
    PhysicsInvalid {
        /// Simulated time of the tick, s.
        time: f64,
        /// What is not finite.
        what: String,
    },
}

impl SimError {
    /// A [`SimError::Config`] for `field`.
    pub(crate) fn config(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::Config {
            field: field.into(),
            reason: reason.into(),
        }
    }
}
