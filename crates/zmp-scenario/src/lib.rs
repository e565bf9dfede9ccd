//! # zmp-scenario
//!
//! The experiments of the zmp toolkit as data: a scenario (strict TOML, or built in memory)
//! names a robot model and configures zmp-sim's simulation; [`runner::run`] runs it tick by
//! tick under an [`runner::Observer`], writes the MCAP log as it goes ([`log`]), and ends
//! with a [`summary::Summary`] and the verdicts of the scenario's [`expect::Expectations`].
//! [`figures`] are the plots a scenario declares (drawn by the front end).
//! [`sweep`] builds the combinations of a parameter sweep and their rows. [`output`] writes
//! files without losing anything (never over an input, atomically renamed when complete);
//! [`recover()`] rewrites a log cut short as a finished one. [`tree`] converts a foreign
//! (Python) object graph into a bounded value serde reads (depth limit, cycle check).
//!
//! The built-in scenarios and models ([`assets`]) are compiled in: an installed copy needs no
//! file of the source tree. Every failure is one [`Error`] with a [`Kind`] (the private
//! module `error`); front ends map kinds to their own vocabulary (exit codes, exception
//! classes). This crate knows nothing of command lines, progress bars or plots. See
//! `docs/ARCHITECTURE.md` in the repository.
//!
//! ## Modules
//! - [`scenario`]: the scenario file, parsed strictly ([`load`], [`parse`]).
//! - [`runner`]: [`run`], a scenario tick by tick under an [`Observer`].
//! - [`log`]: the MCAP writer and reader, the two encodings, Foxglove's channels.
//! - [`summary`], [`expect`], [`figures`]: a run's figures, its verdicts, its plots.
//! - [`sweep`]: the grid, points and rows of a sweep.
//! - [`output`], [`recover()`](recover()): safe output files; a cut log made whole.
//! - [`assets`]: the built-in scenarios.
//!
//! ## A run
//!
//! A scenario from TOML text, run with an observer that keeps one figure of each tick:
//!
//! ```
//! use zmp_scenario::{Flow, Options, Tick, parse, run};
//!
//! let text = r#"
//!     [scenario]
//!     name = "short"
//!     [sim]
//!     model = "builtin:leg"
//!     duration = 0.2
//! "#;
//! let loaded = parse(text, "short.toml", None)?;
//! let mut peak_k = 0.0_f64;
//! let mut observer = |tick: &Tick<'_>| {
//!     peak_k = peak_k.max(tick.sample.momentum_true.abs());
//!     Flow::Continue
//! };
//! let outcome = run(&loaded, &Options::default(), &mut observer)?;
//! assert_eq!(outcome.summary.ticks, 200);
//! assert_eq!(outcome.fall_time, None);
//! assert!(outcome.verdicts.iter().all(|v| v.ok), "{:?}", outcome.verdicts);
//! assert!(peak_k < 1e-2, "peak |K| {peak_k} N m s");
//! # Ok::<(), zmp_scenario::Error>(())
//! ```

pub mod assets;
mod error;
pub mod expect;
pub mod figures;
pub mod log;
pub mod output;
pub mod recover;
pub mod runner;
pub mod scenario;
pub mod summary;
pub mod sweep;
pub mod tree;

pub use error::{Error, Kind, Location, Result};
pub use recover::{Recovered, recover};
pub use runner::{Flow, Observer, Options, Outcome, Tick, run};
pub use scenario::{Loaded, Scenario, load, parse};
pub use zmp_sim::ResolvedModel;
