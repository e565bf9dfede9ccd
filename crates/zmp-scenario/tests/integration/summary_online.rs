//! The summary computed online, one sample at a time, gives the figures of the batch
//! computation over every sample that the summary used to be (kept here as the oracle: the
//! same formulas over the whole series), bit for bit, on built-in scenarios that exercise
//! each figure (a `K_ref` step and its fit, taps, the ZMP lag, saturation).

use zmp_core::Status;
use zmp_scenario::{Flow, Options, Tick, load, run};
use zmp_sim::{EventKind, Sample};

/// The figures of the batch summary over `samples`: `(rms_zmp_error, zmp_lag,
/// max_abs_k_error, steady_state_error, fitted_rate, min_edge_distance, peak_ankle_torque,
/// saturation_time)`.
#[allow(clippy::type_complexity)]
fn batch(
    samples: &[Sample],
    sole: &zmp_core::Sole<f64>,
    dt: f64,
) -> (f64, f64, f64, f64, Option<f64>, f64, f64, f64) {
    let loaded: Vec<&Sample> = samples
        .iter()
        .filter(|s| s.status & Status::UNLOADED.bits() == 0 && s.normal_force_true > 0.0)
        .collect();
    let k_err = |s: &Sample| s.momentum_true - s.momentum_reference;
    let tail = &samples[samples.len() - samples.len() / 5..];
    (
        rms(loaded.iter().map(|s| s.zmp_command - s.cop_x_true)),
        lag(samples, dt),
        samples.iter().map(|s| k_err(s).abs()).fold(0.0, f64::max),
        mean(tail.iter().map(k_err)),
        fitted_rate(samples),
        samples
            .iter()
            .filter(|s| s.normal_force_true > 0.0)
            .map(|s| sole.edge_distance(s.cop_x_true))
            .fold(f64::INFINITY, f64::min),
        samples
            .iter()
            .map(|s| s.ankle().torque_applied.abs())
            .fold(0.0, f64::max),
        samples
            .iter()
            .filter(|s| s.status & Status::SATURATED.bits() != 0)
            .count() as f64
            * dt,
    )
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 { 0.0 } else { s / n as f64 }
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    mean(v.map(|x| x * x)).sqrt()
}

fn lag(samples: &[Sample], dt: f64) -> f64 {
    let max_shift = ((0.1 / dt) as usize).min(samples.len() / 2);
    let cost = |k: usize| {
        rms(samples
            .iter()
            .zip(samples.iter().skip(k))
            .map(|(a, b)| b.cop_x - a.zmp_command))
    };
    let best = (0..=max_shift)
        .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))
        .unwrap_or(0);
    best as f64 * dt
}

fn fitted_rate(samples: &[Sample]) -> Option<f64> {
    let step = samples
        .windows(2)
        .rposition(|w| (w[1].momentum_reference - w[0].momentum_reference).abs() > 1e-12)?
        + 1;
    let after = &samples[step..];
    let tail = &after[after.len() - after.len() / 5..];
    let e_ss = mean(tail.iter().map(|s| s.momentum_true - s.momentum_reference));
    let dev = |s: &Sample| s.momentum_true - s.momentum_reference - e_ss;
    let e0 = dev(after.first()?).abs();
    let floor = 3.0 * tail.iter().map(|s| dev(s).abs()).fold(0.0, f64::max);
    let pts: Vec<(f64, f64)> = after
        .iter()
        .take_while(|s| dev(s).abs() > (0.05 * e0).max(floor))
        .map(|s| (s.time, dev(s).abs().ln()))
        .collect();
    if pts.len() < 10 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let num: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let den: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    Some(-num / den)
}

#[test]
fn online_equals_batch_on_builtin_scenarios() {
    let mut fitted = 0;
    for name in ["momentum-step", "taps", "zmp-sawtooth", "momentum-zero"] {
        let loaded = load(name).unwrap();
        let mut samples = Vec::new();
        let mut keep = |t: &Tick<'_>| {
            samples.push(t.sample.clone());
            Flow::Continue
        };
        let out = run(&loaded, &Options::default(), &mut keep).unwrap();
        let s = &out.summary;
        let model = loaded.model().unwrap().model;
        let dt = loaded.scenario.sim.dt;
        let (rms_zmp, zmp_lag, max_k, steady, rate, edge, torque, saturated) =
            batch(&samples, &model.sole, dt);
        assert_eq!(s.ticks, samples.len() as u64, "{name}");
        assert_eq!(s.duration, samples.last().unwrap().time, "{name}");
        assert_eq!(s.rms_zmp_error, Some(rms_zmp), "{name}");
        assert_eq!(s.zmp_lag, zmp_lag, "{name}");
        assert_eq!(s.max_abs_k_error, max_k, "{name}");
        assert_eq!(s.steady_state_error, Some(steady), "{name}");
        assert_eq!(s.fitted_rate, rate, "{name}");
        assert_eq!(s.min_edge_distance, Some(edge), "{name}");
        assert_eq!(s.peak_ankle_torque, torque, "{name}");
        assert_eq!(s.saturation_time, saturated, "{name}");
        let taps = out
            .events
            .iter()
            .filter(|e| matches!(e.kind, EventKind::DisturbanceStart { .. }))
            .count();
        assert_eq!(s.taps, taps, "{name}");
        fitted += usize::from(rate.is_some());
        if name == "taps" {
            assert!(taps > 0, "the taps scenario has taps");
        }
    }
    assert!(fitted > 0, "no scenario exercised the rate fit");
}
