//! The controller tick allocates nothing: a counting global allocator (the
//! `allocation-counter` crate, which keeps the `unsafe` `GlobalAlloc` impl out of this
//! workspace, where `unsafe_code` is forbidden) watches `MomentumController::new` and every
//! tick over the recorded firmware sequence — closed-loop ticks and the clamped, saturated,
//! unloaded and invalid-input paths — in f64 and f32. The counter is per thread, so the test
//! harness's other threads cannot disturb it.

use std::hint::black_box;
use zmp_core::{ControllerConfig, MomentumController, Real, TickInput, reference::DESKTOP_LEG};

#[allow(dead_code)] // only the inputs are used here
#[rustfmt::skip] // generated
#[path = "../examples/firmware-m4/src/vectors.rs"]
mod vectors;

fn inputs<T: Real>() -> Vec<TickInput<T, 2>> {
    let f = |b: u32| T::lit(f64::from(f32::from_bits(b)));
    vectors::INPUTS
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

fn ticks_allocate_nothing<T: Real>() {
    let chain = DESKTOP_LEG.cast::<T>();
    let inputs = inputs::<T>();
    let mut ticks = 0;
    let info = allocation_counter::measure(|| {
        let config = ControllerConfig::for_chain(&chain);
        let mut ctl = MomentumController::new(chain, config).expect("valid");
        // Twice over, the second time with a different configuration.
        for input in &inputs {
            black_box(ctl.tick(black_box(input)));
            ticks += 1;
        }
        let mut config = config;
        config.gain = T::lit(3.0);
        config.phi1 = T::zero();
        ctl.set_config(config).expect("valid");
        ctl.reset();
        for input in &inputs {
            black_box(ctl.tick(black_box(input)));
            ticks += 1;
        }
    });
    assert_eq!(ticks, 2 * vectors::TICKS);
    assert_eq!(info.count_total, 0, "{info:?}");
    assert_eq!(info.bytes_total, 0, "{info:?}");
}

#[test]
fn the_counter_sees_an_allocation() {
    let info = allocation_counter::measure(|| {
        black_box(vec![0_u8; 16]);
    });
    assert_eq!(
        info.count_total, 1,
        "the counting allocator is not in place"
    );
}

#[test]
fn tick_allocates_nothing_f64() {
    ticks_allocate_nothing::<f64>();
}

#[test]
fn tick_allocates_nothing_f32() {
    ticks_allocate_nothing::<f32>();
}

/// The biped's configuration-time and per-tick functions allocate nothing either: both stance
/// chains built, the encoder map, the kinematics, the hand-over, the law on two feet (plain,
/// clamped, unloaded and NaN paths) and the sequencer over a whole cycle of synthetic loads.
fn biped_allocates_nothing<T: Real>() {
    use zmp_core::biped::{
        DESKTOP_BIPED, DoubleSupportConfig, DoubleSupportInput, Sequencer, SequencerConfig,
        SequencerInput, Side, StanceChains, double_support_law, handover_momentum,
        stance_joint_state,
    };
    use zmp_core::{forward_kinematics, momentum::angular_momentum_psi};
    let biped = DESKTOP_BIPED.cast::<T>();
    let t = T::lit;
    let config = DoubleSupportConfig {
        gain: t(10.0),
        phi1: t(0.04),
        sole_margin: t(0.005),
        torque_limit: t(2.0),
        min_normal_force: t(1.0),
        min_foot_force: t(0.5),
    };
    let weight = t(18.6);
    let cell = |f: f64| [t(f); 4];
    let inputs: Vec<DoubleSupportInput<T>> =
        [(0.002, 2.3), (1.0, 2.3), (0.0, 0.0), (f64::NAN, 2.3)]
            .iter()
            .map(|&(k, f)| DoubleSupportInput {
                momentum: t(k),
                momentum_ref: T::zero(),
                gravity_moment: weight * t(0.01),
                tangential_force: t(0.1),
                ankle_x: [T::zero(), t(0.01)],
                forces: [cell(f), cell(f)],
            })
            .collect();
    let mut seq_config = SequencerConfig::desktop(t(1e-3));
    seq_config.hold_time = t(0.2);
    let q = [0.1, -0.2, 0.1, -0.3, 0.5, -0.2].map(t);
    let mut steps = 0;
    let info = allocation_counter::measure(|| {
        let chains = StanceChains::new(black_box(&biped)).expect("valid");
        let chain = chains.get(Side::Left);
        let state = forward_kinematics(chain, &stance_joint_state(Side::Left, &q, &q));
        let k = angular_momentum_psi(chain, &state, t(0.04));
        black_box(handover_momentum(chain, &state, k, t(0.04)));
        for input in &inputs {
            black_box(double_support_law(
                &biped,
                Side::Left,
                &config,
                black_box(input),
            ));
        }
        let mut seq = Sequencer::new(seq_config, Side::Left).expect("valid");
        let mut lift = T::zero();
        for n in 0..3000 {
            // The swing foot's load falls with the lift (a 2000 N/m leg).
            let half = weight * t(0.5);
            let swing = (half - t(2000.0) * lift).max(T::zero()).min(weight);
            let load = [(weight - swing) * t(0.25), swing * t(0.25)];
            let out = seq.tick(black_box(&SequencerInput {
                forces: [[load[0]; 4], [load[1]; 4]],
                request: (n == 10).then_some(Side::Left),
            }));
            lift = out.swing_lift;
            steps += 1;
        }
    });
    assert_eq!(steps, 3000);
    assert_eq!(info.count_total, 0, "{info:?}");
    assert_eq!(info.bytes_total, 0, "{info:?}");
}

#[test]
fn biped_allocates_nothing_f64() {
    biped_allocates_nothing::<f64>();
}

#[test]
fn biped_allocates_nothing_f32() {
    biped_allocates_nothing::<f32>();
}
