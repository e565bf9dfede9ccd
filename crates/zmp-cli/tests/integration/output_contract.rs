//! The output contract (issue 31, item 1) through the real binary: a writer killed at each
//! of its stages leaves no target partial, spliced or lost; two writers of one target at
//! once get a clear error, not a splice; `--force` never deletes another process's
//! `DIR.partial/`; and the same run from another directory writes the same bytes (item 6).

use crate::common;

use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Command, Output};

use common::{scenario, signal, spawn, stderr, wait_for_size, zmp};
use zmp_scenario::output::{FileKind, KILL_AT, STAGES};

/// `zmp args` in `dir`, killed (SIGKILL) by itself at `stage`.
fn killed_at(args: &[&str], dir: &Path, stage: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_zmp"))
        .args(args)
        .current_dir(dir)
        .env(KILL_AT, stage)
        .output()
        .unwrap()
}

/// The files of `dir` (not recursive), sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// One writer: the command that makes the earlier outputs, the command that replaces them
/// (another seed, so other bytes), and its targets with their kinds.
struct Writer {
    first: &'static [&'static str],
    again: &'static [&'static str],
    targets: &'static [(&'static str, FileKind)],
}

const WRITERS: [Writer; 4] = [
    Writer {
        first: &["run", "s.toml", "-o", "x.mcap", "--no-plots"],
        again: &[
            "run",
            "s.toml",
            "-o",
            "x.mcap",
            "--no-plots",
            "--force",
            "--seed",
            "9",
        ],
        targets: &[("x.mcap", FileKind::Mcap)],
    },
    Writer {
        first: &[
            "sweep",
            "s.toml",
            "--set",
            "sim.controller.gain=5,10",
            "--set",
            "sim.seed=1,2",
            "-o",
            "rows.csv",
            "--plot",
            "map.svg",
        ],
        again: &[
            "sweep",
            "s.toml",
            "--set",
            "sim.controller.gain=6,11",
            "--set",
            "sim.seed=1,2",
            "-o",
            "rows.csv",
            "--plot",
            "map.svg",
            "--force",
        ],
        targets: &[("rows.csv", FileKind::Csv), ("map.svg", FileKind::Svg)],
    },
    Writer {
        first: &["plot", "a.mcap", "-o", "P"],
        again: &["plot", "b.mcap", "-o", "P", "--force"],
        targets: &[
            ("P/fig10_momentum.svg", FileKind::Svg),
            ("P/fig10_momentum.png", FileKind::Png),
        ],
    },
    Writer {
        first: &["recover", "a.mcap", "-o", "r.mcap"],
        again: &["recover", "b.mcap", "-o", "r.mcap", "--force"],
        targets: &[("r.mcap", FileKind::Mcap)],
    },
];

/// A writer killed at each stage: every target is the earlier file, whole (before the
/// rename) or the new one, whole (after it); never partial. Then the same command without
/// the kill succeeds (a killed writer's lock file locks nothing), and the killed writer's
/// temporary files are still there, untouched.
#[test]
fn a_writer_killed_at_any_stage_loses_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "s.toml", "s", 0.1);
    for (log, seed) in [("a.mcap", "1"), ("b.mcap", "2")] {
        let o = zmp(
            &["run", "s.toml", "-o", log, "--no-plots", "--seed", seed],
            d,
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    for w in &WRITERS {
        let o = zmp(w.first, d);
        assert_eq!(o.status.code(), Some(0), "{:?}: {}", w.first, stderr(&o));
        let earlier: Vec<Vec<u8>> = w
            .targets
            .iter()
            .map(|(t, _)| std::fs::read(d.join(t)).unwrap())
            .collect();
        for stage in STAGES {
            // The earlier outputs back in place (the run after the last kill replaced them).
            for ((t, _), bytes) in w.targets.iter().zip(&earlier) {
                std::fs::write(d.join(t), bytes).unwrap();
            }
            let o = killed_at(w.again, d, stage);
            assert_eq!(
                o.status.signal(),
                Some(9),
                "{:?} at {stage}: {}",
                w.again,
                stderr(&o)
            );
            for (i, ((t, kind), before)) in w.targets.iter().zip(&earlier).enumerate() {
                let path = d.join(t);
                let now = std::fs::read(&path).unwrap();
                assert!(
                    kind.is_finished(&path).unwrap(),
                    "{t} after a kill at {stage}: not a finished {}",
                    kind.name()
                );
                // The earlier file until the first rename, the new one after it. A command
                // with more targets (a sweep's CSV and map, a plot directory's figures)
                // renames them one by one: after the first, each later one is the earlier
                // or the new file, whole either way (checked just above).
                if stage != "renamed" {
                    assert!(
                        now == *before,
                        "{t} after a kill at {stage}: not the earlier file"
                    );
                } else if i == 0 {
                    assert!(
                        now != *before,
                        "{t} after a kill at {stage}: not the new file"
                    );
                }
            }
            let left = names(d);
            let o = zmp(w.again, d);
            assert_eq!(
                o.status.code(),
                Some(0),
                "{:?} after {stage}: {}",
                w.again,
                stderr(&o)
            );
            // The killed writer's temporary files stay; the new writer left none of its own.
            let after = names(d);
            for name in &left {
                if name.contains(".partial") {
                    assert!(after.contains(name), "{name} was removed");
                }
            }
            let new_partials = after
                .iter()
                .filter(|n| n.contains(".partial") && !left.contains(n))
                .count();
            assert_eq!(new_partials, 0, "{after:?}");
        }
    }
}

/// Two `zmp run -o same.mcap --force` at once: the second is refused at once with an error
/// naming the first's process, and the log is the first run's alone, whole.
#[test]
fn a_second_writer_of_the_same_log_is_refused_not_spliced() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "long.toml", "long", 600.0);
    let first = spawn(
        &[
            "run",
            "long.toml",
            "-o",
            "same.mcap",
            "--no-plots",
            "--force",
        ],
        d,
    );
    let temp = d.join(format!("same.mcap.{}.partial", first.id()));
    wait_for_size(&temp, 100_000);
    let o = zmp(
        &[
            "run",
            "long.toml",
            "-o",
            "same.mcap",
            "--no-plots",
            "--force",
            "--seed",
            "3",
        ],
        d,
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!(
            "same.mcap: another writer (process {}) is writing it now",
            first.id()
        )),
        "{}",
        stderr(&o)
    );
    signal(&first, "INT");
    let out = first.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let bytes = std::fs::read(d.join("same.mcap")).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("finished");
    let meta = &summary.metadata_indexes;
    assert_eq!(meta.len(), 1, "one run's metadata, not two");
    assert_eq!(
        names(d),
        ["long.toml", "same.mcap"],
        "no lock or temporary file left"
    );
}

