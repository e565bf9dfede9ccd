//! The controller's configuration (settings resolved and back, the bounds validation keeps,
//! the messages), the `F_T` estimate (a first-order low-pass of `dP_x/dt`, kept, reset or
//! restored as documented), the unloaded threshold and the order of `TickOutput::values`.

use crate::common;
use common::{assert_close, f, leg, tol};
use zmp_core::{
    Calibration, ConfigError, ControllerConfig, ControllerSettings, CopReading, FilterState,
    JointState, MomentumController, Real, Status, TangentialForce, TickInput, TickOutput,
    cop::center_of_pressure, forward_kinematics, momentum,
};

fn input<T: Real>(qd0: f64) -> TickInput<T, 2> {
    TickInput {
        q: [T::lit(0.05), T::lit(-0.1)],
        qd: [T::lit(qd0), T::lit(-0.3)],
        corner_forces: [T::lit(3.0), T::lit(3.0), T::lit(2.0), T::lit(2.0)],
        k_ref: T::zero(),
        torques: [T::zero(); 2],
    }
}

/// `resolve` fills the two optional settings from the host (the ankle height for `phi1`, the
/// motor's limit), and `from_config` gives back settings that resolve to the same config.
fn settings_resolve_and_come_back<T: Real>() {
    let chain = leg::<T>();
    let dt = T::lit(0.002);
    let cal = Calibration {
        gain: [T::lit(1.1); 4],
        offset: [T::lit(0.2); 4],
    };
    let defaults = ControllerSettings::<T>::default().resolve(&chain.foot, dt, cal, T::lit(3.0));
    assert_eq!(defaults.phi1, chain.foot.ankle_height);
    assert_eq!(f(defaults.torque_limit), 3.0);
    assert_eq!((defaults.dt, defaults.calibration), (dt, cal));
    let given = ControllerSettings {
        gain: T::lit(4.0),
        phi1: Some(T::lit(0.07)),
        sole_margin: T::lit(0.01),
        torque_limit: Some(T::lit(1.5)),
        min_normal_force: T::lit(0.8),
        tangential_force: TangentialForce::Zero,
        posture: Some(zmp_core::PostureConfig {
            x_ref: T::lit(0.01),
            rate: Some(T::lit(2.0)),
        }),
        estimator: None,
        observer: Some(zmp_core::ObserverConfig { rate: None }),
        fault_detection: Some(zmp_core::FaultConfig::default()),
    };
    let config = given.resolve(&chain.foot, dt, cal, T::lit(3.0));
    assert_eq!(
        (config.phi1, config.torque_limit),
        (T::lit(0.07), T::lit(1.5))
    );
    assert_eq!(ControllerSettings::from_config(&config), given);
}

/// Each refusal has its own message.
fn config_errors_have_distinct_messages<T: Real>() {
    let all = [
        ConfigError::Model(zmp_core::ModelError::NonPositiveMass { link: 1 }),
        ConfigError::Gain,
        ConfigError::Phi1,
        ConfigError::SoleMargin,
        ConfigError::TorqueLimit,
        ConfigError::MinNormalForce,
        ConfigError::Posture,
        ConfigError::Estimator,
        ConfigError::Observer,
        ConfigError::ModelNeedsEstimator,
        ConfigError::FaultDetection,
        ConfigError::CornerPairs,
        ConfigError::Dt,
        ConfigError::Cutoff,
        ConfigError::Calibration,
    ];
    let messages: Vec<String> = all.iter().map(ToString::to_string).collect();
    for (i, m) in messages.iter().enumerate() {
        assert!(m.len() > 10, "{m:?}");
        assert!(!messages[..i].contains(m), "{m:?} twice");
    }
    assert!(messages[0].starts_with("model: "));
    let _ = T::zero();
}

/// The estimator's friction table of `c`, turning the estimator and the table on.
fn with_friction<T: Real>(c: &mut ControllerConfig<T>) -> &mut zmp_core::JointFriction<T> {
    c.estimator
        .get_or_insert_with(Default::default)
        .friction
        .get_or_insert_with(Default::default)
}

