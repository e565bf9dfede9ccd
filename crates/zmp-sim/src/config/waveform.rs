//! Signals of time: references, schedules and open-loop commands.
//!
//! A [`Waveform`] gives a value `at(t)` and its time derivative `rate(t)` (t in s); the unit
//! is that of the quantity it drives (rad for a servo reference, N m s for `K_ref`, m for a
//! ZMP reference, N m for an open-loop torque).

use serde::{Deserialize, Serialize};

/// A signal of time: references, schedules and open-loop commands.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Waveform {
    /// `value` at all times.
    Constant {
        /// The value.
        value: f64,
    },
    /// `before` until `time` (s), then `after`.
    Step {
        /// Value before the step.
        before: f64,
        /// Value from the step on.
        after: f64,
        /// Time of the step, s.
        time: f64,
    },
    /// `offset + amplitude sin(2 pi frequency t + phase)`.
    Sine {
        /// Mean value.
        #[serde(default)]
        offset: f64,
        /// Amplitude.
        amplitude: f64,
        /// Frequency, Hz.
        frequency: f64,
        /// Phase, rad.
        #[serde(default)]
        phase: f64,
    },
    /// A saw-tooth rising linearly from `low` to `high` over each `period` (s), then jumping
    /// back (the ZMP reference of the paper's Fig. 4).
    Sawtooth {
        /// Value at the start of each period.
        low: f64,
        /// Value approached at the end of each period.
        high: f64,
        /// Period, s.
        period: f64,
    },
}

impl Default for Waveform {
    fn default() -> Self {
        Self::Constant { value: 0.0 }
    }
}

impl Waveform {
    /// The value at time `t` (s).
    pub fn at(&self, t: f64) -> f64 {
        match *self {
            Self::Constant { value } => value,
            Self::Step {
                before,
                after,
                time,
            } => {
                if t < time {
                    before
                } else {
                    after
                }
            }
            Self::Sine {
                offset,
                amplitude,
                frequency,
                phase,
            } => offset + amplitude * (std::f64::consts::TAU * frequency * t + phase).sin(),
            Self::Sawtooth { low, high, period } => {
                let phase = (t / period).rem_euclid(1.0);
                low + (high - low) * phase
            }
        }
    }

    /// The time derivative at `t` (0 at a step).
    pub fn rate(&self, t: f64) -> f64 {
        match *self {
            Self::Constant { .. } | Self::Step { .. } => 0.0,
            Self::Sine {
                amplitude,
                frequency,
                phase,
                ..
            } => {
                let w = std::f64::consts::TAU * frequency;
                amplitude * w * (w * t + phase).cos()
            }
            Self::Sawtooth { low, high, period } => (high - low) / period,
        }
    }

    /// The values that bound the waveform, each with the key that sets it: its least and
    /// greatest value over all time, after a value that must itself lie between them (the
    /// sine's offset, so that an offset out of range is named before its amplitude).
    pub(crate) fn extremes(&self) -> [(f64, &'static str); 3] {
        match *self {
            Self::Constant { value } => [(value, "value"); 3],
            Self::Step { before, after, .. } => {
                [(before, "before"), (before, "before"), (after, "after")]
            }
            Self::Sine {
                offset, amplitude, ..
            } => [
                (offset, "offset"),
                (offset - amplitude.abs(), "amplitude"),
                (offset + amplitude.abs(), "amplitude"),
            ],
            Self::Sawtooth { low, high, .. } => [(low, "low"), (low, "low"), (high, "high")],
        }
    }

    pub(crate) fn check(&self, field: &str) -> Result<(), crate::SimError> {
        let finite = match *self {
            Self::Constant { value } => value.is_finite(),
            Self::Step {
                before,
                after,
                time,
            } => before.is_finite() && after.is_finite() && !time.is_nan(),
            Self::Sine {
                offset,
                amplitude,
                frequency,
                phase,
            } => [offset, amplitude, frequency, phase]
                .iter()
                .all(|v| v.is_finite()),
            Self::Sawtooth { low, high, period } => {
                if !(period > 0.0 && period.is_finite()) {
                    return Err(crate::SimError::config(
                        format!("{field}.period"),
                        "must be > 0",
                    ));
                }
                low.is_finite() && high.is_finite()
            }
        };
        if finite {
            Ok(())
        } else {
            Err(crate::SimError::config(
                field,
                "has a value that is not finite",
            ))
        }
    }
}