/// `--plots DIR --force` never deletes `DIR.partial/` (another process's, or a killed one's).
#[test]
fn force_never_deletes_an_existing_partial_directory() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "s.toml", "s", 0.05);
    std::fs::create_dir(d.join("P.partial")).unwrap();
    std::fs::write(d.join("P.partial/kept.svg"), "<svg>").unwrap();
    for _ in 0..2 {
        let o = zmp(
            &["run", "s.toml", "-o", "x.mcap", "--plots", "P", "--force"],
            d,
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    assert_eq!(
        std::fs::read(d.join("P.partial/kept.svg")).unwrap(),
        b"<svg>"
    );
    assert!(d.join("P/fig10_momentum.svg").is_file());
}

/// The metadata names the scenario by its file name, so the same run from another
/// directory, through another spelling of its path, writes the same bytes.
#[test]
fn the_same_run_from_another_directory_writes_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir_all(d.join("a/b")).unwrap();
    scenario(&d.join("a/b"), "s.toml", "s", 0.05);
    let abs = d.join("a/b/s.toml");
    let runs = [
        (d.to_path_buf(), "a/b/s.toml".to_owned(), "one.mcap"),
        (d.join("a"), "./b/../b/s.toml".to_owned(), "../two.mcap"),
        (d.join("a/b"), abs.display().to_string(), "../../three.mcap"),
    ];
    for (cwd, path, out) in &runs {
        let o = zmp(&["run", path, "-o", out, "--no-plots"], cwd);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let one = std::fs::read(d.join("one.mcap")).unwrap();
    assert_eq!(one, std::fs::read(d.join("two.mcap")).unwrap());
    assert_eq!(one, std::fs::read(d.join("three.mcap")).unwrap());
    let summary = mcap::Summary::read(&one).unwrap().unwrap();
    let index = &summary.metadata_indexes[0];
    let meta = mcap::read::metadata(&one, index).unwrap();
    assert_eq!(meta.metadata["source"], "s.toml");
}

/// An interrupted run over an earlier log keeps its own beside it, under its process's
/// temporary name, which the message names.
#[test]
fn an_interrupted_run_keeps_its_log_beside_the_earlier_one() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "short.toml", "short", 0.05);
    let o = zmp(&["run", "short.toml", "-o", "x.mcap", "--no-plots"], d);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let earlier = std::fs::read(d.join("x.mcap")).unwrap();
    scenario(d, "long.toml", "long", 600.0);
    let child = spawn(
        &["run", "long.toml", "-o", "x.mcap", "--no-plots", "--force"],
        d,
    );
    let temp = format!("x.mcap.{}.partial", child.id());
    wait_for_size(&d.join(&temp), 100_000);
    signal(&child, "INT");
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains(&format!("{temp} holds the run up to the stop")));
    assert_eq!(std::fs::read(d.join("x.mcap")).unwrap(), earlier);
    assert!(FileKind::Mcap.is_finished(&d.join(&temp)).unwrap());
}
