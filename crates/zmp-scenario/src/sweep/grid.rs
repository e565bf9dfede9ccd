//! The grid of a sweep as the user writes it: `--set key=V1,V2,...` settings (values are TOML
//! values split on the commas outside brackets, braces and quotes; a repeated key appends)
//! and `--seeds 1,2,3` or `--seeds 1..100` (inclusive), and the limits of a sweep, the same
//! for `zmp sweep` and `zmp.sweep` ([`MAX_SEEDS`], [`MAX_KEYS`], [`MAX_POINTS`]).
//!
//! A grid holds what the user wrote, not its product: a seed range is one [`Seeds`] run
//! however long, and the points are generated one at a time from it ([`super::Plan`]), so a
//! sweep's memory does not depend on its size.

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
    pub seeds: Option<Seeds>,
}

/// The most seeds one sweep may give (a typo such as `1..1000000000` is refused instead of
/// planning a billion runs).
pub const MAX_SEEDS: u64 = 1_000_000;

/// The most keys one sweep may vary.
pub const MAX_KEYS: usize = 32;

/// The most points (runs) one sweep may have: the product of the keys' value counts and the
/// seed count. A million runs of a second each is eleven days on one core.
pub const MAX_POINTS: u64 = 1_000_000;

/// The seeds of a sweep as runs of consecutive seeds (`1..100` is one run of 100), in the
/// order given: memory grows with the runs written, not with the seeds.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Seeds {
    /// `(first seed, count)` of each run.
    runs: Vec<(u64, u64)>,
    /// The seeds in all runs.
    len: u64,
}

impl Seeds {
    /// Appends the seeds `first..=last` (one seed when equal); refused past [`MAX_SEEDS`] in
    /// all, and for an empty range, with `origin` (`--seeds 1..5`, `seeds`) in the error.
    pub fn push_range(&mut self, first: u64, last: u64, origin: &str) -> Result<()> {
        if last < first {
            return Err(Error::config(
                origin,
                format!("the range {first}..{last} is empty"),
            ));
        }
        let count = (last - first).saturating_add(1);
        if count > MAX_SEEDS - self.len {
            return Err(Error::config(
                origin,
                format!("more than {MAX_SEEDS} seeds (the most a sweep may have)"),
            ));
        }
        match self.runs.last_mut() {
            Some((a, n)) if a.checked_add(*n) == Some(first) => *n += count,
            _ => self.runs.push((first, count)),
        }
        self.len += count;
        Ok(())
    }

    /// Appends one seed.
    pub fn push(&mut self, seed: u64, origin: &str) -> Result<()> {
        self.push_range(seed, seed, origin)
    }

    /// How many seeds.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether there is no seed.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The `i`-th seed (from 0), if there are that many.
    pub fn get(&self, mut i: u64) -> Option<u64> {
        for &(first, count) in &self.runs {
            if i < count {
                return Some(first + i);
            }
            i -= count;
        }
        None
    }

    /// Every seed, in order.
    pub fn iter(&self) -> impl Iterator<Item = u64> + '_ {
        self.runs
            .iter()
            .flat_map(|&(first, count)| first..first + count)
    }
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

    /// The number of points: the product of the value counts times the seed count; refused
    /// past [`MAX_POINTS`] (and past [`MAX_KEYS`] keys) before anything is built.
    pub fn points(&self) -> Result<u64> {
        if self.settings.len() > MAX_KEYS {
            return Err(Error::config(
                format!("--set {}", self.settings[MAX_KEYS].key),
                format!("more than {MAX_KEYS} swept keys (the most a sweep may have)"),
            ));
        }
        let seeds = self.seeds.as_ref().map_or(1, Seeds::len);
        let mut n = seeds;
        for s in &self.settings {
            n = n.saturating_mul(s.values.len() as u64);
        }
        if n > MAX_POINTS {
            return Err(Error::config(
                "--set/--seeds",
                format!(
                    "{} points, more than {MAX_POINTS} (the most a sweep may have): {} seeds \
                     times {}",
                    if n == u64::MAX {
                        "too many".to_owned()
                    } else {
                        n.to_string()
                    },
                    seeds,
                    self.settings
                        .iter()
                        .map(|s| format!("{} values of {}", s.values.len(), s.key))
                        .collect::<Vec<_>>()
                        .join(" times ")
                ),
            ));
        }
        Ok(n)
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

/// `--seeds 1,2,3` or `--seeds 1..100` (both ends included), or a mix (`1..3,10`); at most
/// [`MAX_SEEDS`] in all.
pub fn parse_seeds(text: &str) -> Result<Seeds> {
    let origin = format!("--seeds {text}");
    let bad = |why: String| Error::config(&origin, why);
    let number = |s: &str| {
        s.trim()
            .parse::<u64>()
            .map_err(|_| bad(format!("`{}` is not a seed (an integer >= 0)", s.trim())))
    };
    let mut seeds = Seeds::default();
    for part in text.split(',') {
        match part.split_once("..") {
            Some((a, b)) => seeds.push_range(number(a)?, number(b)?, &origin)?,
            None => seeds.push(number(part)?, &origin)?,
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
        assert_eq!(g.points().unwrap(), 12);
        assert!(g.add_arg("gain").is_err() && g.add_arg("sim..x=1").is_err());
    }

    #[test]
    fn the_points_and_keys_are_limited() {
        let mut g = Grid::default();
        g.add_arg("a.b=1,2,3").unwrap();
        g.seeds = Some(parse_seeds("1..400000").unwrap());
        let e = g.points().unwrap_err().to_string();
        assert!(e.contains("1200000 points, more than 1000000"), "{e}");
        let mut g = Grid::default();
        for k in 0..=MAX_KEYS {
            g.add_arg(&format!("a.k{k}=1,2")).unwrap();
        }
        assert!(
            g.points()
                .unwrap_err()
                .to_string()
                .contains("more than 32 swept keys")
        );
    }

    #[test]
    fn seeds_are_lists_and_inclusive_ranges() {
        let list = |t: &str| parse_seeds(t).unwrap().iter().collect::<Vec<_>>();
        assert_eq!(list("1,2,3"), [1, 2, 3]);
        assert_eq!(parse_seeds("1..100").unwrap().len(), 100);
        assert_eq!(list("0..2,9"), [0, 1, 2, 9]);
        assert_eq!(parse_seeds("0..2,9").unwrap().get(3), Some(9));
        // The most seeds in one range, and in several.
        assert_eq!(parse_seeds("1..1000000").unwrap().len(), MAX_SEEDS);
        for bad in [
            "",
            "a",
            "3..1",
            "-1",
            "1..x",
            "0..99999999999",
            "1..1000001",
            "1..600000,1..500000",
        ] {
            let e = parse_seeds(bad).unwrap_err().to_string();
            assert!(e.contains("--seeds"), "{bad}: {e}");
        }
    }
}
