//! Bad input to the controller tick: NaN, ±inf, huge, negative and zero values in every input
//! position, alone and in every pair of positions (enumerated as PX4 does for setpoints).
//! Every output must be finite, the torque within its limit, the flags exactly the expected
//! ones, and the torque the safe zero whenever the law could not be applied.

mod common;
use common::{f, leg};
use zmp_core::{
    Chain, ConfigError, ControllerConfig, MomentumController, Real, Status, TickInput, TickOutput,
};

const SPECIAL: [f64; 7] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    -1e30,
    -1.0,
    0.0,
    1e30,
];
/// q0, q1, qd0, qd1, four corner forces, K_ref.
const POSITIONS: usize = 9;

fn nominal() -> [f64; POSITIONS] {
    [0.05, -0.1, 0.2, -0.3, 3.0, 3.0, 2.0, 2.0, 0.001]
}

fn input<T: Real>(v: &[f64; POSITIONS]) -> TickInput<T, 2> {
    let c = |i: usize| T::lit(v[i]);
    TickInput {
        q: [c(0), c(1)],
        qd: [c(2), c(3)],
        corner_forces: [c(4), c(5), c(6), c(7)],
        k_ref: c(8),
    }
}

fn expected_status(v: &[f64; POSITIONS], min_force: f64) -> (Status, bool) {
    let mut s = Status::OK;
    if !v[0..4].iter().all(|x| x.is_finite()) {
        s.insert(Status::INVALID_JOINT);
    }
    let forces_finite = v[4..8].iter().all(|x| x.is_finite());
    if !forces_finite {
        s.insert(Status::INVALID_FORCE);
    } else if v[4..8].iter().map(|x| x.max(0.0)).sum::<f64>() < min_force {
        s.insert(Status::UNLOADED);
    }
    if !v[8].is_finite() {
        s.insert(Status::INVALID_REFERENCE);
    }
    (s, s.is_ok())
}

fn all_finite<T: Real>(o: &TickOutput<T>) -> bool {
    o.values().iter().all(|v| v.is_finite())
}

fn check_one<T: Real>(ctl: &mut MomentumController<T, 2>, v: &[f64; POSITIONS], what: &str) {
    let cfg = *ctl.config();
    let out = ctl.tick(&input::<T>(v));
    assert!(all_finite(&out), "{what}: non-finite output {out:?}");
    assert!(
        out.ankle_torque.abs() <= cfg.torque_limit,
        "{what}: torque {:?}",
        out.ankle_torque
    );
    let (expected, law) = expected_status(v, f(cfg.min_normal_force));
    let flags = Status::INVALID_JOINT
        | Status::INVALID_FORCE
        | Status::INVALID_REFERENCE
        | Status::UNLOADED;
    let got = Status::from_bits(out.status.bits() & flags.bits());
    assert_eq!(
        got, expected,
        "{what}: flags {:?}, expected {:?}",
        out.status, expected
    );
    if !law || out.status.contains(Status::OVERFLOW) {
        assert_eq!(f(out.ankle_torque), 0.0, "{what}: the safe torque is zero");
    }
}

fn every_single_and_pair_of_bad_values<T: Real>() {
    let chain: Chain<T, 2> = leg::<T>();
    let mut ctl = MomentumController::new(chain, ControllerConfig::for_chain(&chain)).unwrap();
    let base = nominal();
    let mut cases = 0;
    for i in 0..POSITIONS {
        for a in SPECIAL {
            let mut v = base;
            v[i] = a;
            check_one(&mut ctl, &v, &format!("position {i} = {a}"));
            cases += 1;
            for j in (i + 1)..POSITIONS {
                for b in SPECIAL {
                    let mut w = v;
                    w[j] = b;
                    check_one(&mut ctl, &w, &format!("positions {i} = {a}, {j} = {b}"));
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, POSITIONS * 7 + POSITIONS * (POSITIONS - 1) / 2 * 49);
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
    recovers_after_bad_ticks,
    invalid_encoders_restart_the_derivative,
    filter_state_moves_between_controllers,
    bad_configuration_is_refused,
);
