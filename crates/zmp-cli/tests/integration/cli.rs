//! The real `zmp` binary: exit codes, error messages, the MCAP log read back with the mcap
//! crate's reader and checked against an in-process simulation of the same file and seed.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn zmp(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_zmp"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

/// A short leg scenario with a tap, written into `dir`.
fn short_scenario(dir: &Path, extra_expect: &str) -> PathBuf {
    let text = format!(
        r#"
[scenario]
name = "short"
description = "a short leg run for the CLI tests"

[expect]
fell = false
{extra_expect}

[sim]
model = "builtin:leg"
duration = 0.3
seed = 7

[sim.joints.knee.servo]
kp = 8.0
kd = 0.3
reference = {{ kind = "sine", amplitude = 0.2, frequency = 1.0 }}

[[sim.disturbances]]
kind = "pulse"
point = "B"
time = 0.1
duration = 0.02
force = [0.5, 0.0, 0.0]
"#
    );
    let path = dir.join("short.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn list_names_every_builtin() {
    let dir = tempfile::tempdir().unwrap();
    let o = zmp(&["list"], dir.path());
    assert_eq!(o.status.code(), Some(0));
    let out = String::from_utf8_lossy(&o.stdout);
    for name in [
        "zmp-sawtooth",
        "momentum-zero",
        "taps",
        "momentum-step",
        "stiff-ankle-baseline",
    ] {
        assert!(out.contains(name), "{name} missing from:\n{out}");
    }
    assert!(!out.contains("broken"), "{out}");
}

#[test]
fn every_builtin_validates() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "zmp-sawtooth",
        "momentum-zero",
        "taps",
        "momentum-step",
        "stiff-ankle-baseline",
    ] {
        let o = zmp(&["validate", name], dir.path());
        assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
    }
}

