//! The support sequencer on synthetic loads: a whole cycle, a foot that never unloads, a
//! foot that never touches down, NaN cells, the hand-over on a change of foot.

use zmp_core::biped::sequencer::Event;
use zmp_core::biped::{Phase, Sequencer, SequencerConfig, SequencerInput, Side, Support};

const DT: f64 = 1e-3;
/// The robot's weight, N.
const WEIGHT: f64 = 18.639;

fn config() -> SequencerConfig<f64> {
    SequencerConfig {
        hold_time: 1.0,
        ..SequencerConfig::desktop(DT)
    }
}

/// Each foot's four cells for the loads `[left, right]` (N), spread evenly.
fn cells(load: [f64; 2]) -> [[f64; 4]; 2] {
    load.map(|f| [f / 4.0; 4])
}

/// A leg-length plant: the swing foot carries half the weight less a 2000 N/m spring times
/// the swing lift (never below 0 or above the weight); the stance foot the rest.
fn spring(reference: Side, lift: f64) -> [f64; 2] {
    let swing = (WEIGHT / 2.0 - 2000.0 * lift).clamp(0.0, WEIGHT);
    let mut load = [0.0; 2];
    load[reference.number()] = WEIGHT - swing;
    load[reference.other().number()] = swing;
    load
}

/// Runs `ticks` ticks, asking for `request` at tick 10, with the loads `plant(tick, lift)`;
/// returns every tick's output.
fn run(
    request: Side,
    ticks: usize,
    mut plant: impl FnMut(usize, Side, f64) -> [[f64; 4]; 2],
) -> Vec<zmp_core::biped::SequencerOutput<f64>> {
    let mut seq = Sequencer::new(config(), Side::Left).unwrap();
    let mut lift = 0.0;
    let mut out = Vec::with_capacity(ticks);
    for tick in 0..ticks {
        let forces = plant(tick, seq.reference(), lift);
        let o = seq.tick(&SequencerInput {
            forces,
            request: (tick == 10).then_some(request),
        });
        lift = o.swing_lift;
        out.push(o);
    }
    out
}

fn events(out: &[zmp_core::biped::SequencerOutput<f64>]) -> Vec<(usize, Event)> {
    out.iter()
        .enumerate()
        .filter_map(|(i, o)| o.event.map(|e| (i, e)))
        .collect()
}

/// Double support → shift → lift → hold → lower → touchdown → shift back → double, each
/// transition on the load: lift-off only once the stance foot carries ≥ 95% for the settle
/// time, single support exactly from lift-off to touchdown, the lift reaching 20 mm and held
/// for the hold time, touchdown when the swing foot's load reaches 0.5 N.
#[test]
fn a_whole_cycle_follows_the_load() {
    let out = run(Side::Left, 8000, |_, reference, lift| {
        cells(spring(reference, lift))
    });
    let ev = events(&out);
    let kinds: Vec<Event> = ev.iter().map(|e| e.1).collect();
    assert_eq!(
        kinds,
        [
            Event::Started(Side::Left),
            Event::LiftOff,
            Event::Lifted,
            Event::Lowering,
            Event::Touchdown,
            Event::Done,
        ]
    );
    let at = |e: Event| ev.iter().find(|x| x.1 == e).unwrap().0;
    let (lift_off, touchdown) = (at(Event::LiftOff), at(Event::Touchdown));
    // The share crossed 95% some 20 ticks (the settle time) before lift-off.
    let first = (0..lift_off).find(|&i| out[i].share >= 0.95).unwrap();
    assert!(
        (19..=21).contains(&(lift_off - first)),
        "{first} {lift_off}"
    );
    for (i, o) in out.iter().enumerate() {
        let single = (lift_off..touchdown).contains(&i);
        let want = if single {
            Support::Single(Side::Left)
        } else {
            Support::Double
        };
        assert_eq!(o.support, want, "tick {i}");
        assert!(!o.handover && !o.invalid_load);
        assert!(o.swing_lift.is_finite() && o.share_ref.is_finite());
    }
    let (lifted, lowering) = (at(Event::Lifted), at(Event::Lowering));
    assert!((out[lifted].swing_lift - 0.02).abs() < 1e-12);
    assert!(((lowering - lifted) as f64 * DT - 1.0).abs() < 2.5e-3);
    // Touchdown: the swing foot's load (the spring on the last tick's lift) had reached
    // 0.5 N over the settle time, and had not a settle time before.
    let swing = |t: usize| spring(Side::Left, out[t - 1].swing_lift)[1];
    assert!((touchdown - 18..=touchdown).all(|t| swing(t) >= 0.5));
    assert!(swing(touchdown - 22) < 0.5, "{}", swing(touchdown - 22));
    // Done: back at ≤ 55% on the left foot.
    assert!(out[at(Event::Done)].share <= 0.55);
    assert_eq!(out.last().unwrap().phase, Phase::Double);
}

