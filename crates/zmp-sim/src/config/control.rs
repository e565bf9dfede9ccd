//! What drives the ankle.
//!
//! The default ankle mode is zmp-core's momentum law (paper eq. 14):
//! `delta' = (G + k (K_Psi - K_ref)) / F_N`, with `k` = `gain` in 1/s and `Psi` a depth
//! `phi1` (m) below the ankle, which gives `dK/dt = k (K_ref - K)` (eq. 15). The other modes
//! replace its torque (N m on the shank about +y): a ZMP reference through eq. 6, a stiff PID
//! servo, an open-loop torque, or off. The controller runs and is logged in every mode.
//!
//! The momentum controller's own parameters are zmp-core's
//! [`ControllerSettings`](zmp_core::ControllerSettings) (`[sim.controller]`).

use serde::{Deserialize, Serialize};

use super::{ServoConfig, Waveform};

/// The ZMP-reference mode (paper Section 3, Figs. 3–4): the ankle torque of zmp-core's
/// `ankle_torque_for_zmp` for a reference ZMP, with the measured `F_N` (and `F_T = 0`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ZmpMode {
    /// The reference ZMP `x`, m (relative to the ankle). Default constant 0.
    pub reference: Waveform,
    /// Optional balance term added to the reference: `lean_gain × ankle angle`, m/rad
    /// (a ZMP ahead of a forward-leaning inverted pendulum pushes it back). Default 0: the
    /// pure open-loop ZMP command of the paper.
    pub lean_gain: f64,
    /// Optional balance term `lean_rate_gain × ankle rate`, m s/rad. Default 0.
    pub lean_rate_gain: f64,
}

/// What drives the ankle motor.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum AnkleControl {
    /// zmp-core's momentum controller (paper eq. 14) on the encoders and the corner cells,
    /// following the `k_ref` schedule (the default).
    #[default]
    Momentum,
    /// A commanded ZMP through zmp-core's `ankle_torque_for_zmp` (the saw-tooth experiment).
    Zmp(ZmpMode),
    /// The stiff-ankle baseline: the ankle as a PID position servo.
    Stiff(ServoConfig),
    /// An open-loop torque command, N m.
    Torque {
        /// The torque on the shank about +y, N m.
        torque: Waveform,
    },
    /// The motor is off (zero torque).
    Off,
}
