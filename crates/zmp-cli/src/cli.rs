//! The command line: every argument of every command, parsed by clap.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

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
        /// Output directory (a new or empty one, or one zmp made: one that holds plots is
        /// refused unless --force).
        #[arg(short, long)]
        output: PathBuf,
        /// Write into a plot directory zmp made, replacing the finished figures of the same
        /// names and nothing else.
        #[arg(long)]
        force: bool,
    },
    /// Rewrite a log cut short (a run killed with SIGKILL leaves `<log>.<pid>.partial`) as a
    /// finished, indexed one, keeping every whole chunk; reports what it kept.
    Recover {
        /// The log cut short.
        input: PathBuf,
        /// The finished log to write (refused if it is the input, or exists unless --force).
        #[arg(short, long)]
        output: PathBuf,
        /// Replace an existing output file (a finished MCAP log only).
        #[arg(long)]
        force: bool,
    },
    /// Run the cartesian product of parameter values (times seeds), one CSV row of summary
    /// figures per run, written as each finishes; Ctrl-C keeps every finished row.
    Sweep(SweepArgs),
}

/// What `zmp run` does with files, at the end of `zmp run --help`.
const RUN_FILES: &str = "\
Files:
  The log is written to <log>.<pid>.partial beside the log (<pid> this process's id) and
  renamed onto it when the run ends, so the log path only ever holds a finished log; <log>.lock
  keeps a second writer of the same log out while it is written. Nothing is written over an
  input of the run (the scenario file, the model file), over the other output (the plots
  never go in a directory holding the log), nor over something that is not a regular file.
  An existing log or plot directory is refused unless --force, which replaces only a
  finished MCAP log, and only zmp's finished figures in a plot directory zmp made (a
  non-empty directory zmp did not make is always refused).

  If the run fails (an I/O error, a full disk), the partial file is removed and an earlier
  log is untouched. If it is interrupted (Ctrl-C, SIGTERM, SIGHUP: exit code 1), or stopped
  because its physics became invalid (a NaN state: exit code 1), its log is finished and
  renamed onto the log path, unless an earlier log is there: an interrupted run never
  replaces one, and its finished log stays at <log>.<pid>.partial. A run killed with SIGKILL
  leaves <log>.<pid>.partial holding every closed chunk: `zmp recover <log>.<pid>.partial
  -o <log>` rewrites it as a finished log. See docs/outputs.md.

  The default paths are out/<name>.mcap and out/<name>-plots, with <name> the scenario's
  name made a safe file name (letters, digits, - and _; `../../x` gives `x`).";

/// `zmp run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Scenario file or built-in name (see `zmp list`).
    pub scenario: Option<String>,
    /// MCAP log to write [default: out/SCENARIO.mcap].
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Directory for the plots [default: out/SCENARIO-plots].
    #[arg(long)]
    pub plots: Option<PathBuf>,
    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Override the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// The log's message encoding: `json` (JSON Schemas) or `protobuf` (protobuf
    /// descriptors, the more compact; both Foxglove-native) [default: the scenario's
    /// `[output] encoding`, else json].
    #[arg(long, value_name = "json|protobuf")]
    pub encoding: Option<zmp_scenario::log::Encoding>,
    /// Print the summary as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// The most physics steps (ticks × substeps) the run may take.
    #[arg(long, default_value_t = zmp_sim::DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
    /// Replace an existing finished log, and write into a plot directory zmp made, replacing
    /// its finished figures of the same names (see "Files" below).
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
    /// `key=V1,V2,...` with `key` a dotted path in the scenario file, e.g.
    /// `sim.controller.gain=5,10,20` or `sim.disturbances.0.force.0=1,2`. Values are TOML,
    /// split on the commas outside brackets and quotes (`sim.disturbances.0.force=[1,0,0],[2,0,0]`);
    /// a repeated `--set` of a key adds values to it. The first key is the outermost loop.
    #[arg(long = "set", required = true, value_name = "KEY=V1,V2,...")]
    pub set: Vec<String>,
    /// The seeds of each combination: `1,2,3` or `1..100` (inclusive); the `seed` column
    /// [default: the scenario's seed].
    #[arg(long, value_name = "LIST|A..B")]
    pub seeds: Option<String>,
    /// Runs at once (threads). Rows are written in grid order whatever N: a finished row
    /// waits only for the earlier ones.
    #[arg(short, long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: u16,
    /// Write the CSV to this file instead of stdout (through `<file>.<pid>.partial`, one row
    /// flushed as each run finishes, renamed when the sweep ends or is interrupted; refused
    /// over the scenario file or the map, and over an existing file unless --force).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Draw a robustness map (`.png` or `.svg`): the mean over seeds of --plot-figure over
    /// the first two swept keys.
    #[arg(long, value_name = "MAP.png|svg")]
    pub plot: Option<PathBuf>,
    /// The column the map shows (a summary figure, or `expectations_ok` as 0/1).
    #[arg(long, default_value = "max_abs_k_error", requires = "plot")]
    pub plot_figure: String,
    /// The most physics steps (ticks × substeps) each run may take.
    #[arg(long, default_value_t = zmp_sim::DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
    /// Replace an existing output file or map (a finished sweep CSV, a finished figure).
    #[arg(long)]
    pub force: bool,
}
