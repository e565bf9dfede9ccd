//! `models/biped.urdf` holds `zmp_core::biped::DESKTOP_BIPED`: the two cannot drift apart.
//! Read with urdf-rs directly (the loader takes one serial chain from one foot and does not
//! load the biped yet).

use zmp_core::biped::{BipedLeg, Body, DESKTOP_BIPED, Side};
use zmp_core::{Foot, Sagittal};

const URDF: &str = include_str!("../../models/biped.urdf");

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-12, "{what}: urdf {a} vs core {b}");
}

fn link<'a>(robot: &'a urdf_rs::Robot, name: &str) -> &'a urdf_rs::Link {
    robot
        .links
        .iter()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no link {name}"))
}

fn joint<'a>(robot: &'a urdf_rs::Robot, name: &str) -> &'a urdf_rs::Joint {
    robot
        .joints
        .iter()
        .find(|j| j.name == name)
        .unwrap_or_else(|| panic!("no joint {name}"))
}

/// A body's mass, `iyy` and COM `(x, z)` against the core's.
fn body(l: &urdf_rs::Link, b: &Body<f64>) {
    let i = &l.inertial;
    close(i.mass.value, b.mass, &format!("{} mass", l.name));
    close(i.inertia.iyy, b.inertia, &format!("{} iyy", l.name));
    close(i.origin.xyz[0], b.com.x, &format!("{} com x", l.name));
    close(i.origin.xyz[2], b.com.z, &format!("{} com z", l.name));
    close(i.origin.xyz[1], 0.0, &format!("{} com y", l.name));
}

fn origin(j: &urdf_rs::Joint, p: Sagittal<f64>) {
    close(j.origin.xyz[0], p.x, &format!("{} x", j.name));
    close(j.origin.xyz[2], p.z, &format!("{} z", j.name));
}

fn foot(robot: &urdf_rs::Robot, side: &str, leg: &BipedLeg<f64>) {
    let f: &Foot<f64> = &leg.foot;
    let l = link(robot, &format!("{side}_foot"));
    body(
        l,
        &Body {
            mass: f.mass,
            inertia: leg.foot_inertia,
            com: f.com,
        },
    );
    let sole = l
        .visual
        .iter()
        .find(|v| v.name.as_deref() == Some("sole"))
        .unwrap();
    let urdf_rs::Geometry::Box { size } = &sole.geometry else {
        panic!("sole is not a box")
    };
    let o = &sole.origin.xyz;
    close(o[0] - size[0] / 2.0, f.sole.heel, "heel");
    close(o[0] + size[0] / 2.0, f.sole.toe, "toe");
    close(o[1] - size[1] / 2.0, f.sole.right, "right");
    close(o[1] + size[1] / 2.0, f.sole.left, "left");
    close(o[2] - size[2] / 2.0, -f.ankle_height, "sole plane");
    for (k, c) in f.corners.iter().enumerate() {
        let j = joint(robot, &format!("{side}_corner_{k}_joint"));
        assert_eq!(j.parent.link, format!("{side}_foot"));
        close(j.origin.xyz[0], c.x, "corner x");
        close(j.origin.xyz[1], c.y, "corner y");
        close(j.origin.xyz[2], -f.ankle_height, "corner z");
    }
}

#[test]
fn the_biped_urdf_is_desktop_biped() {
    let robot = urdf_rs::read_from_string(URDF).unwrap();
    let b = &DESKTOP_BIPED;
    body(link(&robot, "pelvis"), &b.pelvis);
    let revolute: Vec<&str> = robot
        .joints
        .iter()
        .filter(|j| matches!(j.joint_type, urdf_rs::JointType::Revolute))
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(
        revolute,
        [
            "left_hip",
            "left_knee",
            "left_ankle",
            "right_hip",
            "right_knee",
            "right_ankle"
        ],
        "the encoder order"
    );
    for (side, name) in [(Side::Left, "left"), (Side::Right, "right")] {
        let leg = b.leg(side);
        let chain = [
            ("pelvis", "hip", "thigh", leg.hip),
            ("thigh", "knee", "shank", leg.knee),
            ("shank", "ankle", "foot", leg.ankle),
        ];
        for (parent, j, child, at) in chain {
            let jt = joint(&robot, &format!("{name}_{j}"));
            let p = if parent == "pelvis" {
                parent.to_string()
            } else {
                format!("{name}_{parent}")
            };
            assert_eq!(jt.parent.link, p);
            assert_eq!(jt.child.link, format!("{name}_{child}"));
            assert_eq!(*jt.axis.xyz, [0.0, 1.0, 0.0]);
            origin(jt, at);
        }
        body(link(&robot, &format!("{name}_thigh")), &leg.thigh);
        body(link(&robot, &format!("{name}_shank")), &leg.shank);
        foot(&robot, name, leg);
        // The legs side by side: the hips' y is the only lateral offset.
        let y = joint(&robot, &format!("{name}_hip")).origin.xyz[1];
        assert_eq!(y, if side == Side::Left { 0.06 } else { -0.06 });
    }
    let mass: f64 = robot.links.iter().map(|l| l.inertial.mass.value).sum();
    close(mass, b.total_mass(), "total mass");
    // Every inertia is its box's, I_yy = m (x² + z²) / 12 (to the file's six digits).
    for l in robot.links.iter().filter(|l| l.inertial.mass.value > 0.0) {
        let v = l
            .visual
            .iter()
            .find(|v| matches!(v.geometry, urdf_rs::Geometry::Box { .. }));
        let Some(urdf_rs::Geometry::Box { size }) = v.map(|v| &v.geometry) else {
            continue;
        };
        // A foot's inertia is its 20 mm plate's, not its 4 mm sole's.
        let z = if l.name.ends_with("_foot") {
            0.02
        } else {
            size[2]
        };
        let iyy = l.inertial.mass.value * (size[0] * size[0] + z * z) / 12.0;
        assert!(
            (l.inertial.inertia.iyy - iyy).abs() < 1e-5 * iyy,
            "{}",
            l.name
        );
    }
}
