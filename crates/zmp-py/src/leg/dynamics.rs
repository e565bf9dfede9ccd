//! `zmp.Leg`'s fixed-foot dynamics: inverse and forward dynamics.

use pyo3::prelude::*;
use zmp_core::{
    any_n,
    dynamics::{forward_dynamics, inverse_dynamics},
};

use super::{Leg, joints};
use crate::arrays::{broadcast, compute, output};
use crate::errors;

#[pymethods]
impl Leg {
    /// Inverse dynamics on a fixed foot: joint torques (N m, about +y; joint 0 = ankle) that
    /// produce qdd (rad/s²) at q (rad), qd (rad/s). (n,) or (T, n) each; returns the same.
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let (q, qd, qdd) = (
                self.q(q)?,
                self.opt(Some(qd), "qd")?,
                self.opt(Some(qdd), "qdd")?,
            );
            let t = broadcast(&[q.view(), qd.view(), qdd.view()])?;
            let n = self.chain.n();
            let data = any_n!(&self.chain, c => compute(py, t, n, |i, o| {
                o.copy_from_slice(&inverse_dynamics(c, &joints(q.view(), qd.view(), qdd.view(), i)));
            }))?;
            output(py, t, &[n], data)
        })
    }

    /// Forward dynamics on a fixed foot: joint accelerations (rad/s²) under joint torques
    /// tau (N m) at q (rad), qd (rad/s). (n,) or (T, n) each; returns the same.
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let (q, qd, tau) = (
                self.q(q)?,
                self.opt(Some(qd), "qd")?,
                self.opt(Some(tau), "tau")?,
            );
            let t = broadcast(&[q.view(), qd.view(), tau.view()])?;
            let n = self.chain.n();
            let data = any_n!(&self.chain, c => compute(py, t, n, |i, o| {
                let r = forward_dynamics(c, &q.arr(i), &qd.arr(i), &tau.arr(i));
                o.copy_from_slice(&r.unwrap_or_else(|| core::array::from_fn(|_| f64::NAN)));
            }))?;
            output(py, t, &[n], data)
        })
    }
}
