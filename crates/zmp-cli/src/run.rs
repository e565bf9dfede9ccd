//! Running one scenario: the simulation tick by tick, the MCAP log written as it goes, the
//! summary and the expectations at the end.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use indicatif::{ProgressBar, ProgressStyle};
use zmp_sim::{SimOutput, Simulation};

use crate::exit::Failure;
use crate::log::Log;
use crate::scenario::Loaded;
use crate::summary::{Summary, Verdict};

/// A finished (or interrupted) run.
pub struct Outcome {
    /// The samples and events.
    pub output: SimOutput,
    /// The figures.
    pub summary: Summary,
    /// The expectations' verdicts.
    pub verdicts: Vec<Verdict>,
    /// The metadata record written to the log (and used by the plots).
    pub metadata: BTreeMap<String, String>,
    /// `true` if Ctrl-C stopped the run before its end.
    pub interrupted: bool,
}

/// The metadata record of a run.
fn metadata(loaded: &Loaded, sim: &Simulation) -> BTreeMap<String, String> {
    let c = sim.config();
    let m = sim.model();
    BTreeMap::from([
        ("scenario".into(), loaded.scenario.scenario.name.clone()),
        ("source".into(), loaded.source.clone()),
        ("seed".into(), c.seed.to_string()),
        ("zmp_version".into(), env!("CARGO_PKG_VERSION").into()),
        ("model".into(), m.path.display().to_string()),
        ("dt".into(), c.dt.to_string()),
        ("gain".into(), c.controller.gain.to_string()),
        ("sole_heel".into(), m.sole.heel.to_string()),
        ("sole_toe".into(), m.sole.toe.to_string()),
    ])
}

/// Runs `loaded` (with its seed replaced by `seed` if given), writing the log to `mcap` if
/// given. `stop` ends the run early (Ctrl-C); the log is finished either way.
pub fn run(
    loaded: &Loaded,
    seed: Option<u64>,
    mcap: Option<&Path>,
    progress: bool,
    stop: &AtomicBool,
) -> Result<Outcome, Failure> {
    let mut loaded = loaded.clone();
    if let Some(seed) = seed {
        loaded.scenario.sim.seed = seed;
    }
    let mut sim = loaded.simulation()?;
    let metadata = metadata(&loaded, &sim);
    let mut log = match mcap {
        Some(path) => Some(Log::create(
            path,
            sim.model(),
            &loaded.text,
            metadata.clone(),
        )?),
        None => None,
    };
    let c = sim.config().clone();
    let ticks = (c.duration / c.dt).round() as u64;
    let bar = if progress {
        ProgressBar::new(ticks)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ticks ({eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(loaded.scenario.scenario.name.clone());
    let mut samples = Vec::with_capacity(ticks as usize);
    let mut written_events = 0;
    let mut interrupted = false;
    let mut result = Ok(());
    while !sim.is_finished() {
        if stop.load(Ordering::Relaxed) {
            interrupted = true;
            break;
        }
        let sample = sim.step().clone();
        if let Some(log) = log.as_mut() {
            result = log.sample(&sample);
            for e in &sim.events()[written_events..] {
                if result.is_ok() {
                    result = log.event(e);
                }
            }
        }
        written_events = sim.events().len();
        samples.push(sample);
        bar.inc(1);
        if result.is_err() {
            break;
        }
    }
    bar.finish_and_clear();
    if let Some(log) = log {
        log.finish()?;
    }
    result?;
    let output = SimOutput {
        samples,
        events: sim.events().to_vec(),
        fall_time: sim.fall_time(),
    };
    let summary = Summary::of(
        &output.samples,
        &output.events,
        &sim.model().sole,
        c.controller.gain,
        c.dt,
    );
    let verdicts = summary.check(&loaded.scenario.expect);
    Ok(Outcome {
        output,
        summary,
        verdicts,
        metadata,
        interrupted,
    })
}
