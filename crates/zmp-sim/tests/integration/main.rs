//! zmp-sim's integration tests, one module per file, compiled into one test binary.
//!
//! One binary instead of one per file: the crate and its dependencies are linked, and
//! the generic code the tests instantiate (serde's, nalgebra's) is compiled, once instead
//! of once per file, which was most of the build time of `cargo test` for these crates;
//! the tests also run in one pool of threads. Run one file's tests with
//! `cargo test -p zmp-sim --test integration <file>::`.

mod common;

mod biped_urdf;
mod biped_world;
mod config;
mod control;
mod determinism;
mod hostile_model;
mod leg3;
mod length;
mod model;
mod physics;
mod scenarios;
mod signals;
