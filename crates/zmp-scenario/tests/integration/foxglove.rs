//! The log's Foxglove channels (issue 13, item 1), on shortened `taps` and `zmp-sawtooth`
//! runs: every message of every channel with a `foxglove.*` schema (and `/robot_description`)
//! validates against the schema its channel carries, which is the official schema vendored
//! unchanged; broken messages fail (the validator is live); the scene on `/markers` agrees
//! with the logged signals, recomputed here; the events read back with every field; and the
//! shipped layout `foxglove/zmp-layout.json` names only topics and fields the log has. In the
//! protobuf encoding, the well-known channels carry the official descriptors (compiled here
//! again from the vendored `.proto` files), and every message decoded with them validates
//! against the official JSON schema and equals the JSON log's.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use prost::Message as _;
use prost_reflect::DescriptorPool;
use prost_types::FileDescriptorSet;
use serde_json::{Value, json};
use zmp_scenario::log::{Encoding, REACTION_SCALE, Series, TAP_SCALE, foxglove, proto};
use zmp_scenario::{Flow, Options, Tick, load, run};

/// One message: log time (ns) and the JSON.
type Messages = BTreeMap<String, Vec<(u64, Value)>>;

/// A run of built-in `name` shortened to `duration` s, logged in `dir`: the log's path, its
/// messages by topic and its schemas by topic (name, text).
fn logged(
    dir: &Path,
    name: &str,
    duration: f64,
) -> (PathBuf, Messages, BTreeMap<String, (String, String)>) {
    let mut loaded = load(name).unwrap();
    loaded.scenario.sim.duration = duration;
    let path = dir.join(format!("{name}.mcap"));
    let options = Options {
        mcap: Some(&path),
        ..Options::default()
    };
    run(&loaded, &options, &mut |_: &Tick<'_>| Flow::Continue).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("an indexed log");
    let mut schemas = BTreeMap::new();
    let mut messages = Messages::new();
    for channel in summary.channels.values() {
        let schema = channel.schema.as_ref().expect("every channel has a schema");
        assert_eq!(schema.encoding, "jsonschema");
        assert_eq!(channel.message_encoding, "json");
        schemas.insert(
            channel.topic.clone(),
            (
                schema.name.clone(),
                String::from_utf8(schema.data.to_vec()).unwrap(),
            ),
        );
        messages.insert(channel.topic.clone(), Vec::new());
    }
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let v: Value = serde_json::from_slice(&m.data).unwrap();
        messages
            .get_mut(&m.channel.topic)
            .expect("a channel of the summary")
            .push((m.log_time, v));
    }
    (path, messages, schemas)
}

fn vendored(name: &str) -> String {
    let file = name.trim_start_matches("foxglove.");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("schemas/foxglove/{file}.json"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn validator(text: &str) -> jsonschema::Validator {
    let schema: Value = serde_json::from_str(text).unwrap();
    jsonschema::validator_for(&schema).unwrap()
}

/// Every message of every well-known channel validates against its channel's schema, which
/// is the vendored official one byte for byte; returns how many were checked per topic.
fn validate_all(
    messages: &Messages,
    schemas: &BTreeMap<String, (String, String)>,
) -> BTreeMap<String, usize> {
    let mut checked = BTreeMap::new();
    for (topic, (name, text)) in schemas {
        if name.starts_with("foxglove.") {
            assert_eq!(
                *text,
                vendored(name),
                "{topic}: the official schema, unchanged"
            );
        } else if topic != foxglove::ROBOT_DESCRIPTION_TOPIC {
            continue;
        }
        let v = validator(text);
        for (t, m) in &messages[topic] {
            if let Err(e) = v.validate(m) {
                panic!("{topic} at {t} ns does not validate against {name}: {e}\n{m}");
            }
        }
        checked.insert(topic.clone(), messages[topic].len());
    }
    checked
}

const WELL_KNOWN: [(&str, &str); 5] = [
    ("/tf", "foxglove.FrameTransforms"),
    ("/joint_states", "foxglove.JointStates"),
    ("/events", "foxglove.Log"),
    ("/markers", "foxglove.SceneUpdate"),
    ("/robot_description", "std_msgs/msg/String"),
];

/// Every well-known channel is there with its schema, and every message on it validates;
/// each has messages except those in `quiet`.
fn check_channels(
    messages: &Messages,
    schemas: &BTreeMap<String, (String, String)>,
    quiet: &[&str],
) {
    for (topic, name) in WELL_KNOWN {
        assert_eq!(
            schemas.get(topic).map(|s| s.0.as_str()),
            Some(name),
            "{topic}"
        );
    }
    let checked = validate_all(messages, schemas);
    for (topic, _) in WELL_KNOWN {
        let n = checked.get(topic).copied().unwrap_or(0);
        assert_eq!(n == 0, quiet.contains(&topic), "{topic}: {checked:?}");
    }
}

fn entity<'a>(scene: &'a Value, id: &str) -> Option<&'a Value> {
    scene["entities"].as_array()?.iter().find(|e| e["id"] == id)
}

