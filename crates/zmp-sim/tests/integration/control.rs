//! zmp-core's momentum controller in the loop: eq. (15) in the full physics, friction, taps.

use crate::common;

use zmp_sim::{Disturbance, EventKind, Sample, Simulation, Waveform};

const K_REF: f64 = 0.005;

/// Fits `y = a + b exp(-k (t - t0))` to `(t, y)` points: `(k, a)` with the least squared
/// residual (`k` by a fine scan, `a` and `b` by linear least squares for each `k`).
fn fit_exponential(points: &[(f64, f64)], t0: f64) -> (f64, f64) {
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for i in 0..=20_000 {
        let k = 2.0 + f64::from(i) * 0.001;
        let n = points.len() as f64;
        let (mut se, mut see, mut sy, mut sey) = (0.0, 0.0, 0.0, 0.0);
        for (t, y) in points {
            let e = (-k * (t - t0)).exp();
            se += e;
            see += e * e;
            sy += y;
            sey += e * y;
        }
        let det = n * see - se * se;
        let a = (see * sy - se * sey) / det;
        let b = (n * sey - se * sy) / det;
        let residual: f64 = points
            .iter()
            .map(|(t, y)| (y - a - b * (-k * (t - t0)).exp()).powi(2))
            .sum();
        if residual < best.0 {
            best = (residual, k, a);
        }
    }
    (best.1, best.2)
}

fn step_run(coulomb: f64, duration: f64) -> Vec<Sample> {
    let mut config = common::frictionless(common::leg());
    config.joint_mut("ankle").coulomb = Some(coulomb);
    config.duration = duration;
    config.sensors = common::ideal_sensors();
    config.k_ref = Waveform::Step {
        before: 0.0,
        after: K_REF,
        time: 0.1,
    };
    let out = Simulation::new(config).unwrap().run();
    assert!(out.fall_time.is_none(), "{:?}", out.events);
    out.samples
}

#[test]
fn momentum_follows_a_step_of_k_ref_with_rate_k() {
    let gain = 10.0;
    let samples = step_run(0.0, 0.6);
    // K = K_inf - (K_inf - K_0) exp(-k (t - t0)) with t0 = 0.1 s: fit k and K_inf.
    let points: Vec<(f64, f64)> = samples
        .iter()
        .filter(|s| s.time > 0.1 && s.time < 0.6)
        .map(|s| (s.time, s.momentum_true))
        .collect();
    let (rate, k_inf) = fit_exponential(&points, 0.1);
    let error = (rate - gain).abs() / gain;
    println!(
        "K_ref step: fitted rate {rate:.3} 1/s for k = {gain} ({:.2} % off), K_inf {k_inf:.6} for K_ref {K_REF}",
        error * 100.0
    );
    assert!(error < 0.05, "fitted rate {rate} 1/s, expected {gain}");
    assert!(
        (k_inf - K_REF).abs() < 0.05 * K_REF,
        "K converges to {k_inf}"
    );
    let last = samples.last().unwrap();
    assert!((last.momentum_true - K_REF).abs() < 0.05 * K_REF);
}

#[test]
fn ankle_friction_leaves_a_small_steady_error() {
    let coulomb = 0.01;
    let samples = step_run(coulomb, 0.8);
    let tail: Vec<&Sample> = samples.iter().filter(|s| s.time > 0.6).collect();
    let mean = tail.iter().map(|s| s.momentum_true).sum::<f64>() / tail.len() as f64;
    let error = mean - K_REF;
    let spread = tail
        .iter()
        .map(|s| (s.momentum_true - mean).abs())
        .fold(0.0, f64::max);
    println!(
        "ankle Coulomb friction {coulomb} N m, K_ref {K_REF}: steady K = {mean:.6} N m s, error {error:.6} ({:.1} %), spread {spread:.2e}",
        100.0 * error / K_REF
    );
    // Converged (flat tail), with an error that is small but there: friction opposes the
    // forward rotation, and an ankle torque error tau_f shifts dK/dt by -tau_f, so the
    // equilibrium sits about tau_f / k below K_ref.
    assert!(spread < 0.05 * K_REF, "not converged: spread {spread}");
    assert!(
        error < -0.01 * K_REF,
        "friction must leave K below K_ref (error {error})"
    );
    let predicted = -coulomb / 10.0;
    assert!(
        (error - predicted).abs() < 0.3 * predicted.abs(),
        "steady error {error}, predicted {predicted}"
    );
}

#[test]
fn the_paper_leg_with_real_sensors_tracks_k_ref_with_a_small_error() {
    // The URDF's ankle friction (0.004 N m Coulomb + 5e-4 N m s/rad viscous), the FSR and
    // encoder models, K_ref = 0.005 N m s from t = 0.1 s (Fig. 13).
    let mut config = common::leg();
    config.duration = 0.8;
    config.k_ref = Waveform::Step {
        before: 0.0,
        after: K_REF,
        time: 0.1,
    };
    let out = Simulation::new(config).unwrap().run();
    assert!(out.fall_time.is_none(), "{:?}", out.events);
    let tail: Vec<&Sample> = out.samples.iter().filter(|s| s.time > 0.6).collect();
    let mean = tail.iter().map(|s| s.momentum_true).sum::<f64>() / tail.len() as f64;
    let estimated = tail.iter().map(|s| s.momentum).sum::<f64>() / tail.len() as f64;
    let error = mean - K_REF;
    println!(
        "URDF ankle friction, real sensors, K_ref {K_REF}: steady K = {mean:.6} (estimate {estimated:.6}) N m s, error {error:.6} ({:.1} %)",
        100.0 * error / K_REF
    );
    assert!(error.abs() < 0.2 * K_REF, "steady error {error}");
}

#[test]
fn taps_at_a_b_c_are_absorbed_and_reported() {
    let mut config = common::leg();
    config.duration = 2.0;
    config.disturbances = ["A", "B", "C"]
        .iter()
        .enumerate()
        .map(|(i, p)| Disturbance::Pulse {
            point: p.to_string(),
            time: 0.3 + 0.5 * i as f64,
            duration: 0.01,
            force: [1.0, 0.0, 0.0],
        })
        .collect();
    let out = Simulation::new(config).unwrap().run();
    assert!(out.fall_time.is_none(), "{:?}", out.events);
    let starts: Vec<f64> = out
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::DisturbanceStart { .. }))
        .map(|e| e.time)
        .collect();
    assert_eq!(starts.len(), 3, "{:?}", out.events);
    assert!((starts[0] - 0.3).abs() < 1.5e-3);
    // Each tap kicks K by about F d (0.01 N s at ~0.3 m: a few mN m s); K returns to 0.
    let peak = out
        .samples
        .iter()
        .filter(|s| s.time > 0.3 && s.time < 0.4)
        .map(|s| s.momentum_true)
        .fold(0.0, f64::max);
    assert!(peak > 1e-3, "tap at A did not move K (peak {peak})");
    let end = out.samples.last().unwrap();
    assert!(
        end.momentum_true.abs() < 0.2 * peak,
        "K did not recover: {}",
        end.momentum_true
    );
}
