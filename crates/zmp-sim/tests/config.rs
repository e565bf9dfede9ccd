//! Configuration: TOML scenarios map onto `SimConfig`; bad ones are errors naming the thing.

mod common;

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
