//! Finite differences along smooth trajectories: the kinematics' velocities and accelerations,
//! the momentum balance `dK_Psi/dt = g sum m x - p F_N + (phi1 - h) F_T` (docs/CONVENTIONS.md, paper eq.
//! 12 in our sign) with `p` from the ZMP-from-motion function, and Newton's law for `F_T`, `F_N`.
//! All in f64 to 1e-6 relative.

use crate::common;
use common::{Trajectory, assert_close};
use zmp_core::{forward_kinematics, momentum, reaction, reference::DESKTOP_LEG};

const EPS: f64 = 1e-5;

fn central<F: Fn(f64) -> f64>(g: F, t: f64) -> f64 {
    (g(t + EPS) - g(t - EPS)) / (2.0 * EPS)
}

#[test]
fn kinematic_derivatives_match_finite_differences() {
    let chain = DESKTOP_LEG;
    for seed in 0..10 {
        let traj = Trajectory::<2>::from_seed(seed);
        let t = 0.3 + 0.17 * seed as f64;
        let state = |t: f64| forward_kinematics(&chain, &traj.at::<f64>(t));
        let now = state(t);
        for (i, body) in now.links.iter().enumerate() {
            let fd = |g: &dyn Fn(f64) -> f64| central(g, t);
            let x = |t: f64| state(t).links[i].com.x;
            let z = |t: f64| state(t).links[i].com.z;
            let vx = |t: f64| state(t).links[i].com_vel.x;
            let vz = |t: f64| state(t).links[i].com_vel.z;
            let th = |t: f64| state(t).links[i].pitch;
            let w = |t: f64| state(t).links[i].pitch_rate;
            assert_close(body.com_vel.x, fd(&x), 1e-6, 1e-3, "x_dot");
            assert_close(body.com_vel.z, fd(&z), 1e-6, 1e-3, "z_dot");
            assert_close(body.com_acc.x, fd(&vx), 1e-6, 1e-2, "x_ddot");
            assert_close(body.com_acc.z, fd(&vz), 1e-6, 1e-2, "z_ddot");
            assert_close(body.pitch_rate, fd(&th), 1e-6, 1e-3, "omega");
            assert_close(body.pitch_acc, fd(&w), 1e-6, 1e-2, "omega_dot");
        }
    }
}

#[test]
fn momentum_balance_matches_finite_difference_of_k() {
    let chain = DESKTOP_LEG;
    let h = chain.foot.ankle_height;
    for seed in 0..25 {
        let traj = Trajectory::<2>::from_seed(1000 + seed);
        let t = 0.05 * seed as f64;
        for phi1 in [0.0, h, 0.1, -0.03] {
            let k = |t: f64| {
                let s = forward_kinematics(&chain, &traj.at::<f64>(t));
                momentum::angular_momentum_psi(&chain, &s, phi1)
            };
            let s = forward_kinematics(&chain, &traj.at::<f64>(t));
            let r = reaction::ground_reaction(&chain, &s);
            let p = reaction::zmp_from_motion(&chain, &s).unwrap();
            let predicted = reaction::momentum_rate(&chain, &s, p, r, phi1);
            let by_hand =
                momentum::gravity_moment(&chain, &s) - p * r.normal + (phi1 - h) * r.tangential;
            assert_close(
                predicted,
                by_hand,
                1e-12,
                1e-3,
                "momentum_rate = its formula",
            );
            assert_close(central(k, t), predicted, 1e-6, 1e-3, "dK/dt vs balance");
            // The same rate through point P: dK/dt = G - F_N delta'.
            let dp = reaction::point_p(p, r, phi1, h);
            let via_p = momentum::gravity_moment(&chain, &s) - r.normal * dp;
            assert_close(central(k, t), via_p, 1e-6, 1e-3, "dK/dt via point P");
        }
    }
}

#[test]
fn ground_reaction_is_rate_of_linear_momentum() {
    let chain = DESKTOP_LEG;
    let weight = chain.total_mass() * chain.gravity;
    for seed in 0..25 {
        let traj = Trajectory::<2>::from_seed(2000 + seed);
        let t = 0.07 * seed as f64;
        let p = |t: f64| {
            momentum::linear_momentum(&chain, &forward_kinematics(&chain, &traj.at::<f64>(t)))
        };
        let s = forward_kinematics(&chain, &traj.at::<f64>(t));
        let r = reaction::ground_reaction(&chain, &s);
        assert_close(
            r.tangential,
            central(|t| p(t).x, t),
            1e-6,
            1e-2,
            "F_T = dP_x/dt",
        );
        assert_close(
            r.normal - weight,
            central(|t| p(t).z, t),
            1e-6,
            1e-2,
            "F_N - Mg = dP_z/dt",
        );
    }
}

#[test]
fn inertial_moment_is_rate_of_momentum_about_any_point() {
    let chain = DESKTOP_LEG;
    for seed in 0..10 {
        let traj = Trajectory::<2>::from_seed(3000 + seed);
        let t = 0.21 * seed as f64;
        let point = zmp_core::Sagittal::new(0.02 * seed as f64 - 0.1, -0.05);
        let k = |t: f64| {
            let s = forward_kinematics(&chain, &traj.at::<f64>(t));
            momentum::angular_momentum_about(&chain, &s, point)
        };
        let s = forward_kinematics(&chain, &traj.at::<f64>(t));
        let m = reaction::inertial_moment_about(&chain, &s, point);
        assert_close(central(k, t), m, 1e-6, 1e-3, "eq. 1a: M_I = dK/dt");
    }
}
