//! Sensor faults to inject (`[[sim.faults]]`), each over a time window.
//!
//! ```toml
//! [[sim.faults]]
//! kind = "cell_dead"        # the cell reads 0 N
//! cell = 1                  # corner index, in the model's corner order
//! start = 1.0               # s
//! end = 6.0                 # s; left out: to the end of the run
//! ```
//!
//! Kinds: `cell_dead` (reads 0), `cell_stuck` (holds its reading at `start`), `cell_bias`
//! (adds `amplitude` N), `cell_spikes` (bursts: each tick, with probability `rate dt`, adds
//! `amplitude` N), `cell_noise` (adds Gaussian noise of `amplitude` N), all with `cell`;
//! `encoder_stale` (the count holds) and `encoder_jump` (`counts` added to the count), with
//! `joint` (a URDF joint name); `dropped_tick` (the controller gets the last tick's readings
//! again; `end` defaults to one tick after `start`). Readings stay within the cell's range.

use serde::{Deserialize, Serialize};

/// What goes wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// The cell reads 0 N.
    CellDead,
    /// The cell holds the reading it had when the fault started.
    CellStuck,
    /// The cell reads `amplitude` N more.
    CellBias,
    /// Bursts of `amplitude` N at `rate` per second.
    CellSpikes,
    /// Extra white noise of standard deviation `amplitude` N.
    CellNoise,
    /// The joint's encoder count holds.
    EncoderStale,
    /// `counts` are added to the joint's encoder count.
    EncoderJump,
    /// The controller gets no new reading: every sensor repeats its last tick's value.
    DroppedTick,
}

impl FaultKind {
    /// The name in a scenario file (`cell_dead`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Self::CellDead => "cell_dead",
            Self::CellStuck => "cell_stuck",
            Self::CellBias => "cell_bias",
            Self::CellSpikes => "cell_spikes",
            Self::CellNoise => "cell_noise",
            Self::EncoderStale => "encoder_stale",
            Self::EncoderJump => "encoder_jump",
            Self::DroppedTick => "dropped_tick",
        }
    }

    /// `true` for the kinds that need `cell`.
    pub fn on_cell(self) -> bool {
        matches!(
            self,
            Self::CellDead | Self::CellStuck | Self::CellBias | Self::CellSpikes | Self::CellNoise
        )
    }

    /// `true` for the kinds that need `joint`.
    pub fn on_encoder(self) -> bool {
        matches!(self, Self::EncoderStale | Self::EncoderJump)
    }
}

/// One injected fault.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorFault {
    /// What goes wrong.
    pub kind: FaultKind,
    /// When it starts, s.
    pub start: f64,
    /// When it ends, s. Default: the end of the run (`dropped_tick`: one tick).
    #[serde(default)]
    pub end: Option<f64>,
    /// The corner cell (0 to 3), for the `cell_*` kinds.
    #[serde(default)]
    pub cell: Option<usize>,
    /// The URDF joint, for the `encoder_*` kinds.
    #[serde(default)]
    pub joint: Option<String>,
    /// N: the bias (`cell_bias`), the burst height (`cell_spikes`), the noise's standard
    /// deviation (`cell_noise`).
    #[serde(default)]
    pub amplitude: Option<f64>,
    /// Bursts per second (`cell_spikes`).
    #[serde(default)]
    pub rate: Option<f64>,
    /// Counts added (`encoder_jump`).
    #[serde(default)]
    pub counts: Option<i64>,
}

impl SensorFault {
    /// The window `[start, end)` for a tick of `dt` (s) and a run of `duration` (s).
    pub fn window(&self, dt: f64, duration: f64) -> (f64, f64) {
        let end = match (self.end, self.kind) {
            (Some(end), _) => end,
            (None, FaultKind::DroppedTick) => self.start + dt,
            (None, _) => duration + dt,
        };
        (self.start, end)
    }

    /// Checks the fields the kind needs (and no others); `field` names the entry.
    pub fn check(&self, field: &str) -> Result<(), crate::SimError> {
        let err = |what: String| Err(crate::SimError::config(field, what));
        let kind = self.kind.name();
        if !self.start.is_finite() || self.end.is_some_and(|e| !(e.is_finite() && e > self.start)) {
            return err("needs a finite start and an end after it".into());
        }
        match (self.kind.on_cell(), self.cell) {
            (true, Some(c)) if c < 4 => {}
            (true, _) => return err(format!("{kind} needs `cell` = 0 to 3")),
            (false, Some(_)) => return err(format!("{kind} takes no `cell`")),
            (false, None) => {}
        }
        match (self.kind.on_encoder(), &self.joint) {
            (true, Some(_)) | (false, None) => {}
            (true, None) => return err(format!("{kind} needs `joint` (a URDF joint name)")),
            (false, Some(_)) => return err(format!("{kind} takes no `joint`")),
        }
        let needs_amplitude = matches!(
            self.kind,
            FaultKind::CellBias | FaultKind::CellSpikes | FaultKind::CellNoise
        );
        match (needs_amplitude, self.amplitude) {
            (true, Some(a)) if a.is_finite() => {}
            (true, _) => return err(format!("{kind} needs a finite `amplitude` (N)")),
            (false, Some(_)) => return err(format!("{kind} takes no `amplitude`")),
            (false, None) => {}
        }
        match (self.kind == FaultKind::CellSpikes, self.rate) {
            (true, Some(r)) if r.is_finite() && r > 0.0 => {}
            (true, _) => return err("cell_spikes needs a `rate` > 0 (per second)".into()),
            (false, Some(_)) => return err(format!("{kind} takes no `rate`")),
            (false, None) => {}
        }
        match (self.kind == FaultKind::EncoderJump, self.counts) {
            (true, Some(_)) | (false, None) => Ok(()),
            (true, None) => err("encoder_jump needs `counts`".into()),
            (false, Some(_)) => err(format!("{kind} takes no `counts`")),
        }
    }
}
