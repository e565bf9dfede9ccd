//! `/markers`: the 3D scene on the sole as `foxglove.SceneUpdate`, every [`PERIOD`] of
//! simulation time and on each tick in which a tap starts or ends. Each message deletes the
//! whole scene and sends it again, so a seek anywhere in the log shows the state of that
//! moment.
//!
//! In the foot's frame (`foot`, the ankle at the origin, x forward, z up; the sole plane at
//! `z = -h`): the sole outline; a translucent band from `heel + margin` to `toe - margin`
//! (where the controller keeps the ZMP); the measured CoP (blue sphere) and the commanded
//! ZMP (orange sphere) on the sole; the ground reaction as an arrow from the CoP,
//! `(F_T, 0, F_N) ×` [`REACTION_SCALE`] (the measured `F_N`, the controller's `F_T`); the true
//! COM (grey sphere) with a line down to its projection on the sole plane. In the frame of
//! the tapped link, while a tap acts: a red arrow ending at its point (`A`, `B`, `C`),
//! `force ×` [`TAP_SCALE`], labelled with the point's name.

use serde_json::{Map, Value, json};
use zmp_core::Sole;
use zmp_sim::{Event, EventKind, RobotModel, Sample, SimConfig};

use super::foxglove::{color, pose, time, vector};
use crate::error::{Error, Result};

/// The period of the scene's updates between tap edges, s.
pub const PERIOD: f64 = 0.01;
/// Length of the reaction arrow per newton, m/N.
pub const REACTION_SCALE: f64 = 0.01;
/// Length of a tap's arrow per newton, m/N.
pub const TAP_SCALE: f64 = 0.05;

const BLUE: [f64; 4] = [0.2, 0.4, 1.0, 1.0];
const ORANGE: [f64; 4] = [1.0, 0.55, 0.1, 1.0];
const GREEN: [f64; 4] = [0.2, 0.8, 0.3, 0.3];
const WHITE: [f64; 4] = [0.9, 0.9, 0.9, 1.0];
const GREY: [f64; 4] = [0.6, 0.6, 0.6, 1.0];
const YELLOW: [f64; 4] = [1.0, 0.9, 0.2, 1.0];
const RED: [f64; 4] = [1.0, 0.15, 0.15, 1.0];

/// Diameter of the CoP, ZMP and COM spheres, m.
const SPHERE: f64 = 0.01;

/// The topic of [`Markers::edges`].
pub const SOLE_TOPIC: &str = "/sole";

/// The JSON schema of [`SOLE_TOPIC`].
pub fn sole_schema() -> String {
    let field = |what: &str| json!({"type": "number", "description": format!("{what}, x in the foot frame (m)")});
    json!({
        "title": "sole",
        "type": "object",
        "properties": {
            "heel": field("The sole's heel (rear) edge"),
            "toe": field("The sole's toe (front) edge"),
            "zmp_min": field("The lowest ZMP the controller commands: heel + sole_margin"),
            "zmp_max": field("The highest ZMP the controller commands: toe - sole_margin"),
        },
        "required": ["heel", "toe", "zmp_min", "zmp_max"],
        "additionalProperties": false,
    })
    .to_string()
}

/// A configured disturbance, resolved against the model.
#[derive(Clone, Debug)]
struct Tap {
    /// The named point (`A`).
    point: String,
    /// The body it is on (0 the foot).
    body: usize,
    /// Its position in that body's frame, m.
    offset: [f64; 3],
    /// The world-frame force over its window, N.
    force: [f64; 3],
}

/// The scene's fixed parts and which taps act now.
#[derive(Clone, Debug)]
pub struct Markers {
    foot: String,
    /// The link frame names, `bodies[i]`.
    links: Vec<String>,
    sole: Sole<f64>,
    /// z of the sole plane in the foot frame, m.
    sole_z: f64,
    /// The controller's sole margin, m.
    margin: f64,
    taps: Vec<Tap>,
    active: Vec<bool>,
    /// Ticks between periodic updates.
    every: u64,
    /// Ticks seen.
    ticks: u64,
}

