//! The goals of the additions to the paper's law, on the rapier simulation of the built-in
//! scenarios (the same scenario and seed with and without them), each figure printed:
//!
//! 1. `long-stand` (600 s, default sensors, knee swinging, a tap every 30 s) does not fall
//!    with the posture loop, estimator and observer. On a soft foot (rapier's default
//!    contact softness, under which the foot creeps and tilts) the paper's law alone falls
//!    and the additions still stand.
//! 2. On `momentum-zero` with the default (noisy) sensors, the estimator (with the joints'
//!    declared friction in its model) brings the ankle torque's tick-to-tick jitter within 3x
//!    that of exact sensors (it is ~40x with the differenced encoders), the RMS error of its
//!    `K_Psi` within 5% of the peak `|K|`, and the RMS ZMP tracking error below the paper
//!    law's.
//! 3. With exact sensors and no friction, a `K_ref` step settles within 0.5% of the step
//!    for k = 5, 10, 20 /s with the observer, the fitted rate within 5% of k.
//! 4. `momentum-step` (ankle Coulomb friction 5 mN m, k = 10 /s, default sensors) ends within
//!    5e-5 N m s of `K_ref` with the additions (10x below friction / k), the fitted rate within
//!    10% of k and an overshoot under 5% of the step.

use zmp_core::{ControllerSettings, EstimatorConfig, ObserverConfig, TangentialForce};
use zmp_scenario::{Loaded, Options, Outcome, load, run};

/// Runs `loaded` with its controller settings replaced by `f` of them.
fn run_with(name: &str, f: impl Fn(&mut Loaded)) -> Outcome {
    let mut loaded = load(name).unwrap();
    f(&mut loaded);
    run(
        &loaded,
        &Options::default(),
        &mut zmp_scenario::runner::Unobserved,
    )
    .unwrap()
}

fn paper(s: &mut ControllerSettings<f64>) {
    *s = s.paper_law();
}

fn estimator_only(s: &mut ControllerSettings<f64>) {
    s.estimator = Some(EstimatorConfig::default());
    s.tangential_force = TangentialForce::Model;
}

/// rapier's own contact softness for a contact with a fixed body (60 Hz, damping ratio 10):
/// the soft foot the default `[sim.ground]` replaced.
fn soft_foot(l: &mut Loaded) {
    let ground = &mut l.scenario.sim.ground;
    (ground.contact_frequency, ground.contact_damping_ratio) = (60.0, 10.0);
}

#[test]
fn long_stand_stands_with_the_additions_and_falls_without_on_a_soft_foot() {
    // The three runs (1,350 s of simulated time) side by side, one core each while there are
    // cores: this test is most of `cargo test --workspace`'s wall time.
    let (with, soft_with, soft_without) = std::thread::scope(|s| {
        let with = s.spawn(|| run_with("long-stand", |_| {}));
        let soft_with = s.spawn(|| run_with("long-stand", soft_foot));
        let soft_without = run_with("long-stand", |l| {
            soft_foot(l);
            paper(&mut l.scenario.sim.controller);
        });
        let join =
            |h: std::thread::ScopedJoinHandle<'_, Outcome>| h.join().expect("a run panicked");
        (join(with), join(soft_with), soft_without)
    });
    let (a, s, b) = (&with.summary, &soft_with.summary, &soft_without.summary);
    eprintln!(
        "long-stand: with the additions fell {:?}, taps survived {} of {}, max |K - K_ref| \
         {:.3e}; on a soft foot fell {:?} ({} taps), the paper's law fell at {:?} s",
        a.fall_time,
        a.taps_survived,
        a.taps,
        a.max_abs_k_error,
        s.fall_time,
        s.taps_survived,
        b.fall_time
    );
    assert!(!a.fell, "fell at {:?}", a.fall_time);
    assert_eq!(a.taps_survived, 19);
    assert!(!s.fell, "fell on the soft foot at {:?}", s.fall_time);
    assert!(
        b.fell,
        "the paper's law alone was expected to creep and fall on the soft foot"
    );
}

