//! `zmp completions <shell>`: a completion script for zmp's commands and options, generated
//! by clap_complete from the same argument definitions the parser uses ([`crate::cli`]).

use std::io::Write;

use clap::CommandFactory;
use clap_complete::Shell;

use crate::cli::Cli;
use crate::exit::Failure;

/// Prints the completion script of `shell` on stdout (a write error, such as a closed pipe,
/// is a runtime failure).
pub fn completions(shell: Shell) -> Result<(), Failure> {
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut Cli::command(), "zmp", &mut script);
    let mut out = std::io::stdout().lock();
    out.write_all(&script)?;
    out.flush()?;
    Ok(())
}
