//! Running one scenario: the simulation tick by tick, the MCAP log written as it goes, the
//! summary computed online and the expectations at the end. Front ends watch the run through
//! an [`Observer`] (progress bars, stop flags) and know nothing of the loop.
//!
//! **Memory.** The runner keeps no sample: each tick's sample goes to the log, the summary's
//! [`Accumulator`] and the observer, then is dropped, so a run's memory does not grow with
//! its duration (the events excepted: one per tap, fall and saturation edge). An observer
//! that wants samples keeps what it needs, e.g. a [`Decimated`] buffer for plots.

use std::collections::BTreeMap;
use std::num::NonZeroU64;
use std::path::Path;

use zmp_sim::{DEFAULT_MAX_STEPS, Event, Sample};

use crate::error::{Error, Result};
use crate::expect::Verdict;
use crate::log::{Encoding, Log};
use zmp_sim::ResolvedModel;

use crate::scenario::Loaded;
use crate::summary::{Accumulator, Summary};

/// What a run is asked to do besides simulating.
#[derive(Clone, Copy, Debug)]
pub struct Options<'a> {
    /// Replaces the scenario's seed.
    pub seed: Option<u64>,
    /// Writes the MCAP log there.
    pub mcap: Option<&'a Path>,
    /// Replaces the scenario's `[output] encoding` of the log.
    pub encoding: Option<Encoding>,
    /// The most physics steps (ticks × substeps) the run may take; a longer run is a
    /// configuration error before anything runs. Default [`DEFAULT_MAX_STEPS`].
    pub max_steps: u64,
}

impl Default for Options<'_> {
    fn default() -> Self {
        Self {
            seed: None,
            mcap: None,
            encoding: None,
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

/// Every `n`-th tick: ticks `1, 1 + n, 1 + 2n, ...` (counted from 1 as [`Tick::done`] is).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Every(pub NonZeroU64);

impl Every {
    /// Whether tick `done` (1 for the first) is kept.
    pub fn keeps(self, done: u64) -> bool {
        done.saturating_sub(1).is_multiple_of(self.0.get())
    }
}

/// A bounded buffer of samples for plots: every `n`-th tick, with `n` chosen from the run's
/// length so that at most `max` samples are kept (`n = ceil(total / max)`). A line drawn
/// through them misses what lasts less than `n` ticks.
#[derive(Clone, Debug)]
pub struct Decimated {
    every: Every,
    samples: Vec<Sample>,
    max: usize,
}

impl Decimated {
    /// An empty buffer keeping at most `max` (at least 1) samples of a run of `total` ticks.
    pub fn new(total: u64, max: usize) -> Self {
        let max = max.max(1);
        let n = total.div_ceil(max as u64).max(1);
        Self {
            every: Every(NonZeroU64::new(n).unwrap_or(NonZeroU64::MIN)),
            samples: Vec::with_capacity(max.min(usize::try_from(total).unwrap_or(max))),
            max,
        }
    }

    /// Takes the sample of tick `done` if it is one kept (and the buffer is not full).
    pub fn push(&mut self, done: u64, sample: &Sample) {
        if self.every.keeps(done) && self.samples.len() < self.max {
            self.samples.push(sample.clone());
        }
    }

    /// The stride, ticks.
    pub fn every(&self) -> u64 {
        self.every.0.get()
    }

    /// The samples kept, in time order.
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }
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

/// A finished (or interrupted) run. It holds no samples: an observer keeps those it needs.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The events in time order.
    pub events: Vec<Event>,
    /// Time of the first fall, if any, s.
    pub fall_time: Option<f64>,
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
/// `figures` is the list [`Loaded::figures`] gives, which `zmp plot` redraws.
fn metadata(
    loaded: &Loaded,
    model: &ResolvedModel,
    figures: &[crate::figures::Figure],
) -> BTreeMap<String, String> {
    let c = &loaded.scenario.sim;
    let m = &model.model;
    let mut meta = BTreeMap::from([
        ("scenario".into(), loaded.scenario.scenario.name.clone()),
        ("source".into(), loaded.source_name()),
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
    meta.insert(
        crate::figures::METADATA_KEY.into(),
        crate::figures::metadata_value(figures),
    );
    meta
}

/// Runs `loaded` (its seed replaced by `options.seed` if given), writing the log to
/// `options.mcap` if given, in `options.encoding` or else the scenario's `[output]
/// encoding`. The observer may stop the run; the log is finished either way.
/// A run of no tick or of more than `options.max_steps` physics steps is refused as a
/// configuration error naming the key. A run whose physical state stops being finite ends at
/// that tick with a simulation error ([`Error::physics_invalid`]); its log is finished up to
/// that tick.
pub fn run(loaded: &Loaded, options: &Options<'_>, observer: &mut dyn Observer) -> Result<Outcome> {
    let mut loaded = loaded.clone();
    if let Some(seed) = options.seed {
        loaded.scenario.sim.seed = seed;
    }
    let figures = loaded.figures()?;
    let model = loaded.model()?;
    let mut sim = loaded.simulation(&model, options.max_steps)?;
    if options.mcap.is_some() {
        loaded.check_encoding(&model, options.encoding)?;
    }
    let metadata = metadata(&loaded, &model, &figures);
    let mut log = match options.mcap {
        Some(path) => Some(Log::create(
            path,
            &model,
            sim.config(),
            &loaded.text,
            metadata.clone(),
            options.encoding.unwrap_or(loaded.scenario.output.encoding),
        )?),
        None => None,
    };
    let c = sim.config().clone();
    let total = sim.ticks();
    let mut summary = Accumulator::new(sim.model().sole, c.controller.gain, c.dt, total);
    observer.start(total);
    let mut done = 0;
    let mut written_events = 0;
    let mut interrupted = false;
    let mut result = Ok(());
    while !sim.is_finished() {
        sim.step();
        let sample = sim.last_sample();
        done += 1;
        summary.push(sample);
        if let Some(log) = log.as_mut() {
            result = log.sample(sample, &sim.events()[written_events..]);
        }
        written_events = sim.events().len();
        if result.is_err() {
            break;
        }
        let tick = Tick {
            sample,
            done,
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
    // The tick whose state is not finite ended the run (its `physics_invalid` event is in
    // the log, finished up to it): an error, never a summary of NaNs.
    if let Some(zmp_sim::SimError::PhysicsInvalid { time, what }) = sim.physics_invalid() {
        return Err(Error::Simulation {
            origin: loaded.origin.clone(),
            source: zmp_sim::SimError::PhysicsInvalid {
                time: *time,
                what: what.clone(),
            },
        });
    }
    let summary = summary.finish(sim.events());
    let verdicts = summary.check(&loaded.scenario.expect);
    Ok(Outcome {
        events: sim.events().to_vec(),
        fall_time: sim.fall_time(),
        summary,
        verdicts,
        metadata,
        interrupted,
        joint_names: sim.model().joint_names(),
    })
}
