//! A message's `serde_json::Value` to protobuf bytes through its descriptor, and back.
//!
//! The encoder writes every field the value holds, in field-number order, a default value
//! too (proto3 writers usually skip zeros, which would turn a -0.0 into 0.0); repeated
//! numbers are packed where the descriptor says so. A key the message has no field for, a
//! value of the wrong type or out of the field's range is an error naming the field.

use prost::encoding::{WireType, encode_key, encode_varint};
use prost_reflect::{DynamicMessage, FieldDescriptor, Kind, MessageDescriptor, ReflectMessage};
use serde_json::{Map, Value};

use super::{TIME_FIELDS, is_time};

/// `value`, a JSON object, as the protobuf message `message`.
pub fn encode(value: &Value, message: &MessageDescriptor) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    encode_message(value, message, &mut out)?;
    Ok(out)
}

/// The protobuf message `message` in `bytes` as the JSON value [`encode`] takes: every field
/// of the descriptor (a default where the bytes have none), times as `{sec, nsec}`, enums as
/// numbers, a NaN as `null` (as serde_json writes it).
pub fn decode(bytes: &[u8], message: &MessageDescriptor) -> Result<Value, String> {
    let m = DynamicMessage::decode(message.clone(), bytes)
        .map_err(|e| format!("{}: {e}", message.full_name()))?;
    message_value(&m)
}

/// The JSON key of field `name` of `message` (`seconds` → `sec` in a time).
fn json_key<'a>(message: &MessageDescriptor, name: &'a str) -> &'a str {
    if is_time(message)
        && let Some((json, _)) = TIME_FIELDS.iter().find(|(_, p)| *p == name)
    {
        return json;
    }
    name
}

fn encode_message(
    value: &Value,
    message: &MessageDescriptor,
    out: &mut Vec<u8>,
) -> Result<(), String> {
    let Value::Object(map) = value else {
        return Err(format!(
            "{}: an object expected, not {value}",
            message.full_name()
        ));
    };
    let mut used = 0;
    for field in message.fields() {
        if let Some(v) = map.get(json_key(message, field.name())) {
            used += 1;
            encode_field(&field, v, out)?;
        }
    }
    if used < map.len() {
        let known: Vec<String> = message
            .fields()
            .map(|f| json_key(message, f.name()).to_owned())
            .collect();
        let unknown = map.keys().find(|k| !known.contains(k));
        return Err(format!(
            "{}: no field `{}`",
            message.full_name(),
            unknown.map_or("", |k| k.as_str())
        ));
    }
    Ok(())
}

fn encode_field(field: &FieldDescriptor, value: &Value, out: &mut Vec<u8>) -> Result<(), String> {
    let err = |why: String| format!("{}: {why}", field.full_name());
    let tag = field.number();
    if field.is_map() {
        return Err(err("map fields are not supported".into()));
    }
    if !field.is_list() {
        let kind = field.kind();
        encode_key(tag, wire_type(&kind), out);
        return encode_scalar(&kind, value, out).map_err(err);
    }
    let Value::Array(items) = value else {
        return Err(err(format!("an array expected, not {value}")));
    };
    let kind = field.kind();
    if field.is_packed() && !items.is_empty() {
        let mut packed = Vec::new();
        for item in items {
            encode_scalar(&kind, item, &mut packed).map_err(err)?;
        }
        encode_key(tag, WireType::LengthDelimited, out);
        encode_varint(packed.len() as u64, out);
        out.extend_from_slice(&packed);
    } else {
        for item in items {
            encode_key(tag, wire_type(&kind), out);
            encode_scalar(&kind, item, out).map_err(err)?;
        }
    }
    Ok(())
}

fn wire_type(kind: &Kind) -> WireType {
    match kind {
        Kind::Double | Kind::Fixed64 | Kind::Sfixed64 => WireType::SixtyFourBit,
        Kind::Float | Kind::Fixed32 | Kind::Sfixed32 => WireType::ThirtyTwoBit,
        Kind::String | Kind::Bytes | Kind::Message(_) => WireType::LengthDelimited,
        Kind::Int32
        | Kind::Int64
        | Kind::Uint32
        | Kind::Uint64
        | Kind::Sint32
        | Kind::Sint64
        | Kind::Bool
        | Kind::Enum(_) => WireType::Varint,
    }
}

fn int(value: &Value) -> Result<i64, String> {
    value
        .as_i64()
        .ok_or_else(|| format!("a signed integer expected, not {value}"))
}