fn xyz(v: &Value) -> [f64; 3] {
    ["x", "y", "z"].map(|k| v[k].as_f64().unwrap())
}

/// `q` applied to `v` (q v q*), recomputed from the quaternion's components.
fn rotate(q: &Value, v: [f64; 3]) -> [f64; 3] {
    let [x, y, z] = xyz(q);
    let w = q["w"].as_f64().unwrap();
    let u = [x, y, z];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let t = cross(u, v).map(|c| 2.0 * c);
    let ut = cross(u, t);
    [0, 1, 2].map(|i| v[i] + w * t[i] + ut[i])
}

/// The arrow's tail and its vector (direction × (shaft + head)).
fn arrow_vector(a: &Value) -> ([f64; 3], [f64; 3]) {
    let length = a["shaft_length"].as_f64().unwrap() + a["head_length"].as_f64().unwrap();
    let dir = rotate(&a["pose"]["orientation"], [1.0, 0.0, 0.0]);
    (xyz(&a["pose"]["position"]), dir.map(|d| d * length))
}

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= tol)
}

/// The message of `topic` logged at `t` ns.
fn at<'a>(messages: &'a Messages, topic: &str, t: u64) -> &'a Value {
    &messages[topic]
        .iter()
        .find(|(u, _)| *u == t)
        .unwrap_or_else(|| panic!("no {topic} at {t} ns"))
        .1
}

