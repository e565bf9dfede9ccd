//! Exit codes, decided in one place.
//!
//! | code | meaning |
//! |---|---|
//! | 0 | success |
//! | 1 | runtime failure (I/O, a simulation that could not run, Ctrl-C) |
//! | 2 | usage or configuration error, a refused model (also clap's own usage errors) |
//! | 3 | the run reached its end but an expectation declared in the scenario failed |

use std::process::ExitCode;

use zmp_scenario::Kind;

/// Why a command did not succeed.
#[derive(Debug, thiserror::Error)]
pub enum Failure {
    /// Bad arguments or a bad scenario or model: nothing ran.
    #[error("{0}")]
    Config(String),
    /// Something failed while running or writing.
    #[error("{0}")]
    Runtime(String),
    /// The run ended but expectations failed (they were printed with the summary).
    #[error("{0} expectation(s) failed")]
    Expectations(usize),
}

impl Failure {
    /// The process exit code of this failure.
    pub fn code(&self) -> u8 {
        match self {
            Self::Runtime(_) => 1,
            Self::Config(_) => 2,
            Self::Expectations(_) => 3,
        }
    }
}

/// The library's error kinds as the CLI's failures.
impl From<zmp_scenario::Error> for Failure {
    fn from(e: zmp_scenario::Error) -> Self {
        match e.kind() {
            Kind::Config | Kind::Model => Self::Config(e.to_string()),
            Kind::Simulation | Kind::Io => Self::Runtime(e.to_string()),
        }
    }
}

impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Self {
        Self::Runtime(e.to_string())
    }
}

/// Maps a command's result to the process exit code, printing the error on stderr.
pub fn finish(result: Result<(), Failure>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("zmp: {e}");
            ExitCode::from(e.code())
        }
    }
}
