//! The MCAP side of the table: each topic's JSON Schema and its JSON message for a sample.
//!
//! A topic's message is one object: a scalar signal is a field, a per-corner signal an array
//! of four, and the per-joint signals an object per joint name. The schema lists exactly
//! those fields as `required` (and no others), with the unit in each `description`.

use serde_json::{Map, Value, json};

use super::{CORNERS, Kind, Multiplicity, Signal, SignalError, signals_of, topic_name};
use crate::sample::Sample;

fn value_schema(s: &Signal, what: &str) -> Value {
    json!({
        "type": s.kind.json_type(),
        "description": format!("{}{what} ({})", s.description, s.unit),
    })
}

fn object_schema(
    title: Option<&str>,
    description: Option<String>,
    props: Map<String, Value>,
) -> Value {
    let required: Vec<Value> = props.keys().map(|k| Value::from(k.as_str())).collect();
    let mut schema = Map::new();
    if let Some(title) = title {
        schema.insert("title".into(), title.into());
    }
    schema.insert("type".into(), "object".into());
    if let Some(description) = description {
        schema.insert("description".into(), description.into());
    }
    schema.insert("properties".into(), Value::Object(props));
    schema.insert("required".into(), Value::Array(required));
    schema.insert("additionalProperties".into(), false.into());
    Value::Object(schema)
}

/// The JSON Schema of `topic`'s message for a model with `joint_names`: an object with
/// every field `required`, the unit in each `description`, `"integer"`/`"boolean"` types for
/// those kinds, an array of four per corner signal and a nested object per joint.
pub fn schema(topic: &str, joint_names: &[String]) -> Result<Value, SignalError> {
    let signals = signals_of(topic)?;
    let mut props = Map::new();
    let mut per_joint: Vec<&Signal> = Vec::new();
    for s in signals {
        match s.multiplicity {
            Multiplicity::Scalar => {
                props.insert(s.field.into(), value_schema(s, ""));
            }
            Multiplicity::PerCorner => {
                props.insert(
                    s.field.into(),
                    json!({
                        "type": "array",
                        "items": {"type": s.kind.json_type()},
                        "minItems": CORNERS,
                        "maxItems": CORNERS,
                        "description": format!("{}, per corner in the model's order ({})", s.description, s.unit),
                    }),
                );
            }
            Multiplicity::PerJoint => per_joint.push(s),
        }
    }
    for name in joint_names {
        let fields: Map<String, Value> = per_joint
            .iter()
            .map(|s| (s.field.to_string(), value_schema(s, "")))
            .collect();
        if !fields.is_empty() {
            props.insert(
                name.clone(),
                object_schema(None, Some(format!("joint `{name}`")), fields),
            );
        }
    }
    Ok(object_schema(Some(topic_name(topic)), None, props))
}

fn json_value(kind: Kind, v: f64) -> Value {
    match kind {
        Kind::Float => Value::from(v),
        Kind::Integer => Value::from(v as i64),
        Kind::Boolean => Value::from(v != 0.0),
    }
}

/// `topic`'s JSON message for `sample` (a model with `joint_names`), matching [`schema`].
pub fn message(topic: &str, joint_names: &[String], sample: &Sample) -> Result<Value, SignalError> {
    let signals = signals_of(topic)?;
    let mut out = Map::new();
    let mut per_joint: Vec<&Signal> = Vec::new();
    for s in signals {
        match s.multiplicity {
            Multiplicity::Scalar => {
                out.insert(s.field.into(), json_value(s.kind, (s.read)(sample, 0)));
            }
            Multiplicity::PerCorner => {
                let values: Vec<Value> = (0..CORNERS)
                    .map(|k| json_value(s.kind, (s.read)(sample, k)))
                    .collect();
                out.insert(s.field.into(), Value::Array(values));
            }
            Multiplicity::PerJoint => per_joint.push(s),
        }
    }
    for (j, name) in joint_names.iter().enumerate() {
        let fields: Map<String, Value> = per_joint
            .iter()
            .map(|s| (s.field.to_string(), json_value(s.kind, (s.read)(sample, j))))
            .collect();
        if !fields.is_empty() {
            out.insert(name.clone(), Value::Object(fields));
        }
    }
    Ok(Value::Object(out))
}
