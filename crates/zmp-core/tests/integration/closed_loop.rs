//! The paper's central claim, eq. (15): under the law of eq. (14) with gain `k`, the momentum
//! about `Psi` converges to its reference at the rate `k`, `dK/dt = k (K_ref - K)`.
//!
//! The leg stands on a fixed foot and is integrated with its Lagrangian dynamics
//! (`dynamics::rk4_step`, four RK4 substeps per 1 ms tick). The only ankle input is the
//! controller's torque; the knee is a PD servo following a sinusoid. The controller sees only
//! what sensors would give: the joint angles and rates, and four corner forces made from the
//! ground reaction and the ZMP of the current motion. The fitted exponential rate must be
//! within 2% of `k` — the test that proves the signs right.

use zmp_core::{
    ControllerConfig, MomentumController, TangentialForce, TickInput, dynamics::FixedFootRig,
    forward_kinematics, momentum, reference::DESKTOP_LEG,
};

const DT: f64 = 1e-3;
const SUBSTEPS: usize = 4;

struct Run {
    /// `(t, K_true, K_ref)` per tick.
    samples: Vec<(f64, f64, f64)>,
    max_clamped_ticks: usize,
}

/// The knee's PD servo on a 0.5 Hz, 0.3 rad sinusoid that fades in over the first 0.1 s
/// (the smooth start of the paper's Fig. 9), N m.
fn knee_servo(t: f64, q: f64, qd: f64) -> f64 {
    use std::f64::consts::PI;
    let (amp, w, t_in) = (0.3, 2.0 * PI * 0.5, 0.1);
    let (e, ed) = if t < t_in {
        (
            0.5 - 0.5 * (PI * t / t_in).cos(),
            0.5 * PI / t_in * (PI * t / t_in).sin(),
        )
    } else {
        (1.0, 0.0)
    };
    let (s, c) = (w * t).sin_cos();
    let (q_ref, qd_ref) = (amp * e * s, amp * (ed * s + e * w * c));
    8.0 * (q_ref - q) + 0.3 * (qd_ref - qd)
}

fn run(
    gain: f64,
    phi1: f64,
    k_ref_step: f64,
    tangential: TangentialForce<f64>,
    seconds: f64,
) -> Run {
    let chain = DESKTOP_LEG;
    let mut config = ControllerConfig::for_chain(&chain);
    config.gain = gain;
    config.phi1 = phi1;
    config.tangential_force = tangential;
    config.torque_limit = 10.0;
    let mut ctl = MomentumController::new(chain, config).unwrap();
    let mut rig = FixedFootRig::at_rest(chain, [0.0, 0.0]);
    rig.tau = [0.0, knee_servo(0.0, 0.0, 0.0)];
    let mut samples = Vec::new();
    let mut clamped = 0;
    let ticks = (seconds / DT).round() as usize;
    for n in 0..ticks {
        let t = n as f64 * DT;
        // The ground reaction under the torques acting right now.
        let reading = rig.read().unwrap();
        let forces = reading.corner_forces;
        assert!(
            forces.iter().all(|f| *f > 0.0),
            "the foot would tip at t = {t}: {reading:?}"
        );
        let state = forward_kinematics(&chain, &reading.joints);
        let k_true = momentum::angular_momentum_psi(&chain, &state, phi1);
        let k_ref = if t >= 0.2 { k_ref_step } else { 0.0 };
        samples.push((t, k_true, k_ref));

        let (q, qd) = (rig.q, rig.qd);
        let out = ctl.tick(&TickInput {
            q,
            qd,
            corner_forces: forces,
            k_ref,
            torques: rig.tau,
        });
        assert!(out.status.law_applied(), "t = {t}: {:?}", out.status);
        if out.status.contains(zmp_core::Status::CLAMPED) {
            clamped += 1;
        }
        assert!(rig.advance([out.ankle_torque, knee_servo(t, q[1], qd[1])], DT, SUBSTEPS));
    }
    Run {
        samples,
        max_clamped_ticks: clamped,
    }
}

