//! `zmp.Leg`: the planar chain and its physics, for one state or a trajectory.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use zmp_core::{
    Chain, ControllerConfig, Foot, JointState, Link, Sagittal, Sole, SolePoint,
    ankle::{ankle_torque_for_point_p, ankle_torque_for_zmp, zmp_for_ankle_torque},
    cop::{CopReading, center_of_pressure, corner_forces_for},
    dynamics::{forward_dynamics, inverse_dynamics},
    forward_kinematics,
    momentum::{angular_momentum_about, center_of_mass, gravity_moment, linear_momentum},
    reaction::{GroundReaction, ground_reaction, zmp_from_motion},
    reference::DESKTOP_LEG,
};

use crate::arrays::{Rows, Width, broadcast, compute, output, rows};
use crate::errors;

/// Most links above the foot a `Leg` may have.
pub const MAX_LINKS: usize = 6;

/// A chain of 1 to [`MAX_LINKS`] links above the foot (zmp-core fixes `N` at compile time).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AnyChain {
    /// One link (the pendulum rig).
    N1(Chain<f64, 1>),
    /// Two links (the desktop leg).
    N2(Chain<f64, 2>),
    /// Three links.
    N3(Chain<f64, 3>),
    /// Four links.
    N4(Chain<f64, 4>),
    /// Five links.
    N5(Chain<f64, 5>),
    /// Six links.
    N6(Chain<f64, 6>),
}

/// `match` over the variants of an `Any*` enum, binding the inner value to `$c`.
#[macro_export]
macro_rules! each_n {
    ($value:expr, $E:ident, $c:ident => $body:expr) => {
        match $value {
            $E::N1($c) => $body,
            $E::N2($c) => $body,
            $E::N3($c) => $body,
            $E::N4($c) => $body,
            $E::N5($c) => $body,
            $E::N6($c) => $body,
        }
    };
}

/// Maps an `Any*` enum to another variant by variant.
#[macro_export]
macro_rules! map_n {
    ($value:expr, $From:ident => $To:ident, $c:ident => $body:expr) => {
        match $value {
            $From::N1($c) => $To::N1($body),
            $From::N2($c) => $To::N2($body),
            $From::N3($c) => $To::N3($body),
            $From::N4($c) => $To::N4($body),
            $From::N5($c) => $To::N5($body),
            $From::N6($c) => $To::N6($body),
        }
    };
}

impl AnyChain {
    /// Number of joints (= links above the foot).
    pub fn n(&self) -> usize {
        each_n!(self, AnyChain, c => c.links.len())
    }

    /// The foot.
    pub fn foot(&self) -> Foot<f64> {
        each_n!(self, AnyChain, c => c.foot)
    }

    /// Gravity, m/s².
    pub fn gravity(&self) -> f64 {
        each_n!(self, AnyChain, c => c.gravity)
    }

    /// The links.
    pub fn links(&self) -> Vec<Link<f64>> {
        each_n!(self, AnyChain, c => c.links.to_vec())
    }

    /// A chain from parts, validated by zmp-core.
    pub fn new(gravity: f64, foot: Foot<f64>, links: &[Link<f64>]) -> PyResult<Self> {
        fn build<const N: usize>(g: f64, foot: Foot<f64>, links: &[Link<f64>]) -> Chain<f64, N> {
            let first = links.first().copied().unwrap_or(Link {
                mass: f64::NAN,
                inertia: f64::NAN,
                com: Sagittal::zeros(),
                joint: Sagittal::zeros(),
            });
            Chain {
                gravity: g,
                foot,
                links: core::array::from_fn(|i| links.get(i).copied().unwrap_or(first)),
            }
        }
        let chain = match links.len() {
            1 => Self::N1(build(gravity, foot, links)),
            2 => Self::N2(build(gravity, foot, links)),
            3 => Self::N3(build(gravity, foot, links)),
            4 => Self::N4(build(gravity, foot, links)),
            5 => Self::N5(build(gravity, foot, links)),
            6 => Self::N6(build(gravity, foot, links)),
            n => {
                return Err(errors::model(format!(
                    "a leg has 1 to {MAX_LINKS} links above the foot; got {n}"
                )));
            }
        };
        each_n!(&chain, AnyChain, c => c.validate()).map_err(errors::model_error)?;
        Ok(chain)
    }
}

