//! The ZMP the controller reports against the ZMP its torque really produces, when the law's
//! ZMP is clamped onto the sole and when the torque saturates, with `phi1 != h` and a non-zero
//! `F_T` (where the clamp's shift `(phi1 - h) F_T / F_N` and the saturation's correction
//! `(raw - tau) / F_N` matter).
//!
//! Independent of the controller's algebra: the leg stands on a fixed foot
//! (`dynamics::FixedFootRig`), the ankle gets the tick's torque, and the ZMP comes from the
//! chain's Newton–Euler dynamics (`reaction::zmp_from_motion`: the point on the ground about
//! which the reaction has no moment, from the links' accelerations under that torque). The
//! controller is given the true reaction of that motion: the corner forces of the rig, and an
//! `F_T` filter state that makes its estimate the true `F_T`. Since the torque changes the
//! reaction, the torque is solved for the fixed point (secant steps: the reaction and, on each
//! branch of the law, the commanded torque are affine in it). There, the tick's `zmp_command` must be
//! the real ZMP, and a clamped, unsaturated tick's real ZMP must lie on the sole's edge less
//! the margin.

use crate::common;
use common::{assert_close, f, is_f32, leg};
use zmp_core::{
    ControllerConfig, FilterState, MomentumController, Real, Status, TangentialForce, TickInput,
    TickOutput, dynamics::FixedFootRig, forward_kinematics, momentum,
};

/// A moving leg with the ankle a given depth `phi1 - h` above `Psi` and the torque limit
/// `limit` (N m); `k_ref` (N m s) chooses how far the law's ZMP goes.
struct Case {
    phi1_below_ground: f64,
    limit: f64,
    k_ref: f64,
}

/// The tick at the fixed point of (torque -> true reaction -> tick -> torque), and the ZMP
/// from the chain's dynamics under that torque.
fn fixed_point<T: Real>(case: &Case) -> (TickOutput<T>, T, ControllerConfig<T>) {
    let chain = leg::<T>();
    let mut config = ControllerConfig::for_chain(&chain);
    config.phi1 = chain.foot.ankle_height + T::lit(case.phi1_below_ground);
    config.torque_limit = T::lit(case.limit);
    // A cut-off so high that w dt / (1 + w dt) rounds to 1: the filter passes the difference
    // quotient through unchanged, and the previous momentum below makes it the true F_T.
    config.tangential_force = TangentialForce::MomentumDerivative {
        cutoff: T::lit(1e30),
    };
    let mut rig = FixedFootRig::at_rest(chain, [T::lit(0.08), T::lit(-0.25)]);
    rig.qd = [T::lit(0.6), T::lit(-1.1)];
    let knee = T::lit(-0.3); // a knee torque that swings the upper link: F_T != 0
    let joints = forward_kinematics(
        &chain,
        &zmp_core::JointState::at_rest(rig.q).with_rates(rig.qd),
    );
    let momentum_x = momentum::linear_momentum(&chain, &joints).x;
    // The tick under the true reaction of the motion with ankle torque `tau`, and the ZMP of
    // that motion.
    let tick = |tau: T| {
        let mut rig = rig;
        rig.tau = [tau, knee];
        let reading = rig.read().expect("the leg's mass matrix is definite");
        let mut ctl = MomentumController::new(chain, config).expect("valid configuration");
        ctl.set_filter_state(FilterState {
            previous_momentum: Some(momentum_x - reading.reaction.tangential * config.dt),
            tangential_force: T::zero(),
            joint_estimate: None,
            observer_previous: None,
            disturbance: T::zero(),
        });
        let out = ctl.tick(&TickInput {
            q: rig.q,
            qd: rig.qd,
            corner_forces: reading.corner_forces,
            k_ref: T::lit(case.k_ref),
            torques: rig.tau,
        });
        (out, reading.zmp.expect("the foot is loaded"))
    };
    // The reaction is affine in `tau` (q_ddot is), and so is the commanded torque on each
    // branch (unclamped, clamped, saturated): secant steps find the fixed point.
    let residual = |tau: T| tick(tau).0.ankle_torque - tau;
    let (mut a, mut b) = (T::zero(), T::lit(0.1));
    let (mut ra, mut rb) = (residual(a), residual(b));
    for _ in 0..20 {
        if rb == T::zero() || rb == ra {
            break;
        }
        let next = b - rb * (b - a) / (rb - ra);
        (a, ra) = (b, rb);
        b = next;
        rb = residual(b);
    }
    let (out, zmp) = tick(b);
    // The fixed point: the torque the ZMP came from is the torque the tick commands.
    let tol = if is_f32::<T>() { 1e-5 } else { 1e-12 };
    assert_close(f(out.ankle_torque), f(b), tol, 0.1, "converged");
    (out, zmp, config)
}

