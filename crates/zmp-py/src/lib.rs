//! # zmp-py: the Python module `zmp`
//!
//! The native half (`zmp._zmp`) of the Python package `zmp`, built by maturin
//! (`pip install ./crates/zmp-py`). It exposes zmp-core, the physics and the momentum
//! controller of *"A new control method for walking robots based on angular momentum"*:
//!
//! - `leg::Leg`: the planar chain (1 to 6 links above the foot), with kinematics, centre of
//!   mass, `K_Psi` (eq. 8), ground reaction and ZMP from motion (eqs. 3–4), the CoP from four
//!   corner forces, and the ankle torque for a wanted ZMP (eqs. 5–7). Each method takes one
//!   state (`(n,)` arrays) or a whole trajectory (`(T, n)` arrays) and loops in Rust, with the
//!   interpreter released for large batches.
//! - `controller::MomentumController`: eq. 14 with gain `k`, per tick or over arrays;
//!   `step_result`: its per-tick `zmp.StepResult`, built from zmp-core's one declaration of
//!   the tick's outputs (`zmp_core::for_tick_outputs!`).
//! - `rig::FixedFootRig`: the analytic chain on a fixed foot, for closed-loop examples.
//! - `sim::run_scenario`: a scenario in the rapier simulation, exactly as `zmp run`.
//! - `signals::signals`: the signal table, the names of `run_scenario`'s samples.
//! - `model::load_model`, `model::sim_defaults`: the simulator's model and default
//!   configuration as dicts (for building the same robot in another engine).
//! - `sweep`: the points and rows of `zmp.sweep`, the same as `zmp sweep`'s.
//! - `convert`: every Python object zmp reads, through one conversion with a depth limit, a
//!   cycle check and a node cap (a `ConfigError` naming the path); `pickle`: the versioned,
//!   checked state of a pickled controller.
//! - `errors`: the exception hierarchy under `zmp.ZmpError`, and `guard`, which turns a Rust
//!   panic into `zmp.InternalError` at every entry point.
//! - `arrays`: numpy arguments of any layout read row by row; `shared`: the state of a frozen
//!   Python object that several threads may use, one call at a time.
//!
//! Conventions are zmp-core's (REP-103, angles and momenta about +y, SI units).

mod arrays;
mod controller;
mod convert;
mod errors;
mod leg;
mod model;
mod pickle;
mod rig;
mod shared;
mod signals;
mod sim;
mod step_result;
mod sweep;

use pyo3::prelude::*;
use pyo3::types::PyList;

/// Panics on purpose (with the interpreter released if `detached`): lets the tests check
/// that a Rust panic surfaces as `zmp.InternalError` (see [`errors::guard`]), neither
/// aborting the interpreter nor raising pyo3's `PanicException`.
#[pyfunction]
#[pyo3(signature = (detached = false))]
fn _panic_for_tests(py: Python<'_>, detached: bool) -> PyResult<()> {
    #[allow(clippy::panic)]
    let boom = || -> PyResult<()> { panic!("deliberate panic for the test suite") };
    errors::guard(|| if detached { py.detach(boom) } else { boom() })
}

/// The status bits of a controller tick, `(name, bit)` in bit order: zmp-core's
/// `Status::NAMED`, which `zmp.Status` (`python/zmp/_status.py`) spells out for type checkers
/// (`tests/test_typing.py` holds the two equal).
fn status_flags(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let list = PyList::empty(py);
    for (flag, name) in zmp_core::Status::NAMED {
        list.append((name, flag.bits()))?;
    }
    Ok(list)
}

/// The native module `zmp._zmp`; users import `zmp`.
#[pymodule]
fn _zmp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_class::<leg::Leg>()?;
    m.add_class::<controller::MomentumController>()?;
    m.add_class::<controller::StepResult>()?;
    m.add_class::<rig::FixedFootRig>()?;
    m.add("STATUS_FLAGS", status_flags(py)?)?;
    m.add("DETACH_THRESHOLD", arrays::DETACH_THRESHOLD)?;
    m.add_function(wrap_pyfunction!(sim::run_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(sim::builtin_scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(signals::signals, m)?)?;
    m.add_function(wrap_pyfunction!(model::load_model, m)?)?;
    m.add_function(wrap_pyfunction!(model::sim_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_points, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_run, m)?)?;
    m.add_class::<sweep::SweepPoints>()?;
    m.add("SWEEP_LIMITS", sweep::limits(py)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_tests, m)?)?;
    Ok(())
}
