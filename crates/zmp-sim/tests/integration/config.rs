//! Configuration: TOML scenarios map onto `SimConfig`; bad ones are errors naming the thing.

use crate::common;

use zmp_sim::{AnkleControl, Disturbance, SimConfig, SimError, Simulation, Waveform};

fn error_of(config: SimConfig) -> SimError {
    match Simulation::new(config) {
        Ok(_) => panic!("the configuration must be refused"),
        Err(e) => e,
    }
}

fn field_of(err: &SimError) -> &str {
    match err {
        SimError::Config { field, .. } => field,
        other => panic!("expected a configuration error, got {other}"),
    }
}

#[test]
fn dt_and_substeps_are_checked() {
    for dt in [0.0, -1e-3, f64::NAN] {
        let err = error_of(SimConfig {
            dt,
            ..common::leg()
        });
        assert_eq!(field_of(&err), "dt", "{err}");
    }
    let err = error_of(SimConfig {
        substeps: 0,
        ..common::leg()
    });
    assert_eq!(field_of(&err), "substeps");
    assert!(err.to_string().contains("substeps"));
}

#[test]
fn a_missing_urdf_is_named() {
    let err = error_of(SimConfig {
        model: "no/such/leg.urdf".into(),
        ..SimConfig::default()
    });
    match &err {
        SimError::ModelNotFound { path } => assert!(path.ends_with("no/such/leg.urdf")),
        other => panic!("wrong error {other}"),
    }
    assert!(err.to_string().contains("leg.urdf"));
}

#[test]
fn an_absent_joint_is_named() {
    let mut config = common::leg();
    config.joint_mut("hip").coulomb = Some(0.01);
    let err = error_of(config);
    match &err {
        SimError::MissingJoint { name, available } => {
            assert_eq!(name, "hip");
            assert!(available.contains("ankle") && available.contains("knee"));
        }
        other => panic!("wrong error {other}"),
    }
}

#[test]
fn an_unknown_disturbance_point_is_named() {
    let mut config = common::leg();
    config.disturbances.push(Disturbance::Impulse {
        point: "D".into(),
        time: 0.1,
        impulse: [0.01, 0.0, 0.0],
    });
    let err = error_of(config);
    assert!(
        matches!(&err, SimError::MissingPoint { name, .. } if name == "D"),
        "{err}"
    );
}

