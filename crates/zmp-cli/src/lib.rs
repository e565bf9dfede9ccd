//! # zmp-cli
//!
//! The library behind the `zmp` binary, shared with the Python module: scenario files
//! ([`scenario`]), running one with its MCAP log ([`run`], [`log`]), the summary and the
//! expectations ([`summary`]), the figures ([`plots`]), parameter sweeps ([`sweep`]), and the
//! exit codes ([`exit`]).

pub mod exit;
pub mod log;
pub mod plots;
pub mod run;
pub mod scenario;
pub mod summary;
pub mod sweep;
