//! Fuzz target `tick`: zmp-core's controller ([`AnyController`]) with an arbitrary chain of
//! 0 to 7 links (1 to 6 accepted), an arbitrary configuration and a sequence of arbitrary
//! operations (ticks with slices of any length, `set_config`, `set_filter_state`, `reset`),
//! in `f32` or `f64`.
//!
//! Every number is drawn around a nominal value (the desktop leg, the default settings, a
//! leg standing still): kept, replaced by a special value (NaN, ±inf, ±0, the extremes,
//! subnormals), scaled by a power of two, or replaced by arbitrary bits. A chain or a
//! configuration the constructor refuses ends the case (it must not panic); one it accepts
//! must be physical. Every tick must then satisfy `check_tick` (below): every output finite, the
//! torque within its limit, each status flag set exactly when its condition holds, the
//! safe output whenever the law is not applied, and the outputs consistent with eq. 6
//! (`tau = m_0 g x_0 - phi1 F_T - F_N delta'`) and the clamp of the ZMP into the sole.

use arbitrary::Unstructured;
use zmp_core::any::{AnyChain, AnyController, MAX_LINKS, array_from};
use zmp_core::reference::DESKTOP_LEG;
use zmp_core::{
    Calibration, ControllerConfig, EstimatorConfig, FaultConfig, FilterState, Foot, JointEstimate,
    JointFriction, Link, ObserverConfig, PostureConfig, Real, Sagittal, Sole, SolePoint, Status,
    TangentialForce, TickOutput,
};

/// A float type the target runs in: [`Real`], and widening to `f64` for the checks.
trait Float: Real + Into<f64> {}
impl Float for f32 {}
impl Float for f64 {}

/// The most operations of one case: a few ticks are enough to reach every state of the
/// filter, and short executions let libFuzzer try more cases per second.
const MAX_OPS: usize = 4;

/// Values that break arithmetic: NaN, infinities, zeros, extremes of both precisions,
/// subnormals, and magnitudes that overflow when squared.
const SPECIAL: [f64; 24] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    -f64::MIN_POSITIVE,
    5e-324,
    1e308,
    -1e308,
    1e200,
    -1e200,
    1e30,
    -1e30,
    1e-30,
    f32::MAX as f64,
    f32::MIN as f64,
    f32::MIN_POSITIVE as f64,
    1e-45,
    1.0,
    -1.0,
    1e20,
];

/// One number: `nominal` (for half the selector values, and when the data has run out), a
/// [`SPECIAL`] value, `±nominal 2^(e/4)`, or arbitrary bits.
fn real<T: Float>(u: &mut Unstructured<'_>, nominal: f64) -> T {
    let selector: u8 = u.arbitrary().unwrap_or(0);
    let x = match selector {
        0..=127 => nominal,
        128..=175 => SPECIAL[usize::from(selector - 128) % SPECIAL.len()],
        176..=223 => {
            let e: i8 = u.arbitrary().unwrap_or(0);
            let sign = if selector & 1 == 0 { 1.0 } else { -1.0 };
            sign * nominal * (f64::from(e) / 4.0).exp2()
        }
        _ if selector & 1 == 0 => f64::from_bits(u.arbitrary().unwrap_or(0)),
        _ => f64::from(f32::from_bits(u.arbitrary().unwrap_or(0))),
    };
    T::lit(x)
}

fn sagittal<T: Float>(u: &mut Unstructured<'_>, nominal: Sagittal<f64>) -> Sagittal<T> {
    Sagittal::new(real(u, nominal.x), real(u, nominal.z))
}

/// The desktop leg, its upper link repeated up to `n` links, every number drawn.
fn chain_parts<T: Float>(u: &mut Unstructured<'_>, n: usize) -> (T, Foot<T>, Vec<Link<T>>) {
    let nominal = &DESKTOP_LEG;
    let f = &nominal.foot;
    let s = &f.sole;
    let gravity = real(u, nominal.gravity);
    let foot = Foot {
        mass: real(u, f.mass),
        com: sagittal(u, f.com),
        ankle_height: real(u, f.ankle_height),
        sole: Sole {
            heel: real(u, s.heel),
            toe: real(u, s.toe),
            right: real(u, s.right),
            left: real(u, s.left),
        },
        corners: f
            .corners
            .map(|c| SolePoint::new(real(u, c.x), real(u, c.y))),
    };
    let links = (0..n)
        .map(|i| {
            let l = nominal.links[i.min(1)];
            Link {
                mass: real(u, l.mass),
                inertia: real(u, l.inertia),
                com: sagittal(u, l.com),
                joint: sagittal(u, l.joint),
            }
        })
        .collect();
    (gravity, foot, links)
}

