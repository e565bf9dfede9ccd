//! `zmp`: run the paper's experiments from TOML scenarios into MCAP logs and plots.
//!
//! A thin front end over the `zmp-scenario` library: [`cli`] holds the arguments, one module
//! per command in [`commands`], the figures in [`plots`], and the exit codes are decided in
//! one place, [`exit`]: 0 success, 1 runtime failure, 2 usage or configuration error, 3 an
//! expectation of the scenario failed. [`sweep_map`] draws the robustness map of `zmp sweep
//! --plot`.

mod cli;
mod commands;
mod exit;
mod plots;
mod sweep_map;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    exit::finish(commands::dispatch(cli.command))
}
