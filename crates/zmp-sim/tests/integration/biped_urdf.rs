//! The biped loader (`zmp_sim::model::BipedModel`): `models/biped.urdf` loads as
//! `zmp_core::biped::DESKTOP_BIPED` (the two cannot drift apart), legs of different lengths
//! load, and a broken biped is refused naming the element at fault.

use zmp_core::biped::{Biped, Body, DESKTOP_BIPED, Side};
use zmp_core::{Foot, Sagittal};
use zmp_sim::SimError;
use zmp_sim::model::{BipedModel, RobotModel};

const URDF: &str = include_str!("../../models/biped.urdf");

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-12, "{what}: loaded {a} vs core {b}");
}

fn point(a: Sagittal<f64>, b: Sagittal<f64>, what: &str) {
    close(a.x, b.x, &format!("{what} x"));
    close(a.z, b.z, &format!("{what} z"));
}

fn body(a: &Body<f64>, b: &Body<f64>, what: &str) {
    close(a.mass, b.mass, &format!("{what} mass"));
    close(a.inertia, b.inertia, &format!("{what} inertia"));
    point(a.com, b.com, &format!("{what} com"));
}

fn foot(a: &Foot<f64>, b: &Foot<f64>, what: &str) {
    close(a.mass, b.mass, &format!("{what} mass"));
    point(a.com, b.com, &format!("{what} com"));
    close(a.ankle_height, b.ankle_height, &format!("{what} h"));
    let (sa, sb) = (a.sole, b.sole);
    for (x, y, edge) in [
        (sa.heel, sb.heel, "heel"),
        (sa.toe, sb.toe, "toe"),
        (sa.left, sb.left, "left"),
        (sa.right, sb.right, "right"),
    ] {
        close(x, y, &format!("{what} sole {edge}"));
    }
    for (k, (p, q)) in a.corners.iter().zip(&b.corners).enumerate() {
        close(p.x, q.x, &format!("{what} corner {k} x"));
        close(p.y, q.y, &format!("{what} corner {k} y"));
    }
}

/// Every number of two bipeds, to 1e-12.
fn same_biped(a: &Biped<f64>, b: &Biped<f64>) {
    close(a.gravity, b.gravity, "gravity");
    body(&a.pelvis, &b.pelvis, "pelvis");
    for side in Side::BOTH {
        let (p, q) = (a.leg(side), b.leg(side));
        let s = format!("{side:?}");
        point(p.hip, q.hip, &format!("{s} hip"));
        body(&p.thigh, &q.thigh, &format!("{s} thigh"));
        point(p.knee, q.knee, &format!("{s} knee"));
        body(&p.shank, &q.shank, &format!("{s} shank"));
        point(p.ankle, q.ankle, &format!("{s} ankle"));
        foot(&p.foot, &q.foot, &format!("{s} foot"));
        close(p.foot_inertia, q.foot_inertia, &format!("{s} foot inertia"));
    }
}

fn load(text: &str) -> Result<BipedModel, SimError> {
    BipedModel::from_urdf_str(text, "biped.urdf")
}

/// The model error of `text`, which must contain every one of `parts`.
fn refused(text: &str, parts: &[&str]) {
    let err = load(text).expect_err("the broken biped loaded");
    assert!(matches!(err, SimError::Model { .. }), "{err}");
    let message = err.to_string();
    for part in parts {
        assert!(message.contains(part), "`{part}` not in: {message}");
    }
}

/// `text` without the element starting at `open` (up to its `close`, both included).
fn without(text: &str, open: &str, close: &str) -> String {
    let a = text
        .find(open)
        .unwrap_or_else(|| panic!("no `{open}` in the URDF"));
    let b = a + text[a..].find(close).unwrap() + close.len();
    format!("{}{}", &text[..a], &text[b..])
}

/// `text` without the link and the fixed joint of corner cell `name`.
fn without_cell(text: &str, name: &str) -> String {
    let text = without(text, &format!("<link name=\"{name}\"/>"), "/>");
    without(&text, &format!("<joint name=\"{name}_joint\""), "</joint>")
}

