//! `zmp sweep`: the cartesian product of parameter values, run in parallel with rayon.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use rayon::prelude::*;
use serde_json::{Map, Value};

use crate::exit::Failure;
use crate::scenario;

/// Output format of a sweep.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Format {
    /// Comma-separated values with a header row.
    Csv,
    /// A JSON array of objects.
    Json,
}

/// Parses `key=v1,v2,...` into the key and the TOML values.
fn parse_set(arg: &str) -> Result<(String, Vec<toml::Value>), Failure> {
    let (key, values) = arg
        .split_once('=')
        .ok_or_else(|| Failure::Config(format!("--set {arg}: expected key=v1,v2,...")))?;
    let values = values
        .split(',')
        .map(|v| {
            toml::from_str::<toml::Table>(&format!("v = {v}"))
                .ok()
                .and_then(|mut t| t.remove("v"))
                .unwrap_or_else(|| toml::Value::String(v.to_owned()))
        })
        .collect();
    Ok((key.to_owned(), values))
}

/// Sets `dotted` (table keys and array indices) in `root`.
fn set_path(root: &mut toml::Value, dotted: &str, value: toml::Value) -> Result<(), Failure> {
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
                    Failure::Config(format!("--set {dotted}: `{part}` is not an index"))
                })?;
                let len = a.len();
                let slot = a.get_mut(idx).ok_or_else(|| {
                    Failure::Config(format!("--set {dotted}: index {idx} out of {len}"))
                })?;
                if last {
                    *slot = value;
                    return Ok(());
                }
                slot
            }
            _ => {
                return Err(Failure::Config(format!(
                    "--set {dotted}: `{part}` is inside a value, not a table"
                )));
            }
        };
    }
    Ok(())
}

/// Runs the sweep and writes one row per combination.
pub fn sweep(
    name: &str,
    sets: &[String],
    format: Format,
    output: Option<&Path>,
) -> Result<(), Failure> {
    let base = scenario::load(name)?;
    let sets: Vec<(String, Vec<toml::Value>)> = sets
        .iter()
        .map(|s| parse_set(s))
        .collect::<Result<_, _>>()?;
    let mut combos: Vec<Vec<(String, toml::Value)>> = vec![vec![]];
    for (key, values) in &sets {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                values
                    .iter()
                    .map(move |v| [c.clone(), vec![(key.clone(), v.clone())]].concat())
            })
            .collect();
    }
    // Build and validate every combination before running any.
    let mut runs = Vec::new();
    for combo in &combos {
        let mut doc: toml::Value =
            toml::from_str(&base.text).map_err(|e| Failure::Config(e.to_string()))?;
        for (k, v) in combo {
            set_path(&mut doc, k, v.clone())?;
        }
        let text = toml::to_string(&doc).map_err(|e| Failure::Config(e.to_string()))?;
        let label = combo
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(" ");
        let loaded = scenario::parse(
            &text,
            &format!("{} [{label}]", base.source),
            base.base_dir.clone(),
        )?;
        loaded.simulation()?;
        runs.push((combo.clone(), loaded));
    }
    let stop = AtomicBool::new(false);
    let rows: Vec<Result<Map<String, Value>, Failure>> = runs
        .par_iter()
        .map(|(combo, loaded)| {
            let o = crate::run::run(loaded, None, None, false, &stop)?;
            let mut row = Map::new();
            for (k, v) in combo {
                row.insert(k.clone(), serde_json::to_value(v).unwrap_or(Value::Null));
            }
            if let Value::Object(m) = serde_json::to_value(&o.summary).unwrap_or(Value::Null) {
                row.extend(m);
            }
            row.insert(
                "expectations_ok".into(),
                Value::Bool(o.verdicts.iter().all(|v| v.ok)),
            );
            Ok(row)
        })
        .collect();
    let rows: Vec<Map<String, Value>> = rows.into_iter().collect::<Result<_, _>>()?;
    let text = match format {
        Format::Json => serde_json::to_string_pretty(&rows).unwrap_or_default(),
        Format::Csv => {
            // The swept keys first, in the order given, then the figures.
            let swept: Vec<String> = sets.iter().map(|(k, _)| k.clone()).collect();
            let rest: Vec<String> = rows
                .first()
                .map(|r| r.keys().filter(|k| !swept.contains(k)).cloned().collect())
                .unwrap_or_default();
            let header: Vec<String> = swept.into_iter().chain(rest).collect();
            let mut out = header.join(",") + "\n";
            for r in &rows {
                let cells: Vec<String> = header
                    .iter()
                    .map(|k| match r.get(k) {
                        Some(Value::String(s)) => s.clone(),
                        Some(Value::Null) | None => String::new(),
                        Some(v) => v.to_string(),
                    })
                    .collect();
                out += &(cells.join(",") + "\n");
            }
            out
        }
    };
    match output {
        Some(p) => std::fs::write(p, text)?,
        None => print!("{text}"),
    }
    Ok(())
}
