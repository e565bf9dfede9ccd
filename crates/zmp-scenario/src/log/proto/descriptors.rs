//! The messages' descriptors: the official Foxglove ones, compiled at build time from the
//! vendored `.proto` files (`schemas/proto`, see `build.rs`), and those derived at run time
//! from a channel's JSON Schema (the signal table's channels, `/controller_status`, `/sole`,
//! `/robot_description`), for which Foxglove publishes no `.proto`.

use std::sync::OnceLock;

use prost::Message as _;
use prost_reflect::{DescriptorPool, FileDescriptor, MessageDescriptor};
use prost_types::field_descriptor_proto::{Label, Type};
use prost_types::{DescriptorProto, FieldDescriptorProto, FileDescriptorProto, FileDescriptorSet};
use serde_json::Value;

/// The vendored official Foxglove `.proto` files with their imports, as one
/// `FileDescriptorSet` (written by `build.rs`).
const FOXGLOVE_SET: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/foxglove.fds"));

/// The pool of [`FOXGLOVE_SET`], decoded once.
fn foxglove_pool() -> Result<&'static DescriptorPool, String> {
    static POOL: OnceLock<Result<DescriptorPool, String>> = OnceLock::new();
    POOL.get_or_init(|| DescriptorPool::decode(FOXGLOVE_SET).map_err(|e| e.to_string()))
        .as_ref()
        .map_err(|e| format!("the built-in Foxglove descriptors do not load: {e}"))
}

/// The official Foxglove message `name` (`foxglove.SceneUpdate`).
pub fn foxglove(name: &str) -> Result<MessageDescriptor, String> {
    foxglove_pool()?
        .get_message_by_name(name)
        .ok_or_else(|| format!("no message `{name}` in the vendored Foxglove .proto files"))
}

/// The schema data of `message` for MCAP and Foxglove: a binary `FileDescriptorSet` holding
/// its file and every file that imports, directly or not, each once, imports first.
pub fn file_descriptor_set(message: &MessageDescriptor) -> Vec<u8> {
    fn add(file: &FileDescriptor, set: &mut Vec<FileDescriptorProto>) {
        if set.iter().any(|f| f.name() == file.name()) {
            return;
        }
        for dependency in file.dependencies() {
            add(&dependency, set);
        }
        set.push(file.file_descriptor_proto().clone());
    }
    let mut file = Vec::new();
    add(&message.parent_file(), &mut file);
    FileDescriptorSet { file }.encode_to_vec()
}

/// Whether `name` is a protobuf identifier (`[A-Za-z_][A-Za-z0-9_]*`).
fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// `hip_pitch` → `HipPitch`: a message's name from a topic's or a field's.
pub fn type_name(name: &str) -> String {
    name.split('_')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let mut c = p.chars();
            c.next()
                .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
                .unwrap_or_default()
        })
        .collect()
}

/// The message for the JSON Schema object `schema`, by the mapping [`from_json_schema`]
/// describes. `full` is the message's full name (`zmp.Joints`, its last part its name);
/// `path` names the place in errors.
fn message(full: &str, schema: &Value, path: &str) -> Result<DescriptorProto, String> {
    let name = full.rsplit('.').next().unwrap_or(full);
    let props = schema
        .get("properties")
        .and_then(Value::as_object)
        .ok_or_else(|| format!("`{path}`: an object schema with no `properties`"))?;
    let mut out = DescriptorProto {
        name: Some(name.to_owned()),
        ..DescriptorProto::default()
    };
    for (number, (prop, sub)) in (1..).zip(props) {
        let at = format!("{path}.{prop}");
        if !is_identifier(prop) {
            return Err(format!(
                "`{at}`: `{prop}` is not a protobuf field name ([A-Za-z_][A-Za-z0-9_]*)"
            ));
        }
        let (item, label) = match sub.get("type").and_then(Value::as_str) {
            Some("array") => (
                sub.get("items")
                    .ok_or_else(|| format!("`{at}`: an array with no `items`"))?,
                Label::Repeated,
            ),
            _ => (sub, Label::Optional),
        };
        let mut field = FieldDescriptorProto {
            name: Some(prop.clone()),
            number: Some(number),
            label: Some(label as i32),
            json_name: Some(prop.clone()),
            ..FieldDescriptorProto::default()
        };
        let kind = match item.get("type").and_then(Value::as_str) {
            Some("number") => Type::Double,
            Some("integer") => Type::Int64,
            Some("boolean") => Type::Bool,
            Some("string") => Type::String,
            Some("object") => {
                let mut nested = type_name(prop);
                while props.contains_key(&nested) || nested.is_empty() {
                    nested.push('_');
                }
                let nested = format!("{full}.{nested}");
                out.nested_type.push(message(&nested, item, &at)?);
                field.type_name = Some(format!(".{nested}"));
                Type::Message
            }
            other => {
                return Err(format!(
                    "`{at}`: JSON Schema type {other:?} has no protobuf form here"
                ));
            }
        };
        field.r#type = Some(kind as i32);
        out.field.push(field);
    }
    Ok(out)
}

/// The descriptor of the message `full_name` (`zmp.Joints`, `std_msgs.msg.String`: the part
/// before the last dot is the package) for the JSON Schema `schema`, in its own proto3 file
/// `<package as a path>/<name>.proto`: the protobuf form of a channel whose JSON form that
/// schema describes: one field per property, numbered from 1 in the schema's order
/// (`number` → `double`, `integer` → `int64`, `boolean` → `bool`, `string` → `string`, an
/// `array` → a repeated field of its `items`, an `object` → a nested message named after the
/// property, `knee` → `Knee`). An error names the property no
/// descriptor can be made for.
pub fn from_json_schema(full_name: &str, schema: &Value) -> Result<MessageDescriptor, String> {
    let (package, name) = full_name
        .rsplit_once('.')
        .ok_or_else(|| format!("`{full_name}`: a message name needs a package"))?;
    let file = FileDescriptorProto {
        name: Some(format!("{}/{name}.proto", package.replace('.', "/"))),
        package: Some(package.to_owned()),
        message_type: vec![message(full_name, schema, name)?],
        syntax: Some("proto3".into()),
        ..FileDescriptorProto::default()
    };
    let mut pool = DescriptorPool::new();
    pool.add_file_descriptor_proto(file)
        .map_err(|e| format!("`{full_name}`: {e}"))?;
    pool.get_message_by_name(full_name)
        .ok_or_else(|| format!("`{full_name}`: not in its own descriptor"))
}
