//! The URDF loader: the leg gives exactly zmp-core's reference chain.

use crate::common;

use zmp_core::reference::{DESKTOP_LEG, DESKTOP_LEG_FRICTION};
use zmp_sim::{RobotModel, SimError};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12
}

#[test]
fn leg_urdf_is_the_desktop_leg() {
    let model = RobotModel::load(common::models().join("leg.urdf")).unwrap();
    let chain = model.chain::<2>(9.81).unwrap();
    let r = &DESKTOP_LEG;
    let f = (&chain.foot, &r.foot);
    assert!(close(chain.gravity, r.gravity));
    assert!(close(f.0.mass, f.1.mass));
    assert!(close(f.0.com.x, f.1.com.x) && close(f.0.com.z, f.1.com.z));
    assert!(close(f.0.ankle_height, f.1.ankle_height));
    for (a, b) in [
        (f.0.sole.heel, f.1.sole.heel),
        (f.0.sole.toe, f.1.sole.toe),
        (f.0.sole.right, f.1.sole.right),
        (f.0.sole.left, f.1.sole.left),
    ] {
        assert!(close(a, b), "sole {a} vs {b}");
    }
    for (a, b) in f.0.corners.iter().zip(&f.1.corners) {
        assert!(close(a.x, b.x) && close(a.y, b.y), "corner {a:?} vs {b:?}");
    }
    for (a, b) in chain.links.iter().zip(&r.links) {
        assert!(close(a.mass, b.mass));
        assert!(close(a.inertia, b.inertia));
        assert!(close(a.com.x, b.com.x) && close(a.com.z, b.com.z));
        assert!(close(a.joint.x, b.joint.x) && close(a.joint.z, b.joint.z));
    }
    assert_eq!(model.joints[0].name, "ankle");
    assert_eq!(model.joints[1].name, "knee");
    for (j, joint) in model.joints.iter().enumerate() {
        assert!(
            close(joint.friction, DESKTOP_LEG_FRICTION.coulomb[j]),
            "{}",
            joint.name
        );
        assert!(
            close(joint.damping, DESKTOP_LEG_FRICTION.viscous[j]),
            "{}",
            joint.name
        );
    }
    for p in ["A", "B", "C"] {
        let point = model.point(p).unwrap();
        assert_eq!(point.body, 2, "point {p} is on the upper link");
    }
    assert!(model.point("point_A").is_ok());
}

#[test]
fn pendulum_urdf_has_ankle_height_zero() {
    let model = RobotModel::load(common::models().join("pendulum.urdf")).unwrap();
    let chain = model.chain::<1>(9.81).unwrap();
    assert_eq!(chain.foot.ankle_height, 0.0);
    assert!(chain.links[0].mass > 0.0);
    assert!(model.chain::<2>(9.81).is_err(), "one joint only");
}

const TINY: &str = r#"<robot name="t">
  <link name="foot"><inertial><origin xyz="0 0 -0.01"/><mass value="MASS"/>
    <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
    <visual name="sole"><origin xyz="0 0 -0.019"/><geometry><box size="0.1 0.06 0.002"/></geometry></visual>
  </link>
  <link name="corner_0"/><link name="corner_1"/><link name="corner_2"/><link name="corner_3"/>
  <joint name="c0" type="fixed"><parent link="foot"/><child link="corner_0"/><origin xyz="-0.04 0.02 -0.02"/></joint>
  <joint name="c1" type="fixed"><parent link="foot"/><child link="corner_1"/><origin xyz="-0.04 -0.02 -0.02"/></joint>
  <joint name="c2" type="fixed"><parent link="foot"/><child link="corner_2"/><origin xyz="0.04 0.02 -0.02"/></joint>
  <joint name="c3" type="fixed"><parent link="foot"/><child link="corner_3"/><origin xyz="0.04 -0.02 -0.02"/></joint>
  <link name="rod"><inertial><origin xyz="0 0 0.1"/><mass value="0.5"/>
    <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="ankle" type="revolute"><parent link="foot"/><child link="rod"/><axis xyz="AXIS"/>
    <limit lower="-1" upper="1" effort="2" velocity="5"/></joint>
</robot>"#;

fn tiny(mass: &str, axis: &str) -> String {
    TINY.replace("MASS", mass).replace("AXIS", axis)
}

#[test]
fn a_valid_small_model_loads() {
    let model = RobotModel::from_urdf_str(&tiny("0.2", "0 1 0"), "tiny.urdf").unwrap();
    let chain = model.chain::<1>(9.81).unwrap();
    assert!((chain.foot.ankle_height - 0.02).abs() < 1e-15);
    assert!((chain.foot.sole.toe - 0.05).abs() < 1e-15);
}

#[test]
fn negative_mass_is_named() {
    let err = RobotModel::from_urdf_str(&tiny("-0.2", "0 1 0"), "tiny.urdf").unwrap_err();
    assert!(matches!(err, SimError::Model { .. }), "{err}");
    assert_eq!(
        err.to_string(),
        "model tiny.urdf: link `foot`: <mass value> must be finite and >= 0 (got -0.2)"
    );
}

#[test]
fn a_joint_not_about_y_is_refused() {
    let err = RobotModel::from_urdf_str(&tiny("0.2", "1 0 0"), "tiny.urdf").unwrap_err();
    assert!(matches!(err, SimError::Model { .. }), "{err}");
    assert!(err.to_string().contains("ankle"), "{err}");
}

#[test]
fn garbage_is_a_parse_error() {
    let err = RobotModel::from_urdf_str("<robot", "bad.urdf").unwrap_err();
    assert!(matches!(err, SimError::Urdf { .. }), "{err}");
}
