//! The figures a run is judged by, computed online from its samples (one at a time, in
//! bounded memory) and its events.

use serde::Serialize;
use zmp_core::{Sole, Status};
use zmp_sim::{EventKind, Sample};

/// What a run showed. `None` where a figure has no data (no loaded tick, no tick in the
/// last fifth of the run) or does not apply (no `K_ref` step to fit); an expectation on a
/// figure with no data fails.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Summary {
    /// Ticks run.
    pub ticks: u64,
    /// Simulated time, s.
    pub duration: f64,
    /// RMS of commanded ZMP minus true CoP over loaded ticks, m (Fig. 4 / Fig. 11).
    pub rms_zmp_error: Option<f64>,
    /// Lag of the measured CoP behind the commanded ZMP by cross-correlation, s.
    pub zmp_lag: f64,
    /// `max |K_true - K_ref|` over the run, N m s.
    pub max_abs_k_error: f64,
    /// Mean of `K_true - K_ref` over the last fifth of the run, N m s (Fig. 13).
    pub steady_state_error: Option<f64>,
    /// The controller gain `k`, 1/s.
    pub gain: f64,
    /// Exponential rate fitted to `K` after the last `K_ref` step, 1/s.
    pub fitted_rate: Option<f64>,
    /// Overshoot of `K_true` past the last `K_ref` step, as a fraction of the step (0 if it
    /// never passed it).
    pub overshoot: Option<f64>,
    /// RMS of the tick-to-tick change of the ankle torque command over loaded ticks, N m:
    /// the chatter that sensor noise puts into the command.
    pub torque_jitter: Option<f64>,
    /// RMS of the controller's `K` estimate minus the true `K`, N m s.
    pub rms_k_estimate_error: f64,
    /// `max |K_true|` over the run, N m s.
    pub max_abs_k: f64,
    /// Smallest distance of the true CoP to the heel or toe edge over the loaded ticks, m
    /// (negative: outside).
    pub min_edge_distance: Option<f64>,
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

/// The summary of a run computed online, fed one sample per tick in memory bounded
/// whatever the duration: every figure is a running sum, count, minimum or maximum, except
///
/// - the ZMP lag, which keeps the last `0.1 s / dt` commanded ZMPs and one running sum per
///   shift, and
/// - the fitted rate, which keeps `(t, K - K_ref)` from the last `K_ref` step on, at most
///   [`MAX_FIT_TICKS`] of them (the fit uses the ticks whose deviation is above its
///   threshold, a prefix of those: an exponential at rate `k` falls below 5% in
///   `ln 20 / k`, 0.3 s at `k = 10 /s`).
///
/// "The last fifth of the run" is the last fifth of the ticks the run is planned to last
/// (`round(duration / dt)`), so the figures of a run that reaches its end are those of the
/// whole series; a run stopped earlier (a fall with `stop_on_fall`, Ctrl-C) has fewer ticks
/// of its last fifth, or none (then the figures over it are `None`).
#[derive(Clone, Debug)]
pub struct Accumulator {
    sole: Sole<f64>,
    gain: f64,
    dt: f64,
    planned: u64,
    ticks: u64,
    time: f64,
    zmp_error: Mean,
    max_abs_k_error: f64,
    tail: Tail,
    min_edge_distance: Option<f64>,
    peak_ankle_torque: f64,
    saturated: u64,
    lag: Lag,
    fit: Option<Fit>,
    last_reference: Option<f64>,
    jitter: Mean,
    last_torque: Option<f64>,
    k_estimate_error: Mean,
    max_abs_k: f64,
}

/// The most ticks after the last `K_ref` step the rate fit keeps (16 B each: 1 MiB).
pub const MAX_FIT_TICKS: usize = 1 << 16;

/// A running mean `sum / n`, summed in tick order.
#[derive(Clone, Copy, Debug, Default)]
struct Mean {
    sum: f64,
    n: u64,
}

impl Mean {
    fn push(&mut self, x: f64) {
        self.sum += x;
        self.n += 1;
    }

    /// `None` over no value.
    fn get(self) -> Option<f64> {
        (self.n > 0).then(|| self.sum / self.n as f64)
    }
}

/// `K - K_ref` over the last fifth of a planned span of ticks: from tick `from` (0-based,
/// counted from the run's start) on, its mean, minimum and maximum.
#[derive(Clone, Copy, Debug)]
struct Tail {
    from: u64,
    mean: Mean,
    min: f64,
    max: f64,
}

/// The first tick (0-based) of the last fifth of the ticks `start..end`:
/// `end - (end - start) / 5`.
pub fn tail_start(start: u64, end: u64) -> u64 {
    end - (end - start) / 5
}

