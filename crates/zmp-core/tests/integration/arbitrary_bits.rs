//! The tick on arbitrary bit patterns: every input (angles, rates, cell readings, `K_ref`),
//! the filter state carried between ticks and the configuration are any `f32`/`f64` bits
//! (NaN, ±inf, ±MAX, subnormals, ...), mixed with special and ordinary values so that the law
//! also runs. Two ticks per case, so the `F_T` difference runs too. Every output must be
//! finite, the torque within its limit, and the status consistent: an invalid flag exactly
//! for the non-finite inputs, `OVERFLOW` whenever an output was substituted, the outputs
//! of the law zero whenever it was not applied, and the moment balance of the foot
//! (`tau = m_0 g x_0 - h F_T - F_N p` about the ankle, with `h`, not `phi1`) whenever it was.

use crate::common;
use common::{f, is_f32};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::cell::Cell;
use zmp_core::{
    Calibration, ControllerConfig, CopReading, EstimatorConfig, FaultConfig, FilterState,
    JointEstimate, JointFriction, JointState, MomentumController, ObserverConfig, PostureConfig,
    Real, Status, TangentialForce, TickInput, TickOutput, any::MAX_LINKS, cop::center_of_pressure,
    forward_kinematics, momentum, reference::DESKTOP_LEG,
};

/// Cases per precision (each two ticks); `PROPTEST_CASES` overrides.
const CASES: u32 = 3000;

/// One number of a case, turned into the precision under test by [`Value::get`].
#[derive(Clone, Copy, Debug)]
enum Value {
    /// Any bit pattern: the low 32 bits for f32, all 64 for f64.
    Bits(u64),
    /// A value given in f64 (rounded for f32: `1e308` becomes inf there).
    Num(f64),
}

impl Value {
    fn get<T: Real>(self) -> T {
        match self {
            Self::Bits(b) if is_f32::<T>() => T::lit(f64::from(f32::from_bits(b as u32))),
            Self::Bits(b) => T::lit(f64::from_bits(b)),
            Self::Num(x) => T::lit(x),
        }
    }
}

const SPECIAL: [f64; 13] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    -f64::MAX,
    1e308,
    3.402_823_466_385_288_6e38,
    -3.402_823_466_385_288_6e38,
    1e-40,
    -1e-310,
    0.0,
    -0.0,
    5e-324,
];

/// Any bits, a special value, or one near `nominal` (within `spread`).
fn value(nominal: f64, spread: f64) -> impl Strategy<Value = Value> + Clone {
    prop_oneof![
        2 => any::<u64>().prop_map(Value::Bits),
        1 => prop::sample::select(&SPECIAL[..]).prop_map(Value::Num),
        5 => (-spread..=spread).prop_map(move |d| Value::Num(nominal + d)),
    ]
}

/// Mostly the nominal value, sometimes anything.
fn setting(nominal: f64) -> impl Strategy<Value = Value> + Clone {
    prop_oneof![
        30 => Just(Value::Num(nominal)),
        1 => any::<u64>().prop_map(Value::Bits),
        1 => prop::sample::select(&SPECIAL[..]).prop_map(Value::Num),
    ]
}

/// q0, q1, qd0, qd1, four cells, K_ref, two joint torques.
fn tick_values() -> impl Strategy<Value = [Value; 11]> {
    (
        prop::array::uniform2(value(0.0, 0.6)),
        prop::array::uniform2(value(0.0, 3.0)),
        prop::array::uniform4(value(2.6, 3.0)),
        value(0.0, 0.05),
        prop::array::uniform2(value(0.0, 0.5)),
    )
        .prop_map(|(q, qd, c, k, t)| {
            [
                q[0], q[1], qd[0], qd[1], c[0], c[1], c[2], c[3], k, t[0], t[1],
            ]
        })
}

