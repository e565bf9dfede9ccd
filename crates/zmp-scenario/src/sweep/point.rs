//! One point of a sweep: self-contained (the scenario text with its values set, the seed,
//! the directory a relative model path resolves against), so it can be shipped to another
//! thread, process or machine and run there; [`Point::run`] gives its outcome and
//! [`Point::row`] its row.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::runner::{Observer, Options, Outcome};
use crate::scenario::{self, Loaded};

use super::row::Row;

/// One run of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Its place in grid order, from 0.
    pub index: usize,
    /// The seed it runs with.
    pub seed: u64,
    /// `(key, value)` of every swept key, in column order.
    pub values: Vec<(String, toml::Value)>,
    /// The scenario text with those values set.
    pub text: String,
    /// The base scenario's origin and the values, for error messages.
    pub origin: String,
    /// Where a relative model path resolves (the base scenario's directory; `None` for a
    /// built-in scenario). A worker on another machine needs the model at this path, or a
    /// `builtin:` model.
    pub base_dir: Option<PathBuf>,
    /// The most physics steps (ticks × substeps) the run may take.
    pub max_steps: u64,
}

impl Point {
    /// The scenario of this point, parsed again from its text.
    pub fn load(&self) -> Result<Loaded> {
        scenario::parse(&self.text, &self.origin, self.base_dir.clone())
    }

    /// Runs the point (no log) under `observer`, which may stop it (the outcome is then
    /// marked interrupted and is not a row).
    pub fn run(&self, observer: &mut dyn Observer) -> Result<Outcome> {
        let options = Options {
            seed: Some(self.seed),
            mcap: None,
            max_steps: self.max_steps,
            ..Options::default()
        };
        crate::runner::run(&self.load()?, &options, observer)
    }

    /// The row of this point's finished run.
    pub fn row(&self, outcome: &Outcome) -> Row {
        Row::new(self, outcome)
    }
}

/// `label` of `(key, value)` pairs: `key=value key=value`.
pub(super) fn label(values: &[(String, toml::Value)]) -> String {
    values
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Sets the dotted key `dotted` (table keys and array indices) in `root` to `value`; a
/// missing table on the way is created, an array index must exist.
pub(super) fn set_path(root: &mut toml::Value, dotted: &str, value: toml::Value) -> Result<()> {
    let err = |why: String| Error::config(format!("--set {dotted}"), why);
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
                let idx: usize = part
                    .parse()
                    .map_err(|_| err(format!("`{part}` is not an index of an array")))?;
                let len = a.len();
                let slot = a
                    .get_mut(idx)
                    .ok_or_else(|| err(format!("index {idx} out of {len}")))?;
                if last {
                    *slot = value;
                    return Ok(());
                }
                slot
            }
            _ => return Err(err(format!("`{part}` is inside a value, not a table"))),
        };
    }
    Ok(())
}
