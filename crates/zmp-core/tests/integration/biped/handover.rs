//! The hand-over `K_B = K_A + ((A - B) × P)_y`, against a direct recomputation: about any two
//! points of one chain, and from one foot's chain to the other's in double support.

use proptest::prelude::*;
use zmp_core::biped::{
    Side, StanceChains, from_stance, handover_momentum, shift_momentum, stance_joint_state,
    to_stance,
};
use zmp_core::momentum::{angular_momentum_about, angular_momentum_psi, linear_momentum};
use zmp_core::{Chain, JointState, Sagittal, forward_kinematics};

use super::models;
use crate::common::assert_close;

/// The right ankle's velocity and the right foot's pitch rate, from the left chain, for the
/// chain rates `qd` (linear in them).
fn right_foot_motion(chain: &Chain<f64, 6>, q: &[f64; 6], qd: &[f64; 6]) -> [f64; 3] {
    let s = forward_kinematics(chain, &JointState::at_rest(*q).with_rates(*qd));
    let foot = s.links[5];
    let v = foot.com_vel - (foot.com - foot.joint).turned_by(foot.pitch_rate);
    [v.x, v.z, foot.pitch_rate]
}

/// Chain angles and rates from the left foot with the right foot flat and still (double
/// support): the right ankle's angle closes the pitch to 0, and the swing leg's three rates
/// solve `J_w qd_w = -J_s qd_s` (Cramer's rule), `None` near a singular leg.
fn double_support(
    chain: &Chain<f64, 6>,
    mut q: [f64; 6],
    stance_rates: [f64; 3],
) -> Option<([f64; 6], [f64; 6])> {
    q[5] = -(q[0] + q[1] + q[2] + q[3] + q[4]);
    let unit = |j: usize| right_foot_motion(chain, &q, &std::array::from_fn(|i| f64::from(i == j)));
    let cols = [unit(3), unit(4), unit(5)];
    let mut qd = [0.0; 6];
    qd[..3].copy_from_slice(&stance_rates);
    let rhs = right_foot_motion(chain, &q, &qd).map(|v| -v);
    let det = |c: [[f64; 3]; 3]| {
        c[0][0] * (c[1][1] * c[2][2] - c[2][1] * c[1][2])
            - c[1][0] * (c[0][1] * c[2][2] - c[2][1] * c[0][2])
            + c[2][0] * (c[0][1] * c[1][2] - c[1][1] * c[0][2])
    };
    let d = det(cols);
    if d.abs() < 1e-4 {
        return None;
    }
    for k in 0..3 {
        let mut c = cols;
        c[k] = rhs;
        qd[3 + k] = det(c) / d;
    }
    Some((q, qd))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// About any two points `A`, `B` of any state, `shift_momentum` gives the `K` about `B`
    /// that `angular_momentum_about` computes directly.
    #[test]
    fn shifting_k_is_recomputing_it(
        q in prop::array::uniform6(-1.2..1.2f64),
        qd in prop::array::uniform6(-3.0..3.0f64),
        a in (-0.3..0.3f64, -0.3..0.5f64),
        b in (-0.3..0.3f64, -0.3..0.5f64),
        which in 0..2usize,
    ) {
        let chain = models()[which].stance_chain(Side::Left);
        let s = forward_kinematics(&chain, &stance_joint_state(Side::Left, &q, &qd));
        let (a, b) = (Sagittal::new(a.0, a.1), Sagittal::new(b.0, b.1));
        let p = linear_momentum(&chain, &s);
        let direct = angular_momentum_about(&chain, &s, b);
        let shifted = shift_momentum(angular_momentum_about(&chain, &s, a), a, b, p);
        assert_close(shifted, direct, 1e-12, 1.0, "K_B");
        // The sign: moving the point up by dz changes K by -dz P_x.
        let up = Sagittal::new(0.0, 0.01);
        let k_up = angular_momentum_about(&chain, &s, a + up);
        assert_close(k_up - angular_momentum_about(&chain, &s, a), -0.01 * p.x, 1e-9, 1e-3, "dK");
    }

    /// In double support (both feet flat and still) the right foot's chain gives, about its
    /// own `Psi`, the `K` that the hand-over computes from the left chain's `K` about the left
    /// `Psi`, to 1e-12; the two chains' `P` agree; and from the right chain the left foot is
    /// still too (the closure holds from both ends).
    #[test]
    fn the_hand_over_is_the_new_chains_k(
        q in prop::array::uniform6(-0.9..0.9f64),
        rates in prop::array::uniform3(-2.0..2.0f64),
        phi1 in -0.05..0.2f64,
        which in 0..2usize,
    ) {
        let biped = models()[which];
        let chains = StanceChains::new(&biped).unwrap();
        let (left, right) = (chains.get(Side::Left), chains.get(Side::Right));
        let Some((ql, qdl)) = double_support(left, q, rates) else { return Ok(()) };
        let sl = forward_kinematics(left, &JointState::at_rest(ql).with_rates(qdl));
        // The same encoders, read from the right foot.
        let (qu, qdu) = (from_stance(Side::Left, &ql), from_stance(Side::Left, &qdl));
        let sr = forward_kinematics(right, &stance_joint_state(Side::Right, &qu, &qdu));
        let still = right_foot_motion(right, &to_stance(Side::Right, &qu), &to_stance(Side::Right, &qdu));
        for v in still {
            assert_close(v, 0.0, 1e-9, 1.0, "the left foot seen from the right");
        }
        let k_left = angular_momentum_psi(left, &sl, phi1);
        let h = handover_momentum(left, &sl, k_left, phi1);
        let k_right = angular_momentum_psi(right, &sr, phi1);
        assert_close(h.momentum, k_right, 1e-12, 1.0, "K about the new Psi");
        assert_close(h.jump, k_right - k_left, 1e-12, 1.0, "jump");
        let expected_psi = sl.links[5].joint + Sagittal::new(0.0, -phi1);
        assert_close(h.psi.x, expected_psi.x, 1e-12, 1.0, "Psi x");
        assert_close(h.psi.z, expected_psi.z, 1e-12, 1.0, "Psi z");
        let (pl, pr) = (linear_momentum(left, &sl), linear_momentum(right, &sr));
        assert_close(pl.x, pr.x, 1e-12, 1.0, "P_x");
        assert_close(pl.z, pr.z, 1e-12, 1.0, "P_z");
    }
}
