//! The real `zmp` binary on runs too long or of no tick: a configuration error (exit 2)
//! naming the key and its line, in bounded time, for `run`, `validate` and `sweep`; the limit
//! moves with `--max-steps`. Before: `duration = 1e9` aborted allocating 376 TB, `1e300` and
//! `dt = 1e-300` panicked ("capacity overflow"), `substeps = 1000000` hung, and `dt = 100`
//! with `duration = 6` exited 0 with every expectation passing over no tick.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::Duration;

/// Runs `zmp args` in `dir`, killed (and the test failed) after 60 s.
fn zmp(args: &[&str], dir: &Path) -> Output {
    common::zmp_within(args, dir, Duration::from_secs(60))
}

const BASE: &str = r#"[scenario]
name = "limits"

[expect]
fell = false
max_abs_k_error = 1.0

[sim]
model = "builtin:leg"
duration = 6.0
"#;

fn scenario(dir: &Path, replace: &str, with: &str) -> PathBuf {
    let path = dir.join("s.toml");
    std::fs::write(&path, BASE.replace(replace, with)).unwrap();
    path
}

fn assert_config_error(o: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {stderr}");
    assert!(stderr.contains(needle), "{needle:?} not in: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn too_long_a_run_is_a_config_error_naming_the_key_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (with, at, key) in [
        ("duration = 1e9", "s.toml:10:12", "`sim.duration`"),
        ("duration = 1e300", "s.toml:10:12", "`sim.duration`"),
        ("duration = 6.0\ndt = 1e-300", "s.toml:11:6", "`sim.dt`"),
        (
            "duration = 6.0\nsubsteps = 1000000",
            "s.toml:11:12",
            "`sim.substeps`",
        ),
    ] {
        let s = scenario(d, "duration = 6.0", with);
        let s = s.to_str().unwrap();
        for args in [
            vec!["validate", s],
            vec!["run", s, "-o", "x.mcap", "--no-plots"],
        ] {
            let o = zmp(&args, d);
            assert_config_error(&o, &format!("{at}: {key}"));
            assert_config_error(&o, "over the limit of 100000000");
            assert!(!d.join("x.mcap").exists(), "a log of a refused run");
        }
        // A sweep's scenarios are rewritten texts: the key, not the line, is the user's.
        let o = zmp(&["sweep", s, "--set", "sim.seed=1,2"], d);
        assert_config_error(&o, key);
        assert_config_error(&o, "over the limit of 100000000");
    }
}

#[test]
fn max_steps_moves_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // 0.05 s: 50 ticks × 4 substeps = 200 physics steps.
    let s = scenario(d, "duration = 6.0", "duration = 0.05");
    let s = s.to_str().unwrap();
    let o = zmp(&["validate", s, "--max-steps", "199"], d);
    assert_config_error(&o, "over the limit of 199");
    let o = zmp(&["validate", s, "--max-steps", "200"], d);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = zmp(
        &["run", s, "-o", "x.mcap", "--no-plots", "--max-steps", "199"],
        d,
    );
    assert_config_error(&o, "`sim.substeps`");
    let o = zmp(
        &["run", s, "-o", "x.mcap", "--no-plots", "--max-steps", "200"],
        d,
    );
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = zmp(
        &["sweep", s, "--set", "sim.seed=1,2", "--max-steps", "199"],
        d,
    );
    assert_config_error(&o, "over the limit of 199");
}

#[test]
fn a_run_of_no_tick_is_a_config_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let s = scenario(d, "duration = 6.0", "duration = 6.0\ndt = 100.0");
    let s = s.to_str().unwrap();
    for args in [
        vec!["validate", s],
        vec!["run", s, "-o", "x.mcap", "--no-plots"],
    ] {
        let o = zmp(&args, d);
        assert_config_error(&o, "s.toml:11:6: `sim.dt`");
        assert_config_error(&o, "gives no tick");
    }
}
