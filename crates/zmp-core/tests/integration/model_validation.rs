//! The model's checks and measures (`zmp_core::model`): every `ModelError` from a valid chain
//! changed in one parameter, the boundaries that are still physical (zero inertia, zero
//! ankle height, a corner on the sole's edge, tiny positive masses and gravity), the sole's
//! length, width and edge distance, the total mass and the precision cast.

use crate::offset_chain;
use offset_chain::offset_chain;
use zmp_core::{Chain, ModelError, SolePoint};

/// One change to the model.
type Edit<'a> = &'a dyn Fn(&mut Chain<f64, 3>);

/// `validate` of `chain` after `edit`.
fn check(edit: impl Fn(&mut Chain<f64, 3>)) -> Result<(), ModelError> {
    let mut c = offset_chain();
    edit(&mut c);
    c.validate()
}

/// Each parameter that is NaN or infinite is `NotFinite`, whichever of the model's 35
/// numbers it is (gravity, foot, sole, corners, each link's six).
#[test]
fn every_non_finite_parameter_is_refused() {
    assert_eq!(offset_chain().validate(), Ok(()));
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let edits: [Edit; 13] = [
            &|c| c.gravity = bad,
            &|c| c.foot.mass = bad,
            &|c| c.foot.com.x = bad,
            &|c| c.foot.com.z = bad,
            &|c| c.foot.ankle_height = bad,
            &|c| c.foot.sole.heel = bad,
            &|c| c.foot.sole.toe = bad,
            &|c| c.foot.sole.right = bad,
            &|c| c.foot.sole.left = bad,
            &|c| c.foot.corners[2].x = bad,
            &|c| c.foot.corners[1].y = bad,
            &|c| c.links[2].com.x = bad,
            &|c| c.links[1].joint.z = bad,
        ];
        for (k, edit) in edits.iter().enumerate() {
            assert_eq!(check(edit), Err(ModelError::NotFinite), "edit {k} = {bad}");
        }
        for i in 0..3 {
            for field in 0..6 {
                let r = check(|c| {
                    let l = &mut c.links[i];
                    *[
                        &mut l.mass,
                        &mut l.inertia,
                        &mut l.com.x,
                        &mut l.com.z,
                        &mut l.joint.x,
                        &mut l.joint.z,
                    ][field] = bad;
                });
                assert_eq!(r, Err(ModelError::NotFinite), "link {i} field {field}");
            }
        }
    }
}

/// Masses and gravity must be positive (any positive value, however small, is accepted);
/// inertia may be zero (a point mass) but not negative; errors name the link in the
/// paper's numbering (0 = foot, `links[i]` = i + 1).
#[test]
fn masses_inertias_and_gravity() {
    assert_eq!(
        check(|c| c.gravity = 0.0),
        Err(ModelError::NonPositiveGravity)
    );
    assert_eq!(
        check(|c| c.gravity = -9.81),
        Err(ModelError::NonPositiveGravity)
    );
    assert_eq!(check(|c| c.gravity = 1e-9), Ok(()));
    assert_eq!(
        check(|c| c.foot.mass = 0.0),
        Err(ModelError::NonPositiveMass { link: 0 })
    );
    assert_eq!(check(|c| c.foot.mass = 1e-9), Ok(()));
    for i in 0..3 {
        assert_eq!(
            check(|c| c.links[i].mass = 0.0),
            Err(ModelError::NonPositiveMass { link: i + 1 })
        );
        assert_eq!(
            check(|c| c.links[i].mass = -1.0),
            Err(ModelError::NonPositiveMass { link: i + 1 })
        );
        assert_eq!(check(|c| c.links[i].mass = 1e-9), Ok(()));
        assert_eq!(
            check(|c| c.links[i].inertia = -1e-9),
            Err(ModelError::NegativeInertia { link: i + 1 })
        );
        assert_eq!(check(|c| c.links[i].inertia = 0.0), Ok(()));
    }
}

/// The first joint must be the ankle `(0, 0)` in x *and* z; later joints may be anywhere;
/// the ankle height may be zero but not negative.
#[test]
fn joints_and_ankle_height() {
    for (x, z) in [(0.01, 0.0), (0.0, 0.01), (-0.02, 0.03)] {
        assert_eq!(
            check(|c| c.links[0].joint = zmp_core::Sagittal::new(x, z)),
            Err(ModelError::FirstJointNotAtAnkle),
            "({x}, {z})"
        );
        assert_eq!(
            check(|c| c.links[1].joint = zmp_core::Sagittal::new(x, z)),
            Ok(())
        );
    }
    assert_eq!(check(|c| c.foot.ankle_height = 0.0), Ok(()));
    assert_eq!(
        check(|c| c.foot.ankle_height = -1e-6),
        Err(ModelError::NegativeAnkleHeight)
    );
}

