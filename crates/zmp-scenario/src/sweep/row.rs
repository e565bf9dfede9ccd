//! The row of one run, the same for every front end (the CSV of `zmp sweep`, the dicts of
//! `zmp.sweep`): `index`, `seed`, the swept keys, the summary's figures in the order
//! [`Summary`] declares them, and `expectations_ok`.

use std::fmt;

use serde::Serialize;
use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};
use serde_json::Value;

use crate::runner::Outcome;
use crate::summary::Summary;

use super::point::Point;

/// The column after the summary's figures: whether every `[expect]`ation held.
pub const EXPECTATIONS_OK: &str = "expectations_ok";

/// One run's cells, named, in column order.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// `(column, value)`: numbers in SI units (see [`Summary`]), `null` for a figure with no
    /// data.
    pub cells: Vec<(String, Value)>,
}

impl Row {
    /// The row of `point`'s finished run.
    pub fn new(point: &Point, outcome: &Outcome) -> Self {
        let mut cells = vec![
            ("index".to_owned(), Value::from(point.index)),
            ("seed".to_owned(), Value::from(point.seed)),
        ];
        for (k, v) in &point.values {
            cells.push((k.clone(), serde_json::to_value(v).unwrap_or(Value::Null)));
        }
        cells.extend(fields(&outcome.summary));
        cells.push((
            EXPECTATIONS_OK.to_owned(),
            Value::Bool(outcome.verdicts.iter().all(|v| v.ok)),
        ));
        Self { cells }
    }

    /// The header of the rows of a sweep over `keys`, known before any run.
    pub fn header(keys: &[String]) -> Vec<String> {
        let mut h = vec!["index".to_owned(), "seed".to_owned()];
        h.extend(keys.iter().cloned());
        h.extend(fields(&Summary::default()).into_iter().map(|(k, _)| k));
        h.push(EXPECTATIONS_OK.to_owned());
        h
    }

    /// The value of column `name`.
    pub fn get(&self, name: &str) -> Option<&Value> {
        self.cells.iter().find(|(k, _)| k == name).map(|(_, v)| v)
    }

    /// The cells as text, for CSV: see [`cell`].
    pub fn texts(&self) -> Vec<String> {
        self.cells.iter().map(|(_, v)| cell(v)).collect()
    }
}

/// A value as a CSV cell: empty for `null`, a string as itself, `true`/`false`, a number in
/// the shortest form that reads back to the same `f64` (`0.001`, `1e-7`), an array or table
/// as JSON text (`[1.0,2.0]`).
pub fn cell(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The fields of a struct in the order it serialises them (a `serde_json::Map` would sort
/// them by name).
fn fields(v: &impl Serialize) -> Vec<(String, Value)> {
    serde_json::to_string(v)
        .ok()
        .and_then(|text| serde_json::from_str::<Ordered>(&text).ok())
        .map(|o| o.0)
        .unwrap_or_default()
}

/// A JSON object's entries in their order in the text.
struct Ordered(Vec<(String, Value)>);

impl<'de> Deserialize<'de> for Ordered {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Ordered;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Ordered, A::Error> {
                let mut out = Vec::new();
                while let Some(entry) = map.next_entry::<String, Value>()? {
                    out.push(entry);
                }
                Ok(Ordered(out))
            }
        }
        d.deserialize_map(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_figures_keep_the_order_of_the_summary() {
        let h = Row::header(&["sim.controller.gain".to_owned()]);
        assert_eq!(&h[..4], ["index", "seed", "sim.controller.gain", "ticks"]);
        assert_eq!(h[4], "duration");
        assert_eq!(h.last().map(String::as_str), Some(EXPECTATIONS_OK));
        assert!(h.iter().any(|c| c == "max_abs_k_error"));
    }

    #[test]
    fn cells_read_back() {
        assert_eq!(cell(&Value::Null), "");
        assert_eq!(cell(&Value::from("a,b")), "a,b");
        assert_eq!(cell(&Value::from(1e-7)), "1e-7");
        assert_eq!(cell(&Value::from(0.1)), "0.1");
        assert_eq!(cell(&serde_json::json!([1.0, 2])), "[1.0,2]");
        assert_eq!(cell(&Value::Bool(false)), "false");
    }
}
