//! The simulator from Python: `zmp.run_scenario` runs a scenario exactly as `zmp run` does
//! (zmp-cli's runner, zmp-sim's rapier world, zmp-core's controller), with the interpreter
//! released, and returns every signal as numpy arrays.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use zmp_cli::exit::Failure;
use zmp_cli::scenario::{self, Loaded};

use crate::errors::{self, Kind};

fn failure(e: Failure) -> PyErr {
    match e {
        Failure::Config(m) => errors::err(Kind::Config, m),
        other => errors::err(Kind::Input, other.to_string()),
    }
}

/// A scenario from a dict (the TOML structure), a TOML text, a path or a built-in name.
fn load(py: Python<'_>, source: &Bound<'_, PyAny>) -> PyResult<Loaded> {
    let cwd = std::env::current_dir().unwrap_or_default();
    if source.is_instance_of::<PyDict>() {
        let json: String = py
            .import("json")?
            .call_method1("dumps", (source,))?
            .extract()?;
        let parsed: scenario::Scenario = serde_json::from_str(&json)
            .map_err(|e| errors::err(Kind::Config, format!("scenario dict: {e}")))?;
        let text = toml::to_string(&parsed)
            .map_err(|e| errors::err(Kind::Config, format!("scenario dict: {e}")))?;
        return scenario::parse(&text, "<dict>", cwd).map_err(failure);
    }
    let text: String = match source.extract::<PathBuf>() {
        Ok(p) => p.to_string_lossy().into_owned(),
        Err(_) => source.extract()?,
    };
    if text.contains('\n') || text.contains('=') {
        scenario::parse(&text, "<string>", cwd).map_err(failure)
    } else {
        scenario::load(&text).map_err(failure)
    }
}

fn json_to_py<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| errors::err(Kind::Input, e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Runs a scenario to its end (or its fall) like `zmp run`, paper Sections 3–4 in the rapier
/// simulation.
///
/// `scenario`: a dict with the TOML structure (`{"scenario": {...}, "expect": {...},
/// "sim": {...}}`), a TOML text, a path to a `.toml` file, or a built-in name such as
/// `"momentum-zero"` (see `builtin_scenarios()`). Relative model paths resolve against the
/// file's directory (built-ins: `scenarios/`; dicts and strings: the working directory).
/// `seed` overrides the scenario's seed; `mcap` writes the same log `zmp run -o` writes.
///
/// Returns a dict: `samples` (column name → `(T,)` float array, SI units: s, rad, rad/s, N,
/// m, N m s, N m; `status` holds the controller's bits), `events` (list of dicts), `summary`
/// (the figures `zmp run` prints), `expectations` (verdicts), `fall_time` (s or None) and
/// `metadata`. Everything in it pickles. Raises `zmp.ConfigError` for a bad scenario.
#[pyfunction]
#[pyo3(signature = (scenario, seed = None, mcap = None))]
pub fn run_scenario<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    seed: Option<u64>,
    mcap: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let loaded = load(py, scenario)?;
    let stop = AtomicBool::new(false);
    let outcome = py
        .detach(|| zmp_cli::run::run(&loaded, seed, mcap.as_deref(), false, &stop))
        .map_err(failure)?;
    let samples = PyDict::new(py);
    let rows: Vec<Vec<f64>> = outcome.output.samples.iter().map(|s| s.values()).collect();
    for (i, name) in zmp_sim::Sample::COLUMNS.iter().enumerate() {
        let column: Vec<f64> = rows
            .iter()
            .map(|r| r.get(i).copied().unwrap_or(f64::NAN))
            .collect();
        samples.set_item(*name, column.into_pyarray(py))?;
    }
    let out = PyDict::new(py);
    out.set_item("samples", samples)?;
    out.set_item("events", json_to_py(py, &outcome.output.events)?)?;
    out.set_item("summary", json_to_py(py, &outcome.summary)?)?;
    out.set_item("expectations", json_to_py(py, &outcome.verdicts)?)?;
    out.set_item("fall_time", outcome.output.fall_time)?;
    out.set_item("metadata", json_to_py(py, &outcome.metadata)?)?;
    Ok(out)
}

/// The built-in scenarios as `(name, description)` pairs, as `zmp list` prints them.
#[pyfunction]
pub fn builtin_scenarios(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let list = PyList::empty(py);
    for (name, text) in scenario::BUILTIN {
        let description = scenario::parse(text, name, scenario::builtin_dir())
            .map(|l| l.scenario.scenario.description)
            .unwrap_or_default();
        list.append((name, description))?;
    }
    Ok(list)
}
