//! Closed-form checks: a leg at rest, a symmetric load, a single rotating link, the point-shift
//! identity of angular momentum, and eq. (5) against the Lagrangian inverse dynamics.

use crate::common;
use common::{Trajectory, assert_close, f, leg, tol};
use zmp_core::{
    Chain, ControllerConfig, CopReading, Foot, JointState, Link, MomentumController, Real,
    Sagittal, TickInput, ankle, cop, dynamics, forward_kinematics, momentum, reaction,
};

/// At rest, the ZMP from motion (eq. 4), the centre of pressure of the statically loaded
/// sensors, and the controller's command for `K_ref = 0` all equal the COM's x.
fn leg_at_rest_zmp_cop_com<T: Real>() {
    let chain = leg::<T>();
    for q in [[0.0, 0.0], [0.1, -0.2], [-0.15, 0.3], [0.05, 0.05]] {
        let joints = JointState::at_rest(q.map(T::lit));
        let state = forward_kinematics(&chain, &joints);
        let com = f(momentum::center_of_mass(&chain, &state).x);
        let zmp = f(reaction::zmp_from_motion(&chain, &state).unwrap());
        assert_close(zmp, com, tol::<T>(), 0.01, "ZMP from motion at rest");

        let weight = chain.total_mass() * chain.gravity;
        let reaction = reaction::ground_reaction(&chain, &state);
        assert_close(
            f(reaction.normal),
            f(weight),
            tol::<T>(),
            1.0,
            "F_N at rest = weight",
        );
        assert_close(f(reaction.tangential), 0.0, tol::<T>(), 1.0, "F_T at rest");

        let forces = cop::corner_forces_for(&chain.foot, weight, T::lit(com), T::zero());
        let c = cop::center_of_pressure(&chain.foot, &forces, T::lit(0.5))
            .loaded()
            .unwrap();
        assert_close(f(c.x), com, tol::<T>(), 0.01, "CoP at rest");
        assert_close(f(c.y), 0.0, tol::<T>(), 0.01, "CoP y at rest");

        let mut ctl = MomentumController::new(chain, ControllerConfig::for_chain(&chain)).unwrap();
        let input = TickInput {
            q: joints.q,
            qd: joints.qd,
            corner_forces: forces,
            k_ref: T::zero(),
            torques: [T::zero(); 2],
        };
        let out = ctl.tick(&input);
        assert!(out.status.is_ok(), "{:?}", out.status);
        assert_close(
            f(out.delta_prime),
            com,
            tol::<T>(),
            0.01,
            "commanded ZMP at rest",
        );
        // ... and the torque it asks for is the static ankle torque of the inverse dynamics.
        let tau = dynamics::inverse_dynamics(&chain, &joints);
        assert_close(
            f(out.ankle_torque),
            f(tau[0]),
            tol::<T>(),
            0.1,
            "static ankle torque",
        );
    }
}

/// Four equal corner forces put the centre of pressure at the sole's centre.
fn symmetric_load_centres_cop<T: Real>() {
    let chain = leg::<T>();
    let s = chain.foot.sole;
    for load in [0.7, 5.0, 111.0] {
        let forces = [T::lit(load); 4];
        let c = cop::center_of_pressure(&chain.foot, &forces, T::lit(0.5))
            .loaded()
            .unwrap();
        assert_close(
            f(c.x),
            f((s.heel + s.toe) / T::lit(2.0)),
            tol::<T>(),
            0.01,
            "x",
        );
        assert_close(
            f(c.y),
            f((s.right + s.left) / T::lit(2.0)),
            tol::<T>(),
            0.01,
            "y",
        );
        assert_close(f(c.normal_force), 4.0 * load, tol::<T>(), 1.0, "F_N");
    }
}

/// A single link about a fixed joint: `K = (I + m d²) omega` about the joint, at any pitch.
fn single_link_momentum_is_point_inertia_times_rate<T: Real>() {
    let (m, i, d) = (0.7, 2.0e-3, 0.23);
    let chain: Chain<T, 1> = Chain {
        gravity: T::lit(9.81),
        foot: leg::<T>().foot,
        links: [Link {
            mass: T::lit(m),
            inertia: T::lit(i),
            com: Sagittal::new(T::zero(), T::lit(d)),
            joint: Sagittal::zeros(),
        }],
    };
    for (pitch, rate) in [(0.0, 1.0), (0.4, -2.5), (-1.2, 0.3), (3.0, 7.0)] {
        let joints = JointState {
            q: [T::lit(pitch)],
            qd: [T::lit(rate)],
            qdd: [T::zero()],
        };
        let state = forward_kinematics(&chain, &joints);
        let k = f(momentum::angular_momentum_psi(&chain, &state, T::zero()));
        assert_close(
            k,
            (i + m * d * d) * rate,
            tol::<T>(),
            1e-3,
            "K = I_point omega",
        );
    }
}

