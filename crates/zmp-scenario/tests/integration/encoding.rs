//! The log's two encodings (issue 13, the compact encoding): a run written in JSON and in
//! protobuf reads back to the same messages on every channel (compared as serde_json's text,
//! which writes every number in its shortest round-trip form, so equal text is equal bits)
//! and to the same series; the protobuf log carries protobuf schemas and says its encoding
//! in its metadata; a bad encoding name is an error naming the key; a value the descriptor
//! cannot hold is an error naming the field.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::json;
use zmp_scenario::log::decode::Decoder;
use zmp_scenario::log::{Encoding, Series, encoding, proto};
use zmp_scenario::{Error, Flow, Options, Tick, load, parse, run};

/// Messages by topic: `(log time ns, the value as serde_json's text)`.
type Messages = BTreeMap<String, Vec<(u64, String)>>;

/// Built-in `name` shortened to `duration` s, logged in `encoding` under `dir`.
fn logged(dir: &Path, name: &str, duration: f64, encoding: Encoding) -> PathBuf {
    let mut loaded = load(name).unwrap();
    loaded.scenario.sim.duration = duration;
    let path = dir.join(format!("{name}-{encoding}.mcap"));
    let options = Options {
        mcap: Some(&path),
        encoding: Some(encoding),
        ..Options::default()
    };
    run(&loaded, &options, &mut |_: &Tick<'_>| Flow::Continue).unwrap();
    path
}

/// Every message of the log, decoded by zmp's reader; checks that every channel and schema
/// is in `encoding`.
fn messages(path: &Path, encoding: Encoding) -> Messages {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("indexed");
    let mut out = Messages::new();
    for channel in summary.channels.values() {
        let schema = channel.schema.as_ref().expect("a schema");
        assert_eq!(
            schema.encoding,
            encoding.schema_encoding(),
            "{}",
            channel.topic
        );
        assert_eq!(
            channel.message_encoding,
            encoding.name(),
            "{}",
            channel.topic
        );
        out.insert(channel.topic.clone(), Vec::new());
    }
    let mut decoder = Decoder::default();
    zmp_scenario::log::read::scan(path, |record| {
        decoder.record(record).unwrap();
        if let mcap::records::Record::Message { header, data } = record {
            let (topic, value) = decoder.message(header.channel_id, data).expect("a channel");
            let value = value.unwrap_or_else(|e| panic!("{topic}: {e}"));
            out.get_mut(topic)
                .unwrap()
                .push((header.log_time, value.to_string()));
        }
        Ok(())
    })
    .unwrap();
    out
}

#[test]
fn both_encodings_read_back_to_the_same_messages_and_series() {
    let dir = tempfile::tempdir().unwrap();
    // `taps` to 1.1 s: tap A starts and ends (events, tap arrows in the scene).
    let json_log = logged(dir.path(), "taps", 1.1, Encoding::Json);
    let proto_log = logged(dir.path(), "taps", 1.1, Encoding::Protobuf);
    let (a, b) = (
        messages(&json_log, Encoding::Json),
        messages(&proto_log, Encoding::Protobuf),
    );
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the same channels"
    );
    for (topic, json_messages) in &a {
        let proto_messages = &b[topic];
        assert!(!json_messages.is_empty(), "{topic} has messages");
        assert_eq!(json_messages.len(), proto_messages.len(), "{topic}");
        for (i, (m, n)) in json_messages.iter().zip(proto_messages).enumerate() {
            assert_eq!(m, n, "{topic}, message {i}");
        }
    }
    // The protobuf log is the smaller.
    let size = |p: &Path| std::fs::metadata(p).unwrap().len();
    assert!(size(&proto_log) < size(&json_log));

    let (sa, sb) = (
        Series::read(&json_log).unwrap(),
        Series::read(&proto_log).unwrap(),
    );
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert!(!sa.time.is_empty());
    assert_eq!(bits(&sa.time), bits(&sb.time));
    assert_eq!(
        sa.columns.keys().collect::<Vec<_>>(),
        sb.columns.keys().collect::<Vec<_>>()
    );
    for (path, values) in &sa.columns {
        assert_eq!(bits(values), bits(&sb.columns[path]), "{path}");
    }
    assert_eq!(sa.events, sb.events);
    assert!(!sa.events.is_empty());
    assert_eq!(sa.joint_names, sb.joint_names);
    assert_eq!(sa.scenario_text, sb.scenario_text);
    assert_eq!(sa.metadata[encoding::METADATA_KEY], "json");
    assert_eq!(sb.metadata[encoding::METADATA_KEY], "protobuf");
    let without = |m: &BTreeMap<String, String>| {
        let mut m = m.clone();
        m.remove(encoding::METADATA_KEY);
        m
    };
    assert_eq!(without(&sa.metadata), without(&sb.metadata));
}

