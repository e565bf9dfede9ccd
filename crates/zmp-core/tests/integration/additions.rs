//! The additions to the paper's law, each checked in closed loop on the fixed-foot dynamics
//! (`dynamics::FixedFootRig`, four RK4 substeps per 1 ms tick) against the physics it claims:
//!
//! - the posture loop returns the centre of mass to `x_ref` from an initial lean (and the
//!   paper's law alone does not);
//! - the estimator, fed a quantised encoder and the torques commanded, tracks the true `K`
//!   better than the differenced counts, and forgets a wrong start;
//! - the disturbance observer removes the steady error a known Coulomb torque in the ankle
//!   leaves (`~ friction / k` with the paper's law, Fig. 13), keeping a first-order rise;
//! - Kalata's steady-state gains equal the limit of the Kalman filter's Riccati recursion;
//! - `dynamics::linear_momentum_rate` is the time derivative of `momentum::linear_momentum`
//!   (central differences along an exact trajectory), and `mass_matrix_and_bias_at` is the
//!   inverse dynamics' `M` and `b` column by column.

use zmp_core::{
    ControllerConfig, EstimatorConfig, JointFriction, JointState, MomentumController,
    ObserverConfig, PostureConfig, TangentialForce, TickInput, dynamics,
    estimator::steady_state_gains, forward_kinematics, momentum, reference::DESKTOP_LEG,
};

const DT: f64 = 1e-3;
const SUBSTEPS: usize = 4;

/// A smooth 0.3 rad, 0.5 Hz knee swing by a PD servo (N m), faded in over 0.1 s.
fn knee_servo(t: f64, q: f64, qd: f64) -> f64 {
    use std::f64::consts::PI;
    let fade = if t < 0.1 {
        0.5 - 0.5 * (PI * t / 0.1).cos()
    } else {
        1.0
    };
    let w = 2.0 * PI * 0.5;
    let (q_ref, qd_ref) = (0.3 * fade * (w * t).sin(), 0.3 * fade * w * (w * t).cos());
    8.0 * (q_ref - q) + 0.3 * (qd_ref - qd)
}

/// What the encoders of a run give the controller.
#[derive(Clone, Copy)]
enum Encoders {
    /// The exact angles and rates.
    Exact,
    /// Angles in whole counts of `2 pi / counts` rad, rates by differencing them.
    Quantised(f64),
}

/// One tick of a run: `(t, K_true, K_estimate, x_com, ankle torque)`.
type TickRow = (f64, f64, f64, f64, f64);

/// One closed-loop run.
struct Run {
    ticks: Vec<TickRow>,
}

/// Runs the leg from `q0` for `seconds` with `config`, the knee swinging if `swing`, an ankle
/// Coulomb friction of `coulomb` N m (smoothed over 1 mrad/s), `K_ref(t)`.
fn run(
    config: ControllerConfig<f64>,
    q0: [f64; 2],
    seconds: f64,
    swing: bool,
    coulomb: f64,
    encoders: Encoders,
    k_ref: impl Fn(f64) -> f64,
) -> Run {
    let chain = DESKTOP_LEG;
    let mut ctl = MomentumController::new(chain, config).unwrap();
    let mut rig = dynamics::FixedFootRig::at_rest(chain, q0);
    let mut commanded = [0.0; 2];
    let mut previous_q: Option<[f64; 2]> = None;
    let mut ticks = Vec::new();
    for n in 0..(seconds / DT).round() as usize {
        let t = n as f64 * DT;
        let reading = rig.read().unwrap();
        assert!(
            reading.corner_forces.iter().all(|f| *f > 0.0),
            "tips at {t}"
        );
        let state = forward_kinematics(&chain, &reading.joints);
        let k_true = momentum::angular_momentum_psi(&chain, &state, config.phi1);
        let x_com = momentum::center_of_mass(&chain, &state).x;
        let (q, qd) = match encoders {
            Encoders::Exact => (rig.q, rig.qd),
            Encoders::Quantised(counts) => {
                let step = std::f64::consts::TAU / counts;
                let q = rig.q.map(|a| (a / step).floor() * step);
                let qd = match previous_q {
                    Some(p) => [(q[0] - p[0]) / DT, (q[1] - p[1]) / DT],
                    None => [0.0, 0.0],
                };
                previous_q = Some(q);
                (q, qd)
            }
        };
        let out = ctl.tick(&TickInput {
            q,
            qd,
            corner_forces: reading.corner_forces,
            k_ref: k_ref(t),
            torques: commanded,
        });
        assert!(out.status.law_applied(), "t = {t}: {:?}", out.status);
        ticks.push((t, k_true, out.momentum, x_com, out.ankle_torque));
        let knee = if swing {
            knee_servo(t, q[1], qd[1])
        } else {
            8.0 * (0.0 - q[1]) - 0.3 * qd[1]
        };
        commanded = [out.ankle_torque, knee];
        // The motor delivers the command less the dry friction of the ankle.
        let friction = coulomb * (rig.qd[0] / 1e-3).tanh();
        assert!(rig.advance([commanded[0] - friction, knee], DT, SUBSTEPS));
    }
    Run { ticks }
}