/// A configuration around [`ControllerConfig::for_chain`]'s for a foot of ankle height `h`.
fn config<T: Float>(u: &mut Unstructured<'_>, h: f64) -> ControllerConfig<T> {
    let tangential_force = if u.arbitrary::<u8>().unwrap_or(0) % 4 == 3 {
        TangentialForce::Zero
    } else {
        TangentialForce::MomentumDerivative {
            cutoff: real(u, 30.0),
        }
    };
    let additions = u.arbitrary::<bool>().unwrap_or(false);
    let tangential_force = if additions && u.arbitrary::<bool>().unwrap_or(false) {
        TangentialForce::Model
    } else {
        tangential_force
    };
    ControllerConfig {
        posture: additions.then(|| PostureConfig {
            x_ref: real(u, 0.0),
            rate: Some(real(u, 2.5)),
        }),
        estimator: additions.then(|| EstimatorConfig {
            angle_noise: real(u, 1e-5),
            acceleration_noise: real(u, 1.0),
            friction: Some(JointFriction {
                coulomb: core::array::from_fn(|_| real(u, 0.004)),
                viscous: core::array::from_fn(|_| real(u, 5e-4)),
                stiction_rate: real(u, 0.01),
            }),
        }),
        observer: additions.then(|| ObserverConfig {
            rate: Some(real(u, 40.0)),
        }),
        fault_detection: additions.then(|| FaultConfig {
            cell_tolerance: real(u, 0.5),
            cell_relative: real(u, 0.2),
            stale_time: real(u, 0.015),
            clear_time: real(u, 0.02),
            max_angle_step: real(u, 1e-3),
            stale_motion: real(u, 3e-4),
            rate_cutoff: real(u, 100.0),
        }),
        gain: real(u, 10.0),
        phi1: real(u, h),
        sole_margin: real(u, 0.005),
        torque_limit: real(u, ControllerConfig::<f64>::DESKTOP_TORQUE_LIMIT),
        min_normal_force: real(u, 0.5),
        dt: real(u, ControllerConfig::<f64>::DESKTOP_DT),
        tangential_force,
        calibration: Calibration {
            gain: [0; 4].map(|_| real(u, 1.0)),
            offset: [0; 4].map(|_| real(u, 0.0)),
        },
    }
}

/// What [`AnyController::new`] and `set_config` may accept: every number finite and in its
/// documented range.
fn check_accepted<T: Float>(chain: &AnyChain<T>, cfg: &ControllerConfig<T>) {
    let v = |x: T| -> f64 { x.into() };
    let sole = chain.foot().sole;
    let cutoff_ok = match cfg.tangential_force {
        TangentialForce::Zero => true,
        TangentialForce::Model => cfg.estimator.is_some(),
        TangentialForce::MomentumDerivative { cutoff } => cutoff.is_finite() && v(cutoff) > 0.0,
    };
    let rate_ok = |r: Option<T>| r.is_none_or(|r| r.is_finite() && v(r) >= 0.0);
    let additions_ok = cfg
        .posture
        .is_none_or(|p| p.x_ref.is_finite() && rate_ok(p.rate))
        && cfg.estimator.is_none_or(|e| {
            e.angle_noise.is_finite()
                && v(e.angle_noise) > 0.0
                && e.acceleration_noise.is_finite()
                && v(e.acceleration_noise) > 0.0
        })
        && cfg.observer.is_none_or(|o| rate_ok(o.rate));
    let ok = cfg.gain.is_finite()
        && v(cfg.gain) >= 0.0
        && cfg.phi1.is_finite()
        && cfg.sole_margin.is_finite()
        && v(cfg.sole_margin) >= 0.0
        && v(cfg.sole_margin) < (v(sole.toe) - v(sole.heel)) / 2.0 * (1.0 + 1e-6)
        && cfg.torque_limit.is_finite()
        && v(cfg.torque_limit) > 0.0
        && cfg.min_normal_force.is_finite()
        && v(cfg.min_normal_force) > 0.0
        && cfg.dt.is_finite()
        && v(cfg.dt) > 0.0
        && cutoff_ok
        && additions_ok
        && cfg.calibration.is_finite();
    assert!(
        ok,
        "a configuration outside its ranges was accepted: {cfg:?}"
    );
}

