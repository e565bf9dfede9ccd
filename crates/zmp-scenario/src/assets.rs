//! The built-in scenarios, compiled into the library so that an installed `zmp` or Python
//! module needs no file at run time (the built-in robot models they name, `builtin:leg` and
//! `builtin:pendulum`, are compiled into zmp-sim: [`zmp_sim::builtin`]).
//!
//! The files live in this crate (`builtin/scenarios/*.toml`); the workspace's top-level
//! `scenarios/` is a link to that folder.

/// The prefix of a built-in scenario's origin (`builtin:taps`).
pub const BUILTIN_PREFIX: &str = zmp_sim::builtin::PREFIX;

pub use zmp_sim::builtin::Embedded as Asset;

/// The built-in scenarios, in the order `zmp list` shows them.
pub const SCENARIOS: &[Asset] = &[
    zmp_sim::embed!("../builtin/scenarios", "zmp-sawtooth", "toml"),
    zmp_sim::embed!("../builtin/scenarios", "momentum-zero", "toml"),
    zmp_sim::embed!("../builtin/scenarios", "taps", "toml"),
    zmp_sim::embed!("../builtin/scenarios", "momentum-step", "toml"),
    zmp_sim::embed!("../builtin/scenarios", "stiff-ankle-baseline", "toml"),
    zmp_sim::embed!("../builtin/scenarios", "leg3-swing", "toml"),
    zmp_sim::embed!("../builtin/scenarios", "long-stand", "toml"),
    zmp_sim::embed!("../builtin/scenarios", "sensor-faults", "toml"),
];

/// The scenario `zmp run` runs without an argument.
pub const DEFAULT_SCENARIO: &str = "momentum-zero";

/// The built-in scenario called `name`.
pub fn scenario(name: &str) -> Option<&'static Asset> {
    SCENARIOS.iter().find(|a| a.name == name)
}
