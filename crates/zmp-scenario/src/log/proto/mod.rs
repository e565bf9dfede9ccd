//! The protobuf form of the log's messages: the descriptors ([`foxglove`] for the official
//! Foxglove messages, [`from_json_schema`] for the others) and the walker between a message's
//! `serde_json::Value` and its protobuf bytes ([`encode`], [`decode`]).
//!
//! **Why a walker of its own** rather than protobuf's JSON mapping (prost-reflect's serde
//! support): the log's JSON values follow Foxglove's JSON schemas, not protobuf's JSON mapping.
//! Times and durations are `{sec, nsec}` objects there (`google.protobuf.Timestamp` is an
//! RFC 3339 string in the mapping), enums are their numbers, and a -0.0 or a zero must come
//! back as written: the walker writes every field of the value, a default too (a protobuf
//! reader takes a value on the wire whatever it is), so a log read back gives bit-equal
//! numbers in either encoding. Decoding gives every field of the descriptor, times as
//! `{sec, nsec}` again.

mod descriptors;
mod wire;

pub use descriptors::{file_descriptor_set, foxglove, from_json_schema, type_name};
pub use wire::{decode, encode};

use prost_reflect::MessageDescriptor;

/// `google.protobuf.Timestamp` and `Duration`, written `{sec, nsec}` in Foxglove's JSON.
const TIME_TYPES: [&str; 2] = ["google.protobuf.Timestamp", "google.protobuf.Duration"];

/// The protobuf field of a Foxglove JSON time key, and back: `(json, protobuf)`.
const TIME_FIELDS: [(&str, &str); 2] = [("sec", "seconds"), ("nsec", "nanos")];

fn is_time(message: &MessageDescriptor) -> bool {
    TIME_TYPES.contains(&message.full_name())
}
