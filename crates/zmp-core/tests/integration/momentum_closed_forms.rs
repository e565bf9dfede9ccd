//! Mass properties and momenta (`zmp_core::momentum`) of an asymmetric three-link chain
//! against an independent reference: the COM, the linear momentum `P = sum m_i v_i`, the
//! angular momentum `K = sum [I_i omega_i + m_i (r_i × v_i)_y]` (paper eq. 8, our +y sign) and
//! gravity's moment `g sum m_i x_i` (foot included), each written out from positions and
//! finite-difference velocities of `offset_chain::reference`. Also a single link in closed
//! form and `d(COM)/dt = P / M`.

use crate::common;
use crate::offset_chain;
use common::{Trajectory, assert_close};
use offset_chain::{offset_chain, reference};
use zmp_core::{Chain, JointState, Link, Sagittal, forward_kinematics, momentum};

/// Every quantity of `zmp_core::momentum` equals its definition evaluated on the reference
/// motion of the offset chain (foot still: it adds mass and a moment arm, no momentum), for
/// 12 states along smooth trajectories and several reference points (including `Psi` at
/// depths `phi1 = 0, h, 0.12`). Relative 1e-7: the finite differences are good to ~1e-9.
#[test]
fn momenta_of_an_offset_chain_match_their_definitions() {
    let chain = offset_chain();
    let foot = chain.foot;
    let total = foot.mass + chain.links.iter().map(|l| l.mass).sum::<f64>();
    for seed in 0..12 {
        let traj = Trajectory::<3>::from_seed(500 + seed);
        let t = 0.13 * seed as f64;
        let state = forward_kinematics(&chain, &traj.at::<f64>(t));
        let bodies = reference(&chain, &traj, t);

        let mut first = [foot.mass * foot.com.x, foot.mass * foot.com.z];
        let mut p = [0.0, 0.0];
        let mut gx = foot.mass * foot.com.x;
        for (link, b) in chain.links.iter().zip(bodies.iter()) {
            first[0] += link.mass * b.c[0];
            first[1] += link.mass * b.c[1];
            p[0] += link.mass * b.v[0];
            p[1] += link.mass * b.v[1];
            gx += link.mass * b.c[0];
        }
        let com = momentum::center_of_mass(&chain, &state);
        assert_close(com.x, first[0] / total, 1e-9, 1e-2, "COM x");
        assert_close(com.z, first[1] / total, 1e-9, 1e-2, "COM z");
        let lin = momentum::linear_momentum(&chain, &state);
        assert_close(lin.x, p[0], 1e-7, 1e-2, "P_x");
        assert_close(lin.z, p[1], 1e-7, 1e-2, "P_z");
        let vel = momentum::com_velocity(&chain, &state);
        assert_close(vel.x, p[0] / total, 1e-7, 1e-2, "COM velocity x = P_x / M");
        assert_close(vel.z, p[1] / total, 1e-7, 1e-2, "COM velocity z = P_z / M");
        assert_close(
            momentum::gravity_moment(&chain, &state),
            chain.gravity * gx,
            1e-9,
            1e-2,
            "gravity moment g sum m x",
        );

        let k_about = |px: f64, pz: f64| {
            chain
                .links
                .iter()
                .zip(bodies.iter())
                .map(|(l, b)| {
                    l.inertia * b.theta[1]
                        + l.mass * ((b.c[1] - pz) * b.v[0] - (b.c[0] - px) * b.v[1])
                })
                .sum::<f64>()
        };
        for (px, pz) in [(0.0, 0.0), (0.07, -0.05), (-0.11, 0.3), (0.2, 0.02)] {
            let k = momentum::angular_momentum_about(&chain, &state, Sagittal::new(px, pz));
            assert_close(k, k_about(px, pz), 1e-7, 1e-3, "K about a point");
        }
        for phi1 in [0.0, foot.ankle_height, 0.12] {
            let k = momentum::angular_momentum_psi(&chain, &state, phi1);
            assert_close(k, k_about(0.0, -phi1), 1e-7, 1e-3, "K_Psi, eq. 8");
        }
    }
}

