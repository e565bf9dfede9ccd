//! Sweeps from Python: `zmp.sweep` (in `zmp/_sweep.py`) plans the points here
//! ([`sweep_points`], zmp-scenario's grid, limits and validation, nothing run) and runs each
//! with [`sweep_run`], serially or on any `concurrent.futures.Executor`. The plan is lazy
//! ([`SweepPoints`]: each point made when it is taken, as `zmp sweep` does), so a sweep's
//! memory does not depend on its size; a point is a plain dict (it pickles, so it crosses to
//! another process or a Dask worker) and a row is the same row `zmp sweep` writes as CSV
//! (zmp-scenario's row code).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyRange, PyString};
use pythonize::pythonize;
use zmp_scenario::sweep::{self, Grid, Plan, Point, Seeds};

use crate::errors::{self, Kind};
use crate::sim::{Collect, load};

/// The points of a sweep, made one at a time: `len()`, `points[i]` and iteration give each
/// point as a dict, in grid order.
#[pyclass(module = "zmp", frozen)]
pub struct SweepPoints {
    plan: Plan,
}

impl SweepPoints {
    fn dict<'py>(&self, py: Python<'py>, i: u64) -> PyResult<Option<Bound<'py, PyAny>>> {
        match self.plan.point(i) {
            None => Ok(None),
            Some(p) => {
                let p = p.map_err(errors::scenario)?;
                pythonize(py, &p)
                    .map(Some)
                    .map_err(|e| errors::err(Kind::Input, e.to_string()))
            }
        }
    }
}

#[pymethods]
impl SweepPoints {
    fn __len__(&self) -> usize {
        usize::try_from(self.plan.len()).unwrap_or(usize::MAX)
    }

    fn __getitem__<'py>(
        &self,
        py: Python<'py>,
        index: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        errors::guard(|| {
            let n = self.plan.len();
            let i: i128 = errors::integer(
                index,
                "a point's index",
                Kind::Input,
                i128::from(i64::MIN)..=i128::from(i64::MAX),
            )?;
            let at = if i < 0 { i + i128::from(n) } else { i };
            let out = u64::try_from(at)
                .ok()
                .map(|at| self.dict(py, at))
                .transpose()?
                .flatten();
            out.ok_or_else(|| pyo3::exceptions::PyIndexError::new_err(format!("point {i} of {n}")))
        })
    }

    fn __iter__(slf: Bound<'_, Self>) -> SweepIter {
        SweepIter {
            points: slf.unbind(),
            next: std::sync::atomic::AtomicU64::new(0),
        }
    }
}

/// An iterator over [`SweepPoints`].
#[pyclass(module = "zmp", frozen)]
pub struct SweepIter {
    points: Py<SweepPoints>,
    next: std::sync::atomic::AtomicU64,
}

#[pymethods]
impl SweepIter {
    fn __iter__(slf: Bound<'_, Self>) -> Bound<'_, Self> {
        slf
    }

    fn __next__<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        errors::guard(|| {
            let i = self.next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            self.points.get().dict(py, i)
        })
    }
}

/// `seeds=` as [`Seeds`]: a `range` of step 1 is one run, held as its ends; any other
/// iterable is read seed by seed, refused as soon as it passes the sweep's limit.
fn seeds_of(seeds: &Bound<'_, PyAny>) -> PyResult<Seeds> {
    let mut out = Seeds::default();
    let origin = "seeds";
    if let Ok(r) = seeds.cast::<PyRange>() {
        let step: i128 = r.getattr("step")?.extract()?;
        if step == 1 {
            let start: i128 = r.getattr("start")?.extract()?;
            let stop: i128 = r.getattr("stop")?.extract()?;
            if stop <= start {
                return Err(errors::err(Kind::Config, "`seeds`: no seed"));
            }
            let seed = |v: i128| {
                u64::try_from(v).map_err(|_| {
                    errors::err(
                        Kind::Config,
                        format!(
                            "`seeds`: {v} is not a seed (an integer from 0 to {})",
                            u64::MAX
                        ),
                    )
                })
            };
            out.push_range(seed(start)?, seed(stop - 1)?, origin)
                .map_err(errors::scenario)?;
            return Ok(out);
        }
    }
    for s in seeds.try_iter()? {
        let s = errors::integer(&s?, "a seed", Kind::Config, 0..=u64::MAX)?;
        out.push(s, origin).map_err(errors::scenario)?;
    }
    Ok(out)
}

/// The points of a sweep, validated before any runs (see zmp-scenario's `sweep::Plan`), made
/// one at a time in grid order (the first key of `grid` the outermost loop, the seeds
/// innermost).
///
/// `scenario`: as `run_scenario` takes it. `grid`: `{dotted key: [values]}`, e.g.
/// `{"sim.controller.gain": [5, 10], "sim.disturbances.0.force": [[1, 0, 0], [2, 0, 0]]}`
/// (values as in the TOML file). `seeds`: the seeds of each combination (default: the
/// scenario's seed), any iterable of ints (a `range` is held as its ends). `max_steps`: the
/// most physics steps each run may take. A bad value is a `zmp.ConfigError` naming the key
/// and the value; a sweep past the limits (`zmp.SWEEP_LIMITS`) is a `zmp.ConfigError` too.
#[pyfunction]
#[pyo3(signature = (scenario, grid, *, seeds = None, max_steps = None))]
pub fn sweep_points<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    grid: &Bound<'py, PyDict>,
    seeds: Option<&Bound<'py, PyAny>>,
    max_steps: Option<&Bound<'py, PyAny>>,
) -> PyResult<SweepPoints> {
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
        g.seeds = seeds.map(seeds_of).transpose()?;
        let loaded = load(scenario)?;
        let plan = py
            .detach(|| sweep::plan(&loaded, &g, max_steps))
            .map_err(errors::scenario)?;
        Ok(SweepPoints { plan })
    })
}

/// The limits of a sweep, the same as `zmp sweep`'s (zmp-scenario's `sweep::grid`):
/// `{"seeds": ..., "keys": ..., "points": ...}`.
pub fn limits(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("seeds", sweep::MAX_SEEDS)?;
    d.set_item("keys", sweep::MAX_KEYS)?;
    d.set_item("points", sweep::MAX_POINTS)?;
    Ok(d)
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
