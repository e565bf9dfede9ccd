//! Bad input to the controller tick: NaN, ±inf, ±MAX, huge, subnormal, negative and zero
//! values in every input position, alone and in every pair of positions (enumerated as PX4
//! does for setpoints). Every output must be finite, the torque within its limit, the flags
//! exactly the expected ones, and the torque the safe zero whenever the law could not be
//! applied. The enumeration runs for the paper's law and again with every addition on
//! (posture loop, estimator with `F_T` from its model, observer, fault detection), whose input also includes
//! the last hold's joint torques and whose state carries bad values from tick to tick.
//! (Arbitrary bit patterns everywhere, state and configuration included: `arbitrary_bits.rs`.)

use crate::common;
use common::{f, leg};
use zmp_core::{
    Chain, ConfigError, ControllerConfig, MomentumController, Real, Status, TickInput, TickOutput,
};

/// Cast to the precision under test, `f64::MAX` and `1e308` become infinite in f32 and
/// `1e-310` becomes zero; `f32::MAX` and the f32 subnormal `1e-40` stay what they are.
const SPECIAL: [f64; 15] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    -f64::MAX,
    -1e308,
    -3.402_823_466_385_288_6e38, // -f32::MAX
    -1e30,
    -1.0,
    0.0,
    1e-310,
    1e-40,
    1e30,
    3.402_823_466_385_288_6e38, // f32::MAX
    1e308,
    f64::MAX,
];
/// q0, q1, qd0, qd1, four corner forces, K_ref, two joint torques.
const POSITIONS: usize = 11;

fn nominal() -> [f64; POSITIONS] {
    [
        0.05, -0.1, 0.2, -0.3, 3.0, 3.0, 2.0, 2.0, 0.001, 0.01, -0.02,
    ]
}

fn input<T: Real>(v: &[f64; POSITIONS]) -> TickInput<T, 2> {
    let c = |i: usize| T::lit(v[i]);
    TickInput {
        q: [c(0), c(1)],
        qd: [c(2), c(3)],
        corner_forces: [c(4), c(5), c(6), c(7)],
        k_ref: c(8),
        torques: [c(9), c(10)],
    }
}

/// The flags the inputs call for, from the values as the precision `T` holds them: an
/// invalid flag per non-finite input, `OVERFLOW` for finite cell readings whose sum
/// overflows `T`, `UNLOADED` for a finite sum below the minimum. `true` if the law applies
/// (then only joint rates or a reference near `MAX` can still overflow).
fn expected_status<T: Real>(v: &[f64; POSITIONS], min_force: T, estimator: bool) -> (Status, bool) {
    let t: [T; POSITIONS] = v.map(T::lit);
    let mut s = Status::OK;
    if !t[0..4].iter().all(|x| x.is_finite()) {
        s.insert(Status::INVALID_JOINT);
    }
    let forces_finite = t[4..8].iter().all(|x| x.is_finite());
    // The identity calibration: the cells' sum in T, negative cells as zero.
    let total = t[4..8].iter().fold(T::zero(), |a, x| a + x.max(T::zero()));
    if !forces_finite {
        s.insert(Status::INVALID_FORCE);
    } else if !total.is_finite() {
        s.insert(Status::OVERFLOW);
    } else if total < min_force {
        s.insert(Status::UNLOADED);
    }
    if !t[8].is_finite() {
        s.insert(Status::INVALID_REFERENCE);
    }
    let law = s.is_ok();
    if estimator && !t[9..11].iter().all(|x| x.is_finite()) {
        s.insert(Status::INVALID_TORQUE);
    }
    (s, law)
}

fn all_finite<T: Real>(o: &TickOutput<T>) -> bool {
    o.values().iter().all(|v| v.is_finite())
}

