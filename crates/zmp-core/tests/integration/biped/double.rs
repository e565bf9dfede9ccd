//! Double support: the net CoP of the eight cells against its closed form, the split's
//! torques against eq. 5/6 per foot, one foot unloaded, clamp, saturation and bad input.

use proptest::prelude::*;
use zmp_core::ankle::{ankle_torque_for_point_p, zmp_for_ankle_torque};
use zmp_core::biped::{
    Biped, DoubleSupportConfig, DoubleSupportInput, NetCopReading, Side, double_support_law,
    net_center_of_pressure,
};
use zmp_core::cop::corner_forces_for;
use zmp_core::reaction::GroundReaction;
use zmp_core::{Foot, Status};

use super::models;
use crate::common::assert_close;

fn config() -> DoubleSupportConfig<f64> {
    DoubleSupportConfig {
        gain: 10.0,
        phi1: 0.04,
        sole_margin: 0.005,
        torque_limit: 5.0,
        min_normal_force: 1.0,
        min_foot_force: 0.5,
    }
}

fn feet(biped: &Biped<f64>) -> [&Foot<f64>; 2] {
    [&biped.legs[0].foot, &biped.legs[1].foot]
}

/// Cells that put `load` (N) at the local CoP `x` (m from the ankle) of each foot.
fn cells(biped: &Biped<f64>, load: [f64; 2], x: [f64; 2]) -> [[f64; 4]; 2] {
    let [l, r] = feet(biped);
    [
        corner_forces_for(l, load[0], x[0], 0.0),
        corner_forces_for(r, load[1], x[1], 0.0),
    ]
}

/// A plausible tick: the robot's weight split `share` on the left, each foot's CoP at `x`.
fn input(
    biped: &Biped<f64>,
    share: f64,
    x: [f64; 2],
    ankle_x: [f64; 2],
) -> DoubleSupportInput<f64> {
    let weight = biped.total_mass() * biped.gravity;
    DoubleSupportInput {
        momentum: 0.002,
        momentum_ref: 0.0,
        gravity_moment: weight * 0.02,
        tangential_force: 0.3,
        ankle_x,
        forces: cells(biped, [weight * share, weight * (1.0 - share)], x),
    }
}

/// Each foot's ZMP from its torque (eq. 5 solved, friction shared like the load), in the
/// common frame, weighted by load: the net ZMP the torques produce.
fn net_zmp_of(
    biped: &Biped<f64>,
    i: &DoubleSupportInput<f64>,
    tau: [f64; 2],
    share: [f64; 2],
    f_n: f64,
) -> f64 {
    let mut net = 0.0;
    for j in 0..2 {
        if share[j] > 0.0 {
            let r = GroundReaction {
                tangential: share[j] * i.tangential_force,
                normal: share[j] * f_n,
            };
            net += share[j]
                * (i.ankle_x[j] + zmp_for_ankle_torque(feet(biped)[j], biped.gravity, r, tau[j]));
        }
    }
    net
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The net CoP of eight cells is `sum_j F_j (a_j + p_j) / sum_j F_j` for loads `F_j` put
    /// at the local CoPs `p_j` (bilinear cells), with each foot's force returned.
    #[test]
    fn the_net_cop_is_the_load_weighted_mean(
        load in (0.0..20.0f64, 0.0..20.0f64),
        x in (-0.04..0.1f64, -0.04..0.1f64),
        ankle in (-0.1..0.1f64, -0.1..0.1f64),
        which in 0..2usize,
    ) {
        let biped = models()[which];
        let (load, x, ankle) = ([load.0, load.1], [x.0, x.1], [ankle.0, ankle.1]);
        let forces = cells(&biped, load, x);
        let total = load[0] + load[1];
        let reading = net_center_of_pressure(feet(&biped), ankle, &forces, 1.0);
        if total < 1.0 {
            let unloaded = matches!(reading, NetCopReading::Unloaded { .. });
            prop_assert!(unloaded, "{:?}", reading);
            return Ok(());
        }
        let NetCopReading::Loaded(net) = reading else { panic!("{reading:?}") };
        let expected = (load[0] * (ankle[0] + x[0]) + load[1] * (ankle[1] + x[1])) / total;
        assert_close(net.x, expected, 1e-12, 1.0, "net CoP");
        assert_close(net.normal_force, total, 1e-12, 1.0, "F_N");
        assert_close(net.foot_force[0], load[0], 1e-12, 1.0, "left F_N");
        assert_close(net.foot_force[1], load[1], 1e-12, 1.0, "right F_N");
    }

    /// Unclamped and unsaturated, the two torques reproduce the commanded net ZMP through
    /// eq. 5 per foot; the law's `delta'` is eq. 14; each torque is its foot's weight term
    /// less its share of the moment; and the split keeps one local CoP for both feet.
    #[test]
    fn the_split_realises_the_net_zmp(
        share in 0.05..0.95f64,
        x in (0.0..0.06f64, 0.0..0.06f64),
        ankle_w in -0.06..0.06f64,
        reference in prop::bool::ANY,
        which in 0..2usize,
    ) {
        let biped = models()[which];
        let reference = if reference { Side::Left } else { Side::Right };
        let mut ankle_x = [0.0; 2];
        ankle_x[reference.other().number()] = ankle_w;
        let i = input(&biped, share, [x.0, x.1], ankle_x);
        let c = config();
        let out = double_support_law(&biped, reference, &c, &i);
        prop_assert!(out.status.is_ok(), "{:?}", out.status);
        let f_n = out.normal_force;
        let law = (i.gravity_moment + c.gain * (i.momentum - i.momentum_ref)) / f_n;
        assert_close(out.delta_prime_law, law, 1e-12, 1.0, "delta'");
        let h_s = biped.leg(reference).foot.ankle_height;
        let wanted = law + (c.phi1 - h_s) * i.tangential_force / f_n;
        assert_close(out.zmp_command, wanted, 1e-12, 1.0, "commanded net ZMP");
        let produced = net_zmp_of(&biped, &i, out.ankle_torques, out.share, f_n);
        assert_close(produced, wanted, 1e-12, 1.0, "net ZMP from the torques (eq. 5)");
        assert_close(out.share[0] + out.share[1], 1.0, 1e-12, 1.0, "shares");
        assert_close(out.share[0], share, 1e-9, 1.0, "left share");
    }
}

