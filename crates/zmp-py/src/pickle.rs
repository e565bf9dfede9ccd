//! The pickled form of a `MomentumController`: `_from_state(leg, config, state, version,
//! digest)`. Unpickling builds the controller from `config` exactly as a fresh one (every
//! check of the constructor), reads `state` refusing any NaN or infinity (nothing validates
//! a restored filter state after it), and then checks `version` ([`VERSION`]) and `digest`,
//! a checksum of what was pickled recomputed from what was restored: a pickle edited by
//! hand (a changed gain or `dt` that is still a valid configuration) or damaged in transit
//! is `zmp.ConfigError`, never a controller with other settings than the one pickled.
//!
//! The digest is FNV-1a (64 bits) of the JSON of `(VERSION, leg, config, state)`: a check of
//! integrity, not of authenticity (whoever edits a pickle can recompute it, and a pickle
//! from an untrusted source can run any code anyway).

use pyo3::prelude::*;
use serde::Serialize;
use zmp_core::any::MAX_LINKS;
use zmp_core::{ControllerConfig, FilterState};

use crate::errors::{self, Kind};

/// The version of the pickled form; a pickle of another version is refused.
pub const VERSION: u32 = 1;

/// The digest of a pickled controller (see the module).
pub fn digest(
    leg: &impl Serialize,
    cfg: &ControllerConfig<f64>,
    state: &FilterState<f64, MAX_LINKS>,
) -> PyResult<u64> {
    let bytes = serde_json::to_vec(&(VERSION, leg, cfg, state))
        .map_err(|e| errors::err(Kind::Internal, format!("pickling a controller: {e}")))?;
    // FNV-1a, 64 bits.
    Ok(bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    }))
}

/// Checks the `version` and `digest` of a pickle against the `expected` digest of what was
/// restored.
pub fn check(version: &Bound<'_, PyAny>, digest: &Bound<'_, PyAny>, expected: u64) -> PyResult<()> {
    let v: u32 = errors::integer(version, "the pickle's version", Kind::Config, 0..=u32::MAX)?;
    if v != VERSION {
        return Err(errors::err(
            Kind::Config,
            format!(
                "a pickled MomentumController of version {v}; this zmp reads version {VERSION}"
            ),
        ));
    }
    let d: u64 = errors::integer(digest, "the pickle's digest", Kind::Config, 0..=u64::MAX)?;
    if d != expected {
        return Err(errors::err(
            Kind::Config,
            "a pickled MomentumController whose configuration, leg or filter state was changed \
             after pickling (its digest does not match): refused",
        ));
    }
    Ok(())
}
