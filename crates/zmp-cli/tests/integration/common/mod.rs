//! Helpers of the CLI tests that run the real binary and send it signals.

#![allow(dead_code)] // each test file uses some of them

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs `zmp args` in `dir`.
pub fn zmp(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_zmp"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

/// Stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A leg scenario of `duration` seconds named `name`, written to `dir/file`.
pub fn scenario(dir: &Path, file: &str, name: &str, duration: f64) -> PathBuf {
    let text = format!(
        r#"
[scenario]
name = "{name}"
description = "a leg run for the CLI tests"

[sim]
model = "builtin:leg"
duration = {duration}
seed = 7

[sim.joints.knee.servo]
kp = 8.0
kd = 0.3
reference = {{ kind = "sine", amplitude = 0.2, frequency = 1.0 }}
"#
    );
    let path = dir.join(file);
    std::fs::write(&path, text).unwrap();
    path
}

/// Starts `zmp args` in `dir` with stderr captured.
pub fn spawn(args: &[&str], dir: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_zmp"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// The temporary and lock files in `dir` (`*.partial*`, `*.lock`): a finished write leaves
/// none.
pub fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".partial") || n.ends_with(".lock"))
        .collect()
}

/// The temporary file of the `zmp` process `child` for `target` in `dir`.
pub fn temp_of(dir: &Path, target: &str, child: &Child) -> PathBuf {
    dir.join(format!("{target}.{}.partial", child.id()))
}

/// Waits until `path` holds at least `bytes` bytes (a running log growing chunk by chunk).
pub fn wait_for_size(path: &Path, bytes: u64) {
    let start = Instant::now();
    while std::fs::metadata(path).map_or(true, |m| m.len() < bytes) {
        assert!(
            start.elapsed().as_secs() < 180,
            "{} never reached {bytes} bytes",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Sends `signal` (`TERM`, `HUP`, `INT`, `KILL`) to the child.
pub fn signal(child: &Child, signal: &str) {
    let sent = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
}

/// The messages the mcap crate's standard reader (`MessageStream`) yields before its first
/// error, and that error if there is one.
pub fn stream(bytes: &[u8]) -> (usize, Option<String>) {
    let mut n = 0;
    let stream = match mcap::MessageStream::new(bytes) {
        Ok(s) => s,
        Err(e) => return (0, Some(e.to_string())),
    };
    for m in stream {
        match m {
            Ok(_) => n += 1,
            Err(e) => return (n, Some(e.to_string())),
        }
    }
    (n, None)
}

/// Runs `zmp args` in `dir`, killed (and the test failed) after `limit`: for inputs that
/// once hung or grew without bound.
pub fn zmp_within(args: &[&str], dir: &Path, limit: Duration) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_zmp"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let start = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("zmp {args:?} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

/// Waits until `path` holds at least `lines` complete lines (a sweep's CSV growing row by row).
pub fn wait_for_lines(path: &Path, lines: usize) {
    let start = Instant::now();
    while std::fs::read(path).map_or(true, |b| b.iter().filter(|c| **c == b'\n').count() < lines) {
        assert!(
            start.elapsed().as_secs() < 180,
            "{} never reached {lines} lines",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}
