//! Killed runs (issue 10, defect 6): SIGTERM and SIGHUP end a run like Ctrl-C (exit 1, the
//! log finished and indexed); after SIGKILL every closed chunk of the log survives, for the
//! standard mcap reader, `zmp recover` and `zmp plot`; an interrupted run never replaces an
//! earlier log.

use crate::common;

use common::{scenario, signal, spawn, stderr, stdout, stream, wait_for_size, zmp};

/// The log of a long run, killed with SIGKILL once its partial file holds several chunks:
/// the standard reader reads every message of the closed chunks (and then reports the cut),
/// `zmp recover` keeps exactly those in a finished, indexed log, and `zmp plot` draws them
/// with a warning.
#[test]
fn sigkill_leaves_every_closed_chunk_readable() {
    killed_log_reads_back("json");
}

/// The same in the protobuf encoding (`zmp run --encoding protobuf`).
#[test]
fn sigkill_leaves_every_closed_chunk_of_a_protobuf_log_readable() {
    killed_log_reads_back("protobuf");
}

fn killed_log_reads_back(encoding: &str) {
    let dir = tempfile::tempdir().unwrap();
    scenario(dir.path(), "long.toml", "long", 600.0);
    let mut child = spawn(
        &[
            "run",
            "long.toml",
            "-o",
            "k.mcap",
            "--no-plots",
            "--encoding",
            encoding,
        ],
        dir.path(),
    );
    let partial = common::temp_of(dir.path(), "k.mcap", &child);
    let partial_name = partial.file_name().unwrap().to_str().unwrap().to_owned();
    wait_for_size(&partial, 400_000);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    assert!(
        !dir.path().join("k.mcap").exists(),
        "a killed run leaves only its partial log"
    );

    let bytes = std::fs::read(&partial).unwrap();
    let (read, error) = stream(&bytes);
    assert!(
        error.is_some(),
        "the killed log has no end: the reader says so"
    );
    // 11 messages a tick (and 4 more every 10th): several chunks' worth of ticks.
    assert!(
        read > 11 * 500,
        "the standard reader got {read} messages ({error:?})"
    );

    let o = zmp(&["recover", &partial_name, "-o", "r.mcap"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains(&format!("kept {read} messages in ")), "{out}");
    assert!(out.contains("the input was cut at byte "), "{out}");
    let recovered = std::fs::read(dir.path().join("r.mcap")).unwrap();
    let summary = mcap::Summary::read(&recovered)
        .unwrap()
        .expect("the recovered log is indexed");
    assert_eq!(summary.stats.unwrap().message_count, read as u64);
    assert!(
        summary
            .channels
            .values()
            .all(|c| c.message_encoding == encoding),
        "{encoding}"
    );
    assert_eq!(
        summary.attachment_indexes.len(),
        2,
        "URDF and scenario kept"
    );
    assert_eq!(summary.metadata_indexes.len(), 1);
    assert_eq!(
        stream(&recovered),
        (read, None),
        "every message, and a proper end"
    );

    let o = zmp(&["plot", &partial_name, "-o", "plots"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning") && stderr(&o).contains("truncated"),
        "{}",
        stderr(&o)
    );
    assert!(dir.path().join("plots/fig10_momentum.png").exists());
    assert!(dir.path().join("plots/fig10_momentum.svg").exists());

    // Recovering a finished log changes nothing it holds.
    let o = zmp(&["recover", "r.mcap", "-o", "rr.mcap"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("nothing was cut"), "{}", stdout(&o));
}

/// SIGTERM and SIGHUP stop a run as Ctrl-C does: exit 1, "interrupted", and a finished log
/// with a summary section at the log path (no partial file left).
#[test]
fn sigterm_and_sighup_end_a_run_with_a_finished_log() {
    for sig in ["TERM", "HUP"] {
        let dir = tempfile::tempdir().unwrap();
        scenario(dir.path(), "long.toml", "long", 600.0);
        let child = spawn(
            &["run", "long.toml", "-o", "s.mcap", "--no-plots"],
            dir.path(),
        );
        wait_for_size(&common::temp_of(dir.path(), "s.mcap", &child), 100_000);
        signal(&child, sig);
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(1), "SIG{sig}: {}", stderr(&out));
        assert!(
            stderr(&out).contains("interrupted"),
            "SIG{sig}: {}",
            stderr(&out)
        );
        let bytes = std::fs::read(dir.path().join("s.mcap")).unwrap();
        let summary = mcap::Summary::read(&bytes)
            .unwrap()
            .expect("finished and indexed");
        let count = summary.stats.unwrap().message_count;
        assert!(count > 0);
        assert_eq!(stream(&bytes), (count as usize, None), "SIG{sig}");
        assert_eq!(common::leftovers(dir.path()), Vec::<String>::new());
    }
}

/// An interrupted run (even with --force) leaves an earlier log as it was: its own finished
/// log stays at `<log>.<pid>.partial`, which the message names.
#[test]
fn an_interrupted_run_never_replaces_an_earlier_log() {
    let dir = tempfile::tempdir().unwrap();
    scenario(dir.path(), "short.toml", "short", 0.2);
    let o = zmp(
        &["run", "short.toml", "-o", "x.mcap", "--no-plots"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let earlier = std::fs::read(dir.path().join("x.mcap")).unwrap();
    scenario(dir.path(), "long.toml", "long", 600.0);
    let child = spawn(
        &["run", "long.toml", "-o", "x.mcap", "--no-plots", "--force"],
        dir.path(),
    );
    let kept = common::temp_of(dir.path(), "x.mcap", &child);
    wait_for_size(&kept, 100_000);
    signal(&child, "INT");
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let e = stderr(&out);
    assert!(
        e.contains(&format!(
            "{} holds the run up to the stop",
            kept.file_name().unwrap().to_str().unwrap()
        )),
        "{e}"
    );
    assert!(e.contains("is not replaced by an interrupted run"), "{e}");
    assert_eq!(std::fs::read(dir.path().join("x.mcap")).unwrap(), earlier);
    let kept = std::fs::read(&kept).unwrap();
    assert!(
        mcap::Summary::read(&kept).unwrap().is_some(),
        "a finished log"
    );
}
