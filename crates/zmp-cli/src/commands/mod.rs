//! One module per command; each returns `Ok` or the [`Failure`] that decides the exit code.

mod list;
mod plot;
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
        } => validate::validate(&scenario, max_steps),
        Command::List => {
            list::list();
            Ok(())
        }
        Command::Plot { log, output } => plot::plot(&log, &output),
        Command::Sweep(args) => sweep::sweep(&args),
    }
}