fn check_one<T: Real>(
    ctl: &mut MomentumController<T, 2>,
    v: &[f64; POSITIONS],
    what: &str,
    last: &mut Option<TickOutput<T>>,
) {
    let cfg = *ctl.config();
    let out = ctl.tick(&input::<T>(v));
    let previous = last.replace(out);
    if out.status.contains(Status::INPUT_REPEATED) {
        // The same readings as the last tick (only K_ref or the torques differ): a dropped
        // tick, answered with the last output.
        let mut held = out;
        held.status.remove(Status::INPUT_REPEATED);
        let mut was = previous.expect("a repeated tick follows a tick");
        was.status.remove(Status::INPUT_REPEATED);
        assert_eq!(held, was, "{what}: a dropped tick repeats the last output");
        return;
    }
    assert!(all_finite(&out), "{what}: non-finite output {out:?}");
    assert!(
        out.ankle_torque.abs() <= cfg.torque_limit,
        "{what}: torque {:?}",
        out.ankle_torque
    );
    let (expected, law) = expected_status(v, cfg.min_normal_force, cfg.estimator.is_some());
    let mut got = out.status;
    got.remove(Status::CLAMPED | Status::SATURATED);
    // Fault detection (one of the additions) judges hostile readings as sensor faults too
    // (a huge angle is an impossible jump, a cell far from its partner implausible, a value
    // that rounds to the last one a repeated tick): its flags sit beside the invalid ones,
    // which stay exactly as expected.
    got.remove(Status::FAULTS);
    if law {
        // Only huge angles (their sum), rates, references or torques can still overflow: in
        // K_Psi, F_T, the estimator or the law.
        let huge = |i: usize| T::lit(v[i]).abs() >= T::lit(1e30);
        if ![0, 1, 2, 3, 8, 9, 10].into_iter().any(huge) {
            assert!(!got.contains(Status::OVERFLOW), "{what}: {:?}", out.status);
        }
        got.remove(Status::OVERFLOW);
    } else if !expected.contains(Status::OVERFLOW) {
        // The law is not applied anyway; the encoders may also overflow (rates near MAX).
        got.remove(Status::OVERFLOW);
    }
    assert_eq!(
        got, expected,
        "{what}: flags {:?}, expected {:?}",
        out.status, expected
    );
    if !out.status.law_applied() {
        assert_eq!(f(out.ankle_torque), 0.0, "{what}: the safe torque is zero");
        assert!(
            !out.status.intersects(Status::CLAMPED | Status::SATURATED),
            "{what}: no law, no clamp: {:?}",
            out.status
        );
    }
}

fn every_single_and_pair_of_bad_values<T: Real>() {
    let chain: Chain<T, 2> = leg::<T>();
    enumerate_bad_values(ControllerConfig::for_chain(&chain));
}

fn every_single_and_pair_of_bad_values_with_the_additions<T: Real>() {
    let chain: Chain<T, 2> = leg::<T>();
    enumerate_bad_values(ControllerConfig::for_chain(&chain).with_additions());
}

fn enumerate_bad_values<T: Real>(config: ControllerConfig<T>) {
    let chain: Chain<T, 2> = leg::<T>();
    let mut ctl = MomentumController::new(chain, config).unwrap();
    let base = nominal();
    let mut cases = 0;
    let mut last = None;
    for i in 0..POSITIONS {
        for a in SPECIAL {
            let mut v = base;
            v[i] = a;
            check_one(&mut ctl, &v, &format!("position {i} = {a}"), &mut last);
            cases += 1;
            for j in (i + 1)..POSITIONS {
                for b in SPECIAL {
                    let mut w = v;
                    w[j] = b;
                    check_one(
                        &mut ctl,
                        &w,
                        &format!("positions {i} = {a}, {j} = {b}"),
                        &mut last,
                    );
                    cases += 1;
                }
            }
        }
    }
    let n = SPECIAL.len();
    assert_eq!(
        cases,
        POSITIONS * n + POSITIONS * (POSITIONS - 1) / 2 * n * n
    );
}

/// After bad ticks, the controller gives exactly what a fresh one gives once the `F_T` filter
/// has seen the same valid history: nothing is poisoned.
fn recovers_after_bad_ticks<T: Real>() {
    let chain: Chain<T, 2> = leg::<T>();
    let mut config = ControllerConfig::for_chain(&chain);
    config.tangential_force = zmp_core::TangentialForce::Zero;
    let mut used = MomentumController::new(chain, config).unwrap();
    let mut fresh = used;
    let mut bad = nominal();
    bad[2] = f64::NAN;
    bad[5] = f64::INFINITY;
    for _ in 0..3 {
        used.tick(&input::<T>(&bad));
    }
    let good = input::<T>(&nominal());
    assert_eq!(used.tick(&good), fresh.tick(&good));
}

/// With the momentum-derivative estimate, an invalid encoder tick restarts the derivative
/// instead of differencing across the gap.
fn invalid_encoders_restart_the_derivative<T: Real>() {
    let chain: Chain<T, 2> = leg::<T>();
    let mut ctl = MomentumController::new(chain, ControllerConfig::for_chain(&chain)).unwrap();
    let mut v = nominal();
    ctl.tick(&input::<T>(&v));
    v[2] = f64::NAN;
    assert!(
        ctl.tick(&input::<T>(&v))
            .status
            .contains(Status::INVALID_JOINT)
    );
    v[2] = 5.0; // a jump in rate that differencing across the gap would turn into a spike
    let out = ctl.tick(&input::<T>(&v));
    assert!(out.status.law_applied());
    let first = f(out.tangential_force);
    let out2 = ctl.tick(&input::<T>(&v));
    assert_eq!(
        first, 0.0,
        "the first tick after the gap has no derivative yet"
    );
    assert_eq!(
        f(out2.tangential_force),
        0.0,
        "a constant rate has zero derivative"
    );
}

