//! The biped loader: one URDF gives the bodies and joints of a planar biped and zmp-core's
//! [`Biped`] (`models/biped.urdf`, whose numbers are `zmp_core::biped::DESKTOP_BIPED`).
//!
//! Conventions (documented in `models/biped.urdf`), beyond those of the serial chain
//! ([`super::RobotModel`]):
//! - the root link is the pelvis and carries exactly two actuated joints, the hips;
//! - each hip starts a leg of exactly three revolute joints about +y, hip → knee → ankle,
//!   each carrying the next segment: thigh, shank, foot;
//! - the foot (the leg's last link) has the `<visual name="sole">` box and the four massless
//!   fixed children `<side>_corner_0` .. `<side>_corner_3`, `<side>` `left` or `right`: the
//!   cells name the leg, and the two feet must name different sides;
//! - the left leg is the one at +y (its hip's y above the right hip's): the hips' y is the
//!   only offset off the plane, and it enters no planar chain;
//! - `point_<NAME>` fixed children of any body are named points, as on the chain.
//!
//! The legs need not be alike: each carries its own segments, joints and foot. Every error
//! names the element at fault (the hip a leg starts from, the link it ends at, the foot, the
//! missing cell).

use std::path::{Path, PathBuf};

use zmp_core::biped::{Biped, BipedLeg, Body, Side};
use zmp_core::{Foot, Sagittal, Sole, SolePoint};

use super::tree::Tree;
use super::{BodySpec, JointSpec, NamedPoint, checks, fixed_leaf, model_err, parts, xml};
use crate::SimError;

/// One leg of a [`BipedModel`].
#[derive(Clone, Debug, PartialEq)]
pub struct BipedLegSpec {
    /// The side its foot's cells name.
    pub side: Side,
    /// The hip, the knee and the ankle (`joints[i].origin` in the parent segment's frame:
    /// the hip's in the pelvis frame, with the leg's lateral offset in y).
    pub joints: [JointSpec; 3],
    /// The thigh, the shank and the foot, each in its own frame (at the joint carrying it).
    pub bodies: [BodySpec; 3],
    /// The sole rectangle in the foot frame.
    pub sole: Sole<f64>,
    /// Ankle height `h` above the sole plane, m.
    pub ankle_height: f64,
    /// The cells `<side>_corner_0..3` `(x, y)` on the sole plane, in the order of readings.
    pub corners: [SolePoint<f64>; 4],
}

/// A planar biped loaded from URDF: the pelvis and the two legs.
#[derive(Clone, Debug, PartialEq)]
pub struct BipedModel {
    /// The file it was loaded from.
    pub path: PathBuf,
    /// The robot's name in the URDF.
    pub name: String,
    /// The pelvis (the root link), its frame at the hip axes.
    pub pelvis: BodySpec,
    /// `[left, right]` (`legs[Side::number()]`), whatever their order in the file.
    pub legs: [BipedLegSpec; 2],
    /// The named points; `body` is 0 for the pelvis and `1 + 3 * side + j` for segment `j`
    /// (0 thigh, 1 shank, 2 foot) of the leg `side` ([`Side::number`]).
    pub points: Vec<NamedPoint>,
}

impl BipedModel {
    /// Loads a biped from a URDF file or a built-in model (`builtin:biped`); a relative path
    /// is relative to the working directory.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SimError> {
        let text = crate::builtin::read(path.as_ref(), Some(Path::new("")))?;
        Self::from_urdf_str(&text.urdf, path)
    }

    /// Parses a biped from URDF text; `path` only names it in errors. The text's limits,
    /// the tree and every value are checked as for [`super::RobotModel::from_urdf_str`].
    pub fn from_urdf_str(text: &str, path: impl AsRef<Path>) -> Result<Self, SimError> {
        let path = path.as_ref();
        let urdf_err = |message: String| SimError::Urdf {
            path: path.to_path_buf(),
            message,
        };
        xml::check_limits(text).map_err(urdf_err)?;
        let robot = urdf_rs::read_from_string(text).map_err(|e| urdf_err(e.to_string()))?;
        Tree::new(&robot)
            .and_then(|tree| {
                checks::all(&robot)?;
                walk(&tree, path)
            })
            .map(|model| Self {
                name: robot.name.clone(),
                ..model
            })
            .map_err(|message| model_err(path, message))
    }

    /// The leg on `side`.
    pub fn leg(&self, side: Side) -> &BipedLegSpec {
        &self.legs[side.number()]
    }

    /// The actuated joints' names in the encoder order of `zmp_core::biped` (left hip, knee,
    /// ankle, then right).
    pub fn joint_names(&self) -> Vec<String> {
        self.legs
            .iter()
            .flat_map(|leg| leg.joints.iter().map(|j| j.name.clone()))
            .collect()
    }

    /// zmp-core's biped of this model with gravity `g` (m/s²), validated by zmp-core (both
    /// stance chains, [`Biped::validate`]).
    pub fn biped(&self, gravity: f64) -> Result<Biped<f64>, SimError> {
        let body = |b: &BodySpec| Body {
            mass: b.mass,
            inertia: b.inertia[1][1],
            com: Sagittal::new(b.com[0], b.com[2]),
        };
        let at = |j: &JointSpec| Sagittal::new(j.origin[0], j.origin[2]);
        let leg = |l: &BipedLegSpec| BipedLeg {
            hip: at(&l.joints[0]),
            thigh: body(&l.bodies[0]),
            knee: at(&l.joints[1]),
            shank: body(&l.bodies[1]),
            ankle: at(&l.joints[2]),
            foot: Foot {
                mass: l.bodies[2].mass,
                com: Sagittal::new(l.bodies[2].com[0], l.bodies[2].com[2]),
                ankle_height: l.ankle_height,
                sole: l.sole,
                corners: l.corners,
            },
            foot_inertia: l.bodies[2].inertia[1][1],
        };
        let biped = Biped {
            gravity,
            pelvis: body(&self.pelvis),
            legs: [leg(&self.legs[0]), leg(&self.legs[1])],
        };
        biped
            .validate()
            .map_err(|e| model_err(&self.path, format!("zmp-core refuses the biped: {e}")))?;
        Ok(biped)
    }
}

