//! The exception hierarchy: `zmp.ZmpError` and its subclasses `ConfigError`, `ModelError`,
//! `InputError` (each also a `ValueError`), `SimulationError`, `InternalError` (each also a
//! `RuntimeError`) and `FileError` (also an `OSError`); [`guard`], which turns a Rust panic
//! into `zmp.InternalError`, and [`integer`], which reads an integer argument without
//! Python's `OverflowError`.

use std::any::Any;
use std::fmt::Display;
use std::ops::RangeInclusive;
use std::panic::{AssertUnwindSafe, catch_unwind};

use pyo3::exceptions::{PyException, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyDict, PyInt, PyTuple, PyType};

/// Which exception to raise.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// A controller configuration is refused (`zmp.ConfigError`).
    Config,
    /// A model is not physical, or cannot be built or loaded (`zmp.ModelError`).
    Model,
    /// An argument has the wrong shape, type or a value not allowed (`zmp.InputError`).
    Input,
    /// A simulation could not be built or run (`zmp.SimulationError`).
    Simulation,
    /// A file could not be read or written (`zmp.FileError`, also an `OSError`).
    File,
    /// A bug in zmp: a Rust panic caught at the boundary (`zmp.InternalError`).
    Internal,
}

struct Types {
    base: Py<PyType>,
    config: Py<PyType>,
    model: Py<PyType>,
    input: Py<PyType>,
    simulation: Py<PyType>,
    file: Py<PyType>,
    internal: Py<PyType>,
}

static TYPES: PyOnceLock<Types> = PyOnceLock::new();

fn make<'py>(
    py: Python<'py>,
    name: &str,
    bases: Bound<'py, PyTuple>,
    doc: &str,
) -> PyResult<Py<PyType>> {
    let dict = PyDict::new(py);
    dict.set_item("__module__", "zmp")?;
    dict.set_item("__doc__", doc)?;
    let builtins = py.import("builtins")?;
    let ty = builtins.getattr("type")?.call1((name, bases, dict))?;
    Ok(ty.cast_into::<PyType>()?.unbind())
}

fn types(py: Python<'_>) -> PyResult<&Types> {
    TYPES.get_or_try_init(py, || {
        let exception = py.get_type::<PyException>();
        let value_error = py.get_type::<PyValueError>();
        let base = make(
            py,
            "ZmpError",
            PyTuple::new(py, [exception])?,
            "Base class of every error raised by zmp.",
        )?;
        let sub_of = |also: &Bound<'_, PyType>, name: &str, doc: &str| -> PyResult<Py<PyType>> {
            let bases = PyTuple::new(py, [base.bind(py).clone(), also.clone()])?;
            make(py, name, bases, doc)
        };
        let sub = |name: &str, doc: &str| sub_of(&value_error, name, doc);
        Ok(Types {
            config: sub(
                "ConfigError",
                "A controller configuration is refused (gain, phi1, margins, limits, dt, ...).",
            )?,
            model: sub(
                "ModelError",
                "A leg model is not physical, or cannot be built or loaded (e.g. a missing URDF).",
            )?,
            input: sub(
                "InputError",
                "An argument has the wrong shape or type, or a value that is not allowed (NaN).",
            )?,
            simulation: sub_of(
                &py.get_type::<PyRuntimeError>(),
                "SimulationError",
                "A simulation could not be built or run (the physics engine refused it).",
            )?,
            internal: sub_of(
                &py.get_type::<PyRuntimeError>(),
                "InternalError",
                "A bug in zmp: Rust code panicked (the message says where). Please report it.",
            )?,
            file: sub_of(
                &py.get_type::<PyOSError>(),
                "FileError",
                "A file (a scenario, a model, a log) could not be read or written.",
            )?,
            base,
        })
    })
}

/// Adds the exception types to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let t = types(m.py())?;
    let py = m.py();
    m.add("ZmpError", t.base.clone_ref(py))?;
    m.add("ConfigError", t.config.clone_ref(py))?;
    m.add("ModelError", t.model.clone_ref(py))?;
    m.add("InputError", t.input.clone_ref(py))?;
    m.add("SimulationError", t.simulation.clone_ref(py))?;
    m.add("FileError", t.file.clone_ref(py))?;
    m.add("InternalError", t.internal.clone_ref(py))?;
    Ok(())
}

