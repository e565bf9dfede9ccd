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