const SCENARIO: &str = r#"[scenario]
name = "t"

[sim]
model = "builtin:leg"
duration = 0.02

[output]
encoding = "protobuf"
"#;

#[test]
fn the_scenario_chooses_the_encoding_and_the_options_replace_it() {
    let loaded = parse(SCENARIO, "t.toml", None).unwrap();
    assert_eq!(loaded.scenario.output.encoding, Encoding::Protobuf);
    let dir = tempfile::tempdir().unwrap();
    for (over, want) in [
        (None, "protobuf"),
        (Some(Encoding::Json), "json"),
        (Some(Encoding::Protobuf), "protobuf"),
    ] {
        let path = dir.path().join("t.mcap");
        let options = Options {
            mcap: Some(&path),
            encoding: over,
            ..Options::default()
        };
        run(&loaded, &options, &mut |_: &Tick<'_>| Flow::Continue).unwrap();
        let series = Series::read(&path).unwrap();
        assert_eq!(series.metadata[encoding::METADATA_KEY], want, "{over:?}");
        assert_eq!(series.time.len(), 20);
    }
    // Absent: JSON.
    let plain = SCENARIO.replace("[output]\nencoding = \"protobuf\"\n", "");
    let loaded = parse(&plain, "t.toml", None).unwrap();
    assert_eq!(loaded.scenario.output.encoding, Encoding::Json);
}

#[test]
fn an_unknown_encoding_is_an_error_naming_its_line_and_key() {
    let text = SCENARIO.replace("\"protobuf\"", "\"yaml\"");
    let e = parse(&text, "t.toml", None).unwrap_err();
    let Error::Config { at: Some(at), .. } = &e else {
        panic!("not a located config error: {e}");
    };
    assert_eq!(at.line, 9, "{e}");
    assert_eq!(at.key.as_deref(), Some("output.encoding"), "{e}");
    let text = e.to_string();
    assert!(text.contains("yaml") && text.contains("protobuf"), "{text}");
    // An unknown key of `[output]` too.
    let e = parse(
        &SCENARIO.replace("encoding =", "encodign ="),
        "t.toml",
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("output.encodign"), "{e}");
    // The name as the command line and Python give it.
    assert_eq!("protobuf".parse::<Encoding>(), Ok(Encoding::Protobuf));
    let e = "proto".parse::<Encoding>().unwrap_err();
    assert!(
        e.contains("`proto`") && e.contains("`json`, `protobuf`"),
        "{e}"
    );
}

#[test]
fn a_value_the_descriptor_cannot_hold_is_an_error_naming_the_field() {
    let schema = json!({
        "title": "t", "type": "object",
        "properties": {
            "x": {"type": "number"},
            "n": {"type": "integer"},
            "flag": {"type": "boolean"},
            "k": {"type": "array", "items": {"type": "number"}},
            "knee": {"type": "object", "properties": {"angle": {"type": "number"}}},
        },
    });
    let m = proto::from_json_schema("zmp.T", &schema).unwrap();
    let good = json!({"x": -0.0, "n": -3, "flag": true, "k": [1.5, -0.0, 0.0, 1e300],
                      "knee": {"angle": 0.25}});
    let bytes = proto::encode(&good, &m).unwrap();
    // Every field back, the -0.0s too.
    assert_eq!(
        proto::decode(&bytes, &m).unwrap().to_string(),
        good.to_string()
    );
    for (bad, field) in [
        (json!({"x": "1"}), "zmp.T.x"),
        (json!({"n": 1.5}), "zmp.T.n"),
        (json!({"flag": 1}), "zmp.T.flag"),
        (json!({"k": 1.0}), "zmp.T.k"),
        (json!({"knee": {"angle": true}}), "zmp.T.Knee.angle"),
        (json!({"y": 1.0}), "no field `y`"),
    ] {
        let e = proto::encode(&bad, &m).unwrap_err();
        assert!(e.contains(field), "{bad}: {e}");
    }
    // A field name protobuf cannot have (a joint named `hip-1`).
    let schema = json!({"type": "object", "properties": {"hip-1": {"type": "number"}}});
    let e = proto::from_json_schema("zmp.J", &schema).unwrap_err();
    assert!(e.contains("hip-1"), "{e}");
}