#[test]
fn the_taps_log_is_foxglove_native() {
    let dir = tempfile::tempdir().unwrap();
    let (path, messages, schemas) = logged(dir.path(), "taps", 2.6);
    check_channels(&messages, &schemas, &[]);
    let model = zmp_sim::RobotModel::load("builtin:leg").unwrap();
    let h = model.ankle_height;

    // The URDF, once, at t = 0.
    let description = &messages["/robot_description"];
    assert_eq!(description.len(), 1);
    assert_eq!(description[0].0, 0);
    let urdf = description[0].1["data"].as_str().unwrap();
    assert_eq!(
        zmp_sim::RobotModel::from_urdf_str(urdf, "leg.urdf")
            .unwrap()
            .joint_names(),
        ["ankle", "knee"]
    );

    // The scene every 10 ms (2.6 s: 260) plus the ticks where the two taps start and end.
    let scenes = &messages["/markers"];
    assert!((260..=265).contains(&scenes.len()), "{}", scenes.len());
    assert_eq!(messages["/sole"].len(), scenes.len());
    for (t, scene) in scenes {
        assert_eq!(
            scene["deletions"][0]["type"], 1,
            "each message replaces the whole scene"
        );
        // The CoP sphere sits at the logged CoP on the sole plane.
        let cop = at(&messages, "/cop", *t);
        let sphere = &entity(scene, "cop").unwrap()["spheres"][0];
        let want = [cop["x"].as_f64().unwrap(), cop["y"].as_f64().unwrap(), -h];
        assert!(
            close(xyz(&sphere["pose"]["position"]), want, 1e-12),
            "{t}: {sphere} vs {cop}"
        );
        // The commanded ZMP.
        let zmp = at(&messages, "/zmp", *t)["command"].as_f64().unwrap();
        let sphere = &entity(scene, "zmp_command").unwrap()["spheres"][0];
        assert!(close(
            xyz(&sphere["pose"]["position"]),
            [zmp, 0.0, -h],
            1e-12
        ));
        // The reaction arrow: from the CoP, (F_T, 0, F_N) × 0.01 m/N.
        let r = at(&messages, "/reaction", *t);
        let (tail, d) = arrow_vector(&entity(scene, "reaction").unwrap()["arrows"][0]);
        let force = [
            r["tangential"].as_f64().unwrap(),
            0.0,
            r["normal"].as_f64().unwrap(),
        ];
        assert!(close(tail, want, 1e-12));
        assert!(
            close(d, force.map(|f| f * REACTION_SCALE), 1e-9),
            "{t}: {d:?} vs {force:?}"
        );
        // The COM and its projection.
        let com = at(&messages, "/com", *t);
        let c = [com["x"].as_f64().unwrap(), 0.0, com["z"].as_f64().unwrap()];
        let e = entity(scene, "com").unwrap();
        assert!(close(xyz(&e["spheres"][0]["pose"]["position"]), c, 1e-12));
        assert!(close(
            xyz(&e["lines"][0]["points"][1]),
            [c[0], 0.0, -h],
            1e-12
        ));
        // The sole outline: the model's sole.
        let outline: Vec<[f64; 3]> = entity(scene, "sole").unwrap()["lines"][0]["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(xyz)
            .collect();
        assert_eq!(outline[0], [model.sole.heel, model.sole.right, -h]);
        assert_eq!(outline[2], [model.sole.toe, model.sole.left, -h]);
    }

    // A tap's arrow is there exactly while it acts, in the upper link's frame, ending at its
    // point: tap A (1.5 N along x from 1.0 s for 20 ms), then B (-1.5 N from 2.5 s).
    let events: Vec<(u64, String, Value)> = messages["/events"]
        .iter()
        .map(|(t, v)| {
            let (kind, fields) = foxglove::read_log(v).expect("a foxglove.Log written by zmp");
            (*t, kind, fields)
        })
        .collect();
    let edges: Vec<(u64, &str, &str)> = events
        .iter()
        .filter(|(_, k, _)| k.starts_with("disturbance_"))
        .map(|(t, k, f)| (*t, k.as_str(), f["point"].as_str().unwrap()))
        .collect();
    assert_eq!(
        edges.iter().map(|e| (e.1, e.2)).collect::<Vec<_>>(),
        [
            ("disturbance_start", "A"),
            ("disturbance_end", "A"),
            ("disturbance_start", "B"),
            ("disturbance_end", "B"),
        ]
    );
    for (point, force) in [("A", 1.5), ("B", -1.5)] {
        let start = edges
            .iter()
            .find(|e| e.1 == "disturbance_start" && e.2 == point)
            .unwrap()
            .0;
        let end = edges
            .iter()
            .find(|e| e.1 == "disturbance_end" && e.2 == point)
            .unwrap()
            .0;
        let id = format!("tap_{point}");
        let offset = model.point(point).unwrap().offset;
        for (t, scene) in scenes {
            // The event is stamped at its tick's start, the sample at its end.
            let acting = *t > start && *t <= end;
            let Some(e) = entity(scene, &id) else {
                assert!(!acting, "{id} missing at {t} ns");
                continue;
            };
            assert!(acting, "{id} at {t} ns, outside [{start}, {end}]");
            assert_eq!(e["frame_id"], "upper");
            assert_eq!(e["texts"][0]["text"], point);
            let (tail, d) = arrow_vector(&e["arrows"][0]);
            let tip = [0, 1, 2].map(|i| tail[i] + d[i]);
            assert!(
                close(tip, offset, 1e-9),
                "{id}: tip {tip:?}, point {offset:?}"
            );
            // The world-frame force turned into the link's frame: the upper link's pitch is
            // the foot's plus the ankle's and the knee's.
            let joints = at(&messages, "/joints", *t);
            let angle = |j: &str| joints[j]["angle_true"].as_f64().unwrap();
            let pitch = at(&messages, "/foot", *t)["pitch"].as_f64().unwrap();
            let a = pitch + angle("ankle") + angle("knee");
            let (c, sn) = (a.cos(), a.sin());
            let world = [c * d[0] + sn * d[2], -sn * d[0] + c * d[2]];
            assert!(
                (world[0] - force * TAP_SCALE).abs() < 1e-9 && world[1].abs() < 1e-9,
                "{world:?}"
            );
        }
        let shown = scenes
            .iter()
            .filter(|(_, s)| entity(s, &id).is_some())
            .count();
        assert!(
            shown >= 2,
            "{id} shown in {shown} scenes (20 ms: its start, 10 ms ticks, end)"
        );
    }

    // zmp's own reader keeps the event kinds.
    let series = Series::read(&path).unwrap();
    let kinds: Vec<&str> = series
        .events
        .iter()
        .filter_map(|(_, e)| e.get("kind").and_then(serde_json::Value::as_str))
        .collect();
    assert_eq!(
        kinds,
        events.iter().map(|e| e.1.as_str()).collect::<Vec<_>>()
    );
    assert!(kinds.contains(&"disturbance_start"));

    // `/joint_states` carries the true joint states of `/joints`.
    for (t, js) in messages["/joint_states"].iter().step_by(50) {
        let joints = at(&messages, "/joints", *t);
        for j in js["joints"].as_array().unwrap() {
            let name = j["name"].as_str().unwrap();
            assert_eq!(j["position"], joints[name]["angle_true"], "{name} at {t}");
            assert_eq!(j["velocity"], joints[name]["rate_true"]);
        }
    }

    the_layout_names_only_what_the_log_has(&messages, true);
}

#[test]
fn the_sawtooth_log_is_foxglove_native() {
    let dir = tempfile::tempdir().unwrap();
    let (_, messages, schemas) = logged(dir.path(), "zmp-sawtooth", 1.2);
    // No tap and no event: an empty `/events`, and the scene every 10 ms.
    check_channels(&messages, &schemas, &["/events"]);
    assert_eq!(messages["/markers"].len(), 120);
    assert!(
        messages["/markers"]
            .iter()
            .all(|(_, s)| s["entities"].as_array().unwrap().len() == 5)
    );
    // The pendulum has no knee: the layout's topics exist, not every joint field.
    the_layout_names_only_what_the_log_has(&messages, false);
}

/// The validator is live: broken messages of each well-known type fail.
#[test]
fn broken_messages_fail_the_official_schemas() {
    let dir = tempfile::tempdir().unwrap();
    let (_, messages, _) = logged(dir.path(), "taps", 1.03);
    let good = |topic: &str| messages[topic][0].1.clone();
    let mut cases: Vec<(&str, Value)> = Vec::new();
    let mut m = good("/markers");
    m.as_object_mut().unwrap().remove("entities");
    cases.push(("SceneUpdate", m));
    let mut m = good("/markers");
    m["entities"][0]["spheres"] = json!([{"pose": {}, "size": {}, "color": "blue"}]);
    cases.push(("SceneUpdate", m));
    let mut m = good("/markers");
    m["entities"][0]["lines"][0]["type"] = json!(7);
    cases.push(("SceneUpdate", m));
    let mut m = good("/events");
    m["level"] = json!(9);
    cases.push(("Log", m));
    let mut m = good("/events");
    m.as_object_mut().unwrap().remove("name");
    cases.push(("Log", m));
    let mut m = good("/joint_states");
    m["joints"][0].as_object_mut().unwrap().remove("name");
    cases.push(("JointStates", m));
    let mut m = good("/tf");
    m["transforms"][0]["timestamp"]["nsec"] = json!(1_000_000_000);
    cases.push(("FrameTransforms", m));
    let mut m = good("/tf");
    m["transforms"][0]["child_frame_id"] = json!(3);
    cases.push(("FrameTransforms", m));
    for (name, broken) in cases {
        let v = validator(&vendored(name));
        assert!(
            !v.is_valid(&broken),
            "{name} accepted a broken message: {broken}"
        );
    }
    // ... and the good ones pass the same validators.
    for (name, topic) in [
        ("SceneUpdate", "/markers"),
        ("Log", "/events"),
        ("JointStates", "/joint_states"),
        ("FrameTransforms", "/tf"),
    ] {
        assert!(validator(&vendored(name)).is_valid(&good(topic)), "{topic}");
    }
}

/// The message path `/topic.field.sub[2]` resolves in a message of the log.
fn resolves(messages: &Messages, path: &str) -> Result<(), String> {
    let topic = messages
        .keys()
        .filter(|t| path == t.as_str() || path.starts_with(&format!("{t}.")))
        .max_by_key(|t| t.len())
        .ok_or_else(|| format!("`{path}`: no such topic in the log"))?;
    let rest = path[topic.len()..].trim_start_matches('.');
    let mut v = &messages[topic][0].1;
    for key in rest.split('.').filter(|k| !k.is_empty()) {
        let (name, index) = match key.split_once('[') {
            Some((n, i)) => (n, Some(i.trim_end_matches(']').parse::<usize>().unwrap())),
            None => (key, None),
        };
        v = v
            .get(name)
            .ok_or_else(|| format!("`{path}`: no field `{name}`"))?;
        if let Some(i) = index {
            v = v
                .get(i)
                .ok_or_else(|| format!("`{path}`: no element {i}"))?;
        }
    }
    v.as_f64()
        .map(drop)
        .ok_or_else(|| format!("`{path}`: not a number: {v}"))
}

/// Every string of `v` (keys too) that starts with `/`: the topics and message paths a
/// layout names.
fn walk(v: &Value, out: &mut Vec<String>) {
    match v {
        Value::String(s) if s.starts_with('/') => out.push(s.clone()),
        Value::Array(a) => a.iter().for_each(|x| walk(x, out)),
        Value::Object(m) => {
            for (k, x) in m {
                if k.starts_with('/') {
                    out.push(k.clone());
                }
                walk(x, out);
            }
        }
        _ => {}
    }
}

/// Every topic the layout names (keys and values starting with `/`) is a topic of the log,
/// and with `fields`, every plotted path resolves to a number in its messages.
fn the_layout_names_only_what_the_log_has(messages: &Messages, fields: bool) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../foxglove/zmp-layout.json");
    let layout: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let mut named = Vec::new();
    walk(&layout, &mut named);
    let plotted: Vec<&str> = layout["configById"]
        .as_object()
        .unwrap()
        .iter()
        .filter(|(id, _)| id.starts_with("Plot!"))
        .flat_map(|(_, c)| c["paths"].as_array().unwrap())
        .map(|p| p["value"].as_str().unwrap())
        .collect();
    assert!(plotted.len() >= 10, "{plotted:?}");
    for name in &named {
        let topic_exists = messages
            .keys()
            .any(|t| name == t || name.starts_with(&format!("{t}.")));
        assert!(
            topic_exists,
            "the layout names `{name}`, which the log does not have"
        );
    }
    if fields {
        for p in plotted {
            resolves(messages, p).unwrap();
        }
    }
    // The panels the issue asks for.
    let ids: Vec<&String> = layout["configById"].as_object().unwrap().keys().collect();
    for prefix in ["3D!", "Plot!", "RosOut!"] {
        assert!(
            ids.iter().any(|i| i.starts_with(prefix)),
            "{prefix}: {ids:?}"
        );
    }
    let three_d = layout["configById"]["3D!zmp"]["topics"]
        .as_object()
        .unwrap();
    assert_eq!(three_d["/robot_description"]["visible"], true);
    assert_eq!(
        layout["configById"]["RosOut!events"]["topicToRender"],
        "/events"
    );
}