/// A state for forward kinematics.
fn joints<const N: usize>(q: &Rows, qd: &Rows, qdd: &Rows, i: usize) -> JointState<f64, N> {
    JointState {
        q: q.arr(i),
        qd: qd.arr(i),
        qdd: qdd.arr(i),
    }
}

fn get<'py>(d: &Bound<'py, PyDict>, key: &str, what: &str) -> PyResult<Bound<'py, PyAny>> {
    d.get_item(key)?
        .ok_or_else(|| errors::model(format!("{what} has no `{key}`")))
}

fn number(d: &Bound<'_, PyDict>, key: &str, what: &str) -> PyResult<f64> {
    get(d, key, what)?
        .extract::<f64>()
        .map_err(|_| errors::model(format!("{what}.{key} must be a number")))
}

fn numbers<const K: usize>(d: &Bound<'_, PyDict>, key: &str, what: &str) -> PyResult<[f64; K]> {
    let v: Vec<f64> = get(d, key, what)?
        .extract()
        .map_err(|_| errors::model(format!("{what}.{key} must be {K} numbers")))?;
    v.try_into()
        .map_err(|_| errors::model(format!("{what}.{key} must be {K} numbers")))
}

fn no_unknown_keys(d: &Bound<'_, PyDict>, known: &[&str], what: &str) -> PyResult<()> {
    for key in d.keys() {
        let key: String = key.extract()?;
        if !known.contains(&key.as_str()) {
            return Err(errors::model(format!(
                "{what} has an unknown key `{key}` (known: {})",
                known.join(", ")
            )));
        }
    }
    Ok(())
}

fn parse_foot(d: &Bound<'_, PyDict>) -> PyResult<Foot<f64>> {
    const KEYS: [&str; 5] = ["mass", "com", "ankle_height", "sole", "corners"];
    no_unknown_keys(d, &KEYS, "foot")?;
    let com = numbers::<2>(d, "com", "foot")?;
    let [heel, toe, right, left] = numbers::<4>(d, "sole", "foot")?;
    let corners: Vec<Vec<f64>> = get(d, "corners", "foot")?
        .extract()
        .map_err(|_| errors::model("foot.corners must be four (x, y) pairs"))?;
    let corners: Vec<SolePoint<f64>> = corners
        .iter()
        .map(|c| match c.as_slice() {
            [x, y] => Ok(SolePoint::new(*x, *y)),
            _ => Err(errors::model("foot.corners must be four (x, y) pairs")),
        })
        .collect::<PyResult<_>>()?;
    let corners: [SolePoint<f64>; 4] = corners
        .try_into()
        .map_err(|_| errors::model("foot.corners must be four (x, y) pairs"))?;
    Ok(Foot {
        mass: number(d, "mass", "foot")?,
        com: Sagittal::new(com[0], com[1]),
        ankle_height: number(d, "ankle_height", "foot")?,
        sole: Sole {
            heel,
            toe,
            right,
            left,
        },
        corners,
    })
}

fn parse_link(d: &Bound<'_, PyDict>, i: usize) -> PyResult<Link<f64>> {
    let what = format!("links[{i}]");
    no_unknown_keys(d, &["mass", "inertia", "com", "joint"], &what)?;
    let com = numbers::<2>(d, "com", &what)?;
    let joint = numbers::<2>(d, "joint", &what)?;
    Ok(Link {
        mass: number(d, "mass", &what)?,
        inertia: number(d, "inertia", &what)?,
        com: Sagittal::new(com[0], com[1]),
        joint: Sagittal::new(joint[0], joint[1]),
    })
}

/// A planar leg: the foot (link 0, flat and still) and 1 to 6 links above it on revolute
/// joints about +y (joint 0 = ankle). REP-103 axes (x forward, z up), origin at the ankle,
/// sole at z = -h, SI units (m, kg, kg m², s).
///
/// Build it from explicit parameters, `Leg(foot, links, gravity=9.81)`:
///
/// - `foot`: dict with `mass` (kg), `com` (x, z) (m, relative to the ankle), `ankle_height`
///   h (m), `sole` (heel, toe, right, left) (m), `corners`: four (x, y) sensor positions (m).
/// - `links`: list of dicts with `mass` (kg), `inertia` (kg m², about the COM's y axis),
///   `com` (x, z) in the link frame (m), `joint` (x, z) of its joint in the parent frame (m;
///   (0, 0) for the first link, which sits on the ankle).
///
/// or take the reference desktop leg (paper Fig. 8) with `Leg.desktop()`. Invalid
/// parameters raise `zmp.ModelError`.
///
/// Every physics method takes one state, `q` of shape (n,) (a float for n = 1), or a
/// trajectory of shape (T, n), and returns a float / (k,) array or a (T,) / (T, k) array.
/// Loops run in Rust; batches of at least `zmp.DETACH_THRESHOLD` samples release the GIL.
#[pyclass(frozen, module = "zmp", eq, from_py_object)]
#[derive(Clone, Debug, PartialEq)]
pub struct Leg {
    /// The chain.
    pub chain: AnyChain,
}

