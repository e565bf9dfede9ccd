//! Scenario files: a `[scenario]` header, optional `[expect]`ations and the `[sim]`
//! configuration of zmp-sim, parsed strictly (unknown keys are errors, every error names the
//! line, column and key).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use zmp_sim::SimConfig;

use crate::exit::Failure;

/// The built-in scenarios, `(name, file text)`; their paths resolve against `scenarios/`.
pub const BUILTIN: [(&str, &str); 5] = [
    (
        "zmp-sawtooth",
        include_str!("../../../scenarios/zmp-sawtooth.toml"),
    ),
    (
        "momentum-zero",
        include_str!("../../../scenarios/momentum-zero.toml"),
    ),
    ("taps", include_str!("../../../scenarios/taps.toml")),
    (
        "momentum-step",
        include_str!("../../../scenarios/momentum-step.toml"),
    ),
    (
        "stiff-ankle-baseline",
        include_str!("../../../scenarios/stiff-ankle-baseline.toml"),
    ),
];

/// The scenario `zmp run` runs without an argument.
pub const DEFAULT: &str = "momentum-zero";

/// The directory the built-in scenarios live in (their relative model paths resolve here).
pub fn builtin_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// The `[scenario]` header.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// Short name, e.g. `momentum-zero`.
    pub name: String,
    /// One line: what the scenario reproduces.
    #[serde(default)]
    pub description: String,
}

/// Expectations checked at the end of a run; each absent one is not checked.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expectations {
    /// Whether the leg falls.
    pub fell: Option<bool>,
    /// Upper bound of `max |K - K_ref|` over the run, N m s.
    pub max_abs_k_error: Option<f64>,
    /// Upper bound of `|steady-state K - K_ref|`, N m s.
    pub max_steady_state_error: Option<f64>,
    /// Upper bound of the RMS of commanded minus true ZMP, m.
    pub max_rms_zmp_error: Option<f64>,
    /// Lower bound of the true ZMP's distance to the sole edge, m.
    pub min_edge_distance: Option<f64>,
    /// Upper bound of `|fitted rate / k - 1|` after the last `K_ref` step.
    pub max_rate_error: Option<f64>,
    /// Lower bound of the number of taps survived.
    pub min_taps_survived: Option<usize>,
}

/// A whole scenario file.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name and description.
    pub scenario: Header,
    /// Checks at the end.
    #[serde(default)]
    pub expect: Expectations,
    /// The simulation.
    #[serde(default)]
    pub sim: SimConfig,
}

/// A scenario with where it came from.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The parsed scenario.
    pub scenario: Scenario,
    /// The file's text (attached to the MCAP log).
    pub text: String,
    /// The directory relative paths resolve against.
    pub base_dir: PathBuf,
    /// Where it came from: a path, or `builtin:<name>`.
    pub source: String,
}

/// Loads a scenario by path, or by built-in name if no such file exists.
pub fn load(arg: &str) -> Result<Loaded, Failure> {
    let path = Path::new(arg);
    if path.exists() {
        let text =
            std::fs::read_to_string(path).map_err(|e| Failure::Config(format!("{arg}: {e}")))?;
        let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        return parse(&text, arg, base_dir);
    }
    match BUILTIN.iter().find(|(name, _)| *name == arg) {
        Some((name, text)) => parse(text, &format!("builtin:{name}"), builtin_dir()),
        None => Err(Failure::Config(format!(
            "{arg}: no such file, and not a built-in scenario (see `zmp list`)"
        ))),
    }
}

/// Parses scenario text; `source` names it in errors.
pub fn parse(text: &str, source: &str, base_dir: PathBuf) -> Result<Loaded, Failure> {
    let scenario: Scenario = toml::from_str(text).map_err(|e| {
        let at = e
            .span()
            .map(|s| {
                let (line, col) = line_col(text, s.start);
                format!(":{line}:{col}")
            })
            .unwrap_or_default();
        Failure::Config(format!("{source}{at}: {}", e.message().trim_end()))
    })?;
    Ok(Loaded {
        scenario,
        text: text.to_owned(),
        base_dir,
        source: source.to_owned(),
    })
}

/// 1-based line and column of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before.len(), |i| before.len() - i - 1)
        + 1;
    (line, col)
}

/// The line of the first assignment to the last segment of a dotted key such as
/// `sim.controller.gain`, for range errors found after parsing (best effort).
pub fn line_of_key(text: &str, dotted: &str) -> Option<usize> {
    let key = dotted.rsplit('.').next()?;
    text.lines()
        .position(|l| {
            let l = l.trim_start();
            l.strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        })
        .map(|i| i + 1)
}

impl Loaded {
    /// Builds the simulation, turning a configuration error into one that names the key and,
    /// where it can be found, its line.
    pub fn simulation(&self) -> Result<zmp_sim::Simulation, Failure> {
        zmp_sim::Simulation::with_base_dir(self.scenario.sim.clone(), &self.base_dir).map_err(|e| {
            let line = match &e {
                zmp_sim::SimError::Config { field, .. } => line_of_key(&self.text, field),
                _ => None,
            };
            let at = line.map(|l| format!(":{l}")).unwrap_or_default();
            Failure::Config(format!("{}{at}: {e}", self.source))
        })
    }
}
