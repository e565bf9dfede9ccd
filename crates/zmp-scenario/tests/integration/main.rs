//! zmp-scenario's integration tests (all but `bounded_memory`, which measures the process's memory and so keeps a process of its own), one module per file, compiled into one test binary.
//!
//! One binary instead of one per file: the crate and its dependencies are linked, and
//! the generic code the tests instantiate (serde's, nalgebra's) is compiled, once instead
//! of once per file, which was most of the build time of `cargo test` for these crates;
//! the tests also run in one pool of threads. Run one file's tests with
//! `cargo test -p zmp-scenario --test integration <file>::`.

mod controller_goals;
mod damage;
mod encoding;
mod foxglove;
mod limits;
mod output;
mod scenario;
mod sensor_faults;
mod summary_online;
mod sweep;
