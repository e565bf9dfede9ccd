//! The simulator from Python: `zmp.run_scenario` runs a scenario exactly as `zmp run` does
//! (zmp-scenario's runner, zmp-sim's rapier world, zmp-core's controller), with the
//! interpreter released, and returns the signals as numpy arrays.

use std::num::NonZeroU64;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use pythonize::pythonize;
use zmp_scenario::log::Encoding;
use zmp_scenario::output::{FileKind, Pending, Rules};
use zmp_scenario::runner::Every;
use zmp_scenario::{Flow, Loaded, Observer, Options, Scenario, Tick, assets};
use zmp_sim::signals::{Column, Kind as SignalKind};

use crate::errors::{self, Kind};

/// How often a running scenario looks for a pending signal (Ctrl-C), wall time.
const SIGNAL_CHECK: Duration = Duration::from_millis(10);

/// A scenario from a dict (the TOML structure, converted directly: an error names the key
/// path), a TOML text, a path or a built-in name.
pub(crate) fn load(source: &Bound<'_, PyAny>) -> PyResult<Loaded> {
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

/// An integer column (the status bits, `u32` in zmp-sim's samples) as a uint32 array: every
/// value [`Column::read`] gives for it is a `u32` widened exactly to `f64`.
fn integers<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, numpy::PyArray1<u32>> {
    let bits: Vec<u32> = values.iter().map(|v| *v as u32).collect();
    bits.into_pyarray(py)
}

fn to_py<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    pythonize(py, v).map_err(|e| errors::err(Kind::Input, e.to_string()))
}

/// The observer of a run from Python: the selected columns of every `every`-th tick, and a
/// look for pending signals every [`SIGNAL_CHECK`] (with no column: the signals only).
pub(crate) struct Collect {
    columns: Vec<(Column, Vec<f64>)>,
    every: Every,
    checked: Instant,
    /// The signal handler's exception (e.g. `KeyboardInterrupt`) that stopped the run, or an
    /// allocation refused.
    pub(crate) error: Option<PyErr>,
}

impl Collect {
    /// An observer that keeps no sample and only looks for pending signals.
    pub(crate) fn signals_only() -> Self {
        Self {
            columns: Vec::new(),
            every: Every(NonZeroU64::MIN),
            checked: Instant::now(),
            error: None,
        }
    }
}

impl Observer for Collect {
    fn start(&mut self, total: u64) {
        let rows = total.div_ceil(self.every.0.get());
        for (_, values) in &mut self.columns {
            let reserved = usize::try_from(rows)
                .ok()
                .and_then(|n| values.try_reserve_exact(n).ok());
            if reserved.is_none() {
                self.error = Some(errors::err(
                    Kind::Simulation,
                    format!(
                        "cannot hold {rows} rows × {} columns of samples: select fewer \
                         `columns` or keep every n-th tick with `every`",
                        self.columns.len()
                    ),
                ));
                return;
            }
        }
    }

    fn tick(&mut self, tick: &Tick<'_>) -> Flow {
        if self.error.is_some() {
            return Flow::Stop;
        }
        if self.every.keeps(tick.done) {
            for (column, values) in &mut self.columns {
                values.push(column.read(tick.sample));
            }
        }
        if self.checked.elapsed() >= SIGNAL_CHECK {
            self.checked = Instant::now();
            if let Err(e) = Python::attach(|py| py.check_signals()) {
                self.error = Some(e);
                return Flow::Stop;
            }
        }
        Flow::Continue
    }
}

