//! Helpers shared by the simulator's tests.
#![allow(dead_code)]

use std::path::PathBuf;

use zmp_sim::{SensorConfig, SimConfig};

/// The simulator's `models/` folder (the built-in models).
pub fn models() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models")
}

/// The leg, with the model path resolved.
pub fn leg() -> SimConfig {
    SimConfig {
        model: models().join("leg.urdf"),
        ..SimConfig::default()
    }
}

/// The pendulum rig.
pub fn pendulum() -> SimConfig {
    SimConfig {
        model: models().join("pendulum.urdf"),
        ..SimConfig::default()
    }
}

/// Exact sensors.
pub fn ideal_sensors() -> SensorConfig {
    SensorConfig {
        ideal: true,
        ..SensorConfig::default()
    }
}

/// No joint friction at the leg's ankle and knee.
pub fn frictionless(mut c: SimConfig) -> SimConfig {
    for name in ["ankle", "knee"] {
        let j = c.joint_mut(name);
        j.coulomb = Some(0.0);
        j.viscous = Some(0.0);
    }
    c
}

/// Root mean square.
pub fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (mut n, mut s) = (0usize, 0.0);
    for x in v {
        n += 1;
        s += x * x;
    }
    (s / n as f64).sqrt()
}
