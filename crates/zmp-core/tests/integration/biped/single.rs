//! Single support is the paper's law on the stance chain: the existing controller, built on
//! the chain from the stance foot, balances the biped on one foot with the other leg lifted
//! 2 cm and swinging, and `K` about the stance foot's `Psi` follows a step of `K_ref` at the
//! rate `k` (eq. 15, within 2%), on the fixed-foot rig (Lagrangian dynamics, RK4).

use zmp_core::biped::{DESKTOP_BIPED, Side, from_stance, swing_leg_angles, to_stance};
use zmp_core::{
    ControllerConfig, JointState, MomentumController, Sagittal, TangentialForce, TickInput,
    dynamics::FixedFootRig, forward_kinematics, momentum,
};

const DT: f64 = 1e-3;

/// PD servos on the five joints above the ankle (chain order): the stance knee and hip hold
/// 0, the swing leg holds `lifted` plus a fading-in swing of its hip and knee.
fn servos(t: f64, q: &[f64; 6], qd: &[f64; 6], lifted: &[f64; 3]) -> [f64; 5] {
    use std::f64::consts::PI;
    let fade = if t < 0.1 {
        0.5 - 0.5 * (PI * t / 0.1).cos()
    } else {
        1.0
    };
    let swing = (2.0 * PI * 0.5 * t).sin() * fade;
    let target = [
        0.0,
        0.0,
        lifted[0] + 0.1 * swing,
        lifted[1] + 0.15 * swing,
        lifted[2],
    ];
    let gains = [(20.0, 0.5), (20.0, 0.5), (8.0, 0.3), (8.0, 0.3), (4.0, 0.1)];
    std::array::from_fn(|j| {
        let (kp, kd) = gains[j];
        kp * (target[j] - q[j + 1]) - kd * qd[j + 1]
    })
}

#[test]
fn the_stance_chain_runs_the_papers_law_on_one_foot() {
    let stance = Side::Left;
    let chain = DESKTOP_BIPED.stance_chain(stance);
    let (gain, phi1, k_step) = (10.0, chain.foot.ankle_height, 0.01);
    let mut config = ControllerConfig::for_chain(&chain);
    config.gain = gain;
    config.phi1 = phi1;
    config.torque_limit = 10.0;
    config.tangential_force = TangentialForce::MomentumDerivative { cutoff: 100.0 };
    let mut ctl = MomentumController::new(chain, config).unwrap();
    // The swing foot 2 cm up, flat, below its hip (the swing leg's inverse kinematics).
    let rest = forward_kinematics(&chain, &JointState::at_rest([0.0; 6]));
    let target = rest.links[5].joint + Sagittal::new(0.0, 0.02);
    let lifted = swing_leg_angles(&chain, &rest, target, true).unwrap();
    let q0 = [0.0, 0.0, 0.0, lifted[0], lifted[1], lifted[2]];
    let mut rig = FixedFootRig::at_rest(chain, q0);
    let mut samples = Vec::new();
    let t_step = 0.5;
    for n in 0..((t_step + 1.0) / DT) as usize {
        let t = n as f64 * DT;
        let reading = rig.read().unwrap();
        assert!(
            reading.corner_forces.iter().all(|f| *f > 0.0),
            "tips at {t}"
        );
        let state = forward_kinematics(&chain, &reading.joints);
        let k_true = momentum::angular_momentum_psi(&chain, &state, phi1);
        let k_ref = if t >= t_step { k_step } else { 0.0 };
        samples.push((t, k_true, k_ref));
        // The encoders in URDF order, as a robot gives them, read onto the stance chain.
        let (enc_q, enc_qd) = (from_stance(stance, &rig.q), from_stance(stance, &rig.qd));
        let out = ctl.tick(&TickInput {
            q: to_stance(stance, &enc_q),
            qd: to_stance(stance, &enc_qd),
            corner_forces: reading.corner_forces,
            k_ref,
            torques: rig.tau,
        });
        assert!(out.status.is_ok(), "t = {t}: {:?}", out.status);
        let s = servos(t, &rig.q, &rig.qd, &lifted);
        let tau = [out.ankle_torque, s[0], s[1], s[2], s[3], s[4]];
        // The URDF's stance ankle motor torque is the chain's negated.
        assert_eq!(
            from_stance(stance, &tau)[stance.index(2)],
            -out.ankle_torque
        );
        assert!(rig.advance(tau, DT, 4));
    }
    // Before the step K stays near 0 while the free leg swings; after it, the error decays
    // at the rate k.
    let before = samples
        .iter()
        .filter(|s| s.0 < t_step)
        .map(|s| s.1.abs())
        .fold(0.0, f64::max);
    assert!(before < 0.05 * k_step, "K strayed to {before}");
    let after: Vec<_> = samples.iter().filter(|s| s.0 >= t_step).collect();
    let e0 = (after[0].1 - after[0].2).abs();
    let pts: Vec<(f64, f64)> = after
        .iter()
        .take_while(|s| (s.1 - s.2).abs() > 0.03 * e0)
        .map(|s| (s.0, (s.1 - s.2).abs().ln()))
        .collect();
    assert!(pts.len() > 20);
    let n = pts.len() as f64;
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let (num, den) = pts.iter().fold((0.0, 0.0), |a, p| {
        (a.0 + (p.0 - mx) * (p.1 - my), a.1 + (p.0 - mx) * (p.0 - mx))
    });
    let rate = -num / den;
    eprintln!(
        "biped on one foot: fitted rate {rate:.3} /s for k = {gain}; max |K| before {before:e}"
    );
    assert!((rate - gain).abs() < 0.02 * gain, "rate {rate}");
}