/// A running controller's filter state moves to a fresh controller, which then ticks exactly
/// as the original; a non-finite state resets the filter instead of poisoning it.
fn filter_state_moves_between_controllers<T: Real>() {
    let chain: Chain<T, 2> = leg::<T>();
    let mut original = MomentumController::new(chain, ControllerConfig::for_chain(&chain)).unwrap();
    let mut v = nominal();
    for n in 0..5 {
        v[2] = 0.2 + 0.1 * f64::from(n);
        original.tick(&input::<T>(&v));
    }
    let state = original.filter_state();
    assert!(state.previous_momentum.is_some() && f(state.tangential_force) != 0.0);
    let mut moved = MomentumController::new(chain, ControllerConfig::for_chain(&chain)).unwrap();
    moved.set_filter_state(state);
    v[2] = 0.9;
    assert_eq!(moved.tick(&input::<T>(&v)), original.tick(&input::<T>(&v)));
    let mut poisoned = state;
    poisoned.tangential_force = T::lit(f64::NAN);
    moved.set_filter_state(poisoned);
    let mut fresh = MomentumController::new(chain, ControllerConfig::for_chain(&chain)).unwrap();
    assert_eq!(moved.filter_state(), fresh.filter_state());
    assert_eq!(moved.tick(&input::<T>(&v)), fresh.tick(&input::<T>(&v)));
}

/// The largest finite value of `T`.
fn max<T: Real>() -> T {
    T::max_value().unwrap_or_else(T::one)
}

/// Finite readings that overflow on the way to `F_N` or the centre of pressure are refused
/// as an overflow (not as an invalid reading), with every field zero, and the next ordinary
/// tick is not affected.
fn overflowing_cells_are_flagged<T: Real>() {
    let chain: Chain<T, 2> = leg::<T>();
    let mut ctl = MomentumController::new(chain, ControllerConfig::for_chain(&chain)).unwrap();
    let mut v = input::<T>(&nominal());
    v.corner_forces = [max::<T>(), max::<T>(), T::one(), T::one()];
    let out = ctl.tick(&v);
    assert!(out.status.contains(Status::OVERFLOW), "{out:?}");
    assert!(!out.status.contains(Status::INVALID_FORCE), "{out:?}");
    assert_eq!(f(out.normal_force), 0.0);
    assert_eq!(f(out.ankle_torque), 0.0);
    let good = ctl.tick(&input::<T>(&nominal()));
    assert!(good.status.law_applied(), "{good:?}");

    // The sum is finite but a moment overflows: corners farther than MAX / 4 from the ankle.
    let mut foot = chain.foot;
    let far = max::<T>() * T::lit(0.5);
    for (i, c) in foot.corners.iter_mut().enumerate() {
        if i < 2 { c.x = -far } else { c.y = far }
    }
    let forces = [T::lit(4.0), T::zero(), T::lit(4.0), T::lit(4.0)];
    let reading = zmp_core::cop::center_of_pressure(&foot, &forces, T::lit(0.5));
    assert_eq!(reading, zmp_core::CopReading::Invalid, "x overflows");
    let forces = [T::zero(), T::zero(), T::lit(4.0), T::lit(4.0)];
    let reading = zmp_core::cop::center_of_pressure(&foot, &forces, T::lit(0.5));
    assert_eq!(reading, zmp_core::CopReading::Invalid, "y overflows");
    // The same cells with finite moments read normally.
    let reading = zmp_core::cop::center_of_pressure(&chain.foot, &forces, T::lit(0.5));
    assert_eq!(reading.loaded().map(|c| f(c.normal_force)), Some(8.0));
}

/// Encoder rates near MAX overflow `K_Psi` and `P_x`: flagged, zero, and the `F_T` filter
/// starts afresh, so the next ordinary tick applies the law (no difference across the gap).
fn overflowing_encoders_do_not_poison_the_filter<T: Real>() {
    let chain: Chain<T, 2> = leg::<T>();
    let mut ctl = MomentumController::new(chain, ControllerConfig::for_chain(&chain)).unwrap();
    let mut v = input::<T>(&nominal());
    v.qd = [max::<T>(), max::<T>()];
    let out = ctl.tick(&v);
    assert!(out.status.contains(Status::OVERFLOW), "{out:?}");
    assert!(!out.status.contains(Status::INVALID_JOINT), "{out:?}");
    assert_eq!([f(out.momentum), f(out.tangential_force)], [0.0, 0.0]);
    assert_eq!(ctl.filter_state().previous_momentum, None);
    let good = ctl.tick(&input::<T>(&nominal()));
    assert!(good.status.law_applied(), "{good:?}");
    assert_eq!(
        f(good.tangential_force),
        0.0,
        "no derivative across the gap"
    );
    // Angles whose sum overflows: the pitch is not finite, nor is anything of the pose.
    let mut v = input::<T>(&nominal());
    v.q = [max::<T>(), max::<T>()];
    let out = ctl.tick(&v);
    assert!(out.status.contains(Status::OVERFLOW), "{out:?}");
    assert_eq!([f(out.momentum), f(out.gravity_moment)], [0.0, 0.0]);
}