impl Markers {
    /// The scene of `model` run with `config` (its disturbances, sole margin and tick).
    pub fn new(model: &RobotModel, config: &SimConfig) -> Result<Self> {
        let mut taps = Vec::new();
        for d in &config.disturbances {
            let point = model.point(d.point()).map_err(|source| Error::Simulation {
                origin: model.path.display().to_string(),
                source,
            })?;
            taps.push(Tap {
                point: point.name.clone(),
                body: point.body,
                offset: point.offset,
                force: d.window(config.dt).2,
            });
        }
        let every = (PERIOD / config.dt).round().max(1.0) as u64;
        Ok(Self {
            foot: model
                .bodies
                .first()
                .map_or("foot".into(), |b| b.name.clone()),
            links: model.bodies.iter().map(|b| b.name.clone()).collect(),
            sole: model.sole,
            sole_z: -model.ankle_height,
            margin: config.controller.sole_margin,
            active: vec![false; taps.len()],
            taps,
            every,
            ticks: 0,
        })
    }

    /// Takes the tick's sample and its new events; the scene to write now, if any (every
    /// [`PERIOD`] and whenever a tap starts or ends).
    pub fn tick(&mut self, s: &Sample, events: &[Event]) -> Option<Value> {
        let mut changed = false;
        for e in events {
            let (index, on) = match e.kind {
                EventKind::DisturbanceStart { index, .. } => (index, true),
                EventKind::DisturbanceEnd { index, .. } => (index, false),
                _ => continue,
            };
            if let Some(a) = self.active.get_mut(index) {
                changed |= *a != on;
                *a = on;
            }
        }
        let due = self.ticks.is_multiple_of(self.every);
        self.ticks += 1;
        (due || changed).then(|| self.scene(s))
    }

    /// The `/sole` message, written beside each scene: the sole's heel and toe and the
    /// band the controller keeps the ZMP in, x in the foot frame (m), for plots of the ZMP
    /// against the edges.
    pub fn edges(&self) -> Value {
        let [heel, toe, zmp_min, zmp_max] = self.edge_values();
        json!({"heel": heel, "toe": toe, "zmp_min": zmp_min, "zmp_max": zmp_max})
    }

    fn edge_values(&self) -> [f64; 4] {
        let (heel, toe) = (self.sole.heel, self.sole.toe);
        [heel, toe, heel + self.margin, toe - self.margin]
    }

    fn scene(&self, s: &Sample) -> Value {
        let stamp = time(s.time);
        let (sole, z) = (&self.sole, self.sole_z);
        let corners = [
            [sole.heel, sole.right, z],
            [sole.toe, sole.right, z],
            [sole.toe, sole.left, z],
            [sole.heel, sole.left, z],
        ];
        let [_, _, lo, hi] = self.edge_values();
        let band = json!({
            "pose": pose([0.5 * (lo + hi), 0.5 * (sole.left + sole.right), z], 0.0),
            "size": vector([(hi - lo).max(0.0), sole.width(), 0.001]),
            "color": color(GREEN),
        });
        let cop = [s.cop_x, s.cop_y, z];
        let com = [s.com_x_true, 0.0, s.com_z_true];
        let reaction = [s.tangential_force, 0.0, s.normal_force].map(|f| f * REACTION_SCALE);
        let mut entities = vec![
            entity(
                &stamp,
                &self.foot,
                "sole",
                [
                    ("lines", vec![line(1, &corners, WHITE)]),
                    ("cubes", vec![band]),
                ],
            ),
            entity(
                &stamp,
                &self.foot,
                "cop",
                [("spheres", vec![sphere(cop, BLUE)])],
            ),
            entity(
                &stamp,
                &self.foot,
                "zmp_command",
                [("spheres", vec![sphere([s.zmp_command, 0.0, z], ORANGE)])],
            ),
            entity(
                &stamp,
                &self.foot,
                "reaction",
                [("arrows", vec![arrow(cop, reaction, YELLOW)])],
            ),
            entity(
                &stamp,
                &self.foot,
                "com",
                [
                    ("spheres", vec![sphere(com, GREY)]),
                    ("lines", vec![line(2, &[com, [com[0], com[1], z]], GREY)]),
                ],
            ),
        ];
        for (tap, _) in self.taps.iter().zip(&self.active).filter(|(_, on)| **on) {
            let Some(frame) = self.links.get(tap.body) else {
                continue;
            };
            // The link's pitch in the world: the foot's and every joint below it.
            let angle = s.foot_pitch
                + s.joints()
                    .iter()
                    .take(tap.body)
                    .map(|j| j.angle_true)
                    .sum::<f64>();
            let (c, sn) = (angle.cos(), angle.sin());
            let [fx, fy, fz] = tap.force.map(|f| f * TAP_SCALE);
            let d = [c * fx - sn * fz, fy, sn * fx + c * fz];
            let tail = [0, 1, 2].map(|i| tap.offset[i] - d[i]);
            let label = [tail[0], tail[1], tail[2] + 0.015];
            entities.push(entity(
                &stamp,
                frame,
                &format!("tap_{}", tap.point),
                [
                    ("arrows", vec![arrow(tail, d, RED)]),
                    (
                        "texts",
                        vec![json!({
                            "pose": pose(label, 0.0), "billboard": true, "font_size": 0.02,
                            "scale_invariant": false, "color": color(RED), "text": tap.point,
                        })],
                    ),
                ],
            ));
        }
        json!({
            "deletions": [{"timestamp": stamp, "type": 1, "id": ""}],
            "entities": entities,
        })
    }
}

