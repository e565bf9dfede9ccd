//! The pieces every model is made of, read from URDF elements the same way for the serial
//! chain ([`super::RobotModel`]) and the biped ([`super::BipedModel`]): a body's mass
//! properties, an actuated joint, and a foot's sole and corner cells.

use zmp_core::{Sole, SolePoint};

use super::checks;
use super::{BodySpec, JointSpec};

/// The mass properties of `link`, checked to lie in the x–z plane ([`checks::planar_body`]).
pub(crate) fn body(link: &urdf_rs::Link) -> Result<BodySpec, String> {
    checks::planar_body(link)?;
    let inertial = &link.inertial;
    let i = &inertial.inertia;
    Ok(BodySpec {
        name: link.name.clone(),
        mass: inertial.mass.value,
        com: *inertial.origin.xyz,
        inertia: [
            [i.ixx, i.ixy, i.ixz],
            [i.ixy, i.iyy, i.iyz],
            [i.ixz, i.iyz, i.izz],
        ],
    })
}

/// The spec of an actuated `joint`, checked ([`checks::actuated`]).
pub(crate) fn joint(joint: &urdf_rs::Joint) -> Result<JointSpec, String> {
    let limits = checks::actuated(joint)?;
    let dynamics = joint.dynamics.clone().unwrap_or_default();
    Ok(JointSpec {
        name: joint.name.clone(),
        origin: *joint.origin.xyz,
        limits,
        effort: joint.limit.effort,
        damping: dynamics.damping,
        friction: dynamics.friction,
    })
}

/// `joint` is actuated (revolute or continuous), fixed, or refused.
pub(crate) fn is_actuated(joint: &urdf_rs::Joint) -> Result<bool, String> {
    match joint.joint_type {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => Ok(true),
        urdf_rs::JointType::Fixed => Ok(false),
        _ => Err(format!(
            "joint `{}`: only revolute, continuous and fixed joints are supported",
            joint.name
        )),
    }
}

/// A foot's contact geometry in its own (ankle) frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FootGeometry {
    /// The sole rectangle.
    pub sole: Sole<f64>,
    /// Ankle height `h` above the sole plane, m.
    pub ankle_height: f64,
    /// The corner cells `(x, y)` on the sole plane, in the order of the readings.
    pub corners: [SolePoint<f64>; 4],
}

/// The sole of foot `link` (its `<visual name="sole">` box) and its corner cells (`corners`,
/// the origins of the cells' fixed joints, `None` where a cell is missing; `cell_name(k)`
/// names cell `k` in errors): the cells on one plane `z = -h`, the bottom of the box on it.
pub(crate) fn foot(
    link: &urdf_rs::Link,
    corners: [Option<[f64; 3]>; 4],
    cell_name: impl Fn(usize) -> String,
) -> Result<FootGeometry, String> {
    let foot = &link.name;
    let mut corners3 = [[0.0; 3]; 4];
    for (k, slot) in corners.iter().enumerate() {
        corners3[k] = slot.ok_or_else(|| {
            format!(
                "foot `{foot}`: corner sensor link `{}` is missing",
                cell_name(k)
            )
        })?;
    }
    let ankle_height = -corners3[0][2];
    if corners3
        .iter()
        .any(|c| (c[2] + ankle_height).abs() > checks::LENGTH_TOLERANCE)
    {
        return Err(format!(
            "foot `{foot}`: the corner sensors must lie on one plane z = -h"
        ));
    }
    let sole = link
        .visual
        .iter()
        .find(|v| v.name.as_deref() == Some("sole"))
        .ok_or_else(|| format!("link `{foot}` (the foot) has no <visual name=\"sole\"> box"))?;
    let urdf_rs::Geometry::Box { size } = &sole.geometry else {
        return Err(format!("foot `{foot}`: the sole visual must be a box"));
    };
    let (o, s) = (*sole.origin.xyz, **size);
    checks::unrotated(
        &format!("link `{foot}`: the sole <visual> <origin>"),
        &sole.origin,
    )?;
    checks::finite(&format!("foot `{foot}`: the sole box size"), &s)?;
    if s.iter().any(|v| *v <= 0.0) {
        return Err(format!(
            "foot `{foot}`: the sole box size must be > 0 (got {s:?})"
        ));
    }
    if ((o[2] - 0.5 * s[2]) + ankle_height).abs() > checks::LENGTH_TOLERANCE {
        return Err(format!(
            "foot `{foot}`: the bottom of the sole box is not on the corner sensors' plane"
        ));
    }
    Ok(FootGeometry {
        sole: Sole {
            heel: o[0] - 0.5 * s[0],
            toe: o[0] + 0.5 * s[0],
            right: o[1] - 0.5 * s[1],
            left: o[1] + 0.5 * s[1],
        },
        ankle_height,
        corners: corners3.map(|c| SolePoint::new(c[0], c[1])),
    })
}