/// A `PyErr` of the given kind with `message`.
pub fn err(kind: Kind, message: impl Into<String>) -> PyErr {
    let message: String = message.into();
    Python::attach(|py| match types(py) {
        Ok(t) => {
            let ty = match kind {
                Kind::Config => &t.config,
                Kind::Model => &t.model,
                Kind::Input => &t.input,
                Kind::Simulation => &t.simulation,
                Kind::File => &t.file,
                Kind::Internal => &t.internal,
            };
            PyErr::from_type(ty.bind(py).clone(), message)
        }
        Err(e) => e,
    })
}

/// Runs `f`, a Python-facing function's body: a Rust panic in it (with the interpreter held
/// or released) becomes `zmp.InternalError` with the panic's message, never pyo3's
/// `PanicException` (a `BaseException` no `except Exception` catches). What `f` mutated
/// before panicking is the caller's to keep consistent (work on copies, write back at the end).
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| Err(panicked(payload.as_ref())))
}

/// `zmp.InternalError` for a caught panic's payload (a `&str` or a `String` for `panic!`).
fn panicked(payload: &(dyn Any + Send)) -> PyErr {
    let text = payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(no message)");
    err(
        Kind::Internal,
        format!("internal error, a bug in zmp (please report it): Rust panicked: {text}"),
    )
}

/// Integer argument `name` in `range`, else a `kind` error naming it: a negative or too large
/// count, seed or index (where pyo3's own conversion raises `OverflowError`), a bool, a float
/// or anything else that is not an integer (Python's `__index__`).
pub fn integer<T>(
    obj: &Bound<'_, PyAny>,
    name: &str,
    kind: Kind,
    range: RangeInclusive<T>,
) -> PyResult<T>
where
    T: Copy + Display + Into<i128> + TryFrom<i128>,
{
    let (lo, hi) = (*range.start(), *range.end());
    let wanted = format!("{name} must be an integer from {lo} to {hi}");
    if obj.is_instance_of::<PyBool>() {
        return Err(err(kind, format!("{wanted}, not a bool ({obj})")));
    }
    let value = match obj.extract::<i128>() {
        Ok(v) => v,
        Err(_) if obj.is_instance_of::<PyInt>() => {
            return Err(err(kind, format!("{wanted}; got {obj}")));
        }
        Err(_) => {
            let ty = obj
                .get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default();
            return Err(err(kind, format!("{wanted}; got a {ty} ({obj})")));
        }
    };
    match T::try_from(value) {
        Ok(v) if (lo.into()..=hi.into()).contains(&value) => Ok(v),
        _ => Err(err(kind, format!("{wanted}; got {value}"))),
    }
}

/// `zmp.InputError(message)`.
pub fn input(message: impl Into<String>) -> PyErr {
    err(Kind::Input, message)
}

/// `zmp.ModelError(message)`.
pub fn model(message: impl Into<String>) -> PyErr {
    err(Kind::Model, message)
}

/// `zmp.ConfigError(message)` for a refused controller configuration; a refused model inside
/// it is a `zmp.ModelError`.
pub fn config(e: zmp_core::ConfigError) -> PyErr {
    match e {
        zmp_core::ConfigError::Model(m) => model_error(m),
        other => err(
            Kind::Config,
            format!("controller configuration refused: {other}"),
        ),
    }
}

/// `zmp.ModelError` for a model refused by zmp-core.
pub fn model_error(e: zmp_core::ModelError) -> PyErr {
    model(format!("the leg model is not physical: {e} ({e:?})"))
}

/// The exception class of each kind of zmp-scenario error, decided here only.
pub fn scenario(e: zmp_scenario::Error) -> PyErr {
    let kind = match e.kind() {
        zmp_scenario::Kind::Config => Kind::Config,
        zmp_scenario::Kind::Model => Kind::Model,
        zmp_scenario::Kind::Simulation => Kind::Simulation,
        zmp_scenario::Kind::Io => Kind::File,
    };
    err(kind, e.to_string())
}

pub use crate::convert::{from_python, from_python_finite};
