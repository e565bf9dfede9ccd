//! Unbounded and empty runs: a run longer than the limit, or of no tick, is a configuration
//! error naming the key and its line; an expectation over no data fails.

use zmp_scenario::expect::Expectations;
use zmp_scenario::summary::Accumulator;
use zmp_scenario::{Error, Options, parse, run, runner::Unobserved};

const BASE: &str = r#"[scenario]
name = "t"

[expect]
fell = false

[sim]
model = "builtin:leg"
duration = 6.0
"#;

fn refused(text: &str, options: &Options<'_>) -> (usize, String, String) {
    let loaded = parse(text, "t.toml", None).unwrap();
    match run(&loaded, options, &mut Unobserved) {
        Err(Error::Config {
            at: Some(at),
            message,
            ..
        }) => (at.line, at.key.unwrap_or_default(), message),
        Err(e) => panic!("not a located configuration error: {e}"),
        Ok(_) => panic!("ran"),
    }
}

#[test]
fn a_run_over_the_limit_names_the_key_and_line() {
    let text = BASE.replace("duration = 6.0", "duration = 1e9");
    let (line, key, message) = refused(&text, &Options::default());
    assert_eq!((line, key.as_str()), (9, "sim.duration"), "{message}");
    assert!(message.contains("over the limit"), "{message}");

    let text = BASE.replace("duration = 6.0", "duration = 6.0\ndt = 1e-300");
    assert_eq!(refused(&text, &Options::default()).1, "sim.dt");

    let text = BASE.replace("duration = 6.0", "duration = 6.0\nsubsteps = 1000000");
    let (line, key, _) = refused(&text, &Options::default());
    assert_eq!((line, key.as_str()), (10, "sim.substeps"));

    // The limit is the caller's: 6000 ticks × 4 substeps is over 1000.
    let tight = Options {
        max_steps: 1000,
        ..Options::default()
    };
    assert_eq!(refused(BASE, &tight).1, "sim.duration");
}

#[test]
fn a_run_of_no_tick_is_refused() {
    let text = BASE.replace("duration = 6.0", "duration = 6.0\ndt = 100.0");
    let (line, key, message) = refused(&text, &Options::default());
    assert_eq!((line, key.as_str()), (10, "sim.dt"), "{message}");
    assert!(message.contains("no tick"), "{message}");
}

#[test]
fn an_expectation_over_no_data_fails() {
    let sole = zmp_core::Sole {
        heel: -0.04,
        toe: 0.08,
        right: -0.03,
        left: 0.03,
    };
    let empty = Accumulator::new(sole, 10.0, 0.001, 1000).finish(&[]);
    assert_eq!(empty.ticks, 0);
    let every = Expectations {
        fell: Some(false),
        max_abs_k_error: Some(1.0),
        max_steady_state_error: Some(1.0),
        max_rms_zmp_error: Some(1.0),
        min_edge_distance: Some(-1.0),
        max_rate_error: Some(1.0),
        min_taps_survived: Some(0),
    };
    let verdicts = empty.check(&every);
    assert_eq!(verdicts.len(), 7);
    for v in &verdicts {
        assert!(!v.ok, "`{}` passed over no data: {}", v.key, v.detail);
        assert!(v.detail.contains("no data"), "{}", v.detail);
    }
}

#[test]
fn a_run_stopped_before_its_last_fifth_has_no_steady_state() {
    let text = BASE
        .replace("fell = false", "max_steady_state_error = 1.0")
        .replace("duration = 6.0", "duration = 0.05");
    let loaded = parse(&text, "t.toml", None).unwrap();
    let mut stop = |t: &zmp_scenario::Tick<'_>| {
        if t.done == 10 {
            zmp_scenario::Flow::Stop
        } else {
            zmp_scenario::Flow::Continue
        }
    };
    let out = run(&loaded, &Options::default(), &mut stop).unwrap();
    assert!(out.interrupted);
    assert_eq!(out.summary.steady_state_error, None);
    let v = &out.verdicts[0];
    assert!(!v.ok && v.detail.contains("last fifth"), "{}", v.detail);
}
