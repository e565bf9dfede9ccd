//! The command line: every argument of every command, parsed by clap.

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};

/// Balance control of a legged robot by angular momentum, with the ZMP as the actuating
/// signal: run the paper's experiments in simulation.
#[derive(Parser)]
#[command(name = "zmp", version, about, long_about = None)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Subcommand)]
pub enum Command {
    /// Run a scenario (a TOML file, or a built-in name; default `momentum-zero`): writes an
    /// MCAP log and plots, prints a summary, checks the scenario's expectations.
    Run(RunArgs),
    /// Check a scenario (parse, ranges, model, joints) without running it.
    Validate {
        /// Scenario file or built-in name.
        scenario: String,
        /// The most physics steps (ticks × substeps) a run may take.
        #[arg(long, default_value_t = zmp_sim::DEFAULT_MAX_STEPS)]
        max_steps: u64,
    },
    /// List the built-in scenarios and models.
    List,
    /// Draw the plots of an MCAP log written by `zmp run`.
    Plot {
        /// The log.
        log: PathBuf,
        /// Output directory.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Run the cartesian product of parameter values in parallel, one summary row per run.
    Sweep(SweepArgs),
}

/// `zmp run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Scenario file or built-in name (see `zmp list`).
    pub scenario: Option<String>,
    /// MCAP log to write [default: out/<scenario>.mcap].
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Directory for the plots [default: out/<scenario>-plots].
    #[arg(long)]
    pub plots: Option<PathBuf>,
    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Override the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Print the summary as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// The most physics steps (ticks × substeps) the run may take.
    #[arg(long, default_value_t = zmp_sim::DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
}

/// `zmp sweep`.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// Scenario file or built-in name.
    pub scenario: String,
    /// `key=v1,v2,...` with `key` a dotted path in the scenario file, e.g.
    /// `sim.controller.gain=5,10,20` or `sim.disturbances.0.force.0=1,2` (repeatable).
    #[arg(long = "set", required = true)]
    pub set: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
    /// Write to this file instead of stdout.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// The most physics steps (ticks × substeps) each run may take.
    #[arg(long, default_value_t = zmp_sim::DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
}

/// Output format of a sweep.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Format {
    /// Comma-separated values with a header row.
    Csv,
    /// A JSON array of objects.
    Json,
}