#[derive(Clone, Debug)]
struct Case {
    /// gain, phi1, margin, torque limit, min normal force, dt, cutoff.
    config: [Value; 7],
    zero_tangential: bool,
    calibration: [Value; 8],
    /// previous momentum (if `has_previous`), filtered F_T.
    state: [Value; 2],
    has_previous: bool,
    /// With every addition on: posture x_ref and rate, estimator angle and acceleration
    /// noise, observer rate (a rate of exactly `-1` stands for "not given"), the joints'
    /// Coulomb and viscous friction (both joints) and the stiction rate.
    additions: Option<[Value; 8]>,
    /// The additions' state: estimate q0, q1, qd0, qd1 (if `has_previous`), observer's last
    /// K and rate, disturbance.
    addition_state: [Value; 7],
    ticks: [[Value; 11]; 2],
}

fn case() -> impl Strategy<Value = Case> {
    (
        (
            setting(10.0),
            setting(0.04),
            setting(0.005),
            setting(2.0),
            setting(0.5),
            setting(0.001),
            setting(30.0),
        ),
        prop::bool::weighted(0.2),
        (
            prop::array::uniform4(setting(1.0)),
            prop::array::uniform4(setting(0.0)),
        ),
        prop::array::uniform2(value(0.0, 1.0)),
        any::<bool>(),
        prop::array::uniform2(tick_values()),
        prop::option::weighted(
            0.5,
            (
                setting(0.0),
                setting(2.5),
                setting(1e-5),
                setting(1.0),
                setting(40.0),
                setting(0.004),
                setting(0.0005),
                setting(0.01),
            )
                .prop_map(|a| [a.0, a.1, a.2, a.3, a.4, a.5, a.6, a.7]),
        ),
        (
            prop::array::uniform4(value(0.0, 1.0)),
            prop::array::uniform3(value(0.0, 0.1)),
        ),
    )
        .prop_map(
            |(c, zero_tangential, (g, o), state, has_previous, ticks, additions, (e, d))| Case {
                config: [c.0, c.1, c.2, c.3, c.4, c.5, c.6],
                zero_tangential,
                calibration: [g[0], g[1], g[2], g[3], o[0], o[1], o[2], o[3]],
                state,
                has_previous,
                additions,
                addition_state: [e[0], e[1], e[2], e[3], d[0], d[1], d[2]],
                ticks,
            },
        )
}

fn controller<T: Real>(case: &Case) -> Option<MomentumController<T, 2>> {
    let chain = DESKTOP_LEG.cast::<T>();
    let c = case.config.map(Value::get::<T>);
    let cal = case.calibration.map(Value::get::<T>);
    let config = ControllerConfig {
        gain: c[0],
        phi1: c[1],
        sole_margin: c[2],
        torque_limit: c[3],
        min_normal_force: c[4],
        dt: c[5],
        tangential_force: if case.zero_tangential {
            TangentialForce::Zero
        } else {
            TangentialForce::MomentumDerivative { cutoff: c[6] }
        },
        calibration: Calibration {
            gain: [cal[0], cal[1], cal[2], cal[3]],
            offset: [cal[4], cal[5], cal[6], cal[7]],
        },
        posture: None,
        estimator: None,
        observer: None,
        fault_detection: None,
    };
    let config = match case.additions {
        None => config,
        Some(a) => {
            let a = a.map(Value::get::<T>);
            ControllerConfig {
                posture: Some(PostureConfig {
                    x_ref: a[0],
                    rate: Some(a[1]),
                }),
                estimator: Some(EstimatorConfig {
                    angle_noise: a[2],
                    acceleration_noise: a[3],
                    friction: Some(JointFriction {
                        coulomb: [a[5]; MAX_LINKS],
                        viscous: [a[6]; MAX_LINKS],
                        stiction_rate: a[7],
                    }),
                }),
                observer: Some(ObserverConfig { rate: Some(a[4]) }),
                fault_detection: Some(FaultConfig::default()),
                tangential_force: if case.zero_tangential {
                    TangentialForce::Zero
                } else {
                    TangentialForce::Model
                },
                ..config
            }
        }
    };
    // A refused configuration is `bad_input.rs`'s business; here only the tick.
    let mut ctl = MomentumController::new(chain, config).ok()?;
    let e = case.addition_state.map(Value::get::<T>);
    ctl.set_filter_state(FilterState {
        previous_momentum: case.has_previous.then(|| case.state[0].get()),
        tangential_force: case.state[1].get(),
        joint_estimate: case.has_previous.then_some(JointEstimate {
            q: [e[0], e[1]],
            qd: [e[2], e[3]],
        }),
        observer_previous: case.has_previous.then_some((e[4], e[5])),
        disturbance: e[6],
    });
    Some(ctl)
}