/// A `foxglove.SceneEntity` in `frame` with the primitives of `parts` and every other list
/// empty (the schema requires them all), never expiring, locked to its frame.
fn entity<const N: usize>(
    stamp: &Value,
    frame: &str,
    id: &str,
    parts: [(&str, Vec<Value>); N],
) -> Value {
    let mut e = Map::new();
    e.insert("timestamp".into(), stamp.clone());
    e.insert("frame_id".into(), frame.into());
    e.insert("id".into(), id.into());
    e.insert("lifetime".into(), json!({"sec": 0, "nsec": 0}));
    e.insert("frame_locked".into(), true.into());
    e.insert("metadata".into(), json!([]));
    for list in [
        "arrows",
        "cubes",
        "spheres",
        "cylinders",
        "lines",
        "triangles",
        "texts",
        "models",
    ] {
        e.insert(list.into(), json!([]));
    }
    for (list, items) in parts {
        e.insert(list.into(), Value::Array(items));
    }
    Value::Object(e)
}

fn sphere(at: [f64; 3], rgba: [f64; 4]) -> Value {
    json!({"pose": pose(at, 0.0), "size": vector([SPHERE; 3]), "color": color(rgba)})
}

/// A line of `type` (0 strip, 1 loop, 2 list) through `points` (m).
fn line(kind: u8, points: &[[f64; 3]], rgba: [f64; 4]) -> Value {
    let points: Vec<Value> = points.iter().map(|p| vector(*p)).collect();
    json!({
        "type": kind, "pose": pose([0.0; 3], 0.0), "thickness": 0.002, "scale_invariant": false,
        "points": points, "color": color(rgba), "colors": [], "indices": [],
    })
}

/// An arrow from `tail` along `d` (m): its length is `|d|`, a fifth of it the head.
fn arrow(tail: [f64; 3], d: [f64; 3], rgba: [f64; 4]) -> Value {
    let length = d.iter().map(|v| v * v).sum::<f64>().sqrt();
    json!({
        "pose": {"position": vector(tail), "orientation": turn_x_to(d)},
        "shaft_length": 0.8 * length, "shaft_diameter": 0.004,
        "head_length": 0.2 * length, "head_diameter": 0.01, "color": color(rgba),
    })
}

/// The unit quaternion turning +x onto the direction of `d` (the identity for `d = 0`).
pub fn turn_x_to(d: [f64; 3]) -> Value {
    let n = d.iter().map(|v| v * v).sum::<f64>().sqrt();
    if n < 1e-12 {
        return json!({"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0});
    }
    let u = d.map(|v| v / n);
    // Half-way between +x and u: q = (1 + u.x, x × u) normalised; opposite: a half turn about z.
    let (w, x, y, z) = (1.0 + u[0], 0.0, -u[2], u[1]);
    let norm = (w * w + y * y + z * z).sqrt();
    if norm < 1e-9 {
        return json!({"x": 0.0, "y": 0.0, "z": 1.0, "w": 0.0});
    }
    json!({"x": x / norm, "y": y / norm, "z": z / norm, "w": w / norm})
}
