//! The swing leg: its inverse kinematics against the chain's forward kinematics, the reach
//! check, and the minimum-jerk line.

use proptest::prelude::*;
use zmp_core::biped::swing::SwingTrajectory;
use zmp_core::biped::{DESKTOP_BIPED, Side, SwingError, minimum_jerk, swing_leg_angles};
use zmp_core::{JointState, Sagittal, forward_kinematics};

use super::models;
use crate::common::assert_close;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// For any stance leg posture and a target within reach, the angles put the swing ankle
    /// on the target with the swing foot flat (the chain's own forward kinematics), and the
    /// knee on the asked side of the hip–ankle line.
    #[test]
    fn the_swing_leg_reaches_its_target(
        stance in prop::array::uniform3(-0.5..0.5f64),
        reach in 0.5..0.98f64,
        angle in -0.6..0.6f64,
        knee_forward in any::<bool>(),
        which in 0..2usize,
    ) {
        let chain = models()[which].stance_chain(Side::Left);
        let q = [stance[0], stance[1], stance[2], 0.0, 0.0, 0.0];
        let s = forward_kinematics(&chain, &JointState::at_rest(q));
        let (l1, l2) = (chain.links[4].joint.norm_squared().sqrt(), chain.links[5].joint.norm_squared().sqrt());
        let dist = (l1 - l2).abs() + reach * (l1 + l2 - (l1 - l2).abs());
        let d = Sagittal::new(dist * angle.sin(), -dist * angle.cos());
        let target = s.links[3].joint + d;
        let angles = swing_leg_angles(&chain, &s, target, knee_forward).unwrap();
        let q = [stance[0], stance[1], stance[2], angles[0], angles[1], angles[2]];
        let s2 = forward_kinematics(&chain, &JointState::at_rest(q));
        let foot = s2.links[5];
        assert_close(foot.joint.x, target.x, 1e-9, 1.0, "ankle x");
        assert_close(foot.joint.z, target.z, 1e-9, 1.0, "ankle z");
        let turn = foot.pitch.rem_euclid(std::f64::consts::TAU);
        prop_assert!(turn.min(std::f64::consts::TAU - turn) < 1e-9, "foot pitch {}", foot.pitch);
        // The knee's side: (knee - hip) × (ankle - hip) about +y is positive with the knee in
        // front of a leg hanging down.
        let (hip, knee) = (s2.links[3].joint, s2.links[4].joint);
        let side = (knee - hip).cross(target - hip);
        if reach < 0.97 {
            prop_assert_eq!(side > 0.0, knee_forward, "knee side {}", side);
            // On the desktop biped a forward knee is a positive knee angle.
            if which == 0 {
                prop_assert_eq!(angles[1] > 0.0, knee_forward, "knee {}", angles[1]);
            }
        }
    }
}

/// A target beyond the stretched leg, or NaN, is refused: a lift higher than the leg
/// reaches is an error before anything moves.
#[test]
fn out_of_reach_is_an_error() {
    let chain = DESKTOP_BIPED.stance_chain(Side::Left);
    let s = forward_kinematics(&chain, &JointState::at_rest([0.0; 6]));
    let hip = s.links[3].joint;
    let below = |dz: f64| hip + Sagittal::new(0.0, -0.32 + dz);
    assert!(swing_leg_angles(&chain, &s, below(0.02), true).is_ok());
    assert_eq!(
        swing_leg_angles(&chain, &s, below(-0.001), true),
        Err(SwingError::Unreachable)
    );
    assert_eq!(
        swing_leg_angles(&chain, &s, Sagittal::new(f64::NAN, 0.0), true),
        Err(SwingError::Invalid)
    );
    // The two legs folded onto the hip is out of reach too (no division by zero).
    assert_eq!(
        swing_leg_angles(&chain, &s, hip, true),
        Err(SwingError::Unreachable)
    );
}

/// The minimum-jerk blend: 0 and 1 at the ends with zero slope, 1/2 at the middle, clamped
/// outside `[0, 1]`, `(0, 0)` for NaN; its derivative is the blend's central difference.
#[test]
fn minimum_jerk_starts_and_ends_at_rest() {
    assert_eq!(minimum_jerk(0.0_f64), (0.0, 0.0));
    assert_eq!(minimum_jerk(1.0_f64), (1.0, 0.0));
    assert_eq!(minimum_jerk(0.5_f64).0, 0.5);
    assert_eq!(minimum_jerk(2.0_f64), (1.0, 0.0));
    assert_eq!(minimum_jerk(-1.0_f64), (0.0, 0.0));
    assert_eq!(minimum_jerk(f64::NAN), (0.0, 0.0));
    for u in [0.1, 0.3, 0.7, 0.9] {
        let h = 1e-6;
        let fd = (minimum_jerk(u + h).0 - minimum_jerk(u - h).0) / (2.0 * h);
        assert_close(minimum_jerk(u).1, fd, 1e-8, 1.0, "ds/du");
    }
    let line = SwingTrajectory {
        start: Sagittal::new(0.0, 0.0),
        end: Sagittal::new(0.0, 0.02),
        duration: 0.5,
    };
    assert_eq!(line.at(0.0), (line.start, Sagittal::new(0.0, 0.0)));
    assert_eq!(line.at(0.5).0, line.end);
    assert_close(line.at(0.25).0.z, 0.01, 1e-15, 1.0, "middle");
    // The peak speed of a minimum-jerk move is 15/8 of the mean.
    assert_close(
        line.at(0.25).1.z,
        1.875 * 0.02 / 0.5,
        1e-12,
        1.0,
        "peak speed",
    );
}
