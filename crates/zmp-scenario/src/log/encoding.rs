//! The two encodings of a log's messages, chosen per run (`[output] encoding` in a scenario,
//! `zmp run --encoding`, `zmp.run_scenario(..., encoding=)`), and each channel's schema
//! record in them.
//!
//! - [`Encoding::Json`] (the default): JSON messages with JSON Schemas (`jsonschema`).
//! - [`Encoding::Protobuf`]: protobuf messages, each schema a binary `FileDescriptorSet`
//!   holding the message's file and every file it imports, named by the message's full name,
//!   as Foxglove reads them natively. The well-known channels use the official Foxglove
//!   messages ([`super::proto::foxglove`]); every other channel a descriptor derived at run
//!   time from the same JSON Schema its JSON form carries ([`super::proto::from_json_schema`]),
//!   so the signal table stays the only list of fields.
//!
//! Either way the log builds each message as one `serde_json::Value`; the protobuf encoder
//! turns that value into protobuf through the channel's descriptor, and the reader
//! ([`super::decode::Decoder`]) turns it back into the same value.

use prost_reflect::MessageDescriptor;
use serde::{Deserialize, Serialize};

use super::proto;

/// The key of the log's metadata record that names the encoding ([`Encoding::name`]).
pub const METADATA_KEY: &str = "encoding";

/// How a log's messages are encoded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Encoding {
    /// JSON messages, JSON Schemas.
    #[default]
    Json,
    /// Protobuf messages, `FileDescriptorSet` schemas.
    Protobuf,
}

impl Encoding {
    /// Every encoding, in the order they are listed to a user.
    pub const ALL: [Self; 2] = [Self::Json, Self::Protobuf];

    /// The name in a scenario and on the command line (`json`, `protobuf`), which is also
    /// the MCAP channel's `message_encoding`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Json => "json",
            Self::Protobuf => "protobuf",
        }
    }

    /// The MCAP schema record's `encoding`.
    pub fn schema_encoding(self) -> &'static str {
        match self {
            Self::Json => "jsonschema",
            Self::Protobuf => "protobuf",
        }
    }
}

impl std::fmt::Display for Encoding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Encoding {
    type Err = String;

    /// An encoding by its [`Encoding::name`]; an unknown name is an error listing the names.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|e| e.name() == s)
            .ok_or_else(|| {
                let names: Vec<String> = Self::ALL.iter().map(|e| format!("`{e}`")).collect();
                format!(
                    "unknown log encoding `{s}`: expected one of {}",
                    names.join(", ")
                )
            })
    }
}

/// Which protobuf message a channel's messages are in the protobuf encoding.
#[derive(Clone, Copy, Debug)]
pub(super) enum Proto<'a> {
    /// An official Foxglove message, by full name (`foxglove.FrameTransforms`).
    Foxglove(&'a str),
    /// A message derived from the channel's JSON Schema, with this full name (`zmp.Joints`).
    Derived(&'a str),
}

/// A channel's schema record in one encoding, and the descriptor its messages are encoded
/// with (protobuf only).
pub(super) struct ChannelSchema {
    /// The schema record's name: the JSON Schema's title, or the message's full name.
    pub name: String,
    /// The schema record's data: the JSON Schema's text, or a `FileDescriptorSet`.
    pub data: Vec<u8>,
    /// The message's descriptor, for [`Encoding::Protobuf`].
    pub descriptor: Option<MessageDescriptor>,
}

/// The schema of a channel whose JSON form is the JSON Schema `json_text` named `json_name`,
/// and whose protobuf form is `proto`, in `encoding`. An error says why no descriptor could
/// be made (a field name that is no protobuf identifier, a type protobuf has not).
pub(super) fn channel_schema(
    encoding: Encoding,
    json_name: &str,
    json_text: &str,
    proto: Proto<'_>,
) -> Result<ChannelSchema, String> {
    let descriptor = match (encoding, proto) {
        (Encoding::Json, _) => {
            return Ok(ChannelSchema {
                name: json_name.to_owned(),
                data: json_text.as_bytes().to_vec(),
                descriptor: None,
            });
        }
        (Encoding::Protobuf, Proto::Foxglove(name)) => proto::foxglove(name)?,
        (Encoding::Protobuf, Proto::Derived(name)) => {
            let schema = serde_json::from_str(json_text)
                .map_err(|e| format!("the JSON Schema `{json_name}` does not parse: {e}"))?;
            proto::from_json_schema(name, &schema)?
        }
    };
    Ok(ChannelSchema {
        name: descriptor.full_name().to_owned(),
        data: proto::file_descriptor_set(&descriptor),
        descriptor: Some(descriptor),
    })
}