#[test]
fn the_biped_urdf_is_desktop_biped() {
    let model = BipedModel::load("builtin:biped").unwrap();
    assert_eq!(model.name, "desktop_biped");
    same_biped(&model.biped(9.81).unwrap(), &DESKTOP_BIPED);
    assert_eq!(
        model.joint_names(),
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
    for side in Side::BOTH {
        let leg = model.leg(side);
        assert_eq!(leg.side, side);
        // The legs side by side: the hips' y is the only lateral offset.
        let y = leg.joints[0].origin[1];
        assert_eq!(y, if side == Side::Left { 0.06 } else { -0.06 });
        for j in &leg.joints {
            assert_eq!(j.effort, 2.0, "{}", j.name);
        }
    }
    let points: Vec<(&str, usize)> = model
        .points
        .iter()
        .map(|p| (p.name.as_str(), p.body))
        .collect();
    assert_eq!(points, [("A", 0), ("B", 0), ("C", 0)]);

    // Every inertia is its box's, I_yy = m (x² + z²) / 12 (to the file's six digits).
    let robot = urdf_rs::read_from_string(URDF).unwrap();
    let mass: f64 = robot.links.iter().map(|l| l.inertial.mass.value).sum();
    close(mass, DESKTOP_BIPED.total_mass(), "total mass");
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

#[test]
fn a_scenario_on_the_biped_is_refused_not_run() {
    for err in [
        RobotModel::load("builtin:biped").unwrap_err(),
        zmp_sim::builtin::resolve("builtin:biped".as_ref(), None).unwrap_err(),
    ] {
        assert!(matches!(err, SimError::Model { .. }), "{err}");
        let message = err.to_string();
        assert!(
            message.contains("robot `desktop_biped` is a biped")
                && message.contains("not simulated yet"),
            "{message}"
        );
    }
    // A root with two chains that is not a biped keeps the serial chain's error.
    let two_hips = without(URDF, "<joint name=\"right_ankle\"", "</joint>");
    let err = RobotModel::from_urdf_str(&two_hips, "x.urdf").unwrap_err();
    assert!(!err.to_string().contains("is a biped"), "{err}");
}

#[test]
fn legs_of_different_lengths_load() {
    let knee = "<parent link=\"right_thigh\"/><child link=\"right_shank\"/>\n    \
                <origin xyz=\"0 0 -0.16\"";
    assert!(URDF.contains(knee));
    let longer = knee.replace("-0.16", "-0.19");
    let text = URDF.replace(knee, &longer);
    let biped = load(&text).unwrap().biped(9.81).unwrap();
    close(biped.leg(Side::Right).knee.z, -0.19, "right knee");
    close(biped.leg(Side::Left).knee.z, -0.16, "left knee");
    // The two stance chains see the same robot: the same total mass from either foot.
    for side in Side::BOTH {
        let chain = biped.stance_chain(side);
        let m = chain.foot.mass + chain.links.iter().map(|l| l.mass).sum::<f64>();
        close(m, biped.total_mass(), "mass of a stance chain");
    }
}

#[test]
fn the_legs_order_in_the_file_does_not_matter() {
    // The right leg first: the loader sorts the legs by their cells, not their order.
    let left = &URDF[URDF.find("<!-- Left leg").unwrap()..URDF.find("<!-- Right leg").unwrap()];
    let text = URDF
        .replace(left, "")
        .replace("</robot>", &format!("{left}</robot>"));
    let model = load(&text).unwrap();
    assert_eq!(model.joint_names()[0], "left_hip");
    same_biped(&model.biped(9.81).unwrap(), &DESKTOP_BIPED);
}

#[test]
fn a_missing_foot_is_named() {
    let mut text = without(URDF, "<joint name=\"right_ankle\"", "</joint>");
    text = without(&text, "<link name=\"right_foot\"", "</link>");
    for k in 0..4 {
        text = without_cell(&text, &format!("right_corner_{k}"));
    }
    refused(
        &text,
        &[
            "the leg on hip `right_hip` ends at link `right_shank` after 2 joint(s)",
            "the ankle joint and the foot are missing",
        ],
    );
}

#[test]
fn a_foot_without_its_cells_is_named() {
    let text = without_cell(URDF, "left_corner_2");
    refused(
        &text,
        &["foot `left_foot`: corner sensor link `left_corner_2` is missing"],
    );
    let mut text = URDF.to_string();
    for k in 0..4 {
        text = without_cell(&text, &format!("left_corner_{k}"));
    }
    refused(
        &text,
        &["foot `left_foot` (the end of the leg on hip `left_hip`) has no corner cells"],
    );
}

#[test]
fn two_roots_and_a_missing_joint_are_named() {
    let stray = "<link name=\"stray\"><inertial><mass value=\"0.1\"/>\
                 <inertia ixx=\"1e-5\" ixy=\"0\" ixz=\"0\" iyy=\"1e-5\" iyz=\"0\" izz=\"1e-5\"/>\
                 </inertial></link></robot>";
    refused(
        &URDF.replace("</robot>", stray),
        &["2 root links (`pelvis`, `stray`)"],
    );
    // Without the knee joint the shank hangs from nothing: a second root, named.
    refused(
        &without(URDF, "<joint name=\"left_knee\"", "</joint>"),
        &["2 root links (`pelvis`, `left_shank`)"],
    );
}

#[test]
fn a_left_leg_to_the_right_is_named() {
    let text = URDF.replace("<origin xyz=\"0 0.06 0\"", "<origin xyz=\"0 -0.07 0\"");
    refused(
        &text,
        &["the left leg's hip `left_hip` is at y = -0.07 m, not to the left (+y)"],
    );
}
