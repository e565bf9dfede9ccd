//! Forward kinematics of the asymmetric chain of `offset_chain` (every COM and joint off the
//! link axis) against positions computed directly from the joint angles and differentiated
//! numerically, and the small `JointState` helpers.

use crate::common;
use crate::offset_chain;
use common::{Trajectory, assert_close};
use offset_chain::{offset_chain, poses, reference};
use zmp_core::{JointState, forward_kinematics};

/// Each link's joint and COM position equal the rotations written out joint by joint
/// (kinematics module doc: `R(theta) r`), and the COM velocity and acceleration and the
/// pitch rate and acceleration equal five-point finite differences of those positions and
/// pitches: the `omega × r` and `alpha × r - omega² r` terms of the parent's joint *and* of
/// the COM, with offsets along x that the desktop leg does not have. 12 states, 3 links.
#[test]
fn offset_chain_matches_rotations_and_their_derivatives() {
    let chain = offset_chain();
    for seed in 0..12 {
        let traj = Trajectory::<3>::from_seed(300 + seed);
        let t = 0.23 * seed as f64;
        let joints = traj.at::<f64>(t);
        let state = forward_kinematics(&chain, &joints);
        let bodies = reference(&chain, &traj, t);
        let exact = poses(&chain, &joints.q);
        for (i, ((s, b), e)) in state
            .links
            .iter()
            .zip(bodies.iter())
            .zip(exact.iter())
            .enumerate()
        {
            let what = |q: &str| format!("link {i}: {q}");
            assert_close(s.joint.x, e.1[0], 1e-12, 0.1, &what("joint x"));
            assert_close(s.joint.z, e.1[1], 1e-12, 0.1, &what("joint z"));
            assert_close(s.com.x, e.0[0], 1e-12, 0.1, &what("COM x"));
            assert_close(s.com.z, e.0[1], 1e-12, 0.1, &what("COM z"));
            assert_close(s.pitch, e.2, 1e-12, 0.1, &what("pitch"));
            assert_close(s.com_vel.x, b.v[0], 1e-7, 0.1, &what("COM x_dot"));
            assert_close(s.com_vel.z, b.v[1], 1e-7, 0.1, &what("COM z_dot"));
            assert_close(s.com_acc.x, b.a[0], 1e-6, 1.0, &what("COM x_ddot"));
            assert_close(s.com_acc.z, b.a[1], 1e-6, 1.0, &what("COM z_ddot"));
            assert_close(s.pitch_rate, b.theta[1], 1e-7, 0.1, &what("omega"));
            assert_close(s.pitch_acc, b.theta[2], 1e-6, 1.0, &what("omega_dot"));
        }
    }
}

/// `at_rest` keeps the angles with zero rates and accelerations, `with_rates` replaces only
/// the rates, and `is_finite` is false as soon as any one of the 3N coordinates is NaN or
/// infinite (the controller's `INVALID_JOINT` test relies on it).
#[test]
fn joint_state_helpers() {
    let q = [0.1, -0.2, 0.3];
    let rest = JointState::at_rest(q);
    assert_eq!(rest.q, q);
    assert_eq!(rest.qd, [0.0; 3]);
    assert_eq!(rest.qdd, [0.0; 3]);
    assert!(rest.is_finite());
    let moving = rest.with_rates([1.0, 2.0, -3.0]);
    assert_eq!(moving.q, q);
    assert_eq!(moving.qd, [1.0, 2.0, -3.0]);
    assert_eq!(moving.qdd, [0.0; 3]);
    assert!(moving.is_finite());
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for k in 0..9 {
            let mut s = moving;
            match k / 3 {
                0 => s.q[k % 3] = bad,
                1 => s.qd[k % 3] = bad,
                _ => s.qdd[k % 3] = bad,
            }
            assert!(!s.is_finite(), "coordinate {k} = {bad}");
        }
    }
}
