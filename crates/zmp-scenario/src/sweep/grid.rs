//! The grid of a sweep as the user writes it: `--set key=V1,V2,...` settings (values are TOML
//! values split on the commas outside brackets, braces and quotes; a repeated key appends)
//! and `--seeds 1,2,3` or `--seeds 1..100` (inclusive).

use crate::error::{Error, Result};

/// One swept key of the scenario document and its values, in the order given.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// The dotted key, e.g. `sim.controller.gain` or `sim.disturbances.0.force.0`.
    pub key: String,
    /// The values, as TOML values.
    pub values: Vec<toml::Value>,
}

/// What a sweep varies: the swept keys (outermost first) and the seeds (innermost; `None`:
/// each point keeps the seed its scenario sets).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Grid {
    /// The swept keys, in the order first given.
    pub settings: Vec<Setting>,
    /// The seeds each combination runs with.
    pub seeds: Option<Vec<u64>>,
}

/// The key `--seeds` sweeps, which `--set` may not sweep as well.
pub const SEED_KEY: &str = "sim.seed";

impl Grid {
    /// Adds `values` to `key`: a new swept key, or more values of one already given (so a
    /// value holding commas can also be given alone in a repeated `--set`).
    pub fn add(&mut self, key: &str, values: Vec<toml::Value>) -> Result<()> {
        if key.is_empty() || key.split('.').any(str::is_empty) {
            return Err(Error::config(
                format!("--set {key}="),
                "the key must be a dotted path such as `sim.controller.gain`",
            ));
        }
        if values.is_empty() {
            return Err(Error::config(format!("--set {key}="), "no value"));
        }
        match self.settings.iter_mut().find(|s| s.key == key) {
            Some(s) => s.values.extend(values),
            None => self.settings.push(Setting {
                key: key.to_owned(),
                values,
            }),
        }
        Ok(())
    }

    /// Adds one `--set key=V1,V2,...` argument.
    pub fn add_arg(&mut self, arg: &str) -> Result<()> {
        let (key, values) = arg
            .split_once('=')
            .ok_or_else(|| Error::config(format!("--set {arg}"), "expected key=V1,V2,..."))?;
        self.add(key, parse_values(values)?)
    }

    /// The number of points: the product of the value counts times the seed count.
    pub fn len(&self) -> usize {
        let seeds = self.seeds.as_ref().map_or(1, Vec::len);
        self.settings
            .iter()
            .map(|s| s.values.len())
            .product::<usize>()
            * seeds
    }

    /// Whether the grid has no point (a `--seeds` list that is empty).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The swept keys in column order.
    pub fn keys(&self) -> Vec<String> {
        self.settings.iter().map(|s| s.key.clone()).collect()
    }
}

/// The values of `V1,V2,...`: split on the commas outside `[]`, `{}` and quotes, each read
/// as a TOML value (`5`, `0.5`, `true`, `"a,b"`, `[1, 2]`, `{ kind = "sine" }`); a piece
/// that is not a TOML value is a string (`kind=sine` gives `"sine"`), unless it opens a
/// bracket, brace or quote it does not close (an error).
pub fn parse_values(text: &str) -> Result<Vec<toml::Value>> {
    split_outside(text)?
        .into_iter()
        .map(|piece| {
            let piece = piece.trim();
            if piece.is_empty() {
                return Err(Error::config(
                    format!("--set ...={text}"),
                    "an empty value (two commas in a row, or one at the end)",
                ));
            }
            Ok(toml_value(piece).unwrap_or_else(|| toml::Value::String(piece.to_owned())))
        })
        .collect()
}

