//! The fixed-foot dynamics (`zmp_core::dynamics`) of the asymmetric chain of `offset_chain`
//! against independent physics: the subtree moment balance about each joint from the
//! reference motion, the kinetic energy `q_dotᵀ M q_dot / 2` of the mass matrix, the power
//! balance `dE/dt = tau · q_dot`, the fourth order of the RK4 step, and the rig's readings
//! and sub-stepping.

use crate::common;
use crate::offset_chain;
use common::{Trajectory, assert_close};
use offset_chain::{offset_chain, reference};
use zmp_core::{
    Chain, JointState, Link, Sagittal, cop, dynamics, dynamics::FixedFootRig, forward_kinematics,
    reaction,
};

/// Euler's law for the links a joint carries, about that (moving) joint `o_j`, with absolute
/// accelerations: `tau_j = sum_{i >= j} [I_i alpha_i + m_i ((c_i - o_j) × (a_i + g e_z))_y]`,
/// evaluated on the reference motion (finite-difference accelerations), for every joint.
#[test]
fn inverse_dynamics_is_the_moment_balance_of_each_subtree() {
    let chain = offset_chain();
    let g = chain.gravity;
    for seed in 0..10 {
        let traj = Trajectory::<3>::from_seed(1200 + seed);
        let t = 0.19 * seed as f64;
        let tau = dynamics::inverse_dynamics(&chain, &traj.at::<f64>(t));
        let bodies = reference(&chain, &traj, t);
        for (j, tau_j) in tau.iter().enumerate() {
            let o = bodies[j].joint;
            let want: f64 = chain
                .links
                .iter()
                .zip(bodies.iter())
                .skip(j)
                .map(|(l, b)| {
                    let (rx, rz) = (b.c[0] - o[0], b.c[1] - o[1]);
                    l.inertia * b.theta[2] + l.mass * (rz * b.a[0] - rx * (b.a[1] + g))
                })
                .sum();
            assert_close(*tau_j, want, 1e-6, 0.05, &format!("tau_{j}"));
        }
    }
}

/// The linear momentum's Jacobian gives the momentum `sum_j J_j q_dot_j = sum_i m_i v_i` and,
/// with the centripetal part, its rate `a0 + sum_j J_j q_ddot_j = sum_i m_i a_i`
/// (`linear_momentum_rate`), both against the reference motion's finite-difference
/// velocities and accelerations.
#[test]
fn momentum_jacobian_gives_the_momentum_and_its_rate() {
    let chain = offset_chain();
    for seed in 0..10 {
        let traj = Trajectory::<3>::from_seed(1300 + seed);
        let t = 0.23 * seed as f64;
        let joints = traj.at::<f64>(t);
        let state =
            forward_kinematics(&chain, &JointState::at_rest(joints.q).with_rates(joints.qd));
        let jac = dynamics::linear_momentum_jacobian(&chain, &state);
        let bodies = reference(&chain, &traj, t);
        let sum = |f: &dyn Fn(&Link<f64>, &offset_chain::RefBody) -> [f64; 2]| {
            chain
                .links
                .iter()
                .zip(bodies.iter())
                .fold([0.0; 2], |acc, (l, b)| {
                    let v = f(l, b);
                    [acc[0] + v[0], acc[1] + v[1]]
                })
        };
        let momentum = sum(&|l, b| [l.mass * b.v[0], l.mass * b.v[1]]);
        let rate = sum(&|l, b| [l.mass * b.a[0], l.mass * b.a[1]]);
        let p = jac
            .iter()
            .zip(joints.qd.iter())
            .fold(Sagittal::zeros(), |acc, (j, qd)| acc + *j * *qd);
        assert_close(p.x, momentum[0], 1e-7, 1e-3, "P_x");
        assert_close(p.z, momentum[1], 1e-7, 1e-3, "P_z");
        let dp = dynamics::linear_momentum_rate(&chain, &state, &joints.qdd);
        assert_close(dp.x, rate[0], 1e-6, 0.05, "dP_x/dt");
        assert_close(dp.z, rate[1], 1e-6, 0.05, "dP_z/dt");
    }
}

