//! `zmp.signals`: zmp-sim's signal table from Python, the one declaration behind the keys of
//! `run_scenario(...)["samples"]`, the MCAP fields and the plots.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use zmp_sim::signals::{Kind, columns};

/// The logged signals of a model with these joint names (URDF names, chain order; e.g.
/// `run["joint_names"]`), one dict per column: `path` (the key in `samples`, the MCAP
/// message path without its leading slash: `momentum.true`, `joints.knee.angle`,
/// `corner_forces.raw[0]`), `topic` (the MCAP channel), `field` (the path inside its
/// message), `unit`, `description` and `kind` (`float`, `integer` or `boolean`).
#[pyfunction]
pub fn signals(py: Python<'_>, joint_names: Vec<String>) -> PyResult<Bound<'_, PyList>> {
    crate::errors::guard(|| {
        let list = PyList::empty(py);
        for c in columns(&joint_names) {
            let d = PyDict::new(py);
            d.set_item("path", &c.path)?;
            d.set_item("topic", c.topic)?;
            d.set_item("field", &c.field)?;
            d.set_item("unit", c.unit)?;
            d.set_item("description", &c.description)?;
            d.set_item(
                "kind",
                match c.kind {
                    Kind::Float => "float",
                    Kind::Integer => "integer",
                    Kind::Boolean => "boolean",
                },
            )?;
            list.append(d)?;
        }
        Ok(list)
    })
}
