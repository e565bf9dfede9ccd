//! The MCAP side of the table: each topic's JSON Schema and its JSON message for a sample.
//!
//! A topic's message is one object: a scalar signal is a field, a per-corner signal an array
//! of four, and the per-joint signals an object per joint name. The schema lists exactly
//! those fields as `required` (and no others), with the unit in each `description`.

use std::collections::BTreeMap;

use serde::ser::{Serialize, SerializeMap, SerializeSeq, Serializer};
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

/// One value of `kind` as serde would write it, the same JSON as [`json_value`]'s (a
/// non-finite float is `null`, an integer is truncated to `i64`).
fn serialize_value<S: Serializer>(kind: Kind, v: f64, serializer: S) -> Result<S::Ok, S::Error> {
    match kind {
        Kind::Float => serializer.serialize_f64(v),
        Kind::Integer => serializer.serialize_i64(v as i64),
        Kind::Boolean => serializer.serialize_bool(v != 0.0),
    }
}

/// A field of a topic's message.
#[derive(Clone, Debug)]
enum Field {
    /// A scalar signal's value.
    Scalar(&'static Signal),
    /// A per-corner signal's four values.
    Corners(&'static Signal),
    /// Joint `index`'s object: its per-joint signals, in key order.
    Joint(usize, Vec<(&'static str, &'static Signal)>),
}

/// A topic's message laid out once for a model's joint names: its fields in key order, the
/// order in which serde_json writes an object (its maps are sorted by key), so that
/// [`Layout::of`] serializes, tick after tick and without a `Value` tree, the bytes
/// [`message`]'s `Value` writes.
#[derive(Clone, Debug)]
pub struct Layout {
    fields: Vec<(String, Field)>,
}

impl Layout {
    /// The layout of `topic`'s message for a model with `joint_names` (in chain order).
    pub fn new(topic: &str, joint_names: &[String]) -> Result<Self, SignalError> {
        let signals = signals_of(topic)?;
        // A map keyed as the message's object is: a later key replaces an earlier one
        // exactly as in the object, and the iteration is in the object's order.
        let mut fields = BTreeMap::new();
        let mut per_joint = BTreeMap::new();
        for s in signals {
            match s.multiplicity {
                Multiplicity::Scalar => {
                    fields.insert(s.field.to_owned(), Field::Scalar(s));
                }
                Multiplicity::PerCorner => {
                    fields.insert(s.field.to_owned(), Field::Corners(s));
                }
                Multiplicity::PerJoint => {
                    per_joint.insert(s.field, s);
                }
            }
        }
        if !per_joint.is_empty() {
            let of_joint: Vec<_> = per_joint.into_iter().collect();
            for (j, name) in joint_names.iter().enumerate() {
                fields.insert(name.clone(), Field::Joint(j, of_joint.clone()));
            }
        }
        Ok(Self {
            fields: fields.into_iter().collect(),
        })
    }

    /// The message of `sample`, to serialize (e.g. `serde_json::to_writer`).
    pub fn of<'a>(&'a self, sample: &'a Sample) -> Message<'a> {
        Message {
            layout: self,
            sample,
        }
    }

    /// The message of `sample` as a JSON value.
    pub fn value(&self, sample: &Sample) -> Value {
        let field = |f: &Field| match *f {
            Field::Scalar(s) => json_value(s.kind, (s.read)(sample, 0)),
            Field::Corners(s) => (0..CORNERS)
                .map(|k| json_value(s.kind, (s.read)(sample, k)))
                .collect(),
            Field::Joint(j, ref signals) => Value::Object(
                signals
                    .iter()
                    .map(|&(key, s)| (key.to_owned(), json_value(s.kind, (s.read)(sample, j))))
                    .collect(),
            ),
        };
        Value::Object(
            self.fields
                .iter()
                .map(|(key, f)| (key.clone(), field(f)))
                .collect(),
        )
    }
}

/// A sample's message on one topic ([`Layout::of`]).
#[derive(Clone, Copy, Debug)]
pub struct Message<'a> {
    layout: &'a Layout,
    sample: &'a Sample,
}

/// The values of one signal, serialized as a JSON array (`Corners`) or one joint's object.
struct Values<'a> {
    field: &'a Field,
    sample: &'a Sample,
}

/// One value of a signal.
struct One(Kind, f64);

impl Serialize for One {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serialize_value(self.0, self.1, serializer)
    }
}

impl Serialize for Values<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let sample = self.sample;
        match *self.field {
            Field::Scalar(s) => serialize_value(s.kind, (s.read)(sample, 0), serializer),
            Field::Corners(s) => {
                let mut seq = serializer.serialize_seq(Some(CORNERS))?;
                for k in 0..CORNERS {
                    seq.serialize_element(&One(s.kind, (s.read)(sample, k)))?;
                }
                seq.end()
            }
            Field::Joint(j, ref signals) => {
                let mut map = serializer.serialize_map(Some(signals.len()))?;
                for &(key, s) in signals {
                    map.serialize_entry(key, &One(s.kind, (s.read)(sample, j)))?;
                }
                map.end()
            }
        }
    }
}

impl Serialize for Message<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let fields = &self.layout.fields;
        let mut map = serializer.serialize_map(Some(fields.len()))?;
        for (key, field) in fields {
            let values = Values {
                field,
                sample: self.sample,
            };
            map.serialize_entry(key, &values)?;
        }
        map.end()
    }
}

/// `topic`'s JSON message for `sample` (a model with `joint_names`), matching [`schema`]. A
/// log writes it through a [`Layout`], made once.
pub fn message(topic: &str, joint_names: &[String], sample: &Sample) -> Result<Value, SignalError> {
    Ok(Layout::new(topic, joint_names)?.value(sample))
}
