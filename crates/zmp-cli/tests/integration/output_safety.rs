//! Output safety (issue 10, defects 7 and 10): no output over an input of the run, no name
//! of the user's that leads outside `out/`, no silent replacement of an earlier log, a
//! failed write that names the path and the OS error and leaves nothing behind, and `zmp
//! plot` refusing what is not an MCAP file before reading it.

use crate::common;

use std::time::Instant;

use common::{scenario, stderr, zmp};

#[test]
fn a_run_never_writes_over_its_scenario_or_model() {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario(dir.path(), "s.toml", "s", 0.05);
    let text = std::fs::read_to_string(&path).unwrap();
    let o = zmp(&["run", "s.toml", "-o", "s.toml", "--force"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "s.toml: is the scenario file of this run (s.toml): refusing to write over it"
        ),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        text,
        "the scenario is intact"
    );

    // Through a symlink, and the model file.
    std::os::unix::fs::symlink("s.toml", dir.path().join("link.mcap")).unwrap();
    let o = zmp(&["run", "s.toml", "-o", "link.mcap", "--force"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let urdf = zmp_sim::builtin::find("builtin:leg").unwrap().text;
    std::fs::write(dir.path().join("my.urdf"), urdf).unwrap();
    std::fs::write(&path, text.replace("builtin:leg", "my.urdf")).unwrap();
    let o = zmp(
        &["run", "s.toml", "-o", "my.urdf", "--force", "--no-plots"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("is the model file of this run"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("my.urdf")).unwrap(),
        urdf
    );

    // Nor a sweep's CSV.
    let o = zmp(
        &[
            "sweep",
            "s.toml",
            "--set",
            "sim.seed=1,2",
            "-o",
            "s.toml",
            "--force",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("is the scenario file of this run"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_scenario_name_cannot_lead_outside_out() {
    let dir = tempfile::tempdir().unwrap();
    let work = dir.path().join("a/b");
    std::fs::create_dir_all(&work).unwrap();
    scenario(&work, "s.toml", "../../x", 0.05);
    let o = zmp(&["run", "s.toml"], &work);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(work.join("out/x.mcap").is_file());
    assert!(work.join("out/x-plots/fig10_momentum.png").is_file());
    assert!(!dir.path().join("x.mcap").exists() && !dir.path().join("a/x.mcap").exists());
}

#[test]
fn an_existing_log_or_plot_directory_is_replaced_only_with_force() {
    let dir = tempfile::tempdir().unwrap();
    scenario(dir.path(), "s.toml", "s", 0.05);
    std::fs::write(dir.path().join("x.mcap"), "an earlier log").unwrap();
    let o = zmp(&["run", "s.toml", "-o", "x.mcap", "--no-plots"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "x.mcap: already exists: refusing to replace it (--force replaces a finished MCAP \
             log)"
        ),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read(dir.path().join("x.mcap")).unwrap(),
        b"an earlier log"
    );
    // Not a finished log: even --force keeps it.
    let force = ["run", "s.toml", "-o", "x.mcap", "--no-plots", "--force"];
    let o = zmp(&force, dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("x.mcap: is not a finished MCAP log"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read(dir.path().join("x.mcap")).unwrap(),
        b"an earlier log"
    );
    std::fs::remove_file(dir.path().join("x.mcap")).unwrap();
    let o = zmp(&force[..5], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = zmp(&force, dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        std::fs::read(dir.path().join("x.mcap"))
            .unwrap()
            .starts_with(mcap::MAGIC)
    );

    // A non-empty directory zmp did not make: refused, even with --force.
    std::fs::create_dir(dir.path().join("mine")).unwrap();
    std::fs::write(dir.path().join("mine/notes.txt"), "mine").unwrap();
    let o = zmp(&["plot", "x.mcap", "-o", "mine", "--force"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("mine: is a directory zmp did not make"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read_dir(dir.path().join("mine")).unwrap().count(),
        1
    );
    // A plot directory zmp made: refused, then --force replaces the plots and keeps the rest.
    let o = zmp(&["plot", "x.mcap", "-o", "p"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::write(dir.path().join("p/notes.txt"), "mine").unwrap();
    let o = zmp(&["plot", "x.mcap", "-o", "p"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("p: already holds plots"),
        "{}",
        stderr(&o)
    );
    let o = zmp(&["plot", "x.mcap", "-o", "p", "--force"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("p/notes.txt")).unwrap(),
        "mine"
    );
    assert!(dir.path().join("p/fig10_momentum.svg").is_file());
    assert_eq!(common::leftovers(dir.path()), Vec::<String>::new());

    // A sweep's CSV likewise.
    std::fs::write(dir.path().join("rows.csv"), "index,seed\nearlier\n").unwrap();
    let sweep = ["sweep", "s.toml", "--set", "sim.seed=1,2", "-o", "rows.csv"];
    let o = zmp(&sweep, dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("rows.csv")).unwrap(),
        "index,seed\nearlier\n"
    );
    let o = zmp(&[&sweep[..], &["--force"]].concat(), dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let rows = std::fs::read_to_string(dir.path().join("rows.csv")).unwrap();
    assert_eq!(rows.lines().count(), 3, "{rows}");
}

#[test]
fn a_device_is_refused_as_a_log_and_nothing_is_left_beside_it() {
    let dir = tempfile::tempdir().unwrap();
    scenario(dir.path(), "s.toml", "s", 0.05);
    let o = zmp(&["run", "s.toml", "-o", "/dev/full", "--force"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("/dev/full: is a character device, not a regular file"),
        "{}",
        stderr(&o)
    );
    assert!(!std::path::Path::new("/dev/full.partial").exists());
}

/// A write that fails mid-run (here the file-size limit, `ulimit -f`, with SIGXFSZ ignored so
/// that the write returns EFBIG as on a full disk) names the file and the operating
/// system's error, exits 1, removes the partial file and leaves an earlier log as it was.
#[test]
fn a_failed_write_names_the_file_and_the_os_error_and_keeps_the_earlier_log() {
    let dir = tempfile::tempdir().unwrap();
    scenario(dir.path(), "short.toml", "s", 0.05);
    let o = zmp(
        &["run", "short.toml", "-o", "x.mcap", "--no-plots"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let earlier = std::fs::read(dir.path().join("x.mcap")).unwrap();
    scenario(dir.path(), "s.toml", "s", 60.0);
    let o = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!(
            "trap '' XFSZ; ulimit -f 200; exec '{}' run s.toml -o x.mcap --no-plots --force",
            env!("CARGO_BIN_EXE_zmp")
        ))
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("x.mcap.") && e.contains(".partial: File too large (os error 27)"),
        "{e}"
    );
    assert_eq!(std::fs::read(dir.path().join("x.mcap")).unwrap(), earlier);
    assert_eq!(common::leftovers(dir.path()), Vec::<String>::new());
}

/// `zmp plot` refuses a device, a directory and a file that is not MCAP before reading it
/// (`/dev/zero` was read to 2 GB before).
#[test]
fn plot_refuses_what_is_not_an_mcap_file_before_reading_it() {
    let dir = tempfile::tempdir().unwrap();
    let start = Instant::now();
    let o = zmp(&["plot", "/dev/zero", "-o", "p"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("/dev/zero: not a regular file"),
        "{}",
        stderr(&o)
    );
    assert!(start.elapsed().as_secs() < 10, "refused without reading it");
    let o = zmp(&["plot", ".", "-o", "p"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("not a regular file (a directory)"),
        "{}",
        stderr(&o)
    );
    std::fs::write(dir.path().join("zeros.mcap"), vec![0u8; 1 << 20]).unwrap();
    let o = zmp(&["plot", "zeros.mcap", "-o", "p"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o)
            .contains("zeros.mcap: not an MCAP file (it does not start with the MCAP magic bytes)"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("p").exists() && !dir.path().join("p.partial").exists());
}
