//! Fault injection: the scenario's [`SensorFault`]s applied to the sensor readings, with an
//! event at each start and end (the truth beside the faulty reading).

use crate::config::{FaultKind, SensorFault};
use crate::sample::{Event, EventKind};
use crate::sensors::Rng;

/// One fault resolved against the model: its window, the sensor it hits and its state.
#[derive(Clone, Debug)]
struct Active {
    index: usize,
    fault: SensorFault,
    window: (f64, f64),
    /// The joint index of an encoder fault.
    joint: usize,
    /// The name of the sensor in events (`fsr_<k>`, `<joint>_encoder`, `all`).
    sensor: String,
    on: bool,
    /// A stuck cell's or a stale encoder's held value.
    held: Option<f64>,
}

/// Every fault of a run.
#[derive(Clone, Debug)]
pub struct Faults {
    active: Vec<Active>,
    rng: Rng,
    /// The last tick's readings: angles, rates, raw cells (for a dropped tick).
    last: Option<(Vec<f64>, Vec<f64>, [f64; 4])>,
}

impl Faults {
    /// The faults of `config` with each encoder fault's joint index from `joint_index`.
    pub fn new(
        faults: &[SensorFault],
        dt: f64,
        duration: f64,
        seed: u64,
        joint_index: impl Fn(&str) -> Result<usize, crate::SimError>,
    ) -> Result<Self, crate::SimError> {
        let mut active = Vec::with_capacity(faults.len());
        for (index, fault) in faults.iter().enumerate() {
            let (joint, sensor) = match (&fault.joint, fault.cell) {
                // Located at the fault's own key, not at `joints.<name>`.
                (Some(name), _) => (
                    joint_index(name).map_err(|e| {
                        crate::SimError::config(format!("faults[{index}].joint"), e.to_string())
                    })?,
                    format!("{name}_encoder"),
                ),
                (None, Some(cell)) => (0, format!("fsr_{cell}")),
                (None, None) => (0, "all".to_string()),
            };
            active.push(Active {
                index,
                fault: fault.clone(),
                window: fault.window(dt, duration),
                joint,
                sensor,
                on: false,
                held: None,
            });
        }
        Ok(Self {
            active,
            rng: Rng::new(seed ^ 0xFA01_7FA0_17FA_017F),
            last: None,
        })
    }

    /// Updates which faults act at `t` (s), with events for the edges.
    pub fn update(&mut self, t: f64, events: &mut Vec<Event>) {
        for a in &mut self.active {
            let on = t >= a.window.0 && t < a.window.1;
            if on != a.on {
                a.on = on;
                a.held = None;
                events.push(Event {
                    time: t,
                    kind: if on {
                        EventKind::FaultStart {
                            index: a.index,
                            fault: a.fault.kind.name().to_string(),
                            sensor: a.sensor.clone(),
                        }
                    } else {
                        EventKind::FaultEnd {
                            index: a.index,
                            fault: a.fault.kind.name().to_string(),
                            sensor: a.sensor.clone(),
                        }
                    },
                });
            }
        }
    }

    /// The angle (rad) the encoder of joint `j` sees for the true `angle`, with
    /// `counts_per_rad` of the encoder.
    pub fn encoder_angle(&mut self, j: usize, angle: f64, counts_per_rad: f64) -> f64 {
        let mut seen = angle;
        for a in self.active.iter_mut().filter(|a| a.on && a.joint == j) {
            match a.fault.kind {
                FaultKind::EncoderStale => seen = *a.held.get_or_insert(seen),
                FaultKind::EncoderJump => {
                    seen += a.fault.counts.unwrap_or(0) as f64 / counts_per_rad;
                }
                _ => {}
            }
        }
        seen
    }

    /// Applies the cell faults to the raw readings (N), kept within `[0, range]`.
    pub fn cells(&mut self, raw: &mut [f64; 4], range: f64, dt: f64) {
        for a in self
            .active
            .iter_mut()
            .filter(|a| a.on && a.fault.kind.on_cell())
        {
            let Some(value) = a.fault.cell.and_then(|c| raw.get_mut(c)) else {
                continue;
            };
            let amplitude = a.fault.amplitude.unwrap_or(0.0);
            *value = match a.fault.kind {
                FaultKind::CellDead => 0.0,
                FaultKind::CellStuck => *a.held.get_or_insert(*value),
                FaultKind::CellBias => *value + amplitude,
                FaultKind::CellSpikes => {
                    let p = a.fault.rate.unwrap_or(0.0) * dt;
                    if self.rng.uniform() <= p {
                        *value + amplitude
                    } else {
                        *value
                    }
                }
                FaultKind::CellNoise => *value + amplitude * self.rng.gaussian(),
                _ => *value,
            }
            .clamp(0.0, range);
        }
    }

    /// On a dropped tick, replaces the readings with the last tick's; records them otherwise.
    pub fn readings(&mut self, q: &mut [f64], qd: &mut [f64], raw: &mut [f64; 4]) {
        let dropped = self
            .active
            .iter()
            .any(|a| a.on && a.fault.kind == FaultKind::DroppedTick);
        match (&self.last, dropped) {
            (Some((lq, lqd, lraw)), true) => {
                q.copy_from_slice(lq);
                qd.copy_from_slice(lqd);
                *raw = *lraw;
            }
            _ => match self.last.as_mut() {
                Some((lq, lqd, lraw)) => {
                    lq.copy_from_slice(q);
                    lqd.copy_from_slice(qd);
                    *lraw = *raw;
                }
                None => self.last = Some((q.to_vec(), qd.to_vec(), *raw)),
            },
        }
    }
}