fn finite<T: Real>(v: &[T]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Checks one tick's output against the rules of the module documentation.
fn check<T: Real>(
    ctl: &MomentumController<T, 2>,
    after: &MomentumController<T, 2>,
    input: &TickInput<T, 2>,
    out: &TickOutput<T>,
) {
    let chain = ctl.chain();
    let cfg = ctl.config();
    let s = out.status;
    assert!(finite(&out.values()), "non-finite output {out:?}");
    assert!(out.ankle_torque.abs() <= cfg.torque_limit, "{out:?}");

    // Invalid flags: exactly the non-finite inputs.
    let joints_ok = finite(&input.q) && finite(&input.qd);
    assert_eq!(s.contains(Status::INVALID_JOINT), !joints_ok, "{s:?}");
    assert_eq!(
        s.contains(Status::INVALID_FORCE),
        !finite(&input.corner_forces),
        "{s:?}"
    );
    assert_eq!(
        s.contains(Status::INVALID_REFERENCE),
        !input.k_ref.is_finite(),
        "{s:?}"
    );

    // The cells: the reading of `cop`, zero (and a flag) where there is none. (A flag of
    // fault detection means a cell or an encoder was not believed, or the last output was
    // repeated: then the outputs are checked for what holds whatever the readings.)
    let faults = s.intersects(Status::FAULTS);
    let calibrated = cfg.calibration.apply(&input.corner_forces);
    let reading = center_of_pressure(&chain.foot, &calibrated, cfg.min_normal_force);
    let z = T::zero();
    match reading {
        _ if faults => {}
        CopReading::Loaded(c) => {
            assert!(!s.contains(Status::UNLOADED));
            assert!(c.normal_force >= cfg.min_normal_force, "{c:?}");
            assert_eq!(
                (out.cop_x, out.cop_y, out.normal_force),
                (c.x, c.y, c.normal_force)
            );
        }
        CopReading::Unloaded { normal_force } => {
            assert!(s.contains(Status::UNLOADED), "{s:?}");
            assert!(normal_force.is_finite() && normal_force >= z);
            assert_eq!(
                (out.cop_x, out.cop_y, out.normal_force),
                (z, z, normal_force)
            );
        }
        CopReading::Invalid => {
            assert_eq!((out.cop_x, out.cop_y, out.normal_force), (z, z, z));
            // Invalid only for a reason: a non-finite reading (flagged above), or an
            // overflow of a calibrated cell or of the sum, flagged as such.
            if finite(&input.corner_forces) {
                let cells = calibrated.iter().zip(chain.foot.corners.iter());
                let (total, mx, my) = cells.fold((z, z, z), |(t, x, y), (f, c)| {
                    let f = f.max(z);
                    (t + f, x + f * c.x, y + f * c.y)
                });
                let overflow = !finite(&calibrated) || !finite(&[total, mx / total, my / total]);
                assert!(overflow, "Invalid for finite {calibrated:?}");
                assert!(s.contains(Status::OVERFLOW), "{s:?}");
            }
        }
    }

    // The estimator's flag: exactly the non-finite torques, when it is on.
    assert_eq!(
        s.contains(Status::INVALID_TORQUE),
        cfg.estimator.is_some() && !finite(&input.torques),
        "{s:?}"
    );

    // The encoder estimates: the honest value (of the encoders, or of the estimator's new
    // estimate), or zero with a flag.
    let estimate = after.filter_state().joint_estimate;
    let (q, qd) = match (cfg.estimator, estimate) {
        (Some(_), Some(e)) => (e.q, e.qd),
        _ => (input.q, input.qd),
    };
    if joints_ok && !faults {
        let state = forward_kinematics(chain, &JointState::at_rest(q).with_rates(qd));
        let honest = [
            (
                momentum::angular_momentum_psi(chain, &state, cfg.phi1),
                out.momentum,
            ),
            (momentum::gravity_moment(chain, &state), out.gravity_moment),
        ];
        for (want, got) in honest {
            if want.is_finite() {
                assert_eq!(f(got), f(want));
            } else {
                assert_eq!(f(got), 0.0);
                assert!(s.contains(Status::OVERFLOW), "{s:?}: {want:?} substituted");
            }
        }
    } else if !joints_ok {
        assert_eq!((out.momentum, out.gravity_moment), (z, z));
        assert_eq!(out.tangential_force, z);
    }
    if matches!(cfg.tangential_force, TangentialForce::Zero) {
        assert_eq!(out.tangential_force, z);
    }

    let law = [
        out.ankle_torque,
        out.delta_prime_law,
        out.delta_prime,
        out.zmp_command,
    ];
    if !s.law_applied() {
        assert_eq!(law.map(f), [0.0; 4], "{out:?}");
        assert!(!s.intersects(Status::CLAMPED | Status::SATURATED), "{s:?}");
        return;
    }
    let sole = &chain.foot.sole;
    let (lo, hi) = (sole.heel + cfg.sole_margin, sole.toe - cfg.sole_margin);
    if s.contains(Status::SATURATED) {
        assert_eq!(out.ankle_torque.abs(), cfg.torque_limit);
    } else {
        assert!(out.zmp_command >= lo && out.zmp_command <= hi, "{out:?}");
        if s.contains(Status::CLAMPED) {
            assert!(out.zmp_command == lo || out.zmp_command == hi, "{out:?}");
        }
    }
    // The moment balance of the still foot about the ankle, with the ZMP on the ground at
    // depth h: the torque puts the reaction through `zmp_command`.
    let (g, h) = (chain.gravity, chain.foot.ankle_height);
    let weight = chain.foot.mass * g * chain.foot.com.x;
    let tangential = h * out.tangential_force;
    let normal = out.normal_force * out.zmp_command;
    let residual = f(weight - tangential - normal - out.ankle_torque);
    let shift = (cfg.phi1 - h).abs() * out.tangential_force.abs();
    let scale = f(weight.abs()
        + (cfg.phi1.abs() + h.abs() + shift) * out.tangential_force.abs()
        + out.normal_force * (out.zmp_command.abs() + out.delta_prime.abs() + lo.abs() + hi.abs())
        + out.ankle_torque.abs());
    let eps = f(T::default_epsilon());
    assert!(
        residual.abs() <= 16.0 * eps * scale,
        "moment balance: residual {residual:e} (scale {scale:e}) in {out:?}"
    );
}

fn every_output_finite_for_any_bits<T: Real>() {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(CASES);
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    let (ran, law) = (Cell::new(0_u32), Cell::new(0_u32));
    runner
        .run(&case(), |case| {
            let Some(mut ctl) = controller::<T>(&case) else {
                return Ok(());
            };
            for values in case.ticks {
                let v = values.map(Value::get::<T>);
                let input = TickInput {
                    q: [v[0], v[1]],
                    qd: [v[2], v[3]],
                    corner_forces: [v[4], v[5], v[6], v[7]],
                    k_ref: v[8],
                    torques: [v[9], v[10]],
                };
                let before = ctl;
                let out = ctl.tick(&input);
                check(&before, &ctl, &input, &out);
                ran.set(ran.get() + 1);
                law.set(law.get() + u32::from(out.status.law_applied()));
            }
            Ok(())
        })
        .unwrap();
    // The mix must reach the law often enough to test it, and the configurations must not
    // all be refused.
    let (ran, law) = (ran.get(), law.get());
    std::println!("{ran} ticks of {cases} cases, the law applied in {law}");
    assert!(ran > cases, "{ran} ticks of {cases} cases");
    assert!(law * 20 > ran, "the law ran in only {law} of {ran} ticks");
}

for_f32_f64!(every_output_finite_for_any_bits);
