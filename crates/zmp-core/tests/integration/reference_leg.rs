//! The desktop leg (`zmp_core::reference::DESKTOP_LEG`) against the figures its
//! documentation and `models/leg.urdf` give, and against the geometry a real foot has: its
//! COM inside the foot, the corner sensors a rectangle symmetric about the sole's centre line.

use zmp_core::{JointState, forward_kinematics, momentum, reference::DESKTOP_LEG};

/// Masses 0.25 + 0.35 + 0.45 = 1.05 kg; a 160 × 80 mm sole from heel -0.05 to toe 0.11 and
/// y = ±0.04; the ankle 40 mm up; the knee 0.16 m up the shank; and a valid model.
#[test]
fn the_documented_figures() {
    let leg = DESKTOP_LEG;
    assert_eq!(leg.validate(), Ok(()));
    assert!((leg.total_mass() - 1.05).abs() < 1e-12);
    let sole = leg.foot.sole;
    assert!((sole.length() - 0.16).abs() < 1e-12 && (sole.width() - 0.08).abs() < 1e-12);
    assert_eq!(
        (sole.heel, sole.toe, sole.right, sole.left),
        (-0.05, 0.11, -0.04, 0.04)
    );
    assert_eq!(leg.foot.ankle_height, 0.04);
    assert_eq!((leg.links[1].joint.x, leg.links[1].joint.z), (0.0, 0.16));
}

/// The foot's COM lies in the foot: over the sole in x and between the sole plane `z = -h`
/// and the ankle axis `z = 0`; the four corner sensors are the corners of a rectangle
/// centred on `y = 0` (two at the heel, two at the toe, mirrored left and right), inside the
/// sole.
#[test]
fn foot_geometry_is_physical() {
    let foot = DESKTOP_LEG.foot;
    assert!(
        foot.sole.heel < foot.com.x && foot.com.x < foot.sole.toe,
        "{:?}",
        foot.com
    );
    assert!(
        -foot.ankle_height < foot.com.z && foot.com.z < 0.0,
        "{:?}",
        foot.com
    );
    let c = foot.corners;
    for (a, b) in [(0, 1), (2, 3)] {
        assert_eq!(c[a].x, c[b].x, "corners {a} and {b} at one x");
        assert_eq!(c[a].y, -c[b].y, "corners {a} and {b} mirrored in y");
        assert!(c[a].y > 0.0, "corner {a} on the left");
    }
    assert!(
        c[0].x < 0.0 && c[2].x > c[0].x,
        "heel pair behind the toe pair"
    );
}

/// Standing straight, the COM height is the mass-weighted mean of the documented COM
/// heights: `(0.25 (-0.03) + 0.35 (0.08) + 0.45 (0.16 + 0.10)) / 1.05`, and its x that of
/// the foot's COM alone (the links' COMs are on the vertical through the ankle).
#[test]
fn upright_com_from_the_documented_parts() {
    let leg = DESKTOP_LEG;
    let state = forward_kinematics(&leg, &JointState::at_rest([0.0, 0.0]));
    let com = momentum::center_of_mass(&leg, &state);
    let z = (0.25 * -0.03 + 0.35 * 0.08 + 0.45 * (0.16 + 0.10)) / 1.05;
    assert!((com.z - z).abs() < 1e-12, "{} vs {z}", com.z);
    assert!((com.x - 0.25 * 0.03 / 1.05).abs() < 1e-12, "{}", com.x);
}
