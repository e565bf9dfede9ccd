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
    #[command(after_long_help = RUN_FILES)]
    Run(RunArgs),
    /// Check a scenario (parse, ranges, model, joints) without running it.
    Validate {
        /// Scenario file or built-in name.
        scenario: String,
        /// The most physics steps (ticks × substeps) a run may take.
        #[arg(long, default_value_t = zmp_sim::DEFAULT_MAX_STEPS)]
        max_steps: u64,
        /// Print the verdict as one JSON object on stdout (`"ok": false` and the error too,
        /// with the same exit code).
        #[arg(long)]
        json: bool,
    },
    /// List the built-in scenarios and models.
    List {
        /// Print them as one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Print a shell completion script for zmp on stdout, e.g.
    /// `zmp completions bash > ~/.local/share/bash-completion/completions/zmp`.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
    /// Draw the plots of an MCAP log written by `zmp run` (a log cut short by a killed run
    /// too: what it holds is plotted, with a warning).
    Plot {
        /// The log.
        log: PathBuf,
        /// Output directory (refused if it exists and is not empty, unless --force).
        #[arg(short, long)]
        output: PathBuf,
        /// Write into a non-empty directory, replacing the plot files of the same names.
        #[arg(long)]
        force: bool,
    },
    /// Rewrite a log cut short (a run killed with SIGKILL leaves `<log>.partial`) as a
    /// finished, indexed one, keeping every whole chunk; reports what it kept.
    Recover {
        /// The log cut short.
        input: PathBuf,
        /// The finished log to write (refused if it is the input, or exists unless --force).
        #[arg(short, long)]
        output: PathBuf,
        /// Replace an existing output file.
        #[arg(long)]
        force: bool,
    },
    /// Run the cartesian product of parameter values in parallel, one summary row per run.
    Sweep(SweepArgs),
}

/// What `zmp run` does with files, at the end of `zmp run --help`.
const RUN_FILES: &str = "\
Files:
  The log is written to <log>.partial beside the log and renamed onto it when the run ends,
  so the log path only ever holds a finished log. Nothing is written over an input of the
  run (the scenario file, the model file), nor over something that is not a regular file.
  An existing log, its .partial, or a non-empty plot directory is refused unless --force.

  If the run fails (an I/O error, a full disk), the partial file is removed and an earlier
  log is untouched. If it is interrupted (Ctrl-C, SIGTERM, SIGHUP: exit code 1), its log is
  finished and renamed onto the log path, unless an earlier log is there: an interrupted
  run never replaces one, and its finished log stays at <log>.partial. A run killed with
  SIGKILL leaves <log>.partial holding every closed chunk: `zmp recover <log>.partial -o
  <log>` rewrites it as a finished log.

  The default paths are out/<name>.mcap and out/<name>-plots, with <name> the scenario's
  name made a safe file name (letters, digits, - and _; `../../x` gives `x`).";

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
    /// Replace an existing log (and its .partial) and write into a non-empty plot directory,
    /// replacing the plot files of the same names (see "Files" below).
    #[arg(long)]
    pub force: bool,
    /// Also run the scenario with the other controller (the paper's law if the scenario
    /// turns on an addition — posture loop, estimator, observer — otherwise the law with them)
    /// and print both summaries side by side (the second run writes no log or plots)
    #[arg(long)]
    pub compare: bool,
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
    /// Write to this file instead of stdout (through `<file>.partial`, renamed when complete;
    /// refused over the scenario file, and over an existing file unless --force).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// The most physics steps (ticks × substeps) each run may take.
    #[arg(long, default_value_t = zmp_sim::DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
    /// Replace an existing output file.
    #[arg(long)]
    pub force: bool,
}

/// Output format of a sweep.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Format {
    /// Comma-separated values with a header row.
    Csv,
    /// A JSON array of objects.
    Json,
}