#[test]
fn usage_and_configuration_errors_exit_2_and_name_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    assert_eq!(zmp(&["frobnicate"], dir.path()).status.code(), Some(2));
    let o = zmp(&["validate", "no-such-file.toml"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no-such-file.toml"), "{}", stderr(&o));

    let path = short_scenario(dir.path(), "");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("seed = 7", "seed = 7\nsubstepz = 4");
    std::fs::write(&path, &text).unwrap();
    let o = zmp(&["validate", path.to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(2));
    let line = text
        .lines()
        .position(|l| l.starts_with("substepz"))
        .unwrap()
        + 1;
    let e = stderr(&o);
    assert!(
        e.contains(&format!(":{line}:1: `sim.substepz`")) && e.contains("unknown field"),
        "{e}"
    );

    let text = text.replace("substepz = 4", "dt = -0.001");
    std::fs::write(&path, &text).unwrap();
    let o = zmp(&["validate", path.to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    let line = text.lines().position(|l| l.starts_with("dt =")).unwrap() + 1;
    assert!(e.contains(&format!(":{line}:6: `sim.dt`")), "{e}");

    // zmp-core refuses a negative gain; the error points at the key of `[sim.controller]`.
    let text = text.replace("dt = -0.001", "[sim.controller]\ngain = -1");
    std::fs::write(&path, &text).unwrap();
    let o = zmp(&["validate", path.to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    let line = text
        .lines()
        .position(|l| l.starts_with("gain = -1"))
        .unwrap()
        + 1;
    assert!(
        e.contains(&format!(":{line}:8: `sim.controller.gain`")) && e.contains("gain"),
        "{e}"
    );

    // The F_T source is zmp-core's tagged table; the old flat keys are refused by name.
    let text = text.replace(
        "gain = -1",
        "tangential_force = { kind = \"momentum_derivative\", cutoff = -5.0 }",
    );
    std::fs::write(&path, &text).unwrap();
    let o = zmp(&["validate", path.to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("`sim.controller.tangential_force.cutoff`"),
        "{e}"
    );
    let text = text.replace(
        "tangential_force = { kind = \"momentum_derivative\", cutoff = -5.0 }",
        "tangential_cutoff = 30.0",
    );
    std::fs::write(&path, &text).unwrap();
    let o = zmp(&["validate", path.to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("`sim.controller.tangential_cutoff`") && e.contains("unknown field"),
        "{e}"
    );
}

#[test]
fn failed_expectation_exits_3() {
    let dir = tempfile::tempdir().unwrap();
    let path = short_scenario(dir.path(), "max_abs_k_error = 1e-12");
    let o = zmp(
        &["run", path.to_str().unwrap(), "-o", "x.mcap", "--no-plots"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("FAILED"));
    assert!(
        dir.path().join("x.mcap").exists(),
        "the log is written even when expectations fail"
    );
}

#[test]
fn run_writes_a_log_that_matches_the_simulation() {
    let dir = tempfile::tempdir().unwrap();
    let path = short_scenario(dir.path(), "");
    let o = zmp(
        &[
            "run",
            path.to_str().unwrap(),
            "-o",
            "run.mcap",
            "--plots",
            "plots",
            "--json",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).expect("--json prints JSON");
    assert_eq!(summary["summary"]["fell"], false);
    assert_eq!(summary["summary"]["taps"], 1);

    // The same file and seed in-process.
    let text = std::fs::read_to_string(&path).unwrap();
    let doc: toml::Table = toml::from_str(&text).unwrap();
    let config: zmp_sim::SimConfig = doc["sim"].clone().try_into().unwrap();
    let joint_names = vec!["ankle".to_owned(), "knee".to_owned()];
    let expected = zmp_sim::Simulation::new(config).unwrap().run();
    let ticks = expected.samples.len();
    assert_eq!(ticks, 300);

    let bytes = std::fs::read(dir.path().join("run.mcap")).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("the log is indexed");
    let stats = summary.stats.as_ref().expect("statistics record");
    let mut counts = std::collections::BTreeMap::new();
    for (id, ch) in &summary.channels {
        let schema = ch.schema.as_ref().expect("every channel has a schema");
        assert_eq!(schema.encoding, "jsonschema");
        assert_eq!(ch.message_encoding, "json");
        counts.insert(ch.topic.clone(), stats.channel_message_counts[id]);
        if ch.topic == "/tf" {
            assert_eq!(schema.name, "foxglove.FrameTransforms");
        }
    }
    // One channel per topic of the signal table and the status, every tick; the channels
    // only drawn (`/tf`, `/joint_states`) at 100 Hz (every 10th tick of 1 ms).
    for topic in zmp_sim::signals::topics()
        .into_iter()
        .chain(["/controller_status"])
    {
        assert_eq!(
            counts.get(topic).copied(),
            Some(ticks as u64),
            "{topic}: {counts:?}"
        );
    }
    for topic in ["/tf", "/joint_states"] {
        assert_eq!(
            counts.get(topic).copied(),
            Some(ticks.div_ceil(10) as u64),
            "{topic}: {counts:?}"
        );
    }
    assert!(
        counts.get("/events").copied().unwrap_or(0) >= 2,
        "tap start and end: {counts:?}"
    );
    assert_eq!(
        summary.attachment_indexes.len(),
        2,
        "URDF and scenario attached"
    );
    assert_eq!(summary.metadata_indexes.len(), 1);

    let mut k_true = Vec::new();
    let mut frames = None;
    let mut tick = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        let topic = m.channel.topic.as_str();
        match topic {
            "/momentum" => k_true.push((m.log_time, v["true"].as_f64().unwrap())),
            "/tf" if frames.is_none() => frames = Some(v.clone()),
            _ => {}
        }
        // Every message of a table topic is exactly the table's message for that sample.
        if zmp_sim::signals::topics().contains(&topic) {
            let s = &expected.samples[tick];
            let want = zmp_sim::signals::message(topic, &joint_names, s).unwrap();
            assert_eq!(v, want, "{topic} at tick {tick}");
            if Some(&topic) == zmp_sim::signals::topics().last() {
                tick += 1;
            }
        }
    }
    assert_eq!(tick, ticks);
    for (i, ((t, k), s)) in k_true.iter().zip(&expected.samples).enumerate() {
        assert_eq!(*t, (s.time * 1e9).round() as u64, "tick {i}");
        assert_eq!(
            *k, s.momentum_true,
            "tick {i}: K in the log = the simulation's"
        );
    }
    let frames = frames.unwrap();
    let children: Vec<&str> = frames["transforms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["child_frame_id"].as_str().unwrap())
        .collect();
    assert_eq!(
        children.len(),
        3,
        "world -> foot -> shank -> upper link: {children:?}"
    );

    // The default figures of a leg with a tap (`tests/figures.rs` checks each scenario's set).
    for fig in [
        "fig09_joint_angles",
        "fig10_momentum",
        "fig11_zmp_in_sole",
        "fig12_taps",
        "joint_torques",
    ] {
        for ext in ["png", "svg"] {
            let p = dir.path().join("plots").join(format!("{fig}.{ext}"));
            assert!(
                std::fs::metadata(&p).is_ok_and(|m| m.len() > 1000),
                "{}",
                p.display()
            );
        }
    }
    // `zmp plot` draws the same figures from the log alone.
    let o = zmp(&["plot", "run.mcap", "-o", "replot"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(dir.path().join("replot/fig10_momentum.png").exists());
}

#[test]
fn sweep_gives_one_row_per_combination() {
    let dir = tempfile::tempdir().unwrap();
    let path = short_scenario(dir.path(), "");
    let o = zmp(
        &[
            "sweep",
            path.to_str().unwrap(),
            "--set",
            "sim.controller.gain=5,20",
            "--set",
            "sim.seed=1,2",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 5, "{out}");
    assert!(
        lines[0].starts_with("index,seed,sim.controller.gain,sim.seed,")
            && lines[0].contains("max_abs_k_error"),
        "{}",
        lines[0]
    );
    let o = zmp(
        &["sweep", path.to_str().unwrap(), "--set", "sim.dt=-1"],
        dir.path(),
    );
    assert_eq!(
        o.status.code(),
        Some(2),
        "a bad value is refused before anything runs"
    );
}

/// A run that ends early still leaves a finished, indexed log: here a fall (an open-loop
/// ankle torque far above the quasi-static limit tips the foot).
#[test]
fn a_fall_ends_the_run_with_an_indexed_log() {
    let dir = tempfile::tempdir().unwrap();
    let path = short_scenario(dir.path(), "");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("fell = false", "fell = true")
        .replace("duration = 0.3", "duration = 3.0")
        + "\n[sim.ankle_control]\nmode = \"torque\"\ntorque = { kind = \"constant\", value = 1.5 }\n";
    std::fs::write(&path, text).unwrap();
    let o = zmp(
        &[
            "run",
            path.to_str().unwrap(),
            "-o",
            "fall.mcap",
            "--no-plots",
            "--json",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let fall = v["summary"]["fall_time"].as_f64().expect("a fall time");
    assert!(fall < 2.0, "fell at {fall}");
    let bytes = std::fs::read(dir.path().join("fall.mcap")).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("indexed");
    let ticks = summary.stats.unwrap().message_count;
    assert!(
        ticks > 0 && ticks < 3000 * 9,
        "the run stopped early: {ticks} messages"
    );
}

/// Ctrl-C (SIGINT) stops the run with exit code 1 and a finished, readable log.
#[test]
fn interrupt_leaves_a_finished_log() {
    let dir = tempfile::tempdir().unwrap();
    let path = short_scenario(dir.path(), "");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("duration = 0.3", "duration = 600.0");
    std::fs::write(&path, text).unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_zmp"))
        .args([
            "run",
            path.to_str().unwrap(),
            "-o",
            "int.mcap",
            "--no-plots",
        ])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // The log is written to `int.mcap.<pid>.partial` and renamed onto `int.mcap` when the
    // run ends.
    let log = dir.path().join("int.mcap");
    let partial = dir.path().join(format!("int.mcap.{}.partial", child.id()));
    let start = std::time::Instant::now();
    while std::fs::metadata(&partial).map_or(true, |m| m.len() < 100_000) {
        assert!(start.elapsed().as_secs() < 120, "the run never got going");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("interrupted"));
    let bytes = std::fs::read(&log).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("finished and indexed");
    assert!(summary.stats.unwrap().message_count > 0);
}

/// The metadata record of a log, as a map.
/// `--encoding protobuf` writes a protobuf log (every channel and schema, and the metadata
/// says so) that `zmp plot` reads; an unknown name is a usage error listing the names.
#[test]
fn run_encoding_protobuf_and_a_bad_encoding_name() {
    let dir = tempfile::tempdir().unwrap();
    let path = short_scenario(dir.path(), "");
    let scenario = path.to_str().unwrap();
    let o = zmp(
        &[
            "run",
            scenario,
            "-o",
            "p.mcap",
            "--no-plots",
            "--encoding",
            "protobuf",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let bytes = std::fs::read(dir.path().join("p.mcap")).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("indexed");
    for c in summary.channels.values() {
        assert_eq!(c.message_encoding, "protobuf", "{}", c.topic);
        assert_eq!(
            c.schema.as_ref().unwrap().encoding,
            "protobuf",
            "{}",
            c.topic
        );
    }
    assert_eq!(metadata_of(&bytes)["encoding"], "protobuf");
    let o = zmp(&["plot", "p.mcap", "-o", "plots"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(dir.path().join("plots/fig10_momentum.svg").exists());

    let o = zmp(
        &["run", scenario, "-o", "x.mcap", "--encoding", "cbor"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("unknown log encoding `cbor`") && e.contains("`json`, `protobuf`"),
        "{e}"
    );
    assert!(!dir.path().join("x.mcap").exists());
}

fn metadata_of(bytes: &[u8]) -> std::collections::BTreeMap<String, String> {
    let summary = mcap::Summary::read(bytes).unwrap().expect("indexed");
    let mut out = std::collections::BTreeMap::new();
    for index in &summary.metadata_indexes {
        out.extend(mcap::read::metadata(bytes, index).unwrap().metadata);
    }
    out
}

/// Provenance: the log names its model as the scenario does (`builtin:leg`, or a path
/// relative to the scenario), never an absolute path of this machine, so the same scenario
/// and seed write byte-identical logs wherever the scenario, the model and the working
/// directory are.
#[test]
fn the_same_scenario_writes_the_same_bytes_from_any_directory() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let mut logs = Vec::new();
    for dir in [a.path(), b.path()] {
        // A user's scenario with its own copy of the model next to it.
        std::fs::create_dir_all(dir.join("robot")).unwrap();
        let urdf = zmp_sim::builtin::find("builtin:leg").unwrap().text;
        std::fs::write(dir.join("robot/my_leg.urdf"), urdf).unwrap();
        let path = short_scenario(dir, "");
        let text = std::fs::read_to_string(&path)
            .unwrap()
            .replace("builtin:leg", "robot/my_leg.urdf");
        std::fs::write(&path, text).unwrap();
        let o = zmp(&["run", "short.toml", "-o", "x.mcap", "--no-plots"], dir);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        // A built-in scenario, run from this directory.
        let o = zmp(&["run", "taps", "-o", "taps.mcap", "--no-plots"], dir);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        logs.push((
            std::fs::read(dir.join("x.mcap")).unwrap(),
            std::fs::read(dir.join("taps.mcap")).unwrap(),
        ));
    }
    assert!(logs[0].0 == logs[1].0, "a user scenario: same bytes");
    assert!(logs[0].1 == logs[1].1, "a built-in scenario: same bytes");
    let user = metadata_of(&logs[0].0);
    assert_eq!(user["model"], "robot/my_leg.urdf");
    assert_eq!(user["joints"], "ankle,knee");
    assert_eq!(user["zmp_version"], env!("CARGO_PKG_VERSION"));
    let builtin = metadata_of(&logs[0].1);
    assert_eq!(builtin["model"], "builtin:leg");
    assert_eq!(builtin["source"], "builtin:taps");
    for (bytes, dir) in [(&logs[0].0, a.path()), (&logs[0].1, a.path())] {
        let text = String::from_utf8_lossy(bytes);
        for absolute in [
            dir.to_str().unwrap(),
            env!("CARGO_MANIFEST_DIR"),
            std::env::temp_dir().to_str().unwrap(),
        ] {
            assert!(!text.contains(absolute), "the log names {absolute}");
        }
    }
}

/// The 3-joint leg runs from a scenario that names only the model and a duration; its
/// `/tf` carries the four link frames (world → foot → shank → thigh → trunk) and `/joints`
/// one object per URDF joint.
#[test]
fn a_three_joint_leg_runs_with_defaults() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("leg3.toml");
    std::fs::write(
        &path,
        "[scenario]\nname = \"leg3-defaults\"\n\n[expect]\nfell = false\n\n[sim]\nmodel = \"builtin:leg3\"\nduration = 1.0\n",
    )
    .unwrap();
    let o = zmp(
        &[
            "run",
            "leg3.toml",
            "-o",
            "leg3.mcap",
            "--plots",
            "plots",
            "--json",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["summary"]["fell"], false);
    let bytes = std::fs::read(dir.path().join("leg3.mcap")).unwrap();
    let (mut frames, mut joints) = (None, None);
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        match m.channel.topic.as_str() {
            "/tf" if frames.is_none() => frames = Some(v),
            "/joints" if joints.is_none() => joints = Some(v),
            _ => {}
        }
    }
    let pairs: Vec<(String, String)> = frames.unwrap()["transforms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            (
                t["parent_frame_id"].as_str().unwrap().to_owned(),
                t["child_frame_id"].as_str().unwrap().to_owned(),
            )
        })
        .collect();
    let expected: Vec<(String, String)> = [
        ("world", "foot"),
        ("foot", "shank"),
        ("shank", "thigh"),
        ("thigh", "trunk"),
    ]
    .iter()
    .map(|(p, c)| ((*p).to_owned(), (*c).to_owned()))
    .collect();
    assert_eq!(pairs, expected);
    let joints = joints.unwrap();
    let names: Vec<&String> = joints.as_object().unwrap().keys().collect();
    assert_eq!(names, ["ankle", "hip", "knee"], "one object per joint");
    assert!(dir.path().join("plots/fig09_joint_angles.png").exists());
}
