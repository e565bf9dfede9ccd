//! The MCAP log: JSON messages with JSON schemas on one channel per topic of zmp-sim's signal
//! table ([`zmp_sim::signals`]: the channels, schemas and messages all derive from it; this
//! module lists no field), `log_time` = simulation time, the controller status as named
//! flags, events, `foxglove.FrameTransforms` for the 3D panel, the URDF and scenario
//! attached, a metadata record. Written tick by tick, so a run that ends early still leaves a
//! finished, indexed file.
//!
//! **A killed run.** Messages go into zstd-compressed chunks of at most [`CHUNK_SIZE`]
//! uncompressed bytes, each built in memory and written to the file in one piece when it
//! closes ([`write_options`]: the writer does not seek back to patch a half-written chunk),
//! with no buffer between the writer and the file. A process killed with SIGKILL therefore
//! leaves a file whose every closed chunk is whole: the standard MCAP readers (and
//! [`Series::read`], [`crate::recover()`]) read the run up to the last closed chunk, and lose
//! at most the open one (about [`CHUNK_SIZE`] of JSON, under a second of a leg run).

use std::{collections::BTreeMap, fs::File, path::Path};

use serde_json::{Map, Value, json};
use zmp_core::Status;
use zmp_sim::{Event, Sample, signals};

mod chunk;
pub mod read;
mod series;
pub use series::Series;

use crate::error::{Error, Result};
use zmp_sim::ResolvedModel;

const STATUS_TOPIC: &str = "/controller_status";
const EVENT_TOPIC: &str = "/events";
const TF_TOPIC: &str = "/tf";
/// The name of the scenario's attachment.
const SCENARIO_ATTACHMENT: &str = "scenario.toml";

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

fn flag_schema(topic: &str, fields: &[&str]) -> String {
    let props: Map<String, Value> = fields
        .iter()
        .map(|f| ((*f).to_owned(), json!({"type": "integer"})))
        .collect();
    json!({"title": topic.trim_start_matches('/'), "type": "object", "properties": props})
        .to_string()
}

/// The uncompressed size at which a chunk of messages is closed and written, bytes. This
/// bounds what a SIGKILL loses and the writer's memory; larger chunks compress a little
/// better.
pub const CHUNK_SIZE: u64 = 256 * 1024;

/// The writer's options: zstd chunks of [`CHUNK_SIZE`], each written whole when it closes
/// (no seeking), so that every closed chunk survives a killed process.
pub fn write_options() -> mcap::WriteOptions {
    mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .chunk_size(Some(CHUNK_SIZE))
        .disable_seeking(true)
}

/// An mcap error on `path`: an I/O error keeps the operating system's error (the mcap crate's
/// own message for it names neither the file nor the cause).
pub(crate) fn mcap_error(path: &Path, e: mcap::McapError) -> Error {
    match e {
        mcap::McapError::Io(source) => Error::io(path, source),
        other => Error::Log {
            path: path.to_path_buf(),
            message: other.to_string(),
        },
    }
}

fn nanos(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

/// An open log.
pub struct Log {
    writer: mcap::Writer<File>,
    /// `(topic, channel)` of each topic of the signal table.
    channels: Vec<(&'static str, u16)>,
    /// The model's joint names, in chain order.
    joint_names: Vec<String>,
    status: u16,
    events: u16,
    tf: u16,
    sequence: u32,
    /// The first write's I/O failure (kind and text), which [`Self::finish`] reports again:
    /// after it the mcap writer only says "attempted another write after a write method
    /// failed", which names no cause.
    failed: Option<(std::io::ErrorKind, String)>,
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
        let err = |e: mcap::McapError| mcap_error(path, e);
        let file = File::create(path).map_err(|e| Error::io(path, e))?;
        let mut w = mcap::Writer::with_options(file, write_options()).map_err(err)?;
        let none = BTreeMap::new();
        let joint_names = model.joint_names();
        let mut channels = Vec::new();
        for topic in signals::topics() {
            let schema = signals::schema(topic, &joint_names).map_err(|e| Error::Log {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
            let schema = w
                .add_schema(
                    topic.trim_start_matches('/'),
                    "jsonschema",
                    schema.to_string().as_bytes(),
                )
                .map_err(err)?;
            let channel = w.add_channel(schema, topic, "json", &none).map_err(err)?;
            channels.push((topic, channel));
        }
        let mut flags: Vec<&str> = Status::from_bits(u32::MAX).names().collect();
        flags.push("bits");
        let schema = w
            .add_schema(
                "controller_status",
                "jsonschema",
                flag_schema(STATUS_TOPIC, &flags).as_bytes(),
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
                SCENARIO_ATTACHMENT.to_owned(),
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
            joint_names,
            status,
            events,
            tf,
            sequence: 0,
            failed: None,
            path: path.to_path_buf(),
            frames,
            foot,
        })
    }

    fn err(&self, e: mcap::McapError) -> Error {
        mcap_error(&self.path, e)
    }

    fn write(&mut self, channel: u16, time: f64, value: &Value) -> Result<()> {
        self.sequence += 1;
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: nanos(time),
            publish_time: nanos(time),
        };
        let written = self
            .writer
            .write_to_known_channel(&header, value.to_string().as_bytes());
        match written {
            Ok(()) => Ok(()),
            Err(e) => {
                if let mcap::McapError::Io(io) = &e {
                    self.failed
                        .get_or_insert_with(|| (io.kind(), io.to_string()));
                }
                Err(self.err(e))
            }
        }
    }

    /// Writes one tick: every numeric channel, the status and the frame transforms.
    pub fn sample(&mut self, s: &Sample) -> Result<()> {
        for (topic, channel) in self.channels.clone() {
            let msg = signals::message(topic, &self.joint_names, s).map_err(|e| Error::Log {
                path: self.path.clone(),
                message: e.to_string(),
            })?;
            self.write(channel, s.time, &msg)?;
        }
        let st = Status::from_bits(s.status);
        let mut msg: Map<String, Value> = Status::from_bits(u32::MAX)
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
            .zip(s.joints().iter().map(|j| j.angle_true))
        {
            list.push(json!({
                "timestamp": stamp, "parent_frame_id": parent, "child_frame_id": child,
                "translation": {"x": origin[0], "y": origin[1], "z": origin[2]}, "rotation": pitch(angle),
            }));
        }
        json!({ "transforms": list })
    }

    /// Finishes the file (summary, indexes).
    /// After a failed write, the error is that write's (the file and the OS error).
    pub fn finish(mut self) -> Result<()> {
        if let Some((kind, text)) = self.failed.take() {
            return Err(Error::io(&self.path, std::io::Error::new(kind, text)));
        }
        let done = self.writer.finish();
        done.map(drop).map_err(|e| self.err(e))
    }
}
