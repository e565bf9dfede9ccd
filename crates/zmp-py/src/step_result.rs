//! `zmp.StepResult`, one controller tick's outputs: built at compile time from zmp-core's one
//! declaration of them (`zmp_core::for_tick_outputs!`), so a new output of the tick is a new
//! attribute here with no edit (its stub and TypedDicts are generated, `tests/tick_io.rs`).

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};
use zmp_core::{Status, TICK_OUTPUTS, TickOutput};

use crate::errors::{self, Kind};

/// `bits` as a `zmp.Status` (the `enum.IntFlag` of `python/zmp/_status.py`, generated from
/// zmp-core's `Status::FLAGS`).
pub(crate) fn status_flags(py: Python<'_>, bits: u32) -> PyResult<Bound<'_, PyAny>> {
    static STATUS: PyOnceLock<Py<PyType>> = PyOnceLock::new();
    STATUS.import(py, "zmp._status", "Status")?.call1((bits,))
}

/// The names of the flags set in `bits`, in bit order.
fn flag_names(bits: u32) -> Vec<&'static str> {
    Status::from_bits(bits).names().collect()
}

/// The numeric outputs' names, zmp-core's order.
pub(crate) const FIELDS: [&str; TICK_OUTPUTS] = TickOutput::<f64>::NAMES;

/// The pyclass and its constructor from the list of outputs.
macro_rules! step_result {
    ($( $(#[doc = $doc:literal])+ $name:ident: $unit:literal, )*) => {
        /// What one controller tick computed (zmp-core's `TickOutput`, SI units). Every field
        /// is finite. `status`: the status bits as a `zmp.Status` (an `enum.IntFlag`, so an
        /// `int`: it compares, masks and pickles as the bits); `flags`: their names;
        /// `law_applied`.
        #[pyclass(frozen, module = "zmp", eq)]
        #[derive(Clone, Debug, PartialEq)]
        pub struct StepResult {
            $( $(#[doc = $doc])+ #[pyo3(get)] $name: f64, )*
            /// The status bits (read from Python as a `zmp.Status`).
            status: u32,
        }

        impl From<TickOutput<f64>> for StepResult {
            fn from(o: TickOutput<f64>) -> Self {
                Self { $($name: o.$name,)* status: o.status.bits() }
            }
        }

        impl StepResult {
            fn values(&self) -> [f64; TICK_OUTPUTS] {
                [$(self.$name),*]
            }
        }

        #[pymethods]
        impl StepResult {
            #[new]
            #[allow(clippy::too_many_arguments)]
            fn py_new($($name: f64,)* status: &Bound<'_, PyAny>) -> PyResult<Self> {
                errors::guard(|| {
                    let status: u32 =
                        errors::integer(status, "status", Kind::Input, 0..=u32::MAX)?;
                    Ok(Self { $($name,)* status: Status::from_bits(status).bits() })
                })
            }

            /// The status flags of the tick, a `zmp.Status` (an `int`: compare or mask it as
            /// the bits).
            #[getter]
            fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                status_flags(py, self.status)
            }

            /// The names of the status flags set (e.g. `("clamped", "saturated")`); empty
            /// when OK.
            #[getter]
            fn flags(&self) -> Vec<&'static str> {
                flag_names(self.status)
            }

            /// True if the law was applied (foot loaded, every input valid).
            #[getter]
            fn law_applied(&self) -> bool {
                Status::from_bits(self.status).law_applied()
            }

            /// Every field as a dict (plus `flags`).
            fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                errors::guard(|| {
                    let d = PyDict::new(py);
                    for (k, v) in FIELDS.iter().zip(self.values()) {
                        d.set_item(*k, v)?;
                    }
                    d.set_item("status", status_flags(py, self.status)?)?;
                    d.set_item("flags", self.flags())?;
                    Ok(d)
                })
            }

            fn __reduce__<'py>(
                slf: &Bound<'py, Self>,
            ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
                errors::guard(|| {
                    let py = slf.py();
                    let s = slf.get();
                    let mut args: Vec<Bound<'py, PyAny>> = s
                        .values()
                        .iter()
                        .map(|v| pyo3::types::PyFloat::new(py, *v).into_any())
                        .collect();
                    args.push(pyo3::types::PyInt::new(py, s.status).into_any());
                    Ok((py.get_type::<Self>().into_any(), PyTuple::new(py, args)?))
                })
            }

            fn __repr__(&self) -> String {
                format!(
                    "StepResult(ankle_torque={}, momentum={}, zmp_command={}, normal_force={}, flags={:?})",
                    self.ankle_torque,
                    self.momentum,
                    self.zmp_command,
                    self.normal_force,
                    self.flags()
                )
            }
        }
    };
}

zmp_core::for_tick_outputs!(step_result);
