//! The `serde` representation of the model and configuration types (run with
//! `cargo test -p zmp-core --features serde`): exact round trips through JSON, the defaults of
//! `ControllerSettings` filled in for absent fields, unknown fields and wrong lengths refused.
#![cfg(feature = "serde")]
#![allow(clippy::unwrap_used, clippy::expect_used)]

use serde_json::{from_str, from_value, json, to_string, to_value};
use zmp_core::{
    Calibration, Chain, ControllerConfig, ControllerSettings, FilterState, MomentumController,
    Sagittal, Status, TangentialForce, reference::DESKTOP_LEG,
};

#[test]
fn chain_round_trips_exactly_in_f64_and_f32() {
    let text = to_string(&DESKTOP_LEG).unwrap();
    let back: Chain<f64, 2> = from_str(&text).unwrap();
    assert_eq!(back, DESKTOP_LEG);
    let leg32 = DESKTOP_LEG.cast::<f32>();
    let back32: Chain<f32, 2> = from_str(&to_string(&leg32).unwrap()).unwrap();
    assert_eq!(back32, leg32);
}

#[test]
fn chain_representation_names_the_planes() {
    let v = to_value(DESKTOP_LEG).unwrap();
    assert_eq!(v["foot"]["com"], json!({"x": 0.03, "z": -0.03}));
    assert_eq!(v["foot"]["corners"][0], json!([-0.045, 0.035]));
    assert_eq!(v["links"][1]["joint"], json!({"x": 0.0, "z": 0.16}));
    assert_eq!(v["links"].as_array().map(Vec::len), Some(2));
}

#[test]
fn a_wrong_link_count_or_an_unknown_field_is_refused() {
    let mut v = to_value(DESKTOP_LEG).unwrap();
    let err = from_value::<Chain<f64, 3>>(v.clone()).unwrap_err();
    assert!(err.to_string().contains("invalid length 2"), "{err}");
    let err = from_value::<Chain<f64, 1>>(v.clone()).unwrap_err();
    assert!(err.to_string().contains("invalid length 2"), "{err}");
    v["foot"]["com"]["y"] = json!(0.0);
    let err = from_value::<Chain<f64, 2>>(v).unwrap_err();
    assert!(err.to_string().contains("unknown field `y`"), "{err}");
}

