//! The length of a run is bounded before anything is allocated: no tick at all, or more
//! physics steps (ticks × substeps) than the limit, is a configuration error naming the key
//! (it was an abort allocating 376 TB, a "capacity overflow" panic, a hang, or a run of no
//! tick passing).

use crate::common;

use std::time::{Duration, Instant};

use zmp_sim::{DEFAULT_MAX_STEPS, SimConfig, SimError, Simulation};

/// The field and reason of the configuration error building `config` gives, in bounded time.
fn refused(config: SimConfig, max_steps: u64) -> (String, String) {
    let start = Instant::now();
    let model = zmp_sim::builtin::resolve(&config.model, None)
        .unwrap()
        .model;
    let result = Simulation::from_model_limited(config, model, max_steps);
    assert!(
        start.elapsed() < Duration::from_secs(5),
        "refusing took {:?}",
        start.elapsed()
    );
    match result {
        Err(SimError::Config { field, reason }) => (field, reason),
        Err(e) => panic!("not a configuration error: {e}"),
        Ok(_) => panic!("accepted"),
    }
}

fn leg(duration: f64, dt: f64, substeps: usize) -> SimConfig {
    SimConfig {
        duration,
        dt,
        substeps,
        ..common::leg()
    }
}

#[test]
fn a_run_longer_than_the_limit_is_refused_naming_the_key() {
    let (field, reason) = refused(leg(1e9, 0.001, 4), DEFAULT_MAX_STEPS);
    assert_eq!(field, "duration");
    assert!(reason.contains("over the limit of 100000000"), "{reason}");
    assert!(reason.contains("--max-steps"), "{reason}");
    // Beyond u64 ticks: no "capacity overflow" panic.
    assert_eq!(
        refused(leg(1e300, 0.001, 4), DEFAULT_MAX_STEPS).0,
        "duration"
    );
    assert_eq!(refused(leg(6.0, 1e-300, 4), DEFAULT_MAX_STEPS).0, "dt");
    // The ticks fit, the substeps do not: no hang.
    let (field, reason) = refused(leg(6.0, 0.001, 1_000_000), DEFAULT_MAX_STEPS);
    assert_eq!(field, "substeps");
    assert!(reason.contains("6000"), "{reason}");
}

#[test]
fn the_limit_is_ticks_times_substeps_and_can_be_moved() {
    // 0.01 s at 1 ms: 10 ticks × 4 substeps = 40 steps.
    let config = leg(0.01, 0.001, 4);
    let model = zmp_sim::builtin::resolve(&config.model, None)
        .unwrap()
        .model;
    let sim = Simulation::from_model_limited(config.clone(), model, 40).unwrap();
    assert_eq!(sim.ticks(), 10);
    assert_eq!(sim.run().samples.len(), 10);
    assert_eq!(refused(config, 39).0, "substeps");
}

#[test]
fn a_run_of_no_tick_is_refused() {
    let (field, reason) = refused(leg(6.0, 100.0, 4), DEFAULT_MAX_STEPS);
    assert_eq!(field, "dt");
    assert!(reason.contains("no tick"), "{reason}");
    let (field, _) = refused(leg(0.0, 0.001, 4), DEFAULT_MAX_STEPS);
    assert_eq!(field, "duration");
    // More than half a tick rounds to one.
    let config = leg(0.0006, 0.001, 4);
    assert_eq!(Simulation::new(config).unwrap().ticks(), 1);
}
