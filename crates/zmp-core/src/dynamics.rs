//! Dynamics of the chain standing on a fixed, flat foot: `tau = M(q) q_ddot + b(q, q_dot)`.
//!
//! Not part of the controller tick: these serve closed-loop checks of the law (eq. 15), the
//! quasi-static analyses of the CLI, and users without a physics engine.
//!
//! By virtual work, the torque at joint `j` balances the inertial and gravity forces of the
//! links it carries, as a moment about that joint (our +y convention):
//!
//! ```text
//! tau_j = sum_{i >= j} [ I_i omega_dot_i + m_i ((c_i - o_j)_z x_ddot_i - (c_i - o_j)_x (z_ddot_i + g)) ]
//! ```
//!
//! with `c_i` the COM of link `i` and `o_j` the position of joint `j`. `M` is assembled column
//! by column from this with unit accelerations and no gravity or rates.

use crate::{Chain, ChainState, JointState, Real, Sagittal, forward_kinematics};
use nalgebra::{SMatrix, SVector};

fn torques_with_gravity<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    joints: &JointState<T, N>,
    gravity: T,
) -> [T; N] {
    torques_of_state(chain, &forward_kinematics(chain, joints), gravity)
}

/// The virtual-work sum of the module documentation for a computed kinematic `state`.
fn torques_of_state<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
    gravity: T,
) -> [T; N] {
    let mut tau = [T::zero(); N];
    for (j, (tau_j, joint)) in tau.iter_mut().zip(state.links.iter()).enumerate() {
        let o = joint.joint;
        *tau_j = chain.links.iter().zip(state.links.iter()).skip(j).fold(
            T::zero(),
            |acc, (link, body)| {
                let r = body.com - o;
                acc + link.inertia * body.pitch_acc
                    + link.mass * (r.z * body.com_acc.x - r.x * (body.com_acc.z + gravity))
            },
        );
    }
    tau
}

/// Inverse dynamics on a fixed foot: the joint torques (N m, about +y, joint 0 = ankle on the
/// shank) that produce the accelerations `joints.qdd` at angles `q` and rates `q_dot`.
pub fn inverse_dynamics<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    joints: &JointState<T, N>,
) -> [T; N] {
    torques_with_gravity(chain, joints, chain.gravity)
}

/// The joint-space mass matrix `M(q)` (kg m²) and the bias `b(q, q_dot)` (N m, Coriolis,
/// centrifugal and gravity torques) of `tau = M q_ddot + b`.
pub fn mass_matrix_and_bias<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    q: &[T; N],
    qd: &[T; N],
) -> (SMatrix<T, N, N>, SVector<T, N>) {
    let state = forward_kinematics(chain, &JointState::at_rest(*q).with_rates(*qd));
    mass_matrix_and_bias_at(chain, &state)
}

/// `M` and `b` of [`mass_matrix_and_bias`] from the kinematics `state` of angles and rates
/// with **zero accelerations** (one forward-kinematics pass, as the controller tick has it).
///
/// The velocity of link `i`'s COM due to joint `j <= i` is `q_dot_j (r_z, -r_x)` with
/// `r = c_i - o_j` (rotation about +y), and its pitch rate is `sum_{j <= i} q_dot_j`, so the
/// kinetic energy `sum_i (m_i |c_dot_i|² + I_i omega_i²) / 2` gives
///
/// ```text
/// M_jk = sum_{i >= max(j, k)} [ I_i + m_i (c_i - o_j) . (c_i - o_k) ]
/// ```
///
/// and the bias is the torque of the zero-acceleration state (the virtual-work sum with the
/// centripetal accelerations and gravity alone).
pub fn mass_matrix_and_bias_at<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
) -> (SMatrix<T, N, N>, SVector<T, N>) {
    let bias = SVector::from(torques_of_state(chain, state, chain.gravity));
    let mut mass = SMatrix::<T, N, N>::zeros();
    let bodies = chain.links.iter().zip(state.links.iter());
    for (i, (link, body)) in bodies.enumerate() {
        // Link i contributes to every (j, k) with j, k <= i.
        for (j, joint_j) in state.links.iter().enumerate().take(i + 1) {
            let rj = body.com - joint_j.joint;
            for (k, joint_k) in state.links.iter().enumerate().take(i + 1) {
                let rk = body.com - joint_k.joint;
                if let Some(m) = mass.get_mut((j, k)) {
                    *m += link.inertia + link.mass * (rj.x * rk.x + rj.z * rk.z);
                }
            }
        }
    }
    (mass, bias)
}