/// The bounds of each setting: the documented boundary value is accepted, the one beyond
/// refused with the setting's error.
fn validation_keeps_the_documented_bounds<T: Real>() {
    type Setter<T> = fn(&mut ControllerConfig<T>, T);
    /// A setter, the values it must accept, those it must refuse, and the error.
    type Bounds<'a, T> = (Setter<T>, &'a [f64], &'a [f64], ConfigError);
    let chain = leg::<T>();
    let good = ControllerConfig::for_chain(&chain);
    let room = f(chain.foot.sole.length()) * 0.5;
    // (setter, accepted values, refused values, error)
    let (inside, at_room) = ([0.0, room * 0.999], [-1e-6, room]);
    let cases: [Bounds<T>; 6] = [
        (|c, x| c.gain = x, &[0.0, 1e6], &[-1e-6], ConfigError::Gain),
        (
            |c, x| c.sole_margin = x,
            &inside,
            &at_room,
            ConfigError::SoleMargin,
        ),
        (
            |c, x| c.torque_limit = x,
            &[1e-6],
            &[0.0, -1.0],
            ConfigError::TorqueLimit,
        ),
        (
            |c, x| c.min_normal_force = x,
            &[1e-6],
            &[0.0, -1.0],
            ConfigError::MinNormalForce,
        ),
        (|c, x| c.dt = x, &[1e-6], &[0.0, -1e-3], ConfigError::Dt),
        (
            |c, x| c.tangential_force = TangentialForce::MomentumDerivative { cutoff: x },
            &[1e-3],
            &[0.0, -30.0],
            ConfigError::Cutoff,
        ),
    ];
    for (set, accepted, refused, err) in cases {
        for &x in accepted {
            let mut c = good;
            set(&mut c, T::lit(x));
            assert!(MomentumController::new(chain, c).is_ok(), "{x} for {err:?}");
        }
        for &x in refused {
            let mut c = good;
            set(&mut c, T::lit(x));
            assert_eq!(MomentumController::new(chain, c).unwrap_err(), err, "{x}");
        }
    }
    // The estimator's joint friction: coefficients >= 0 and finite, the stiction rate > 0.
    let friction: [(Setter<T>, &[f64], &[f64]); 3] = [
        (
            |c, x| with_friction(c).coulomb[1] = x,
            &[0.0, 1.0],
            &[-1e-6, f64::NAN],
        ),
        (
            |c, x| with_friction(c).viscous[5] = x,
            &[0.0, 1.0],
            &[-1e-6, f64::INFINITY],
        ),
        (
            |c, x| with_friction(c).stiction_rate = x,
            &[1e-6],
            &[0.0, -1.0, f64::NAN],
        ),
    ];
    for (set, accepted, refused) in friction {
        for &x in accepted {
            let mut c = good;
            set(&mut c, T::lit(x));
            assert!(MomentumController::new(chain, c).is_ok(), "friction {x}");
        }
        for &x in refused {
            let mut c = good;
            set(&mut c, T::lit(x));
            let err = MomentumController::new(chain, c).unwrap_err();
            assert_eq!(err, ConfigError::Estimator, "friction {x}");
        }
    }
    let mut c = good;
    c.calibration.offset[3] = T::lit(f64::INFINITY);
    assert_eq!(
        MomentumController::new(chain, c).unwrap_err(),
        ConfigError::Calibration
    );
    assert!(!c.calibration.is_finite() && good.calibration.is_finite());
}

/// `F_T` is `dP_x/dt` through a first-order low-pass: with `P_x` growing by the same `dP`
/// each tick (the ankle rate ramped at fixed angles, `P_x` linear in the rates), the estimate
/// after `n` differences is `(dP/dt) (1 - (1 - a)^n)`, `a = w dt / (1 + w dt)`,
/// `w = 2 pi cutoff`. `P_x` is computed here from the kinematics, independently of the tick.
fn tangential_force_is_a_low_passed_momentum_derivative<T: Real>() {
    let chain = leg::<T>();
    let config = ControllerConfig::for_chain(&chain);
    let mut ctl = MomentumController::new(chain, config).unwrap();
    let p_x = |qd0: f64| {
        let i = input::<T>(qd0);
        let state = forward_kinematics(&chain, &JointState::at_rest(i.q).with_rates(i.qd));
        f(momentum::linear_momentum(&chain, &state).x)
    };
    let (dt, step) = (f(config.dt), 0.05);
    let rate = (p_x(step) - p_x(0.0)) / dt;
    assert!(rate.abs() > 1.0, "the ramp must be felt: {rate}");
    let w = 2.0 * std::f64::consts::PI * 30.0 * dt;
    let a = w / (1.0 + w);
    for n in 0..40 {
        let out = ctl.tick(&input::<T>(step * f64::from(n)));
        let want = rate * (1.0 - (1.0 - a).powi(n));
        assert_close(f(out.tangential_force), want, 1e3 * tol::<T>(), 1.0, "F_T");
    }
    // With the quasi-static source there is no estimate.
    let mut config = config;
    config.tangential_force = TangentialForce::Zero;
    let mut ctl = MomentumController::new(chain, config).unwrap();
    for n in 0..3 {
        let out = ctl.tick(&input::<T>(step * f64::from(n)));
        assert_eq!(f(out.tangential_force), 0.0);
        assert_eq!(ctl.filter_state().previous_momentum, None);
    }
}

