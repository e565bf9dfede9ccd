//! `zmp run`: one scenario into an MCAP log, plots and a summary, with a progress bar and
//! Ctrl-C, SIGTERM or SIGHUP stopping the run (the log is finished either way; see
//! [`super::observe`]).
//!
//! Files (the rules are in [`zmp_scenario::output`] and `zmp run --help`): the log is written
//! to `<log>.<pid>.partial` and renamed onto the log path when the run ends; nothing is
//! written over an input of the run or over the other output; an existing log or plot
//! directory needs `--force`; an interrupted run never replaces an earlier log.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use indicatif::{ProgressBar, ProgressStyle};
use zmp_scenario::log::Series;
use zmp_scenario::output::{self, FileKind, Rules};
use zmp_scenario::runner::Decimated;
use zmp_scenario::{Loaded, Options, Outcome, assets};

use super::observe::{PLOT_SAMPLES, Progress, stop_flag};
use crate::cli::RunArgs;
use crate::exit::Failure;
use crate::plots;

/// Runs the scenario of `args`.
pub fn run(args: RunArgs) -> Result<(), Failure> {
    let name = args
        .scenario
        .unwrap_or_else(|| assets::DEFAULT_SCENARIO.to_owned());
    let loaded = zmp_scenario::load(&name)?;
    let figures = loaded.figures()?;
    // Every configuration problem is refused before an output is touched (as `zmp validate`
    // refuses it): the runner builds the simulation again, which costs milliseconds.
    let model = loaded.model()?;
    loaded.simulation(&model, args.max_steps)?;
    loaded.check_encoding(&model, args.encoding)?;
    let stem = loaded.scenario.scenario.name.clone();
    // The scenario's name is the user's text: made a safe file name before it is a path.
    let file_stem = output::safe_file_name(&stem, "scenario");
    let mcap = args
        .output
        .unwrap_or_else(|| PathBuf::from(format!("out/{file_stem}.mcap")));
    let plot_dir = (!args.no_plots).then(|| {
        args.plots
            .unwrap_or_else(|| PathBuf::from(format!("out/{file_stem}-plots")))
    });
    let mut inputs = loaded.input_files();
    let log_other = [("log", mcap.clone())];
    let dir_other: Vec<_> = plot_dir
        .iter()
        .map(|d| ("plot directory", d.clone()))
        .collect();
    // Both refused before anything runs; the log is locked until it is renamed.
    if let Some(dir) = &plot_dir {
        output::check_dir(
            dir,
            &Rules::cli(&inputs, args.force).with_others(&log_other),
        )?;
    }
    let pending = output::Pending::begin(
        &mcap,
        FileKind::Mcap,
        &Rules::cli(&inputs, args.force).with_others(&dir_other),
    )?;
    let stop = stop_flag();
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::new(0)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ticks ({eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(stem.clone());
    let mut progress = Progress {
        bar,
        stop,
        plot: (!args.no_plots).then(|| Decimated::new(0, PLOT_SAMPLES)),
    };
    let options = Options {
        seed: args.seed,
        mcap: Some(pending.temp()),
        max_steps: args.max_steps,
        encoding: args.encoding,
    };
    let outcome = zmp_scenario::run(&loaded, &options, &mut progress);
    progress.bar.finish_and_clear();
    let outcome = match outcome {
        Ok(o) => o,
        // Stopped at the tick the physics became invalid: its log, finished up to that tick,
        // is kept as an interrupted run's is.
        Err(e) if e.physics_invalid() => {
            let kept = pending.finish(true)?;
            return Err(Failure::Runtime(format!(
                "{e}; {} holds the run up to that tick, with a `physics_invalid` event",
                kept.path.display()
            )));
        }
        // A failed run's log is not a log: dropping `pending` removes it, an earlier log
        // stays.
        Err(e) => return Err(e.into()),
    };
    // An interrupted run never replaces an earlier log: its finished log stays beside it.
    let finished = pending.finish(outcome.interrupted)?;
    let (log, kept_beside) = (finished.path, finished.kept_beside);
    inputs.push(("log", log.clone()));
    let mut plot_files = Vec::new();
    if let (Some(plot), Some(dir)) = (&progress.plot, plot_dir) {
        let series = Series::from_samples(
            plot.samples(),
            &outcome.events,
            &outcome.joint_names,
            outcome.metadata.clone(),
        );
        let input = plots::Input {
            series: &series,
            scenario: &loaded.scenario,
            figures: &figures,
        };
        let rules = Rules::cli(&inputs, args.force).with_others(&log_other);
        plot_files = output::write_dir(&dir, &rules, |tmp| plots::write_all(&input, tmp))?;
    }
    let compared = if args.compare && !outcome.interrupted {
        let (other, label) = loaded.counterpart();
        let mut quiet = Progress {
            bar: ProgressBar::hidden(),
            stop: Arc::clone(&progress.stop),
            plot: None,
        };
        let options = Options {
            seed: args.seed,
            mcap: None,
            max_steps: args.max_steps,
            ..Options::default()
        };
        Some((label, zmp_scenario::run(&other, &options, &mut quiet)?))
    } else {
        None
    };
    print_outcome(
        &loaded,
        &outcome,
        &log,
        &plot_files,
        args.json,
        compared.as_ref(),
    );
    if kept_beside {
        return Err(Failure::Runtime(format!(
            "interrupted: {} holds the run up to the stop, finished and indexed (the earlier \
             log {} is not replaced by an interrupted run)",
            log.display(),
            mcap.display()
        )));
    }
    if outcome.interrupted {
        return Err(Failure::Runtime(format!(
            "interrupted: {} holds the run up to the stop, finished and indexed",
            log.display()
        )));
    }
    let failed = outcome.verdicts.iter().filter(|v| !v.ok).count();
    if failed > 0 {
        return Err(Failure::Expectations(failed));
    }
    Ok(())
}

fn print_outcome(
    loaded: &Loaded,
    o: &Outcome,
    mcap: &Path,
    plots: &[PathBuf],
    json: bool,
    compared: Option<&(&str, Outcome)>,
) {
    if json {
        let v = serde_json::json!({
            "scenario": loaded.scenario.scenario.name,
            "summary": o.summary,
            "expectations": o.verdicts,
            "log": mcap,
            "plots": plots,
            "interrupted": o.interrupted,
            "compare": compared.map(|(label, c)| serde_json::json!({
                "controller": label,
                "summary": c.summary,
            })),
        });
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
        return;
    }
    println!(
        "scenario: {} — {}",
        loaded.scenario.scenario.name, loaded.scenario.scenario.description
    );
    match compared {
        None => {
            for (label, value) in o.summary.rows() {
                println!("  {label:<40} {value}");
            }
        }
        Some((other, c)) => {
            let this = if loaded.scenario.sim.controller.is_paper_law() {
                "paper's law"
            } else {
                "with the additions"
            };
            println!("  {:<40} {this:<34} {other} (--compare)", "");
            for ((label, value), (_, theirs)) in o.summary.rows().into_iter().zip(c.summary.rows())
            {
                println!("  {label:<40} {value:<34} {theirs}");
            }
        }
    }
    for v in &o.verdicts {
        println!(
            "  expect {:<33} {} ({})",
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
