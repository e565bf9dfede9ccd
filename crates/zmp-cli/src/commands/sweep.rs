//! `zmp sweep`: the points of `zmp_scenario::sweep::Plan` (validated before any runs, made
//! one at a time as they run: memory does not grow with the grid) run on `-j N` threads, one CSV row each through the `csv` crate, flushed as it is
//! written, in grid order (a finished row waits only for the earlier ones); a progress bar
//! on a terminal; Ctrl-C, SIGTERM or SIGHUP stop the runs under way and keep every finished
//! row (exit 1); `--plot` draws the robustness map of the finished rows.

use std::collections::BTreeMap;
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, mpsc};

use indicatif::{ProgressBar, ProgressStyle};
use zmp_scenario::output::{self, FileKind, Rules};
use zmp_scenario::sweep::{self, Grid, Plan, Row};

use super::observe::{Progress, stop_flag};
use crate::cli::SweepArgs;
use crate::exit::Failure;
use crate::sweep_map;

/// How a sweep's runs ended.
struct Ended {
    /// The finished rows, in grid order, kept only for the map (`--plot`).
    rows: Vec<Row>,
    /// How many rows were written.
    written: usize,
    /// Whether Ctrl-C (or SIGTERM, SIGHUP) stopped it.
    interrupted: bool,
    /// The first run that failed, if one did (the runs after it were not started).
    failed: Option<Failure>,
}

