//! The world around the robot: ground contact, scheduled disturbances and fall detection.
//!
//! Forces are world-frame vectors `[x, y, z]` in N, impulses in N s, times in s. A tap at a
//! named point `P` of body `b` adds the force at `P`'s current world position, which also
//! gives the body the moment `(P - com) x F`.

use serde::{Deserialize, Serialize};

/// A disturbance at a named point of the model (`A`, `B`, `C` on the leg's upper link).
/// Forces are world-frame vectors `[x, y, z]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Disturbance {
    /// An impulse (N s), delivered as a force `impulse / dt` over the one tick from `time` (s).
    Impulse {
        /// The named point.
        point: String,
        /// Start time, s.
        time: f64,
        /// The impulse, N s.
        impulse: [f64; 3],
    },
    /// A force pulse of `force` (N) from `time` for `duration` (s): a tap.
    Pulse {
        /// The named point.
        point: String,
        /// Start time, s.
        time: f64,
        /// Duration, s.
        duration: f64,
        /// The force, N.
        force: [f64; 3],
    },
    /// A constant push `force` (N) from `start` until `end` (s; `None`: to the end).
    Push {
        /// The named point.
        point: String,
        /// Start time, s.
        #[serde(default)]
        start: f64,
        /// End time, s.
        #[serde(default)]
        end: Option<f64>,
        /// The force, N.
        force: [f64; 3],
    },
}

impl Disturbance {
    /// The named point the disturbance acts at.
    pub fn point(&self) -> &str {
        match self {
            Self::Impulse { point, .. } | Self::Pulse { point, .. } | Self::Push { point, .. } => {
                point
            }
        }
    }

    /// The active interval `[start, end)` (s) and the force (N) over it, for a tick `dt`.
    pub fn window(&self, dt: f64) -> (f64, f64, [f64; 3]) {
        match *self {
            Self::Impulse { time, impulse, .. } => (time, time + dt, impulse.map(|j| j / dt)),
            Self::Pulse {
                time,
                duration,
                force,
                ..
            } => (time, time + duration, force),
            Self::Push {
                start, end, force, ..
            } => (start, end.unwrap_or(f64::INFINITY), force),
        }
    }
}

/// Fall detection (on the true contact forces and foot pose).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FallConfig {
    /// A corner whose true force stays below this (N) counts as unloaded. Default 0.02.
    pub unloaded_force: f64,
    /// A corner unloaded longer than this (s) is a fall. Default 0.05.
    pub unloaded_time: f64,
    /// A foot pitch (or roll) beyond this (rad) is a fall. Default 0.15.
    pub pitch_limit: f64,
    /// End the run at a fall. Default true.
    pub stop_on_fall: bool,
}

impl Default for FallConfig {
    fn default() -> Self {
        Self {
            unloaded_force: 0.02,
            unloaded_time: 0.05,
            pitch_limit: 0.15,
            stop_on_fall: true,
        }
    }
}

/// The ground and the corner contacts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GroundConfig {
    /// Coulomb friction coefficient between the corners and the ground. Default 0.8.
    pub friction: f64,
    /// Radius of the ball collider at each corner, m (its bottom is on the sole plane).
    /// Default 0.002.
    pub corner_radius: f64,
    /// The corner contacts' stiffness, as rapier's contact softness for a contact with a fixed
    /// body: the natural frequency of the penetration's spring-damper, Hz. With rapier's
    /// default (60 Hz at damping ratio 10, a creep with a time constant of
    /// `2 zeta / omega` = 53 ms) the desktop leg's foot tilted by 2.8 mrad per N m of ankle
    /// torque, and a toe corner sank 0.17 mm below the heel under 0.4 N m: far softer than a
    /// rigid sole on load cells, and the cause of the steady offsets of issue 11 (see
    /// docs/CONVENTIONS.md, "The foot's compliance"). Default 200.
    pub contact_frequency: f64,
    /// The damping ratio of the corner contacts' spring-damper (1: critical). Default 1.
    pub contact_damping_ratio: f64,
}

impl Default for GroundConfig {
    fn default() -> Self {
        Self {
            friction: 0.8,
            corner_radius: 0.002,
            contact_frequency: 200.0,
            contact_damping_ratio: 1.0,
        }
    }
}
