//! The signal table: unique columns with units and descriptions, schemas that match the
//! messages, and columns that read the sample field they name.

use crate::common;

use std::collections::BTreeSet;

use serde_json::Value;
use zmp_sim::signals::{self, Kind, Multiplicity, SIGNALS, SignalError, SignalId};
use zmp_sim::{Sample, Simulation, Waveform};

fn names(n: &[&str]) -> Vec<String> {
    n.iter().map(std::string::ToString::to_string).collect()
}

fn leg() -> Vec<String> {
    names(&["ankle", "knee"])
}

fn leg3() -> Vec<String> {
    names(&["ankle", "knee", "hip"])
}

/// A sample of the leg with the knee swinging (every field away from its default).
fn leg_sample() -> Sample {
    let mut config = common::leg();
    config.duration = 0.3;
    config.joint_mut("knee").servo.reference = Some(Waveform::Sine {
        offset: 0.0,
        amplitude: 0.3,
        frequency: 1.0,
        phase: 0.0,
    });
    Simulation::new(config)
        .unwrap()
        .run()
        .samples
        .pop()
        .unwrap()
}

#[test]
fn the_table_is_indexed_by_its_ids() {
    for (i, s) in SIGNALS.iter().enumerate() {
        assert_eq!(s.id as usize, i, "{:?}", s.id);
        assert!(std::ptr::eq(s.id.signal(), s));
        assert!(s.topic.starts_with('/'), "{}", s.topic);
    }
}

#[test]
fn every_column_has_a_unique_path_a_unit_and_a_description() {
    for joints in [leg(), leg3(), names(&["ankle"])] {
        let columns = signals::columns(&joints);
        let mut paths = BTreeSet::new();
        for c in &columns {
            assert!(paths.insert(c.path.clone()), "duplicate column {}", c.path);
            assert!(!c.unit.is_empty(), "{} has no unit", c.path);
            assert!(!c.description.is_empty(), "{} has no description", c.path);
            // The naming rule: `<topic without slash>.<field path>`.
            assert_eq!(c.path, format!("{}.{}", &c.topic[1..], c.field));
            assert_eq!(
                Some(c.path.clone()),
                c.id.path(&joints, c.index),
                "typed path"
            );
        }
        let per_joint = SIGNALS
            .iter()
            .filter(|s| s.multiplicity == Multiplicity::PerJoint)
            .count();
        let per_corner = SIGNALS
            .iter()
            .filter(|s| s.multiplicity == Multiplicity::PerCorner)
            .count();
        let scalar = SIGNALS.len() - per_joint - per_corner;
        assert_eq!(
            columns.len(),
            scalar + 4 * per_corner + joints.len() * per_joint
        );
    }
    let columns = signals::columns(&leg3());
    for path in [
        "momentum.true",
        "joints.knee.angle",
        "joints.hip.reference",
        "torques.ankle.command",
        "corner_forces.raw[0]",
        "corner_forces.true[3]",
        "sim.time",
    ] {
        assert!(signals::find(&columns, path).is_ok(), "{path}");
    }
}

#[test]
fn a_misspelt_name_is_an_error_naming_the_signals() {
    let columns = signals::columns(&leg());
    let err = signals::find(&columns, "momentum.tru").unwrap_err();
    assert!(matches!(&err, SignalError::UnknownColumn { name, .. } if name == "momentum.tru"));
    let text = err.to_string();
    assert!(
        text.contains("momentum.true") && text.contains("joints.knee.angle"),
        "{text}"
    );
    assert!(
        signals::find(&columns, "joints.hip.angle").is_err(),
        "no hip on the leg"
    );
    assert!(matches!(
        signals::schema("/nope", &leg()),
        Err(SignalError::UnknownTopic { .. })
    ));
    assert_eq!(
        SignalId::MomentumTrue.path(&leg(), 0).unwrap(),
        "momentum.true"
    );
    assert_eq!(SignalId::JointAngle.path(&leg(), 2), None);
    assert_eq!(SignalId::CornerRaw.path(&leg(), 4), None);
}