/// A foot that never unloads: the shift times out at 3 s, the sequencer shifts back and
/// stands on both feet; single support never happens.
#[test]
fn a_foot_that_never_unloads_times_out() {
    let out = run(Side::Left, 5000, |_, _, _| cells([WEIGHT / 2.0; 2]));
    let kinds: Vec<Event> = events(&out).iter().map(|e| e.1).collect();
    assert_eq!(
        kinds,
        [
            Event::Started(Side::Left),
            Event::TimedOut(Phase::Shift),
            Event::Done,
        ]
    );
    let timeout = events(&out)[1].0;
    assert!(((timeout - 10) as f64 * DT - 3.0).abs() < 2.5e-3);
    assert!(out.iter().all(|o| o.support == Support::Double));
}

/// A foot that never touches down (the ground gone after lift-off): the lowering times out
/// `lower_time + lower_timeout` after it starts; the sequencer halts on one foot and ignores
/// what follows.
#[test]
fn a_foot_that_never_lands_halts_on_one_foot() {
    let mut lifted = false;
    let out = run(Side::Left, 6000, |_, reference, lift| {
        lifted |= lift > 0.01;
        if lifted {
            let mut load = [0.0; 2];
            load[reference.number()] = WEIGHT;
            cells(load)
        } else {
            cells(spring(reference, lift))
        }
    });
    let ev = events(&out);
    let last = ev.last().unwrap();
    assert_eq!(last.1, Event::TimedOut(Phase::Lower));
    let lowering = ev.iter().find(|e| e.1 == Event::Lowering).unwrap().0;
    assert!(((last.0 - lowering) as f64 * DT - 1.5).abs() < 2.5e-3);
    let end = out.last().unwrap();
    assert_eq!(end.phase, Phase::Halted);
    assert_eq!(end.support, Support::Single(Side::Left));
    // The lift reference went below the ground at the pressing rate and then held.
    assert!(end.swing_lift < 0.0 && end.swing_lift > -0.01);
}

/// NaN cells: no transition is decided on them, `invalid_load` says so, every output stays
/// finite; a NaN tick inside the settle window restarts it.
#[test]
fn nan_loads_decide_nothing() {
    let out = run(Side::Left, 5000, |tick, reference, lift| {
        if tick > 10 {
            [[f64::NAN; 4]; 2]
        } else {
            cells(spring(reference, lift))
        }
    });
    let kinds: Vec<Event> = events(&out).iter().map(|e| e.1).collect();
    assert_eq!(
        kinds[..2],
        [Event::Started(Side::Left), Event::TimedOut(Phase::Shift)]
    );
    assert!(out[11..].iter().all(|o| o.invalid_load));
    assert!(
        out.iter()
            .all(|o| o.share.is_finite() && o.swing_lift.is_finite())
    );
    assert!(out.iter().all(|o| o.support == Support::Double));
    // One NaN tick just after the share first passes 95% delays lift-off by its settle.
    let clean = run(Side::Left, 3000, |_, r, lift| cells(spring(r, lift)));
    let first = clean.iter().position(|o| o.share >= 0.95).unwrap();
    let lift_off = |out: &[zmp_core::biped::SequencerOutput<f64>]| {
        events(out)
            .iter()
            .find(|e| e.1 == Event::LiftOff)
            .unwrap()
            .0
    };
    let glitch = run(Side::Left, 3000, |tick, r, lift| {
        if tick == first + 10 {
            [[f64::NAN; 4], [0.0; 4]]
        } else {
            cells(spring(r, lift))
        }
    });
    assert!(
        lift_off(&glitch) >= lift_off(&clean) + 10,
        "{} {}",
        lift_off(&glitch),
        lift_off(&clean)
    );
}