impl Leg {
    fn q<'py>(&self, q: &Bound<'py, PyAny>) -> PyResult<Rows> {
        rows(q, Width::Vector(self.chain.n()), "q")?.require_finite()
    }

    fn opt(&self, v: Option<&Bound<'_, PyAny>>, name: &'static str) -> PyResult<Rows> {
        match v {
            Some(v) if !v.is_none() => {
                rows(v, Width::Vector(self.chain.n()), name)?.require_finite()
            }
            _ => Ok(Rows::zeros(self.chain.n(), name)),
        }
    }

    fn scalar(v: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Rows> {
        rows(v, Width::Scalar, name)?.require_finite()
    }

    fn momentum_about(
        &self,
        py: Python<'_>,
        q: Rows,
        qd: Rows,
        point: Rows,
    ) -> PyResult<Py<PyAny>> {
        let t = broadcast(&[&q, &qd, &point])?;
        let data = each_n!(&self.chain, AnyChain, c => compute(py, t, 1, |i, o| {
            let s = forward_kinematics(c, &JointState::at_rest(q.arr(i)).with_rates(qd.arr(i)));
            let [px, pz] = point.arr::<2>(i);
            o[0] = angular_momentum_about(c, &s, Sagittal::new(px, pz));
        }));
        output(py, t, &[], data)
    }

    /// The default minimum normal force of the controller (N), from zmp-core.
    pub fn default_min_normal_force(&self) -> f64 {
        each_n!(&self.chain, AnyChain, c => ControllerConfig::for_chain(c).min_normal_force)
    }
}

fn pair(v: Sagittal<f64>) -> (f64, f64) {
    (v.x, v.z)
}

