//! `zmp sweep` (issue 13, item 3), the real binary: rows through the csv crate in grid order
//! whatever `-j`, the `index` and `seed` columns and the swept keys first, values holding
//! commas, every value validated before anything runs, Ctrl-C keeping every finished row,
//! and the robustness map.

use crate::common;

use std::path::Path;

use common::{scenario, signal, spawn, stderr, stdout, wait_for_lines, zmp};

/// The CSV at `path` read with the csv crate: header and records.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(str::to_owned).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(str::to_owned).collect())
        .collect();
    (header, rows)
}

const GAINS: &str = "sim.controller.gain=5.0,20.0";
const KP: &str = "sim.joints.knee.servo.kp=6.0,8.0";

#[test]
fn two_keys_two_values_two_seeds_on_two_threads_give_eight_rows_in_grid_order() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "s.toml", "s", 0.1);
    let args = |jobs: &str, out: &'static str| {
        let o = zmp(
            &[
                "sweep", "s.toml", "--set", GAINS, "--set", KP, "--seeds", "1,2", "-j", jobs, "-o",
                out,
            ],
            d,
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        read_csv(&d.join(out))
    };
    let (header, rows) = args("2", "j2.csv");
    assert_eq!(
        header[..4],
        [
            "index",
            "seed",
            "sim.controller.gain",
            "sim.joints.knee.servo.kp"
        ]
    );
    assert_eq!(header.last().map(String::as_str), Some("expectations_ok"));
    assert_eq!(rows.len(), 8);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let k_error = col("max_abs_k_error");
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), header.len());
        assert_eq!(r[0], i.to_string(), "grid order");
        // The first key outermost, the seeds innermost.
        assert_eq!(r[1], ["1", "2"][i % 2]);
        assert_eq!(r[2], ["5.0", "20.0"][i / 4]);
        assert_eq!(r[3], ["6.0", "8.0"][(i / 2) % 2]);
        let e: f64 = r[k_error].parse().unwrap();
        assert!(e.is_finite() && e > 0.0, "{e}");
    }
    // The seeds change the run (the default sensors are noisy), and so does the gain.
    assert_ne!(rows[0][4..], rows[1][4..]);
    assert_ne!(rows[0][k_error], rows[4][k_error]);
    // One thread gives the same rows, byte for byte.
    let (h1, rows1) = args("1", "j1.csv");
    assert_eq!((h1, rows1), (header, rows));
    assert_eq!(
        std::fs::read(d.join("j1.csv")).unwrap(),
        std::fs::read(d.join("j2.csv")).unwrap()
    );
    assert_eq!(common::leftovers(d), Vec::<String>::new());
}

#[test]
fn values_with_commas_repeated_keys_and_ranges_of_seeds() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "s.toml", "s", 0.05);
    let o = zmp(
        &[
            "sweep",
            "s.toml",
            "--set",
            "sim.joints.knee.servo.reference={ kind = \"sine\", amplitude = 0.1, frequency = 1.0 }",
            "--set",
            "sim.joints.knee.servo.reference={ kind = \"sine\", amplitude = 0.3, frequency = 2.0 }",
            "--set",
            "sim.controller.gain=[],10.0",
            "--seeds",
            "3..5",
        ],
        d,
    );
    // `[]` is not a gain: refused, naming the key and the value, before anything runs.
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("sim.controller.gain=[]: "),
        "{}",
        stderr(&o)
    );
    assert!(stdout(&o).is_empty(), "nothing ran: {}", stdout(&o));

    let o = zmp(
        &[
            "sweep",
            "s.toml",
            "--set",
            "sim.joints.knee.servo.reference={ kind = \"sine\", amplitude = 0.1, frequency = 1.0 },{ kind = \"sine\", amplitude = 0.3, frequency = 2.0 }",
            "--set",
            "sim.controller.gain=10.0",
            "--seeds",
            "3..5",
            "-o",
            "rows.csv",
        ],
        d,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (header, rows) = read_csv(&d.join("rows.csv"));
    assert_eq!(header[2], "sim.joints.knee.servo.reference");
    assert_eq!(rows.len(), 6);
    let seeds: Vec<&str> = rows.iter().map(|r| r[1].as_str()).collect();
    assert_eq!(seeds, ["3", "4", "5", "3", "4", "5"]);
    let reference: serde_json::Value = serde_json::from_str(&rows[3][2]).unwrap();
    assert_eq!(reference["amplitude"], 0.3);
    assert_eq!(reference["kind"], "sine");

    // `--seeds` and `--set sim.seed` together are refused; so is a bad range.
    for bad in [
        &["--set", "sim.seed=1,2", "--seeds", "1,2"][..],
        &["--set", GAINS, "--seeds", "5..1"][..],
        &["--set", "sim.dt=0.001,-1"][..],
    ] {
        let o = zmp(&[&["sweep", "s.toml"][..], bad].concat(), d);
        assert_eq!(o.status.code(), Some(2), "{bad:?}: {}", stderr(&o));
    }
    let o = zmp(&["sweep", "s.toml", "--set", "sim.dt=0.001,-1"], d);
    assert!(
        stderr(&o).contains("sim.dt=-1: s.toml: ") && stderr(&o).contains("`sim.dt`"),
        "{}",
        stderr(&o)
    );
}