/// With one foot unloaded the other takes everything: its torque is the single-foot eq. 6
/// through P (relative to its own ankle), and the unloaded foot's torque is 0.
#[test]
fn one_foot_unloaded_puts_all_on_the_other() {
    for biped in models() {
        for loaded in Side::BOTH {
            let mut ankle_x = [0.0; 2];
            ankle_x[loaded.other().number()] = 0.03;
            // The reference is the unloaded foot here: the frame does not matter.
            let reference = loaded.other();
            let share = if loaded == Side::Left { 1.0 } else { 0.0 };
            let i = input(&biped, share, [0.03, 0.03], ankle_x);
            let c = config();
            let out = double_support_law(&biped, reference, &c, &i);
            assert!(out.status.is_ok(), "{:?}", out.status);
            let (j, k) = (loaded.number(), loaded.other().number());
            assert_eq!(out.ankle_torques[k], 0.0);
            assert_eq!(out.share, {
                let mut s = [0.0; 2];
                s[j] = 1.0;
                s
            });
            let foot = &biped.leg(loaded).foot;
            let reaction = GroundReaction {
                tangential: i.tangential_force,
                normal: out.normal_force,
            };
            // delta' about the loaded ankle: the law's point P less its ankle's x, on the
            // reference's ground (both feet have the same h on the desktop biped; on the
            // lopsided one the reference ground is the other foot's).
            let h_s = biped.leg(reference).foot.ankle_height;
            let p = out.delta_prime_law + (c.phi1 - h_s) * i.tangential_force / out.normal_force;
            let local_delta = p
                - ankle_x[j]
                - (c.phi1 - foot.ankle_height) * i.tangential_force / out.normal_force;
            let single =
                ankle_torque_for_point_p(foot, biped.gravity, reaction, local_delta, c.phi1);
            assert_close(out.ankle_torques[j], single, 1e-12, 1.0, "eq. 6 through P");
        }
    }
}

/// A command beyond the toe is clamped so that both feet's CoPs sit at the toe less the
/// margin; a small torque limit saturates, and `zmp_command` is what the saturated torques
/// produce.
#[test]
fn clamp_and_saturation_are_flagged_and_consistent() {
    let biped = models()[0];
    let c = config();
    let mut i = input(&biped, 0.4, [0.03, 0.03], [0.0, 0.0]);
    i.momentum = 1.0;
    let out = double_support_law(&biped, Side::Left, &c, &i);
    assert!(out.status.contains(Status::CLAMPED), "{:?}", out.status);
    let toe = biped.legs[0].foot.sole.toe - c.sole_margin;
    assert_close(out.zmp_command, toe, 1e-12, 1.0, "clamped at the toe");
    let produced = net_zmp_of(&biped, &i, out.ankle_torques, out.share, out.normal_force);
    assert_close(produced, toe, 1e-12, 1.0, "produced");
    let small = DoubleSupportConfig {
        torque_limit: 0.2,
        ..c
    };
    let out = double_support_law(&biped, Side::Left, &small, &i);
    assert!(out.status.contains(Status::SATURATED), "{:?}", out.status);
    assert!(out.ankle_torques.iter().all(|t| t.abs() <= 0.2));
    let produced = net_zmp_of(&biped, &i, out.ankle_torques, out.share, out.normal_force);
    assert_close(out.zmp_command, produced, 1e-12, 1.0, "saturated ZMP");
}

