//! Running one scenario: the simulation tick by tick, the MCAP log written as it goes, the
//! summary and the expectations at the end. Front ends watch the run through an
//! [`Observer`] (progress bars, stop flags) and know nothing of the loop.

use std::collections::BTreeMap;
use std::path::Path;

use zmp_sim::{Event, Sample, SimOutput};

use crate::error::Result;
use crate::expect::Verdict;
use crate::log::Log;
use zmp_sim::ResolvedModel;

use crate::scenario::Loaded;
use crate::summary::Summary;

/// What a run is asked to do besides simulating.
#[derive(Clone, Copy, Debug, Default)]
pub struct Options<'a> {
    /// Replaces the scenario's seed.
    pub seed: Option<u64>,
    /// Writes the MCAP log there.
    pub mcap: Option<&'a Path>,
}

/// What an observer sees after each tick.
#[derive(Clone, Copy, Debug)]
pub struct Tick<'a> {
    /// The sample of the tick.
    pub sample: &'a Sample,
    /// Ticks done so far (1 after the first).
    pub done: u64,
    /// Ticks the run lasts if nothing stops it.
    pub total: u64,
    /// The events of the run so far.
    pub events: &'a [Event],
}

/// Whether the run goes on after a tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Go on.
    Continue,
    /// Stop now: the log is finished and the outcome is marked interrupted.
    Stop,
}

/// Watches a run tick by tick.
pub trait Observer {
    /// Called before the first tick with the number of ticks the run lasts.
    fn start(&mut self, _total: u64) {}
    /// Called after each tick.
    fn tick(&mut self, tick: &Tick<'_>) -> Flow;
}

/// Any `FnMut(&Tick) -> Flow` is an observer.
impl<F: FnMut(&Tick<'_>) -> Flow> Observer for F {
    fn tick(&mut self, tick: &Tick<'_>) -> Flow {
        self(tick)
    }
}

/// An observer that lets every run finish.
#[derive(Clone, Copy, Debug, Default)]
pub struct Unobserved;

impl Observer for Unobserved {
    fn tick(&mut self, _tick: &Tick<'_>) -> Flow {
        Flow::Continue
    }
}

/// A finished (or interrupted) run.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The samples and events.
    pub output: SimOutput,
    /// The figures.
    pub summary: Summary,
    /// The expectations' verdicts.
    pub verdicts: Vec<Verdict>,
    /// The metadata record written to the log (and used by the plots).
    pub metadata: BTreeMap<String, String>,
    /// `true` if the observer stopped the run before its end.
    pub interrupted: bool,
    /// The model's joint names in chain order (the per-joint columns of the samples).
    pub joint_names: Vec<String>,
}

/// The git revision this library was built from, when the build could tell.
pub const GIT_REVISION: Option<&str> = option_env!("ZMP_GIT_REVISION");

/// The metadata record of a run: what ran, with what, by which build. Nothing in it depends
/// on where the checkout or the scenario file is, so two clones write the same bytes.
fn metadata(loaded: &Loaded, model: &ResolvedModel) -> BTreeMap<String, String> {
    let c = &loaded.scenario.sim;
    let m = &model.model;
    let mut meta = BTreeMap::from([
        ("scenario".into(), loaded.scenario.scenario.name.clone()),
        ("source".into(), loaded.origin.clone()),
        ("seed".into(), c.seed.to_string()),
        ("zmp_version".into(), env!("CARGO_PKG_VERSION").into()),
        ("model".into(), model.reference.clone()),
        ("robot".into(), m.name.clone()),
        ("joints".into(), m.joint_names().join(",")),
        ("dt".into(), c.dt.to_string()),
        ("gain".into(), c.controller.gain.to_string()),
        ("sole_heel".into(), m.sole.heel.to_string()),
        ("sole_toe".into(), m.sole.toe.to_string()),
    ]);
    if let Some(rev) = GIT_REVISION {
        meta.insert("git_revision".into(), rev.into());
    }
    meta
}

/// Runs `loaded` (its seed replaced by `options.seed` if given), writing the log to
/// `options.mcap` if given. The observer may stop the run; the log is finished either way.
pub fn run(loaded: &Loaded, options: &Options<'_>, observer: &mut dyn Observer) -> Result<Outcome> {
    let mut loaded = loaded.clone();
    if let Some(seed) = options.seed {
        loaded.scenario.sim.seed = seed;
    }
    let model = loaded.model()?;
    let mut sim = loaded.simulation(&model)?;
    let metadata = metadata(&loaded, &model);
    let mut log = match options.mcap {
        Some(path) => Some(Log::create(path, &model, &loaded.text, metadata.clone())?),
        None => None,
    };
    let c = sim.config().clone();
    let total = (c.duration / c.dt).round() as u64;
    observer.start(total);
    let mut samples = Vec::with_capacity(usize::try_from(total).unwrap_or(0).min(1 << 20));
    let mut written_events = 0;
    let mut interrupted = false;
    let mut result = Ok(());
    while !sim.is_finished() {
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
        if result.is_err() {
            break;
        }
        let tick = Tick {
            sample: sim.last_sample(),
            done: samples.len() as u64,
            total,
            events: sim.events(),
        };
        if observer.tick(&tick) == Flow::Stop {
            interrupted = !sim.is_finished();
            break;
        }
    }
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
        joint_names: sim.model().joint_names(),
    })
}