/// SIGINT in the middle of a sweep: the runs under way stop, every finished row is in the
/// file (complete, in grid order), exit 1.
#[test]
fn sigint_mid_sweep_keeps_every_finished_row() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "s.toml", "s", 0.5);
    let child = spawn(
        &[
            "sweep", "s.toml", "--set", GAINS, "--seeds", "1..50", "-j", "2", "-o", "rows.csv",
        ],
        d,
    );
    // The header and at least three rows.
    wait_for_lines(&common::temp_of(d, "rows.csv", &child), 4);
    signal(&child, "INT");
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("interrupted: "), "{}", stderr(&o));
    assert_eq!(common::leftovers(d), Vec::<String>::new());
    let (header, rows) = read_csv(&d.join("rows.csv"));
    assert!(rows.len() >= 3 && rows.len() < 100, "{} rows", rows.len());
    assert!(
        stderr(&o).contains(&format!(
            "interrupted: {} of 100 rows written to rows.csv",
            rows.len()
        )),
        "{}",
        stderr(&o)
    );
    for r in &rows {
        assert_eq!(r.len(), header.len());
        assert!(r[header.len() - 1] == "true" || r[header.len() - 1] == "false");
    }
    let indices: Vec<usize> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert!(indices.windows(2).all(|w| w[0] < w[1]), "{indices:?}");
}

#[test]
fn the_robustness_map_is_drawn_over_two_keys() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "s.toml", "s", 0.05);
    for map in ["map.png", "map.svg"] {
        let o = zmp(
            &[
                "sweep", "s.toml", "--set", GAINS, "--set", KP, "--seeds", "1,2", "-j", "2",
                "--plot", map,
            ],
            d,
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert_eq!(stdout(&o).lines().count(), 9, "the rows on stdout");
        let bytes = std::fs::read(d.join(map)).unwrap();
        assert!(bytes.len() > 5000, "{map}: {} bytes", bytes.len());
    }
    assert!(
        std::fs::read(d.join("map.png"))
            .unwrap()
            .starts_with(b"\x89PNG")
    );
    let svg = std::fs::read_to_string(d.join("map.svg")).unwrap();
    assert!(svg.contains("sim.controller.gain") && svg.contains("max_abs_k_error"));
    // Refused before anything runs: one key, an unknown figure, an unknown format.
    for bad in [
        &["--set", GAINS, "--plot", "one.png"][..],
        &[
            "--set",
            GAINS,
            "--set",
            KP,
            "--plot",
            "x.png",
            "--plot-figure",
            "nope",
        ][..],
        &["--set", GAINS, "--set", KP, "--plot", "x.gif"][..],
    ] {
        let o = zmp(&[&["sweep", "s.toml"][..], bad].concat(), d);
        assert_eq!(o.status.code(), Some(2), "{bad:?}: {}", stderr(&o));
        assert!(stdout(&o).is_empty());
    }
    let o = zmp(
        &[
            "sweep",
            "s.toml",
            "--set",
            GAINS,
            "--set",
            KP,
            "--plot",
            "x.png",
            "--plot-figure",
            "nope",
        ],
        d,
    );
    assert!(stderr(&o).contains("taps_survived"), "{}", stderr(&o));
}