/// The mass matrix is symmetric, and `q_dotᵀ M(q) q_dot / 2` is the kinetic energy
/// `sum (m |v|² + I omega²) / 2` of the reference velocities; `M q_ddot + b` is the inverse
/// dynamics, with `b` the torques at zero acceleration; and `mechanical_energy` is that
/// kinetic energy plus `g sum m z` (links only: the foot does not move).
#[test]
fn mass_matrix_gives_the_kinetic_energy_and_the_torques() {
    let chain = offset_chain();
    for seed in 0..10 {
        let traj = Trajectory::<3>::from_seed(1400 + seed);
        let t = 0.31 * seed as f64;
        let joints = traj.at::<f64>(t);
        let (m, b) = dynamics::mass_matrix_and_bias(&chain, &joints.q, &joints.qd);
        assert!((m - m.transpose()).abs().max() < 1e-12, "M symmetric: {m}");
        let bodies = reference(&chain, &traj, t);
        let kinetic: f64 = chain
            .links
            .iter()
            .zip(bodies.iter())
            .map(|(l, r)| {
                0.5 * l.mass * (r.v[0] * r.v[0] + r.v[1] * r.v[1])
                    + 0.5 * l.inertia * r.theta[1] * r.theta[1]
            })
            .sum();
        let qd = nalgebra::SVector::from(joints.qd);
        assert_close(
            0.5 * qd.dot(&(m * qd)),
            kinetic,
            1e-7,
            1e-3,
            "T = q_dot' M q_dot / 2",
        );
        let potential: f64 = chain
            .links
            .iter()
            .zip(bodies.iter())
            .map(|(l, r)| l.mass * chain.gravity * r.c[1])
            .sum();
        let e = dynamics::mechanical_energy(&chain, &joints);
        assert_close(e, kinetic + potential, 1e-7, 1e-2, "E = T + V");

        let tau = dynamics::inverse_dynamics(&chain, &joints);
        let from_m = m * nalgebra::SVector::from(joints.qdd) + b;
        let rest = dynamics::inverse_dynamics(
            &chain,
            &JointState {
                qdd: [0.0; 3],
                ..joints
            },
        );
        for j in 0..3 {
            assert_close(from_m[j], tau[j], 1e-12, 0.05, "M q_ddot + b = tau");
            assert_close(b[j], rest[j], 1e-12, 0.05, "b = tau at q_ddot = 0");
        }
        let qdd = dynamics::forward_dynamics(&chain, &joints.q, &joints.qd, &tau).unwrap();
        for (got, want) in qdd.iter().zip(joints.qdd.iter()) {
            assert_close(*got, *want, 1e-10, 1.0, "forward inverts inverse");
        }
    }
}

/// Along a trajectory the power of the joint torques is the rate of the mechanical energy:
/// `dE/dt = sum_j tau_j q_dot_j` (the foot is still, so the ground does no work), with `E`
/// by central differences.
#[test]
fn joint_power_is_the_rate_of_mechanical_energy() {
    const EPS: f64 = 1e-5;
    let chain = offset_chain();
    for seed in 0..10 {
        let traj = Trajectory::<3>::from_seed(1600 + seed);
        let t = 0.27 * seed as f64;
        let e = |t: f64| dynamics::mechanical_energy(&chain, &traj.at::<f64>(t));
        let joints = traj.at::<f64>(t);
        let tau = dynamics::inverse_dynamics(&chain, &joints);
        let power: f64 = tau.iter().zip(joints.qd.iter()).map(|(a, b)| a * b).sum();
        let rate = (e(t + EPS) - e(t - EPS)) / (2.0 * EPS);
        assert_close(rate, power, 1e-6, 0.05, "dE/dt = tau . q_dot");
    }
}

/// RK4 is fourth order: over a fixed 0.2 s of the chain swinging under constant torques,
/// the error against a 1/64-step solution falls by ~2⁴ = 16 each time the step halves (a
/// wrong weight or stage makes it first or second order, a ratio of 2 or 4). Also one step
/// of `dt = 0` changes nothing.
#[test]
fn rk4_is_fourth_order() {
    let chain = offset_chain();
    let (q0, qd0, tau) = ([0.2, -0.4, 0.3], [1.0, -2.0, 1.5], [0.8, -0.3, 0.1]);
    let run = |steps: usize| {
        let dt = 0.2 / steps as f64;
        let (mut q, mut qd) = (q0, qd0);
        for _ in 0..steps {
            (q, qd) = dynamics::rk4_step(&chain, &q, &qd, &tau, dt).unwrap();
        }
        (q, qd)
    };
    let fine = run(20 * 64);
    let error = |steps: usize| {
        let (q, qd) = run(steps);
        (0..3)
            .map(|j| (q[j] - fine.0[j]).abs().max((qd[j] - fine.1[j]).abs()))
            .fold(0.0, f64::max)
    };
    let (e1, e2, e3) = (error(20), error(40), error(80));
    for (coarse, finer) in [(e1, e2), (e2, e3)] {
        let ratio = coarse / finer;
        assert!(
            (12.0..20.0).contains(&ratio),
            "errors {e1:e} {e2:e} {e3:e}: ratio {ratio}"
        );
    }
    assert_eq!(
        dynamics::rk4_step(&chain, &q0, &qd0, &tau, 0.0),
        Some((q0, qd0))
    );
}