/// `piece` read as one TOML value, if it is one.
fn toml_value(piece: &str) -> Option<toml::Value> {
    toml::from_str::<toml::Table>(&format!("v = {piece}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
}

/// Splits on the commas at depth 0 outside quotes (TOML's `"..."` with `\` escapes and
/// `'...'` literals).
fn split_outside(text: &str) -> Result<Vec<&str>> {
    let mut pieces = Vec::new();
    let mut depth = 0usize;
    let mut quote: Option<char> = None;
    let mut escaped = false;
    let mut start = 0;
    for (i, c) in text.char_indices() {
        if let Some(q) = quote {
            if escaped {
                escaped = false;
            } else if c == '\\' && q == '"' {
                escaped = true;
            } else if c == q {
                quote = None;
            }
            continue;
        }
        match c {
            '"' | '\'' => quote = Some(c),
            '[' | '{' => depth += 1,
            ']' | '}' => {
                depth = depth.checked_sub(1).ok_or_else(|| {
                    Error::config(format!("--set ...={text}"), format!("an unopened `{c}`"))
                })?;
            }
            ',' if depth == 0 => {
                pieces.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    if quote.is_some() || depth > 0 {
        return Err(Error::config(
            format!("--set ...={text}"),
            "an unclosed quote, bracket or brace",
        ));
    }
    pieces.push(&text[start..]);
    Ok(pieces)
}

/// The most seeds a `--seeds` range may give (a typo such as `1..1000000000` is refused
/// instead of planning a billion runs).
pub const MAX_SEEDS: u64 = 1_000_000;

/// `--seeds 1,2,3` or `--seeds 1..100` (both ends included), or a mix (`1..3,10`).
pub fn parse_seeds(text: &str) -> Result<Vec<u64>> {
    let bad = |why: String| Error::config(format!("--seeds {text}"), why);
    let number = |s: &str| {
        s.trim()
            .parse::<u64>()
            .map_err(|_| bad(format!("`{}` is not a seed (an integer >= 0)", s.trim())))
    };
    let mut seeds = Vec::new();
    for part in text.split(',') {
        match part.split_once("..") {
            Some((a, b)) => {
                let (a, b) = (number(a)?, number(b)?);
                if b < a {
                    return Err(bad(format!("the range {a}..{b} is empty")));
                }
                if b - a >= MAX_SEEDS {
                    return Err(bad(format!("more than {MAX_SEEDS} seeds")));
                }
                seeds.extend(a..=b);
            }
            None => seeds.push(number(part)?),
        }
    }
    Ok(seeds)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values(text: &str) -> Vec<toml::Value> {
        parse_values(text).unwrap()
    }

    #[test]
    fn values_split_outside_brackets_and_quotes() {
        use toml::Value::{Array, Float, Integer, String as S};
        assert_eq!(values("5,10.5"), [Integer(5), Float(10.5)]);
        assert_eq!(
            values("[1, 2],[3,4]"),
            [
                Array(vec![Integer(1), Integer(2)]),
                Array(vec![Integer(3), Integer(4)])
            ]
        );
        assert_eq!(
            values(r#""a,b",'c,d',sine"#),
            [S("a,b".into()), S("c,d".into()), S("sine".into())]
        );
        assert_eq!(values(r#""a\",b""#), [S("a\",b".into())]);
        let table = &values("{ kind = \"sine\", amplitude = 0.2 },1")[0];
        assert_eq!(
            table.get("kind").and_then(toml::Value::as_str),
            Some("sine")
        );
        for bad in ["[1,2", "\"a", "1,,2", "1]", "1,"] {
            assert!(parse_values(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_repeated_key_appends() {
        let mut g = Grid::default();
        g.add_arg("sim.controller.gain=5,10").unwrap();
        g.add_arg("sim.dt=0.001").unwrap();
        g.add_arg("sim.controller.gain=[1,2]").unwrap();
        assert_eq!(g.keys(), ["sim.controller.gain", "sim.dt"]);
        assert_eq!(g.settings[0].values.len(), 3);
        g.seeds = Some(parse_seeds("1..4").unwrap());
        assert_eq!(g.len(), 12);
        assert!(g.add_arg("gain").is_err() && g.add_arg("sim..x=1").is_err());
    }

    #[test]
    fn seeds_are_lists_and_inclusive_ranges() {
        assert_eq!(parse_seeds("1,2,3").unwrap(), [1, 2, 3]);
        assert_eq!(parse_seeds("1..100").unwrap().len(), 100);
        assert_eq!(parse_seeds("0..2,9").unwrap(), [0, 1, 2, 9]);
        for bad in ["", "a", "3..1", "-1", "1..x", "0..99999999999"] {
            let e = parse_seeds(bad).unwrap_err().to_string();
            assert!(e.contains("--seeds"), "{bad}: {e}");
        }
    }
}
