//! Sweeps from Python: `zmp.sweep` (in `zmp/_sweep.py`) plans the points here
//! ([`sweep_points`], zmp-scenario's grid and validation, nothing run) and runs each with
//! [`sweep_run`], serially or on any `concurrent.futures.Executor`; a point is a plain dict
//! (it pickles, so it crosses to another process or a Dask worker) and a row is the same
//! row `zmp sweep` writes as CSV (zmp-scenario's row code).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use pythonize::pythonize;
use zmp_scenario::sweep::{self, Grid, Point};

use crate::errors::{self, Kind};
use crate::sim::{Collect, load};

/// The points of a sweep, validated before any runs, as dicts in grid order (the first key
/// of `grid` the outermost loop, the seeds innermost).
///
/// `scenario`: as `run_scenario` takes it. `grid`: `{dotted key: [values]}`, e.g.
/// `{"sim.controller.gain": [5, 10], "sim.disturbances.0.force": [[1, 0, 0], [2, 0, 0]]}`
/// (values as in the TOML file). `seeds`: the seeds of each combination (default: the
/// scenario's seed). `max_steps`: the most physics steps each run may take. A bad value is a
/// `zmp.ConfigError` naming the key and the value.
#[pyfunction]
#[pyo3(signature = (scenario, grid, *, seeds = None, max_steps = None))]
pub fn sweep_points<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    grid: &Bound<'py, PyDict>,
    seeds: Option<&Bound<'py, PyAny>>,
    max_steps: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    errors::guard(|| {
        let max_steps = max_steps.map_or(Ok(zmp_sim::DEFAULT_MAX_STEPS), |m| {
            errors::integer(m, "`max_steps`", Kind::Config, 1..=u64::MAX)
        })?;
        let mut g = Grid::default();
        for (key, values) in grid.iter() {
            let key: String = key
                .extract()
                .map_err(|_| errors::err(Kind::Config, format!("grid key {key}: not a str")))?;
            if values.is_instance_of::<PyString>() {
                return Err(errors::err(
                    Kind::Config,
                    format!("grid[{key:?}]: a list of values, not a str"),
                ));
            }
            let values: Vec<toml::Value> =
                errors::from_python(&values, Kind::Config, &format!("grid[{key:?}]"))?;
            g.add(&key, values).map_err(errors::scenario)?;
        }
        if let Some(seeds) = seeds {
            let mut list = Vec::new();
            for s in seeds.try_iter()? {
                list.push(errors::integer(&s?, "a seed", Kind::Config, 0..=u64::MAX)?);
            }
            g.seeds = Some(list);
        }
        let loaded = load(scenario)?;
        let points = py
            .detach(|| sweep::plan(&loaded, &g, max_steps))
            .map_err(errors::scenario)?;
        let out = PyList::empty(py);
        for p in &points {
            out.append(pythonize(py, p).map_err(|e| errors::err(Kind::Input, e.to_string()))?)?;
        }
        Ok(out)
    })
}

/// Runs one point of `sweep_points` (the interpreter released) and returns its row: a dict
/// with `index`, `seed`, the swept keys, the summary's figures (SI units; `None` where a
/// figure has no data) and `expectations_ok`, in that order. Ctrl-C stops the run and raises
/// `KeyboardInterrupt`.
#[pyfunction]
pub fn sweep_run<'py>(py: Python<'py>, point: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    errors::guard(|| {
        let point: Point = errors::from_python(point, Kind::Input, "point")?;
        let mut collect = Collect::signals_only();
        let outcome = py
            .detach(|| point.run(&mut collect))
            .map_err(errors::scenario)?;
        if let Some(e) = collect.error {
            return Err(e);
        }
        let row = point.row(&outcome);
        let out = PyDict::new(py);
        for (k, v) in &row.cells {
            out.set_item(
                k,
                pythonize(py, v).map_err(|e| errors::err(Kind::Input, e.to_string()))?,
            )?;
        }
        Ok(out)
    })
}