/// The rig's reading under the torques applied now is the motion they cause: accelerations
/// from the forward dynamics, the reaction and ZMP of that motion, and ideal corner forces
/// that add up to `F_N` with their centre of pressure at the ZMP (y = 0).
#[test]
fn rig_reads_the_motion_its_torques_cause() {
    let chain = offset_chain();
    let q = [0.05, -0.1, 0.2];
    let mut rig = FixedFootRig::at_rest(chain, q);
    assert_eq!((rig.qd, rig.tau), ([0.0; 3], [0.0; 3]));
    // Near the static torques, so that the ZMP stays well inside the corner sensors.
    let hold = dynamics::inverse_dynamics(&chain, &JointState::at_rest(q));
    rig.qd = [0.3, -0.5, 0.4];
    rig.tau = [hold[0] + 0.02, hold[1] - 0.03, hold[2] + 0.01];
    let reading = rig.read().unwrap();
    let qdd = dynamics::forward_dynamics(&chain, &rig.q, &rig.qd, &rig.tau).unwrap();
    assert_eq!(reading.joints.q, rig.q);
    assert_eq!(reading.joints.qd, rig.qd);
    assert_eq!(reading.joints.qdd, qdd);
    assert_eq!(
        dynamics::inverse_dynamics(&chain, &reading.joints).map(|t| (t * 1e9).round()),
        rig.tau.map(|t| (t * 1e9).round())
    );
    let state = forward_kinematics(&chain, &reading.joints);
    assert_eq!(reading.reaction, reaction::ground_reaction(&chain, &state));
    let p = reaction::zmp_from_motion(&chain, &state).unwrap();
    assert_eq!(reading.zmp, Some(p));
    let total: f64 = reading.corner_forces.iter().sum();
    assert_close(
        total,
        reading.reaction.normal,
        1e-12,
        1.0,
        "corner forces add to F_N",
    );
    let c = cop::center_of_pressure(&chain.foot, &reading.corner_forces, 0.5)
        .loaded()
        .unwrap();
    assert_close(c.x, p, 1e-12, 0.01, "CoP of the corner forces = ZMP");
    assert_close(c.y, 0.0, 1e-12, 0.01, "CoP y");
}

/// When the foot would lift off there is no ZMP and the rig reports no corner forces: one
/// upright link spinning at `omega` pulls up on the ankle with `m omega² c_z`, more than the
/// weight `M g` once `omega² > M g / (m c_z)` (~14 rad/s here; 30 is used, 1 keeps the foot
/// loaded). With a singular mass matrix (a point mass on the ankle axis: `I = 0` and the COM
/// on the joint, which `validate` accepts) there is no reading at all and `advance` refuses
/// without moving.
#[test]
fn rig_without_a_zmp_or_without_dynamics() {
    let chain = offset_chain();
    let spinner: Chain<f64, 1> = Chain {
        gravity: chain.gravity,
        foot: chain.foot,
        links: [chain.links[0]],
    };
    let mut rig = FixedFootRig::at_rest(spinner, [0.0]);
    rig.qd = [1.0];
    let loaded = rig.read().unwrap();
    assert!(
        loaded.reaction.normal > 0.0 && loaded.zmp.is_some(),
        "{loaded:?}"
    );
    assert!(loaded.corner_forces.iter().all(|f| *f > 0.0), "{loaded:?}");
    rig.qd = [30.0];
    let flung = rig.read().unwrap();
    assert!(flung.reaction.normal < 0.0, "{flung:?}");
    assert_eq!(flung.zmp, None);
    assert_eq!(flung.corner_forces, [0.0; 4]);

    let point: Chain<f64, 1> = Chain {
        gravity: 9.81,
        foot: chain.foot,
        links: [Link {
            mass: 1.0,
            inertia: 0.0,
            com: Sagittal::zeros(),
            joint: Sagittal::zeros(),
        }],
    };
    assert_eq!(point.validate(), Ok(()));
    let mut rig = FixedFootRig::at_rest(point, [0.3]);
    rig.qd = [0.1];
    assert_eq!(rig.read(), None);
    let before = rig;
    assert!(!rig.advance([1.0], 0.01, 4));
    assert_eq!((rig.q, rig.qd), (before.q, before.qd));
    assert_eq!(
        dynamics::rk4_step(&point, &[0.3], &[0.1], &[1.0], 0.01),
        None
    );
}

/// `advance(tau, dt, n)` holds `tau` and takes `n` RK4 steps of `dt / n` (`n = 0` as 1).
#[test]
fn rig_advance_is_substepped_rk4() {
    let chain = offset_chain();
    let (q0, tau, dt) = ([0.1, -0.2, 0.15], [0.5, -0.2, 0.05], 0.01);
    for n in [0_usize, 1, 3, 8] {
        let mut rig = FixedFootRig::at_rest(chain, q0);
        rig.qd = [0.4, 0.2, -0.3];
        let (mut q, mut qd) = (rig.q, rig.qd);
        for _ in 0..n.max(1) {
            (q, qd) = dynamics::rk4_step(&chain, &q, &qd, &tau, dt / n.max(1) as f64).unwrap();
        }
        assert!(rig.advance(tau, dt, n));
        assert_eq!(rig.tau, tau);
        assert_eq!((rig.q, rig.qd), (q, qd), "{n} substeps");
    }
}
