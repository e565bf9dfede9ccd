//! The ground reaction, its moments and the ZMP (`zmp_core::reaction`, paper eqs. 1–4, 11,
//! 12) on the asymmetric chain of `offset_chain`, against Newton–Euler written out from the
//! reference motion (positions and finite-difference accelerations); point P against the
//! geometry of the reaction's line of action; and the cases where no ZMP exists.

use crate::common;
use crate::offset_chain;
use common::{Trajectory, assert_close};
use offset_chain::{offset_chain, reference};
use zmp_core::{Sagittal, forward_kinematics, reaction};

/// Newton–Euler for the whole chain on a still foot, from the reference accelerations:
/// `F_T = sum m a_x`, `F_N = m_f g + sum m (a_z + g)`; the inertial moment about a point
/// `sum [I alpha + m ((z - pz) a_x - (x - px) a_z)]` (eq. 1a); the reaction's moment = that
/// minus gravity's `g sum m (x - px)` (foot included, eq. 1); the ankle moment is that about
/// the origin (eq. 2); and the ZMP of eqs. 3–4,
/// `p = [g m_f x_f + sum m x (a_z + g) - sum m (z + h) a_x - sum I alpha] / F_N`.
#[test]
fn reaction_and_zmp_of_an_offset_chain_match_newton_euler() {
    let chain = offset_chain();
    let (foot, g) = (chain.foot, chain.gravity);
    let h = foot.ankle_height;
    for seed in 0..12 {
        let traj = Trajectory::<3>::from_seed(900 + seed);
        let t = 0.17 * seed as f64;
        let state = forward_kinematics(&chain, &traj.at::<f64>(t));
        let bodies = reference(&chain, &traj, t);
        let links = || chain.links.iter().zip(bodies.iter());

        let ft: f64 = links().map(|(l, b)| l.mass * b.a[0]).sum();
        let fn_: f64 = foot.mass * g + links().map(|(l, b)| l.mass * (b.a[1] + g)).sum::<f64>();
        let r = reaction::ground_reaction(&chain, &state);
        assert_close(r.tangential, ft, 1e-6, 1.0, "F_T = sum m a_x");
        assert_close(r.normal, fn_, 1e-6, 1.0, "F_N = sum m (a_z + g)");

        let inertial = |px: f64, pz: f64| -> f64 {
            links()
                .map(|(l, b)| {
                    l.inertia * b.theta[2]
                        + l.mass * ((b.c[1] - pz) * b.a[0] - (b.c[0] - px) * b.a[1])
                })
                .sum()
        };
        let gravity = |px: f64| -> f64 {
            g * (foot.mass * (foot.com.x - px)
                + links().map(|(l, b)| l.mass * (b.c[0] - px)).sum::<f64>())
        };
        for (px, pz) in [(0.0, 0.0), (0.04, -h), (-0.09, 0.25), (0.15, -0.1)] {
            let o = Sagittal::new(px, pz);
            let mi = reaction::inertial_moment_about(&chain, &state, o);
            assert_close(mi, inertial(px, pz), 1e-6, 0.1, "inertial moment, eq. 1a");
            let m = reaction::reaction_moment_about(&chain, &state, o);
            let want = inertial(px, pz) - gravity(px);
            assert_close(m, want, 1e-6, 0.1, "reaction moment, eq. 1");
        }
        let ma = reaction::ankle_moment(&chain, &state);
        assert_close(ma, inertial(0.0, 0.0) - gravity(0.0), 1e-6, 0.1, "eq. 2");

        let numerator = g * foot.mass * foot.com.x
            + links()
                .map(|(l, b)| {
                    l.mass * b.c[0] * (b.a[1] + g)
                        - l.mass * (b.c[1] + h) * b.a[0]
                        - l.inertia * b.theta[2]
                })
                .sum::<f64>();
        let p = reaction::zmp_from_motion(&chain, &state).expect("the foot is loaded");
        assert_close(p, numerator / fn_, 1e-6, 0.01, "ZMP, eqs. 3-4");
    }
}