/// The `(field path, JSON type)` pairs of a schema's leaves, checking `required` on the way.
fn schema_leaves(schema: &Value, prefix: &str, out: &mut Vec<(String, String)>) {
    let props = schema["properties"].as_object().expect("properties");
    let required: BTreeSet<&str> = schema["required"]
        .as_array()
        .expect("required")
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(
        required,
        props.keys().map(String::as_str).collect(),
        "required lists every field of {prefix}"
    );
    for (key, p) in props {
        let path = format!("{prefix}{key}");
        match p["type"].as_str().unwrap() {
            "object" => schema_leaves(p, &format!("{path}."), out),
            "array" => {
                let t = p["items"]["type"].as_str().unwrap().to_string();
                for k in 0..p["maxItems"].as_u64().unwrap() {
                    out.push((format!("{path}[{k}]"), t.clone()));
                }
            }
            t => {
                let d = p["description"].as_str().unwrap();
                assert!(
                    d.ends_with(')'),
                    "{path}: the unit closes the description: {d}"
                );
                out.push((path, t.to_string()));
            }
        }
    }
}

/// The `(field path, JSON type)` pairs of a message's leaves.
fn message_leaves(message: &Value, prefix: &str, out: &mut Vec<(String, String)>) {
    for (key, v) in message.as_object().expect("an object") {
        let path = format!("{prefix}{key}");
        let kind = |v: &Value| match v {
            Value::Bool(_) => "boolean",
            Value::Number(n) if n.is_i64() || n.is_u64() => "integer",
            Value::Number(_) => "number",
            other => panic!("{prefix}{key}: unexpected {other}"),
        };
        match v {
            Value::Object(_) => message_leaves(v, &format!("{path}."), out),
            Value::Array(items) => {
                for (k, item) in items.iter().enumerate() {
                    out.push((format!("{path}[{k}]"), kind(item).to_string()));
                }
            }
            v => out.push((path, kind(v).to_string())),
        }
    }
}

#[test]
fn each_topic_schema_lists_exactly_the_fields_of_its_message() {
    let sample = leg_sample();
    for joints in [leg(), leg3()] {
        let columns = signals::columns(&joints);
        for topic in signals::topics() {
            let schema = signals::schema(topic, &joints).unwrap();
            assert_eq!(schema["type"], "object");
            assert_eq!(schema["title"], &topic[1..]);
            let mut declared = Vec::new();
            schema_leaves(&schema, "", &mut declared);
            let message = signals::message(topic, &joints, &sample).unwrap();
            let mut sent = Vec::new();
            message_leaves(&message, "", &mut sent);
            declared.sort();
            sent.sort();
            let names = |v: &[(String, String)]| v.iter().map(|p| p.0.clone()).collect::<Vec<_>>();
            assert_eq!(names(&declared), names(&sent), "{topic}");
            for ((path, declared), (_, sent)) in declared.iter().zip(&sent) {
                // A float that happens to be whole still is a number to a JSON validator.
                let ok = declared == sent || (declared == "number" && sent == "integer");
                assert!(ok, "{topic} {path}: schema {declared}, message {sent}");
            }
            // The columns of the topic are the schema's leaves, with the declared kinds.
            let mut of_topic: Vec<(String, String)> = columns
                .iter()
                .filter(|c| c.topic == topic)
                .map(|c| (c.field.clone(), c.kind.json_type().to_string()))
                .collect();
            of_topic.sort();
            assert_eq!(of_topic, declared, "{topic}");
        }
    }
}