fn config() -> ControllerConfig<f64> {
    let mut c = ControllerConfig::for_chain(&DESKTOP_LEG);
    c.torque_limit = 10.0;
    c
}

/// From a lean of 0.03 rad at the ankle, the posture loop (rate k/4) brings the whole
/// centre of mass back over `x_ref = 0` within 1 mm in 4 s, without overshooting it by more
/// than 1 mm (critical damping); the paper's law alone leaves it where it was.
#[test]
fn posture_loop_returns_the_com_to_x_ref() {
    let mut with = config();
    with.posture = Some(PostureConfig::default());
    let lean = [0.03, 0.0];
    let a = run(with, lean, 4.0, false, 0.0, Encoders::Exact, |_| 0.0);
    let b = run(config(), lean, 4.0, false, 0.0, Encoders::Exact, |_| 0.0);
    let x0 = a.ticks[0].3;
    let end = |r: &Run| r.ticks.last().unwrap().3;
    let undershoot = a
        .ticks
        .iter()
        .map(|s| -s.3 * x0.signum())
        .fold(f64::MIN, f64::max);
    eprintln!(
        "x_com: start {:.2} mm; after 4 s {:.3} mm with the posture loop, {:.2} mm without; \
         largest overshoot {:.3} mm",
        x0 * 1e3,
        end(&a) * 1e3,
        end(&b) * 1e3,
        undershoot * 1e3
    );
    assert!(x0.abs() > 5e-3, "the lean must be visible: {x0}");
    assert!(end(&a).abs() < 1e-3, "posture loop: x_com {} m", end(&a));
    assert!(undershoot < 1e-3, "overshoot of x_ref {undershoot} m");
    assert!(
        (end(&b) - x0).abs() < 0.2 * x0.abs(),
        "paper law: {} vs {x0}",
        end(&b)
    );
}

/// On a 2^16-count encoder (coarse enough that the
/// differenced rates are mostly quantisation noise) the estimator's `K` is closer to the
/// true `K` than the differenced counts' by at least 3x RMS, and the ankle torque's
/// tick-to-tick jitter is at least 3x smaller.
#[test]
fn estimator_tracks_k_through_a_quantised_encoder() {
    let encoders = Encoders::Quantised(65536.0);
    let mut with = config();
    with.estimator = Some(EstimatorConfig {
        angle_noise: 2.8e-5,
        acceleration_noise: 1.0,
        friction: None,
    });
    with.tangential_force = TangentialForce::Model;
    let a = run(with, [0.0; 2], 3.0, true, 0.0, encoders, |_| 0.0);
    let b = run(config(), [0.0; 2], 3.0, true, 0.0, encoders, |_| 0.0);
    let rms = |r: &Run, f: &dyn Fn(&[TickRow], usize) -> f64| {
        let n = r.ticks.len() - 500;
        ((500..r.ticks.len())
            .map(|i| f(&r.ticks, i).powi(2))
            .sum::<f64>()
            / n as f64)
            .sqrt()
    };
    let k_err = |s: &[TickRow], i: usize| s[i].2 - s[i].1;
    let jitter = |s: &[TickRow], i: usize| s[i].4 - s[i - 1].4;
    let (ka, kb) = (rms(&a, &k_err), rms(&b, &k_err));
    let (ja, jb) = (rms(&a, &jitter), rms(&b, &jitter));
    eprintln!(
        "K estimate error RMS: estimator {ka:.3e}, differenced {kb:.3e} N m s; \
         torque jitter: {ja:.3e} vs {jb:.3e} N m"
    );
    assert!(3.0 * ka < kb, "K error {ka:e} vs {kb:e}");
    assert!(3.0 * ja < jb, "jitter {ja:e} vs {jb:e}");
}

