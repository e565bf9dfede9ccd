//! The figures a run is judged by, computed from its samples and events.

use serde::Serialize;
use zmp_core::{Sole, Status};
use zmp_sim::{EventKind, Sample};

/// What a run showed. `None` where a figure does not apply (e.g. no `K_ref` step to fit).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Summary {
    /// Simulated time, s.
    pub duration: f64,
    /// RMS of commanded ZMP minus true CoP over loaded ticks, m (Fig. 4 / Fig. 11).
    pub rms_zmp_error: f64,
    /// Lag of the measured CoP behind the commanded ZMP by cross-correlation, s.
    pub zmp_lag: f64,
    /// `max |K_true - K_ref|` over the run, N m s.
    pub max_abs_k_error: f64,
    /// Mean of `K_true - K_ref` over the last fifth of the run, N m s (Fig. 13).
    pub steady_state_error: f64,
    /// The controller gain `k`, 1/s.
    pub gain: f64,
    /// Exponential rate fitted to `K` after the last `K_ref` step, 1/s.
    pub fitted_rate: Option<f64>,
    /// Smallest distance of the true CoP to the heel or toe edge, m (negative: outside).
    pub min_edge_distance: f64,
    /// Peak `|ankle torque applied|`, N m.
    pub peak_ankle_torque: f64,
    /// Time the controller's torque was saturated, s.
    pub saturation_time: f64,
    /// Taps (disturbances) that started.
    pub taps: usize,
    /// Taps followed by no fall within 1 s.
    pub taps_survived: usize,
    /// Whether the leg fell.
    pub fell: bool,
    /// When it fell, s.
    pub fall_time: Option<f64>,
}

impl Summary {
    /// Computes the summary of a run.
    pub fn of(
        samples: &[Sample],
        events: &[zmp_sim::Event],
        sole: &Sole<f64>,
        gain: f64,
        dt: f64,
    ) -> Self {
        let loaded: Vec<&Sample> = samples
            .iter()
            .filter(|s| s.status & Status::UNLOADED.bits() == 0 && s.normal_force_true > 0.0)
            .collect();
        let rms_zmp_error = rms(loaded.iter().map(|s| s.zmp_command - s.cop_x_true));
        let k_err = |s: &Sample| s.momentum_true - s.momentum_reference;
        let max_abs_k_error = samples.iter().map(|s| k_err(s).abs()).fold(0.0, f64::max);
        let tail = &samples[samples.len() - samples.len() / 5..];
        let steady_state_error = mean(tail.iter().map(k_err));
        let fall_time = events.iter().find_map(|e| match e.kind {
            EventKind::Fall(_) => Some(e.time),
            _ => None,
        });
        let tap_times: Vec<f64> = events
            .iter()
            .filter(|e| matches!(e.kind, EventKind::DisturbanceStart { .. }))
            .map(|e| e.time)
            .collect();
        let taps_survived = tap_times
            .iter()
            .filter(|t| fall_time.is_none_or(|f| f > **t + 1.0))
            .count();
        Self {
            duration: samples.last().map_or(0.0, |s| s.time),
            rms_zmp_error,
            zmp_lag: lag(samples, dt),
            max_abs_k_error,
            steady_state_error,
            gain,
            fitted_rate: fitted_rate(samples),
            min_edge_distance: samples
                .iter()
                .filter(|s| s.normal_force_true > 0.0)
                .map(|s| sole.edge_distance(s.cop_x_true))
                .fold(f64::INFINITY, f64::min),
            peak_ankle_torque: samples
                .iter()
                .map(|s| s.ankle().torque_applied.abs())
                .fold(0.0, f64::max),
            saturation_time: samples
                .iter()
                .filter(|s| s.status & Status::SATURATED.bits() != 0)
                .count() as f64
                * dt,
            taps: tap_times.len(),
            taps_survived,
            fell: fall_time.is_some(),
            fall_time,
        }
    }

    /// The summary as `(label, value)` rows for the table.
    pub fn rows(&self) -> Vec<(&'static str, String)> {
        let opt =
            |v: Option<f64>, unit: &str| v.map_or("-".to_owned(), |v| format!("{v:.4} {unit}"));
        vec![
            ("duration", format!("{:.3} s", self.duration)),
            (
                "RMS ZMP tracking error",
                format!("{:.3} mm", self.rms_zmp_error * 1e3),
            ),
            ("ZMP lag", format!("{:.1} ms", self.zmp_lag * 1e3)),
            (
                "max |K - K_ref|",
                format!("{:.3e} N m s", self.max_abs_k_error),
            ),
            (
                "steady-state K error",
                format!("{:.3e} N m s", self.steady_state_error),
            ),
            (
                "fitted rate (k)",
                format!("{} (k = {} /s)", opt(self.fitted_rate, "/s"), self.gain),
            ),
            (
                "min ZMP distance to sole edge",
                format!("{:.2} mm", self.min_edge_distance * 1e3),
            ),
            (
                "peak ankle torque",
                format!("{:.4} N m", self.peak_ankle_torque),
            ),
            ("torque saturated", format!("{:.3} s", self.saturation_time)),
            (
                "taps survived",
                format!("{} of {}", self.taps_survived, self.taps),
            ),
            (
                "fell",
                self.fall_time
                    .map_or("no".into(), |t| format!("yes, at {t:.3} s")),
            ),
        ]
    }
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 { 0.0 } else { s / n as f64 }
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    mean(v.map(|x| x * x)).sqrt()
}

/// The shift (0–100 ms) that best aligns the measured CoP with the commanded ZMP.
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

/// Least-squares rate of `ln |e - e_ss|` after the last step of `K_ref`, with `e = K - K_ref`
/// and `e_ss` its mean over the last fifth of the run (friction leaves a steady error), over
/// the ticks whose deviation is still above 5% of the initial one and 3x the final spread.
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
