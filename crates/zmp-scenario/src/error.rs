//! The one error type of the scenario library, with a [`Kind`] that front ends map to their
//! own vocabulary (the CLI to exit codes, the Python module to exception classes).

use std::path::PathBuf;

/// What kind of failure an [`Error`] is. Front ends decide what each kind means to them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// The scenario (its text, a key, a value) is refused: nothing ran.
    Config,
    /// The robot model (a URDF) is missing, unreadable or not a chain zmp can simulate.
    Model,
    /// The simulation could not be built or run (the physics engine refused it).
    Simulation,
    /// Reading or writing a file failed.
    Io,
}

/// Where in a scenario's source a configuration error is: 1-based line and column, and the
/// dotted key (e.g. `sim.controller.gain`) when known.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Location {
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
    /// The dotted key path, if the error is about a key.
    pub key: Option<String>,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, ":{}:{}", self.line, self.column)?;
        if let Some(key) = &self.key {
            write!(f, ": `{key}`")?;
        }
        Ok(())
    }
}

/// Why a scenario could not be loaded, run or logged.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The scenario is refused. `origin` names its source (a path, `builtin:<name>`,
    /// `<dict>`); `at` is the place in the text when there is one.
    #[error("{origin}{}: {message}", at.as_ref().map(ToString::to_string).unwrap_or_default())]
    Config {
        /// The scenario's source.
        origin: String,
        /// Line, column and key in that source.
        at: Option<Location>,
        /// What is wrong.
        message: String,
    },
    /// The model is refused (zmp-sim's loader or zmp-core's checks said why).
    #[error("{origin}: {source}")]
    Model {
        /// The scenario's source.
        origin: String,
        /// The loader's error.
        source: zmp_sim::SimError,
    },
    /// The simulation could not be built.
    #[error("{origin}: {source}")]
    Simulation {
        /// The scenario's source.
        origin: String,
        /// The simulator's error.
        source: zmp_sim::SimError,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// An MCAP log could not be written or read.
    #[error("{}: MCAP: {message}", path.display())]
    Log {
        /// The log file.
        path: PathBuf,
        /// The mcap crate's message.
        message: String,
    },
}

impl Error {
    /// The kind of failure.
    pub fn kind(&self) -> Kind {
        match self {
            Self::Config { .. } => Kind::Config,
            Self::Model { .. } => Kind::Model,
            Self::Simulation { .. } => Kind::Simulation,
            Self::Io { .. } | Self::Log { .. } => Kind::Io,
        }
    }

    /// Whether the run stopped at a tick whose physical state was not finite
    /// ([`zmp_sim::SimError::PhysicsInvalid`]): its log, if it wrote one, is finished up to
    /// that tick, and a front end keeps it (as it keeps an interrupted run's) and reports the
    /// error.
    pub fn physics_invalid(&self) -> bool {
        matches!(
            self,
            Self::Simulation {
                source: zmp_sim::SimError::PhysicsInvalid { .. },
                ..
            }
        )
    }

    /// A configuration error with no place in the text.
    pub fn config(origin: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Config {
            origin: origin.into(),
            at: None,
            message: message.into(),
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }
}

/// The result of this library's functions.
pub type Result<T, E = Error> = std::result::Result<T, E>;