/// Runs a scenario to its end (or its fall) like `zmp run`, paper Sections 3–4 in the rapier
/// simulation.
///
/// `scenario`: a dict with the TOML structure (`{"scenario": {...}, "expect": {...},
/// "sim": {...}}`), a TOML text, a path to a `.toml` file, or a built-in name such as
/// `"momentum-zero"` (see `builtin_scenarios()`). Models are `builtin:<name>` or paths
/// relative to the file's directory (dicts and strings: the working directory).
/// `seed` overrides the scenario's seed; `mcap` writes the same log `zmp run -o` writes (all
/// ticks, all signals, whatever `columns` and `every` say), by the same rules
/// (docs/outputs.md): written beside the path and renamed when finished, never over the
/// scenario or model file, and over an existing file only with `overwrite=True` and only if
/// it is a finished MCAP log (otherwise a `zmp.ConfigError` before anything runs); a second
/// writer of the same path at the same time gets a `zmp.FileError`; a run that fails leaves
/// an earlier log as it was, and one stopped by Ctrl-C leaves its log beside an earlier one
/// (at `<mcap>.<pid>.partial`) instead of replacing it.
///
/// `columns`: the column paths to return (default: every column of the model, see
/// `zmp.signals(joint_names)`); `every`: keep ticks 1, 1 + n, 1 + 2n, ... only (default 1,
/// every tick); `max_steps`: the most physics steps (ticks × substeps) the run may take
/// (default the CLI's, `zmp run --max-steps`; a longer run, or one of no tick, is a
/// `zmp.ConfigError` before anything runs).
///
/// **Memory**: the samples returned are 8 bytes per column per kept tick, reserved at the
/// start; nothing else grows with the duration. A 1-knee leg has 60-odd columns (about
/// 500 B per tick: 290 MB for 600 s at 1 ms); `columns=["momentum.true"], every=10` takes
/// 0.8 B per tick.
///
/// Returns a dict: `samples` (column path → `(T,)` float array: the MCAP message path without
/// its leading slash, e.g. `momentum.true`, `joints.knee.angle`, `corner_forces.raw[0]`; SI
/// units: s, rad, rad/s, N, m, N m s, N m; `sim.status` holds the controller's bits as a
/// uint32 array, `sim.fallen` is a bool array),
/// `encoding` (`"json"` or `"protobuf"`) replaces the scenario's `[output] encoding` of the
/// log (a bad name is a `zmp.ConfigError`).
/// `joint_names` (the URDF joints in chain order), `events` (list of dicts), `summary`
/// (the figures `zmp run` prints, over every tick), `expectations` (verdicts), `fall_time`
/// (s or None) and `metadata`. Everything in it pickles. Raises `zmp.ConfigError` for a bad
/// scenario or keyword, `zmp.ModelError` for a bad model, `zmp.InputError` for an unknown
/// column; Ctrl-C stops the run within about 10 ms (the log, if any, is finished) and raises
/// `KeyboardInterrupt`. A bug that panics inside zmp is a `zmp.InternalError`, never a
/// `PanicException`.
#[pyfunction]
#[pyo3(signature = (scenario, seed = None, mcap = None, *, columns = None, every = None, max_steps = None, encoding = None, overwrite = false))]
// One argument per Python parameter: the signature is Python's.
#[allow(clippy::too_many_arguments)]
pub fn run_scenario<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    seed: Option<&Bound<'py, PyAny>>,
    mcap: Option<PathBuf>,
    columns: Option<Vec<String>>,
    every: Option<&Bound<'py, PyAny>>,
    max_steps: Option<&Bound<'py, PyAny>>,
    encoding: Option<String>,
    overwrite: bool,
) -> PyResult<Bound<'py, PyDict>> {
    errors::guard(|| {
        let encoding = encoding
            .map(|e| {
                e.parse::<Encoding>()
                    .map_err(|why| errors::err(Kind::Config, format!("`encoding`: {why}")))
            })
            .transpose()?;
        let count = |v: &Bound<'py, PyAny>, name: &str, min: u64| {
            errors::integer(v, &format!("`{name}`"), Kind::Config, min..=u64::MAX)
        };
        let seed = seed.map(|s| count(s, "seed", 0)).transpose()?;
        let every = every.map_or(Ok(1), |e| count(e, "every", 1))?;
        let every = Every(NonZeroU64::new(every).unwrap_or(NonZeroU64::MIN));
        let max_steps =
            max_steps.map_or(Ok(zmp_sim::DEFAULT_MAX_STEPS), |m| count(m, "max_steps", 1))?;
        let loaded = load(scenario)?;
        let model = loaded.model().map_err(errors::scenario)?;
        // Every configuration problem is refused before the log is touched, as `zmp run`
        // refuses it (the runner builds the simulation again, in milliseconds).
        loaded
            .simulation(&model, max_steps)
            .map_err(errors::scenario)?;
        if mcap.is_some() {
            loaded
                .check_encoding(&model, encoding)
                .map_err(errors::scenario)?;
        }
        let joint_names = model.model.joint_names();
        let all = zmp_sim::signals::columns(&joint_names);
        let selected = match columns {
            None => all,
            Some(names) => {
                let mut out = Vec::with_capacity(names.len());
                for name in names {
                    let Some(c) = all.iter().find(|c| c.path == name) else {
                        let available: Vec<&str> = all.iter().map(|c| c.path.as_str()).collect();
                        return Err(errors::input(format!(
                            "no column `{name}`; the columns are: {}",
                            available.join(", ")
                        )));
                    };
                    out.push(c.clone());
                }
                out
            }
        };
        // The log goes through zmp-scenario's output rules, as `zmp run -o` does: checked
        // and locked before the run, written beside, renamed when finished.
        let inputs = loaded.input_files();
        let rules = Rules {
            inputs: &inputs,
            others: &[],
            replace: overwrite,
            flag: "overwrite=True",
        };
        let pending = mcap
            .as_deref()
            .map(|p| Pending::begin(p, FileKind::Mcap, &rules))
            .transpose()
            .map_err(errors::scenario)?;
        let options = Options {
            seed,
            mcap: pending.as_ref().map(Pending::temp),
            max_steps,
            encoding,
        };
        let mut collect = Collect {
            columns: selected.into_iter().map(|c| (c, Vec::new())).collect(),
            every,
            checked: Instant::now(),
            error: None,
        };
        let outcome = match py.detach(|| zmp_scenario::run(&loaded, &options, &mut collect)) {
            Ok(o) => o,
            // The log of a run stopped by invalid physics is finished up to that tick: kept.
            Err(e) if e.physics_invalid() => {
                if let Some(p) = pending {
                    p.finish(true).map_err(errors::scenario)?;
                }
                return Err(errors::scenario(e));
            }
            Err(e) => return Err(errors::scenario(e)),
        };
        // An interrupted run's log replaces no earlier log: it stays beside it.
        if let Some(p) = pending {
            p.finish(outcome.interrupted).map_err(errors::scenario)?;
        }
        if let Some(e) = collect.error {
            return Err(e);
        }
        // One array per column of zmp-sim's signal table, keyed by its column path (the MCAP
        // message path without the leading slash: `momentum.true`, `joints.knee.angle`).
        // Each column in its signal table kind's dtype: float64, the status bits as uint32,
        // `sim.fallen` as bool.
        let samples = PyDict::new(py);
        for (column, values) in collect.columns {
            match column.kind {
                SignalKind::Float => samples.set_item(column.path, values.into_pyarray(py))?,
                SignalKind::Integer => samples.set_item(column.path, integers(py, &values))?,
                SignalKind::Boolean => {
                    let flags: Vec<bool> = values.iter().map(|v| *v != 0.0).collect();
                    samples.set_item(column.path, flags.into_pyarray(py))?;
                }
            }
        }
        let out = PyDict::new(py);
        out.set_item("samples", samples)?;
        out.set_item("joint_names", outcome.joint_names.clone())?;
        out.set_item("events", to_py(py, &outcome.events)?)?;
        out.set_item("summary", to_py(py, &outcome.summary)?)?;
        out.set_item("expectations", to_py(py, &outcome.verdicts)?)?;
        out.set_item("fall_time", outcome.fall_time)?;
        out.set_item("metadata", to_py(py, &outcome.metadata)?)?;
        Ok(out)
    })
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
