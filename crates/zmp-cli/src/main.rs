//! `zmp`: run the paper's experiments from TOML scenarios into MCAP logs and plots.
//!
//! Exit codes are decided in [`zmp_cli::exit`]: 0 success, 1 runtime failure, 2 usage or configuration
//! error, 3 an expectation of the scenario failed.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Parser, Subcommand};

use zmp_cli::exit::Failure;
use zmp_cli::{exit, log, plots, run, scenario, sweep};

/// Balance control of a legged robot by angular momentum, with the ZMP as the actuating
/// signal: run the paper's experiments in simulation.
#[derive(Parser)]
#[command(name = "zmp", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario (a TOML file, or a built-in name; default `momentum-zero`): writes an
    /// MCAP log and plots, prints a summary, checks the scenario's expectations.
    Run {
        /// Scenario file or built-in name (see `zmp list`).
        scenario: Option<String>,
        /// MCAP log to write [default: out/<scenario>.mcap].
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Directory for the plots [default: out/<scenario>-plots].
        #[arg(long)]
        plots: Option<PathBuf>,
        /// Skip the plots.
        #[arg(long)]
        no_plots: bool,
        /// Override the scenario's seed.
        #[arg(long)]
        seed: Option<u64>,
        /// Print the summary as JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Check a scenario (parse, ranges, model, joints) without running it.
    Validate {
        /// Scenario file or built-in name.
        scenario: String,
    },
    /// List the built-in scenarios.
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
    Sweep {
        /// Scenario file or built-in name.
        scenario: String,
        /// `key=v1,v2,...` with `key` a dotted path in the scenario file, e.g.
        /// `sim.controller.gain=5,10,20` or `sim.disturbances.0.force.0=1,2` (repeatable).
        #[arg(long = "set", required = true)]
        set: Vec<String>,
        /// Output format.
        #[arg(long, value_enum, default_value = "csv")]
        format: sweep::Format,
        /// Write to this file instead of stdout.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    exit::finish(dispatch(cli.command))
}

fn dispatch(command: Command) -> Result<(), Failure> {
    match command {
        Command::Run {
            scenario,
            output,
            plots,
            no_plots,
            seed,
            json,
        } => {
            let name = scenario.unwrap_or_else(|| scenario::DEFAULT.to_owned());
            let loaded = scenario::load(&name)?;
            let stem = loaded.scenario.scenario.name.clone();
            let mcap = output.unwrap_or_else(|| PathBuf::from(format!("out/{stem}.mcap")));
            if let Some(dir) = mcap.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir)?;
            }
            let stop = Arc::new(AtomicBool::new(false));
            let flag = Arc::clone(&stop);
            // A second handler cannot be installed in one process; ignoring that is safe.
            let _ = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed));
            let progress = std::io::stderr().is_terminal();
            let outcome = run::run(&loaded, seed, Some(&mcap), progress, &stop)?;
            let mut plot_files = Vec::new();
            if !no_plots {
                let dir = plots.unwrap_or_else(|| PathBuf::from(format!("out/{stem}-plots")));
                let series = log::Series::from_samples(
                    &outcome.output.samples,
                    &outcome.output.events,
                    outcome.metadata.clone(),
                );
                plot_files = plots::write_all(&series, &dir)?;
            }
            print_outcome(&loaded, &outcome, &mcap, &plot_files, json);
            if outcome.interrupted {
                return Err(Failure::Runtime(
                    "interrupted: the log holds the run up to the stop".into(),
                ));
            }
            let failed = outcome.verdicts.iter().filter(|v| !v.ok).count();
            if failed > 0 {
                return Err(Failure::Expectations(failed));
            }
            Ok(())
        }
        Command::Validate { scenario } => {
            let loaded = scenario::load(&scenario)?;
            let sim = loaded.simulation()?;
            println!(
                "{}: ok ({}, {} joints, {:.3} s at dt = {} s)",
                loaded.source,
                sim.model().name,
                sim.model().dof(),
                sim.config().duration,
                sim.config().dt
            );
            Ok(())
        }
        Command::List => {
            for (name, text) in scenario::BUILTIN {
                let d = scenario::parse(text, name, scenario::builtin_dir())
                    .map(|l| l.scenario.scenario.description)
                    .unwrap_or_else(|e| format!("(broken: {e})"));
                println!("{name:<22} {d}");
            }
            Ok(())
        }
        Command::Plot { log, output } => {
            let series = log::Series::read(&log)?;
            if series.time.is_empty() {
                return Err(Failure::Config(format!(
                    "{}: no samples in the log",
                    log.display()
                )));
            }
            for p in plots::write_all(&series, &output)? {
                println!("{}", p.display());
            }
            Ok(())
        }
        Command::Sweep {
            scenario,
            set,
            format,
            output,
        } => sweep::sweep(&scenario, &set, format, output.as_deref()),
    }
}

fn print_outcome(
    loaded: &scenario::Loaded,
    o: &run::Outcome,
    mcap: &std::path::Path,
    plots: &[PathBuf],
    json: bool,
) {
    if json {
        let v = serde_json::json!({
            "scenario": loaded.scenario.scenario.name,
            "summary": o.summary,
            "expectations": o.verdicts,
            "log": mcap,
            "plots": plots,
            "interrupted": o.interrupted,
        });
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
        return;
    }
    println!(
        "scenario: {} — {}",
        loaded.scenario.scenario.name, loaded.scenario.scenario.description
    );
    for (label, value) in o.summary.rows() {
        println!("  {label:<32} {value}");
    }
    for v in &o.verdicts {
        println!(
            "  expect {:<25} {} ({})",
            v.key,
            if v.ok { "ok" } else { "FAILED" },
            v.detail
        );
    }
    println!("log: {}", mcap.display());
    if let Some(dir) = plots.first().and_then(|p| p.parent()) {
        println!("plots: {}", dir.display());
    }
}
