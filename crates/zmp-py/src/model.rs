//! `zmp.load_model` and `zmp.sim_defaults`: the simulator's model and its default
//! configuration as plain dicts, so that another engine (MuJoCo, Pinocchio: the benchmarks
//! in `benches/compare_mujoco.py` and `crates/zmp-py/bench/`) builds the same robot from the
//! values zmp-sim loads, and no value is typed twice.

use pyo3::prelude::*;
use serde::Serialize;
use zmp_sim::model::{BodySpec, JointSpec, NamedPoint};
use zmp_sim::{RobotModel, SimConfig};

use crate::errors::{self, Kind};

/// A rigid body of the dict: mass properties in its URDF link frame.
#[derive(Serialize)]
struct BodyDict<'a> {
    /// The URDF link name.
    name: &'a str,
    /// kg.
    mass: f64,
    /// (x, y, z) in the link frame, m.
    com: [f64; 3],
    /// 3 × 3 about the COM in the link frame, kg m² (rows).
    inertia: [[f64; 3]; 3],
}

impl<'a> From<&'a BodySpec> for BodyDict<'a> {
    fn from(b: &'a BodySpec) -> Self {
        Self {
            name: &b.name,
            mass: b.mass,
            com: b.com,
            inertia: b.inertia,
        }
    }
}

/// An actuated joint of the dict (revolute about +y).
#[derive(Serialize)]
struct JointDict<'a> {
    /// The URDF joint name.
    name: &'a str,
    /// The child frame's origin in the parent frame, (x, y, z), m.
    origin: [f64; 3],
    /// (lower, upper), rad; `None` for a continuous joint.
    limits: Option<[f64; 2]>,
    /// Torque limit, N m (0 if the URDF has none).
    effort: f64,
    /// Viscous friction, N m s/rad.
    damping: f64,
    /// Coulomb friction, N m.
    friction: f64,
}

impl<'a> From<&'a JointSpec> for JointDict<'a> {
    fn from(j: &'a JointSpec) -> Self {
        Self {
            name: &j.name,
            origin: j.origin,
            limits: j.limits,
            effort: j.effort,
            damping: j.damping,
            friction: j.friction,
        }
    }
}

/// A named point of the dict.
#[derive(Serialize)]
struct PointDict<'a> {
    /// Without the `point_` prefix.
    name: &'a str,
    /// Index into `bodies` (0 = the foot).
    body: usize,
    /// (x, y, z) in that body's frame, m.
    offset: [f64; 3],
}

impl<'a> From<&'a NamedPoint> for PointDict<'a> {
    fn from(p: &'a NamedPoint) -> Self {
        Self {
            name: &p.name,
            body: p.body,
            offset: p.offset,
        }
    }
}

/// The sole rectangle of the dict, m, in the foot frame.
#[derive(Serialize)]
struct SoleDict {
    heel: f64,
    toe: f64,
    right: f64,
    left: f64,
}

/// The whole dict of `zmp.load_model`.
#[derive(Serialize)]
struct ModelDict<'a> {
    name: &'a str,
    bodies: Vec<BodyDict<'a>>,
    joints: Vec<JointDict<'a>>,
    sole: SoleDict,
    ankle_height: f64,
    corners: Vec<[f64; 2]>,
    points: Vec<PointDict<'a>>,
}

impl<'a> From<&'a RobotModel> for ModelDict<'a> {
    fn from(m: &'a RobotModel) -> Self {
        Self {
            name: &m.name,
            bodies: m.bodies.iter().map(BodyDict::from).collect(),
            joints: m.joints.iter().map(JointDict::from).collect(),
            sole: SoleDict {
                heel: m.sole.heel,
                toe: m.sole.toe,
                right: m.sole.right,
                left: m.sole.left,
            },
            ankle_height: m.ankle_height,
            corners: m.corners.iter().map(|c| [c.x, c.y]).collect(),
            points: m.points.iter().map(PointDict::from).collect(),
        }
    }
}

/// The simulator's model of a URDF file or a built-in model (`"builtin:leg"`), exactly as
/// zmp-sim loads it (its checks and conventions, see `models/leg.urdf`), as a dict; SI units,
/// the URDF's link frames (origin at the joint that carries the link, REP-103 axes):
///
/// - `name`: the robot's name;
/// - `bodies`: `bodies[0]` the foot, `bodies[i]` the link on joint `i - 1`; each `name`,
///   `mass` (kg), `com` (x, y, z) (m, link frame), `inertia` (3 × 3 rows about the COM, kg m²);
/// - `joints`: chain order (joint 0 the ankle), each revolute about +y: `name`, `origin`
///   (x, y, z) of the child frame in the parent frame (m), `limits` (lower, upper) (rad) or
///   None, `effort` (N m), `damping` (N m s/rad), `friction` (Coulomb, N m);
/// - `sole`: `heel`, `toe`, `right`, `left` (m, foot frame); `ankle_height` h (m: the sole
///   plane is z = -h); `corners`: the four (x, y) corner sensors on the sole plane (m), in the
///   order of the readings;
/// - `points`: the named points, each `name`, `body` (index into `bodies`), `offset` (m).
///
/// A relative path is relative to the working directory. A missing, unreadable or refused
/// file raises `zmp.ModelError`.
#[pyfunction]
pub fn load_model(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Bound<'_, PyAny>> {
    errors::guard(|| {
        let model = RobotModel::load(&path).map_err(|e| errors::model(e.to_string()))?;
        pythonize::pythonize(py, &ModelDict::from(&model))
            .map_err(|e| errors::err(Kind::Internal, e.to_string()))
    })
}

/// The simulator's default configuration (zmp-sim's `SimConfig::default()`, the `[sim]`
/// table of a scenario with every key at its default) as a dict: e.g. `dt` (s), `substeps`,
/// `gravity` (m/s²), `ground` (`friction`, `corner_radius` (m), `contact_frequency` (Hz),
/// `contact_damping_ratio`), `sensors`, `controller`.
#[pyfunction]
pub fn sim_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    errors::guard(|| {
        pythonize::pythonize(py, &SimConfig::default())
            .map_err(|e| errors::err(Kind::Internal, e.to_string()))
    })
}