/// The official Foxglove descriptors of the well-known channels, compiled from the vendored
/// `.proto` files (with their imports, without source info).
fn official_descriptors() -> FileDescriptorSet {
    let include = Path::new(env!("CARGO_MANIFEST_DIR")).join("schemas/proto");
    let mut compiler = protox::Compiler::new([include]).unwrap();
    compiler.include_imports(true).include_source_info(false);
    compiler
        .open_files(
            WELL_KNOWN[..4].iter().map(|(_, name)| {
                format!("foxglove/{}.proto", name.trim_start_matches("foxglove."))
            }),
        )
        .unwrap();
    compiler.file_descriptor_set()
}

#[test]
fn the_protobuf_log_carries_the_official_descriptors() {
    let official = official_descriptors();
    let pool = DescriptorPool::from_file_descriptor_set(official.clone()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    // The same run in JSON, for the values.
    let (_, json_messages, _) = logged(dir.path(), "taps", 1.1);
    let mut loaded = load("taps").unwrap();
    loaded.scenario.sim.duration = 1.1;
    let path = dir.path().join("taps-protobuf.mcap");
    let options = Options {
        mcap: Some(&path),
        encoding: Some(Encoding::Protobuf),
        ..Options::default()
    };
    run(&loaded, &options, &mut |_: &Tick<'_>| Flow::Continue).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("indexed");
    let mut checked = BTreeMap::new();
    for channel in summary.channels.values() {
        let schema = channel.schema.as_ref().unwrap();
        assert_eq!(channel.message_encoding, "protobuf");
        assert_eq!(schema.encoding, "protobuf");
        let Some((_, json_name)) = WELL_KNOWN.iter().find(|(t, _)| *t == channel.topic) else {
            continue;
        };
        let set = FileDescriptorSet::decode(&schema.data[..]).unwrap();
        let (message, json_schema) = if json_name.starts_with("foxglove.") {
            // The schema is the official message, its files the official ones unchanged.
            assert_eq!(schema.name, *json_name, "{}", channel.topic);
            for file in &set.file {
                assert_eq!(
                    Some(file),
                    official.file.iter().find(|f| f.name == file.name),
                    "{}: {:?} is the official file",
                    channel.topic,
                    file.name
                );
            }
            (
                pool.get_message_by_name(json_name).unwrap(),
                vendored(json_name),
            )
        } else {
            // `/robot_description`: no official .proto; its descriptor is the log's own.
            assert_eq!(schema.name, foxglove::ROBOT_DESCRIPTION_MESSAGE);
            let own = DescriptorPool::from_file_descriptor_set(set).unwrap();
            (
                own.get_message_by_name(&schema.name).unwrap(),
                foxglove::robot_description_schema(),
            )
        };
        let v = validator(&json_schema);
        checked.insert(channel.topic.clone(), (message, v, Vec::new()));
    }
    assert_eq!(checked.len(), WELL_KNOWN.len(), "{:?}", checked.keys());
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let Some((message, v, out)) = checked.get_mut(&m.channel.topic) else {
            continue;
        };
        let value = proto::decode(&m.data, message).unwrap();
        if let Err(e) = v.validate(&value) {
            panic!("{}: {e}\n{value}", m.channel.topic);
        }
        out.push((m.log_time, value));
    }
    for (topic, (_, _, decoded)) in &checked {
        assert_eq!(decoded, &json_messages[topic], "{topic}");
        assert!(!decoded.is_empty(), "{topic} has messages");
    }
}