#[test]
fn a_negative_mass_in_the_urdf_is_named() {
    let text = std::fs::read_to_string(common::models().join("leg.urdf"))
        .unwrap()
        .replace(r#"<mass value="0.35"/>"#, r#"<mass value="-0.35"/>"#);
    let dir = std::env::temp_dir().join(format!("zmp-sim-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("bad.urdf"), text).unwrap();
    let config = SimConfig {
        model: "bad.urdf".into(),
        ..SimConfig::default()
    };
    let Err(err) = Simulation::with_base_dir(config, &dir) else {
        panic!("must be refused")
    };
    assert!(
        matches!(&err, SimError::Model { .. }) && err.to_string().contains("link `shank`"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn negative_parameters_are_refused() {
    let mut config = common::leg();
    config.joint_mut("ankle").coulomb = Some(-0.01);
    assert_eq!(field_of(&error_of(config)), "joints.ankle.coulomb");
    let mut config = common::leg();
    config.sensors.fsr.range = 0.0;
    assert_eq!(field_of(&error_of(config)), "sensors.fsr.range");
    let mut config = common::leg();
    config.controller.gain = -1.0;
    assert!(matches!(error_of(config), SimError::Controller(_)));
}

#[test]
fn the_model_path_is_resolved_against_the_base_dir() {
    let config = SimConfig {
        duration: 0.01,
        ..SimConfig::default()
    };
    let base = common::models().join("..");
    let sim = Simulation::with_base_dir(config, &base).unwrap();
    assert_eq!(sim.model().name, "desktop_leg");
}

#[test]
fn a_toml_scenario_maps_onto_the_config() {
    let text = r#"
        model = "models/leg.urdf"
        duration = 2.0
        seed = 7

        [joints.ankle]
        coulomb = 0.01

        [ankle_control]
        mode = "stiff"
        kp = 30.0
        kd = 1.0

        [joints.knee.servo.reference]
        kind = "sine"
        amplitude = 0.3
        frequency = 0.5

        [k_ref]
        kind = "step"
        before = 0.0
        after = 0.005
        time = 1.0

        [[disturbances]]
        kind = "pulse"
        point = "A"
        time = 0.5
        duration = 0.01
        force = [2.0, 0.0, 0.0]
    "#;
    let config: SimConfig = toml::from_str(text).unwrap();
    assert_eq!(config.duration, 2.0);
    assert_eq!(config.seed, 7);
    assert_eq!(config.dt, 0.001, "left-out fields take their defaults");
    assert_eq!(config.joints["ankle"].coulomb, Some(0.01));
    assert!(matches!(&config.ankle_control, AnkleControl::Stiff(s) if s.kp == 30.0 && s.ki == 0.0));
    assert!(
        matches!(config.joints["knee"].servo.reference, Some(Waveform::Sine { frequency, .. }) if frequency == 0.5)
    );
    assert_eq!(
        config.joints["knee"].initial, 0.0,
        "the initial angle defaults to 0"
    );
    assert_eq!(
        config.joints["ankle"].servo.reference, None,
        "a servo holds its initial angle by default"
    );
    assert_eq!(config.k_ref.at(0.5), 0.0);
    assert_eq!(config.k_ref.at(1.5), 0.005);
    assert_eq!(config.disturbances.len(), 1);
    // It serialises back to the same configuration.
    let again: SimConfig = toml::from_str(&toml::to_string(&config).unwrap()).unwrap();
    assert_eq!(again, config);

    let zmp: SimConfig = toml::from_str(
        r#"
        [ankle_control]
        mode = "zmp"
        reference = { kind = "sawtooth", low = -0.02, high = 0.06, period = 2.0 }
    "#,
    )
    .unwrap();
    assert!(matches!(zmp.ankle_control, AnkleControl::Zmp(_)));
}

#[test]
fn misspelt_fields_are_refused() {
    assert!(toml::from_str::<SimConfig>("substep = 4").is_err());
    assert!(toml::from_str::<SimConfig>("[sensors.fsr]\nrange_n = 100.0").is_err());
    assert!(
        toml::from_str::<SimConfig>("[k_ref]\nkind = \"constant\"\nvalue = 0.0\nextra = 1")
            .is_err()
    );
}

#[test]
fn the_controller_table_is_zmp_cores_settings() {
    use zmp_core::{ControllerSettings, TangentialForce};
    let config: SimConfig = toml::from_str("").unwrap();
    assert_eq!(config.controller, ControllerSettings::default());
    let config: SimConfig = toml::from_str(
        "[controller]\ngain = 5.0\nphi1 = 0.1\ntangential_force = { kind = \"zero\" }",
    )
    .unwrap();
    assert_eq!(config.controller.gain, 5.0);
    assert_eq!(config.controller.phi1, Some(0.1));
    assert_eq!(config.controller.tangential_force, TangentialForce::Zero);
    let again: SimConfig = toml::from_str(&toml::to_string(&config).unwrap()).unwrap();
    assert_eq!(again, config);
    let config: SimConfig = toml::from_str(
        "[controller]\ntangential_force = { kind = \"momentum_derivative\", cutoff = 12.0 }",
    )
    .unwrap();
    assert_eq!(
        config.controller.tangential_force,
        TangentialForce::MomentumDerivative { cutoff: 12.0 }
    );
    // The flat form of the old ControllerParams is refused.
    assert!(toml::from_str::<SimConfig>("[controller]\ntangential_cutoff = 30.0").is_err());
    assert!(toml::from_str::<SimConfig>("[controller]\ntangential_force = \"zero\"").is_err());

    let mut config = common::leg();
    config.controller.tangential_force = TangentialForce::MomentumDerivative { cutoff: 0.0 };
    assert_eq!(
        field_of(&error_of(config)),
        "controller.tangential_force.cutoff"
    );
}

/// Each kind of injected fault takes the fields it needs and no others: a missing or
/// misplaced one names the entry and the field; an unknown joint is named.
#[test]
fn fault_entries_are_checked() {
    let parse = |toml: &str| toml::from_str::<SimConfig>(toml).map_err(|e| e.to_string());
    let refused = |toml: &str, why: &str| {
        let config = parse(toml).unwrap();
        let err = error_of(config);
        assert_eq!(field_of(&err), "faults[0]", "{err}");
        assert!(err.to_string().contains(why), "{err} lacks {why}");
    };
    refused(
        "[[faults]]\nkind = \"cell_dead\"\nstart = 1.0",
        "needs `cell`",
    );
    refused(
        "[[faults]]\nkind = \"cell_dead\"\ncell = 4\nstart = 1.0",
        "needs `cell`",
    );
    refused(
        "[[faults]]\nkind = \"cell_dead\"\ncell = 1\nstart = 1.0\njoint = \"knee\"",
        "takes no `joint`",
    );
    refused(
        "[[faults]]\nkind = \"cell_bias\"\ncell = 1\nstart = 1.0",
        "`amplitude`",
    );
    refused(
        "[[faults]]\nkind = \"cell_spikes\"\ncell = 1\nstart = 1.0\namplitude = 5.0",
        "`rate`",
    );
    refused(
        "[[faults]]\nkind = \"encoder_stale\"\nstart = 1.0",
        "needs `joint`",
    );
    refused(
        "[[faults]]\nkind = \"encoder_jump\"\njoint = \"knee\"\nstart = 1.0",
        "`counts`",
    );
    refused(
        "[[faults]]\nkind = \"cell_dead\"\ncell = 1\nstart = 2.0\nend = 1.0",
        "end after",
    );
    assert!(parse("[[faults]]\nkind = \"cell_gone\"\ncell = 1\nstart = 1.0").is_err());
    assert!(parse("[[faults]]\nkind = \"cell_dead\"\ncell = 1\nstart = 1.0\nwhen = 2").is_err());
    let mut config = common::leg();
    config.faults = parse("[[faults]]\nkind = \"encoder_stale\"\njoint = \"hip\"\nstart = 1.0")
        .unwrap()
        .faults;
    // Located at the fault's own key, not at `joints.hip`.
    assert!(matches!(
        error_of(config),
        SimError::Config { field, reason }
            if field == "faults[0].joint" && reason.contains("joint `hip` not found in the model")
    ));
}

/// The injected faults change exactly the readings they name, over their window: a dead
/// cell reads 0, a stuck one its reading at the start, a bias adds its amplitude (ideal
/// sensors, so the truth is the reading otherwise), a stale encoder holds, a jump adds its
/// counts, and a dropped tick repeats every reading; each window has its two events.
#[test]
fn injected_faults_change_exactly_their_readings() {
    let mut config = common::leg();
    config.duration = 0.3;
    config.sensors.ideal = true;
    let fault = |toml: &str| toml::from_str::<zmp_sim::SensorFault>(toml).unwrap();
    config.faults = vec![
        fault("kind = \"cell_dead\"\ncell = 0\nstart = 0.05\nend = 0.1"),
        fault("kind = \"cell_stuck\"\ncell = 1\nstart = 0.05\nend = 0.1"),
        fault("kind = \"cell_bias\"\ncell = 2\nstart = 0.05\nend = 0.1\namplitude = 0.7"),
        fault("kind = \"encoder_stale\"\njoint = \"knee\"\nstart = 0.15\nend = 0.2"),
        fault("kind = \"encoder_jump\"\njoint = \"ankle\"\nstart = 0.15\nend = 0.2\ncounts = 100"),
        fault("kind = \"dropped_tick\"\nstart = 0.25"),
    ];
    config.joint_mut("knee").servo.reference = Some(Waveform::Sine {
        amplitude: 0.2,
        frequency: 2.0,
        phase: 0.0,
        offset: 0.0,
    });
    let out = Simulation::new(config).unwrap().run();
    let within = |t: f64, a: f64, b: f64| t >= a - 1e-9 && t < b - 1e-9;
    let stuck_at = out
        .samples
        .iter()
        .find(|s| within(s.time, 0.05, 0.1))
        .unwrap()
        .corner_raw[1];
    for (i, s) in out.samples.iter().enumerate() {
        if within(s.time, 0.05, 0.1) {
            assert_eq!(s.corner_raw[0], 0.0);
            assert_eq!(s.corner_raw[1], stuck_at);
            assert!((s.corner_raw[2] - s.corner_force_true[2] - 0.7).abs() < 1e-9);
        } else if !within(s.time, 0.25, 0.251) {
            assert_eq!(s.corner_raw, s.corner_force_true, "t = {}", s.time);
        }
        let jump = s.joints[0].angle - s.joints[0].angle_true;
        if within(s.time, 0.15, 0.2) {
            let first = out
                .samples
                .iter()
                .find(|s| within(s.time, 0.15, 0.2))
                .unwrap();
            assert_eq!(s.joints[1].angle, first.joints[1].angle);
            let counts = 100.0 * std::f64::consts::TAU / 204_800.0;
            assert!((jump - counts).abs() < 1e-12, "{jump}");
        } else if !within(s.time, 0.25, 0.251) {
            assert_eq!(jump, 0.0);
        }
        if within(s.time, 0.25, 0.251) {
            let before = &out.samples[i - 1];
            assert_eq!(s.corner_raw, before.corner_raw);
            assert_eq!(s.joints[1].angle, before.joints[1].angle);
        }
    }
    let edges = out
        .events
        .iter()
        .filter(|e| {
            matches!(
                e.kind,
                zmp_sim::EventKind::FaultStart { .. } | zmp_sim::EventKind::FaultEnd { .. }
            )
        })
        .count();
    assert_eq!(edges, 12, "{:?}", out.events);
}
