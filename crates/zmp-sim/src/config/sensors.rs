//! The sensor models' parameters: the four FSR corner cells and the joint encoders.
//!
//! A cell reads `gain (lagged force) + offset + noise`, clamped to `[0, range]` N and
//! quantised to `adc_bits` over the range; its gain error and offset are drawn once from the
//! seed. An encoder reads the angle in whole counts (`counts_per_rev` per 2 pi rad) and the
//! rate by differencing through a first-order low-pass at `velocity_cutoff` Hz.

use serde::{Deserialize, Serialize};

/// The FSR model of one corner cell (FlexiForce A101-25-like).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FsrConfig {
    /// Exact readings (no error, lag or quantisation). Default false.
    pub ideal: bool,
    /// Full-scale range, N: readings saturate there. Default 111 (25 lbf).
    pub range: f64,
    /// Standard deviation of the per-cell gain error (a fraction), drawn once from the seed.
    /// Default 0.03.
    pub gain_error: f64,
    /// Standard deviation of the per-cell offset, N, drawn once from the seed. Default 0.05.
    pub offset: f64,
    /// Standard deviation of the white noise of each reading, N. Default 0.03.
    pub noise: f64,
    /// Time constant of the first-order lag of the cell, s. Default 0.001.
    pub time_constant: f64,
    /// ADC resolution over the range, bits (0: no quantisation). Default 12.
    pub adc_bits: u32,
    /// Whether the controller knows each cell's gain and offset (a bench calibration); if
    /// false it uses unit gain and zero offset. Default true.
    pub calibrated: bool,
}

impl Default for FsrConfig {
    fn default() -> Self {
        Self {
            ideal: false,
            range: 111.0,
            gain_error: 0.03,
            offset: 0.05,
            noise: 0.03,
            time_constant: 0.001,
            adc_bits: 12,
            calibrated: true,
        }
    }
}

/// The incremental encoder of each joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EncoderConfig {
    /// Exact angle and rate. Default false.
    pub ideal: bool,
    /// Counts per joint revolution. Default 204800: a 4096-count motor encoder behind the
    /// default 50:1 gear. (A 14-bit joint encoder, 16384, makes the differenced rates, and so
    /// the `K` estimate, noisy enough to move the ZMP by ~9 mm RMS on the leg.)
    pub counts_per_rev: u32,
    /// Cut-off of the first-order low-pass on the differenced velocity, Hz. Default 100.
    pub velocity_cutoff: f64,
}

impl Default for EncoderConfig {
    fn default() -> Self {
        Self {
            ideal: false,
            counts_per_rev: 204_800,
            velocity_cutoff: 100.0,
        }
    }
}

/// The sensors, sampled once per control tick.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorConfig {
    /// Make every sensor exact (overrides `fsr.ideal` and `encoder.ideal`). Default false.
    pub ideal: bool,
    /// The corner cells.
    pub fsr: FsrConfig,
    /// The joint encoders.
    pub encoder: EncoderConfig,
}
