//! The values of a URDF the loader refuses: what is not physical, and what the planar model
//! cannot represent. Each check names the link or joint and says what it found.
//!
//! **Physical.** Masses finite and `>= 0`; every length and angle finite; an inertia tensor
//! finite with its moments satisfying the triangle inequality (below); revolute limits finite
//! with `lower < upper`; `<limit effort>` and `<dynamics damping friction>` finite and `>= 0`.
//!
//! **Planar.** zmp-core's chain lives in the x–z plane and turns about +y, while rapier
//! simulates the bodies in 3-D from the same numbers: anything off the plane would make the
//! two disagree without a word. So every revolute axis is +y, every joint origin and inertial
//! frame unrotated, every body's COM at `y = 0` and its inertia free of the products `ixy`,
//! `iyz` (so +y is a principal axis and a turn about it stays in the plane), every revolute
//! joint origin at `y = 0` but a biped's hips (their y sets the legs side by side and enters
//! no planar chain). The corner sensors and named points may lie off the plane (they are
//! points on a rigid body). Each "= 0" holds within a tolerance: [`LENGTH_TOLERANCE`],
//! [`ANGLE_TOLERANCE`], [`INERTIA_TOLERANCE`].

/// Tolerance of a length that must be 0 (m), e.g. the y of a COM.
pub const LENGTH_TOLERANCE: f64 = 1e-9;

/// Tolerance of an angle that must be 0 (rad), and of each component of a unit joint axis.
pub const ANGLE_TOLERANCE: f64 = 1e-9;

/// Tolerance of the inertia checks, relative to the tensor's trace (products of inertia that
/// must be 0, and the triangle inequality).
pub const INERTIA_TOLERANCE: f64 = 1e-9;

/// Every link ([`link`]) and every joint ([`joint`]) of `robot`.
pub(crate) fn all(robot: &urdf_rs::Robot) -> Result<(), String> {
    for l in &robot.links {
        link(l)?;
    }
    for j in &robot.joints {
        joint(j)?;
    }
    Ok(())
}

/// `values` are all finite, or an error naming `what`.
pub(crate) fn finite(what: &str, values: &[f64]) -> Result<(), String> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(format!("{what} must be finite (got {values:?})"))
    }
}

/// `value` is finite and `>= 0`, or an error naming `what`.
fn non_negative(what: &str, value: f64) -> Result<(), String> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(format!("{what} must be finite and >= 0 (got {value})"))
    }
}

/// An origin (`<origin xyz rpy>`) with finite numbers and no rotation.
pub(crate) fn unrotated(what: &str, pose: &urdf_rs::Pose) -> Result<(), String> {
    finite(&format!("{what} xyz"), &pose.xyz[..])?;
    finite(&format!("{what} rpy"), &pose.rpy[..])?;
    if pose.rpy.iter().any(|a| a.abs() > ANGLE_TOLERANCE) {
        return Err(format!(
            "{what} rpy must be 0 (got {:?}): a rotated frame is not in the planar model",
            *pose.rpy
        ));
    }
    Ok(())
}

/// The mass properties of every link: physical, and in the plane.
///
/// An inertia tensor about the COM is `I = ∫ (|r|² E − r rᵀ) dm`, so `tr I = 2 ∫ |r|² dm`
/// and the second-moment matrix `S = ∫ r rᵀ dm = ½ tr(I) E − I` is positive semidefinite;
/// conversely any such `S` is realised by point masses on its eigenvectors. The tensor is
/// therefore physical exactly when `S` is PSD: in principal moments, `I₁ ≤ I₂ + I₃` and its
/// permutations (the triangle inequality), which also makes `I` itself PSD. PSD is checked
/// by Sylvester's criterion on all seven principal minors of `S` (each `>= −tol trⁿ` for an
/// n×n minor).
pub(crate) fn link(link: &urdf_rs::Link) -> Result<(), String> {
    let name = &link.name;
    let inertial = &link.inertial;
    non_negative(&format!("link `{name}`: <mass value>"), inertial.mass.value)?;
    unrotated(
        &format!("link `{name}`: <inertial> <origin>"),
        &inertial.origin,
    )?;
    let i = &inertial.inertia;
    let what = format!("link `{name}`: <inertia>");
    finite(&what, &[i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz])?;
    for (key, v) in [("ixx", i.ixx), ("iyy", i.iyy), ("izz", i.izz)] {
        if v < 0.0 {
            return Err(format!("{what} {key} is negative ({v} kg m^2)"));
        }
    }
    let trace = i.ixx + i.iyy + i.izz;
    let half = 0.5 * trace;
    // S = ½ tr(I) E − I.
    let s = [
        [half - i.ixx, -i.ixy, -i.ixz],
        [-i.ixy, half - i.iyy, -i.iyz],
        [-i.ixz, -i.iyz, half - i.izz],
    ];
    let minor2 = |a: usize, b: usize| s[a][a] * s[b][b] - s[a][b] * s[b][a];
    let det = s[0][0] * minor2(1, 2) - s[0][1] * (s[1][0] * s[2][2] - s[1][2] * s[2][0])
        + s[0][2] * (s[1][0] * s[2][1] - s[1][1] * s[2][0]);
    let tol = INERTIA_TOLERANCE;
    let physical = (0..3).all(|k| s[k][k] >= -tol * trace)
        && [(0, 1), (0, 2), (1, 2)]
            .iter()
            .all(|&(a, b)| minor2(a, b) >= -tol * trace * trace)
        && det >= -tol * trace * trace * trace;
    if !physical {
        return Err(format!(
            "{what} is not physical: its principal moments break the triangle inequality \
             (each must be at most the sum of the other two; got ixx={}, iyy={}, izz={}, \
             ixy={}, ixz={}, iyz={} kg m^2)",
            i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz
        ));
    }
    Ok(())
}

