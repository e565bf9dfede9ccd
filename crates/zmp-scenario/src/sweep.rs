//! Parameter sweeps: the cartesian product of `key=v1,v2,...` settings over a scenario, each
//! combination a validated [`Loaded`] scenario, and one summary row per run. Front ends run
//! the combinations (in parallel or not) and write the rows.

use serde_json::{Map, Value};

use crate::error::{Error, Result};
use crate::runner::Outcome;
use crate::scenario::{self, Loaded};

/// One `--set key=v1,v2,...`: a dotted key of the scenario document and its values.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// The dotted key, e.g. `sim.controller.gain` or `sim.disturbances.0.force.0`.
    pub key: String,
    /// The values, as TOML values.
    pub values: Vec<toml::Value>,
}

/// One combination: the values of every setting, and the scenario they make.
#[derive(Clone, Debug)]
pub struct Combination {
    /// `(key, value)` in the order of the settings.
    pub values: Vec<(String, toml::Value)>,
    /// The scenario with those values set (validated against its model).
    pub scenario: Loaded,
}

/// Parses `key=v1,v2,...` into the key and the TOML values.
pub fn parse_setting(arg: &str) -> Result<Setting> {
    let (key, values) = arg
        .split_once('=')
        .ok_or_else(|| Error::config(format!("--set {arg}"), "expected key=v1,v2,..."))?;
    let values = values
        .split(',')
        .map(|v| {
            toml::from_str::<toml::Table>(&format!("v = {v}"))
                .ok()
                .and_then(|mut t| t.remove("v"))
                .unwrap_or_else(|| toml::Value::String(v.to_owned()))
        })
        .collect();
    Ok(Setting {
        key: key.to_owned(),
        values,
    })
}

/// Sets `dotted` (table keys and array indices) in `root`.
fn set_path(root: &mut toml::Value, dotted: &str, value: toml::Value) -> Result<()> {
    let mut node = root;
    let parts: Vec<&str> = dotted.split('.').collect();
    for (i, part) in parts.iter().enumerate() {
        let last = i + 1 == parts.len();
        node = match node {
            toml::Value::Table(t) => {
                if last {
                    t.insert((*part).to_owned(), value);
                    return Ok(());
                }
                t.entry((*part).to_owned())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            }
            toml::Value::Array(a) => {
                let idx: usize = part.parse().map_err(|_| {
                    Error::config(
                        format!("--set {dotted}"),
                        format!("`{part}` is not an index"),
                    )
                })?;
                let len = a.len();
                let slot = a.get_mut(idx).ok_or_else(|| {
                    Error::config(
                        format!("--set {dotted}"),
                        format!("index {idx} out of {len}"),
                    )
                })?;
                if last {
                    *slot = value;
                    return Ok(());
                }
                slot
            }
            _ => {
                return Err(Error::config(
                    format!("--set {dotted}"),
                    format!("`{part}` is inside a value, not a table"),
                ));
            }
        };
    }
    Ok(())
}

/// Every combination of `settings` over `base`, each built and validated (model, joints,
/// ranges, at most `max_steps` physics steps) before any runs.
pub fn plan(base: &Loaded, settings: &[Setting], max_steps: u64) -> Result<Vec<Combination>> {
    let mut combos: Vec<Vec<(String, toml::Value)>> = vec![vec![]];
    for s in settings {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                s.values
                    .iter()
                    .map(move |v| [c.clone(), vec![(s.key.clone(), v.clone())]].concat())
            })
            .collect();
    }
    let doc: toml::Value =
        toml::from_str(&base.text).map_err(|e| Error::config(&base.origin, e.to_string()))?;
    combos
        .into_iter()
        .map(|values| {
            let mut doc = doc.clone();
            for (k, v) in &values {
                set_path(&mut doc, k, v.clone())?;
            }
            let text =
                toml::to_string(&doc).map_err(|e| Error::config(&base.origin, e.to_string()))?;
            let label = values
                .iter()
                .map(|(k, v)| format!("{k}={v}"))
                .collect::<Vec<_>>()
                .join(" ");
            let scenario = scenario::parse(
                &text,
                &format!("{} [{label}]", base.origin),
                base.base_dir.clone(),
            )?;
            scenario.simulation(&scenario.model()?, max_steps)?;
            Ok(Combination { values, scenario })
        })
        .collect()
}

/// The row of one run: the swept values (in the order of the settings), the seed, the
/// summary's figures and whether every expectation held.
pub fn row(combination: &Combination, outcome: &Outcome) -> Map<String, Value> {
    let mut row = Map::new();
    for (k, v) in &combination.values {
        row.insert(k.clone(), serde_json::to_value(v).unwrap_or(Value::Null));
    }
    row.insert(
        "seed".into(),
        Value::from(combination.scenario.scenario.sim.seed),
    );
    if let Value::Object(m) = serde_json::to_value(&outcome.summary).unwrap_or(Value::Null) {
        row.extend(m);
    }
    row.insert(
        "expectations_ok".into(),
        Value::Bool(outcome.verdicts.iter().all(|v| v.ok)),
    );
    row
}
