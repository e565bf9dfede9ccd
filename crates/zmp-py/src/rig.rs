//! `zmp.FixedFootRig`: the analytic chain on a fixed, flat foot (zmp-core's `dynamics`).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use zmp_core::any::AnyRig;
use zmp_core::any_n;

use crate::arrays::{Width, output, rows};
use crate::errors::{self, Kind};
use crate::leg::Leg;

/// The most RK4 substeps one `advance` takes: about 0.1 s of a 6-link chain's dynamics, so
/// that a call stays short (it is not interruptible) and an accidental huge count is refused.
pub const MAX_SUBSTEPS: u32 = 100_000;

/// The leg standing on a fixed, flat foot under joint torques held between ticks
/// (zmp-core's `dynamics::FixedFootRig`: tau = M(q) qdd + b(q, qd), RK4 integration). Its
/// sensors are ideal; the foot cannot tip (check the corner forces). For running the
/// controller in closed loop (eq. 15) without a physics engine.
///
/// `FixedFootRig(leg, q, qd=None, tau=None)`: angles q (rad), rates qd (rad/s, default 0),
/// torques tau applied now (N m, default 0), each of shape (n,).
#[pyclass(module = "zmp")]
pub struct FixedFootRig {
    rig: AnyRig<f64>,
    leg: Py<Leg>,
}

fn vector(rig: &AnyRig<f64>, which: u8) -> Vec<f64> {
    match which {
        0 => rig.q(),
        1 => rig.qd(),
        _ => rig.tau(),
    }
    .to_vec()
}

impl FixedFootRig {
    fn n(&self) -> usize {
        self.leg.get().chain.n()
    }

    fn set(&mut self, v: &Bound<'_, PyAny>, which: u8, name: &'static str) -> PyResult<()> {
        let r = rows(v, Width::Vector(self.n()), name)?.require_finite()?;
        if r.batch.is_some() {
            return Err(errors::input(format!(
                "{name} must have shape ({},)",
                self.n()
            )));
        }
        let target = match which {
            0 => self.rig.q_mut(),
            1 => self.rig.qd_mut(),
            _ => self.rig.tau_mut(),
        };
        for (t, v) in target.iter_mut().zip(r.row(0)) {
            *t = *v;
        }
        Ok(())
    }
}

#[pymethods]
impl FixedFootRig {
    #[new]
    #[pyo3(signature = (leg, q, qd = None, tau = None))]
    fn py_new(
        leg: Py<Leg>,
        q: &Bound<'_, PyAny>,
        qd: Option<&Bound<'_, PyAny>>,
        tau: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        errors::guard(|| {
            let chain = leg.get().chain;
            let rig = AnyRig::at_rest(chain, &vec![0.0; chain.n()]);
            let mut this = Self { rig, leg };
            this.set(q, 0, "q")?;
            if let Some(qd) = qd.filter(|v| !v.is_none()) {
                this.set(qd, 1, "qd")?;
            }
            if let Some(tau) = tau.filter(|v| !v.is_none()) {
                this.set(tau, 2, "tau")?;
            }
            Ok(this)
        })
    }

    /// The leg.
    #[getter]
    fn leg(&self, py: Python<'_>) -> Py<Leg> {
        self.leg.clone_ref(py)
    }

    /// Joint angles, rad, (n,).
    #[getter]
    fn get_q(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        errors::guard(|| output(py, None, &[self.n()], vector(&self.rig, 0)))
    }

    #[setter]
    fn set_q(&mut self, v: &Bound<'_, PyAny>) -> PyResult<()> {
        errors::guard(|| self.set(v, 0, "q"))
    }

    /// Joint rates, rad/s, (n,).
    #[getter]
    fn get_qd(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        errors::guard(|| output(py, None, &[self.n()], vector(&self.rig, 1)))
    }

    #[setter]
    fn set_qd(&mut self, v: &Bound<'_, PyAny>) -> PyResult<()> {
        errors::guard(|| self.set(v, 1, "qd"))
    }

    /// Joint torques applied now, N m, (n,).
    #[getter]
    fn get_tau(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        errors::guard(|| output(py, None, &[self.n()], vector(&self.rig, 2)))
    }

    /// What ideal sensors read under the torques applied now: a dict with `q` (rad), `qd`
    /// (rad/s), `qdd` (rad/s²) of shape (n,), `tangential` F_T and `normal` F_N (N), `zmp`
    /// (m, eqs. 3–4; NaN if the foot would lift off) and `corner_forces` (N, (4,)).
    fn read<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        errors::guard(|| {
            let n = self.n();
            let reading = any_n!(&self.rig, r => r.read().map(|s| (
                s.joints.q.to_vec(), s.joints.qd.to_vec(), s.joints.qdd.to_vec(),
                s.reaction, s.zmp, s.corner_forces,
            )));
            let (q, qd, qdd, reaction, zmp, forces) = reading
                .ok_or_else(|| errors::model("the mass matrix is singular: degenerate model"))?;
            let d = PyDict::new(py);
            d.set_item("q", output(py, None, &[n], q)?)?;
            d.set_item("qd", output(py, None, &[n], qd)?)?;
            d.set_item("qdd", output(py, None, &[n], qdd)?)?;
            d.set_item("tangential", reaction.tangential)?;
            d.set_item("normal", reaction.normal)?;
            d.set_item("zmp", zmp.unwrap_or(f64::NAN))?;
            d.set_item("corner_forces", output(py, None, &[4], forces.to_vec())?)?;
            Ok(d)
        })
    }

    /// Applies joint torques tau (N m, (n,)) held for dt (s), integrated in `substeps` RK4
    /// steps (an integer from 1 to [`MAX_SUBSTEPS`], default 1; anything else is
    /// `zmp.InputError`). Raises `zmp.ModelError` (state unchanged) if the model is degenerate.
    #[pyo3(signature = (tau, dt, substeps = None))]
    fn advance(
        &mut self,
        tau: &Bound<'_, PyAny>,
        dt: f64,
        substeps: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        errors::guard(|| {
            let substeps = match substeps {
                Some(s) if !s.is_none() => {
                    errors::integer(s, "substeps", Kind::Input, 1..=MAX_SUBSTEPS)?
                }
                _ => 1,
            };
            let substeps = usize::try_from(substeps).unwrap_or(usize::MAX);
            let t = rows(tau, Width::Vector(self.n()), "tau")?.require_finite()?;
            if t.batch.is_some() {
                return Err(errors::input(format!(
                    "tau must have shape ({},)",
                    self.n()
                )));
            }
            if !(dt.is_finite() && dt > 0.0) {
                return Err(errors::input(format!(
                    "dt must be finite and > 0, not {dt}"
                )));
            }
            let ok = any_n!(&mut self.rig, r => r.advance(t.arr(0), dt, substeps));
            if ok {
                Ok(())
            } else {
                Err(errors::model(
                    "the mass matrix became singular: degenerate model",
                ))
            }
        })
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        errors::guard(|| {
            let py = slf.py();
            let this = slf.borrow();
            let args = PyTuple::new(
                py,
                [
                    this.leg.clone_ref(py).into_any().into_bound(py),
                    this.get_q(py)?.into_bound(py),
                    this.get_qd(py)?.into_bound(py),
                    this.get_tau(py)?.into_bound(py),
                ],
            )?;
            Ok((py.get_type::<Self>().into_any(), args))
        })
    }
}