/// A request for the other foot hands over on that tick only: the reference changes and the
/// reported share is the new foot's.
#[test]
fn a_change_of_foot_hands_over_once() {
    let out = run(Side::Right, 100, |_, _, _| {
        cells([0.6 * WEIGHT, 0.4 * WEIGHT])
    });
    let handovers: Vec<usize> = (0..out.len()).filter(|&i| out[i].handover).collect();
    assert_eq!(handovers, [10]);
    assert_eq!(out[9].reference, Side::Left);
    assert!((out[9].share - 0.6).abs() < 1e-12);
    assert_eq!(out[10].reference, Side::Right);
    assert!((out[10].share - 0.4).abs() < 1e-12);
    assert_eq!(out[10].phase, Phase::Shift);
}

/// Each setting out of range is named.
#[test]
fn bad_settings_are_named() {
    let good = config();
    assert!(good.validate().is_ok());
    let cases: [(&str, SequencerConfig<f64>); 5] = [
        ("dt", SequencerConfig { dt: 0.0, ..good }),
        (
            "lift_share",
            SequencerConfig {
                lift_share: 0.4,
                ..good
            },
        ),
        (
            "back_share",
            SequencerConfig {
                back_share: 0.99,
                ..good
            },
        ),
        (
            "touch_force",
            SequencerConfig {
                touch_force: f64::NAN,
                ..good
            },
        ),
        (
            "hold_time",
            SequencerConfig {
                hold_time: -1.0,
                ..good
            },
        ),
    ];
    for (name, c) in cases {
        assert_eq!(Sequencer::new(c, Side::Left).unwrap_err(), name);
    }
}

mod arbitrary {
    use super::*;
    use proptest::prelude::*;

    fn value() -> impl Strategy<Value = f64> {
        prop_oneof![
            4 => 0.0..12.0f64,
            1 => any::<f64>(),
            1 => Just(f64::NAN),
            1 => Just(f64::INFINITY),
            1 => Just(f64::MAX),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Any loads, changing every 50 ticks, and requests for either foot at random ticks:
        /// the sequencer never panics, its outputs stay finite, and it is on one foot only in
        /// the phases of single support.
        #[test]
        fn any_loads_keep_the_sequencer_sane(
            loads in prop::collection::vec(prop::collection::vec(value(), 8), 40),
            requests in prop::collection::vec((0..2000usize, any::<bool>()), 0..6),
        ) {
            let mut seq = Sequencer::new(config(), Side::Left).unwrap();
            for tick in 0..2000 {
                let l = &loads[tick / 50];
                let request = requests
                    .iter()
                    .find(|r| r.0 == tick)
                    .map(|r| if r.1 { Side::Left } else { Side::Right });
                let o = seq.tick(&SequencerInput {
                    forces: [[l[0], l[1], l[2], l[3]], [l[4], l[5], l[6], l[7]]],
                    request,
                });
                prop_assert!(o.share.is_finite() && o.share_ref.is_finite());
                prop_assert!(o.swing_lift.is_finite() && o.phase_time.is_finite());
                let single = matches!(o.phase, Phase::Lift | Phase::Hold | Phase::Lower);
                if single {
                    prop_assert_eq!(o.support, Support::Single(o.reference));
                }
            }
        }
    }
}
