//! zmp-cli's integration tests (most of them run the real `zmp` binary), one module per file, compiled into one test binary.
//!
//! One binary instead of one per file: the crate and its dependencies are linked, and
//! the generic code the tests instantiate (serde's, nalgebra's) is compiled, once instead
//! of once per file, which was most of the build time of `cargo test` for these crates;
//! the tests also run in one pool of threads. Run one file's tests with
//! `cargo test -p zmp-cli --test integration <file>::`.

mod common;

mod cli;
mod completions_and_json;
mod config_errors;
mod damaged_logs;
mod figures;
mod hostile_model;
mod killed_runs;
mod output_contract;
mod output_safety;
mod run_limits;
mod sweep;
