//! What drives the ankle, and the momentum controller's parameters.
//!
//! The default ankle mode is zmp-core's momentum law (paper eq. 14):
//! `delta' = (G + k (K_Psi - K_ref)) / F_N`, with `k` = `gain` in 1/s and `Psi` a depth
//! `phi1` (m) below the ankle, which gives `dK/dt = k (K_ref - K)` (eq. 15). The other modes
//! replace its torque (N m on the shank about +y): a ZMP reference through eq. 6, a stiff PID
//! servo, an open-loop torque, or off. The controller runs and is logged in every mode.

use serde::{Deserialize, Serialize};

use super::{ServoConfig, Waveform};

/// How the controller gets the tangential force `F_T`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TangentialForceMode {
    /// `F_T = 0` (quasi-static).
    Zero,
    /// `F_T = dP_x/dt` from the encoders, low-pass filtered (the default).
    #[default]
    MomentumDerivative,
}

/// Parameters of zmp-core's momentum controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerParams {
    /// Gain `k` of the law, 1/s. Default 10.
    pub gain: f64,
    /// Depth `phi1` of `Psi` below the ankle, m. `None` (default): the ankle height (`Psi` on
    /// the ground, as in the paper's experiment).
    pub phi1: Option<f64>,
    /// Margin between the commanded ZMP and heel/toe, m. Default 0.005.
    pub sole_margin: f64,
    /// Ankle torque limit of the law, N m. `None` (default): the ankle motor's limit.
    pub torque_limit: Option<f64>,
    /// Normal force below which the foot counts as unloaded, N. Default 0.5.
    pub min_normal_force: f64,
    /// Source of `F_T`. Default `momentum_derivative`.
    pub tangential_force: TangentialForceMode,
    /// Cut-off of the `F_T` filter, Hz. Default 30.
    pub tangential_cutoff: f64,
}

impl Default for ControllerParams {
    fn default() -> Self {
        Self {
            gain: 10.0,
            phi1: None,
            sole_margin: 0.005,
            torque_limit: None,
            min_normal_force: 0.5,
            tangential_force: TangentialForceMode::MomentumDerivative,
            tangential_cutoff: 30.0,
        }
    }
}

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
