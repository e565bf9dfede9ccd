//! Every configuration problem is refused before anything runs, at its own place, with exit
//! 2 (issue 31, items 1, 5 and 7), and `zmp validate` finds each one a scenario file holds:
//! one table, run through the real binary.

use crate::common;

use std::time::Duration;

use common::{stderr, zmp, zmp_within};

/// A leg scenario of `duration` s, with `extra` TOML after its `[sim]` keys.
fn leg(duration: f64, extra: &str) -> String {
    format!(
        "[scenario]\nname = \"s\"\n\n[sim]\nmodel = \"builtin:leg\"\nduration = {duration}\n{extra}"
    )
}

/// One case: the files it needs in an empty directory, the command, whether `zmp validate
/// s.toml` must refuse it too, and what stderr must say.
struct Case {
    name: &'static str,
    files: Vec<(&'static str, Vec<u8>)>,
    args: &'static [&'static str],
    validate: bool,
    says: &'static [&'static str],
}

fn cases() -> Vec<Case> {
    let urdf = zmp_sim::builtin::find("builtin:leg").unwrap().text;
    // The knee renamed to a name that is no protobuf identifier.
    let dashed = urdf.replace("\"knee\"", "\"knee-1\"");
    assert_ne!(dashed, urdf, "the leg's knee joint is named \"knee\"");
    let protobuf = "[scenario]\nname = \"s\"\n\n[output]\nencoding = \"protobuf\"\n\n[sim]\n\
                    model = \"dashed.urdf\"\nduration = 0.05\n";
    let mut not_utf8 = b"[scenario]\nname = \"".to_vec();
    not_utf8.extend_from_slice(b"\xff\"\n");
    vec![
        Case {
            name: "a protobuf log whose joint name is no identifier",
            files: vec![
                ("s.toml", protobuf.into()),
                ("dashed.urdf", dashed.into_bytes()),
            ],
            args: &["run", "s.toml", "--no-plots", "-o", "x.mcap"],
            validate: true,
            says: &[
                "s.toml:5:12: `output.encoding`: the protobuf log cannot be written",
                "`knee-1` is not a protobuf field name",
            ],
        },
        Case {
            name: "a fault's unknown joint",
            files: vec![(
                "s.toml",
                leg(
                    0.05,
                    "\n[[sim.faults]]\nkind = \"encoder_stale\"\njoint = \"elbow\"\nstart = 0.01\n",
                )
                .into(),
            )],
            args: &["run", "s.toml", "--no-plots", "-o", "x.mcap"],
            validate: true,
            says: &[
                "s.toml:10:9: `sim.faults.0.joint`",
                "joint `elbow` not found in the model",
            ],
        },
        Case {
            name: "a scenario that is not UTF-8",
            files: vec![("s.toml", not_utf8)],
            args: &["run", "s.toml", "--no-plots", "-o", "x.mcap"],
            validate: true,
            says: &["s.toml:2:9: not UTF-8: byte 19 (0xff) is not valid UTF-8"],
        },
        Case {
            name: "a directory as the scenario",
            files: vec![("s.toml/inside", b"x".to_vec())],
            args: &["run", "s.toml", "--no-plots", "-o", "x.mcap"],
            validate: true,
            says: &["s.toml: is a directory, not a scenario file"],
        },
        Case {
            name: "no [scenario] table",
            files: vec![(
                "s.toml",
                b"[sim]\nmodel = \"builtin:leg\"\nduration = 1.0\n".to_vec(),
            )],
            args: &["run", "s.toml", "--no-plots", "-o", "x.mcap"],
            validate: true,
            says: &["s.toml:1:1: no `[scenario]` table"],
        },
        Case {
            name: "an output whose parent is a file",
            files: vec![
                ("s.toml", leg(0.05, "").into()),
                ("notes.txt", b"mine".to_vec()),
            ],
            args: &["run", "s.toml", "--no-plots", "-o", "notes.txt/x.mcap"],
            validate: false,
            says: &["notes.txt: is a file, not a directory: notes.txt/x.mcap cannot be written"],
        },
        Case {
            name: "--plots holding the run's own log",
            files: vec![("s.toml", leg(600.0, "").into())],
            args: &["run", "s.toml", "-o", "P/x.mcap", "--plots", "P"],
            validate: false,
            says: &["P: holds the log of this command (P/x.mcap)"],
        },
        Case {
            name: "a sweep's CSV and map at one path",
            files: vec![("s.toml", leg(600.0, "").into())],
            args: &[
                "sweep",
                "s.toml",
                "--set",
                "sim.controller.gain=5,10",
                "--set",
                "sim.seed=1,2",
                "-o",
                "out.svg",
                "--plot",
                "out.svg",
            ],
            validate: false,
            says: &["out.svg: is also the CSV of this command (out.svg)"],
        },
        Case {
            name: "a tap of 1e308 N",
            files: vec![(
                "s.toml",
                leg(
                    1.0,
                    "\n[[sim.disturbances]]\nkind = \"pulse\"\npoint = \"A\"\ntime = 0.5\n\
                     duration = 0.02\nforce = [1e308, 0.0, 0.0]\n",
                )
                .into(),
            )],
            args: &["run", "s.toml", "--no-plots", "-o", "x.mcap"],
            validate: true,
            says: &[
                "`sim.disturbances.0.force`: is too large: |force| = 1e308 N, over the bound of \
                 1e6 N",
            ],
        },
    ]
}

#[test]
fn each_configuration_problem_is_refused_at_its_place_with_exit_2() {
    for case in cases() {
        let dir = tempfile::tempdir().unwrap();
        for (name, bytes) in &case.files {
            let path = dir.path().join(name);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, bytes).unwrap();
        }
        let before = listing(dir.path());
        // Refused before running: a run would take minutes (600 s scenarios).
        let o = zmp_within(case.args, dir.path(), Duration::from_secs(60));
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{}: {e}", case.name);
        for s in case.says {
            assert!(e.contains(s), "{}: `{s}` not in: {e}", case.name);
        }
        assert_eq!(
            listing(dir.path()),
            before,
            "{}: nothing written",
            case.name
        );
        if case.validate {
            let o = zmp(&["validate", "s.toml"], dir.path());
            let e = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "validate, {}: {e}", case.name);
            for s in case.says {
                assert!(e.contains(s), "validate, {}: `{s}` not in: {e}", case.name);
            }
        }
    }
}

/// Every path under `dir`, sorted.
fn listing(dir: &std::path::Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            out.push(path.strip_prefix(dir).unwrap().display().to_string());
            if path.is_dir() {
                stack.push(path);
            }
        }
    }
    out.sort();
    out
}
