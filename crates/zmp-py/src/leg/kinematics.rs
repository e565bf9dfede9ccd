//! `zmp.Leg`'s kinematics and momenta: forward kinematics, COM, linear and angular momentum
//! (paper eq. 8), gravity's moment.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use zmp_core::{
    JointState, Sagittal, any_n, forward_kinematics,
    momentum::{angular_momentum_about, center_of_mass, gravity_moment, linear_momentum},
};

use super::{Leg, joints};
use crate::arrays::{Rows, Width, broadcast, compute, output, rows};
use crate::errors;

impl Leg {
    fn momentum_about(
        &self,
        py: Python<'_>,
        q: Rows,
        qd: Rows,
        point: Rows,
    ) -> PyResult<Py<PyAny>> {
        let t = broadcast(&[q.view(), qd.view(), point.view()])?;
        let data = any_n!(&self.chain, c => compute(py, t, 1, |i, o| {
            let s = forward_kinematics(c, &JointState::at_rest(q.arr(i)).with_rates(qd.arr(i)));
            let [px, pz] = point.arr::<2>(i);
            o[0] = angular_momentum_about(c, &s, Sagittal::new(px, pz));
        }))?;
        output(py, t, &[], data)
    }
}

#[pymethods]
impl Leg {
    /// Forward kinematics with the foot flat and still (the x_i, z_i, their derivatives and
    /// omega_i entering paper eqs. 1–4 and 8).
    ///
    /// q (rad), qd (rad/s, default 0), qdd (rad/s², default 0): (n,) or (T, n), joint-relative
    /// about +y. Returns a dict of arrays, (n, ...) per sample or (T, n, ...): `joint`, `com`
    /// (m), `com_vel` (m/s), `com_acc` (m/s²) of shape (..., n, 2) as (x, z); `pitch` (rad),
    /// `pitch_rate` (rad/s), `pitch_acc` (rad/s²) of shape (..., n), absolute.
    #[pyo3(signature = (q, qd = None, qdd = None))]
    fn forward_kinematics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        qdd: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        errors::guard(|| {
            let (q, qd, qdd) = (self.q(q)?, self.opt(qd, "qd")?, self.opt(qdd, "qdd")?);
            let t = broadcast(&[q.view(), qd.view(), qdd.view()])?;
            let n = self.chain.n();
            // Per link: joint (2), com (2), com_vel (2), com_acc (2), pitch, rate, acc.
            let per = 11;
            let data = any_n!(&self.chain, c => compute(py, t, n * per, |i, o| {
                let s = forward_kinematics(c, &joints(q.view(), qd.view(), qdd.view(), i));
                for (b, chunk) in s.links.iter().zip(o.chunks_exact_mut(per)) {
                    chunk.copy_from_slice(&[
                        b.joint.x, b.joint.z, b.com.x, b.com.z, b.com_vel.x, b.com_vel.z,
                        b.com_acc.x, b.com_acc.z, b.pitch, b.pitch_rate, b.pitch_acc,
                    ]);
                }
            }))?;
            let d = PyDict::new(py);
            let samples = t.unwrap_or(1);
            let fields: [(&str, usize, usize); 7] = [
                ("joint", 0, 2),
                ("com", 2, 2),
                ("com_vel", 4, 2),
                ("com_acc", 6, 2),
                ("pitch", 8, 1),
                ("pitch_rate", 9, 1),
                ("pitch_acc", 10, 1),
            ];
            for (name, start, width) in fields {
                let mut v = Vec::with_capacity(samples * n * width);
                for chunk in data.chunks_exact(per) {
                    v.extend_from_slice(chunk.get(start..start + width).unwrap_or(&[]));
                }
                let inner: &[usize] = if width == 2 { &[n, 2] } else { &[n] };
                d.set_item(name, output(py, t, inner, v)?)?;
            }
            Ok(d)
        })
    }

    /// Centre of mass (x, z) of foot and links relative to the ankle, m.
    /// q (rad): (n,) or (T, n). Returns (2,) or (T, 2).
    fn center_of_mass<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let q = self.q(q)?;
            let t = broadcast(&[q.view()])?;
            let data = any_n!(&self.chain, c => compute(py, t, 2, |i, o| {
                let s = forward_kinematics(c, &JointState::at_rest(q.arr(i)));
                let p = center_of_mass(c, &s);
                o.copy_from_slice(&[p.x, p.z]);
            }))?;
            output(py, t, &[2], data)
        })
    }

    /// Linear momentum sum_i m_i (xd_i, zd_i), kg m/s (the foot is still).
    /// q (rad), qd (rad/s): (n,) or (T, n). Returns (2,) or (T, 2).
    fn linear_momentum<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let (q, qd) = (self.q(q)?, self.opt(Some(qd), "qd")?);
            let t = broadcast(&[q.view(), qd.view()])?;
            let data = any_n!(&self.chain, c => compute(py, t, 2, |i, o| {
                let s = forward_kinematics(c, &JointState::at_rest(q.arr(i)).with_rates(qd.arr(i)));
                let p = linear_momentum(c, &s);
                o.copy_from_slice(&[p.x, p.z]);
            }))?;
            output(py, t, &[2], data)
        })
    }

    /// The paper's K_Psi (Section 4, Fig. 5, eq. 8): angular momentum about +y of the chain
    /// about Psi = (0, -phi1), a point phi1 (m, default h: on the ground) below the ankle,
    /// N m s. q (rad), qd (rad/s): (n,) or (T, n). Returns a float or (T,).
    #[pyo3(signature = (q, qd, phi1 = None))]
    fn angular_momentum<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        phi1: Option<f64>,
    ) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let phi1 = phi1.unwrap_or(self.chain.foot().ankle_height);
            if !phi1.is_finite() {
                return Err(errors::input("phi1 must be finite"));
            }
            let (q, qd) = (self.q(q)?, self.opt(Some(qd), "qd")?);
            self.momentum_about(py, q, qd, Rows::single(&[0.0, -phi1], "point"))
        })
    }

    /// Angular momentum about +y about the fixed point (x, z) (m, ankle frame), N m s:
    /// K = sum_i [I_i omega_i + m_i ((z_i - pz) xd_i - (x_i - px) zd_i)] (paper eq. 8 for any
    /// point). q (rad), qd (rad/s): (n,) or (T, n); point: (2,) or (T, 2). Float or (T,).
    fn angular_momentum_about<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        point: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let (q, qd) = (self.q(q)?, self.opt(Some(qd), "qd")?);
            let point = rows(point, Width::Vector(2), "point")?.require_finite()?;
            self.momentum_about(py, q, qd, point)
        })
    }

    /// Gravity's moment about any point of the z axis, g sum_i m_i x_i (foot included), N m:
    /// the gravity term of paper eqs. 8–14. q (rad): (n,) or (T, n). Float or (T,).
    fn gravity_moment<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let q = self.q(q)?;
            let t = broadcast(&[q.view()])?;
            let data = any_n!(&self.chain, c => compute(py, t, 1, |i, o| {
                let s = forward_kinematics(c, &JointState::at_rest(q.arr(i)));
                o[0] = gravity_moment(c, &s);
            }))?;
            output(py, t, &[], data)
        })
    }
}