/// The rate of the linear momentum, `dP/dt = sum_i m_i c_ddot_i` (N; `(F_T, F_N - M g)` by
/// Newton, the foot still), at the kinematics `state` of angles and rates with zero
/// accelerations, under the joint accelerations `qdd` (rad/s²):
/// `c_ddot_i = a0_i + sum_{j <= i} qdd_j (r_z, -r_x)`, `r = c_i - o_j`, with `a0_i` the
/// centripetal acceleration in `state`. The sum of [`centripetal_momentum_rate`] and
/// [`driven_momentum_rate`].
pub fn linear_momentum_rate<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
    qdd: &[T; N],
) -> Sagittal<T> {
    centripetal_momentum_rate(chain, state) + driven_momentum_rate(chain, state, qdd)
}

/// The part of [`linear_momentum_rate`] that does not depend on the joint accelerations,
/// `sum_i m_i a0_i` (N), with `a0_i` the acceleration of link `i`'s COM in `state`
/// (centripetal for a state of zero joint accelerations).
pub fn centripetal_momentum_rate<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
) -> Sagittal<T> {
    chain
        .links
        .iter()
        .zip(state.links.iter())
        .fold(Sagittal::zeros(), |acc, (link, body)| {
            acc + body.com_acc * link.mass
        })
}

/// The part of [`linear_momentum_rate`] that the joint accelerations `qdd` (rad/s²) drive,
/// `sum_j J_j qdd_j` with the [`linear_momentum_jacobian`] `J` (N): linear in `qdd`.
pub fn driven_momentum_rate<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
    qdd: &[T; N],
) -> Sagittal<T> {
    linear_momentum_jacobian(chain, state)
        .iter()
        .zip(qdd.iter())
        .fold(Sagittal::zeros(), |acc, (jac, qdd_j)| acc + *jac * *qdd_j)
}

/// The Jacobian of the linear momentum with respect to the joint rates at the kinematics
/// `state`, kg m (per rad):
///
/// ```text
/// J_j = dP/d(q_dot_j) = sum_{i >= j} m_i (r_z, -r_x),    r = c_i - o_j
/// ```
///
/// since joint `j` moves the COM of every link `i >= j` at `q_dot_j (r_z, -r_x)` (rotation
/// about +y, [`crate::kinematics`]). So `P = sum_j J_j q_dot_j`, and the joint accelerations
/// drive `dP/dt` by `sum_j J_j q_ddot_j`.
pub fn linear_momentum_jacobian<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    state: &ChainState<T, N>,
) -> [Sagittal<T>; N] {
    let mut jac = [Sagittal::zeros(); N];
    for (j, (jac_j, joint)) in jac.iter_mut().zip(state.links.iter()).enumerate() {
        *jac_j = chain.links.iter().zip(state.links.iter()).skip(j).fold(
            Sagittal::zeros(),
            |acc, (link, body)| {
                let r = body.com - joint.joint;
                acc + Sagittal::new(r.z, -r.x) * link.mass
            },
        );
    }
    jac
}

/// Forward dynamics on a fixed foot: the joint accelerations (rad/s²) under joint torques
/// `tau` (N m). `None` if the mass matrix is not positive definite (a degenerate model).
pub fn forward_dynamics<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    q: &[T; N],
    qd: &[T; N],
    tau: &[T; N],
) -> Option<[T; N]> {
    let (mass, bias) = mass_matrix_and_bias(chain, q, qd);
    let rhs = SVector::from(*tau) - bias;
    let qdd = mass.cholesky()?.solve(&rhs);
    Some(qdd.into())
}

/// Mechanical energy of the chain (foot still), J: `sum_i (m_i |v_i|²/2 + I_i omega_i²/2 + m_i g z_i)`.
pub fn mechanical_energy<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    joints: &JointState<T, N>,
) -> T {
    let state = forward_kinematics(chain, joints);
    let half = T::lit(0.5);
    chain
        .links
        .iter()
        .zip(state.links.iter())
        .fold(T::zero(), |acc, (link, body)| {
            acc + half * link.mass * body.com_vel.norm_squared()
                + half * link.inertia * body.pitch_rate * body.pitch_rate
                + link.mass * chain.gravity * body.com.z
        })
}

