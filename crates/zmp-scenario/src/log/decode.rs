//! A log's messages back as JSON values, whatever their encoding: the reader takes the schema
//! and channel records as they come ([`Decoder::record`]) and turns each message into the
//! `serde_json::Value` the writer built ([`Decoder::message`]), so every reader of a log
//! ([`super::Series::read`], `zmp plot`, the tests) works on both encodings.

use std::collections::BTreeMap;

use mcap::records::Record;
use prost_reflect::{DescriptorPool, MessageDescriptor};
use serde_json::Value;

use super::Encoding;
use super::proto;

/// How one channel's messages are read.
#[derive(Clone, Debug)]
enum Codec {
    Json,
    Protobuf(MessageDescriptor),
    /// An encoding zmp does not read (its messages are skipped).
    Other,
}

/// The channels seen so far, each with its topic and how its messages decode.
#[derive(Clone, Debug, Default)]
pub struct Decoder {
    /// `(name, encoding, data)` of each schema record by id.
    schemas: BTreeMap<u16, (String, String, Vec<u8>)>,
    /// Topic and codec by channel id.
    channels: BTreeMap<u16, (String, Codec)>,
}

impl Decoder {
    /// Takes a schema or a channel record (any other record is ignored). A protobuf channel
    /// whose schema is missing, does not decode as a `FileDescriptorSet` or does not hold the
    /// message it names is an error naming the topic.
    pub fn record(&mut self, record: &Record<'_>) -> Result<(), String> {
        match record {
            Record::Schema { header, data } => {
                self.schemas.insert(
                    header.id,
                    (header.name.clone(), header.encoding.clone(), data.to_vec()),
                );
            }
            Record::Channel(c) => {
                let codec = match c.message_encoding.as_str() {
                    "json" => Codec::Json,
                    "protobuf" => Codec::Protobuf(
                        self.descriptor(c.schema_id)
                            .map_err(|e| format!("channel `{}`: {e}", c.topic))?,
                    ),
                    _ => Codec::Other,
                };
                self.channels.insert(c.id, (c.topic.clone(), codec));
            }
            _ => {}
        }
        Ok(())
    }

    fn descriptor(&self, schema: u16) -> Result<MessageDescriptor, String> {
        let (name, encoding, data) = self
            .schemas
            .get(&schema)
            .ok_or_else(|| format!("no schema record {schema} before it"))?;
        let want = Encoding::Protobuf.schema_encoding();
        if encoding != want {
            return Err(format!("its schema `{name}` is `{encoding}`, not `{want}`"));
        }
        let pool = DescriptorPool::decode(data.as_slice())
            .map_err(|e| format!("its schema `{name}` is no FileDescriptorSet: {e}"))?;
        pool.get_message_by_name(name)
            .ok_or_else(|| format!("its schema holds no message `{name}`"))
    }

    /// Whether a channel record for `channel` was seen (a message on a channel never
    /// declared is damage, not a channel zmp skips).
    pub fn knows(&self, channel: u16) -> bool {
        self.channels.contains_key(&channel)
    }

    /// The topic of `channel` and its message in `data` as a JSON value; `None` for a channel
    /// not seen (or of an encoding zmp does not read), an error if the message does not
    /// decode.
    pub fn message(&self, channel: u16, data: &[u8]) -> Option<(&str, Result<Value, String>)> {
        let (topic, codec) = self.channels.get(&channel)?;
        let value = match codec {
            Codec::Json => serde_json::from_slice(data).map_err(|e| e.to_string()),
            Codec::Protobuf(message) => proto::decode(data, message),
            Codec::Other => return None,
        };
        Some((topic, value))
    }
}
