//! The simulator from Python: `zmp.run_scenario` runs a scenario exactly as `zmp run` does
//! (zmp-scenario's runner, zmp-sim's rapier world, zmp-core's controller), with the
//! interpreter released, and returns every signal as numpy arrays.

use std::path::PathBuf;

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use pythonize::pythonize;
use zmp_scenario::{Loaded, Options, Scenario, assets, runner::Unobserved};

use crate::errors::{self, Kind};

/// A scenario from a dict (the TOML structure, converted directly: an error names the key
/// path), a TOML text, a path or a built-in name.
fn load(source: &Bound<'_, PyAny>) -> PyResult<Loaded> {
    let cwd = std::env::current_dir().ok();
    if source.is_instance_of::<PyDict>() {
        let scenario: Scenario = errors::from_python(source, Kind::Config, "")?;
        return Ok(Loaded::from_scenario(scenario, "<dict>", cwd));
    }
    let text: String = match source.extract::<PathBuf>() {
        Ok(p) if !source.is_instance_of::<PyString>() => p.to_string_lossy().into_owned(),
        _ => source.extract()?,
    };
    let loaded = if text.contains('\n') || text.contains('=') {
        zmp_scenario::parse(&text, "<string>", cwd)
    } else {
        zmp_scenario::load(&text)
    };
    loaded.map_err(errors::scenario)
}

fn to_py<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    pythonize(py, v).map_err(|e| errors::err(Kind::Input, e.to_string()))
}

/// Runs a scenario to its end (or its fall) like `zmp run`, paper Sections 3–4 in the rapier
/// simulation.
///
/// `scenario`: a dict with the TOML structure (`{"scenario": {...}, "expect": {...},
/// "sim": {...}}`), a TOML text, a path to a `.toml` file, or a built-in name such as
/// `"momentum-zero"` (see `builtin_scenarios()`). Models are `builtin:<name>` or paths
/// relative to the file's directory (dicts and strings: the working directory).
/// `seed` overrides the scenario's seed; `mcap` writes the same log `zmp run -o` writes.
///
/// Returns a dict: `samples` (column path → `(T,)` float array: the MCAP message path without
/// its leading slash, e.g. `momentum.true`, `joints.knee.angle`, `corner_forces.raw[0]`; SI
/// units: s, rad, rad/s, N, m, N m s, N m; `sim.status` holds the controller's bits),
/// `joint_names` (the URDF joints in chain order), `events` (list of dicts), `summary`
/// (the figures `zmp run` prints), `expectations` (verdicts), `fall_time` (s or None) and
/// `metadata`. Everything in it pickles. Raises `zmp.ConfigError` for a bad scenario,
/// `zmp.ModelError` for a bad model.
#[pyfunction]
#[pyo3(signature = (scenario, seed = None, mcap = None))]
pub fn run_scenario<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    seed: Option<u64>,
    mcap: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let loaded = load(scenario)?;
    let options = Options {
        seed,
        mcap: mcap.as_deref(),
    };
    let outcome = py
        .detach(|| zmp_scenario::run(&loaded, &options, &mut Unobserved))
        .map_err(errors::scenario)?;
    // One array per column of zmp-sim's signal table, keyed by its column path (the MCAP
    // message path without the leading slash: `momentum.true`, `joints.knee.angle`).
    let samples = PyDict::new(py);
    for column in zmp_sim::signals::columns(&outcome.joint_names) {
        let values: Vec<f64> = outcome
            .output
            .samples
            .iter()
            .map(|s| column.read(s))
            .collect();
        samples.set_item(column.path, values.into_pyarray(py))?;
    }
    let out = PyDict::new(py);
    out.set_item("samples", samples)?;
    out.set_item("joint_names", outcome.joint_names.clone())?;
    out.set_item("events", to_py(py, &outcome.output.events)?)?;
    out.set_item("summary", to_py(py, &outcome.summary)?)?;
    out.set_item("expectations", to_py(py, &outcome.verdicts)?)?;
    out.set_item("fall_time", outcome.output.fall_time)?;
    out.set_item("metadata", to_py(py, &outcome.metadata)?)?;
    Ok(out)
}

/// The built-in scenarios as `(name, description)` pairs, as `zmp list` prints them.
#[pyfunction]
pub fn builtin_scenarios(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let list = PyList::empty(py);
    for asset in assets::SCENARIOS {
        let description = zmp_scenario::parse(asset.text, asset.name, None)
            .map(|l| l.scenario.scenario.description)
            .unwrap_or_default();
        list.append((asset.name, description))?;
    }
    Ok(list)
}
