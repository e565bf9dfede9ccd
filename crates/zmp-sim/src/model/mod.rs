//! The URDF loader: one file gives both the rapier bodies and the zmp-core chain
//! ([`RobotModel`]), or a planar biped's bodies and zmp-core's `Biped` ([`BipedModel`],
//! module `biped`, its conventions there).
//!
//! Conventions (documented in `models/leg.urdf`):
//! - a serial chain of 1 to 6 revolute joints about +y from the root link (the foot); every
//!   joint origin has `rpy = 0`; every link frame has its origin at the joint that carries it;
//!   the joint names name the joints everywhere else (`[sim.joints.<name>]`, the signals);
//! - the foot has a `<visual name="sole">` box: its x–y extent is the sole rectangle, its
//!   bottom face the sole plane `z = -h`;
//! - massless fixed children of the foot named `corner_0` .. `corner_3` are the corner force
//!   sensors (on the sole plane, in the order of the readings);
//! - massless fixed children named `point_<NAME>` are named points for disturbances;
//! - `<dynamics damping friction>` is the default viscous (N m s/rad) and Coulomb (N m) joint
//!   friction, `<limit effort>` the default torque limit (N m).
//!
//! What is refused, each error naming the link or joint: text larger than [`MAX_BYTES`] or
//! nested deeper than [`MAX_DEPTH`] (module `xml`); anything but a tree of links with one root
//! (module `tree`); a fixed link with mass or with joints below it; a value that is not physical
//! or not in the plane, within [`LENGTH_TOLERANCE`], [`ANGLE_TOLERANCE`] and
//! [`INERTIA_TOLERANCE`] (module `checks`).

use std::path::{Path, PathBuf};

use zmp_core::any::{AnyChain, MAX_LINKS};
use zmp_core::{Chain, Foot, Link, ModelError, Sagittal, Sole, SolePoint};

use crate::SimError;

mod biped;
mod checks;
mod parts;
mod tree;
mod xml;

pub use biped::{BipedLegSpec, BipedModel};

pub use checks::{ANGLE_TOLERANCE, INERTIA_TOLERANCE, LENGTH_TOLERANCE};
pub use xml::{MAX_BYTES, MAX_DEPTH};

use tree::Tree;

/// A rigid body of the model: its mass properties in its own (URDF link) frame.
#[derive(Clone, Debug, PartialEq)]
pub struct BodySpec {
    /// The URDF link name.
    pub name: String,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: [f64; 3],
    /// Inertia tensor about the COM in the link frame, kg m² (row-major).
    pub inertia: [[f64; 3]; 3],
}

/// An actuated (revolute, about +y) joint of the chain.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpec {
    /// The URDF joint name.
    pub name: String,
    /// Origin of the child frame in the parent frame, m.
    pub origin: [f64; 3],
    /// Lower and upper position limits, rad (`None` for a continuous joint).
    pub limits: Option<[f64; 2]>,
    /// Torque limit from `<limit effort>`, N m (0 if absent).
    pub effort: f64,
    /// Viscous friction from `<dynamics damping>`, N m s/rad.
    pub damping: f64,
    /// Coulomb friction from `<dynamics friction>`, N m.
    pub friction: f64,
}

/// A named point on a body (a `point_<NAME>` link).
#[derive(Clone, Debug, PartialEq)]
pub struct NamedPoint {
    /// The name without the `point_` prefix (e.g. `A`).
    pub name: String,
    /// The body it is fixed to: 0 = the foot, `i` = `bodies[i]`.
    pub body: usize,
    /// Its position in that body's frame, m.
    pub offset: [f64; 3],
}

/// A model loaded from URDF: a foot and a serial chain of revolute joints.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotModel {
    /// The file it was loaded from.
    pub path: PathBuf,
    /// The robot's name in the URDF.
    pub name: String,
    /// `bodies[0]` is the foot, `bodies[i]` the link on joint `i - 1`.
    pub bodies: Vec<BodySpec>,
    /// `joints[i]` connects `bodies[i]` (parent) to `bodies[i + 1]` (child); joint 0 is the ankle.
    pub joints: Vec<JointSpec>,
    /// The sole rectangle in the foot frame.
    pub sole: Sole<f64>,
    /// Ankle height `h` above the sole plane, m.
    pub ankle_height: f64,
    /// The corner sensors `(x, y)` on the sole plane, in the order of the readings.
    pub corners: [SolePoint<f64>; 4],
    /// The named points.
    pub points: Vec<NamedPoint>,
}

