//! Sensor faults on the rapier simulation (the built-in `sensor-faults` scenario: a dead
//! cell, a stuck cell, a burst of spikes, a stale knee encoder), each figure printed:
//!
//! 1. With fault detection the leg stands and max |K - K_ref| stays within 2x of the same
//!    run without faults; without detection the same faults make it at least 3x larger or
//!    the leg falls.
//! 2. Each injected fault is an event (`fault_start`, `fault_end`) and is flagged in the
//!    controller's status within 20 ms of the faulty reading.
//! 3. No false alarm: over `momentum-zero`, `taps` and `momentum-step` (default, noisy
//!    sensors) detection raises no flag, and every sample equals the run without it.

use zmp_core::Status;
use zmp_sim::{EventKind, FaultKind, SimOutput, Simulation};

/// The built-in scenario `name`'s simulation, changed by `f`, run to the end.
fn simulate(name: &str, f: impl Fn(&mut zmp_sim::SimConfig)) -> SimOutput {
    let mut config = zmp_scenario::load(name).unwrap().scenario.sim;
    f(&mut config);
    Simulation::new(config).unwrap().run()
}

/// When a sample's reading of the faulty sensor is wrong.
type WrongReading = Box<dyn Fn(&zmp_sim::Sample) -> bool>;

/// max |K_true - K_ref| over a run, N m s.
fn max_k_error(out: &SimOutput) -> f64 {
    out.samples
        .iter()
        .map(|s| (s.momentum_true - s.momentum_reference).abs())
        .fold(0.0, f64::max)
}

#[test]
fn detection_keeps_the_leg_standing_through_the_faults() {
    let on = simulate("sensor-faults", |_| {});
    let off = simulate("sensor-faults", |c| c.controller.fault_detection = None);
    let clean = simulate("sensor-faults", |c| c.faults.clear());
    let (e_on, e_off, e_clean) = (max_k_error(&on), max_k_error(&off), max_k_error(&clean));
    eprintln!(
        "sensor-faults max |K - K_ref|: no faults {e_clean:.3e}, detection on {e_on:.3e} \
         ({:.2}x, fell {:?}), detection off {e_off:.3e} ({:.1}x, fell {:?}) N m s",
        e_on / e_clean,
        on.fall_time,
        e_off / e_clean,
        off.fall_time
    );
    assert!(clean.fall_time.is_none() && on.fall_time.is_none());
    assert!(e_on <= 2.0 * e_clean, "{e_on} vs {e_clean}");
    assert!(off.fall_time.is_some() || e_off >= 3.0 * e_clean);

    // Each fault: its events, and the first flagged tick after the reading went wrong.
    let config = zmp_scenario::load("sensor-faults").unwrap().scenario.sim;
    for (index, fault) in config.faults.iter().enumerate() {
        let edges: Vec<_> = on
            .events
            .iter()
            .filter_map(|e| match &e.kind {
                EventKind::FaultStart { index: i, .. } if *i == index => Some(("start", e.time)),
                EventKind::FaultEnd { index: i, .. } if *i == index => Some(("end", e.time)),
                _ => None,
            })
            .collect();
        assert_eq!(edges.first().map(|e| e.0), Some("start"), "fault {index}");
        let start = edges[0].1;
        let (flag, wrong): (Status, WrongReading) = match fault.kind {
            FaultKind::EncoderStale => {
                // Wrong once the held count is a count off the truth.
                (
                    Status::encoder(1),
                    Box::new(|s| (s.joints[1].angle - s.joints[1].angle_true).abs() > 3e-5),
                )
            }
            _ => {
                let k = fault.cell.unwrap();
                // A stuck cell reads right at first: it is wrong once its reading holds for
                // the detector's stale time, 15 ms (the stated latency) from the start.
                let stuck = fault.kind == FaultKind::CellStuck;
                (
                    Status::cell(k),
                    Box::new(move |s| {
                        (stuck && s.time >= start)
                            || (s.corner_raw[k] - s.corner_force_true[k]).abs() > 1.0
                    }),
                )
            }
        };
        let after: Vec<_> = on.samples.iter().filter(|s| s.time >= start).collect();
        let first_wrong = after
            .iter()
            .find(|s| wrong(s))
            .expect("the fault shows")
            .time;
        let first_flag = after
            .iter()
            .find(|s| s.time >= first_wrong && Status::from_bits(s.status).contains(flag))
            .expect("the fault is flagged")
            .time;
        let latency = first_flag - first_wrong;
        eprintln!(
            "fault {index} {:?} from {start:.3} s: reading wrong at {first_wrong:.3} s, flagged {:.0} ms later",
            fault.kind,
            latency * 1e3
        );
        assert!(latency <= 0.020 + 1e-9, "fault {index}: {latency} s");
    }
}

#[test]
fn no_false_alarm_on_the_fault_free_runs() {
    for name in ["momentum-zero", "taps", "momentum-step"] {
        let off = simulate(name, |_| {});
        let on = simulate(name, |c| {
            c.controller.fault_detection = Some(zmp_core::FaultConfig::default());
        });
        let flagged = on
            .samples
            .iter()
            .filter(|s| Status::from_bits(s.status).intersects(Status::FAULTS))
            .count();
        eprintln!("{name}: {flagged} of {} ticks flagged", on.samples.len());
        for s in on
            .samples
            .iter()
            .filter(|s| Status::from_bits(s.status).intersects(Status::FAULTS))
            .take(3)
        {
            eprintln!(
                "  {:.3} s: {:?} raw {:?} true {:?}",
                s.time,
                Status::from_bits(s.status),
                s.corner_raw,
                s.corner_force_true
            );
        }
        assert_eq!(flagged, 0, "{name}");
        assert_eq!(on.samples, off.samples, "{name}: detection changed the run");
    }
}