/// The time (s) from which [`Summary::steady_state_error`] averages, for a run planned to
/// last `duration` s at ticks of `dt` s (`round(duration / dt)` ticks): the sample time of
/// the first tick of the last fifth (tick `i` ends at `(i + 1) dt`).
pub fn steady_window_start(duration: f64, dt: f64) -> f64 {
    // A plan of no tick has no window; the saturating cast gives 0 for NaN.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let planned = (duration / dt).round().max(1.0) as u64;
    (tail_start(0, planned) + 1) as f64 * dt
}

impl Tail {
    /// The last fifth of the ticks `start..end` (see [`tail_start`]).
    fn of(start: u64, end: u64) -> Self {
        Self {
            from: tail_start(start, end),
            mean: Mean::default(),
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }

    fn push(&mut self, tick: u64, e: f64) {
        if tick >= self.from {
            self.mean.push(e);
            self.min = self.min.min(e);
            self.max = self.max.max(e);
        }
    }
}

/// The cross-correlation of the measured CoP with the commanded ZMP: for each shift `k`
/// (ticks, `0..=max`), the running sum of `(cop_x[i + k] - zmp_command[i])^2` over `i`.
#[derive(Clone, Debug)]
struct Lag {
    /// The last `max + 1` commanded ZMPs, newest last.
    commands: std::collections::VecDeque<f64>,
    sums: Vec<Mean>,
}

impl Lag {
    fn new(dt: f64) -> Self {
        // As many shifts as 100 ms holds (the saturating cast gives 0 for a dt above it).
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let max = (0.1 / dt) as usize;
        Self {
            commands: std::collections::VecDeque::with_capacity(max + 1),
            sums: vec![Mean::default(); max + 1],
        }
    }

    fn push(&mut self, zmp_command: f64, cop_x: f64) {
        if self.commands.len() == self.sums.len() {
            self.commands.pop_front();
        }
        self.commands.push_back(zmp_command);
        for (k, command) in self.commands.iter().rev().enumerate() {
            let d = cop_x - command;
            self.sums[k].push(d * d);
        }
    }

    /// The shift (0–100 ms, at most half the run) that best aligns the measured CoP with the
    /// commanded ZMP, s: the first shift of least RMS.
    fn best(&self, ticks: u64, dt: f64) -> f64 {
        let half = usize::try_from(ticks / 2).unwrap_or(usize::MAX);
        let cost = |k: usize| self.sums[k].get().unwrap_or(0.0).sqrt();
        let best = (0..self.sums.len().min(half + 1))
            .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))
            .unwrap_or(0);
        best as f64 * dt
    }
}

/// The exponential fit after the last `K_ref` step (see [`Accumulator`]).
#[derive(Clone, Debug)]
struct Fit {
    /// `(t, K - K_ref)` of the ticks from the step on, at most [`MAX_FIT_TICKS`].
    after: Vec<(f64, f64)>,
    /// The last fifth of the ticks from the step to the planned end.
    tail: Tail,
    /// The step `K_ref(after) - K_ref(before)`, N m s.
    step: f64,
    /// The largest `(K - K_ref) sign(step)` since the step, N m s.
    past: f64,
}

impl Fit {
    /// Least-squares rate of `ln |e - e_ss|` after the step, with `e = K - K_ref` and `e_ss`
    /// its mean over the last fifth of the ticks after it (friction leaves a steady error),
    /// over the ticks whose deviation is still above 5% of the initial one and 3x the final
    /// spread, 1/s. `None` with fewer than 10 such ticks.
    fn rate(&self) -> Option<f64> {
        let e_ss = self.tail.mean.get()?;
        let dev = |e: f64| e - e_ss;
        let e0 = dev(self.after.first()?.1).abs();
        // max |e - e_ss| over the tail is at its largest or smallest e.
        let floor = 3.0 * dev(self.tail.max).abs().max(dev(self.tail.min).abs());
        let pts: Vec<(f64, f64)> = self
            .after
            .iter()
            .take_while(|(_, e)| dev(*e).abs() > (0.05 * e0).max(floor))
            .map(|(t, e)| (*t, dev(*e).abs().ln()))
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
}

impl Accumulator {
    /// A summary of a run planned to last `planned` ticks of `dt` (s) on `sole`, with the
    /// controller gain `gain` (1/s, reported beside the fitted rate).
    pub fn new(sole: Sole<f64>, gain: f64, dt: f64, planned: u64) -> Self {
        Self {
            sole,
            gain,
            dt,
            planned,
            ticks: 0,
            time: 0.0,
            zmp_error: Mean::default(),
            max_abs_k_error: 0.0,
            tail: Tail::of(0, planned),
            min_edge_distance: None,
            peak_ankle_torque: 0.0,
            saturated: 0,
            lag: Lag::new(dt),
            fit: None,
            last_reference: None,
            jitter: Mean::default(),
            last_torque: None,
            k_estimate_error: Mean::default(),
            max_abs_k: 0.0,
        }
    }