/// A body of the chain (the foot or a link on a revolute joint) lies in the x–z plane: COM at
/// `y = 0`, +y a principal axis.
pub(crate) fn planar_body(link: &urdf_rs::Link) -> Result<(), String> {
    let name = &link.name;
    let y = link.inertial.origin.xyz[1];
    if y.abs() > LENGTH_TOLERANCE {
        return Err(format!(
            "link `{name}`: the COM (<inertial> <origin>) has y = {y} m: the planar model \
             needs y = 0 (within {LENGTH_TOLERANCE} m)"
        ));
    }
    let i = &link.inertial.inertia;
    let tol = INERTIA_TOLERANCE * (i.ixx + i.iyy + i.izz);
    if i.ixy.abs() > tol || i.iyz.abs() > tol {
        return Err(format!(
            "link `{name}`: <inertia> has ixy = {}, iyz = {} kg m^2: the planar model needs \
             0 (+y a principal axis, within {INERTIA_TOLERANCE} of the trace)",
            i.ixy, i.iyz
        ));
    }
    Ok(())
}

/// Any joint: a finite, unrotated origin.
pub(crate) fn joint(joint: &urdf_rs::Joint) -> Result<(), String> {
    unrotated(&format!("joint `{}`: <origin>", joint.name), &joint.origin)
}

/// An actuated joint's origin lies in the plane: `y = 0`. (A biped's hips are the one
/// exception: their y places the legs side by side and enters no planar chain.)
pub(crate) fn in_plane(joint: &urdf_rs::Joint) -> Result<(), String> {
    let y = joint.origin.xyz[1];
    if y.abs() > LENGTH_TOLERANCE {
        return Err(format!(
            "joint `{}`: <origin> has y = {y} m: the planar model needs y = 0 (within \
             {LENGTH_TOLERANCE} m)",
            joint.name
        ));
    }
    Ok(())
}

/// A revolute or continuous joint: about +y, physical limits, effort and friction (its
/// origin's y is checked by [`in_plane`]). Returns the position limits (`None` for a
/// continuous joint).
pub(crate) fn actuated(joint: &urdf_rs::Joint) -> Result<Option<[f64; 2]>, String> {
    let name = &joint.name;
    let axis = *joint.axis.xyz;
    finite(&format!("joint `{name}`: <axis xyz>"), &axis)?;
    if axis[0].abs() > ANGLE_TOLERANCE
        || axis[2].abs() > ANGLE_TOLERANCE
        || (axis[1] - 1.0).abs() > ANGLE_TOLERANCE
    {
        return Err(format!(
            "joint `{name}`: the axis must be `0 1 0` (+y), not {axis:?}"
        ));
    }
    let limit = &joint.limit;
    non_negative(&format!("joint `{name}`: <limit effort>"), limit.effort)?;
    if let Some(d) = &joint.dynamics {
        non_negative(&format!("joint `{name}`: <dynamics damping>"), d.damping)?;
        non_negative(&format!("joint `{name}`: <dynamics friction>"), d.friction)?;
    }
    if !matches!(joint.joint_type, urdf_rs::JointType::Revolute) {
        return Ok(None);
    }
    let (lower, upper) = (limit.lower, limit.upper);
    if !(lower.is_finite() && upper.is_finite() && lower < upper) {
        return Err(format!(
            "joint `{name}`: <limit lower upper> must be finite with lower < upper (got \
             lower = {lower}, upper = {upper} rad; a joint without limits is `continuous`)"
        ));
    }
    Ok(Some([lower, upper]))
}
