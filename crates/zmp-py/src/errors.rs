//! The exception hierarchy: `zmp.ZmpError` and its subclasses `ConfigError`, `ModelError`,
//! `InputError`, each also a `ValueError`.

use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

/// Which exception to raise.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// A controller configuration is refused (`zmp.ConfigError`).
    Config,
    /// A model is not physical, or cannot be built or loaded (`zmp.ModelError`).
    Model,
    /// An argument has the wrong shape, type or a value not allowed (`zmp.InputError`).
    Input,
}

struct Types {
    base: Py<PyType>,
    config: Py<PyType>,
    model: Py<PyType>,
    input: Py<PyType>,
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
        let sub = |name: &str, doc: &str| -> PyResult<Py<PyType>> {
            let bases = PyTuple::new(py, [base.bind(py).clone(), value_error.clone()])?;
            make(py, name, bases, doc)
        };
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
            };
            PyErr::from_type(ty.bind(py).clone(), message)
        }
        Err(e) => e,
    })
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