/// Runs the sweep of `args`.
pub fn sweep(args: &SweepArgs) -> Result<(), Failure> {
    let base = zmp_scenario::load(&args.scenario)?;
    let mut grid = Grid::default();
    for s in &args.set {
        grid.add_arg(s)?;
    }
    grid.seeds = args.seeds.as_deref().map(sweep::parse_seeds).transpose()?;
    let header = Row::header(&grid.keys());
    let map = args
        .plot
        .as_deref()
        .map(|p| sweep_map::Map::new(p, &grid, &header, &args.plot_figure))
        .transpose()?;
    let points = Plan::new(&base, &grid, args.max_steps)?;
    let inputs = base.input_files();
    let csv_other: Vec<_> = args.output.iter().map(|p| ("CSV", p.clone())).collect();
    let map_other: Vec<_> = args
        .plot
        .iter()
        .map(|p| ("--plot map", p.clone()))
        .collect();
    let rules = Rules::cli(&inputs, args.force);
    // Both refused before anything runs, and locked until they are renamed.
    let map_kind = args.plot.as_deref().map(map_kind).transpose()?;
    if let (Some(p), Some(kind)) = (&args.plot, map_kind) {
        output::check_file(p, kind, &rules.with_others(&csv_other))?;
    }
    let pending = args
        .output
        .as_deref()
        .map(|p| output::Pending::begin(p, FileKind::Csv, &rules.with_others(&map_other)))
        .transpose()?;
    let map_pending = match (&args.plot, map_kind) {
        (Some(p), Some(kind)) => Some(output::Pending::begin(
            p,
            kind,
            &rules.with_others(&csv_other),
        )?),
        _ => None,
    };
    let partial = pending.as_ref().map(|p| p.temp().to_path_buf());
    let sink: Box<dyn Write> = match &pending {
        Some(p) => Box::new(p.open()?),
        None => Box::new(std::io::stdout()),
    };
    let written = partial.clone();
    let write_err = move |e: csv::Error| -> Failure {
        let place = written
            .as_deref()
            .map_or_else(|| "stdout".to_owned(), |p| p.display().to_string());
        Failure::Runtime(format!("{place}: {e}"))
    };
    let mut csv = csv::Writer::from_writer(sink);
    csv.write_record(&header).map_err(&write_err)?;
    csv.flush().map_err(|e| write_err(e.into()))?;
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::new(points.len())
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("sweep [{bar:40}] {pos}/{len} runs ({eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let stop = stop_flag();
    let ended = run_points(
        &points,
        usize::from(args.jobs),
        map.is_some(),
        &stop,
        &bar,
        |row| {
            csv.write_record(row.texts()).map_err(&write_err)?;
            csv.flush().map_err(|e| write_err(e.into()))
        },
    );
    bar.finish_and_clear();
    drop(csv);
    // A failed write (the file is not a table of rows): dropping `pending` removes it.
    let ended = ended?;
    // An interrupted sweep never replaces an earlier file: its rows stay beside it.
    let finished = pending.map(|p| p.finish(ended.interrupted)).transpose()?;
    let kept_beside = finished.as_ref().is_some_and(|f| f.kept_beside);
    let file = finished.map(|f| f.path);
    // The map of the finished rows, if any finished.
    if let (Some(map), Some(p), false) = (&map, map_pending, ended.written == 0) {
        map.write(p.temp(), &ended.rows)?;
        p.commit()?;
    }
    let total = points.len();
    let place = file.map_or_else(|| "stdout".to_owned(), |p| p.display().to_string());
    if let Some(e) = ended.failed {
        return Err(Failure::Runtime(format!(
            "{e} ({} of {total} rows written to {place})",
            ended.written
        )));
    }
    if ended.interrupted {
        return Err(Failure::Runtime(format!(
            "interrupted: {} of {total} rows written to {place}{}",
            ended.written,
            if kept_beside {
                " (an interrupted sweep does not replace the earlier file)"
            } else {
                ""
            }
        )));
    }
    Ok(())
}

/// Runs the points of `plan` on `jobs` threads, each made when a thread takes it, passing
/// each finished row to `write` in grid order (a
/// row waits for the earlier ones only; once one is missing, interrupted or failed, the
/// later finished rows follow in order at the end). Stops starting runs when `stop` is set
/// or a run fails; an error of `write` stops every run.
fn run_points(
    points: &Plan,
    jobs: usize,
    keep_rows: bool,
    stop: &Arc<AtomicBool>,
    bar: &ProgressBar,
    mut write: impl FnMut(&Row) -> Result<(), Failure>,
) -> Result<Ended, Failure> {
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<(usize, Result<Option<Row>, Failure>)>();
    std::thread::scope(|scope| {
        for _ in 0..(jobs as u64).min(points.len()) {
            let tx = tx.clone();
            let (next, failed) = (&next, &failed);
            scope.spawn(move || {
                while !stop.load(Ordering::Relaxed) && !failed.load(Ordering::Relaxed) {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(point) = points.point(i as u64) else {
                        break;
                    };
                    let mut observer = Progress {
                        bar: ProgressBar::hidden(),
                        stop: Arc::clone(stop),
                        plot: None,
                    };
                    let result = point
                        .and_then(|point| {
                            point
                                .run(&mut observer)
                                .map(|o| (!o.interrupted).then(|| point.row(&o)))
                        })
                        .map_err(Failure::from);
                    failed.fetch_or(result.is_err(), Ordering::Relaxed);
                    if tx.send((i, result)).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        let mut ended = Ended {
            rows: Vec::new(),
            written: 0,
            interrupted: false,
            failed: None,
        };
        let mut pending: BTreeMap<usize, Option<Row>> = BTreeMap::new();
        let mut in_order = 0;
        let mut gap = false;
        for (i, result) in rx {
            bar.inc(1);
            let row = match result {
                Ok(row) => {
                    ended.interrupted |= row.is_none();
                    row
                }
                Err(e) => {
                    ended.failed.get_or_insert(e);
                    None
                }
            };
            pending.insert(i, row);
            while !gap {
                match pending.remove(&in_order) {
                    Some(Some(row)) => {
                        if let Err(e) = write(&row) {
                            stop.store(true, Ordering::Relaxed);
                            return Err(e);
                        }
                        ended.written += 1;
                        if keep_rows {
                            ended.rows.push(row);
                        }
                        in_order += 1;
                    }
                    Some(None) => gap = true,
                    None => break,
                }
            }
        }
        // After a gap: the later rows that finished, in order.
        for row in pending.into_values().flatten() {
            write(&row)?;
            ended.written += 1;
            if keep_rows {
                ended.rows.push(row);
            }
        }
        ended.interrupted |= stop.load(Ordering::Relaxed);
        Ok(ended)
    })
}

/// The kind of the map `path` names by its extension (`.svg` or `.png`).
fn map_kind(path: &Path) -> Result<FileKind, Failure> {
    FileKind::of_image(path).ok_or_else(|| {
        Failure::Config(format!(
            "{}: --plot draws an .svg or a .png file",
            path.display()
        ))
    })
}