/// The COM velocity is the time derivative of the COM (central difference of
/// `center_of_mass` along a trajectory), i.e. `P / M` with `M` the total mass, foot included.
#[test]
fn com_velocity_is_the_rate_of_the_com() {
    const EPS: f64 = 1e-5;
    let chain = offset_chain();
    for seed in 0..8 {
        let traj = Trajectory::<3>::from_seed(700 + seed);
        let t = 0.29 * seed as f64;
        let com = |t: f64| {
            momentum::center_of_mass(&chain, &forward_kinematics(&chain, &traj.at::<f64>(t)))
        };
        let v = momentum::com_velocity(&chain, &forward_kinematics(&chain, &traj.at::<f64>(t)));
        let (a, b) = (com(t + EPS), com(t - EPS));
        assert_close(v.x, (a.x - b.x) / (2.0 * EPS), 1e-6, 1e-2, "d(COM x)/dt");
        assert_close(v.z, (a.z - b.z) / (2.0 * EPS), 1e-6, 1e-2, "d(COM z)/dt");
    }
}

/// One link of mass `m`, inertia `I`, COM at `(a, b)` in its frame, turning at `omega` about
/// the ankle at pitch `theta`: COM `c = (a cos + b sin, b cos - a sin)` weighted with the
/// foot, `P = m omega (c_z, -c_x)`, `K_about_joint = (I + m (a² + b²)) omega`, and
/// `G = g (m_f x_f + m c_x)`: closed forms of a rigid body about a fixed axis.
#[test]
fn single_offset_link_in_closed_form() {
    let base = offset_chain();
    let (m, inertia, a, b) = (0.9, 2.5e-3, 0.03, 0.17);
    let chain: Chain<f64, 1> = Chain {
        gravity: base.gravity,
        foot: base.foot,
        links: [Link {
            mass: m,
            inertia,
            com: Sagittal::new(a, b),
            joint: Sagittal::zeros(),
        }],
    };
    let (mf, cf) = (chain.foot.mass, chain.foot.com);
    for (theta, omega) in [(0.0, 1.5), (0.35, -2.0), (-0.8, 0.7), (2.5, 4.0)] {
        let joints = JointState::at_rest([theta]).with_rates([omega]);
        let state = forward_kinematics(&chain, &joints);
        let (s, c) = f64::sin_cos(theta);
        let (cx, cz) = (a * c + b * s, b * c - a * s);
        let com = momentum::center_of_mass(&chain, &state);
        assert_close(com.x, (mf * cf.x + m * cx) / (mf + m), 1e-12, 1e-2, "COM x");
        assert_close(com.z, (mf * cf.z + m * cz) / (mf + m), 1e-12, 1e-2, "COM z");
        let p = momentum::linear_momentum(&chain, &state);
        assert_close(p.x, m * omega * cz, 1e-12, 1e-2, "P_x");
        assert_close(p.z, -m * omega * cx, 1e-12, 1e-2, "P_z");
        let v = momentum::com_velocity(&chain, &state);
        assert_close(v.x, m * omega * cz / (mf + m), 1e-12, 1e-2, "v_x");
        assert_close(v.z, -m * omega * cx / (mf + m), 1e-12, 1e-2, "v_z");
        let k = momentum::angular_momentum_about(&chain, &state, Sagittal::zeros());
        let k_closed = (inertia + m * (a * a + b * b)) * omega;
        assert_close(k, k_closed, 1e-12, 1e-3, "K = (I + m d²) omega");
        assert_close(
            momentum::gravity_moment(&chain, &state),
            chain.gravity * (mf * cf.x + m * cx),
            1e-12,
            1e-2,
            "G",
        );
    }
}
