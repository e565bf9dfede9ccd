//! The MCAP log: JSON messages with JSON schemas (or protobuf messages with protobuf
//! descriptors, see [`encoding`]) on one channel per topic of zmp-sim's signal
//! table ([`zmp_sim::signals`]: the channels, schemas and messages all derive from it; this
//! module lists no field), `log_time` = simulation time, the controller status as named
//! flags, the channels Foxglove knows by their official schemas ([`foxglove`]: `/tf`,
//! `/joint_states` at [`VIEW_RATE`], `/events` as `foxglove.Log`, `/robot_description`, and
//! the scene on the sole, `/markers`, with the sole's edges on `/sole`, see [`Markers`]), the
//! URDF and scenario attached, a metadata record. Written tick by tick, so a run that ends
//! early still leaves a finished, indexed file.
//!
//! **A killed run.** Messages go into zstd-compressed chunks of at most [`CHUNK_SIZE`]
//! uncompressed bytes, each built in memory and written to the file in one piece when it
//! closes ([`write_options`]: the writer does not seek back to patch a half-written chunk),
//! with no buffer between the writer and the file. A process killed with SIGKILL therefore
//! leaves a file whose every closed chunk is whole: the standard MCAP readers (and
//! [`Series::read`], [`crate::recover()`]) read the run up to the last closed chunk, and lose
//! at most the open one (about [`CHUNK_SIZE`] of JSON, under a second of a leg run).

use std::{collections::BTreeMap, fs::File, path::Path};

use serde::{Serialize, ser::SerializeMap};
use serde_json::{Map, Value, json};
use zmp_core::Status;
use zmp_sim::{Event, Sample, SimConfig, signals};

mod chunk;
pub mod decode;
pub mod encoding;
pub mod foxglove;
mod markers;
pub mod proto;
pub mod read;
mod series;
pub use markers::{Markers, PERIOD as MARKER_PERIOD, REACTION_SCALE, SOLE_TOPIC, TAP_SCALE};
pub use series::{Losses, Series};

pub use encoding::Encoding;
use encoding::{Proto, channel_schema};
use prost_reflect::MessageDescriptor;

use crate::error::{Error, Result};
use zmp_sim::ResolvedModel;

const STATUS_TOPIC: &str = "/controller_status";
/// The name of the scenario's attachment.
pub(super) const SCENARIO_ATTACHMENT: &str = "scenario.toml";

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

/// Adds the log's channels, each with its schema in the log's encoding.
struct Adder<'a> {
    w: &'a mut mcap::Writer<File>,
    encoding: Encoding,
    /// The protobuf message of each channel added (protobuf only).
    encoders: BTreeMap<u16, MessageDescriptor>,
    path: &'a Path,
}

impl Adder<'_> {
    /// Adds `topic`, whose JSON form is the JSON Schema `json_text` named `json_name` and
    /// whose protobuf form is `proto`; its channel id.
    fn channel(
        &mut self,
        topic: &str,
        json_name: &str,
        json_text: &str,
        proto: Proto<'_>,
    ) -> Result<u16> {
        let path = self.path;
        let schema =
            channel_schema(self.encoding, json_name, json_text, proto).map_err(|e| Error::Log {
                path: path.to_path_buf(),
                message: format!("channel `{topic}`: {e}"),
            })?;
        let err = |e| mcap_error(path, e);
        let id = self
            .w
            .add_schema(&schema.name, self.encoding.schema_encoding(), &schema.data)
            .map_err(err)?;
        let channel = self
            .w
            .add_channel(id, topic, self.encoding.name(), &BTreeMap::new())
            .map_err(err)?;
        if let Some(message) = schema.descriptor {
            self.encoders.insert(channel, message);
        }
        Ok(channel)
    }
}

/// The fields of `/controller_status` in key order (the order of a JSON object's keys in
/// serde_json): a 0/1 integer per flag of [`Status::NAMED`] and `bits`, the raw bits.
fn status_fields() -> Vec<(&'static str, Option<Status>)> {
    let mut fields: Vec<_> = Status::NAMED
        .iter()
        .map(|&(flag, name)| (name, Some(flag)))
        .chain([("bits", None)])
        .collect();
    fields.sort_by_key(|f| f.0);
    fields
}

