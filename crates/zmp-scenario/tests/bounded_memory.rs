//! A run's memory does not grow with its duration (it kept every sample, ~370 B per tick):
//! the peak of the heap bytes held during `run`, counted by a counting global allocator
//! (the `allocation-counter` crate, which keeps the `unsafe` `GlobalAlloc` impl out of this
//! workspace), not a timing. The counter is per thread.

use zmp_scenario::runner::{Decimated, Unobserved};
use zmp_scenario::{Options, load};
use zmp_sim::Sample;

/// The peak of the heap bytes held during a run of momentum-zero lasting `duration` s.
fn peak_of_run(duration: f64) -> u64 {
    let mut loaded = load("momentum-zero").unwrap();
    loaded.scenario.sim.duration = duration;
    let mut ticks = 0;
    let info = allocation_counter::measure(|| {
        let outcome = zmp_scenario::run(&loaded, &Options::default(), &mut Unobserved).unwrap();
        ticks = outcome.summary.ticks;
    });
    assert_eq!(ticks, (duration * 1e3).round() as u64);
    info.bytes_max
}

#[test]
fn memory_does_not_grow_with_the_duration() {
    // 2 s and 20 s: 2000 and 20 000 ticks (6.7 MB more if every sample were kept).
    let short = peak_of_run(2.0);
    let long = peak_of_run(20.0);
    assert!(
        long as f64 <= 1.1 * short as f64,
        "peak heap of a 20 s run {long} B, of a 2 s run {short} B"
    );
}

#[test]
fn the_plots_buffer_is_bounded() {
    // A million ticks into a buffer of at most 8192, evenly spread.
    let mut sample = Sample::default();
    let mut plot = None;
    let info = allocation_counter::measure(|| {
        let mut p = Decimated::new(1_000_000, 8192);
        for done in 1..=1_000_000_u64 {
            sample.time = done as f64;
            p.push(done, &sample);
        }
        plot = Some(p);
    });
    let plot = plot.unwrap();
    assert_eq!(plot.every(), 123);
    assert_eq!(plot.samples().len(), 1_000_000_usize.div_ceil(123));
    assert_eq!(plot.samples()[1].time, 124.0);
    let bound = 8192 * std::mem::size_of::<Sample>() as u64;
    assert!(
        info.bytes_max <= bound,
        "{} B for the plots' buffer",
        info.bytes_max
    );
}