#[pymethods]
impl Leg {
    #[new]
    #[pyo3(signature = (foot, links, gravity = None))]
    fn py_new(
        foot: &Bound<'_, PyDict>,
        links: &Bound<'_, PyList>,
        gravity: Option<f64>,
    ) -> PyResult<Self> {
        let foot = parse_foot(foot)?;
        let links = links
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let d = l
                    .cast_into::<PyDict>()
                    .map_err(|_| errors::model(format!("links[{i}] must be a dict")))?;
                parse_link(&d, i)
            })
            .collect::<PyResult<Vec<_>>>()?;
        let chain = AnyChain::new(gravity.unwrap_or(DESKTOP_LEG.gravity), foot, &links)?;
        Ok(Self { chain })
    }

    /// The reference desktop leg (paper Fig. 8, `models/leg.urdf`): a 0.25 kg foot with a
    /// 160 x 80 mm sole and the ankle 40 mm above it, a shank and an upper link; 2 joints
    /// (ankle, knee). zmp-core's `reference::DESKTOP_LEG`.
    #[staticmethod]
    fn desktop() -> Self {
        Self {
            chain: AnyChain::N2(DESKTOP_LEG),
        }
    }

    /// A leg from a URDF file (the loader of the simulator, zmp-sim, and its conventions:
    /// a serial chain of revolute joints about +y from the foot, a `sole` box, `corner_0`..
    /// `corner_3` sensor links; see `models/leg.urdf`). gravity in m/s² (default 9.81). A
    /// missing, unreadable or unsupported file raises `zmp.ModelError`.
    #[staticmethod]
    #[pyo3(signature = (path, gravity = None))]
    fn from_urdf(path: std::path::PathBuf, gravity: Option<f64>) -> PyResult<Self> {
        let model = zmp_sim::RobotModel::load(&path).map_err(|e| errors::model(e.to_string()))?;
        let g = gravity.unwrap_or(DESKTOP_LEG.gravity);
        let bad = |e: zmp_sim::SimError| errors::model(format!("{}: {e}", path.display()));
        let chain = match model.dof() {
            1 => AnyChain::N1(model.chain::<1>(g).map_err(bad)?),
            2 => AnyChain::N2(model.chain::<2>(g).map_err(bad)?),
            3 => AnyChain::N3(model.chain::<3>(g).map_err(bad)?),
            4 => AnyChain::N4(model.chain::<4>(g).map_err(bad)?),
            5 => AnyChain::N5(model.chain::<5>(g).map_err(bad)?),
            6 => AnyChain::N6(model.chain::<6>(g).map_err(bad)?),
            n => {
                return Err(errors::model(format!(
                    "{}: {n} joints; a leg has 1 to {MAX_LINKS}",
                    path.display()
                )));
            }
        };
        each_n!(&chain, AnyChain, c => c.validate()).map_err(errors::model_error)?;
        Ok(Self { chain })
    }

    /// A leg from the dict of `to_dict()`.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        no_unknown_keys(d, &["gravity", "foot", "links"], "leg")?;
        let foot = get(d, "foot", "leg")?
            .cast_into::<PyDict>()
            .map_err(|_| errors::model("leg.foot must be a dict"))?;
        let links = get(d, "links", "leg")?
            .cast_into::<PyList>()
            .map_err(|_| errors::model("leg.links must be a list"))?;
        let gravity = match d.get_item("gravity")? {
            Some(g) => Some(
                g.extract::<f64>()
                    .map_err(|_| errors::model("leg.gravity must be a number"))?,
            ),
            None => None,
        };
        Self::py_new(&foot, &links, gravity)
    }

    /// The parameters as a dict (`Leg.from_dict` inverts it): SI units.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let f = self.chain.foot();
        let foot = PyDict::new(py);
        foot.set_item("mass", f.mass)?;
        foot.set_item("com", pair(f.com))?;
        foot.set_item("ankle_height", f.ankle_height)?;
        foot.set_item("sole", (f.sole.heel, f.sole.toe, f.sole.right, f.sole.left))?;
        let corners: Vec<(f64, f64)> = f.corners.iter().map(|c| (c.x, c.y)).collect();
        foot.set_item("corners", corners)?;
        let links = PyList::empty(py);
        for l in self.chain.links() {
            let ld = PyDict::new(py);
            ld.set_item("mass", l.mass)?;
            ld.set_item("inertia", l.inertia)?;
            ld.set_item("com", pair(l.com))?;
            ld.set_item("joint", pair(l.joint))?;
            links.append(ld)?;
        }
        d.set_item("gravity", self.chain.gravity())?;
        d.set_item("foot", foot)?;
        d.set_item("links", links)?;
        Ok(d)
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let ctor = py.get_type::<Self>().getattr("from_dict")?;
        let args = PyTuple::new(py, [slf.get().to_dict(py)?])?;
        Ok((ctor, args))
    }

    fn __repr__(&self) -> String {
        format!(
            "Leg(n_joints={}, total_mass={:.6} kg, ankle_height={} m)",
            self.chain.n(),
            self.total_mass(),
            self.chain.foot().ankle_height
        )
    }

    /// Number of joints n (= links above the foot; joint 0 is the ankle).
    #[getter]
    fn n_joints(&self) -> usize {
        self.chain.n()
    }

    /// Gravitational acceleration g, m/s² (along -z).
    #[getter]
    fn gravity(&self) -> f64 {
        self.chain.gravity()
    }

    /// Ankle height h above the sole, m.
    #[getter]
    fn ankle_height(&self) -> f64 {
        self.chain.foot().ankle_height
    }

    /// Total mass of foot and links, kg.
    #[getter]
    fn total_mass(&self) -> f64 {
        each_n!(&self.chain, AnyChain, c => c.total_mass())
    }

    /// The sole rectangle (heel, toe, right, left), m, relative to the ankle.
    #[getter]
    fn sole(&self) -> (f64, f64, f64, f64) {
        let s = self.chain.foot().sole;
        (s.heel, s.toe, s.right, s.left)
    }

    /// The four corner sensor positions, (4, 2) array of (x, y), m.
    #[getter]
    fn corners(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let c = self.chain.foot().corners;
        let data = c.iter().flat_map(|v| [v.x, v.y]).collect();
        output(py, None, &[4, 2], data)
    }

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
        let (q, qd, qdd) = (self.q(q)?, self.opt(qd, "qd")?, self.opt(qdd, "qdd")?);
        let t = broadcast(&[&q, &qd, &qdd])?;
        let n = self.chain.n();
        // Per link: joint (2), com (2), com_vel (2), com_acc (2), pitch, rate, acc.
        let per = 11;
        let data = each_n!(&self.chain, AnyChain, c => compute(py, t, n * per, |i, o| {
            let s = forward_kinematics(c, &joints(&q, &qd, &qdd, i));
            for (b, chunk) in s.links.iter().zip(o.chunks_exact_mut(per)) {
                chunk.copy_from_slice(&[
                    b.joint.x, b.joint.z, b.com.x, b.com.z, b.com_vel.x, b.com_vel.z,
                    b.com_acc.x, b.com_acc.z, b.pitch, b.pitch_rate, b.pitch_acc,
                ]);
            }
        }));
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
    }

    /// Centre of mass (x, z) of foot and links relative to the ankle, m.
    /// q (rad): (n,) or (T, n). Returns (2,) or (T, 2).
    fn center_of_mass<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Py<PyAny>> {
        let q = self.q(q)?;
        let t = broadcast(&[&q])?;
        let data = each_n!(&self.chain, AnyChain, c => compute(py, t, 2, |i, o| {
            let s = forward_kinematics(c, &JointState::at_rest(q.arr(i)));
            let p = center_of_mass(c, &s);
            o.copy_from_slice(&[p.x, p.z]);
        }));
        output(py, t, &[2], data)
    }

    /// Linear momentum sum_i m_i (xd_i, zd_i), kg m/s (the foot is still).
    /// q (rad), qd (rad/s): (n,) or (T, n). Returns (2,) or (T, 2).
    fn linear_momentum<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        let (q, qd) = (self.q(q)?, self.opt(Some(qd), "qd")?);
        let t = broadcast(&[&q, &qd])?;
        let data = each_n!(&self.chain, AnyChain, c => compute(py, t, 2, |i, o| {
            let s = forward_kinematics(c, &JointState::at_rest(q.arr(i)).with_rates(qd.arr(i)));
            let p = linear_momentum(c, &s);
            o.copy_from_slice(&[p.x, p.z]);
        }));
        output(py, t, &[2], data)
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
        let phi1 = phi1.unwrap_or(self.chain.foot().ankle_height);
        if !phi1.is_finite() {
            return Err(errors::input("phi1 must be finite"));
        }
        let (q, qd) = (self.q(q)?, self.opt(Some(qd), "qd")?);
        self.momentum_about(py, q, qd, Rows::single(&[0.0, -phi1], "point"))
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
        let (q, qd) = (self.q(q)?, self.opt(Some(qd), "qd")?);
        let point = rows(point, Width::Vector(2), "point")?.require_finite()?;
        self.momentum_about(py, q, qd, point)
    }

    /// Gravity's moment about any point of the z axis, g sum_i m_i x_i (foot included), N m:
    /// the gravity term of paper eqs. 8–14. q (rad): (n,) or (T, n). Float or (T,).
    fn gravity_moment<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Py<PyAny>> {
        let q = self.q(q)?;
        let t = broadcast(&[&q])?;
        let data = each_n!(&self.chain, AnyChain, c => compute(py, t, 1, |i, o| {
            let s = forward_kinematics(c, &JointState::at_rest(q.arr(i)));
            o[0] = gravity_moment(c, &s);
        }));
        output(py, t, &[], data)
    }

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
        let (q, qd, qdd) = (self.q(q)?, self.opt(qd, "qd")?, self.opt(qdd, "qdd")?);
        let t = broadcast(&[&q, &qd, &qdd])?;
        let data = each_n!(&self.chain, AnyChain, c => compute(py, t, 2, |i, o| {
            let r = ground_reaction(c, &forward_kinematics(c, &joints(&q, &qd, &qdd, i)));
            o.copy_from_slice(&[r.tangential, r.normal]);
        }));
        output(py, t, &[2], data)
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
        let (q, qd, qdd) = (self.q(q)?, self.opt(qd, "qd")?, self.opt(qdd, "qdd")?);
        let t = broadcast(&[&q, &qd, &qdd])?;
        let data = each_n!(&self.chain, AnyChain, c => compute(py, t, 1, |i, o| {
            let s = forward_kinematics(c, &joints(&q, &qd, &qdd, i));
            o[0] = zmp_from_motion(c, &s).unwrap_or(f64::NAN);
        }));
        output(py, t, &[], data)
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
        let f = rows(corner_forces, Width::Vector(4), "corner_forces")?.require_finite()?;
        let min = min_normal_force.unwrap_or_else(|| self.default_min_normal_force());
        if !min.is_finite() {
            return Err(errors::input("min_normal_force must be finite"));
        }
        let foot = self.chain.foot();
        let t = broadcast(&[&f])?;
        let data = compute(py, t, 3, |i, o| {
            let v = match center_of_pressure(&foot, &f.arr(i), min) {
                CopReading::Loaded(c) => [c.x, c.y, c.normal_force],
                CopReading::Unloaded { normal_force } => [f64::NAN, f64::NAN, normal_force],
                CopReading::Invalid => [f64::NAN; 3],
            };
            o.copy_from_slice(&v);
        });
        output(py, t, &[3], data)
    }

    /// The four corner forces (N) that a normal force `normal` (N) at (x, y) (m) puts on the
    /// corner sensors, by bilinear interpolation (the inverse of `center_of_pressure`, for
    /// synthetic sensor data). Scalars or (T,) arrays; returns (4,) or (T, 4).
    fn corner_forces_for<'py>(
        &self,
        py: Python<'py>,
        normal: &Bound<'py, PyAny>,
        x: &Bound<'py, PyAny>,
        y: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        let (n, x, y) = (
            Self::scalar(normal, "normal")?,
            Self::scalar(x, "x")?,
            Self::scalar(y, "y")?,
        );
        let foot = self.chain.foot();
        let t = broadcast(&[&n, &x, &y])?;
        let data = compute(py, t, 4, |i, o| {
            o.copy_from_slice(&corner_forces_for(
                &foot,
                n.scalar(i),
                x.scalar(i),
                y.scalar(i),
            ));
        });
        output(py, t, &[4], data)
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
        let (p, ft, fnn) = (
            Self::scalar(zmp, "zmp")?,
            Self::scalar(tangential, "tangential")?,
            Self::scalar(normal, "normal")?,
        );
        let (foot, g) = (self.chain.foot(), self.chain.gravity());
        let t = broadcast(&[&p, &ft, &fnn])?;
        let data = compute(py, t, 1, |i, o| {
            let r = GroundReaction {
                tangential: ft.scalar(i),
                normal: fnn.scalar(i),
            };
            o[0] = ankle_torque_for_zmp(&foot, g, r, p.scalar(i));
        });
        output(py, t, &[], data)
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
        let t = broadcast(&[&d, &ft, &fnn])?;
        let data = compute(py, t, 1, |i, o| {
            let r = GroundReaction {
                tangential: ft.scalar(i),
                normal: fnn.scalar(i),
            };
            o[0] = ankle_torque_for_point_p(&foot, g, r, d.scalar(i), phi1);
        });
        output(py, t, &[], data)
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
        let t = broadcast(&[&tau, &ft, &fnn])?;
        let data = compute(py, t, 1, |i, o| {
            let r = GroundReaction {
                tangential: ft.scalar(i),
                normal: fnn.scalar(i),
            };
            o[0] = zmp_for_ankle_torque(&foot, g, r, tau.scalar(i));
        });
        output(py, t, &[], data)
    }

    /// Inverse dynamics on a fixed foot: joint torques (N m, about +y; joint 0 = ankle) that
    /// produce qdd (rad/s²) at q (rad), qd (rad/s). (n,) or (T, n) each; returns the same.
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        let (q, qd, qdd) = (
            self.q(q)?,
            self.opt(Some(qd), "qd")?,
            self.opt(Some(qdd), "qdd")?,
        );
        let t = broadcast(&[&q, &qd, &qdd])?;
        let n = self.chain.n();
        let data = each_n!(&self.chain, AnyChain, c => compute(py, t, n, |i, o| {
            o.copy_from_slice(&inverse_dynamics(c, &joints(&q, &qd, &qdd, i)));
        }));
        output(py, t, &[n], data)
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
        let (q, qd, tau) = (
            self.q(q)?,
            self.opt(Some(qd), "qd")?,
            self.opt(Some(tau), "tau")?,
        );
        let t = broadcast(&[&q, &qd, &tau])?;
        let n = self.chain.n();
        let data = each_n!(&self.chain, AnyChain, c => compute(py, t, n, |i, o| {
            let r = forward_dynamics(c, &q.arr(i), &qd.arr(i), &tau.arr(i));
            o.copy_from_slice(&r.unwrap_or_else(|| core::array::from_fn(|_| f64::NAN)));
        }));
        output(py, t, &[n], data)
    }
}
