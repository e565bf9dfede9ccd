//! The fixed-foot dynamics against conservation of energy and a closed-form pendulum.

use zmp_core::{Chain, JointState, Link, Sagittal, dynamics, reference::DESKTOP_LEG};

/// With no torques the chain falls, and its mechanical energy is conserved by the dynamics
/// (RK4 at 0.1 ms keeps it to 1e-9 relative over 0.3 s of a fast fall).
#[test]
fn energy_is_conserved_without_torques() {
    let chain = DESKTOP_LEG;
    let (mut q, mut qd) = ([0.1, -0.3], [0.5, 1.0]);
    let e0 = dynamics::mechanical_energy(
        &chain,
        &JointState {
            q,
            qd,
            qdd: [0.0; 2],
        },
    );
    let mut fell = 0.0f64;
    for _ in 0..3000 {
        (q, qd) = dynamics::rk4_step(&chain, &q, &qd, &[0.0, 0.0], 1e-4).unwrap();
        fell = fell.max(q[0].abs());
    }
    let e1 = dynamics::mechanical_energy(
        &chain,
        &JointState {
            q,
            qd,
            qdd: [0.0; 2],
        },
    );
    assert!(
        fell > 0.3,
        "the leg did not move enough to test anything: {fell}"
    );
    assert!(((e1 - e0) / e0).abs() < 1e-9, "energy {e0} -> {e1}");
}

/// A single rigid link hanging below its joint (COM at z = -d) swings with the small-angle
/// period `2 pi sqrt(I_point / (m g d))`.
#[test]
fn hanging_link_has_the_pendulum_period() {
    let (m, i, d) = (0.5, 1e-3, 0.2);
    let chain: Chain<f64, 1> = Chain {
        gravity: 9.81,
        foot: DESKTOP_LEG.foot,
        links: [Link {
            mass: m,
            inertia: i,
            com: Sagittal::new(0.0, -d),
            joint: Sagittal::zeros(),
        }],
    };
    let period = 2.0 * std::f64::consts::PI * ((i + m * d * d) / (m * 9.81 * d)).sqrt();
    let dt = 1e-4;
    let (mut q, mut qd) = ([1e-3], [0.0]);
    let (mut t, mut crossings) = (0.0, Vec::new());
    while crossings.len() < 3 {
        let prev = q[0];
        (q, qd) = dynamics::rk4_step(&chain, &q, &qd, &[0.0], dt).unwrap();
        t += dt;
        if prev > 0.0 && q[0] <= 0.0 || prev < 0.0 && q[0] >= 0.0 {
            crossings.push(t - dt * q[0] / (q[0] - prev));
        }
    }
    let measured = crossings[2] - crossings[0];
    assert!(
        (measured - period).abs() < 1e-6 * period,
        "{measured} vs {period}"
    );
}
