//! What a tick takes in and gives out.

use crate::{Real, Status};

/// The sensor readings and the reference of one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickInput<T, const N: usize> {
    /// Encoder joint angles, rad (joint 0 = ankle).
    pub q: [T; N],
    /// Encoder joint rates, rad/s.
    pub qd: [T; N],
    /// Raw readings of the four corner cells, in the order of the model's corners.
    pub corner_forces: [T; 4],
    /// Momentum reference `K_ref`, N m s (the user's; the posture loop, if on, adds to it).
    pub k_ref: T,
    /// The joint torques commanded over the hold that ends at this tick, N m, about +y
    /// (joint 0 the ankle: the torque this controller asked for last tick, or what the host
    /// actually applied). Only the [estimator](crate::estimator) reads them, to predict the
    /// motion through the chain's dynamics; zeros are fine without it.
    pub torques: [T; N],
}

/// What one tick computed. Every field is finite whatever the input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickOutput<T> {
    /// Ankle torque to command (on the shank, about +y), after saturation, N m.
    pub ankle_torque: T,
    /// Estimated `K_Psi` from the encoders, N m s (0 if the encoders are invalid).
    pub momentum: T,
    /// Point P from the law before clamping, `delta'_law`, m.
    pub delta_prime_law: T,
    /// Point P after clamping, `delta'`, m.
    pub delta_prime: T,
    /// The ZMP on the ground the commanded torque produces (after clamp and saturation), m.
    pub zmp_command: T,
    /// Measured centre of pressure x, m (0 when unloaded or invalid).
    pub cop_x: T,
    /// Measured centre of pressure y, m (0 when unloaded or invalid).
    pub cop_y: T,
    /// Measured total normal force `F_N`, N (0 when invalid).
    pub normal_force: T,
    /// Estimated tangential force `F_T`, N.
    pub tangential_force: T,
    /// Gravity moment `g sum_i m_i x_i`, N m.
    pub gravity_moment: T,
    /// The momentum reference the law followed, N m s: the input's `K_ref` plus the
    /// posture loop's term (0 when the reference or the encoders are invalid).
    pub momentum_reference: T,
    /// The disturbance observer's estimate of the unmodelled moment `d` in
    /// `dK/dt = G - F_N delta' + d`, N m (0 without the observer).
    pub disturbance: T,
    /// What happened.
    pub status: Status,
}

impl<T: Real> TickOutput<T> {
    /// The names of the numeric outputs, in the order of [`TickOutput::values`].
    pub const NAMES: [&'static str; 12] = [
        "ankle_torque",
        "momentum",
        "delta_prime_law",
        "delta_prime",
        "zmp_command",
        "cop_x",
        "cop_y",
        "normal_force",
        "tangential_force",
        "gravity_moment",
        "momentum_reference",
        "disturbance",
    ];

    /// Every numeric output, in the order of [`TickOutput::NAMES`] (the status apart).
    pub fn values(&self) -> [T; 12] {
        [
            self.ankle_torque,
            self.momentum,
            self.delta_prime_law,
            self.delta_prime,
            self.zmp_command,
            self.cop_x,
            self.cop_y,
            self.normal_force,
            self.tangential_force,
            self.gravity_moment,
            self.momentum_reference,
            self.disturbance,
        ]
    }

    pub(super) fn safe(status: Status) -> Self {
        let z = T::zero();
        Self {
            ankle_torque: z,
            momentum: z,
            delta_prime_law: z,
            delta_prime: z,
            zmp_command: z,
            cop_x: z,
            cop_y: z,
            normal_force: z,
            tangential_force: z,
            gravity_moment: z,
            momentum_reference: z,
            disturbance: z,
            status,
        }
    }
}
