//! `zmp.Leg`: the planar chain and its physics, for one state or a trajectory.
//!
//! - this file: the class, its construction (the dict format, a URDF, zmp-core's desktop
//!   leg) and its parameters;
//! - [`kinematics`]: forward kinematics, COM, momenta (eq. 8), gravity's moment;
//! - [`reaction`]: ground reaction and ZMP from motion (eqs. 3–4), CoP (Section 3), ankle
//!   torque (eqs. 5–6);
//! - [`dynamics`]: inverse and forward dynamics on a fixed foot;
//! - [`momentum_zmp`]: `K_Psi` and the ZMP from one forward kinematics per sample.

mod dynamics;
mod kinematics;
mod momentum_zmp;
mod reaction;

use pyo3::prelude::*;
use pyo3::types::PyTuple;
use serde::{Deserialize, Serialize};
use zmp_core::any::{AnyChain, MAX_LINKS};
use zmp_core::{
    ControllerSettings, Foot, JointState, Link, Sagittal, Sole, SolePoint, reference::DESKTOP_LEG,
};

use crate::arrays::{Arg, Rows, View, Width, arg, output, rows};
use crate::errors::{self, Kind};

/// The dict format of the foot: `com` and the sole as sequences, not zmp-core's
/// `Sagittal`/`Sole` maps.
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct FootDict {
    /// kg.
    mass: f64,
    /// (x, z), m, relative to the ankle.
    com: [f64; 2],
    /// h, m.
    ankle_height: f64,
    /// (heel, toe, right, left), m.
    sole: [f64; 4],
    /// Four (x, y) on the sole plane, m (a list, so that it can be edited in place).
    #[serde(serialize_with = "as_list")]
    corners: [[f64; 2]; 4],
}

fn as_list<S: serde::Serializer>(corners: &[[f64; 2]; 4], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(corners)
}

/// The dict format of a link.
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct LinkDict {
    /// kg.
    mass: f64,
    /// kg m², about the COM's y axis.
    inertia: f64,
    /// (x, z) in the link frame, m.
    com: [f64; 2],
    /// (x, z) of its joint in the parent frame, m.
    joint: [f64; 2],
}

/// The dict format of a leg (`Leg.to_dict`, `Leg.from_dict`).
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LegDict {
    /// m/s²; default 9.81.
    #[serde(default)]
    gravity: Option<f64>,
    foot: FootDict,
    links: Vec<LinkDict>,
}

impl From<FootDict> for Foot<f64> {
    fn from(f: FootDict) -> Self {
        let [heel, toe, right, left] = f.sole;
        Foot {
            mass: f.mass,
            com: Sagittal::new(f.com[0], f.com[1]),
            ankle_height: f.ankle_height,
            sole: Sole {
                heel,
                toe,
                right,
                left,
            },
            corners: f.corners.map(|[x, y]| SolePoint::new(x, y)),
        }
    }
}

impl From<&Foot<f64>> for FootDict {
    fn from(f: &Foot<f64>) -> Self {
        Self {
            mass: f.mass,
            com: [f.com.x, f.com.z],
            ankle_height: f.ankle_height,
            sole: [f.sole.heel, f.sole.toe, f.sole.right, f.sole.left],
            corners: f.corners.map(|c| [c.x, c.y]),
        }
    }
}

impl From<LinkDict> for Link<f64> {
    fn from(l: LinkDict) -> Self {
        Link {
            mass: l.mass,
            inertia: l.inertia,
            com: Sagittal::new(l.com[0], l.com[1]),
            joint: Sagittal::new(l.joint[0], l.joint[1]),
        }
    }
}

impl From<&Link<f64>> for LinkDict {
    fn from(l: &Link<f64>) -> Self {
        Self {
            mass: l.mass,
            inertia: l.inertia,
            com: [l.com.x, l.com.z],
            joint: [l.joint.x, l.joint.z],
        }
    }
}