fn uint(value: &Value) -> Result<u64, String> {
    value
        .as_u64()
        .ok_or_else(|| format!("an unsigned integer expected, not {value}"))
}

fn int32(value: &Value) -> Result<i32, String> {
    i32::try_from(int(value)?)
        .map_err(|_| format!("{value} is out of the range of a 32-bit integer"))
}

fn uint32(value: &Value) -> Result<u32, String> {
    u32::try_from(uint(value)?)
        .map_err(|_| format!("{value} is out of the range of a 32-bit unsigned integer"))
}

/// A number, or `null` for a NaN (serde_json writes a NaN as `null`).
fn float(value: &Value) -> Result<f64, String> {
    match value {
        Value::Null => Ok(f64::NAN),
        v => v
            .as_f64()
            .ok_or_else(|| format!("a number expected, not {v}")),
    }
}

/// One value of `kind` (no key).
fn encode_scalar(kind: &Kind, value: &Value, out: &mut Vec<u8>) -> Result<(), String> {
    match kind {
        Kind::Double => out.extend_from_slice(&float(value)?.to_le_bytes()),
        Kind::Float => out.extend_from_slice(&(float(value)? as f32).to_le_bytes()),
        // Negative int32 values are sign-extended to 64 bits on the wire.
        Kind::Int32 => encode_varint(i64::from(int32(value)?) as u64, out),
        Kind::Int64 => encode_varint(int(value)? as u64, out),
        Kind::Uint32 => encode_varint(u64::from(uint32(value)?), out),
        Kind::Uint64 => encode_varint(uint(value)?, out),
        Kind::Sint32 => {
            let v = int32(value)?;
            encode_varint(u64::from(((v << 1) ^ (v >> 31)) as u32), out);
        }
        Kind::Sint64 => {
            let v = int(value)?;
            encode_varint(((v << 1) ^ (v >> 63)) as u64, out);
        }
        Kind::Fixed32 => out.extend_from_slice(&uint32(value)?.to_le_bytes()),
        Kind::Sfixed32 => out.extend_from_slice(&int32(value)?.to_le_bytes()),
        Kind::Fixed64 => out.extend_from_slice(&uint(value)?.to_le_bytes()),
        Kind::Sfixed64 => out.extend_from_slice(&int(value)?.to_le_bytes()),
        Kind::Bool => {
            let b = value
                .as_bool()
                .ok_or_else(|| format!("a boolean expected, not {value}"))?;
            encode_varint(u64::from(b), out);
        }
        Kind::Enum(e) => {
            let number = match value {
                Value::String(name) => e
                    .get_value_by_name(name)
                    .ok_or_else(|| format!("no value `{name}` in {}", e.full_name()))?
                    .number(),
                v => int32(v)?,
            };
            encode_varint(i64::from(number) as u64, out);
        }
        Kind::String => {
            let s = value
                .as_str()
                .ok_or_else(|| format!("a string expected, not {value}"))?;
            encode_varint(s.len() as u64, out);
            out.extend_from_slice(s.as_bytes());
        }
        Kind::Bytes => return Err("bytes fields are not supported".into()),
        Kind::Message(m) => {
            let mut inner = Vec::new();
            encode_message(value, m, &mut inner)?;
            encode_varint(inner.len() as u64, out);
            out.extend_from_slice(&inner);
        }
    }
    Ok(())
}

fn message_value(m: &DynamicMessage) -> Result<Value, String> {
    let message = m.descriptor();
    let mut out = Map::new();
    for field in message.fields() {
        let v = field_value(&m.get_field(&field))
            .map_err(|why| format!("{}: {why}", field.full_name()))?;
        out.insert(json_key(&message, field.name()).to_owned(), v);
    }
    Ok(Value::Object(out))
}

fn field_value(v: &prost_reflect::Value) -> Result<Value, String> {
    use prost_reflect::Value as P;
    Ok(match v {
        P::Bool(b) => Value::Bool(*b),
        P::I32(n) | P::EnumNumber(n) => Value::from(*n),
        P::I64(n) => Value::from(*n),
        P::U32(n) => Value::from(*n),
        P::U64(n) => Value::from(*n),
        P::F32(x) => Value::from(f64::from(*x)),
        P::F64(x) => Value::from(*x),
        P::String(s) => Value::String(s.clone()),
        P::Message(m) => message_value(m)?,
        P::List(items) => Value::Array(items.iter().map(field_value).collect::<Result<_, _>>()?),
        P::Bytes(_) => return Err("bytes fields are not supported".into()),
        P::Map(_) => return Err("map fields are not supported".into()),
    })
}
