//! Scenario loading: errors carry the line, column and dotted key from toml's spans, models
//! resolve as built-ins or relative to the scenario's file, the runner's observer sees every
//! tick and can stop the run.

use zmp_scenario::{Error, Flow, Kind, Location, Options, Tick, assets, load, parse, run};

const BASE: &str = r#"[scenario]
name = "t"

[sim]
model = "builtin:leg"
duration = 0.05

[sim.controller]
gain = 10.0

[[sim.disturbances]]
kind = "pulse"
point = "A"
time = 0.01
duration = 0.01
force = [0.1, 0.0, 0.0]
"#;

fn location(e: &Error) -> Location {
    match e {
        Error::Config { at: Some(at), .. } => at.clone(),
        other => panic!("not a located config error: {other}"),
    }
}

/// 1-based line and column of the first occurrence of `needle`.
fn find(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).unwrap();
    let line = text[..at].matches('\n').count() + 1;
    let col = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

#[test]
fn an_unknown_key_is_located_with_its_dotted_path() {
    let text = BASE.replace("gain = 10.0", "gian = 10.0");
    let e = parse(&text, "t.toml", None).unwrap_err();
    assert_eq!(e.kind(), Kind::Config);
    let at = location(&e);
    assert_eq!((at.line, at.column), find(&text, "gian"));
    assert_eq!(at.key.as_deref(), Some("sim.controller.gian"));
    assert!(
        e.to_string()
            .starts_with("t.toml:9:1: `sim.controller.gian`"),
        "{e}"
    );
}

/// A disturbance is an internally tagged enum, which serde reads from buffered content: the
/// span toml reports is then the whole table, so the error points at its header and names
/// the entry by index (the message says which value is wrong).
#[test]
fn a_bad_value_in_an_array_of_tables_names_its_index() {
    let text = BASE.replace("time = 0.01", "time = \"soon\"");
    let e = parse(&text, "t.toml", None).unwrap_err();
    let at = location(&e);
    assert_eq!(at.line, find(&text, "[[sim.disturbances]]").0, "{e}");
    assert_eq!(at.key.as_deref(), Some("sim.disturbances.0"), "{e}");
    assert!(e.to_string().contains("soon"), "{e}");
}

#[test]
fn a_range_error_found_after_parsing_points_at_the_value() {
    let text = BASE.replace("duration = 0.05", "duration = 0.05\ndt = -1.0");
    let loaded = parse(&text, "t.toml", None).unwrap();
    let model = loaded.model().unwrap();
    let Err(e) = loaded.simulation(&model, zmp_sim::DEFAULT_MAX_STEPS) else {
        panic!("dt = -1 accepted")
    };
    let at = location(&e);
    assert_eq!((at.line, at.column), find(&text, "-1.0"));
    assert_eq!(at.key.as_deref(), Some("sim.dt"));
}

#[test]
fn a_joint_the_model_lacks_is_located_at_its_table() {
    let text = format!("{BASE}\n[sim.joints.hip.servo]\nkp = 1.0\n");
    let loaded = parse(&text, "t.toml", None).unwrap();
    let Err(e) = loaded.simulation(&loaded.model().unwrap(), zmp_sim::DEFAULT_MAX_STEPS) else {
        panic!("a `hip` on the 2-joint leg accepted")
    };
    let at = location(&e);
    assert_eq!(at.line, find(&text, "[sim.joints.hip.servo]").0, "{e}");
    assert_eq!(at.key.as_deref(), Some("sim.joints.hip"));
    assert!(e.to_string().contains("ankle, knee"), "{e}");
}

#[test]
fn models_resolve_as_builtins_or_relative_to_the_scenario() {
    let loaded = parse(BASE, "t.toml", None).unwrap();
    let m = loaded.model().unwrap();
    assert_eq!(m.reference, "builtin:leg");
    assert_eq!(m.model.dof(), 2);

    let bad = parse(&BASE.replace("builtin:leg", "builtin:nope"), "t.toml", None).unwrap();
    let e = bad.model().unwrap_err();
    assert_eq!(e.kind(), Kind::Config);
    assert!(
        e.to_string().contains("builtin:leg3"),
        "lists the built-ins: {e}"
    );

    // A relative path with no file to resolve it against (a built-in or in-memory scenario).
    let rel = parse(&BASE.replace("builtin:leg", "robot.urdf"), "t.toml", None).unwrap();
    assert_eq!(rel.model().unwrap_err().kind(), Kind::Config);

    // A user's file: relative to its own directory, whatever the working directory.
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("urdf")).unwrap();
    std::fs::write(
        dir.path().join("urdf/robot.urdf"),
        zmp_sim::builtin::find("builtin:leg3").unwrap().text,
    )
    .unwrap();
    let path = dir.path().join("s.toml");
    std::fs::write(&path, BASE.replace("builtin:leg", "urdf/robot.urdf")).unwrap();
    let loaded = load(path.to_str().unwrap()).unwrap();
    let m = loaded.model().unwrap();
    assert_eq!(m.reference, "urdf/robot.urdf");
    assert_eq!(m.model.dof(), 3);

    let missing = path.with_file_name("m.toml");
    std::fs::write(&missing, BASE.replace("builtin:leg", "urdf/none.urdf")).unwrap();
    let e = load(missing.to_str().unwrap())
        .unwrap()
        .model()
        .unwrap_err();
    assert_eq!(e.kind(), Kind::Model);
    assert!(e.to_string().contains("none.urdf"), "{e}");
}

#[test]
fn every_builtin_parses_and_builds() {
    assert!(assets::SCENARIOS.len() >= 6);
    for a in assets::SCENARIOS {
        let loaded = load(a.name).unwrap();
        assert_eq!(loaded.origin, format!("builtin:{}", a.name));
        assert_eq!(loaded.scenario.scenario.name, a.name, "{}", a.file_name);
        loaded
            .simulation(&loaded.model().unwrap(), zmp_sim::DEFAULT_MAX_STEPS)
            .unwrap();
    }
}

#[test]
fn the_observer_sees_every_tick_and_can_stop_the_run() {
    let loaded = parse(BASE, "t.toml", None).unwrap();
    let mut seen = Vec::new();
    let mut all = |t: &Tick<'_>| {
        seen.push((t.done, t.total, t.sample.time));
        Flow::Continue
    };
    let out = run(&loaded, &Options::default(), &mut all).unwrap();
    assert!(!out.interrupted);
    assert_eq!(seen.len(), 50);
    assert_eq!(out.summary.ticks, 50);
    assert!(
        seen.iter()
            .enumerate()
            .all(|(i, s)| s.0 == i as u64 + 1 && s.1 == 50)
    );

    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("stopped.mcap");
    let mut stop_at_ten = |t: &Tick<'_>| {
        if t.done == 10 {
            Flow::Stop
        } else {
            Flow::Continue
        }
    };
    let options = Options {
        seed: Some(3),
        mcap: Some(&log),
        ..Options::default()
    };
    let out = run(&loaded, &options, &mut stop_at_ten).unwrap();
    assert!(out.interrupted);
    assert_eq!(out.summary.ticks, 10);
    assert_eq!(out.metadata["seed"], "3");
    let series = zmp_scenario::log::Series::read(&log).unwrap();
    assert_eq!(series.time.len(), 10, "the log is finished at the stop");
    assert_eq!(series.joint_names, ["ankle", "knee"]);
}
