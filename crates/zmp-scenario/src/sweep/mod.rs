//! Parameter sweeps: the cartesian product of swept keys' values over a scenario, times a
//! list of seeds, as self-contained [`Point`]s validated before anything runs, and one
//! [`Row`] per finished run. Front ends run the points (threads, processes, a cluster) and
//! write the rows; both `zmp sweep` and `zmp.sweep` use this module's points and rows.
//!
//! - [`grid`]: `--set key=V1,V2,...` (TOML values split on the commas outside brackets and
//!   quotes; a repeated key appends) and `--seeds 1,2,3` / `1..100`.
//! - [`point`]: one run, shippable (the scenario text with its values, the seed, the model
//!   directory).
//! - [`row`]: `index`, `seed`, the swept keys, the summary's figures, `expectations_ok`.

pub mod grid;
pub mod point;
pub mod row;

pub use grid::{Grid, SEED_KEY, Setting, parse_seeds, parse_values};
pub use point::Point;
pub use row::Row;

use crate::error::{Error, Result};
use crate::scenario::{self, Loaded};

/// Every point of `grid` over `base`, in grid order (the first swept key outermost, the
/// seeds innermost). Nothing runs before all are valid: the base scenario first (its error
/// is its own), then each value alone (an error names the key and the value: `sim.dt=-1: ...`), then each
/// combination (model, joints, ranges, at most `max_steps` physics steps).
pub fn plan(base: &Loaded, grid: &Grid, max_steps: u64) -> Result<Vec<Point>> {
    if grid.seeds.is_some() && grid.settings.iter().any(|s| s.key == SEED_KEY) {
        return Err(Error::config(
            format!("--set {SEED_KEY}"),
            "the seeds are swept by --seeds (`seeds=` from Python): give them there only",
        ));
    }
    if grid.seeds.as_ref().is_some_and(Vec::is_empty) {
        return Err(Error::config("--seeds", "no seed"));
    }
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
    let mut combos: Vec<Vec<(String, toml::Value)>> = vec![vec![]];
    for s in &grid.settings {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                s.values.iter().map(move |v| {
                    let mut c = c.clone();
                    c.push((s.key.clone(), v.clone()));
                    c
                })
            })
            .collect();
    }
    let mut points = Vec::with_capacity(grid.len());
    for values in combos {
        let origin = format!("{} [{}]", base.origin, point::label(&values));
        let loaded = scenario_of(base, &doc, &values, &origin, max_steps)?;
        let seeds = grid
            .seeds
            .clone()
            .unwrap_or_else(|| vec![loaded.scenario.sim.seed]);
        for seed in seeds {
            points.push(Point {
                index: points.len(),
                seed,
                values: values.clone(),
                text: loaded.text.clone(),
                origin: loaded.origin.clone(),
                base_dir: loaded.base_dir.clone(),
                max_steps,
            });
        }
    }
    Ok(points)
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