/// Least-squares slope of `ln |K - K_ref|` over the ticks after the step whose error is still
/// above 3% of the initial one: the fitted convergence rate, 1/s.
fn fitted_rate(run: &Run, t_step: f64) -> f64 {
    let after: Vec<_> = run.samples.iter().filter(|s| s.0 >= t_step).collect();
    let e0 = (after[0].1 - after[0].2).abs();
    let pts: Vec<(f64, f64)> = after
        .iter()
        .take_while(|s| (s.1 - s.2).abs() > 0.03 * e0)
        .map(|s| (s.0, (s.1 - s.2).abs().ln()))
        .collect();
    assert!(pts.len() > 20, "too few points to fit: {}", pts.len());
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / n, sy / n);
    let (num, den) = pts.iter().fold((0.0, 0.0), |a, p| {
        (a.0 + (p.0 - mx) * (p.1 - my), a.1 + (p.0 - mx) * (p.0 - mx))
    });
    -num / den
}

fn check(gain: f64, phi1: f64, tangential: TangentialForce<f64>) {
    let k_ref = 0.005;
    let r = run(gain, phi1, k_ref, tangential, 0.2 + 5.0 / gain);
    let rate = fitted_rate(&r, 0.2);
    let rel = (rate - gain).abs() / gain;
    eprintln!(
        "k = {gain}, phi1 = {phi1}: fitted rate {rate:.4} /s ({:.2}% off)",
        rel * 100.0
    );
    assert!(
        rel < 0.02,
        "k = {gain}, phi1 = {phi1}: fitted rate {rate} is {:.2}% off",
        rel * 100.0
    );
    assert_eq!(
        r.max_clamped_ticks, 0,
        "the law was clamped: the test would not show eq. 15"
    );
    // Before the step, with K_ref = 0, K stays near zero while the knee swings. What it does
    // stray (up to 2% of K_ref at phi1 = 0.15, 4e-9 relative at phi1 = 0) is phi1 times the
    // lag of the F_T estimate.
    let before = r
        .samples
        .iter()
        .filter(|s| s.0 < 0.2)
        .map(|s| s.1.abs())
        .fold(0.0, f64::max);
    eprintln!("max |K| before the step: {before:e} N m s");
    assert!(
        before < 0.05 * k_ref,
        "K strayed to {before} before the step"
    );
    // And it ends at the reference.
    let last = r.samples.last().unwrap();
    assert!(
        (last.1 - k_ref).abs() < 0.02 * k_ref,
        "K ended at {} not {k_ref}",
        last.1
    );
}

/// The `F_T` estimate with a 100 Hz filter: the sensors here are noise-free, so the filter
/// can be wider than the 30 Hz default meant for real encoders.
const FT: TangentialForce<f64> = TangentialForce::MomentumDerivative { cutoff: 100.0 };

#[test]
fn momentum_converges_at_rate_k_gain_5_psi_on_ground() {
    check(5.0, DESKTOP_LEG.foot.ankle_height, FT);
}

#[test]
fn momentum_converges_at_rate_k_gain_20_psi_on_ground() {
    check(20.0, DESKTOP_LEG.foot.ankle_height, FT);
}

#[test]
fn momentum_converges_at_rate_k_gain_10_psi_at_ankle() {
    // phi1 = 0: F_T does not enter the torque at all.
    check(10.0, 0.0, TangentialForce::Zero);
}

#[test]
fn momentum_converges_at_rate_k_gain_10_psi_deep() {
    check(10.0, 0.15, FT);
}

/// A negative gain would turn the loop into the runaway of the paper's printed eq. (13)
/// combined with eq. (12); it is refused as a configuration error.
#[test]
fn negative_gain_is_refused() {
    let chain = DESKTOP_LEG;
    let mut config = ControllerConfig::for_chain(&chain);
    config.gain = -5.0;
    assert_eq!(
        MomentumController::new(chain, config).unwrap_err(),
        zmp_core::ConfigError::Gain
    );
}
