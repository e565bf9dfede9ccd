//! The MCAP log: JSON messages with JSON schemas on one channel per signal group, `log_time`
//! = simulation time, `foxglove.FrameTransforms` for the 3D panel, the URDF and scenario
//! attached, a metadata record. Written tick by tick, so a run that ends early still leaves a
//! finished, indexed file.

use std::{collections::BTreeMap, fs::File, io::BufWriter, path::Path};

use serde_json::{Map, Value, json};
use zmp_core::Status;
use zmp_sim::{Event, Sample};

use crate::error::{Error, Result};
use zmp_sim::ResolvedModel;

type Field = (&'static str, fn(&Sample) -> f64);

/// The numeric channels: `(topic, fields)`. The plots read these same names back.
pub const TOPICS: &[(&str, &[Field])] = &[
    (
        "/joints",
        &[
            ("ankle_angle", |s| s.ankle_angle),
            ("ankle_angle_true", |s| s.ankle_angle_true),
            ("ankle_rate", |s| s.ankle_rate),
            ("ankle_rate_true", |s| s.ankle_rate_true),
            ("knee_angle", |s| s.knee_angle),
            ("knee_angle_true", |s| s.knee_angle_true),
            ("knee_rate", |s| s.knee_rate),
            ("knee_rate_true", |s| s.knee_rate_true),
            ("knee_reference", |s| s.knee_reference),
        ],
    ),
    (
        "/corner_forces",
        &[
            ("raw_0", |s| s.corner_raw[0]),
            ("raw_1", |s| s.corner_raw[1]),
            ("raw_2", |s| s.corner_raw[2]),
            ("raw_3", |s| s.corner_raw[3]),
            ("calibrated_0", |s| s.corner_force[0]),
            ("calibrated_1", |s| s.corner_force[1]),
            ("calibrated_2", |s| s.corner_force[2]),
            ("calibrated_3", |s| s.corner_force[3]),
            ("true_0", |s| s.corner_force_true[0]),
            ("true_1", |s| s.corner_force_true[1]),
            ("true_2", |s| s.corner_force_true[2]),
            ("true_3", |s| s.corner_force_true[3]),
        ],
    ),
    (
        "/cop",
        &[
            ("x", |s| s.cop_x),
            ("y", |s| s.cop_y),
            ("x_true", |s| s.cop_x_true),
            ("y_true", |s| s.cop_y_true),
            ("normal_force", |s| s.normal_force),
            ("normal_force_true", |s| s.normal_force_true),
        ],
    ),
    (
        "/zmp",
        &[
            ("command", |s| s.zmp_command),
            ("motion_true", |s| s.zmp_motion_true),
        ],
    ),
    (
        "/momentum",
        &[
            ("estimate", |s| s.momentum),
            ("true", |s| s.momentum_true),
            ("reference", |s| s.momentum_reference),
        ],
    ),
    ("/com", &[("x", |s| s.com_x_true), ("z", |s| s.com_z_true)]),
    (
        "/torques",
        &[
            ("ankle_command", |s| s.ankle_torque_command),
            ("ankle_applied", |s| s.ankle_torque_applied),
            ("knee_command", |s| s.knee_torque_command),
            ("knee_applied", |s| s.knee_torque_applied),
        ],
    ),
];

const STATUS_TOPIC: &str = "/controller_status";
const EVENT_TOPIC: &str = "/events";
const TF_TOPIC: &str = "/tf";

/// Foxglove's `foxglove.FrameTransforms` JSON schema (the fields the 3D panel reads).
const FRAME_TRANSFORMS_SCHEMA: &str = r#"{
  "title": "foxglove.FrameTransforms",
  "description": "An array of FrameTransform messages",
  "type": "object",
  "properties": {
    "transforms": {
      "type": "array",
      "items": {
        "title": "foxglove.FrameTransform",
        "type": "object",
        "properties": {
          "timestamp": {"type": "object", "title": "time",
            "properties": {"sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}},
          "parent_frame_id": {"type": "string"},
          "child_frame_id": {"type": "string"},
          "translation": {"type": "object", "title": "foxglove.Vector3",
            "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}},
          "rotation": {"type": "object", "title": "foxglove.Quaternion",
            "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}}
        }
      }
    }
  }
}"#;

fn numeric_schema(topic: &str, fields: &[&str]) -> String {
    let props: Map<String, Value> = fields
        .iter()
        .map(|f| ((*f).to_owned(), json!({"type": "number"})))
        .collect();
    json!({"title": topic.trim_start_matches('/'), "type": "object", "properties": props})
        .to_string()
}

fn nanos(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

/// An open log.
pub struct Log {
    writer: mcap::Writer<BufWriter<File>>,
    channels: Vec<u16>,
    status: u16,
    events: u16,
    tf: u16,
    sequence: u32,
    /// The file, for errors.
    path: std::path::PathBuf,
    /// `(parent, child, joint origin)` of each joint, and the foot's link name.
    frames: Vec<(String, String, [f64; 3])>,
    foot: String,
}

impl Log {
    /// Creates the file and writes schemas, channels, attachments and metadata.
    pub fn create(
        path: &Path,
        resolved: &ResolvedModel,
        scenario_text: &str,
        metadata: BTreeMap<String, String>,
    ) -> Result<Self> {
        let model = &resolved.model;
        let err = |e: mcap::McapError| Error::Log {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let file = File::create(path).map_err(|e| Error::io(path, e))?;
        let mut w = mcap::Writer::new(BufWriter::new(file)).map_err(err)?;
        let none = BTreeMap::new();
        let mut channels = Vec::new();
        for (topic, fields) in TOPICS {
            let names: Vec<&str> = fields.iter().map(|f| f.0).collect();
            let schema = w
                .add_schema(
                    topic.trim_start_matches('/'),
                    "jsonschema",
                    numeric_schema(topic, &names).as_bytes(),
                )
                .map_err(err)?;
            channels.push(w.add_channel(schema, topic, "json", &none).map_err(err)?);
        }
        let mut flags: Vec<&str> = Status::from_bits(u8::MAX).names().collect();
        flags.push("bits");
        let schema = w
            .add_schema(
                "controller_status",
                "jsonschema",
                numeric_schema(STATUS_TOPIC, &flags).as_bytes(),
            )
            .map_err(err)?;
        let status = w
            .add_channel(schema, STATUS_TOPIC, "json", &none)
            .map_err(err)?;
        let event_schema = json!({"title": "event", "type": "object",
            "properties": {"time": {"type": "number"}, "kind": {"type": "string"}}})
        .to_string();
        let schema = w
            .add_schema("event", "jsonschema", event_schema.as_bytes())
            .map_err(err)?;
        let events = w
            .add_channel(schema, EVENT_TOPIC, "json", &none)
            .map_err(err)?;
        let schema = w
            .add_schema(
                "foxglove.FrameTransforms",
                "jsonschema",
                FRAME_TRANSFORMS_SCHEMA.as_bytes(),
            )
            .map_err(err)?;
        let tf = w
            .add_channel(schema, TF_TOPIC, "json", &none)
            .map_err(err)?;

        for (name, media, data) in [
            (
                resolved.file_name.clone(),
                "application/xml",
                resolved.urdf.as_bytes().to_vec(),
            ),
            (
                "scenario.toml".to_owned(),
                "application/toml",
                scenario_text.as_bytes().to_vec(),
            ),
        ] {
            w.attach(&mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name,
                media_type: media.to_owned(),
                data: std::borrow::Cow::Owned(data),
            })
            .map_err(err)?;
        }
        w.write_metadata(&mcap::records::Metadata {
            name: "zmp".into(),
            metadata,
        })
        .map_err(err)?;

        let frames = model
            .joints
            .iter()
            .enumerate()
            .filter_map(|(i, j)| {
                let parent = model.bodies.get(i)?.name.clone();
                let child = model.bodies.get(i + 1)?.name.clone();
                Some((parent, child, j.origin))
            })
            .collect();
        let foot = model
            .bodies
            .first()
            .map_or("foot".into(), |b| b.name.clone());
        Ok(Self {
            writer: w,
            channels,
            status,
            events,
            tf,
            sequence: 0,
            path: path.to_path_buf(),
            frames,
            foot,
        })
    }

    fn err(&self, e: mcap::McapError) -> Error {
        Error::Log {
            path: self.path.clone(),
            message: e.to_string(),
        }
    }

    fn write(&mut self, channel: u16, time: f64, value: &Value) -> Result<()> {
        self.sequence += 1;
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: nanos(time),
            publish_time: nanos(time),
        };
        self.writer
            .write_to_known_channel(&header, value.to_string().as_bytes())
            .map_err(|e| self.err(e))
    }

    /// Writes one tick: every numeric channel, the status and the frame transforms.
    pub fn sample(&mut self, s: &Sample) -> Result<()> {
        for ((_, fields), channel) in TOPICS.iter().zip(self.channels.clone()) {
            let msg: Map<String, Value> = fields
                .iter()
                .map(|(n, f)| ((*n).to_owned(), json!(f(s))))
                .collect();
            self.write(channel, s.time, &Value::Object(msg))?;
        }
        let st = Status::from_bits(s.status);
        let mut msg: Map<String, Value> = Status::from_bits(u8::MAX)
            .names()
            .map(|n| (n.to_owned(), json!(u8::from(st.names().any(|m| m == n)))))
            .collect();
        msg.insert("bits".into(), json!(s.status));
        self.write(self.status, s.time, &Value::Object(msg))?;
        let tf = self.transforms(s);
        self.write(self.tf, s.time, &tf)
    }

    /// Writes an event.
    pub fn event(&mut self, e: &Event) -> Result<()> {
        let mut v = serde_json::to_value(e).unwrap_or(Value::Null);
        if let Value::Object(m) = &mut v {
            m.insert("time".into(), json!(e.time));
        }
        self.write(self.events, e.time, &v)
    }

    fn transforms(&self, s: &Sample) -> Value {
        let stamp =
            json!({"sec": (s.time.max(0.0)) as u64, "nsec": (nanos(s.time) % 1_000_000_000)});
        let pitch =
            |a: f64| json!({"x": 0.0, "y": (a / 2.0).sin(), "z": 0.0, "w": (a / 2.0).cos()});
        let mut list = vec![json!({
            "timestamp": stamp, "parent_frame_id": "world", "child_frame_id": self.foot,
            "translation": {"x": s.foot_x, "y": 0.0, "z": s.foot_z}, "rotation": pitch(s.foot_pitch),
        })];
        for ((parent, child, origin), angle) in self
            .frames
            .iter()
            .zip([s.ankle_angle_true, s.knee_angle_true])
        {
            list.push(json!({
                "timestamp": stamp, "parent_frame_id": parent, "child_frame_id": child,
                "translation": {"x": origin[0], "y": origin[1], "z": origin[2]}, "rotation": pitch(angle),
            }));
        }
        json!({ "transforms": list })
    }

    /// Finishes the file (summary, indexes).
    pub fn finish(mut self) -> Result<()> {
        let done = self.writer.finish();
        done.map(drop).map_err(|e| self.err(e))
    }
}

/// Time series read back from a log: `topic/field` → values, and the time base.
pub struct Series {
    /// Time of each tick, s.
    pub time: Vec<f64>,
    /// Values per `topic/field`, aligned with `time`.
    pub columns: BTreeMap<String, Vec<f64>>,
    /// Events as `(time, kind)`.
    pub events: Vec<(f64, String)>,
    /// The metadata record `zmp`.
    pub metadata: BTreeMap<String, String>,
}

impl Series {
    /// A column by `topic/field` name (empty if absent).
    pub fn col(&self, name: &str) -> &[f64] {
        self.columns.get(name).map_or(&[], Vec::as_slice)
    }

    /// From samples in memory, with the same names the log uses.
    pub fn from_samples(
        samples: &[Sample],
        events: &[Event],
        metadata: BTreeMap<String, String>,
    ) -> Self {
        let mut columns = BTreeMap::new();
        for (topic, fields) in TOPICS {
            for (name, f) in *fields {
                columns.insert(format!("{topic}/{name}"), samples.iter().map(f).collect());
            }
        }
        let events = events
            .iter()
            .map(|e| {
                (
                    e.time,
                    serde_json::to_value(e)
                        .ok()
                        .and_then(|v| v.get("kind").and_then(|k| k.as_str().map(str::to_owned)))
                        .unwrap_or_default(),
                )
            })
            .collect();
        Self {
            time: samples.iter().map(|s| s.time).collect(),
            columns,
            events,
            metadata,
        }
    }

    /// Reads a log written by [`Log`].
    pub fn read(path: &Path) -> Result<Self> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        let bad = |e: mcap::McapError| Error::Log {
            path: path.to_path_buf(),
            message: format!("not a readable MCAP file: {e}"),
        };
        let mut columns: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        let mut time = Vec::new();
        let mut events = Vec::new();
        for message in mcap::MessageStream::new(&bytes).map_err(bad)? {
            let m = message.map_err(bad)?;
            let topic = m.channel.topic.as_str();
            let Ok(Value::Object(obj)) = serde_json::from_slice::<Value>(&m.data) else {
                continue;
            };
            if topic == EVENT_TOPIC {
                let kind = obj
                    .get("kind")
                    .and_then(Value::as_str)
                    .unwrap_or_default()
                    .to_owned();
                events.push((m.log_time as f64 * 1e-9, kind));
            } else if let Some((first, _)) = TOPICS.first() {
                if topic == *first {
                    time.push(m.log_time as f64 * 1e-9);
                }
                if TOPICS.iter().any(|(t, _)| *t == topic) {
                    for (k, v) in obj {
                        columns
                            .entry(format!("{topic}/{k}"))
                            .or_default()
                            .push(v.as_f64().unwrap_or(f64::NAN));
                    }
                }
            }
        }
        let summary = mcap::Summary::read(&bytes).map_err(bad)?;
        let mut metadata = BTreeMap::new();
        if let Some(summary) = summary {
            for index in &summary.metadata_indexes {
                if let Ok(m) = mcap::read::metadata(&bytes, index) {
                    metadata.extend(m.metadata);
                }
            }
        }
        Ok(Self {
            time,
            columns,
            events,
            metadata,
        })
    }
}
