//! zmp-core's integration tests, one module per file, compiled into one test binary.
//!
//! One binary instead of one per file: the crate and its dependencies are linked, and
//! the generic code the tests instantiate (serde's, nalgebra's) is compiled, once instead
//! of once per file, which was most of the build time of `cargo test` for these crates;
//! the tests also run in one pool of threads. Run one file's tests with
//! `cargo test -p zmp-core --test integration <file>::`.

#[macro_use]
mod common;
mod offset_chain;

mod additions;
mod any_dispatch;
mod arbitrary_bits;
mod bad_input;
mod biped;
mod clamp_and_saturation;
mod closed_forms;
mod closed_loop;
mod dynamics;
mod dynamics_offset_chain;
mod fault_detection;
mod finite_differences;
mod kinematics_offset_chain;
mod model_validation;
mod momentum_closed_forms;
mod precision_and_properties;
mod reaction_closed_forms;
mod reference_leg;
mod sagittal_geometry;
mod serde_round_trips;
mod settings_and_filter;
mod status_flags;