#[test]
fn estimator_removes_the_encoder_chatter() {
    let noisy = run_with("momentum-zero", |_| {});
    let ideal = run_with("momentum-zero", |l| l.scenario.sim.sensors.ideal = true);
    let est = run_with("momentum-zero", |l| {
        estimator_only(&mut l.scenario.sim.controller);
    });
    let jitter = |o: &Outcome| o.summary.torque_jitter.unwrap();
    let zmp = |o: &Outcome| o.summary.rms_zmp_error.unwrap();
    let k = |o: &Outcome| o.summary.rms_k_estimate_error / o.summary.max_abs_k;
    eprintln!(
        "momentum-zero torque jitter: ideal {:.3e}, noisy {:.3e}, noisy + estimator {:.3e} N m; \
         RMS ZMP error {:.3} / {:.3} / {:.3} mm; K estimate error {:.1}% / {:.1}% / {:.1}% of max |K|",
        jitter(&ideal),
        jitter(&noisy),
        jitter(&est),
        zmp(&ideal) * 1e3,
        zmp(&noisy) * 1e3,
        zmp(&est) * 1e3,
        k(&ideal) * 1e2,
        k(&noisy) * 1e2,
        k(&est) * 1e2,
    );
    assert!(
        jitter(&noisy) > 10.0 * jitter(&ideal),
        "the noise must show"
    );
    assert!(
        jitter(&est) <= 3.0 * jitter(&ideal),
        "jitter {:e}",
        jitter(&est)
    );
    assert!(zmp(&est) < zmp(&noisy), "ZMP error {:e}", zmp(&est));
    assert!(k(&est) <= 0.05, "K estimate {:e}", k(&est));
    assert!(k(&est) < k(&noisy) / 5.0, "K estimate {:e}", k(&est));
}

#[test]
fn observer_leaves_no_steady_offset_with_exact_sensors() {
    for gain in [5.0, 10.0, 20.0] {
        let setup = |l: &mut Loaded, observer: bool| {
            let sim = &mut l.scenario.sim;
            sim.sensors.ideal = true;
            for joint in sim.joints.values_mut() {
                joint.coulomb = Some(0.0);
                joint.viscous = Some(0.0);
            }
            sim.controller.gain = gain;
            sim.controller.observer = observer.then(ObserverConfig::default);
        };
        let a = run_with("momentum-step", |l| setup(l, true));
        let b = run_with("momentum-step", |l| setup(l, false));
        let step = 0.005;
        let off = |o: &Outcome| o.summary.steady_state_error.unwrap() / step;
        let rate = |o: &Outcome| o.summary.fitted_rate.unwrap() / gain - 1.0;
        eprintln!(
            "k = {gain}: steady offset {:.2}% of the step with the observer ({:.2}% without); \
             fitted rate {:+.1}% ({:+.1}%) of k",
            off(&a) * 1e2,
            off(&b) * 1e2,
            rate(&a) * 1e2,
            rate(&b) * 1e2
        );
        assert!(off(&a).abs() <= 0.005, "k = {gain}: offset {}", off(&a));
        // Without the observer the offset falls as 1/k (0.09, 0.07, 0.05% of the step at
        // k = 5, 10, 20), with it it sits at ~0.03% whatever k: always lower, and less than
        // half where the offset without it is largest.
        assert!(off(&a).abs() < off(&b).abs(), "k = {gain}");
        if gain == 5.0 {
            assert!(off(&a).abs() < off(&b).abs() / 2.0, "k = {gain}");
        }
        assert!(rate(&a).abs() <= 0.05, "k = {gain}: rate {}", rate(&a));
    }
}

#[test]
fn the_additions_remove_the_friction_offset() {
    let with = run_with("momentum-step", |l| {
        let c = &mut l.scenario.sim.controller;
        estimator_only(c);
        c.observer = Some(ObserverConfig::default());
    });
    let without = run_with("momentum-step", |_| {});
    let (a, b) = (&with.summary, &without.summary);
    eprintln!(
        "momentum-step: steady error {:.3e} N m s with the additions, {:.3e} with the paper's \
         law (friction / k = 5e-4); fitted rate {:.3} / {:.3} /s; overshoot {:.2}% / {:.2}%",
        a.steady_state_error.unwrap(),
        b.steady_state_error.unwrap(),
        a.fitted_rate.unwrap(),
        b.fitted_rate.unwrap(),
        a.overshoot.unwrap() * 1e2,
        b.overshoot.unwrap() * 1e2,
    );
    assert!(a.steady_state_error.unwrap().abs() <= 5e-5);
    assert!(
        b.steady_state_error.unwrap().abs() > 1e-4,
        "the friction must show"
    );
    assert!((a.fitted_rate.unwrap() / 10.0 - 1.0).abs() < 0.10);
    assert!(a.overshoot.unwrap() < 0.05);
}
