//! `zmp.Leg`'s ground reaction: the reaction and the ZMP from motion (paper eqs. 3–4), the
//! centre of pressure of the corner cells (Section 3), the ankle torque for a ZMP or a point P
//! (eqs. 5–6) and its inverse.

use pyo3::prelude::*;
use zmp_core::{
    ankle::{ankle_torque_for_point_p, ankle_torque_for_zmp, zmp_for_ankle_torque},
    any_n,
    cop::{CopReading, center_of_pressure, corner_forces_for},
    forward_kinematics,
    reaction::{GroundReaction, ground_reaction, zmp_from_motion},
};

use super::{Leg, joints};
use crate::arrays::{Width, broadcast, compute, output, rows};
use crate::errors;

#[pymethods]
impl Leg {
    /// The ground reaction from body motion (force balance behind paper eqs. 3–4), N:
    /// (F_T, F_N) = (sum m_i xdd_i, sum m_i (zdd_i + g)). q (rad), qd (rad/s), qdd (rad/s²):
    /// (n,) or (T, n). Returns (2,) or (T, 2).
    #[pyo3(signature = (q, qd = None, qdd = None))]
    fn ground_reaction<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        qdd: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let (q, qd, qdd) = (self.q(q)?, self.opt(qd, "qd")?, self.opt(qdd, "qdd")?);
            let t = broadcast(&[q.view(), qd.view(), qdd.view()])?;
            let data = any_n!(&self.chain, c => compute(py, t, 2, |i, o| {
                let r = ground_reaction(c, &forward_kinematics(c, &joints(q.view(), qd.view(), qdd.view(), i)));
                o.copy_from_slice(&[r.tangential, r.normal]);
            }))?;
            output(py, t, &[2], data)
        })
    }

    /// ZMP from body motion, paper eqs. 3–4, m along x (on the ground, relative to the
    /// ankle): p = [sum m_i x_i (zdd_i + g) - sum m_i (z_i + h) xdd_i - sum I_i omegad_i] / F_N.
    /// NaN where F_N <= 0 (the foot would lift off: no ZMP exists). q (rad), qd (rad/s),
    /// qdd (rad/s²): (n,) or (T, n). Float or (T,).
    #[pyo3(signature = (q, qd = None, qdd = None))]
    fn zmp<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        qdd: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let (q, qd, qdd) = (self.q(q)?, self.opt(qd, "qd")?, self.opt(qdd, "qdd")?);
            let t = broadcast(&[q.view(), qd.view(), qdd.view()])?;
            let data = any_n!(&self.chain, c => compute(py, t, 1, |i, o| {
                let s = forward_kinematics(c, &joints(q.view(), qd.view(), qdd.view(), i));
                o[0] = zmp_from_motion(c, &s).unwrap_or(f64::NAN);
            }))?;
            output(py, t, &[], data)
        })
    }

    /// Centre of pressure from the four corner force sensors (paper Section 3):
    /// p = sum f_k (x_k, y_k) / sum f_k, F_N = sum f_k. corner_forces (N, calibrated, in the
    /// order of `corners`; negative cells count as 0): (4,) or (T, 4); must be finite.
    /// Returns (x, y, F_N) in (m, m, N) as (3,) or (T, 3); x and y are NaN where F_N is below
    /// `min_normal_force` (N; default: the controller's default).
    #[pyo3(signature = (corner_forces, min_normal_force = None))]
    fn center_of_pressure<'py>(
        &self,
        py: Python<'py>,
        corner_forces: &Bound<'py, PyAny>,
        min_normal_force: Option<f64>,
    ) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let f = rows(corner_forces, Width::Vector(4), "corner_forces")?.require_finite()?;
            let min = min_normal_force.unwrap_or_else(|| self.default_min_normal_force());
            if !min.is_finite() {
                return Err(errors::input("min_normal_force must be finite"));
            }
            let foot = self.chain.foot();
            let t = broadcast(&[f.view()])?;
            let data = compute(py, t, 3, |i, o| {
                let v = match center_of_pressure(foot, &f.arr(i), min) {
                    CopReading::Loaded(c) => [c.x, c.y, c.normal_force],
                    CopReading::Unloaded { normal_force } => [f64::NAN, f64::NAN, normal_force],
                    CopReading::Invalid => [f64::NAN; 3],
                };
                o.copy_from_slice(&v);
            })?;
            output(py, t, &[3], data)
        })
    }

    /// The four corner forces (N) that a normal force `normal` (N) at (x, y) (m) puts on the
    /// corner sensors, by bilinear interpolation (the inverse of `center_of_pressure`, for
    /// synthetic sensor data). Scalars or (T,) arrays, `normal` >= 0 (else `zmp.InputError`);
    /// returns (4,) or (T, 4).
    fn corner_forces_for<'py>(
        &self,
        py: Python<'py>,
        normal: &Bound<'py, PyAny>,
        x: &Bound<'py, PyAny>,
        y: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let (n, x, y) = (
                Self::scalar(normal, "normal")?,
                Self::scalar(x, "x")?,
                Self::scalar(y, "y")?,
            );
            if let Some(k) = (0..n.batch.unwrap_or(1)).find(|&i| n.scalar(i) < 0.0) {
                let at = n.batch.map(|_| format!("[{k}]")).unwrap_or_default();
                return Err(errors::input(format!(
                    "normal{at} is {}: the normal force (N) must be >= 0, the cells only push",
                    n.scalar(k)
                )));
            }
            let foot = self.chain.foot();
            let t = broadcast(&[n.view(), x.view(), y.view()])?;
            let data = compute(py, t, 4, |i, o| {
                o.copy_from_slice(&corner_forces_for(
                    foot,
                    n.scalar(i),
                    x.scalar(i),
                    y.scalar(i),
                ));
            })?;
            output(py, t, &[4], data)
        })
    }

    /// Ankle joint torque on the shank (about +y, N m) that puts the ground reaction through
    /// the ZMP `zmp` (m) on the ground, paper eqs. 5–6 with the foot's weight:
    /// tau = m_0 g x_0 - h F_T - F_N p. zmp (m), tangential F_T (N), normal F_N (N): scalars or
    /// (T,) arrays (scalars broadcast). Float or (T,).
    fn ankle_torque<'py>(
        &self,
        py: Python<'py>,
        zmp: &Bound<'py, PyAny>,
        tangential: &Bound<'py, PyAny>,
        normal: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let (p, ft, fnn) = (
                Self::scalar(zmp, "zmp")?,
                Self::scalar(tangential, "tangential")?,
                Self::scalar(normal, "normal")?,
            );
            let (foot, g) = (self.chain.foot(), self.chain.gravity());
            let t = broadcast(&[p.view(), ft.view(), fnn.view()])?;
            let data = compute(py, t, 1, |i, o| {
                let r = GroundReaction {
                    tangential: ft.scalar(i),
                    normal: fnn.scalar(i),
                };
                o[0] = ankle_torque_for_zmp(foot, g, r, p.scalar(i));
            })?;
            output(py, t, &[], data)
        })
    }

    /// Ankle joint torque (N m, about +y) that puts the reaction's line of action through
    /// point P (delta', -phi1), paper eq. 6 with phi1 for h (Section 4):
    /// tau = m_0 g x_0 - phi1 F_T - F_N delta'. delta_prime (m), tangential (N), normal (N):
    /// scalars or (T,) arrays; phi1 (m, default h). Float or (T,).
    #[pyo3(signature = (delta_prime, tangential, normal, phi1 = None))]
    fn ankle_torque_for_point_p<'py>(
        &self,
        py: Python<'py>,
        delta_prime: &Bound<'py, PyAny>,
        tangential: &Bound<'py, PyAny>,
        normal: &Bound<'py, PyAny>,
        phi1: Option<f64>,
    ) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let (d, ft, fnn) = (
                Self::scalar(delta_prime, "delta_prime")?,
                Self::scalar(tangential, "tangential")?,
                Self::scalar(normal, "normal")?,
            );
            let (foot, g) = (self.chain.foot(), self.chain.gravity());
            let phi1 = phi1.unwrap_or(foot.ankle_height);
            if !phi1.is_finite() {
                return Err(errors::input("phi1 must be finite"));
            }
            let t = broadcast(&[d.view(), ft.view(), fnn.view()])?;
            let data = compute(py, t, 1, |i, o| {
                let r = GroundReaction {
                    tangential: ft.scalar(i),
                    normal: fnn.scalar(i),
                };
                o[0] = ankle_torque_for_point_p(foot, g, r, d.scalar(i), phi1);
            })?;
            output(py, t, &[], data)
        })
    }

    /// The ZMP (m) an ankle torque `tau` (N m) produces for a reaction (F_T, F_N) (N), paper
    /// eq. 5 solved for delta_ZMP; the inverse of `ankle_torque`. normal must be > 0.
    /// Scalars or (T,) arrays. Float or (T,).
    fn zmp_for_ankle_torque<'py>(
        &self,
        py: Python<'py>,
        tau: &Bound<'py, PyAny>,
        tangential: &Bound<'py, PyAny>,
        normal: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        errors::guard(|| {
            let (tau, ft, fnn) = (
                Self::scalar(tau, "tau")?,
                Self::scalar(tangential, "tangential")?,
                Self::scalar(normal, "normal")?,
            );
            if let Some(k) = (0..fnn.batch.unwrap_or(1)).find(|&i| fnn.scalar(i) <= 0.0) {
                return Err(errors::input(format!(
                    "normal must be > 0 (sample {k} is {}): no ZMP without load",
                    fnn.scalar(k)
                )));
            }
            let (foot, g) = (self.chain.foot(), self.chain.gravity());
            let t = broadcast(&[tau.view(), ft.view(), fnn.view()])?;
            let data = compute(py, t, 1, |i, o| {
                let r = GroundReaction {
                    tangential: ft.scalar(i),
                    normal: fnn.scalar(i),
                };
                o[0] = zmp_for_ankle_torque(foot, g, r, tau.scalar(i));
            })?;
            output(py, t, &[], data)
        })
    }
}
