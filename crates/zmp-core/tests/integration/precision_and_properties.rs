//! f32 against f64 on the same inputs (<= 1e-4 relative), and property tests over random
//! states of the identities the closed-form tests check at a few points.

use crate::common;
use common::{assert_close, leg};
use proptest::prelude::*;
use zmp_core::{
    ControllerConfig, JointState, MomentumController, Sagittal, Status, TickInput, ankle, cop,
    dynamics, forward_kinematics, momentum, reaction, reference::DESKTOP_LEG,
};

fn joint_state() -> impl Strategy<Value = JointState<f64, 2>> {
    (
        prop::array::uniform2(-0.6..0.6f64),
        prop::array::uniform2(-3.0..3.0f64),
        prop::array::uniform2(-30.0..30.0f64),
    )
        .prop_map(|(q, qd, qdd)| JointState { q, qd, qdd })
}

fn cast(j: &JointState<f64, 2>) -> JointState<f32, 2> {
    JointState {
        q: j.q.map(|x| x as f32),
        qd: j.qd.map(|x| x as f32),
        qdd: j.qdd.map(|x| x as f32),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Kinematics, momenta, reaction and ZMP agree between f32 and f64 to 1e-4 relative
    /// (relative to the quantity's natural scale where it passes through zero).
    #[test]
    fn f32_agrees_with_f64(j in joint_state(), phi1 in -0.05..0.2f64) {
        let (c64, c32) = (DESKTOP_LEG, leg::<f32>());
        let (s64, s32) = (forward_kinematics(&c64, &j), forward_kinematics(&c32, &cast(&j)));
        let k64 = momentum::angular_momentum_psi(&c64, &s64, phi1);
        let k32 = f64::from(momentum::angular_momentum_psi(&c32, &s32, phi1 as f32));
        assert_close(k32, k64, 1e-4, 0.05, "K_Psi");
        let (r64, r32) = (reaction::ground_reaction(&c64, &s64), reaction::ground_reaction(&c32, &s32));
        assert_close(f64::from(r32.normal), r64.normal, 1e-4, 10.0, "F_N");
        assert_close(f64::from(r32.tangential), r64.tangential, 1e-4, 10.0, "F_T");
        if r64.normal > 1.0 {
            let p64 = reaction::zmp_from_motion(&c64, &s64).unwrap();
            let p32 = f64::from(reaction::zmp_from_motion(&c32, &s32).unwrap());
            assert_close(p32, p64, 1e-4, 0.16, "ZMP");
        }
        let tau64 = dynamics::inverse_dynamics(&c64, &j);
        let tau32 = dynamics::inverse_dynamics(&c32, &cast(&j));
        for (a, b) in tau32.iter().zip(tau64.iter()) {
            assert_close(f64::from(*a), *b, 1e-4, 1.0, "inverse dynamics");
        }
    }

    /// The controller tick agrees between f32 and f64 on the same sensor readings.
    #[test]
    fn controller_f32_agrees_with_f64(
        q in prop::array::uniform2(-0.3..0.3f64),
        qd in prop::array::uniform2(-1.0..1.0f64),
        cop_x in -0.03..0.09f64,
        k_ref in -0.01..0.01f64,
    ) {
        let (c64, c32) = (DESKTOP_LEG, leg::<f32>());
        let weight = c64.total_mass() * c64.gravity;
        let forces = cop::corner_forces_for(&c64.foot, weight, cop_x, 0.0);
        let mut a = MomentumController::new(c64, ControllerConfig::for_chain(&c64)).unwrap();
        let mut b = MomentumController::new(c32, ControllerConfig::for_chain(&c32)).unwrap();
        let o64 = a.tick(&TickInput {
            q,
            qd,
            corner_forces: forces,
            k_ref,
            torques: [0.0; 2],
        });
        let o32 = b.tick(&TickInput {
            q: q.map(|x| x as f32),
            qd: qd.map(|x| x as f32),
            corner_forces: forces.map(|x| x as f32),
            k_ref: k_ref as f32,
            torques: [0.0; 2],
        });
        prop_assert_eq!(o64.status, o32.status);
        assert_close(f64::from(o32.momentum), o64.momentum, 1e-4, 0.01, "K estimate");
        assert_close(f64::from(o32.ankle_torque), o64.ankle_torque, 1e-4, 0.1, "ankle torque");
        assert_close(f64::from(o32.zmp_command), o64.zmp_command, 1e-4, 0.16, "ZMP command");
        assert_close(f64::from(o32.cop_x), o64.cop_x, 1e-4, 0.16, "CoP");
    }

    /// `K_B = K_A + ((A - B) × P)_y` for any two points.
    #[test]
    fn point_shift(j in joint_state(), a in prop::array::uniform2(-1.0..1.0f64), b in prop::array::uniform2(-1.0..1.0f64)) {
        let c = DESKTOP_LEG;
        let s = forward_kinematics(&c, &j);
        let (a, b) = (Sagittal::new(a[0], a[1]), Sagittal::new(b[0], b[1]));
        let p = momentum::linear_momentum(&c, &s);
        let d = a - b;
        let shifted = momentum::angular_momentum_about(&c, &s, a) + d.z * p.x - d.x * p.z;
        assert_close(momentum::angular_momentum_about(&c, &s, b), shifted, 1e-10, 1e-2, "point shift");
    }

    /// Eq. (5) against the Lagrangian inverse dynamics, and the reaction's moment vanishing at
    /// the ZMP (eq. 1 with Omega = ZMP), for any motion that keeps the foot loaded.
    #[test]
    fn ankle_torque_and_zmp(j in joint_state()) {
        let c = DESKTOP_LEG;
        let s = forward_kinematics(&c, &j);
        let r = reaction::ground_reaction(&c, &s);
        prop_assume!(r.normal > 1.0);
        let p = reaction::zmp_from_motion(&c, &s).unwrap();
        let tau = dynamics::inverse_dynamics(&c, &j)[0];
        assert_close(ankle::ankle_torque_for_zmp(&c.foot, c.gravity, r, p), tau, 1e-10, 0.1, "eq. 5");
        let m = reaction::reaction_moment_about(&c, &s, Sagittal::new(p, -c.foot.ankle_height));
        assert_close(m, 0.0, 1e-10, 1.0, "moment at the ZMP");
    }

    /// Forward dynamics inverts inverse dynamics.
    #[test]
    fn forward_inverts_inverse_dynamics(j in joint_state()) {
        let c = DESKTOP_LEG;
        let tau = dynamics::inverse_dynamics(&c, &j);
        let qdd = dynamics::forward_dynamics(&c, &j.q, &j.qd, &tau).unwrap();
        for (a, b) in qdd.iter().zip(j.qdd.iter()) {
            assert_close(*a, *b, 1e-9, 1.0, "M^-1 (tau - b)");
        }
    }

    /// Non-negative corner forces put the CoP inside the sensors' rectangle, and the bilinear
    /// split of a force at a point inside it gives back that point.
    #[test]
    fn cop_inside_and_round_trip(forces in prop::array::uniform4(0.0..111.0f64), x in -0.045..0.105f64, y in -0.035..0.035f64, n in 1.0..50.0f64) {
        let foot = DESKTOP_LEG.foot;
        if let Some(c) = cop::center_of_pressure(&foot, &forces, 0.5).loaded() {
            prop_assert!((-0.045..=0.105).contains(&c.x) && (-0.035..=0.035).contains(&c.y));
        }
        let split = cop::corner_forces_for(&foot, n, x, y);
        let c = cop::center_of_pressure(&foot, &split, 0.5).loaded().unwrap();
        assert_close(c.x, x, 1e-12, 0.1, "x round trip");
        assert_close(c.y, y, 1e-12, 0.1, "y round trip");
        assert_close(c.normal_force, n, 1e-12, 1.0, "F_N round trip");
    }

    /// On a loaded foot with valid readings the command always stays inside the sole less
    /// its margin, and the torque within its limit; if not saturated, the torque produces
    /// exactly the commanded ZMP (eq. 5).
    #[test]
    fn command_stays_on_the_sole(
        q in prop::array::uniform2(-1.0..1.0f64),
        qd in prop::array::uniform2(-5.0..5.0f64),
        forces in prop::array::uniform4(0.0..40.0f64),
        k_ref in -0.1..0.1f64,
        gain in 0.0..100.0f64,
    ) {
        let c = DESKTOP_LEG;
        let mut cfg = ControllerConfig::for_chain(&c);
        cfg.gain = gain;
        let mut ctl = MomentumController::new(c, cfg).unwrap();
        let out = ctl.tick(&TickInput {
            q,
            qd,
            corner_forces: forces,
            k_ref,
            torques: [0.0; 2],
        });
        prop_assume!(out.status.law_applied());
        prop_assert!(out.ankle_torque.abs() <= cfg.torque_limit);
        let (lo, hi) = (c.foot.sole.heel + cfg.sole_margin, c.foot.sole.toe - cfg.sole_margin);
        if !out.status.contains(Status::SATURATED) {
            prop_assert!(out.zmp_command >= lo - 1e-12 && out.zmp_command <= hi + 1e-12);
            let r = reaction::GroundReaction { tangential: out.tangential_force, normal: out.normal_force };
            let tau = ankle::ankle_torque_for_zmp(&c.foot, c.gravity, r, out.zmp_command);
            assert_close(tau, out.ankle_torque, 1e-9, 0.1, "torque for the commanded ZMP");
        }
    }
}