#[test]
fn sagittal_is_x_and_z() {
    let p: Sagittal<f64> = from_str(r#"{"x": 1.5, "z": -2.0}"#).unwrap();
    assert_eq!(p, Sagittal::new(1.5, -2.0));
    assert!(from_str::<Sagittal<f64>>(r#"{"x": 1.5, "y": -2.0}"#).is_err());
}

#[test]
fn settings_default_for_every_absent_field() {
    let empty: ControllerSettings<f64> = from_str("{}").unwrap();
    assert_eq!(empty, ControllerSettings::default());
    let d = ControllerSettings::<f64>::default();
    assert_eq!(
        (
            d.gain,
            d.phi1,
            d.sole_margin,
            d.torque_limit,
            d.min_normal_force
        ),
        (10.0, None, 0.005, None, 0.5)
    );
    assert_eq!(
        d.tangential_force,
        TangentialForce::MomentumDerivative { cutoff: 30.0 }
    );
    let some: ControllerSettings<f64> = from_str(r#"{"gain": 5.0, "phi1": 0.1}"#).unwrap();
    assert_eq!(
        some,
        ControllerSettings {
            gain: 5.0,
            phi1: Some(0.1),
            ..ControllerSettings::default()
        }
    );
    assert!(from_str::<ControllerSettings<f64>>(r#"{"gian": 5.0}"#).is_err());
}

#[test]
fn settings_round_trip_and_tangential_force_is_tagged() {
    let settings = ControllerSettings {
        gain: 20.0,
        phi1: Some(0.0),
        sole_margin: 0.01,
        torque_limit: Some(1.5),
        min_normal_force: 1.0,
        tangential_force: TangentialForce::Zero,
        posture: Some(zmp_core::PostureConfig {
            x_ref: 0.01,
            rate: None,
        }),
        estimator: Some(zmp_core::EstimatorConfig::default()),
        observer: None,
        fault_detection: Some(zmp_core::FaultConfig {
            cell_tolerance: 0.25,
            ..zmp_core::FaultConfig::default()
        }),
    };
    let v = to_value(settings).unwrap();
    assert_eq!(v["tangential_force"], json!({"kind": "zero"}));
    assert_eq!(from_value::<ControllerSettings<f64>>(v).unwrap(), settings);
    let d = to_value(ControllerSettings::<f32>::default()).unwrap();
    assert_eq!(
        d["tangential_force"],
        json!({"kind": "momentum_derivative", "cutoff": 30.0})
    );
    assert_eq!(
        from_value::<ControllerSettings<f32>>(d).unwrap(),
        ControllerSettings::default()
    );

    // Fault detection: a flag (the defaults, or off) or a table of thresholds.
    let fd = |s: &str| from_str::<ControllerSettings<f64>>(s).map(|c| c.fault_detection);
    let defaults = Some(zmp_core::FaultConfig::default());
    assert_eq!(fd(r#"{"fault_detection": true}"#).unwrap(), defaults);
    assert_eq!(fd(r#"{"fault_detection": false}"#).unwrap(), None);
    assert_eq!(fd(r#"{"fault_detection": null}"#).unwrap(), None);
    assert_eq!(fd(r#"{"fault_detection": {}}"#).unwrap(), defaults);
    assert_eq!(fd("{}").unwrap(), None);
    let table = fd(r#"{"fault_detection": {"stale_time": 0.03}}"#).unwrap();
    assert_eq!(table.map(|f| f.stale_time), Some(0.03));
    for bad in [
        r#"{"fault_detection": 1}"#,
        r#"{"fault_detection": "on"}"#,
        r#"{"fault_detection": {"stale": 0.03}}"#,
    ] {
        assert!(fd(bad).is_err(), "{bad} accepted");
    }

    let tf = |s: &str| from_str::<TangentialForce<f64>>(s);
    assert_eq!(
        tf(r#"{"cutoff": 12.5, "kind": "momentum_derivative"}"#).unwrap(),
        TangentialForce::MomentumDerivative { cutoff: 12.5 }
    );
    assert_eq!(
        tf(r#"{"kind": "momentum_derivative"}"#).unwrap(),
        TangentialForce::default()
    );
    for bad in [
        r#"{"kind": "zero", "cutoff": 3.0}"#,
        r#"{"kind": "derivative"}"#,
        r#"{"cutoff": 3.0}"#,
        r#"{"kind": "zero", "gain": 1.0}"#,
        r#""zero""#,
    ] {
        assert!(tf(bad).is_err(), "{bad} accepted");
    }
}

#[test]
fn resolve_gives_the_defaults_of_for_chain() {
    let leg = DESKTOP_LEG;
    let resolved =
        ControllerSettings::default().resolve(&leg.foot, 0.001, Calibration::identity(), 2.0);
    assert_eq!(resolved, ControllerConfig::for_chain(&leg));
    assert_eq!(resolved.phi1, leg.foot.ankle_height);
    let given = ControllerSettings {
        phi1: Some(0.1),
        torque_limit: Some(0.7),
        ..ControllerSettings::default()
    };
    let cfg = given.resolve(&leg.foot, 0.002, Calibration::identity(), 2.0);
    assert_eq!((cfg.phi1, cfg.torque_limit, cfg.dt), (0.1, 0.7, 0.002));
    assert_eq!(ControllerSettings::from_config(&cfg), given);
}

#[test]
fn config_filter_state_and_status_round_trip() {
    let mut cfg = ControllerConfig::for_chain(&DESKTOP_LEG).with_additions();
    cfg.calibration.gain = [1.0, 1.1, 0.9, 1.05];
    cfg.calibration.offset = [0.01, -0.02, 0.0, 0.3];
    let back: ControllerConfig<f64> = from_str(&to_string(&cfg).unwrap()).unwrap();
    assert_eq!(back, cfg);

    let mut ctl = MomentumController::new(DESKTOP_LEG, cfg).unwrap();
    let out = ctl.tick(&zmp_core::TickInput {
        q: [0.05, -0.1],
        qd: [0.2, 0.3],
        corner_forces: [2.0, 2.1, 2.5, 2.4],
        k_ref: 0.0,
        torques: [0.0; 2],
    });
    let state = ctl.filter_state();
    assert!(state.joint_estimate.is_some() && state.observer_previous.is_some());
    let back: FilterState<f64, 2> = from_str(&to_string(&state).unwrap()).unwrap();
    assert_eq!(back, state);
    let fresh: FilterState<f64, 2> =
        from_str(r#"{"previous_momentum": null, "tangential_force": 0.0}"#).unwrap();
    assert_eq!(fresh.previous_momentum, None);

    assert_eq!(
        to_string(&out.status).unwrap(),
        out.status.bits().to_string()
    );
    let both = Status::CLAMPED | Status::SATURATED;
    assert_eq!(to_value(both).unwrap(), json!(3));
    assert_eq!(from_str::<Status>("3").unwrap(), both);
    assert_eq!(from_str::<Status>("128").unwrap(), Status::INVALID_TORQUE);
    assert!(from_str::<Status>("4294967296").is_err());
}

#[test]
fn settings_read_from_toml_as_a_scenario_writes_them() {
    let text = r#"
        gain = 20.0
        phi1 = 0.0
        tangential_force = { kind = "momentum_derivative", cutoff = 15.0 }
    "#;
    let s: ControllerSettings<f64> = toml::from_str(text).unwrap();
    assert_eq!(
        s,
        ControllerSettings {
            gain: 20.0,
            phi1: Some(0.0),
            tangential_force: TangentialForce::MomentumDerivative { cutoff: 15.0 },
            ..ControllerSettings::default()
        }
    );
    let zero: ControllerSettings<f64> =
        toml::from_str(r#"tangential_force = { kind = "zero" }"#).unwrap();
    assert_eq!(zero.tangential_force, TangentialForce::Zero);
    let back: ControllerSettings<f64> = toml::from_str(&toml::to_string(&s).unwrap()).unwrap();
    assert_eq!(back, s);
    assert!(toml::from_str::<ControllerSettings<f64>>("tangential_cutoff = 30.0").is_err());
}

/// The additions are tables of their own in TOML: an empty one turns an addition on at its
/// defaults, a missing one leaves it off, an unknown key is an error, and `kind = "model"`
/// is the estimator's F_T.
#[test]
fn additions_are_tables_with_defaults() {
    let s: ControllerSettings<f64> = toml::from_str(
        "gain = 5.0\ntangential_force = { kind = \"model\" }\n[posture]\n[estimator]\nangle_noise = 2e-5\n",
    )
    .unwrap();
    assert_eq!(s.posture, Some(zmp_core::PostureConfig::default()));
    assert_eq!(s.estimator.unwrap().angle_noise, 2e-5);
    assert_eq!(
        s.estimator.unwrap().acceleration_noise,
        zmp_core::EstimatorConfig::<f64>::default().acceleration_noise
    );
    assert_eq!(s.estimator.unwrap().friction, None);
    assert_eq!(s.observer, None);
    assert_eq!(s.tangential_force, TangentialForce::Model);
    assert!(toml::from_str::<ControllerSettings<f64>>("[observer]\nrat = 3.0\n").is_err());
    assert!(from_str::<TangentialForce<f64>>(r#"{"kind": "model", "cutoff": 3.0}"#).is_err());
}

/// The estimator's joint friction: per-joint lists of at most `MAX_LINKS` (the joints after a
/// shorter one frictionless), the stiction rate at its default when left out; a longer list
/// or an unknown key is an error; the table survives a round trip.
#[test]
fn joint_friction_lists_are_padded_per_joint() {
    let s: ControllerSettings<f64> =
        toml::from_str("[estimator.friction]\ncoulomb = [0.004, 0.002]\nviscous = [5e-4]\n")
            .unwrap();
    let f = s.estimator.unwrap().friction.unwrap();
    assert_eq!(f.coulomb, [0.004, 0.002, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(f.viscous, [5e-4, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(
        f.stiction_rate,
        zmp_core::JointFriction::<f64>::default().stiction_rate
    );
    let back: ControllerSettings<f64> = toml::from_str(&toml::to_string(&s).unwrap()).unwrap();
    assert_eq!(back, s);
    let long = "[estimator.friction]\ncoulomb = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n";
    let err = toml::from_str::<ControllerSettings<f64>>(long)
        .unwrap_err()
        .to_string();
    assert!(err.contains("at most 6"), "{err}");
    assert!(
        toml::from_str::<ControllerSettings<f64>>("[estimator.friction]\ncolomb = [1.0]\n")
            .is_err()
    );
}