/// The sole must have positive length and width; every corner sensor must lie on the sole
/// (its edges included) and the four must span an area.
#[test]
fn sole_and_corners() {
    let sole = offset_chain().foot.sole;
    assert_eq!(
        check(|c| c.foot.sole.toe = sole.heel),
        Err(ModelError::EmptySole)
    );
    assert_eq!(
        check(|c| c.foot.sole.heel = 0.2),
        Err(ModelError::EmptySole)
    );
    assert_eq!(
        check(|c| c.foot.sole.left = sole.right),
        Err(ModelError::EmptySole)
    );
    assert_eq!(
        check(|c| c.foot.sole.right = 0.05),
        Err(ModelError::EmptySole)
    );
    // One corner pushed just past each edge, then exactly onto it.
    let nudge = 1e-6;
    let cases: [(usize, f64, f64, f64, f64); 4] = [
        (0, sole.heel - nudge, 0.04, sole.heel, 0.04),
        (2, sole.toe + nudge, 0.04, sole.toe, 0.04),
        (1, -0.055, sole.right - nudge, -0.055, sole.right),
        (3, 0.135, sole.left + nudge, 0.135, sole.left),
    ];
    for (k, ox, oy, ex, ey) in cases {
        assert_eq!(
            check(|c| c.foot.corners[k] = SolePoint::new(ox, oy)),
            Err(ModelError::CornerOutsideSole),
            "corner {k} at ({ox}, {oy})"
        );
        assert_eq!(
            check(|c| c.foot.corners[k] = SolePoint::new(ex, ey)),
            Ok(())
        );
    }
    // All corners on one line along y (same x), or along x (same y): no area.
    let line_x = |c: &mut Chain<f64, 3>| {
        for p in &mut c.foot.corners {
            p.x = 0.01;
        }
    };
    let line_y = |c: &mut Chain<f64, 3>| {
        for p in &mut c.foot.corners {
            p.y = -0.01;
        }
    };
    assert_eq!(check(line_x), Err(ModelError::DegenerateCorners));
    assert_eq!(check(line_y), Err(ModelError::DegenerateCorners));
    // Three corners suffice to span the sole.
    assert_eq!(
        check(|c| c.foot.corners[3] = c.foot.corners[2]),
        Ok(()),
        "three distinct corners"
    );
}

/// `length = toe - heel`, `width = left - right`, and `edge_distance(x)` is the distance to
/// the nearer of heel and toe: `x - heel` in the rear half, `toe - x` in the front half,
/// negative outside.
#[test]
fn sole_measures() {
    let sole = offset_chain().foot.sole; // heel -0.06, toe 0.14, right -0.045, left 0.045
    assert!((sole.length() - 0.20).abs() < 1e-15);
    assert!((sole.width() - 0.09).abs() < 1e-15);
    for (x, d) in [
        (-0.06, 0.0),
        (-0.05, 0.01),
        (0.03, 0.09),
        (0.04, 0.10),
        (0.05, 0.09),
        (0.13, 0.01),
        (0.16, -0.02),
        (-0.1, -0.04),
    ] {
        let got = sole.edge_distance(x);
        assert!((got - d).abs() < 1e-15, "x = {x}: {got} vs {d}");
    }
}

/// The total mass adds the foot and every link; `cast` keeps every parameter (to f32
/// rounding and back, exactly from f64 to f64).
#[test]
fn total_mass_and_cast() {
    let chain = offset_chain();
    assert!((chain.total_mass() - (0.3 + 0.4 + 0.55 + 1.1)).abs() < 1e-15);
    assert_eq!(chain.cast::<f64>(), chain);
    let back = chain.cast::<f32>().cast::<f64>();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-7 * a.abs().max(1e-3);
    assert!(close(back.gravity, chain.gravity));
    assert!(close(back.total_mass(), chain.total_mass()));
    assert!(close(back.foot.com.x, chain.foot.com.x));
    assert!(close(back.links[2].joint.x, chain.links[2].joint.x));
    assert!(close(back.foot.corners[3].y, chain.foot.corners[3].y));
}
