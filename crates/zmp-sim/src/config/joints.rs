//! Per-joint configuration: motor, friction, initial angle and position servo of each
//! actuated joint, keyed by its URDF joint name (`[sim.joints.<name>]`).
//!
//! - **Motor**: joint torque `tau = k_t N i` (N m), with the current `i` (A) limited to
//!   `current_limit` and following the command through a first-order lag
//!   `current_time_constant` (s); the rotor inertia adds `N^2 I_rotor` (kg m²) to the joint.
//! - **Friction**: Coulomb `coulomb` (N m, a stick–slip constraint) plus viscous `viscous`
//!   (N m s/rad); each defaults to the URDF's `<dynamics friction damping>`.
//! - **Servo**: every joint above the ankle is a PID position servo on its encoder,
//!   `tau = kp (q_ref - q) + ki int (q_ref - q) dt + kd (qd_ref - qd)`. The ankle (joint 0)
//!   is driven by `ankle_control` instead, so its `servo` is not used.
//! - **Initial angle** `initial` (rad, child relative to parent about +y): the body starts at
//!   rest there, and a servo without a `reference` holds it.

use serde::{Deserialize, Serialize};

use super::Waveform;

/// A DC servo: torque from current through a torque constant and a gear, a current limit, an
/// optional first-order current-loop lag and a reflected rotor inertia.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotorConfig {
    /// Motor torque constant, N m/A. Default 0.02.
    pub torque_constant: f64,
    /// Gear ratio (joint torque = ratio × motor torque). Default 50.
    pub gear_ratio: f64,
    /// Current limit, A. `None` (default): the URDF `<limit effort>` divided by
    /// `torque_constant × gear_ratio` (2 N m ⇒ 2 A for the leg).
    pub current_limit: Option<f64>,
    /// Time constant of the current loop, s (0, the default: the current follows at once).
    pub current_time_constant: f64,
    /// Rotor inertia, kg m² (reflected to the joint as `ratio² ×`). Default 0.
    pub rotor_inertia: f64,
}

impl Default for MotorConfig {
    fn default() -> Self {
        Self {
            torque_constant: 0.02,
            gear_ratio: 50.0,
            current_limit: None,
            current_time_constant: 0.0,
            rotor_inertia: 0.0,
        }
    }
}

/// One actuated joint: its motor, friction, initial angle and position servo.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointConfig {
    /// The DC servo.
    pub motor: MotorConfig,
    /// Coulomb (dry) friction, N m. `None` (default): the URDF `<dynamics friction>`.
    pub coulomb: Option<f64>,
    /// Viscous friction, N m s/rad. `None` (default): the URDF `<dynamics damping>`.
    pub viscous: Option<f64>,
    /// Initial joint angle, rad (child relative to parent, about +y). Default 0.
    pub initial: f64,
    /// The position servo of a joint above the ankle (ignored for the ankle, which
    /// `ankle_control` drives).
    pub servo: ServoConfig,
}

/// A position servo (PID on the encoder) following a reference angle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ServoConfig {
    /// Proportional gain, N m/rad. Default 20.
    pub kp: f64,
    /// Integral gain, N m/(rad s). Default 0.
    pub ki: f64,
    /// Derivative gain (on the rate error, with the reference's rate as feed-forward),
    /// N m s/rad. Default 0.5.
    pub kd: f64,
    /// Reference angle, rad. `None` (default): hold the joint's initial angle.
    pub reference: Option<Waveform>,
}

impl Default for ServoConfig {
    fn default() -> Self {
        Self {
            kp: 20.0,
            ki: 0.0,
            kd: 0.5,
            reference: None,
        }
    }
}

impl ServoConfig {
    /// The reference in force: `reference`, or a constant `initial` (rad) if there is none.
    pub fn reference_or(&self, initial: f64) -> Waveform {
        self.reference
            .clone()
            .unwrap_or(Waveform::Constant { value: initial })
    }
}