fn model_err(path: &Path, message: impl Into<String>) -> SimError {
    SimError::Model {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

impl RobotModel {
    /// Loads a model from a URDF file, or a built-in one (`builtin:leg`, see
    /// [`crate::builtin`]); a relative path is relative to the working directory.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SimError> {
        crate::builtin::resolve(path.as_ref(), Some(Path::new(""))).map(|r| r.model)
    }

    /// Parses a model from URDF text; `path` only names it in errors. The text is refused
    /// past [`MAX_BYTES`] or nested past [`MAX_DEPTH`] before the URDF parser sees it.
    pub fn from_urdf_str(text: &str, path: impl AsRef<Path>) -> Result<Self, SimError> {
        let path = path.as_ref();
        let urdf_err = |message: String| SimError::Urdf {
            path: path.to_path_buf(),
            message,
        };
        xml::check_limits(text).map_err(urdf_err)?;
        let robot = urdf_rs::read_from_string(text).map_err(|e| urdf_err(e.to_string()))?;
        Self::from_robot(&robot, path).map_err(|message| model_err(path, message))
    }

    /// The model of a parsed URDF: the tree checked (module `tree`), every value checked
    /// (module `checks`), then the chain walked from the root along its actuated joints. A
    /// root carrying two actuated joints that loads as a [`BipedModel`] is refused as such.
    fn from_robot(robot: &urdf_rs::Robot, path: &Path) -> Result<Self, String> {
        let tree = Tree::new(robot)?;
        checks::all(robot)?;
        let root = tree.root;
        let actuated_on_root = tree
            .joints_from(&root.name)
            .iter()
            .filter(|j| parts::is_actuated(j).unwrap_or(false))
            .count();
        if actuated_on_root == 2 && biped::walk(&tree, path).is_ok() {
            return Err(format!(
                "robot `{}` is a biped (root `{}`, two legs): the biped is not simulated \
                 yet (zmp-sim simulates one serial chain standing on one foot; \
                 `zmp_sim::model::BipedModel` loads it)",
                robot.name, root.name
            ));
        }

        let mut bodies = vec![parts::body(root)?];
        let mut joints = Vec::new();
        let mut corner_slots: [Option<[f64; 3]>; 4] = [None; 4];
        let mut points = Vec::new();
        let mut current = root;
        loop {
            let body_index = bodies.len() - 1;
            let mut next: Option<(&urdf_rs::Joint, &urdf_rs::Link)> = None;
            for &joint in tree.joints_from(&current.name) {
                let child = tree.child(joint);
                if !parts::is_actuated(joint)? {
                    fixed_leaf(&tree, joint, child, current)?;
                    let offset = *joint.origin.xyz;
                    if let Some(k) = child.name.strip_prefix("corner_") {
                        let slot = k
                            .parse::<usize>()
                            .ok()
                            .filter(|k| *k < 4 && body_index == 0)
                            .ok_or_else(|| {
                                format!(
                                    "`{}`: corners are corner_0..corner_3 on the foot",
                                    child.name
                                )
                            })?;
                        corner_slots[slot] = Some(offset);
                    } else if let Some(name) = child.name.strip_prefix("point_") {
                        points.push(NamedPoint {
                            name: name.to_string(),
                            body: body_index,
                            offset,
                        });
                    }
                    continue;
                }
                if let Some((first, _)) = next {
                    return Err(format!(
                        "link `{}` carries two actuated joints, `{}` and `{}`: only a \
                         serial chain is supported",
                        current.name, first.name, joint.name
                    ));
                }
                next = Some((joint, child));
            }
            let Some((joint, child)) = next else { break };
            checks::in_plane(joint)?;
            joints.push(parts::joint(joint)?);
            bodies.push(parts::body(child)?);
            current = child;
        }
        if joints.is_empty() {
            return Err("no revolute joint below the root link".into());
        }
        let foot = parts::foot(root, corner_slots, |k| format!("corner_{k}"))?;
        Ok(Self {
            path: path.to_path_buf(),
            name: robot.name.clone(),
            bodies,
            joints,
            sole: foot.sole,
            ankle_height: foot.ankle_height,
            corners: foot.corners,
            points,
        })
    }

    /// Number of actuated joints (1 for the pendulum rig, 2 for the leg, 3 for leg3).
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Index of the joint named `name`.
    pub fn joint_index(&self, name: &str) -> Result<usize, SimError> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| SimError::MissingJoint {
                name: name.to_string(),
                available: self
                    .joints
                    .iter()
                    .map(|j| j.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// The named point `name` (with or without its `point_` prefix).
    pub fn point(&self, name: &str) -> Result<&NamedPoint, SimError> {
        let bare = name.strip_prefix("point_").unwrap_or(name);
        self.points
            .iter()
            .find(|p| p.name == bare)
            .ok_or_else(|| SimError::MissingPoint {
                name: name.to_string(),
                available: self
                    .points
                    .iter()
                    .map(|p| p.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// The names of the actuated joints in chain order (joint 0, the ankle, first).
    pub fn joint_names(&self) -> Vec<String> {
        self.joints.iter().map(|j| j.name.clone()).collect()
    }

    /// The foot of the zmp-core chain.
    fn foot(&self) -> Foot<f64> {
        let foot_body = &self.bodies[0];
        Foot {
            mass: foot_body.mass,
            com: Sagittal::new(foot_body.com[0], foot_body.com[2]),
            ankle_height: self.ankle_height,
            sole: self.sole,
            corners: self.corners,
        }
    }

    /// The zmp-core link on joint `i`.
    fn link(&self, i: usize) -> Link<f64> {
        let body = &self.bodies[i + 1];
        let joint = &self.joints[i];
        Link {
            mass: body.mass,
            inertia: body.inertia[1][1],
            com: Sagittal::new(body.com[0], body.com[2]),
            joint: Sagittal::new(joint.origin[0], joint.origin[2]),
        }
    }

    /// The zmp-core chain of this model for its link count (1 to
    /// [`zmp_core::any::MAX_LINKS`]) and gravity `g` (m/s²), validated by zmp-core.
    pub fn any_chain(&self, gravity: f64) -> Result<AnyChain<f64>, SimError> {
        let links: Vec<Link<f64>> = (0..self.joints.len()).map(|i| self.link(i)).collect();
        AnyChain::new(gravity, self.foot(), &links).map_err(|e| match e {
            ModelError::LinkCount { links } => model_err(
                &self.path,
                format!(
                    "{links} actuated joints: zmp-sim supports 1 to {MAX_LINKS} (zmp-core's `any`)"
                ),
            ),
            e => SimError::Chain(e),
        })
    }

    /// The zmp-core chain of this model with `N` links above the foot and gravity `g`
    /// (m/s²), validated by zmp-core.
    pub fn chain<const N: usize>(&self, gravity: f64) -> Result<Chain<f64, N>, SimError> {
        if self.joints.len() != N {
            return Err(model_err(
                &self.path,
                format!(
                    "the model has {} actuated joints, not {N}",
                    self.joints.len()
                ),
            ));
        }
        let chain = Chain {
            gravity,
            foot: self.foot(),
            links: core::array::from_fn(|i| self.link(i)),
        };
        chain.validate().map_err(SimError::Chain)?;
        Ok(chain)
    }
}

/// A fixed joint's child is a massless leaf (a corner sensor, a named point or a marker):
/// anything hanging below it, or a mass on it, would be left out of the chain.
fn fixed_leaf(
    tree: &Tree<'_>,
    joint: &urdf_rs::Joint,
    child: &urdf_rs::Link,
    parent: &urdf_rs::Link,
) -> Result<(), String> {
    if child.inertial.mass.value > 0.0 {
        return Err(format!(
            "fixed link `{}` has mass: merge it into `{}`",
            child.name, parent.name
        ));
    }
    if let Some(below) = tree.joints_from(&child.name).first() {
        return Err(format!(
            "fixed link `{}` (on joint `{}`) carries joint `{}`: a fixed link must be a leaf \
             (a corner sensor, a named point or a marker)",
            child.name, joint.name, below.name
        ));
    }
    Ok(())
}