/// One classical Runge–Kutta (RK4) step of length `dt` (s) of the chain on a fixed foot under
/// joint torques `tau` held constant (zero-order hold, as a motor driver applies them).
/// Returns the new `(q, q_dot)`, or `None` if the mass matrix became singular.
pub fn rk4_step<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    q: &[T; N],
    qd: &[T; N],
    tau: &[T; N],
    dt: T,
) -> Option<([T; N], [T; N])> {
    let q0 = SVector::from(*q);
    let v0 = SVector::from(*qd);
    let accel = |q: &SVector<T, N>, v: &SVector<T, N>| {
        forward_dynamics(chain, &(*q).into(), &(*v).into(), tau).map(SVector::from)
    };
    let half = T::lit(0.5) * dt;
    let a1 = accel(&q0, &v0)?;
    let (q2, v2) = (q0 + v0 * half, v0 + a1 * half);
    let a2 = accel(&q2, &v2)?;
    let (q3, v3) = (q0 + v2 * half, v0 + a2 * half);
    let a3 = accel(&q3, &v3)?;
    let (q4, v4) = (q0 + v3 * dt, v0 + a3 * dt);
    let a4 = accel(&q4, &v4)?;
    let sixth = dt / T::lit(6.0);
    let q1 = q0 + (v0 + v2 * T::lit(2.0) + v3 * T::lit(2.0) + v4) * sixth;
    let v1 = v0 + (a1 + a2 * T::lit(2.0) + a3 * T::lit(2.0) + a4) * sixth;
    Some((q1.into(), v1.into()))
}

/// What the sensors of a [`FixedFootRig`] would read right now, with the exact state beside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigReading<T, const N: usize> {
    /// Joint angles, rates and the accelerations the applied torques cause.
    pub joints: JointState<T, N>,
    /// The ground reaction `(F_T, F_N)`, N.
    pub reaction: crate::reaction::GroundReaction<T>,
    /// The ZMP from motion, m (`None` if the foot would lift off).
    pub zmp: Option<T>,
    /// Ideal corner forces for that reaction at the ZMP (N), by [`crate::cop::corner_forces_for`].
    pub corner_forces: [T; 4],
}

/// The chain on a fixed, flat foot under joint torques held between ticks: the analytic rig
/// on which closed-loop checks and the quick-start example run the controller without a
/// physics engine. Its sensors are ideal; the foot cannot tip (check the corner forces).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedFootRig<T, const N: usize> {
    /// The model.
    pub chain: Chain<T, N>,
    /// Joint angles, rad.
    pub q: [T; N],
    /// Joint rates, rad/s.
    pub qd: [T; N],
    /// Joint torques applied now (held until the next [`FixedFootRig::advance`]), N m.
    pub tau: [T; N],
}

impl<T: Real, const N: usize> FixedFootRig<T, N> {
    /// The rig at rest at angles `q`, no torques applied.
    pub fn at_rest(chain: Chain<T, N>, q: [T; N]) -> Self {
        Self {
            chain,
            q,
            qd: [T::zero(); N],
            tau: [T::zero(); N],
        }
    }

    /// The sensor readings under the torques applied now. `None` if the model is degenerate.
    pub fn read(&self) -> Option<RigReading<T, N>> {
        let qdd = forward_dynamics(&self.chain, &self.q, &self.qd, &self.tau)?;
        let joints = JointState {
            q: self.q,
            qd: self.qd,
            qdd,
        };
        let state = forward_kinematics(&self.chain, &joints);
        let reaction = crate::reaction::ground_reaction(&self.chain, &state);
        let zmp = crate::reaction::zmp_from_motion(&self.chain, &state);
        let corner_forces = match zmp {
            Some(p) => {
                crate::cop::corner_forces_for(&self.chain.foot, reaction.normal, p, T::zero())
            }
            None => [T::zero(); 4],
        };
        Some(RigReading {
            joints,
            reaction,
            zmp,
            corner_forces,
        })
    }

    /// Applies `tau` (N m) and integrates for `dt` (s) in `substeps` RK4 steps. Returns
    /// `false` (state unchanged) if the model is degenerate.
    pub fn advance(&mut self, tau: [T; N], dt: T, substeps: usize) -> bool {
        self.tau = tau;
        let h = dt / T::lit(substeps.max(1) as f64);
        let (mut q, mut qd) = (self.q, self.qd);
        for _ in 0..substeps.max(1) {
            match rk4_step(&self.chain, &q, &qd, &tau, h) {
                Some(next) => (q, qd) = next,
                None => return false,
            }
        }
        (self.q, self.qd) = (q, qd);
        true
    }
}