/// The readings of one tick.
struct Reading<T> {
    q: Vec<T>,
    qd: Vec<T>,
    corner_forces: [T; 4],
    k_ref: T,
    torques: Vec<T>,
}

fn reading<T: Float>(u: &mut Unstructured<'_>, len: usize) -> Reading<T> {
    let q = (0..len)
        .map(|i| real(u, if i % 2 == 0 { 0.05 } else { -0.1 }))
        .collect();
    let qd = (0..len)
        .map(|i| real(u, if i % 2 == 0 { 0.2 } else { -0.3 }))
        .collect();
    let corner_forces = [3.0, 3.0, 2.0, 2.0].map(|f| real(u, f));
    let k_ref = real(u, 0.001);
    let torques = (0..len).map(|_| real(u, 0.01)).collect();
    Reading {
        q,
        qd,
        corner_forces,
        k_ref,
        torques,
    }
}

/// Runs the case in `data`; panics if a property is violated.
pub fn run(data: &[u8]) {
    let mut u = Unstructured::new(data);
    let head: u8 = u.arbitrary().unwrap_or(0);
    // 1 to 6 links for 7 of 8 values of the low bits, 0 or 7 (refused) otherwise.
    let n = match head & 7 {
        7 => usize::from((head >> 3) & 1) * (MAX_LINKS + 1),
        k => usize::from(k) % MAX_LINKS + 1,
    };
    if head & 0x80 == 0 {
        case::<f64>(&mut u, n);
    } else {
        case::<f32>(&mut u, n);
    }
}