    /// Takes the sample of the next tick.
    pub fn push(&mut self, s: &Sample) {
        let tick = self.ticks;
        self.ticks += 1;
        self.time = s.time;
        let loaded = s.normal_force_true > 0.0;
        if s.status & Status::UNLOADED.bits() == 0 && loaded {
            let d = s.zmp_command - s.cop_x_true;
            self.zmp_error.push(d * d);
        }
        let k_err = s.momentum_true - s.momentum_reference;
        self.max_abs_k_error = self.max_abs_k_error.max(k_err.abs());
        self.tail.push(tick, k_err);
        if loaded {
            let d = self.sole.edge_distance(s.cop_x_true);
            self.min_edge_distance = Some(self.min_edge_distance.map_or(d, |m| m.min(d)));
        }
        self.peak_ankle_torque = self.peak_ankle_torque.max(s.ankle().torque_applied.abs());
        if s.status & Status::SATURATED.bits() != 0 {
            self.saturated += 1;
        }
        self.lag.push(s.zmp_command, s.cop_x);
        let step = self
            .last_reference
            .map(|r| s.momentum_reference - r)
            .filter(|d| d.abs() > 1e-12);
        self.last_reference = Some(s.momentum_reference);
        if let Some(step) = step {
            self.fit = Some(Fit {
                after: Vec::new(),
                tail: Tail::of(tick, self.planned.max(tick + 1)),
                step,
                past: f64::NEG_INFINITY,
            });
        }
        if let Some(fit) = &mut self.fit {
            if fit.after.len() < MAX_FIT_TICKS {
                fit.after.push((s.time, k_err));
            }
            fit.tail.push(tick, k_err);
            fit.past = fit.past.max(k_err * fit.step.signum());
        }
        let torque = s.ankle().torque_command;
        if s.status & Status::UNLOADED.bits() == 0 && loaded {
            if let Some(last) = self.last_torque {
                self.jitter.push((torque - last).powi(2));
            }
            self.last_torque = Some(torque);
        } else {
            self.last_torque = None;
        }
        self.k_estimate_error
            .push((s.momentum - s.momentum_true).powi(2));
        self.max_abs_k = self.max_abs_k.max(s.momentum_true.abs());
    }

    /// The summary of the ticks taken, with the run's events (taps and falls).
    pub fn finish(&self, events: &[zmp_sim::Event]) -> Summary {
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
        Summary {
            ticks: self.ticks,
            duration: self.time,
            rms_zmp_error: self.zmp_error.get().map(f64::sqrt),
            zmp_lag: self.lag.best(self.ticks, self.dt),
            max_abs_k_error: self.max_abs_k_error,
            steady_state_error: self.tail.mean.get(),
            gain: self.gain,
            fitted_rate: self.fit.as_ref().and_then(Fit::rate),
            overshoot: self.fit.as_ref().map(|f| (f.past / f.step.abs()).max(0.0)),
            torque_jitter: self.jitter.get().map(f64::sqrt),
            rms_k_estimate_error: self.k_estimate_error.get().map_or(0.0, f64::sqrt),
            max_abs_k: self.max_abs_k,
            min_edge_distance: self.min_edge_distance,
            peak_ankle_torque: self.peak_ankle_torque,
            saturation_time: self.saturated as f64 * self.dt,
            taps: tap_times.len(),
            taps_survived,
            fell: fall_time.is_some(),
            fall_time,
        }
    }
}

impl Summary {
    /// The summary as `(label, value)` rows for the table.
    pub fn rows(&self) -> Vec<(&'static str, String)> {
        let opt =
            |v: Option<f64>, unit: &str| v.map_or("-".to_owned(), |v| format!("{v:.4} {unit}"));
        vec![
            ("duration", format!("{:.3} s", self.duration)),
            (
                "RMS ZMP tracking error",
                self.rms_zmp_error
                    .map_or("-".into(), |v| format!("{:.3} mm", v * 1e3)),
            ),
            ("ZMP lag", format!("{:.1} ms", self.zmp_lag * 1e3)),
            (
                "max |K - K_ref|",
                format!("{:.3e} N m s", self.max_abs_k_error),
            ),
            (
                "steady-state K error",
                self.steady_state_error
                    .map_or("-".into(), |v| format!("{v:.3e} N m s")),
            ),
            (
                "fitted rate (k)",
                format!("{} (k = {} /s)", opt(self.fitted_rate, "/s"), self.gain),
            ),
            (
                "overshoot of the K_ref step",
                self.overshoot
                    .map_or("-".into(), |v| format!("{:.2} %", v * 1e2)),
            ),
            (
                "ankle torque jitter (RMS tick to tick)",
                self.torque_jitter
                    .map_or("-".into(), |v| format!("{v:.3e} N m")),
            ),
            (
                "K estimate error (RMS)",
                format!("{:.3e} N m s", self.rms_k_estimate_error),
            ),
            ("max |K|", format!("{:.3e} N m s", self.max_abs_k)),
            (
                "min ZMP distance to sole edge",
                self.min_edge_distance
                    .map_or("-".into(), |v| format!("{:.2} mm", v * 1e3)),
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