fn check<T: Real>(case: &Case, expect: Status) -> TickOutput<T> {
    let (out, zmp, config) = fixed_point::<T>(case);
    assert_eq!(out.status, expect, "{out:?}");
    // The controller's estimate is the true reaction (up to rounding), F_T large enough for
    // the shift (phi1 - h) F_T / F_N to matter (several mm).
    let shift = case.phi1_below_ground * f(out.tangential_force) / f(out.normal_force);
    assert!(
        shift.abs() > 3e-3,
        "shift {shift}: the case does not test it"
    );
    let tol = if is_f32::<T>() { 2e-4 } else { 1e-9 };
    assert_close(
        f(out.zmp_command),
        f(zmp),
        tol,
        0.1,
        "zmp_command against the ZMP of the chain's dynamics",
    );
    let sole = leg::<T>().foot.sole;
    let (lo, hi) = (
        f(sole.heel + config.sole_margin),
        f(sole.toe - config.sole_margin),
    );
    if out.status.contains(Status::CLAMPED) && !out.status.contains(Status::SATURATED) {
        let edge = if f(zmp) < 0.03 { lo } else { hi };
        assert_close(f(zmp), edge, tol, 0.1, "a clamped ZMP is on the edge");
    }
    if out.status.contains(Status::SATURATED) {
        assert_eq!(f(out.ankle_torque).abs(), f(config.torque_limit));
    }
    out
}

/// The law asks for a ZMP beyond the toe, and beyond the heel: the torque puts the real ZMP
/// on the edge less the margin, not `2 (phi1 - h) F_T / F_N` away from it.
fn clamped_zmp_is_on_the_edge<T: Real>() {
    for depth in [0.1, -0.03] {
        for (k_ref, edge) in [(-0.3, 0.105), (0.3, -0.045)] {
            let case = Case {
                phi1_below_ground: depth,
                limit: 10.0,
                k_ref,
            };
            let out = check::<T>(&case, Status::CLAMPED);
            assert_close(f(out.zmp_command), edge, 1e-3, 0.1, "the edge");
        }
    }
}

/// A torque limit below what the law asks: the reported ZMP is the one the saturated
/// torque produces, `zmp + (raw - tau) / F_N` (the sign of the correction matters).
fn saturated_zmp_is_the_real_one<T: Real>() {
    for depth in [0.1, -0.03] {
        // Small excursions (saturated only) and large ones (clamped and saturated).
        for k_ref in [-0.02, 0.0, 0.02, -0.3, 0.3] {
            let case = Case {
                phi1_below_ground: depth,
                limit: 0.05,
                k_ref,
            };
            let (out, _, _) = fixed_point::<T>(&case);
            assert!(out.status.contains(Status::SATURATED), "{out:?}");
            check::<T>(&case, out.status);
        }
    }
}

/// Neither clamped nor saturated: the law's ZMP itself, with the shift either way.
fn unclamped_zmp_is_the_real_one<T: Real>() {
    for depth in [0.1, -0.03] {
        let case = Case {
            phi1_below_ground: depth,
            limit: 10.0,
            k_ref: 0.0,
        };
        check::<T>(&case, Status::OK);
    }
}

for_f32_f64!(
    clamped_zmp_is_on_the_edge,
    saturated_zmp_is_the_real_one,
    unclamped_zmp_is_the_real_one,
);