/// Point P (eq. 11) is where the reaction's line of action, through the ZMP `(p, -h)` with
/// direction `(F_T, F_N)`, crosses `z = -phi1`: the vector from the ZMP to `(delta', -phi1)`
/// is parallel to the force, `(delta' - p) F_N - (h - phi1) F_T = 0`; and [`zmp_of_point_p`]
/// inverts it. Reactions with `|F_T| / F_N` from 0.02 to 0.6 and both signs, so that a
/// multiplication for the division or a sum for a product cannot agree.
///
/// [`zmp_of_point_p`]: zmp_core::reaction::zmp_of_point_p
#[test]
fn point_p_is_on_the_line_of_action() {
    let h = 0.05;
    for (ft, fn_) in [(0.4, 20.0), (-3.0, 7.5), (6.0, 10.0), (-0.25, 2.0)] {
        let r = reaction::GroundReaction {
            tangential: ft,
            normal: fn_,
        };
        for zmp in [-0.03, 0.0, 0.06] {
            for phi1 in [0.0, 0.02, 0.11, 0.3] {
                let dp = reaction::point_p(zmp, r, phi1, h);
                let offset = (dp - zmp) * fn_ - (h - phi1) * ft;
                assert_close(offset, 0.0, 1e-12, 1.0, "P on the line of action");
                let back = reaction::zmp_of_point_p(dp, r, phi1, h);
                assert_close(back, zmp, 1e-12, 0.01, "zmp_of_point_p inverts point_p");
                let direct = reaction::zmp_of_point_p(zmp, r, phi1, h);
                let offset = (direct - zmp) * fn_ + (h - phi1) * ft;
                assert_close(offset, 0.0, 1e-12, 1.0, "ZMP of a P on the line");
            }
        }
    }
}

/// Eq. (12) with the ZMP and reaction as *given* values (not those of the motion): the
/// rate `g sum m x - p F_N + (phi1 - h) F_T` is linear in `p` with slope `-F_N` and in
/// `F_T` with slope `phi1 - h`, and equals `G - delta' F_N` through point P.
#[test]
fn momentum_rate_is_the_moment_of_the_external_forces() {
    let chain = offset_chain();
    let h = chain.foot.ankle_height;
    let traj = Trajectory::<3>::from_seed(77);
    let state = forward_kinematics(&chain, &traj.at::<f64>(0.4));
    let g_moment = zmp_core::momentum::gravity_moment(&chain, &state);
    for (ft, fn_) in [(1.5, 18.0), (-4.0, 30.0)] {
        let r = reaction::GroundReaction {
            tangential: ft,
            normal: fn_,
        };
        for p in [-0.04, 0.01, 0.09] {
            for phi1 in [0.0, 0.08, 0.2] {
                let rate = reaction::momentum_rate(&chain, &state, p, r, phi1);
                let want = g_moment - p * fn_ + (phi1 - h) * ft;
                assert_close(rate, want, 1e-12, 1.0, "eq. 12");
                let dp = reaction::point_p(p, r, phi1, h);
                assert_close(rate, g_moment - dp * fn_, 1e-12, 1.0, "eq. 12 via P");
            }
        }
    }
}

/// No ZMP exists when the normal force is not positive (the chain accelerates down faster
/// than gravity: the foot would lift off) or not finite; a positive finite one gives a ZMP.
#[test]
fn no_zmp_without_a_finite_positive_normal_force() {
    let chain = offset_chain();
    let traj = Trajectory::<3>::from_seed(5);
    let state = forward_kinematics(&chain, &traj.at::<f64>(0.2));
    let total: f64 = chain.foot.mass + chain.links.iter().map(|l| l.mass).sum::<f64>();
    // Give every link the same vertical COM acceleration `az`: F_N = M g + (M - m_f) az.
    let with_az = |az: f64| {
        let mut s = state;
        for b in &mut s.links {
            b.com_acc.z = az;
        }
        s
    };
    let above = total - chain.foot.mass;
    let lift = -total * chain.gravity / above;
    for (az, exists) in [
        (0.0, true),
        (lift * 0.99, true),
        (lift * 1.01, false),
        (lift * 1.5, false),
        (f64::INFINITY, false),
        (f64::NEG_INFINITY, false),
        (f64::NAN, false),
    ] {
        let s = with_az(az);
        let fn_ = reaction::ground_reaction(&chain, &s).normal;
        let zmp = reaction::zmp_from_motion(&chain, &s);
        assert_eq!(zmp.is_some(), exists, "a_z = {az}, F_N = {fn_}: {zmp:?}");
        if let Some(p) = zmp {
            assert!(p.is_finite(), "{p}");
        }
    }
}
