//! The paper's experiments as configurations (the CLI's scenarios build these).

use crate::common;

use zmp_sim::{AnkleControl, Disturbance, Sample, ServoConfig, Simulation, Waveform, ZmpMode};

fn after(samples: &[Sample], t: f64) -> impl Iterator<Item = &Sample> {
    samples.iter().filter(move |s| s.time >= t)
}

/// Fig. 3–4: the pendulum rig's ZMP follows a saw-tooth reference through the ankle torque.
#[test]
fn zmp_sawtooth_on_the_pendulum_rig() {
    let mut config = common::pendulum();
    config.duration = 1.5;
    config.ankle_control = AnkleControl::Zmp(ZmpMode {
        reference: Waveform::Sawtooth {
            low: -0.01,
            high: 0.02,
            period: 0.5,
        },
        // Keep the inverted pendulum standing: the ZMP leads the COM (~0.275 m q).
        lean_gain: 0.45,
        lean_rate_gain: 0.06,
    });
    let out = Simulation::new(config).unwrap().run();
    assert!(out.fall_time.is_none(), "{:?}", out.events);
    // Away from the jumps of the saw-tooth (the cells' 1 ms lag), the true CoP over each tick
    // is the ZMP commanded at the end of the tick before (the torque applied over it).
    let tracked: Vec<f64> = out
        .samples
        .windows(2)
        .filter(|w| w[1].time > 0.1 && (w[1].time % 0.5) > 0.02)
        .map(|w| w[1].cop_x_true - w[0].zmp_command)
        .collect();
    let rms = common::rms(tracked.iter().copied());
    println!("saw-tooth ZMP tracking: {:.3} mm RMS", rms * 1e3);
    assert!(rms < 1e-3, "CoP vs commanded ZMP {rms} m RMS");
    let swing = out
        .samples
        .iter()
        .map(|s| s.cop_x_true)
        .fold(f64::MIN, f64::max)
        - out
            .samples
            .iter()
            .map(|s| s.cop_x_true)
            .fold(f64::MAX, f64::min);
    assert!(
        swing > 0.02,
        "the CoP must sweep the saw-tooth (swing {swing} m)"
    );
}

/// Fig. 9–11: K_ref = 0 with the knee on a sinusoid: K stays small, the ZMP in the sole.
#[test]
fn momentum_zero_with_the_knee_on_a_sinusoid() {
    let mut config = common::leg();
    config.duration = 3.0;
    config.joint_mut("knee").servo.reference = Some(Waveform::Sine {
        offset: 0.0,
        amplitude: 0.3,
        frequency: 0.5,
        phase: 0.0,
    });
    let out = Simulation::new(config).unwrap().run();
    assert!(out.fall_time.is_none(), "{:?}", out.events);
    let k = common::rms(after(&out.samples, 0.2).map(|s| s.momentum_true));
    // The knee alone swings K by ~I_upper * 0.94 rad/s ~ 5e-3 N m s when uncontrolled.
    println!("K_ref = 0 with the knee sinusoid: K {k:.2e} N m s RMS");
    assert!(k < 1e-3, "K {k} N m s RMS");
    for s in &out.samples {
        assert!(s.cop_x_true > -0.05 && s.cop_x_true < 0.11);
    }
}

/// The stiff-ankle baseline: a PD position servo at the ankle stands and takes a tap.
#[test]
fn stiff_ankle_baseline_stands_and_takes_a_tap() {
    let mut config = common::leg();
    config.duration = 1.0;
    config.ankle_control = AnkleControl::Stiff(ServoConfig {
        kp: 30.0,
        ki: 0.0,
        kd: 1.0,
        reference: Some(Waveform::Constant { value: 0.0 }),
    });
    config.disturbances.push(Disturbance::Pulse {
        point: "A".into(),
        time: 0.3,
        duration: 0.01,
        force: [1.0, 0.0, 0.0],
    });
    let out = Simulation::new(config).unwrap().run();
    assert!(out.fall_time.is_none(), "{:?}", out.events);
    let end = out.samples.last().unwrap();
    assert!(
        end.joints[0].angle_true.abs() < 0.01,
        "ankle at {}",
        end.joints[0].angle_true
    );
    let peak = out
        .samples
        .iter()
        .map(|s| s.joints[0].angle_true.abs())
        .fold(0.0, f64::max);
    assert!(peak > 1e-3, "the tap must move the ankle (peak {peak} rad)");
}