/// `K_B = K_A + ((A - B) × P)_y` with `P` the linear momentum.
fn point_shift_identity<T: Real>() {
    let chain = leg::<T>();
    for seed in 0..20 {
        let joints = Trajectory::<2>::from_seed(seed).at::<T>(0.37 * seed as f64);
        let state = forward_kinematics(&chain, &joints);
        let a = Sagittal::new(T::lit(0.013 * seed as f64), T::lit(-0.04));
        let b = Sagittal::new(T::lit(-0.2), T::lit(0.05 * seed as f64));
        let p = momentum::linear_momentum(&chain, &state);
        let d = a - b;
        let ka = momentum::angular_momentum_about(&chain, &state, a);
        let kb = momentum::angular_momentum_about(&chain, &state, b);
        let shifted = ka + d.z * p.x - d.x * p.z;
        assert_close(f(kb), f(shifted), tol::<T>() * 10.0, 1e-2, "point shift");
    }
}

/// Eq. (5) in our sign: the Lagrangian ankle torque equals `m0 g x0 - h F_T - p F_N` with the
/// reaction and the ZMP from body motion; the reaction's moment vanishes at the ZMP (eq. 1).
fn ankle_torque_matches_inverse_dynamics<T: Real>() {
    let chain = leg::<T>();
    for seed in 0..20 {
        let joints = Trajectory::<2>::from_seed(100 + seed).at::<T>(0.11 * seed as f64);
        let state = forward_kinematics(&chain, &joints);
        let tau = dynamics::inverse_dynamics(&chain, &joints);
        let r = reaction::ground_reaction(&chain, &state);
        let p = reaction::zmp_from_motion(&chain, &state).unwrap();
        let eq5 = ankle::ankle_torque_for_zmp(&chain.foot, chain.gravity, r, p);
        assert_close(
            f(eq5),
            f(tau[0]),
            tol::<T>() * 10.0,
            0.1,
            "ankle torque, eq. 5",
        );
        let back = ankle::zmp_for_ankle_torque(&chain.foot, chain.gravity, r, tau[0]);
        assert_close(
            f(back),
            f(p),
            tol::<T>() * 10.0,
            0.01,
            "ZMP of the ankle torque",
        );
        let h = chain.foot.ankle_height;
        let at_zmp = reaction::reaction_moment_about(&chain, &state, Sagittal::new(p, -h));
        assert_close(
            f(at_zmp),
            0.0,
            tol::<T>() * 10.0,
            1.0,
            "reaction moment at the ZMP",
        );
        // Eq. 2 relates to eq. 5: the reaction's moment about the ankle is -h F_T - p F_N.
        let ma = reaction::ankle_moment(&chain, &state);
        let expected = -h * r.tangential - p * r.normal;
        assert_close(
            f(ma),
            f(expected),
            tol::<T>() * 10.0,
            0.1,
            "ankle moment, eq. 2",
        );
    }
}

/// Eq. (6) through point P: the torque for `delta'` at depth `phi1` equals the torque for the
/// ground ZMP that P maps to.
fn torque_through_point_p_equals_torque_through_its_zmp<T: Real>() {
    let chain = leg::<T>();
    let r = reaction::GroundReaction {
        tangential: T::lit(0.8),
        normal: T::lit(10.0),
    };
    let h = chain.foot.ankle_height;
    for (dp, phi1) in [(0.01, 0.04), (-0.02, 0.0), (0.05, 0.1), (0.0, -0.02)] {
        let (dp, phi1) = (T::lit(dp), T::lit(phi1));
        let zmp = reaction::zmp_of_point_p(dp, r, phi1, h);
        assert_close(
            f(reaction::point_p(zmp, r, phi1, h)),
            f(dp),
            tol::<T>(),
            0.01,
            "P round trip",
        );
        let a = ankle::ankle_torque_for_point_p(&chain.foot, chain.gravity, r, dp, phi1);
        let b = ankle::ankle_torque_for_zmp(&chain.foot, chain.gravity, r, zmp);
        assert_close(f(a), f(b), tol::<T>(), 0.1, "eq. 6 with phi1 for h");
    }
}

/// The unloaded foot gives the explicit `Unloaded` value, even at zero total force.
fn unloaded_foot_is_explicit<T: Real>() {
    let foot: Foot<T> = leg::<T>().foot;
    for forces in [[0.0; 4], [0.1, 0.0, 0.0, 0.1], [-5.0, 0.0, 0.0, 0.0]] {
        match cop::center_of_pressure(&foot, &forces.map(T::lit), T::lit(0.5)) {
            CopReading::Unloaded { normal_force } => assert!(f(normal_force) < 0.5),
            other => panic!("expected Unloaded, got {other:?}"),
        }
    }
}

for_f32_f64!(
    leg_at_rest_zmp_cop_com,
    symmetric_load_centres_cop,
    single_link_momentum_is_point_inertia_times_rate,
    point_shift_identity,
    ankle_torque_matches_inverse_dynamics,
    torque_through_point_p_equals_torque_through_its_zmp,
    unloaded_foot_is_explicit,
);
