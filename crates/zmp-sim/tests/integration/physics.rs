//! The physics against the paper's relations: statics, CoP vs ZMP from motion, tipping.

use crate::common;

use zmp_sim::{AnkleControl, Sample, Simulation, Waveform};

fn window(samples: &[Sample], from: f64, to: f64) -> impl Iterator<Item = &Sample> {
    samples
        .iter()
        .filter(move |s| s.time >= from && s.time <= to)
}

#[test]
fn at_rest_the_corners_carry_the_weight_at_the_com() {
    let mut config = common::leg();
    config.duration = 1.0;
    config.sensors = common::ideal_sensors();
    let sim = Simulation::new(config).unwrap();
    // The free root's six DoFs carry no damping (rapier's default 0.1 was zeroed).
    assert!(sim.multibody_damping()[..6].iter().all(|d| *d == 0.0));
    let out = sim.run();
    assert!(out.fall_time.is_none());
    let weight = 1.05 * 9.81;
    for s in window(&out.samples, 0.5, 1.0) {
        let sum: f64 = s.corner_force_true.iter().sum();
        assert!(
            (sum - weight).abs() / weight < 1e-3,
            "t = {}: corner forces sum to {sum} N, weight {weight} N",
            s.time
        );
        assert!(
            (s.cop_x_true - s.com_x_true).abs() < 5e-4,
            "t = {}: CoP {} vs COM {}",
            s.time,
            s.cop_x_true,
            s.com_x_true
        );
        assert!(s.cop_y_true.abs() < 5e-4);
        assert!(s.tangential_force_true.abs() < 0.01 && s.tangential_force.abs() < 0.01);
        assert!(s.corner_force_true.iter().all(|f| *f > 0.5));
    }
}

#[test]
fn with_real_sensors_the_measured_cop_is_near_the_true_one() {
    let mut config = common::leg();
    config.duration = 0.6;
    let out = Simulation::new(config).unwrap().run();
    let s: Vec<&Sample> = window(&out.samples, 0.3, 0.6).collect();
    let err = common::rms(s.iter().map(|s| s.cop_x - s.cop_x_true));
    let force = common::rms(s.iter().map(|s| s.normal_force - s.normal_force_true));
    assert!(err < 2e-3, "measured CoP off by {err} m RMS");
    assert!(force < 0.3, "measured F_N off by {force} N RMS");
    // The raw readings are quantised on a 12-bit ADC over 111 N.
    let lsb = 111.0 / 4095.0;
    for v in s.iter().flat_map(|s| s.corner_raw) {
        let k = v / lsb;
        assert!(
            (k - k.round()).abs() < 1e-6,
            "raw {v} is not a whole ADC count"
        );
    }
}

#[test]
fn knee_sinusoid_true_cop_matches_zmp_from_motion() {
    let mut config = common::leg();
    config.duration = 2.0;
    config.sensors = common::ideal_sensors();
    config.joint_mut("knee").servo.reference = Some(Waveform::Sine {
        offset: 0.0,
        amplitude: 0.3,
        frequency: 1.0,
        phase: 0.0,
    });
    let out = Simulation::new(config).unwrap().run();
    assert!(out.fall_time.is_none(), "{:?}", out.events);
    let s: Vec<&Sample> = window(&out.samples, 0.2, 2.0).collect();
    let rms = common::rms(s.iter().map(|s| s.cop_x_true - s.zmp_motion_true));
    let swing = s.iter().map(|s| s.cop_x_true).fold(f64::MIN, f64::max)
        - s.iter().map(|s| s.cop_x_true).fold(f64::MAX, f64::min);
    println!(
        "CoP vs ZMP from motion: {:.4} mm RMS (CoP swing {:.2} mm)",
        rms * 1e3,
        swing * 1e3
    );
    assert!(rms <= 5e-5, "true CoP vs ZMP from motion: {rms} m RMS");
    assert!(
        swing > 1e-3,
        "the knee motion must move the CoP (swing {swing} m)"
    );
    // The knee follows its reference.
    let track = common::rms(
        s.iter()
            .map(|s| s.joints[1].angle_true - s.joints[1].reference),
    );
    assert!(track < 0.05, "knee tracking {track} rad RMS");
}

#[test]
fn an_ankle_torque_beyond_the_quasi_static_limit_tips_the_foot() {
    // ZMP = (m0 g x0 - tau) / F_N reaches the heel corners (x = -0.045) at tau_limit.
    let weight = 1.05 * 9.81;
    let limit = 0.25 * 9.81 * 0.03 + weight * 0.045;
    let run = |torque: f64| {
        let mut config = common::leg();
        config.duration = 0.3;
        config.sensors = common::ideal_sensors();
        config.ankle_control = AnkleControl::Torque {
            torque: Waveform::Step {
                before: 0.0,
                after: torque,
                time: 0.05,
            },
        };
        Simulation::new(config).unwrap().run()
    };
    let tipped = run(1.5 * limit);
    let fall = tipped.fall_time.expect("the foot must tip");
    assert!(fall > 0.05 && fall < 0.25, "fell at {fall} s");
    assert!(
        tipped
            .events
            .iter()
            .any(|e| matches!(e.kind, zmp_sim::EventKind::Fall(_))),
        "{:?}",
        tipped.events
    );
    let last = tipped.samples.last().unwrap();
    assert!(last.fallen);
    let json = serde_json::to_string(&tipped.events).unwrap();
    assert!(json.contains(r#""kind":"fall""#), "{json}");
    assert!(
        serde_json::to_string(last)
            .unwrap()
            .contains("corner_force_true")
    );
    // Toe corners (2, 3) unloaded: the foot rolls back on its heel.
    assert!(last.corner_force_true[2] < 0.02 && last.corner_force_true[3] < 0.02);

    let held = run(0.5 * limit);
    assert!(held.fall_time.is_none(), "{:?}", held.events);
    assert!(held.samples.iter().all(|s| !s.fallen));
}
