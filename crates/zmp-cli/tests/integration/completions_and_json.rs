//! `zmp completions <shell>` and the `--json` forms of `zmp list` and `zmp validate`, run on
//! the real binary.

use crate::common;

use common::{stderr, stdout, zmp};
use serde_json::Value;

/// The subcommands a completion script must offer.
const COMMANDS: [&str; 7] = [
    "run",
    "validate",
    "list",
    "plot",
    "recover",
    "sweep",
    "completions",
];

#[test]
fn completion_scripts_name_every_subcommand_and_option() {
    let dir = tempfile::tempdir().unwrap();
    for shell in ["bash", "zsh", "fish"] {
        let o = zmp(&["completions", shell], dir.path());
        assert!(o.status.success(), "{shell}: {}", stderr(&o));
        let script = stdout(&o);
        for command in COMMANDS {
            assert!(script.contains(command), "{shell} script lacks `{command}`");
        }
        // Options of the subcommands too (`zmp run --seed`, `zmp validate --json`).
        for option in ["seed", "max-steps", "json", "force"] {
            assert!(script.contains(option), "{shell} script lacks `--{option}`");
        }
    }
    // Each is a script of its shell.
    let bash = stdout(&zmp(&["completions", "bash"], dir.path()));
    assert!(
        bash.contains("complete -F") && bash.contains("_zmp()"),
        "{bash}"
    );
    let zsh = stdout(&zmp(&["completions", "zsh"], dir.path()));
    assert!(zsh.starts_with("#compdef zmp"), "{zsh}");
    let fish = stdout(&zmp(&["completions", "fish"], dir.path()));
    assert!(fish.contains("complete -c zmp"), "{fish}");
}

#[test]
fn the_bash_script_is_valid_bash() {
    let dir = tempfile::tempdir().unwrap();
    let o = zmp(&["completions", "bash"], dir.path());
    let path = dir.path().join("zmp.bash");
    std::fs::write(&path, &o.stdout).unwrap();
    // `bash -n`: parse without running. Source it and ask for the completion function.
    let check = std::process::Command::new("bash")
        .arg("-c")
        .arg(format!(
            "set -e; bash -n '{0}'; source '{0}'; complete -p zmp",
            path.display()
        ))
        .output()
        .expect("bash runs");
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    assert!(String::from_utf8_lossy(&check.stdout).contains("_zmp"));
}

#[test]
fn an_unknown_shell_is_a_usage_error() {
    let dir = tempfile::tempdir().unwrap();
    let o = zmp(&["completions", "tcsh"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("bash"), "{}", stderr(&o));
}

#[test]
fn list_json_lists_every_builtin_with_its_description() {
    let dir = tempfile::tempdir().unwrap();
    let o = zmp(&["list", "--json"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).expect("list --json prints JSON");
    let scenarios = v["scenarios"].as_array().unwrap();
    let names: Vec<&str> = scenarios
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    let expected: Vec<&str> = zmp_scenario::assets::SCENARIOS
        .iter()
        .map(|a| a.name)
        .collect();
    assert_eq!(names, expected);
    for s in scenarios {
        assert!(s["error"].is_null(), "{s}");
        assert!(!s["description"].as_str().unwrap().is_empty(), "{s}");
    }
    let models: Vec<&str> = v["models"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap())
        .collect();
    assert_eq!(
        models,
        [
            "builtin:leg",
            "builtin:leg3",
            "builtin:pendulum",
            "builtin:biped"
        ]
    );
    // The text form names the same scenarios.
    let text = stdout(&zmp(&["list"], dir.path()));
    for name in names {
        assert!(text.contains(name), "{name}");
    }
}

#[test]
fn validate_json_describes_the_run_or_the_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::scenario(dir.path(), "ok.toml", "json-ok", 0.25);
    let o = zmp(&["validate", path.to_str().unwrap(), "--json"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).expect("validate --json prints JSON");
    assert_eq!(v["ok"], true);
    assert_eq!(v["name"], "json-ok");
    assert_eq!(v["model"], "builtin:leg");
    assert_eq!(v["joints"], serde_json::json!(["ankle", "knee"]));
    assert_eq!(v["duration"], 0.25);
    assert_eq!(
        v["ticks"],
        (0.25 / v["dt"].as_f64().unwrap()).round() as u64
    );

    // A bad value: exit 2 as without --json, the error on stderr and in the JSON.
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "[scenario]\nname = \"bad\"\n[sim]\nmodel = \"builtin:leg\"\ndt = -1.0\n",
    )
    .unwrap();
    let o = zmp(&["validate", bad.to_str().unwrap(), "--json"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).expect("a refusal is JSON too");
    assert_eq!(v["ok"], false);
    assert_eq!(v["exit_code"], 2);
    let error = v["error"].as_str().unwrap();
    assert!(error.contains("sim.dt"), "{error}");
    assert!(stderr(&o).contains(error), "{}", stderr(&o));

    // A missing file.
    let o = zmp(&["validate", "no-such.toml", "--json"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["ok"], false);
}