/// The biped of a checked tree (its name left empty), or why it is not one.
pub(crate) fn walk(tree: &Tree<'_>, path: &Path) -> Result<BipedModel, String> {
    let pelvis = tree.root;
    let mut hips = Vec::new();
    let mut points = Vec::new();
    for &joint in tree.joints_from(&pelvis.name) {
        if parts::is_actuated(joint)? {
            hips.push(joint);
        } else {
            leaf(tree, joint, pelvis, 0, &mut points, None)?;
        }
    }
    let [first, second] = hips.as_slice() else {
        return Err(format!(
            "root link `{}` carries {} actuated joints: a biped's pelvis carries two, the hips",
            pelvis.name,
            hips.len()
        ));
    };
    let legs = [leg(tree, first)?, leg(tree, second)?];
    if legs[0].spec.side == legs[1].spec.side {
        return Err(format!(
            "the feet `{}` and `{}` both carry `{}_corner_k` cells: one foot's must be \
             `left_`, the other's `right_`",
            legs[0].spec.bodies[2].name,
            legs[1].spec.bodies[2].name,
            side_name(legs[0].spec.side)
        ));
    }
    let [a, b] = legs;
    let [left, right] = if a.spec.side == Side::Left {
        [a, b]
    } else {
        [b, a]
    };
    let (yl, yr) = (
        left.spec.joints[0].origin[1],
        right.spec.joints[0].origin[1],
    );
    if yl <= yr {
        return Err(format!(
            "the left leg's hip `{}` is at y = {yl} m, not to the left (+y) of the right \
             leg's hip `{}` at y = {yr} m",
            left.spec.joints[0].name, right.spec.joints[0].name
        ));
    }
    for (side, leg) in [(Side::Left, &left), (Side::Right, &right)] {
        points.extend(leg.points.iter().map(|(j, p)| NamedPoint {
            body: 1 + Side::index(side, *j),
            ..p.clone()
        }));
    }
    Ok(BipedModel {
        path: path.to_path_buf(),
        name: String::new(),
        pelvis: parts::body(pelvis)?,
        legs: [left.spec, right.spec],
        points,
    })
}

/// A leg as walked: its spec and its named points by segment (0 thigh, 1 shank, 2 foot).
struct Walked {
    spec: BipedLegSpec,
    points: Vec<(usize, NamedPoint)>,
}