/// A state for forward kinematics.
#[inline]
fn joints<const N: usize>(q: View, qd: View, qdd: View, i: usize) -> JointState<f64, N> {
    JointState {
        q: q.arr(i),
        qd: qd.arr(i),
        qdd: qdd.arr(i),
    }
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
/// parameters raise `zmp.ModelError`, naming the key (e.g. `foot.com`).
///
/// Every physics method takes one state, `q` of shape (n,) (a float for n = 1), or a
/// trajectory of shape (T, n), and returns a float / (k,) array or a (T,) / (T, k) array.
/// Loops run in Rust; batches of at least `zmp.DETACH_THRESHOLD` samples release the GIL.
#[pyclass(frozen, module = "zmp", eq, from_py_object)]
#[derive(Clone, Debug, PartialEq)]
pub struct Leg {
    /// The chain.
    pub chain: AnyChain<f64>,
}

impl Leg {
    fn q(&self, q: &Bound<'_, PyAny>) -> PyResult<Rows> {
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

    /// [`Self::q`] read in place where numpy holds it as float64 rows in C order ([`arg`]).
    fn q_in_place<'py>(&self, q: &Bound<'py, PyAny>) -> PyResult<Arg<'py>> {
        let q = arg(q, Width::Vector(self.chain.n()), "q")?;
        q.view().require_finite()?;
        Ok(q)
    }

    /// [`Self::opt`] read in place where numpy holds it as float64 rows in C order ([`arg`]).
    fn opt_in_place<'py>(
        &self,
        v: Option<&Bound<'py, PyAny>>,
        name: &'static str,
    ) -> PyResult<Arg<'py>> {
        match v {
            Some(v) if !v.is_none() => {
                let v = arg(v, Width::Vector(self.chain.n()), name)?;
                v.view().require_finite()?;
                Ok(v)
            }
            _ => Ok(Arg::Copied(Rows::zeros(self.chain.n(), name))),
        }
    }

    fn scalar(v: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Rows> {
        rows(v, Width::Scalar, name)?.require_finite()
    }

    /// The default minimum normal force of the controller (N), from zmp-core.
    pub fn default_min_normal_force(&self) -> f64 {
        ControllerSettings::<f64>::default().min_normal_force
    }

    /// A leg from its parts in the dict format, validated by zmp-core.
    fn from_parts(gravity: Option<f64>, foot: FootDict, links: Vec<LinkDict>) -> PyResult<Self> {
        let links: Vec<Link<f64>> = links.into_iter().map(Link::from).collect();
        if !(1..=MAX_LINKS).contains(&links.len()) {
            return Err(errors::model(format!(
                "a leg has 1 to {MAX_LINKS} links above the foot; got {}",
                links.len()
            )));
        }
        let chain = AnyChain::new(gravity.unwrap_or(DESKTOP_LEG.gravity), foot.into(), &links)
            .map_err(errors::model_error)?;
        Ok(Self { chain })
    }

    /// The parameters in the dict format.
    pub(crate) fn dict(&self) -> LegDict {
        LegDict {
            gravity: Some(self.chain.gravity()),
            foot: self.chain.foot().into(),
            links: self.chain.links().iter().map(LinkDict::from).collect(),
        }
    }
}

#[pymethods]
impl Leg {
    #[new]
    #[pyo3(signature = (foot, links, gravity = None))]
    fn py_new(
        foot: &Bound<'_, PyAny>,
        links: &Bound<'_, PyAny>,
        gravity: Option<f64>,
    ) -> PyResult<Self> {
        errors::guard(|| {
            let foot = errors::from_python(foot, Kind::Model, "foot")?;
            let links = errors::from_python(links, Kind::Model, "links")?;
            Self::from_parts(gravity, foot, links)
        })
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
        errors::guard(|| {
            let model =
                zmp_sim::RobotModel::load(&path).map_err(|e| errors::model(e.to_string()))?;
            let chain = model
                .any_chain(gravity.unwrap_or(DESKTOP_LEG.gravity))
                .map_err(|e| errors::model(format!("{}: {e}", path.display())))?;
            Ok(Self { chain })
        })
    }

    /// A leg from the dict of `to_dict()`.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyAny>) -> PyResult<Self> {
        errors::guard(|| {
            let d: LegDict = errors::from_python(d, Kind::Model, "")?;
            Self::from_parts(d.gravity, d.foot, d.links)
        })
    }

    /// The parameters as a dict (`Leg.from_dict` inverts it): SI units.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        errors::guard(|| {
            pythonize::pythonize(py, &self.dict()).map_err(|e| errors::model(e.to_string()))
        })
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        errors::guard(|| {
            let py = slf.py();
            let ctor = py.get_type::<Self>().getattr("from_dict")?;
            let args = PyTuple::new(py, [slf.get().to_dict(py)?])?;
            Ok((ctor, args))
        })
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
        self.chain.total_mass()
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
        errors::guard(|| {
            let c = self.chain.foot().corners;
            let data = c.iter().flat_map(|v| [v.x, v.y]).collect();
            output(py, None, &[4, 2], data)
        })
    }
}