/// The ankle's dry friction in the estimator's model: with 5 mN m of Coulomb friction in
/// the plant and the knee swinging (so the ankle moves both ways), the estimate of `K_Psi`
/// through a quantised encoder is at least twice as close to the truth with the friction
/// in the model as without.
#[test]
fn estimator_models_the_joint_friction() {
    let (encoders, coulomb) = (Encoders::Quantised(65536.0), 0.005);
    let estimator = |friction: Option<JointFriction<f64>>| {
        let mut c = config();
        c.estimator = Some(EstimatorConfig {
            angle_noise: 2.8e-5,
            acceleration_noise: 0.1,
            friction,
        });
        c.tangential_force = TangentialForce::Model;
        c
    };
    let mut known = JointFriction::default();
    known.coulomb[0] = coulomb;
    let k_error = |friction| {
        let r = run(
            estimator(friction),
            [0.0; 2],
            3.0,
            true,
            coulomb,
            encoders,
            |_| 0.0,
        );
        let late = &r.ticks[500..];
        (late.iter().map(|t| (t.2 - t.1).powi(2)).sum::<f64>() / late.len() as f64).sqrt()
    };
    let (ka, kb) = (k_error(Some(known)), k_error(None));
    eprintln!("K estimate error RMS: friction modelled {ka:.3e}, not {kb:.3e} N m s");
    assert!(2.0 * ka < kb, "K error {ka:e} vs {kb:e}");
}

/// Started with a rate 1 rad/s off at the ankle, the estimator's rate comes within 1% of
/// that error in 0.2 s (its velocity bandwidth is tens of Hz).
#[test]
fn estimator_forgets_a_wrong_start() {
    let chain = DESKTOP_LEG;
    let mut cfg = config();
    cfg.estimator = Some(EstimatorConfig::default());
    let mut ctl = MomentumController::new(chain, cfg).unwrap();
    let mut rig = dynamics::FixedFootRig::at_rest(chain, [0.0, 0.0]);
    let mut commanded = [0.0; 2];
    for n in 0..200 {
        let reading = rig.read().unwrap();
        let qd = if n == 0 { [1.0, 0.0] } else { rig.qd };
        let out = ctl.tick(&TickInput {
            q: rig.q,
            qd,
            corner_forces: reading.corner_forces,
            k_ref: 0.0,
            torques: commanded,
        });
        commanded = [out.ankle_torque, -8.0 * rig.q[1] - 0.3 * rig.qd[1]];
        assert!(rig.advance(commanded, DT, SUBSTEPS));
    }
    let estimate = ctl.filter_state().joint_estimate.unwrap();
    let err = (estimate.qd[0] - rig.qd[0]).abs();
    eprintln!("ankle rate error after 0.2 s: {err:.2e} rad/s (started 1 rad/s off)");
    assert!(err < 1e-2, "rate error {err}");
}

/// Fig. 13: with 5 mN m of ankle Coulomb friction and `k = 10 /s`, the paper's law ends a
/// step of `K_ref` to 0.005 N m s off by about friction / k; with the observer the steady
/// error is 10x below that, the overshoot under 5% of the step and the rise first order
/// (the error falls under e^-1 of the step between 0.8 and 1.25 time constants).
#[test]
fn observer_removes_the_coulomb_offset() {
    let (coulomb, gain, step) = (0.005, 10.0, 0.005);
    let k_ref = |t: f64| if t >= 0.2 { step } else { 0.0 };
    let mut with = config();
    with.observer = Some(ObserverConfig::default());
    let a = run(with, [0.0; 2], 2.0, false, coulomb, Encoders::Exact, k_ref);
    let b = run(
        config(),
        [0.0; 2],
        2.0,
        false,
        coulomb,
        Encoders::Exact,
        k_ref,
    );
    let steady = |r: &Run| {
        let tail = &r.ticks[1600..];
        tail.iter().map(|s| s.1 - step).sum::<f64>() / tail.len() as f64
    };
    let (sa, sb) = (steady(&a), steady(&b));
    let over = a.ticks.iter().map(|s| s.1 - step).fold(f64::MIN, f64::max) / step;
    let tau = a
        .ticks
        .iter()
        .find(|s| s.0 >= 0.2 && step - s.1 < step / std::f64::consts::E);
    let tau = tau.map_or(f64::INFINITY, |s| s.0 - 0.2) * gain;
    eprintln!(
        "steady error: paper law {sb:.3e}, observer {sa:.3e} N m s (friction / k = {:.1e}); \
         overshoot {:.2}%; e^-1 reached at {tau:.3} time constants",
        coulomb / gain,
        over * 100.0
    );
    assert!(
        sb.abs() > 0.5 * coulomb / gain,
        "the friction must show: {sb}"
    );
    assert!(sa.abs() < 0.1 * coulomb / gain, "observer: {sa}");
    assert!(over < 0.05, "overshoot {over}");
    assert!((0.8..1.25).contains(&tau), "rise {tau} time constants");
}