fn case<T: Float>(u: &mut Unstructured<'_>, n: usize) {
    let (gravity, foot, links) = chain_parts::<T>(u, n);
    let chain = match AnyChain::new(gravity, foot, &links) {
        Ok(chain) => chain,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    assert!(
        (1..=MAX_LINKS).contains(&n),
        "a chain of {n} links was accepted"
    );
    assert_eq!(chain.n(), n);
    let h: f64 = chain.foot().ankle_height.into();
    let cfg = config::<T>(u, h);
    let mut ctl = match AnyController::new(chain, cfg) {
        Ok(ctl) => ctl,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    check_accepted(&chain, &cfg);
    for op in 0..MAX_OPS {
        if u.is_empty() {
            break;
        }
        match u.arbitrary::<u8>().unwrap_or(0) % 16 {
            0..=10 => {
                let r = reading(u, n);
                tick_and_check(&mut ctl, &r, op == 0);
            }
            11 => {
                let len = usize::from(u.arbitrary::<u8>().unwrap_or(0)) % (MAX_LINKS + 2);
                let r = reading(u, len);
                tick_and_check(&mut ctl, &r, op == 0);
            }
            12 | 13 => {
                let old = *ctl.config();
                let new = config::<T>(u, h);
                match ctl.set_config(new) {
                    Ok(()) => {
                        check_accepted(&chain, &new);
                        assert_eq!(*ctl.config(), new, "set_config did not take");
                    }
                    Err(_) => assert_eq!(*ctl.config(), old, "a refused set_config changed it"),
                }
            }
            14 => {
                let some = |u: &mut Unstructured<'_>| u.arbitrary::<bool>().unwrap_or(false);
                let previous_momentum = some(u).then(|| real(u, 0.0));
                let tangential_force = real(u, 0.0);
                let n = chain.n();
                // Entries past the chain's joints are zero in what the controller gives back.
                let joints = |u: &mut Unstructured<'_>| {
                    core::array::from_fn(|j| if j < n { real(u, 0.1) } else { T::zero() })
                };
                let joint_estimate = some(u).then(|| JointEstimate {
                    q: joints(u),
                    qd: joints(u),
                });
                let observer_previous = some(u).then(|| (real(u, 0.0), real(u, 0.0)));
                let state = FilterState {
                    previous_momentum,
                    tangential_force,
                    joint_estimate,
                    observer_previous,
                    disturbance: real(u, 0.0),
                };
                ctl.set_filter_state(state);
                let got = ctl.filter_state();
                let fin = |x: &[T]| x.iter().all(|v| v.is_finite());
                let finite = state.tangential_force.is_finite()
                    && state.previous_momentum.is_none_or(|p| p.is_finite())
                    && state.joint_estimate.is_none_or(|e| fin(&e.q) && fin(&e.qd))
                    && state.observer_previous.is_none_or(|(a, b)| fin(&[a, b]))
                    && state.disturbance.is_finite();
                if finite {
                    // The parts of an addition that is off are not kept.
                    let cfg = ctl.config();
                    let want = FilterState {
                        joint_estimate: state.joint_estimate.filter(|_| cfg.estimator.is_some()),
                        observer_previous: state
                            .observer_previous
                            .filter(|_| cfg.observer.is_some()),
                        disturbance: if cfg.observer.is_some() {
                            state.disturbance
                        } else {
                            T::zero()
                        },
                        ..state
                    };
                    assert_eq!(got, want, "set_filter_state did not take");
                } else {
                    assert!(
                        got.previous_momentum.is_none() && got.tangential_force == T::zero(),
                        "a non-finite filter state was kept: {got:?}"
                    );
                }
            }
            _ => ctl.reset(),
        }
    }
}

/// One tick, checked; with `repeat`, ticked twice from the same state (same bits expected).
fn tick_and_check<T: Float>(ctl: &mut AnyController<T>, r: &Reading<T>, repeat: bool) {
    let before = *ctl;
    let out = ctl.tick(&r.q, &r.qd, &r.torques, r.corner_forces, r.k_ref);
    let what = || {
        format!(
            "{n} links, q {:?}, qd {:?}, corner forces {:?}, k_ref {:?}, config {:?}, filter \
             {:?}, chain {:?}\n  -> {out:?}",
            r.q,
            r.qd,
            r.corner_forces,
            r.k_ref,
            before.config(),
            before.filter_state(),
            before.chain(),
            n = before.n(),
        )
    };
    check_tick(&before, r, &out, &what);
    if repeat {
        // The tick is a function of the state and the input: once more from the same state.
        let mut again = before;
        let out2 = again.tick(&r.q, &r.qd, &r.torques, r.corner_forces, r.k_ref);
        let bits = |o: &TickOutput<T>| o.values().map(Into::<f64>::into).map(f64::to_bits);
        assert!(
            bits(&out) == bits(&out2) && out.status == out2.status,
            "the same tick twice differs: {out2:?}\n{}",
            what()
        );
    }
    let state = ctl.filter_state();
    assert!(
        state.tangential_force.is_finite(),
        "filter state not finite: {state:?}\n{}",
        what()
    );
}

/// The properties of one tick's output `out` for the controller `ctl` as it was before the
/// tick and the reading `r`.
#[allow(clippy::too_many_lines)] // one list of properties, read top to bottom
fn check_tick<T: Float>(
    ctl: &AnyController<T>,
    r: &Reading<T>,
    out: &TickOutput<T>,
    what: &dyn Fn() -> String,
) {
    let v = |x: T| -> f64 { x.into() };
    let n = ctl.n();
    let cfg = ctl.config();
    let chain = ctl.chain();
    let foot = chain.foot();
    // Relative rounding, and the absolute rounding of subnormal results (16 of the smallest
    // subnormal numbers).
    let (eps, tiny) = if size_of::<T>() == 4 {
        (f64::from(f32::EPSILON), 16.0 * 1e-45)
    } else {
        (f64::EPSILON, 16.0 * 5e-324)
    };

    for (name, value) in TickOutput::<T>::NAMES.iter().zip(out.values()) {
        assert!(
            value.is_finite(),
            "output `{name}` is {value:?}\n{}",
            what()
        );
    }
    let s = out.status;
    let torques: [T; MAX_LINKS] = array_from(&r.torques);
    assert_eq!(
        s.contains(Status::INVALID_TORQUE),
        cfg.estimator.is_some() && !torques[..n].iter().all(|x| x.is_finite()),
        "INVALID_TORQUE\n{}",
        what()
    );

    // The flags of the inputs, computed here from the inputs alone.
    let q: [T; MAX_LINKS] = array_from(&r.q);
    let qd: [T; MAX_LINKS] = array_from(&r.qd);
    let joints_ok = q[..n].iter().chain(&qd[..n]).all(|x| x.is_finite());
    let flag = |f: Status| s.contains(f);
    assert_eq!(
        flag(Status::INVALID_JOINT),
        !joints_ok,
        "INVALID_JOINT\n{}",
        what()
    );
    assert_eq!(
        flag(Status::INVALID_REFERENCE),
        !r.k_ref.is_finite(),
        "INVALID_REFERENCE\n{}",
        what()
    );
    // The cells (controller module docs): a non-finite raw reading is INVALID_FORCE; finite
    // readings that the calibration, the sum F_N or the moments overflow are OVERFLOW; both
    // give F_N = 0 and no centre of pressure.
    let raw_ok = r.corner_forces.iter().all(|f| f.is_finite());
    assert_eq!(
        flag(Status::INVALID_FORCE),
        !raw_ok,
        "INVALID_FORCE (raw {:?})\n{}",
        r.corner_forces,
        what()
    );
    let cal = &cfg.calibration;
    let forces: [T; 4] =
        core::array::from_fn(|k| cal.gain[k] * (r.corner_forces[k] - cal.offset[k]));
    let (mut total, mut mx, mut my) = (T::zero(), T::zero(), T::zero());
    for (f, c) in forces.iter().zip(foot.corners.iter()) {
        let f = if *f < T::zero() { T::zero() } else { *f };
        total += f;
        mx += f * c.x;
        my += f * c.y;
    }
    let threshold = cfg
        .min_normal_force
        .max(T::lit(f64::from(f32::MIN_POSITIVE)));
    let summed = raw_ok && forces.iter().all(|f| f.is_finite()) && total.is_finite();
    let unloaded = summed && total < threshold;
    let sensor_overflow =
        raw_ok && !(summed && (unloaded || ((mx / total).is_finite() && (my / total).is_finite())));
    let forces_ok = raw_ok && !sensor_overflow;
    if sensor_overflow {
        assert!(
            flag(Status::OVERFLOW),
            "the cells overflowed (calibrated {forces:?}), yet no OVERFLOW\n{}",
            what()
        );
    }
    assert_eq!(
        flag(Status::UNLOADED),
        unloaded,
        "UNLOADED (total {total:?})\n{}",
        what()
    );
    let law = joints_ok && r.k_ref.is_finite() && forces_ok && !unloaded;
    if !law {
        assert!(
            !flag(Status::CLAMPED) && !flag(Status::SATURATED),
            "law not applied, yet {s:?}\n{}",
            what()
        );
    }
    assert_eq!(
        s.law_applied(),
        law && !flag(Status::OVERFLOW),
        "law_applied\n{}",
        what()
    );

    // What the inputs' flags imply for the outputs.
    if !joints_ok {
        assert!(
            out.momentum == T::zero()
                && out.gravity_moment == T::zero()
                && out.tangential_force == T::zero(),
            "invalid joints, yet momentum/gravity/F_T\n{}",
            what()
        );
    }
    if forces_ok {
        assert_eq!(out.normal_force, total, "normal force\n{}", what());
    } else {
        assert!(
            out.normal_force == T::zero(),
            "invalid or overflowing forces, yet F_N\n{}",
            what()
        );
    }
    if forces_ok && !unloaded {
        let xs = foot.corners.map(|c| v(c.x));
        let ys = foot.corners.map(|c| v(c.y));
        // Rounding: relative for normal numbers; each of the 4 products f c may also round by
        // half the smallest subnormal when it is subnormal (a total of ~1e-38 N in f32), which
        // the division by F_N scales up.
        let within = |p: f64, cs: [f64; 4]| {
            let (lo, hi) = cs
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
                    (a.min(*c), b.max(*c))
                });
            let tol = 8.0 * eps * (lo.abs() + hi.abs()) + tiny + tiny / v(total);
            p >= lo - tol && p <= hi + tol
        };
        assert!(
            within(v(out.cop_x), xs) && within(v(out.cop_y), ys),
            "centre of pressure outside the corners\n{}",
            what()
        );
    } else {
        assert!(
            out.cop_x == T::zero() && out.cop_y == T::zero(),
            "no centre of pressure, yet one given\n{}",
            what()
        );
    }

    // The torque and the law's outputs.
    let limit = v(cfg.torque_limit);
    let torque = v(out.ankle_torque);
    assert!(torque.abs() <= limit, "torque beyond its limit\n{}", what());
    if !s.law_applied() {
        assert!(
            out.ankle_torque == T::zero()
                && out.delta_prime_law == T::zero()
                && out.delta_prime == T::zero()
                && out.zmp_command == T::zero(),
            "law not applied, yet a command\n{}",
            what()
        );
        return;
    }
    if flag(Status::SATURATED) {
        assert!(
            torque.abs() == limit,
            "SATURATED below the limit\n{}",
            what()
        );
    }
    let sole = &foot.sole;
    let (lo, hi) = (sole.heel + cfg.sole_margin, sole.toe - cfg.sole_margin);
    // Eq. 6 through P: tau = m0 g x0 - phi1 F_T - F_N delta', each product in `T` as the
    // controller forms it (a subnormal intermediate is exact only in its own precision), the
    // sum in f64.
    let terms = [
        v(foot.mass * chain.gravity() * foot.com.x),
        -v(cfg.phi1 * out.tangential_force),
        -v(out.normal_force * out.delta_prime),
    ];
    let raw: f64 = terms.iter().sum();
    let scale: f64 = terms.iter().map(|t| t.abs()).sum();
    let tol = 16.0 * eps * scale + tiny;
    if flag(Status::SATURATED) {
        assert!(
            raw.abs() >= limit - tol - 16.0 * eps * limit,
            "SATURATED, yet eq. 6 gives {raw} within the limit\n{}",
            what()
        );
    } else {
        assert!(
            (raw - torque).abs() <= tol,
            "torque {torque} is not eq. 6's {raw}\n{}",
            what()
        );
        assert!(
            out.zmp_command >= lo && out.zmp_command <= hi,
            "commanded ZMP outside the sole less its margin [{lo:?}, {hi:?}]\n{}",
            what()
        );
        if flag(Status::CLAMPED) {
            assert!(
                out.zmp_command == lo || out.zmp_command == hi,
                "CLAMPED, yet the ZMP is not on an edge\n{}",
                what()
            );
        }
    }
    // delta' = p - shift with p the (clamped) ZMP, shift = (phi1 - h) F_T / F_N.
    let shift = v((cfg.phi1 - foot.ankle_height) * out.tangential_force / out.normal_force);
    let zmp_law = v(out.delta_prime_law) + shift;
    let tol = 16.0 * eps * (v(out.delta_prime_law).abs() + shift.abs() + v(lo).abs() + v(hi).abs())
        + tiny;
    if flag(Status::CLAMPED) {
        assert!(
            zmp_law <= v(lo) + tol || zmp_law >= v(hi) - tol,
            "CLAMPED, yet the law's ZMP {zmp_law} is inside the sole\n{}",
            what()
        );
    } else {
        assert!(
            zmp_law >= v(lo) - tol && zmp_law <= v(hi) + tol,
            "not CLAMPED, yet the law's ZMP {zmp_law} is outside the sole\n{}",
            what()
        );
        assert!(
            (v(out.delta_prime) - v(out.delta_prime_law)).abs() <= tol,
            "not CLAMPED, yet delta' != delta'_law\n{}",
            what()
        );
    }
}