#[test]
fn a_column_reads_the_sample_field_it_names() {
    let s = leg_sample();
    let columns = signals::columns(&leg());
    let read = |path: &str| signals::find(&columns, path).unwrap().read(&s);
    assert_eq!(read("sim.time"), s.time);
    assert_eq!(read("momentum.true"), s.momentum_true);
    assert_eq!(read("momentum.estimate"), s.momentum);
    assert_eq!(read("momentum.reference"), s.momentum_reference);
    assert_eq!(read("joints.knee.angle"), s.joints[1].angle);
    assert_eq!(read("joints.knee.reference"), s.joints[1].reference);
    assert_eq!(read("joints.ankle.rate_true"), s.joints[0].rate_true);
    assert_eq!(read("torques.knee.applied"), s.joints[1].torque_applied);
    assert_eq!(read("torques.ankle.command"), s.joints[0].torque_command);
    assert_eq!(read("corner_forces.raw[2]"), s.corner_raw[2]);
    assert_eq!(read("corner_forces.calibrated[1]"), s.corner_force[1]);
    assert_eq!(read("corner_forces.true[3]"), s.corner_force_true[3]);
    assert_eq!(read("cop.x_true"), s.cop_x_true);
    assert_eq!(read("zmp.motion_true"), s.zmp_motion_true);
    assert_eq!(read("reaction.normal"), s.normal_force);
    assert_eq!(read("com.z"), s.com_z_true);
    assert_eq!(read("foot.pitch"), s.foot_pitch);
    assert_eq!(read("sim.status"), f64::from(s.status));
    assert_eq!(read("sim.fallen"), 0.0);
    assert!(s.joints[1].angle != 0.0 && s.corner_raw[2] != 0.0);
    // The message carries the same values.
    let m = signals::message("/joints", &leg(), &s).unwrap();
    assert_eq!(m["knee"]["angle"].as_f64(), Some(s.joints[1].angle));
    let m = signals::message("/corner_forces", &leg(), &s).unwrap();
    assert_eq!(m["raw"][2].as_f64(), Some(s.corner_raw[2]));
    let m = signals::message("/sim", &leg(), &s).unwrap();
    assert_eq!(m["fallen"], Value::Bool(false));
    assert_eq!(m["status"].as_u64(), Some(u64::from(s.status)));
    let kinds: BTreeSet<&str> = columns.iter().map(|c| c.kind.json_type()).collect();
    assert_eq!(kinds.len(), 3, "float, integer and boolean columns");
    assert_eq!(Kind::Integer.json_type(), "integer");
}

/// A sample whose values exercise the JSON writer: NaN and infinities (`null`), -0, huge
/// and tiny floats, status bits beyond `i32`, a fallen flag.
fn odd_sample() -> Sample {
    let mut s = leg_sample();
    s.momentum = f64::NAN;
    s.momentum_true = f64::INFINITY;
    s.cop_x_true = -0.0;
    s.corner_raw = [f64::NEG_INFINITY, 1e300, -1e-300, 5e-324];
    s.joints[1].angle = f64::NAN;
    s.joints[0].rate = 0.1 + 0.2;
    s.status = u32::MAX;
    s.fallen = true;
    s
}

#[test]
fn a_layout_serializes_the_bytes_of_the_messages_value() {
    // The log writes each message through its topic's layout, without the `Value`: the
    // bytes must be those of the `Value` (whose object keys serde_json sorts), so the field
    // order of the layout is the sorted one.
    for joints in [
        leg(),
        leg3(),
        names(&["ankle"]),
        names(&["z", "a\"b", "ankle"]),
    ] {
        for sample in [leg_sample(), odd_sample(), Sample::default()] {
            for topic in signals::topics() {
                let layout = signals::Layout::new(topic, &joints).unwrap();
                let direct = serde_json::to_string(&layout.of(&sample)).unwrap();
                let value = signals::message(topic, &joints, &sample).unwrap();
                assert_eq!(direct, value.to_string(), "{topic} {joints:?}");
                // ...and the same object as the `Value` built another way, by serde_json.
                let through = serde_json::to_value(layout.of(&sample)).unwrap();
                assert_eq!(through, value, "{topic} {joints:?}");
            }
        }
    }
    let odd = odd_sample();
    let m = signals::message("/momentum", &leg(), &odd).unwrap();
    assert_eq!(m["estimate"], Value::Null, "a NaN is null");
    assert_eq!(m["true"], Value::Null, "an infinity is null");
    let m = signals::message("/sim", &leg(), &odd).unwrap();
    assert_eq!(m["status"].as_u64(), Some(u64::from(u32::MAX)));
    assert_eq!(m["fallen"], Value::Bool(true));
    assert!(matches!(
        signals::Layout::new("/nope", &leg()),
        Err(SignalError::UnknownTopic { .. })
    ));
}
