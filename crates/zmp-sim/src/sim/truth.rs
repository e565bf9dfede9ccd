//! The ground truth of a tick, from the physics state (never seen by the controller).
//!
//! - **Joints**: `q_j`, `qd_j` from the relative pose and rate of bodies `j` and `j + 1`
//!   about the parent's +y; `qdd_j = (qd_j - qd_j(before)) / dt` (rad, rad/s, rad/s²).
//! - **Contact**: each corner's normal force `f_k` (N, impulse / `dt`), `F_N = sum_k f_k`,
//!   CoP `= sum_k f_k (x_k, y_k) / F_N` in the foot frame (m).
//! - **Momentum** about `Psi`, fixed to the foot `phi1` below the ankle, over every body (the
//!   foot included): `K = sum_b [ (R I_b R^T w_b)_y + m_b ((c_b - Psi)_z v_x - (c_b - Psi)_x v_z) ]`
//!   (N m s, about +y).
//! - **COM** relative to the ankle (m); **`F_T`** `= sum_b m_b (v_x - v_x(before)) / dt` (N).
//! - **ZMP from motion**: zmp-core's `zmp_from_motion` (eqs. 3–4) on the links' states
//!   (mid-tick COM positions, mean velocities, accelerations over the tick, consistent with
//!   the contact impulses), dispatched over the link count with `any_n!`.

use rapier3d_f64::prelude::{Matrix, Vector};
use zmp_core::any::MAX_LINKS;
use zmp_core::reaction::zmp_from_motion;
use zmp_core::{BodyState, ChainState, Sagittal, any_n};

use super::Simulation;
use crate::sample::Sample;
use crate::world::pitch_of;

impl Simulation {
    /// Fills the ground truth of `s` from the physics state. `rates_before` are the joint
    /// rates and `velocities_before` the bodies' (linear velocity, pitch rate) before the
    /// step; without the latter (the initial sample) `F_T` and the ZMP from motion stay 0.
    pub(super) fn truth(
        &self,
        s: &mut Sample,
        rates_before: &[f64; MAX_LINKS],
        velocities_before: &[(Vector, f64)],
    ) {
        let dt = self.config.dt;
        let dof = self.motors.len();
        for (j, joint) in s.joints.iter_mut().enumerate().take(dof) {
            let (q, qd) = self.world.joint_state(j);
            joint.angle_true = q;
            joint.rate_true = qd;
            joint.acc_true = (qd - rates_before[j]) / dt;
        }

        let forces = self.world.corner_forces(dt);
        s.corner_force_true = forces;
        let total: f64 = forces.iter().sum();
        s.normal_force_true = total;
        if total > 0.0 {
            let corners = &self.model.corners;
            s.cop_x_true = forces
                .iter()
                .zip(corners)
                .map(|(f, c)| f * c.x)
                .sum::<f64>()
                / total;
            s.cop_y_true = forces
                .iter()
                .zip(corners)
                .map(|(f, c)| f * c.y)
                .sum::<f64>()
                / total;
        }
        // Body states: COM and K about Psi (fixed to the foot, phi1 below the ankle).
        let foot = self.world.body(0);
        let ankle = foot.position().translation;
        let foot_rot = *foot.rotation();
        s.foot_x = ankle.x;
        s.foot_z = ankle.z;
        s.foot_pitch = pitch_of(foot_rot);
        let psi = ankle + foot_rot * Vector::new(0.0, 0.0, -self.phi1);
        let (mut mass, mut moment, mut k) = (0.0, Vector::ZERO, 0.0);
        for (i, spec) in self.model.bodies.iter().enumerate() {
            let rb = self.world.body(i);
            let com = rb.center_of_mass();
            mass += spec.mass;
            moment += com * spec.mass;
            let r = Matrix::from_quat(*rb.rotation());
            let inertia = r * Matrix::from_cols_array_2d(&spec.inertia) * r.transpose();
            let spin = (inertia * rb.angvel()).y;
            let arm = com - psi;
            let v = rb.linvel();
            k += spin + spec.mass * (arm.z * v.x - arm.x * v.z);
        }
        let com = moment / mass - ankle;
        // ZMP from motion: zmp-core's `zmp_from_motion` on the true states of the links above
        // the foot, in world axes about the ankle: mid-tick COM positions, end-of-tick
        // velocities, accelerations over the tick (consistent with the contact impulses).
        let bodies = self.world.bodies.len();
        if velocities_before.len() == bodies {
            // The state of the link on body `i >= 1`, built straight into the chain's
            // fixed-size state (no allocation per tick).
            let link = |i: usize| {
                let rb = self.world.body(i);
                let (v0, w0) = velocities_before[i];
                let v = rb.linvel();
                let w = rb.angvel().y;
                let c = rb.center_of_mass() - 0.5 * dt * v - ankle;
                let planar = |x: Vector| Sagittal::new(x.x, x.z);
                BodyState {
                    joint: planar(rb.position().translation - ankle),
                    com: planar(c),
                    com_vel: planar(0.5 * (v + v0)),
                    com_acc: planar((v - v0) / dt),
                    pitch: pitch_of(*rb.rotation()),
                    pitch_rate: 0.5 * (w + w0),
                    pitch_acc: (w - w0) / dt,
                }
            };
            s.zmp_motion_true = any_n!(&self.chain, chain => {
                // One link per body above the foot (the fallback to the first is never taken).
                let state = ChainState {
                    links: core::array::from_fn(|i| link(if i + 1 < bodies { i + 1 } else { 1 })),
                };
                zmp_from_motion(chain, &state)
            })
            .unwrap_or(0.0);
            s.tangential_force_true = self
                .model
                .bodies
                .iter()
                .enumerate()
                .map(|(i, spec)| {
                    spec.mass * (self.world.body(i).linvel().x - velocities_before[i].0.x) / dt
                })
                .sum();
        }
        s.com_x_true = com.x;
        s.com_z_true = com.z;
        s.momentum_true = k;
    }
}
