//! Fall detection on the true contact forces and foot pose.
//!
//! A fall is declared when a corner's true normal force stays below `fall.unloaded_force`
//! (N) for longer than `fall.unloaded_time` (s), or when the foot's pitch or roll exceeds
//! `fall.pitch_limit` (rad). The first fall is an [`EventKind::Fall`] event and, with
//! `fall.stop_on_fall`, ends the run.

use super::Simulation;
use crate::sample::{Event, EventKind, FallReason, Sample};
use crate::world::roll_of;

impl Simulation {
    /// Updates the unloaded timers and the fall state from the truth in `s`.
    pub(super) fn detect_fall(&mut self, s: &mut Sample) {
        let dt = self.config.dt;
        let fall = &self.config.fall;
        let mut reason = None;
        for (k, f) in s.corner_force_true.iter().enumerate() {
            if *f < fall.unloaded_force {
                self.unloaded_time[k] += dt;
                if self.unloaded_time[k] > fall.unloaded_time + 0.5 * dt && reason.is_none() {
                    reason = Some(FallReason::CornerUnloaded { corner: k });
                }
            } else {
                self.unloaded_time[k] = 0.0;
            }
        }
        let rot = *self.world.body(0).rotation();
        let tilt = if s.foot_pitch.abs() >= roll_of(rot).abs() {
            s.foot_pitch
        } else {
            roll_of(rot)
        };
        if tilt.abs() > fall.pitch_limit {
            reason = Some(FallReason::FootTilted { angle: tilt });
        }
        if let Some(reason) = reason
            && self.fall_time.is_none()
        {
            self.fall_time = Some(s.time);
            self.events.push(Event {
                time: s.time,
                kind: EventKind::Fall(reason),
            });
            if fall.stop_on_fall {
                self.finished = true;
            }
        }
        s.fallen = self.fall_time.is_some();
    }
}