/// Kalata's closed form is the fixed point of the Kalman recursion for the discrete white
/// noise acceleration model: `P- = F P F' + Q`, `K = P- H' / (H P- H' + R)`,
/// `P = (I - K H) P-`, with `F = [1 T; 0 1]`, `Q = sigma_a² [T^4/4 T^3/2; T^3/2 T^2]`,
/// `H = [1 0]`, `R = sigma_q²`; the gains are `alpha = K_0`, `beta = T K_1`.
#[test]
fn steady_state_gains_are_the_riccati_limit() {
    for lambda in [1e-4_f64, 1e-2, 0.1, 1.0, 10.0] {
        let (t, sq) = (1e-3_f64, 1.0_f64);
        let sa = lambda * sq / (t * t);
        let mut p = [[1.0, 0.0], [0.0, 1.0]];
        let mut gains = (0.0, 0.0);
        for _ in 0..200_000 {
            let q = [
                [sa * sa * t.powi(4) / 4.0, sa * sa * t.powi(3) / 2.0],
                [sa * sa * t.powi(3) / 2.0, sa * sa * t * t],
            ];
            let m00 = p[0][0] + 2.0 * t * p[0][1] + t * t * p[1][1] + q[0][0];
            let m01 = p[0][1] + t * p[1][1] + q[0][1];
            let m11 = p[1][1] + q[1][1];
            let s = m00 + sq * sq;
            let (k0, k1) = (m00 / s, m01 / s);
            p = [
                [(1.0 - k0) * m00, (1.0 - k0) * m01],
                [m01 - k1 * m00, m11 - k1 * m01],
            ];
            gains = (k0, k1 * t);
        }
        let (alpha, beta) = steady_state_gains(lambda).unwrap();
        eprintln!(
            "Lambda {lambda}: alpha {alpha:.6} / {:.6}, beta {beta:.6} / {:.6}",
            gains.0, gains.1
        );
        assert!(
            (alpha - gains.0).abs() < 1e-6 * alpha.max(1e-3),
            "alpha at {lambda}"
        );
        assert!(
            (beta - gains.1).abs() < 1e-6 * beta.max(1e-6),
            "beta at {lambda}"
        );
    }
    assert!(steady_state_gains(0.0).is_none() && steady_state_gains(f64::NAN).is_none());
}

/// `dP/dt` of `linear_momentum_rate` against central differences of `linear_momentum` along
/// the exact trajectory `q(t) = q + t qd + t²/2 qdd`, at several states.
#[test]
fn linear_momentum_rate_is_the_derivative_of_the_momentum() {
    let chain = DESKTOP_LEG;
    for (q, qd, qdd) in [
        ([0.1, -0.3], [0.5, 1.0], [2.0, -3.0]),
        ([-0.4, 0.8], [-1.5, 0.2], [0.0, 5.0]),
        ([0.0, 0.0], [0.0, 0.0], [1.0, 1.0]),
    ] {
        let at = |h: f64| {
            let joints = JointState {
                q: [0, 1].map(|j| q[j] + h * qd[j] + 0.5 * h * h * qdd[j]),
                qd: [0, 1].map(|j| qd[j] + h * qdd[j]),
                qdd: [0.0; 2],
            };
            momentum::linear_momentum(&chain, &forward_kinematics(&chain, &joints))
        };
        let h = 1e-5;
        let fd = (at(h) - at(-h)) / (2.0 * h);
        let state = forward_kinematics(&chain, &JointState::at_rest(q).with_rates(qd));
        let rate = dynamics::linear_momentum_rate(&chain, &state, &qdd);
        let err = (rate.x - fd.x).hypot(rate.z - fd.z);
        assert!(err < 1e-6 * (1.0 + fd.x.hypot(fd.z)), "{rate:?} vs {fd:?}");
    }
}

/// `M` and `b` from one kinematics pass equal the inverse dynamics' torques: `b = tau(q, qd,
/// 0)` and column `k` of `M` is `tau(q, qd, e_k) - b`.
#[test]
fn mass_matrix_from_one_pass_is_the_inverse_dynamics() {
    let chain = DESKTOP_LEG;
    let (q, qd) = ([0.2, -0.7], [0.9, -1.3]);
    let state = forward_kinematics(&chain, &JointState::at_rest(q).with_rates(qd));
    let (mass, bias) = dynamics::mass_matrix_and_bias_at(&chain, &state);
    let tau = |qdd: [f64; 2]| dynamics::inverse_dynamics(&chain, &JointState { q, qd, qdd });
    let b = tau([0.0; 2]);
    for j in 0..2 {
        assert!((bias[j] - b[j]).abs() < 1e-12, "b[{j}]");
        for k in 0..2 {
            let mut e = [0.0; 2];
            e[k] = 1.0;
            let col = tau(e);
            assert!(
                (mass[(j, k)] - (col[j] - b[j])).abs() < 1e-12,
                "M[{j}][{k}]"
            );
        }
    }
    assert!((mass[(0, 1)] - mass[(1, 0)]).abs() < 1e-15, "M symmetric");
}