/// Every input NaN or infinite in turn, and the robot in the air: finite outputs, zero
/// torques, the matching flag, no panic.
#[test]
fn bad_input_gives_zero_torque_and_a_flag() {
    let biped = models()[1];
    let c = config();
    let good = input(&biped, 0.5, [0.03, 0.03], [0.0, 0.01]);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut cases: Vec<(DoubleSupportInput<f64>, Status)> = Vec::new();
        let mut put = |edit: &dyn Fn(&mut DoubleSupportInput<f64>), flag| {
            let mut i = good;
            edit(&mut i);
            cases.push((i, flag));
        };
        put(&|i| i.momentum = bad, Status::INVALID_JOINT);
        put(&|i| i.gravity_moment = bad, Status::INVALID_JOINT);
        put(&|i| i.tangential_force = bad, Status::INVALID_JOINT);
        put(&|i| i.ankle_x[1] = bad, Status::INVALID_JOINT);
        put(&|i| i.momentum_ref = bad, Status::INVALID_REFERENCE);
        for foot in 0..2 {
            for k in 0..4 {
                put(&move |i| i.forces[foot][k] = bad, Status::INVALID_FORCE);
            }
        }
        put(&|i| i.forces = [[0.0; 4]; 2], Status::UNLOADED);
        put(&|i| i.forces = [[f64::MAX; 4]; 2], Status::OVERFLOW);
        for (i, flag) in cases {
            let out = double_support_law(&biped, Side::Left, &c, &i);
            assert!(
                out.status.contains(flag),
                "{bad}: {:?} lacks {flag:?}",
                out.status
            );
            assert_eq!(out.ankle_torques, [0.0, 0.0]);
            let values = [
                out.delta_prime_law,
                out.zmp_command,
                out.cop_x,
                out.normal_force,
            ];
            assert!(
                values.iter().chain(out.share.iter()).all(|v| v.is_finite()),
                "{out:?}"
            );
        }
    }
    // Both feet below the per-foot minimum while the total passes: unloaded, no division.
    let mut i = good;
    i.forces = cells(&biped, [0.6, 0.6], [0.03, 0.03]);
    let tight = DoubleSupportConfig {
        min_foot_force: 0.7,
        ..c
    };
    let out = double_support_law(&biped, Side::Left, &tight, &i);
    assert!(out.status.contains(Status::UNLOADED));
    // The configuration's checks.
    assert!(c.validate(&biped).is_ok());
    assert!(
        DoubleSupportConfig { gain: -1.0, ..c }
            .validate(&biped)
            .is_err()
    );
    assert!(
        DoubleSupportConfig {
            sole_margin: 0.09,
            ..c
        }
        .validate(&biped)
        .is_err()
    );
    assert!(
        DoubleSupportConfig {
            min_foot_force: f64::NAN,
            ..c
        }
        .validate(&biped)
        .is_err()
    );
}

/// The law's direction: `K > K_ref` (falling forward) moves the net ZMP toward the toe.
#[test]
fn falling_forward_moves_the_net_zmp_forward() {
    let biped = models()[0];
    let c = config();
    let mut i = input(&biped, 0.5, [0.03, 0.03], [0.0, 0.0]);
    i.momentum = 0.0;
    let still = double_support_law(&biped, Side::Left, &c, &i).zmp_command;
    i.momentum = 0.01;
    let forward = double_support_law(&biped, Side::Left, &c, &i).zmp_command;
    assert!(forward > still);
    assert_close(
        forward - still,
        c.gain * 0.01 / (biped.total_mass() * biped.gravity),
        1e-9,
        1.0,
        "dp",
    );
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        -30.0..30.0f64,
        any::<f64>(),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-f64::MAX),
        Just(0.0),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    /// Any inputs at all (NaN, infinities, the extremes, plausible values mixed): the law never
    /// panics, every output is finite and the torques stay within the limit.
    #[test]
    fn any_input_gives_finite_output(v in prop::collection::vec(value(), 14), left in any::<bool>()) {
        let biped = models()[usize::from(left)];
        let input = DoubleSupportInput {
            momentum: v[0],
            momentum_ref: v[1],
            gravity_moment: v[2],
            tangential_force: v[3],
            ankle_x: [v[4] * 0.01, v[5] * 0.01],
            forces: [[v[6], v[7], v[8], v[9]], [v[10], v[11], v[12], v[13]]],
        };
        let side = if left { Side::Left } else { Side::Right };
        let out = double_support_law(&biped, side, &config(), &input);
        let values = [out.delta_prime_law, out.zmp_command, out.cop_x, out.normal_force];
        prop_assert!(values.iter().chain(out.share.iter()).all(|x| x.is_finite()), "{:?}", out);
        prop_assert!(out.ankle_torques.iter().all(|t| t.abs() <= config().torque_limit));
    }
}
