//! One module per command; each returns `Ok` or the [`Failure`] that decides the exit code.

mod completions;
mod list;
mod observe;
mod plot;
mod recover;
mod run;
mod sweep;
mod validate;

use std::path::{Path, PathBuf};

use zmp_scenario::Loaded;

use crate::cli::Command;
use crate::exit::Failure;

/// Runs one command.
pub fn dispatch(command: Command) -> Result<(), Failure> {
    match command {
        Command::Run(args) => run::run(args),
        Command::Validate {
            scenario,
            max_steps,
            json,
        } => validate::validate(&scenario, max_steps, json),
        Command::List { json } => list::list(json),
        Command::Completions { shell } => completions::completions(shell),
        Command::Plot { log, output, force } => plot::plot(&log, &output, force),
        Command::Recover {
            input,
            output,
            force,
        } => recover::recover(&input, &output, force),
        Command::Sweep(args) => sweep::sweep(&args),
    }
}

/// The files a run of the scenario `arg` reads, which no output may replace: the scenario
/// file (unless `arg` named a built-in) and the model file (unless it is `builtin:`), the
/// model resolved as the scenario library resolves it (relative to the scenario's file).
fn inputs(arg: &str, loaded: &Loaded) -> Vec<(&'static str, PathBuf)> {
    let mut out = Vec::new();
    if Path::new(arg).exists() {
        out.push(("scenario file", PathBuf::from(arg)));
    }
    let model = &loaded.scenario.sim.model;
    if !model.to_string_lossy().starts_with("builtin:") {
        let path = loaded
            .base_dir
            .as_deref()
            .map_or_else(|| model.clone(), |base| base.join(model));
        out.push(("model file", path));
    }
    out
}
