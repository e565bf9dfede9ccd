//! Controller step latency: the full tick of `MomentumController` for the desktop leg in f64
//! and f32, and its parts, so a regression can be located.
//!
//! Inputs are the 500 closed-loop ticks recorded for the firmware check
//! (`examples/firmware-m4/src/vectors.rs`, made by `tests/firmware_vectors.rs`): a leg on a
//! fixed foot with the knee on a sinusoid, encoder angles, rates and four noisy corner forces
//! at 1 kHz. Each iteration runs one tick on the next input of the sequence (cycling), so
//! the branch predictor and the `F_T` filter see a realistic stream, not one repeated value.
//!
//! `cargo bench -p zmp-benches --bench controller`. `tick` is the paper's law alone,
//! `tick_additions` the tick with every addition on (posture loop, estimator with `F_T` from
//! the model, disturbance observer), the configuration the firmware measures. Parts:
//! - `cop`: calibration and centre of pressure from the four cells;
//! - `k_estimate`: forward kinematics from `(q, qd)` and `K_Psi` (`angular_momentum_psi`);
//! - `sin_cos`: the one trig call, `Real::sin_cos_rad` (two per tick for the leg: std/libm
//!   for f64, the pure-f32 polynomial for f32);
//! - `zmp_from_motion`: forward kinematics with accelerations and the ZMP of eqs. (3)–(4)
//!   (not in the tick: the check of a ZMP against the motion).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use zmp_core::{
    Calibration, ControllerConfig, JointState, MomentumController, Real, TickInput, cop,
    forward_kinematics, momentum, reaction, reference::DESKTOP_LEG,
};

#[allow(dead_code)] // the firmware's model and expected outputs are not used here
#[rustfmt::skip] // generated
#[path = "../examples/firmware-m4/src/vectors.rs"]
mod vectors;

/// The recorded closed-loop inputs, in `T`.
fn inputs<T: Real>() -> Vec<TickInput<T, 2>> {
    let f = |b: u32| T::lit(f64::from(f32::from_bits(b)));
    vectors::INPUTS[..vectors::CLOSED_LOOP_TICKS]
        .iter()
        .map(|r| TickInput {
            q: [f(r[0]), f(r[1])],
            qd: [f(r[2]), f(r[3])],
            corner_forces: [f(r[4]), f(r[5]), f(r[6]), f(r[7])],
            k_ref: f(r[8]),
            torques: [f(r[9]), f(r[10])],
        })
        .collect()
}

/// Joint states with accelerations from differences of the recorded rates.
fn joint_states<T: Real>(inputs: &[TickInput<T, 2>]) -> Vec<JointState<T, 2>> {
    let inv_dt = T::lit(1000.0);
    inputs
        .windows(2)
        .map(|w| JointState {
            q: w[0].q,
            qd: w[0].qd,
            qdd: [0, 1].map(|i| (w[1].qd[i] - w[0].qd[i]) * inv_dt),
        })
        .collect()
}

/// Runs `f` on the next element of `items` each iteration.
fn cycle<X, R>(c: &mut Criterion, name: &str, items: &[X], mut f: impl FnMut(&X) -> R) {
    c.bench_function(name, |b| {
        let mut i = 0;
        b.iter(|| {
            let r = f(black_box(&items[i]));
            i += 1;
            if i == items.len() {
                i = 0;
            }
            r
        });
    });
}

fn bench_type<T: Real>(c: &mut Criterion, ty: &str) {
    let chain = DESKTOP_LEG.cast::<T>();
    let config = ControllerConfig::for_chain(&chain);
    let inputs = inputs::<T>();

    let mut ctl = MomentumController::new(chain, config).expect("valid leg and configuration");
    cycle(c, &format!("tick/{ty}"), &inputs, |input| ctl.tick(input));

    let additions = config.with_additions();
    let mut ctl = MomentumController::new(chain, additions).expect("valid leg and configuration");
    cycle(c, &format!("tick_additions/{ty}"), &inputs, |input| {
        ctl.tick(input)
    });

    let calibration = Calibration::<T>::identity();
    let min = config.min_normal_force;
    cycle(c, &format!("cop/{ty}"), &inputs, |input| {
        let forces = calibration.apply(&input.corner_forces);
        cop::center_of_pressure(&chain.foot, &forces, min)
    });

    let phi1 = config.phi1;
    cycle(c, &format!("k_estimate/{ty}"), &inputs, |input| {
        let joints = JointState::at_rest(input.q).with_rates(input.qd);
        let state = forward_kinematics(&chain, &joints);
        momentum::angular_momentum_psi(&chain, &state, phi1)
    });

    let pitches: Vec<T> = inputs.iter().map(|i| i.q[0] + i.q[1]).collect();
    cycle(c, &format!("sin_cos/{ty}"), &pitches, |x| x.sin_cos_rad());

    let joints = joint_states(&inputs);
    cycle(c, &format!("zmp_from_motion/{ty}"), &joints, |joints| {
        let state = forward_kinematics(&chain, joints);
        reaction::zmp_from_motion(&chain, &state)
    });
}

fn benches(c: &mut Criterion) {
    bench_type::<f64>(c, "f64");
    bench_type::<f32>(c, "f32");
}

criterion_group! {
    name = controller;
    // The machine is small and shared: short, but enough samples for a median and spread.
    config = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(100);
    targets = benches
}
criterion_main!(controller);