/// The leg that starts at `hip`: three actuated joints down to the foot and its cells.
fn leg(tree: &Tree<'_>, hip: &urdf_rs::Joint) -> Result<Walked, String> {
    let mut joints = vec![hip];
    let mut links = vec![tree.child(hip)];
    let mut points = Vec::new();
    let mut cells: Vec<Cell> = Vec::new();
    loop {
        let current = links[links.len() - 1];
        let segment = links.len() - 1;
        let mut next = None;
        for &joint in tree.joints_from(&current.name) {
            if !parts::is_actuated(joint)? {
                let mut named = Vec::new();
                leaf(tree, joint, current, 0, &mut named, Some(&mut cells))?;
                points.extend(named.into_iter().map(|p| (segment, p)));
                continue;
            }
            if let Some(first) = next {
                let first: &urdf_rs::Joint = first;
                return Err(format!(
                    "link `{}` of the leg on hip `{}` carries two actuated joints, `{}` and \
                     `{}`: a leg is one chain hip → knee → ankle",
                    current.name, hip.name, first.name, joint.name
                ));
            }
            next = Some(joint);
        }
        let Some(joint) = next else { break };
        if joints.len() == 3 {
            return Err(format!(
                "the leg on hip `{}` goes on below its ankle `{}` (joint `{}`): a biped leg \
                 has three joints, hip → knee → ankle",
                hip.name, joints[2].name, joint.name
            ));
        }
        joints.push(joint);
        links.push(tree.child(joint));
    }
    let end = links[links.len() - 1];
    if joints.len() < 3 {
        let missing = if joints.len() == 1 {
            "the knee and the ankle joints"
        } else {
            "the ankle joint"
        };
        return Err(format!(
            "the leg on hip `{}` ends at link `{}` after {} joint(s) ({}): a biped leg is hip \
             → knee → ankle → foot, so {missing} and the foot are missing",
            hip.name,
            end.name,
            joints.len(),
            joints
                .iter()
                .map(|j| format!("`{}`", j.name))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    if let Some(cell) = cells.iter().find(|c| c.on != end.name) {
        return Err(format!(
            "the leg on hip `{}` has corner cells on link `{}`: the cells are fixed \
             children of the foot `{}`",
            hip.name, cell.on, end.name
        ));
    }
    let Some(side) = cells.first().map(|c| c.side) else {
        return Err(format!(
            "foot `{}` (the end of the leg on hip `{}`) has no corner cells: it needs four, \
             `left_corner_0` .. `left_corner_3` or `right_corner_0` .. `right_corner_3`",
            end.name, hip.name
        ));
    };
    if let Some(other) = cells.iter().find(|c| c.side != side) {
        return Err(format!(
            "foot `{}` carries both `{}_corner_k` and `{}_corner_k` cells: one foot, one side",
            end.name,
            side_name(side),
            side_name(other.side)
        ));
    }
    let mut slots = [None; 4];
    for c in &cells {
        slots[c.k] = Some(c.origin);
    }
    let foot = parts::foot(end, slots, |k| format!("{}_corner_{k}", side_name(side)))?;
    for joint in &joints[1..] {
        checks::in_plane(joint)?;
    }
    let specs = [
        parts::joint(joints[0])?,
        parts::joint(joints[1])?,
        parts::joint(joints[2])?,
    ];
    let bodies = [
        parts::body(links[0])?,
        parts::body(links[1])?,
        parts::body(links[2])?,
    ];
    Ok(Walked {
        spec: BipedLegSpec {
            side,
            joints: specs,
            bodies,
            sole: foot.sole,
            ankle_height: foot.ankle_height,
            corners: foot.corners,
        },
        points,
    })
}

/// A corner cell as found: `<side>_corner_<k>` at `origin` on link `on`.
struct Cell {
    side: Side,
    k: usize,
    origin: [f64; 3],
    on: String,
}

/// A fixed child of `parent` (`body` names it in a point): a massless leaf, recorded as a
/// named point or (where `cells` is given: a leg's segment) a corner cell.
fn leaf(
    tree: &Tree<'_>,
    joint: &urdf_rs::Joint,
    parent: &urdf_rs::Link,
    body: usize,
    points: &mut Vec<NamedPoint>,
    cells: Option<&mut Vec<Cell>>,
) -> Result<(), String> {
    let child = tree.child(joint);
    fixed_leaf(tree, joint, child, parent)?;
    let offset = *joint.origin.xyz;
    if let Some(name) = child.name.strip_prefix("point_") {
        points.push(NamedPoint {
            name: name.to_string(),
            body,
            offset,
        });
    } else if child.name.contains("corner_") {
        let cell = cell(&child.name).ok_or_else(|| {
            format!(
                "`{}`: a biped's corner cells are `left_corner_0..3` and `right_corner_0..3`",
                child.name
            )
        })?;
        let Some(cells) = cells else {
            return Err(format!(
                "`{}` is on the pelvis `{}`: the cells are fixed children of a foot",
                child.name, parent.name
            ));
        };
        cells.push(Cell {
            side: cell.0,
            k: cell.1,
            origin: offset,
            on: parent.name.clone(),
        });
    }
    Ok(())
}

/// `left_corner_2` → `(Left, 2)`.
fn cell(name: &str) -> Option<(Side, usize)> {
    let (side, k) = name.split_once("_corner_")?;
    let side = match side {
        "left" => Side::Left,
        "right" => Side::Right,
        _ => return None,
    };
    let k = k.parse::<usize>().ok().filter(|k| *k < 4)?;
    Some((side, k))
}

/// `left` or `right`.
fn side_name(side: Side) -> &'static str {
    match side {
        Side::Left => "left",
        Side::Right => "right",
    }
}