/// One tick's `/controller_status` message: every flag of `fields` as 0 or 1, `bits` as the
/// raw bits.
struct StatusMessage {
    fields: Vec<(&'static str, Option<Status>)>,
    status: Status,
}

impl Serialize for StatusMessage {
    fn serialize<S: serde::Serializer>(
        &self,
        serializer: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.fields.len()))?;
        for &(name, flag) in &self.fields {
            match flag {
                Some(flag) => map.serialize_entry(name, &u8::from(self.status.contains(flag)))?,
                None => map.serialize_entry(name, &self.status.bits())?,
            }
        }
        map.end()
    }
}

fn nanos(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

/// An open log.
pub struct Log {
    writer: mcap::Writer<File>,
    /// The channel and the message layout of each topic of the signal table.
    channels: Vec<(u16, signals::Layout)>,
    /// The protobuf message of each channel (none in the JSON encoding).
    encoders: BTreeMap<u16, MessageDescriptor>,
    /// The model's joint names, in chain order.
    joint_names: Vec<String>,
    status: u16,
    /// The fields of the status message in key order.
    status_fields: Vec<(&'static str, Option<Status>)>,
    /// The buffer a JSON message is serialized into (reused, tick after tick).
    buffer: Vec<u8>,
    /// The channels of [`foxglove::CHANNELS`], in its order.
    events: u16,
    tf: u16,
    joint_states: u16,
    markers: u16,
    /// `/sole`, written with each scene.
    sole: u16,
    /// The scene of `/markers` and its cadence.
    scene: Markers,
    /// Ticks written.
    ticks: u64,
    /// `/tf` and `/joint_states` are written every this many ticks (the views' rate).
    view_every: u64,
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

/// The rate of the channels only drawn (`/tf`, `/joint_states`), Hz; the analysis channels
/// (the signal table's, `/controller_status`) keep every tick.
pub const VIEW_RATE: f64 = 100.0;

impl Log {
    /// Creates the file and writes schemas, channels, attachments, metadata and the robot
    /// description (`/robot_description` at t = 0) of a run of `config` on `resolved`, the
    /// messages in `encoding` (named in the metadata under [`encoding::METADATA_KEY`]).
    pub fn create(
        path: &Path,
        resolved: &ResolvedModel,
        config: &SimConfig,
        scenario_text: &str,
        metadata: BTreeMap<String, String>,
        encoding: Encoding,
    ) -> Result<Self> {
        let model = &resolved.model;
        let scene = Markers::new(model, config)?;
        let err = |e: mcap::McapError| mcap_error(path, e);
        let file = File::create(path).map_err(|e| Error::io(path, e))?;
        let mut w = mcap::Writer::with_options(file, write_options()).map_err(err)?;
        let joint_names = model.joint_names();
        let mut channels = Vec::new();
        let mut add = Adder {
            w: &mut w,
            encoding,
            encoders: BTreeMap::new(),
            path,
        };
        for topic in signals::topics() {
            let schema = signals::schema(topic, &joint_names).map_err(|e| Error::Log {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
            let name = topic.trim_start_matches('/');
            let message = format!("zmp.{}", proto::type_name(name));
            let schema = schema.to_string();
            let channel = add.channel(topic, name, &schema, Proto::Derived(&message))?;
            let layout = signals::Layout::new(topic, &joint_names).map_err(|e| Error::Log {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
            channels.push((channel, layout));
        }
        let status_fields = status_fields();
        let flags: Vec<&str> = status_fields.iter().map(|f| f.0).collect();
        let status = add.channel(
            STATUS_TOPIC,
            "controller_status",
            &flag_schema(STATUS_TOPIC, &flags),
            Proto::Derived("zmp.ControllerStatus"),
        )?;
        let mut known = [0; foxglove::CHANNELS.len()];
        for (id, (topic, name, text)) in known.iter_mut().zip(foxglove::CHANNELS) {
            *id = add.channel(topic, name, text, Proto::Foxglove(name))?;
        }
        let [tf, joint_states, events, markers] = known;
        let description = add.channel(
            foxglove::ROBOT_DESCRIPTION_TOPIC,
            foxglove::ROBOT_DESCRIPTION_SCHEMA,
            &foxglove::robot_description_schema(),
            Proto::Derived(foxglove::ROBOT_DESCRIPTION_MESSAGE),
        )?;
        let sole = add.channel(
            markers::SOLE_TOPIC,
            "sole",
            &markers::sole_schema(),
            Proto::Derived("zmp.Sole"),
        )?;
        let encoders = add.encoders;
        let mut metadata = metadata;
        metadata.insert(encoding::METADATA_KEY.into(), encoding.name().into());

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
        let mut log = Self {
            writer: w,
            channels,
            encoders,
            joint_names,
            status,
            status_fields,
            buffer: Vec::new(),
            events,
            tf,
            joint_states,
            markers,
            sole,
            scene,
            ticks: 0,
            view_every: (1.0 / (VIEW_RATE * config.dt)).round().max(1.0) as u64,
            sequence: 0,
            failed: None,
            path: path.to_path_buf(),
            frames,
            foot,
        };
        log.write(description, 0.0, &json!({ "data": resolved.urdf }))?;
        Ok(log)
    }

    fn err(&self, e: mcap::McapError) -> Error {
        mcap_error(&self.path, e)
    }

    /// Writes `message` on `channel` at `time`: its compact JSON (what `Value::to_string`
    /// writes for the same object) or its protobuf encoding.
    fn write(&mut self, channel: u16, time: f64, message: &impl Serialize) -> Result<()> {
        let log_error = |message: String| Error::Log {
            path: self.path.clone(),
            message,
        };
        if let Some(descriptor) = self.encoders.get(&channel) {
            let data = serde_json::to_value(message)
                .map_err(|e| e.to_string())
                .and_then(|value| proto::encode(&value, descriptor))
                .map_err(log_error)?;
            return self.put(channel, time, &data);
        }
        // The JSON goes into the log's one buffer, reused message after message.
        let mut data = std::mem::take(&mut self.buffer);
        data.clear();
        let written = serde_json::to_writer(&mut data, message)
            .map_err(|e| log_error(e.to_string()))
            .and_then(|()| self.put(channel, time, &data));
        self.buffer = data;
        written
    }

    /// Writes the encoded message `data` on `channel` at `time`.
    fn put(&mut self, channel: u16, time: f64, data: &[u8]) -> Result<()> {
        self.sequence += 1;
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: nanos(time),
            publish_time: nanos(time),
        };
        let written = self.writer.write_to_known_channel(&header, data);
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

    /// Writes one tick: its `events` (those new in the tick, at their own times, which are
    /// the tick's start), then every numeric channel and the status, and at their rates the
    /// frame transforms, joint states and the scene.
    pub fn sample(&mut self, s: &Sample, events: &[Event]) -> Result<()> {
        for e in events {
            self.write(self.events, e.time, &foxglove::log(e))?;
        }
        let channels = std::mem::take(&mut self.channels);
        let written = channels
            .iter()
            .try_for_each(|(channel, layout)| self.write(*channel, s.time, &layout.of(s)));
        self.channels = channels;
        written?;
        let status = StatusMessage {
            fields: std::mem::take(&mut self.status_fields),
            status: Status::from_bits(s.status),
        };
        let written = self.write(self.status, s.time, &status);
        self.status_fields = status.fields;
        written?;
        if self.ticks.is_multiple_of(self.view_every) {
            let tf = foxglove::frame_transforms(&self.foot, &self.frames, s);
            self.write(self.tf, s.time, &tf)?;
            let joints = foxglove::joint_states(&self.joint_names, s);
            self.write(self.joint_states, s.time, &joints)?;
        }
        self.ticks += 1;
        if let Some(scene) = self.scene.tick(s, events) {
            self.write(self.markers, s.time, &scene)?;
            let edges = self.scene.edges();
            self.write(self.sole, s.time, &edges)?;
        }
        Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_status_message_is_the_object_of_its_flags_and_bits() {
        let fields = status_fields();
        for bits in [0, 1, 0b101, 1 << 24, u32::MAX, 0x8000_0001] {
            let status = Status::from_bits(bits);
            // The object built key by key (serde_json sorts its keys).
            let mut object = Map::new();
            for (flag, name) in Status::NAMED {
                object.insert(name.into(), json!(u8::from(status.contains(flag))));
            }
            object.insert("bits".into(), json!(bits));
            let message = StatusMessage {
                fields: fields.clone(),
                status,
            };
            let written = serde_json::to_string(&message).unwrap();
            assert_eq!(written, Value::Object(object).to_string(), "{bits:#x}");
        }
    }
}
