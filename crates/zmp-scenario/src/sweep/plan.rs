//! The points of a sweep as a lazy product: [`Plan`] holds the base scenario, the swept
//! keys' values and the seeds (runs of them), and makes point `i` when it is asked for
//! ([`Plan::point`]): memory does not depend on the number of points (a million seeds held
//! 1.85 GB of points before the first run when they were all built first).
//!
//! **Order.** The first swept key is the outermost loop and the seeds the innermost: point
//! `i` is combination `c = i / seeds` (its values read off `c` in mixed radix, the last key
//! fastest) with seed `i % seeds`.
//!
//! **Validation.** Before anything runs ([`Plan::new`]): the base scenario, then each value
//! alone (an error names the key and the value: `sim.dt=-1: ...`), then every combination
//! when there are at most [`CHECKED_COMBINATIONS`] of them. Beyond that each combination is
//! validated when its first point is made (the cost of checking a million combinations up
//! front is a run's set-up a million times): one that is invalid only together stops the
//! sweep there, as a configuration error, with the rows before it kept.

use std::sync::{Arc, Mutex, PoisonError};

use super::grid::{Grid, SEED_KEY, Seeds, Setting};
use super::point::{self, Point};
use crate::error::{Error, Result};
use crate::scenario::{self, Loaded};

/// `(key, value)` of every swept key of one combination.
type Values = Vec<(String, toml::Value)>;

/// How many combinations [`Plan::new`] validates before anything runs (all of them up to
/// this many).
pub const CHECKED_COMBINATIONS: u64 = 1024;

/// The points of a sweep, made one at a time.
#[derive(Debug)]
pub struct Plan {
    base: Loaded,
    /// The base scenario's document, which each combination's values are set in.
    doc: toml::Value,
    settings: Vec<Setting>,
    seeds: Option<Seeds>,
    combinations: u64,
    len: u64,
    max_steps: u64,
    /// The last combination made (its index and scenario), which the points of its seeds
    /// share.
    last: Mutex<Option<(u64, Arc<Loaded>)>>,
}

impl Plan {
    /// The plan of `grid` over `base`, validated as the module says.
    pub fn new(base: &Loaded, grid: &Grid, max_steps: u64) -> Result<Self> {
        if grid.seeds.is_some() && grid.settings.iter().any(|s| s.key == SEED_KEY) {
            return Err(Error::config(
                format!("--set {SEED_KEY}"),
                "the seeds are swept by --seeds (`seeds=` from Python): give them there only",
            ));
        }
        if grid.seeds.as_ref().is_some_and(Seeds::is_empty) {
            return Err(Error::config("--seeds", "no seed"));
        }
        let len = grid.points()?;
        validate(base, max_steps)?;
        let doc: toml::Value =
            toml::from_str(&base.text).map_err(|e| Error::config(&base.origin, e.to_string()))?;
        for s in &grid.settings {
            for v in &s.values {
                let one = [(s.key.clone(), v.clone())];
                scenario_of(base, &doc, &one, &base.origin, max_steps)
                    .map_err(|e| Error::config(format!("{}={v}", s.key), e.to_string()))?;
            }
        }
        let combinations = grid
            .settings
            .iter()
            .map(|s| s.values.len() as u64)
            .product();
        let plan = Self {
            base: base.clone(),
            doc,
            settings: grid.settings.clone(),
            seeds: grid.seeds.clone(),
            combinations,
            len,
            max_steps,
            last: Mutex::new(None),
        };
        if combinations <= CHECKED_COMBINATIONS {
            for c in 0..combinations {
                plan.combination(c)?;
            }
        }
        Ok(plan)
    }

    /// The number of points.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether the plan has no point (never: an empty grid is refused).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The seeds per combination (1 when each keeps its scenario's seed).
    fn per_combination(&self) -> u64 {
        self.seeds.as_ref().map_or(1, Seeds::len)
    }

    /// The `(key, value)` pairs of combination `c`.
    fn values(&self, mut c: u64) -> Values {
        let mut out = Vec::with_capacity(self.settings.len());
        for s in self.settings.iter().rev() {
            let n = s.values.len() as u64;
            let i = usize::try_from(c % n).unwrap_or(0);
            out.push((s.key.clone(), s.values[i].clone()));
            c /= n;
        }
        out.reverse();
        out
    }

    /// The scenario of combination `c`, made once for all its seeds.
    fn combination(&self, c: u64) -> Result<(Values, Arc<Loaded>)> {
        let values = self.values(c);
        let mut last = self.last.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some((i, loaded)) = last.as_ref()
            && *i == c
        {
            return Ok((values, Arc::clone(loaded)));
        }
        let origin = format!("{} [{}]", self.base.origin, point::label(&values));
        let loaded = Arc::new(scenario_of(
            &self.base,
            &self.doc,
            &values,
            &origin,
            self.max_steps,
        )?);
        *last = Some((c, Arc::clone(&loaded)));
        Ok((values, loaded))
    }

    /// Point `index` (from 0), `None` past the last; an error if its combination is invalid
    /// (see the module).
    pub fn point(&self, index: u64) -> Option<Result<Point>> {
        if index >= self.len {
            return None;
        }
        let per = self.per_combination();
        let (c, s) = (index / per, index % per);
        Some(self.combination(c).map(|(values, loaded)| {
            let seed = match &self.seeds {
                Some(seeds) => seeds.get(s).unwrap_or(loaded.scenario.sim.seed),
                None => loaded.scenario.sim.seed,
            };
            Point {
                index: usize::try_from(index).unwrap_or(usize::MAX),
                seed,
                values,
                text: loaded.text.clone(),
                origin: loaded.origin.clone(),
                base_dir: loaded.base_dir.clone(),
                max_steps: self.max_steps,
            }
        }))
    }

    /// Every point in grid order, made as the iterator is advanced.
    pub fn iter(&self) -> impl Iterator<Item = Result<Point>> + '_ {
        (0..self.len).map_while(|i| self.point(i))
    }

    /// The number of combinations of the swept keys' values.
    pub fn combinations(&self) -> u64 {
        self.combinations
    }
}

/// `base` with `values` set in its document `doc`, parsed (named `origin` in errors) and
/// validated.
fn scenario_of(
    base: &Loaded,
    doc: &toml::Value,
    values: &[(String, toml::Value)],
    origin: &str,
    max_steps: u64,
) -> Result<Loaded> {
    let mut doc = doc.clone();
    for (k, v) in values {
        point::set_path(&mut doc, k, v.clone())?;
    }
    let text = toml::to_string(&doc).map_err(|e| Error::config(&base.origin, e.to_string()))?;
    // The text is rewritten: its lines are not the user's, so errors name keys only.
    let parsed = scenario::parse(&text, origin, base.base_dir.clone()).map_err(keys_only)?;
    let keyed = Loaded::from_scenario(parsed.scenario, origin, base.base_dir.clone());
    validate(&keyed, max_steps)?;
    Ok(keyed)
}

/// A configuration error without its line and column (which point into a rewritten text),
/// keeping its key.
fn keys_only(e: Error) -> Error {
    match e {
        Error::Config {
            origin,
            at: Some(at),
            message,
        } => Error::Config {
            origin,
            at: None,
            message: at
                .key
                .map_or_else(|| message.clone(), |k| format!("`{k}`: {message}")),
        },
        other => other,
    }
}

/// Checks that `loaded` would run: its model loads and its simulation builds.
fn validate(loaded: &Loaded, max_steps: u64) -> Result<()> {
    loaded.simulation(&loaded.model()?, max_steps).map(drop)
}
