//! Foxglove's well-known message types as JSON: the official schemas (vendored unchanged from
//! foxglove-sdk's `schemas/jsonschema`, see `schemas/foxglove/README.md`) and the messages of
//! the channels that use them: `foxglove.FrameTransforms` (`/tf`), `foxglove.JointStates`
//! (`/joint_states`), `foxglove.Log` (`/events`) and the primitives of `foxglove.SceneUpdate`
//! (`/markers`, built by [`super::Markers`]).
//!
//! Units: lengths in m, angles in rad, times as `{sec, nsec}` of simulation time.

use serde_json::{Value, json};
use zmp_sim::{Event, EventKind, Sample};

/// `foxglove.FrameTransforms`, as published by foxglove-sdk.
pub const FRAME_TRANSFORMS: &str = include_str!("../../schemas/foxglove/FrameTransforms.json");
/// `foxglove.JointStates`, as published by foxglove-sdk.
pub const JOINT_STATES: &str = include_str!("../../schemas/foxglove/JointStates.json");
/// `foxglove.Log`, as published by foxglove-sdk.
pub const LOG: &str = include_str!("../../schemas/foxglove/Log.json");
/// `foxglove.SceneUpdate`, as published by foxglove-sdk.
pub const SCENE_UPDATE: &str = include_str!("../../schemas/foxglove/SceneUpdate.json");

/// The well-known channels: `(topic, schema name, schema text)`. The schema name is the
/// schema's own `title`, which is what Foxglove matches.
pub const CHANNELS: [(&str, &str, &str); 4] = [
    (TF_TOPIC, "foxglove.FrameTransforms", FRAME_TRANSFORMS),
    (JOINT_STATES_TOPIC, "foxglove.JointStates", JOINT_STATES),
    (EVENT_TOPIC, "foxglove.Log", LOG),
    (MARKERS_TOPIC, "foxglove.SceneUpdate", SCENE_UPDATE),
];

/// The frame transforms of the leg (world → foot → links).
pub const TF_TOPIC: &str = "/tf";
/// The joint angles, rates, accelerations and applied torques for Foxglove.
pub const JOINT_STATES_TOPIC: &str = "/joint_states";
/// The events as log lines.
pub const EVENT_TOPIC: &str = "/events";
/// The 3D scene on the sole.
pub const MARKERS_TOPIC: &str = "/markers";
/// The URDF as one message, where Foxglove's 3D panel looks for a robot description.
pub const ROBOT_DESCRIPTION_TOPIC: &str = "/robot_description";
/// The schema name Foxglove's URDF layer accepts on a topic (a ROS 2 string: `{"data": ..}`).
pub const ROBOT_DESCRIPTION_SCHEMA: &str = "std_msgs/msg/String";
/// The protobuf message of `/robot_description` (ROS 2's `std_msgs/msg/String` as a protobuf
/// package and name: Foxglove publishes no `.proto` for it, so its descriptor is derived from
/// [`robot_description_schema`]).
pub const ROBOT_DESCRIPTION_MESSAGE: &str = "std_msgs.msg.String";

/// The JSON schema of `/robot_description` (`std_msgs/msg/String`: one string field `data`).
pub fn robot_description_schema() -> String {
    json!({
        "title": ROBOT_DESCRIPTION_SCHEMA,
        "description": "The robot's URDF, as ROS 2's std_msgs/msg/String",
        "type": "object",
        "properties": {"data": {"type": "string", "description": "The URDF text"}},
        "required": ["data"],
    })
    .to_string()
}

/// Simulation time `t` (s, clamped at 0) as a Foxglove time.
pub fn time(t: f64) -> Value {
    let ns = (t.max(0.0) * 1e9).round() as u64;
    json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000})
}

/// The unit quaternion of a rotation by `angle` (rad) about +y.
pub fn pitch(angle: f64) -> Value {
    json!({"x": 0.0, "y": (angle / 2.0).sin(), "z": 0.0, "w": (angle / 2.0).cos()})
}

/// A 3-vector as `{x, y, z}`.
pub fn vector([x, y, z]: [f64; 3]) -> Value {
    json!({"x": x, "y": y, "z": z})
}

/// A pose: `position` (m) and a rotation by `angle` (rad) about +y.
pub fn pose(position: [f64; 3], angle: f64) -> Value {
    json!({"position": vector(position), "orientation": pitch(angle)})
}

/// An RGBA colour, each in `[0, 1]`.
pub fn color([r, g, b, a]: [f64; 4]) -> Value {
    json!({"r": r, "g": g, "b": b, "a": a})
}

/// `foxglove.FrameTransforms` for `sample`: world → `foot` at the foot's true pose, then
/// each `(parent, child, origin)` of `frames` (m) turned by its joint's true angle.
pub fn frame_transforms(foot: &str, frames: &[(String, String, [f64; 3])], s: &Sample) -> Value {
    let stamp = time(s.time);
    let mut list = vec![json!({
        "timestamp": stamp, "parent_frame_id": "world", "child_frame_id": foot,
        "translation": vector([s.foot_x, 0.0, s.foot_z]), "rotation": pitch(s.foot_pitch),
    })];
    for ((parent, child, origin), joint) in frames.iter().zip(s.joints()) {
        list.push(json!({
            "timestamp": stamp, "parent_frame_id": parent, "child_frame_id": child,
            "translation": vector(*origin), "rotation": pitch(joint.angle_true),
        }));
    }
    json!({ "transforms": list })
}

/// `foxglove.JointStates` for `sample`: per joint (URDF names, chain order) the true angle
/// (rad), rate (rad/s), acceleration over the tick (rad/s²) and the torque the motor applied
/// (N m).
pub fn joint_states(joint_names: &[String], s: &Sample) -> Value {
    let joints: Vec<Value> = joint_names
        .iter()
        .zip(s.joints())
        .map(|(name, j)| {
            json!({
                "name": name, "position": j.angle_true, "velocity": j.rate_true,
                "acceleration": j.acc_true, "effort": j.torque_applied,
            })
        })
        .collect();
    json!({"timestamp": time(s.time), "joints": joints})
}

/// `foxglove.Log`'s levels used here.
const INFO: u8 = 2;
const WARNING: u8 = 3;
const ERROR: u8 = 4;

/// `foxglove.Log` for an event: `name` is the event's kind (`disturbance_start`, `fall`, ...),
/// `message` the event's other fields as one JSON object in text (`{"index":0,"point":"A"}`),
/// so a reader keeps every field; level ERROR for a fall, WARNING for a limit that starts
/// clipping or a fault that starts, INFO otherwise.
pub fn log(e: &Event) -> Value {
    let level = match e.kind {
        EventKind::Fall(_) => ERROR,
        EventKind::SaturationStart { .. } | EventKind::FaultStart { .. } => WARNING,
        _ => INFO,
    };
    let mut fields = serde_json::to_value(&e.kind).unwrap_or(Value::Null);
    let name = fields
        .as_object_mut()
        .and_then(|m| m.remove("kind"))
        .and_then(|k| k.as_str().map(str::to_owned))
        .unwrap_or_default();
    json!({
        "timestamp": time(e.time), "level": level, "name": name,
        "message": fields.to_string(), "file": "", "line": 0,
    })
}

/// The event kind and its fields back from a `/events` message written by [`log`]; `None`
/// if `value` is not such a message.
pub fn read_log(value: &Value) -> Option<(String, Value)> {
    let name = value.get("name")?.as_str()?.to_owned();
    let fields = serde_json::from_str(value.get("message")?.as_str()?).ok()?;
    Some((name, fields))
}
