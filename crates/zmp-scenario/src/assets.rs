//! The built-in scenarios, compiled into the library so that an installed `zmp` or Python
//! module needs no file at run time (the built-in robot models they name, `builtin:leg` and
//! `builtin:pendulum`, are compiled into zmp-sim: [`zmp_sim::builtin`]).
//!
//! The files live in this crate (`builtin/scenarios/*.toml`); the workspace's top-level
//! `scenarios/` is a link to that folder.

/// The prefix of a built-in scenario's origin (`builtin:taps`).
pub const BUILTIN_PREFIX: &str = zmp_sim::builtin::PREFIX;

/// A file compiled into the library.
#[derive(Clone, Copy, Debug)]
pub struct Asset {
    /// The name it is known by (`taps`, `leg`).
    pub name: &'static str,
    /// The file name it had in the source tree (`taps.toml`, `leg.urdf`).
    pub file_name: &'static str,
    /// Its text.
    pub text: &'static str,
}

macro_rules! scenario {
    ($name:literal) => {
        Asset {
            name: $name,
            file_name: concat!($name, ".toml"),
            text: include_str!(concat!("../builtin/scenarios/", $name, ".toml")),
        }
    };
}

/// The built-in scenarios, in the order `zmp list` shows them.
pub const SCENARIOS: &[Asset] = &[
    scenario!("zmp-sawtooth"),
    scenario!("momentum-zero"),
    scenario!("taps"),
    scenario!("momentum-step"),
    scenario!("stiff-ankle-baseline"),
    scenario!("leg3-swing"),
];

/// The scenario `zmp run` runs without an argument.
pub const DEFAULT_SCENARIO: &str = "momentum-zero";

/// The built-in scenario called `name`.
pub fn scenario(name: &str) -> Option<&'static Asset> {
    SCENARIOS.iter().find(|a| a.name == name)
}
