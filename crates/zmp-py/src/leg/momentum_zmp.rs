//! `zmp.Leg.momentum_and_zmp`: `K_Psi` (eq. 8) and the ZMP from motion (eqs. 3–4) of each
//! sample from one forward kinematics, bit for bit what `angular_momentum` and `zmp` give
//! separately (the positions and velocities of zmp-core's kinematics do not depend on the
//! accelerations), at about half their combined cost. The samples are computed
//! [`LANES`] at a time side by side (`zmp_core::batch`, bit for bit the scalar path).

use pyo3::prelude::*;
use zmp_core::batch::momentum_and_zmp;
use zmp_core::{Sagittal, any_n};

use super::Leg;
use crate::arrays::{broadcast, compute_columns, output};
use crate::errors;

/// Samples computed side by side by `zmp_core::batch::momentum_and_zmp`.
const LANES: usize = 8;

#[pymethods]
impl Leg {
    /// `(K, p)`: the paper's K_Psi about Psi = (0, -phi1) (eq. 8, N m s; phi1 in m, default
    /// h) and the ZMP from body motion (eqs. 3–4, m along x on the ground, NaN where
    /// F_N <= 0), from one forward kinematics per sample: equal bit for bit to
    /// `(angular_momentum(q, qd, phi1), zmp(q, qd, qdd))`. q (rad), qd (rad/s), qdd (rad/s²,
    /// default 0): (n,) or (T, n). Returns two floats or two (T,) arrays.
    #[pyo3(signature = (q, qd, qdd = None, phi1 = None))]
    fn momentum_and_zmp<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: Option<&Bound<'py, PyAny>>,
        phi1: Option<f64>,
    ) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
        errors::guard(|| {
            let phi1 = phi1.unwrap_or(self.chain.foot().ankle_height);
            if !phi1.is_finite() {
                return Err(errors::input("phi1 must be finite"));
            }
            let (q, qd, qdd) = (
                self.q_in_place(q)?,
                self.opt_in_place(Some(qd), "qd")?,
                self.opt_in_place(qdd, "qdd")?,
            );
            let (q, qd, qdd) = (q.view(), qd.view(), qdd.view());
            let t = broadcast(&[q, qd, qdd])?;
            let psi = Sagittal::new(0.0, -phi1);
            let [k, p] = any_n!(&self.chain, c => compute_columns(py, t, |rows: [usize; LANES]| {
                let (q, qd, qdd) = (rows.map(|i| q.arr(i)), rows.map(|i| qd.arr(i)), rows.map(|i| qdd.arr(i)));
                let (k, p) = momentum_and_zmp(c, &q, &qd, &qdd, psi);
                [k, p]
            }))?;
            Ok((output(py, t, &[], k)?, output(py, t, &[], p)?))
        })
    }
}