/// A valid configuration at the edge of the range still controls: a cut-off so high that
/// `w dt` overflows passes the difference quotient through (`a = 1`), it does not turn the
/// filter into NaN.
fn extreme_valid_configuration_still_controls<T: Real>() {
    let chain: Chain<T, 2> = leg::<T>();
    let mut config = ControllerConfig::for_chain(&chain);
    config.tangential_force = zmp_core::TangentialForce::MomentumDerivative { cutoff: max() };
    let mut ctl = MomentumController::new(chain, config).unwrap();
    let mut v = nominal();
    ctl.tick(&input::<T>(&v));
    let p0 = ctl.filter_state().previous_momentum.unwrap();
    v[2] += 0.5;
    let out = ctl.tick(&input::<T>(&v));
    assert!(out.status.law_applied(), "{out:?}");
    let p1 = ctl.filter_state().previous_momentum.unwrap();
    let raw = f((p1 - p0) / config.dt);
    common::assert_close(f(out.tangential_force), raw, 1e-5, 1.0, "F_T unfiltered");
    assert!(raw.abs() > 1.0);
}

fn bad_configuration_is_refused<T: Real>() {
    type Setter<T> = fn(&mut ControllerConfig<T>, T);
    let chain: Chain<T, 2> = leg::<T>();
    let good = ControllerConfig::for_chain(&chain);
    let nan = T::lit(f64::NAN);
    let cases: [(Setter<T>, ConfigError); 8] = [
        (|c, x| c.gain = x, ConfigError::Gain),
        (|c, x| c.phi1 = x, ConfigError::Phi1),
        (|c, x| c.sole_margin = x, ConfigError::SoleMargin),
        (|c, x| c.torque_limit = x, ConfigError::TorqueLimit),
        (|c, x| c.min_normal_force = x, ConfigError::MinNormalForce),
        (|c, x| c.dt = x, ConfigError::Dt),
        (
            |c, x| c.tangential_force = zmp_core::TangentialForce::MomentumDerivative { cutoff: x },
            ConfigError::Cutoff,
        ),
        (|c, x| c.calibration.gain[2] = x, ConfigError::Calibration),
    ];
    for (set, err) in cases {
        let mut c = good;
        set(&mut c, nan);
        assert_eq!(MomentumController::new(chain, c).unwrap_err(), err);
        let mut ctl = MomentumController::new(chain, good).unwrap();
        assert_eq!(ctl.set_config(c).unwrap_err(), err);
        assert_eq!(
            *ctl.config(),
            good,
            "a refused config leaves the old one in force"
        );
    }
    // A period so short that the tick rate 1/dt overflows (a subnormal).
    let mut c = good;
    c.dt = if common::is_f32::<T>() {
        T::lit(1e-45)
    } else {
        T::lit(5e-324)
    };
    assert!(c.dt > T::zero() && !(T::one() / c.dt).is_finite());
    assert_eq!(
        MomentumController::new(chain, c).unwrap_err(),
        ConfigError::Dt
    );
    let mut c = good;
    c.sole_margin = chain.foot.sole.length();
    assert_eq!(
        MomentumController::new(chain, c).unwrap_err(),
        ConfigError::SoleMargin
    );
    let mut broken = chain;
    broken.links[1].mass = T::lit(-1.0);
    assert_eq!(
        MomentumController::new(broken, good).unwrap_err(),
        ConfigError::Model(zmp_core::ModelError::NonPositiveMass { link: 2 })
    );
}

for_f32_f64!(
    every_single_and_pair_of_bad_values,
    every_single_and_pair_of_bad_values_with_the_additions,
    recovers_after_bad_ticks,
    invalid_encoders_restart_the_derivative,
    filter_state_moves_between_controllers,
    bad_configuration_is_refused,
    overflowing_cells_are_flagged,
    overflowing_encoders_do_not_poison_the_filter,
    extreme_valid_configuration_still_controls,
);
