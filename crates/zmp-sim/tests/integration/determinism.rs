//! The same configuration and seed give bit-identical samples.

use crate::common;

use zmp_sim::{Disturbance, Simulation, Waveform};

fn config(seed: u64) -> zmp_sim::SimConfig {
    let mut c = common::leg();
    c.duration = 0.5;
    c.seed = seed;
    c.joint_mut("knee").servo.reference = Some(Waveform::Sine {
        offset: 0.0,
        amplitude: 0.2,
        frequency: 1.0,
        phase: 0.0,
    });
    c.disturbances.push(Disturbance::Impulse {
        point: "B".into(),
        time: 0.2,
        impulse: [0.005, 0.0, 0.0],
    });
    c
}

#[test]
fn two_runs_are_identical() {
    let a = Simulation::new(config(3)).unwrap().run();
    let b = Simulation::new(config(3)).unwrap().run();
    assert_eq!(a.samples.len(), 500);
    assert_eq!(a, b);
    let columns = zmp_sim::signals::columns(&["ankle".into(), "knee".into()]);
    let bits = |o: &zmp_sim::SimOutput| -> Vec<u64> {
        o.samples
            .iter()
            .flat_map(|s| zmp_sim::signals::values(&columns, s))
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn another_seed_gives_other_sensor_noise() {
    let a = Simulation::new(config(3)).unwrap().run();
    let b = Simulation::new(config(4)).unwrap().run();
    assert_ne!(a.samples[100].corner_raw, b.samples[100].corner_raw);
}

#[test]
fn the_columns_name_every_value() {
    let sim = Simulation::new(config(1)).unwrap();
    let names = sim.joint_names();
    assert_eq!(names, ["ankle", "knee"]);
    let out = sim.run();
    let columns = zmp_sim::signals::columns(&names);
    let values = zmp_sim::signals::values(&columns, &out.samples[0]);
    assert_eq!(values.len(), columns.len());
    // 3 status + 6 x 2 joint + 2 x 2 torque + 3 x 4 corner + 4 reaction + 4 CoP + 2 ZMP
    // + 5 momentum (estimate, true, reference, law reference, disturbance) + 2 COM + 3 foot.
    assert_eq!(columns.len(), 3 + 12 + 4 + 12 + 4 + 4 + 2 + 5 + 2 + 3);
}

#[test]
fn the_simulation_can_move_between_threads() {
    fn send<T: Send>() {}
    send::<Simulation>();
    send::<zmp_sim::SimOutput>();
}
