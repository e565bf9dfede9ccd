//! The bodies of the fuzz targets: each `run(data)` feeds arbitrary bytes to one entry point
//! of the workspace and panics when a property is violated. The cargo-fuzz crate in `fuzz/`
//! (libFuzzer, nightly) calls them from its targets; `tests/fuzz_replay.rs` replays the
//! saved corpus and regressions through them on the stable toolchain.
//!
//! | target | entry point | property |
//! |---|---|---|
//! | [`tick`] | zmp-core's controller tick, `f32` and `f64`, 1–6 links | no panic, every output finite, the status consistent with the inputs and the outputs |
//! | [`scenario`] | scenario TOML: `parse`, model, simulation (what `zmp validate` does) | no panic; a configuration error has a line, column in the text |
//! | [`urdf`] | zmp-sim's URDF loader and the simulation built on its model | no panic; a model that loads has finite, physical numbers |
//! | [`mcap`] | the MCAP reader behind `zmp plot` (`log::Series::read`) | no panic |
//! | [`tree`] | zmp-py's conversion of Python objects (`zmp_scenario::tree`), on a pure-Rust graph with cycles and deep nests, into every configuration it reads | no panic or stack overflow; refused exactly when cyclic, too deep or too large |
//! | [`log_damage`] | a real finished log with flipped bits and a cut, through `log::read::scan` and `Series::read` | no panic; every chunk left intact is read |
//!
//! **Adding a target** `x`: a module `x` here with `pub fn run(data: &[u8])`, its name in
//! [`TARGETS`] and [`run`], `fuzz/fuzz_targets/x.rs` (three lines, like the others) with its
//! `[[bin]]` in `fuzz/Cargo.toml`, seeds in `fuzz/corpus/x/`, and `x` in `scripts/fuzz`'s
//! default list.

pub mod log_damage;
pub mod mcap;
pub mod scenario;
pub mod tick;
pub mod tree;
pub mod urdf;

/// The names of the targets, as directories of `fuzz/corpus/` and `fuzz/regressions/`.
pub const TARGETS: [&str; 6] = ["tick", "scenario", "urdf", "mcap", "tree", "log_damage"];

/// Runs the body of the target `name` on `data`.
///
/// # Panics
/// If `name` is not one of [`TARGETS`], or the body finds a violated property.
pub fn run(name: &str, data: &[u8]) {
    match name {
        "tick" => tick::run(data),
        "scenario" => scenario::run(data),
        "urdf" => urdf::run(data),
        "mcap" => mcap::run(data),
        "tree" => tree::run(data),
        "log_damage" => log_damage::run(data),
        other => panic!("no fuzz target `{other}` (there are {TARGETS:?})"),
    }
}
