//! The sweep's plan: grid order, every point self-contained (it survives a serialisation,
//! as it does on its way to another process), its row the run's summary, and bad values
//! named before anything runs.

use zmp_scenario::sweep::{self, Grid, Point, Row};
use zmp_scenario::{Options, runner::Unobserved};

fn grid(args: &[&str], seeds: Option<&str>) -> Grid {
    let mut g = Grid::default();
    for a in args {
        g.add_arg(a).unwrap();
    }
    g.seeds = seeds.map(|s| sweep::parse_seeds(s).unwrap());
    g
}

#[test]
fn points_are_in_grid_order_and_self_contained() {
    let base = zmp_scenario::load("momentum-zero").unwrap();
    let g = grid(
        &["sim.controller.gain=5.0,20.0", "sim.duration=0.05"],
        Some("1..3"),
    );
    let plan = sweep::plan(&base, &g, u64::MAX).unwrap();
    assert_eq!(plan.len(), 6);
    let points: Vec<Point> = plan.iter().collect::<Result<_, _>>().unwrap();
    assert_eq!(points.len(), 6);
    assert!(plan.point(6).is_none());
    for (i, p) in points.iter().enumerate() {
        assert_eq!(p.index, i);
        assert_eq!(p.seed, [1, 2, 3][i % 3]);
        assert_eq!(p.values[0].1.as_float(), Some([5.0, 20.0][i / 3]));
        assert_eq!(
            p.load().unwrap().scenario.sim.controller.gain,
            [5.0, 20.0][i / 3]
        );
    }
    // Through JSON and back (as to a worker), the same point and the same row as the
    // scenario run directly with the point's values and seed.
    let p = &points[4];
    let shipped: Point = serde_json::from_str(&serde_json::to_string(p).unwrap()).unwrap();
    assert_eq!(&shipped, p);
    let row = shipped.row(&shipped.run(&mut Unobserved).unwrap());
    let mut direct = base.clone();
    direct.scenario.sim.controller.gain = 20.0;
    direct.scenario.sim.duration = 0.05;
    let options = Options {
        seed: Some(2),
        ..Options::default()
    };
    let outcome = zmp_scenario::run(&direct, &options, &mut Unobserved).unwrap();
    assert_eq!(row, p.row(&outcome));
    assert_eq!(
        row.cells.iter().map(|(k, _)| k.clone()).collect::<Vec<_>>(),
        Row::header(&g.keys())
    );
    assert_eq!(row.get("ticks"), Some(&serde_json::Value::from(50)));
    assert_eq!(row.get("seed"), Some(&serde_json::Value::from(2)));
}

#[test]
fn a_bad_value_is_named_before_anything_runs() {
    let base = zmp_scenario::load("momentum-zero").unwrap();
    let e = sweep::plan(
        &base,
        &grid(&["sim.controller.gain=5.0,-1.0"], None),
        u64::MAX,
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("sim.controller.gain=-1.0: "), "{e}");
    assert!(e.contains("`sim.controller.gain`"), "{e}");
    let taps = zmp_scenario::load("taps").unwrap();
    let e = sweep::plan(
        &taps,
        &grid(&["sim.disturbances.9.force=1.0"], None),
        u64::MAX,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("index 9 out of 3"), "{e}");
    let e = sweep::plan(&base, &grid(&["sim.seed=1,2"], Some("1")), u64::MAX)
        .unwrap_err()
        .to_string();
    assert!(e.contains("--seeds"), "{e}");
}

/// The plan is a lazy product: a million points (the most a sweep may have) are planned
/// without being built, any one of them is made on demand with its values and seed, and one
/// more is refused by the shared limit.
#[test]
fn a_million_points_are_planned_lazily() {
    let base = zmp_scenario::load("momentum-zero").unwrap();
    let g = grid(&["sim.controller.gain=5.0,20.0"], Some("1..500000"));
    let plan = sweep::plan(&base, &g, u64::MAX).unwrap();
    assert_eq!(plan.len(), 1_000_000);
    let p = plan.point(999_999).unwrap().unwrap();
    assert_eq!((p.index, p.seed), (999_999, 500_000));
    assert_eq!(p.load().unwrap().scenario.sim.controller.gain, 20.0);
    let p = plan.point(499_999).unwrap().unwrap();
    assert_eq!((p.seed, p.values[0].1.as_float()), (500_000, Some(5.0)));
    let e = sweep::plan(
        &base,
        &grid(&["sim.controller.gain=5.0,20.0"], Some("1..500001")),
        u64::MAX,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("1000002 points, more than 1000000"), "{e}");
}

/// A grid of more combinations than are checked up front is planned (each value checked
/// alone) and its points are made, each combination validated then.
#[test]
fn a_grid_past_the_checked_combinations_makes_its_points_on_demand() {
    let base = zmp_scenario::load("momentum-zero").unwrap();
    let gains: Vec<String> = (1..=1100).map(|i| format!("{i}.0")).collect();
    let g = grid(&[&format!("sim.controller.gain={}", gains.join(","))], None);
    let plan = sweep::plan(&base, &g, u64::MAX).unwrap();
    assert!(plan.combinations() > sweep::plan::CHECKED_COMBINATIONS);
    assert!(plan.point(1099).unwrap().is_ok());
}
