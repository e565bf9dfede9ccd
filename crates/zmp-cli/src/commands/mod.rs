//! One module per command; each returns `Ok` or the [`Failure`] that decides the exit code.

mod completions;
mod list;
mod observe;
mod plot;
mod recover;
mod run;
mod sweep;
mod validate;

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