/// `set_config` keeps the filter unless its source or the tick period changes; `reset` and a
/// poisoned state restore the power-up state.
fn the_filter_is_kept_reset_or_restored_as_documented<T: Real>() {
    let chain = leg::<T>();
    let good = ControllerConfig::for_chain(&chain);
    let fresh = MomentumController::new(chain, good).unwrap();
    let mut ctl = fresh;
    for n in 0..4 {
        ctl.tick(&input::<T>(0.1 * f64::from(n)));
    }
    let state = ctl.filter_state();
    assert!(state.previous_momentum.is_some() && f(state.tangential_force) != 0.0);
    let mut c = good;
    c.gain = T::lit(3.0);
    ctl.set_config(c).unwrap();
    assert_eq!(ctl.filter_state(), state, "a new gain keeps the filter");
    assert_eq!(ctl.config().gain, c.gain);
    for change in [
        |c: &mut ControllerConfig<T>| c.dt = T::lit(0.002),
        |c: &mut ControllerConfig<T>| {
            c.tangential_force = TangentialForce::MomentumDerivative {
                cutoff: T::lit(10.0),
            };
        },
    ] {
        let mut moved = ctl;
        let mut c = good;
        change(&mut c);
        moved.set_config(c).unwrap();
        assert_eq!(moved.filter_state(), fresh.filter_state(), "{c:?}");
    }
    let mut again = ctl;
    again.reset();
    assert_eq!(again.filter_state(), fresh.filter_state());
    let mut poisoned = ctl;
    poisoned.set_filter_state(FilterState {
        previous_momentum: Some(T::lit(f64::NAN)),
        tangential_force: T::one(),
        joint_estimate: None,
        observer_previous: None,
        disturbance: T::zero(),
    });
    assert_eq!(poisoned.filter_state(), fresh.filter_state());
    // The new rate is in force: P_x's difference is divided by the new dt.
    let mut c = good;
    c.dt = T::lit(0.002);
    c.tangential_force = TangentialForce::MomentumDerivative {
        cutoff: T::lit(1e30),
    };
    let mut slow = MomentumController::new(chain, good).unwrap();
    slow.set_config(c).unwrap();
    slow.tick(&input::<T>(0.0));
    let p0 = slow.filter_state().previous_momentum.unwrap();
    let out = slow.tick(&input::<T>(0.5));
    let p1 = slow.filter_state().previous_momentum.unwrap();
    assert_close(
        f(out.tangential_force),
        f(p1 - p0) / 0.002,
        1e-4,
        1.0,
        "F_T at the new dt",
    );
}

/// The foot is unloaded strictly below the minimum force: at the minimum itself it is loaded.
fn the_foot_is_loaded_from_the_minimum_force_on<T: Real>() {
    let chain = leg::<T>();
    let config = ControllerConfig::for_chain(&chain);
    let min = config.min_normal_force;
    let half = min * T::lit(0.5);
    let at = [half, half, T::zero(), T::zero()];
    assert!(matches!(
        center_of_pressure(&chain.foot, &at, min),
        CopReading::Loaded(_)
    ));
    let below = [half, half * T::lit(0.99), T::zero(), T::zero()];
    assert!(matches!(
        center_of_pressure(&chain.foot, &below, min),
        CopReading::Unloaded { .. }
    ));
    let mut ctl = MomentumController::new(chain, config).unwrap();
    let mut i = input::<T>(0.0);
    i.corner_forces = below;
    let out = ctl.tick(&i);
    assert_eq!(out.status, Status::UNLOADED);
    assert_eq!(out.normal_force, half + half * T::lit(0.99));
}

/// `values()` lists the fields in the order of `NAMES` (every addition on, so that each
/// output has a value).
fn values_follow_names<T: Real>() {
    let chain = leg::<T>();
    let config = ControllerConfig::for_chain(&chain).with_additions();
    let mut ctl = MomentumController::new(chain, config).unwrap();
    ctl.tick(&input::<T>(0.0));
    let out = ctl.tick(&input::<T>(0.3));
    let by_name = |name: &str| match name {
        "ankle_torque" => out.ankle_torque,
        "momentum" => out.momentum,
        "delta_prime_law" => out.delta_prime_law,
        "delta_prime" => out.delta_prime,
        "zmp_command" => out.zmp_command,
        "cop_x" => out.cop_x,
        "cop_y" => out.cop_y,
        "normal_force" => out.normal_force,
        "tangential_force" => out.tangential_force,
        "gravity_moment" => out.gravity_moment,
        "momentum_reference" => out.momentum_reference,
        "disturbance" => out.disturbance,
        other => panic!("unknown output {other}"),
    };
    for (name, value) in TickOutput::<T>::NAMES.iter().zip(out.values()) {
        assert_eq!(value, by_name(name), "{name}");
        assert!(
            f(value) != 0.0 || *name == "cop_y",
            "{name} is zero in {out:?}"
        );
    }
}

for_f32_f64!(
    settings_resolve_and_come_back,
    config_errors_have_distinct_messages,
    validation_keeps_the_documented_bounds,
    tangential_force_is_a_low_passed_momentum_derivative,
    the_filter_is_kept_reset_or_restored_as_documented,
    the_foot_is_loaded_from_the_minimum_force_on,
    values_follow_names,
);
