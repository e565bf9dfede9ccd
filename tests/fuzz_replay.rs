//! Replays the saved fuzz inputs on the stable toolchain: every file of
//! `fuzz/corpus/<target>/` and `fuzz/regressions/<target>/` through the target's body
//! (`zmp_tests::fuzz`), the same code the libFuzzer targets in `fuzz/` run.
//!
//! Each target runs in a child process (this binary with `--child <target> <first>`), so an
//! input that overflows the stack, aborts or runs away is reported by name instead of taking
//! the whole test down; the parent restarts the child after it. An input that makes no
//! progress for [`STALL`] counts as a failure (a hang or unbounded allocation). Exit status 1
//! if any input failed, with the list.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use zmp_tests::fuzz::{TARGETS, run};

/// The longest one input may take.
const STALL: Duration = Duration::from_secs(20);

/// The saved inputs of `target`, corpus first, each list sorted.
fn inputs(target: &str) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz");
    let mut all = Vec::new();
    for kind in ["corpus", "regressions"] {
        let Ok(dir) = std::fs::read_dir(root.join(kind).join(target)) else {
            continue;
        };
        let mut files: Vec<PathBuf> = dir
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.is_file())
            .collect();
        files.sort();
        all.extend(files);
    }
    all
}

/// Child mode: replays the inputs of `target` from index `first`, announcing each on stdout.
fn child(target: &str, first: usize) -> ExitCode {
    let mut out = std::io::stdout();
    for (i, path) in inputs(target).iter().enumerate().skip(first) {
        let data = std::fs::read(path).expect("reading a saved fuzz input");
        writeln!(out, "start {i}").and_then(|()| out.flush()).ok();
        let ok = std::panic::catch_unwind(|| run(target, &data)).is_ok();
        writeln!(out, "{} {i}", if ok { "ok" } else { "fail" })
            .and_then(|()| out.flush())
            .ok();
    }
    ExitCode::SUCCESS
}

/// Why an input failed.
enum Failure {
    Panic,
    Crash(String),
    Stall,
}

/// Replays every input of `target` in child processes; returns the failures and the count.
fn replay(target: &str) -> (Vec<(PathBuf, Failure)>, usize) {
    let files = inputs(target);
    let exe = std::env::current_exe().expect("the test binary's path");
    let mut failures = Vec::new();
    let mut next = 0;
    while next < files.len() {
        let mut proc = Command::new(&exe)
            .args(["--child", target, &next.to_string()])
            .stdout(Stdio::piped())
            .spawn()
            .expect("starting the replay child");
        let stdout = proc.stdout.take().expect("the child's stdout");
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        let mut current: Option<usize> = None;
        loop {
            match rx.recv_timeout(STALL) {
                Ok(line) => {
                    let (word, index) = line.split_once(' ').unwrap_or((&line, ""));
                    let Ok(i) = index.parse::<usize>() else {
                        continue;
                    };
                    match word {
                        "start" => current = Some(i),
                        "fail" => {
                            failures.push((files[i].clone(), Failure::Panic));
                            current = None;
                            next = i + 1;
                        }
                        _ => {
                            current = None;
                            next = i + 1;
                        }
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    let status = proc.wait().expect("waiting for the replay child");
                    if let Some(i) = current {
                        failures.push((files[i].clone(), Failure::Crash(status.to_string())));
                        next = i + 1;
                    } else if !status.success() {
                        panic!("the replay child of `{target}` failed outside an input: {status}");
                    }
                    break;
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    proc.kill().ok();
                    proc.wait().ok();
                    let i = current.unwrap_or(next);
                    failures.push((files[i].clone(), Failure::Stall));
                    next = i + 1;
                    break;
                }
            }
        }
    }
    (failures, files.len())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    if let [_, flag, target, first] = args.as_slice()
        && flag == "--child"
    {
        return child(target, first.parse().expect("the first input's index"));
    }
    if args.iter().any(|a| a == "--list") {
        // `cargo test -- --list` asks a harness for its tests: this binary is one.
        println!("fuzz_replay: test");
        return ExitCode::SUCCESS;
    }
    let mut failed = Vec::new();
    for target in TARGETS {
        let start = Instant::now();
        let (failures, count) = replay(target);
        println!(
            "fuzz_replay {target}: {count} inputs, {} failed, {:.1} s",
            failures.len(),
            start.elapsed().as_secs_f64()
        );
        failed.extend(failures.into_iter().map(|(p, f)| (target, p, f)));
    }
    if failed.is_empty() {
        return ExitCode::SUCCESS;
    }
    println!("\nfuzz_replay: {} saved inputs FAIL:", failed.len());
    for (target, path, failure) in &failed {
        let why = match failure {
            Failure::Panic => "a property failed (message above)".to_owned(),
            Failure::Crash(status) => format!("the process died: {status}"),
            Failure::Stall => format!("no result within {} s", STALL.as_secs()),
        };
        println!("  {target}: {}: {why}", path.display());
    }
    ExitCode::FAILURE
}
