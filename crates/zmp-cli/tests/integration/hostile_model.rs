//! `zmp validate` on hostile models (issue 10, defects 1, 2, 5 and 10): the real binary
//! exits 2 with a message naming the element, file or key, within a few seconds (before, a
//! cyclic URDF grew to 3.5 GB and aborted, a 40,000-deep one overflowed the stack).

use crate::common;

use std::path::Path;
use std::process::Output;
use std::time::Duration;

/// `zmp validate scenario.toml` in `dir`, killed (and the test failed) after 20 s.
fn validate(dir: &Path) -> Output {
    common::zmp_within(&["validate", "scenario.toml"], dir, Duration::from_secs(20))
}

/// A scenario naming `model` (relative to it), with `extra` TOML appended, written into a
/// fresh directory; `urdf` (if any) is written there as `model`.
fn setup(model: &str, urdf: Option<&str>, extra: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("scenario.toml"),
        format!(
            "[scenario]\nname = \"hostile\"\n\n[sim]\nmodel = \"{model}\"\nduration = 0.1\n{extra}"
        ),
    )
    .unwrap();
    if let Some(urdf) = urdf {
        std::fs::write(dir.path().join(model), urdf).unwrap();
    }
    dir
}

/// Exit 2, and stderr says each of `parts`.
fn refused(o: &Output, parts: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    for part in parts {
        assert!(err.contains(part), "`{err}` does not say `{part}`");
    }
}

fn leg() -> String {
    zmp_sim::builtin::find("builtin:leg")
        .unwrap()
        .text
        .to_owned()
}

#[test]
fn a_cyclic_urdf_is_refused() {
    // A joint from the upper link to itself: the chain walk went round it for ever.
    let urdf = leg().replace(
        "</robot>",
        r#"<joint name="spin" type="revolute"><parent link="upper"/><child link="upper"/>
        <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#,
    );
    let dir = setup("cyclic.urdf", Some(&urdf), "");
    refused(
        &validate(dir.path()),
        &[
            "cyclic.urdf",
            "joint `spin` connects link `upper` to itself",
        ],
    );
}

#[test]
fn a_deeply_nested_urdf_is_refused() {
    let urdf = format!(
        "<robot name=\"deep\">{}{}</robot>",
        "<a>".repeat(40_000),
        "</a>".repeat(40_000)
    );
    let dir = setup("deep.urdf", Some(&urdf), "");
    refused(
        &validate(dir.path()),
        &["deep.urdf", "elements nested more than 64 deep"],
    );
}

#[test]
fn a_model_that_is_not_a_regular_file_is_refused() {
    let dir = setup("models", None, "");
    std::fs::create_dir(dir.path().join("models")).unwrap();
    refused(
        &validate(dir.path()),
        &["models", "not a regular file (a directory)"],
    );
    let dir = setup("/dev/zero", None, "");
    refused(
        &validate(dir.path()),
        &["/dev/zero", "not a regular file (a character device)"],
    );
}

#[test]
fn an_initial_angle_outside_the_limits_names_its_line_and_key() {
    let dir = setup(
        "leg.urdf",
        Some(&leg()),
        "\n[sim.joints.knee]\ninitial = 2.0\n",
    );
    refused(
        &validate(dir.path()),
        &[
            "sim.joints.knee.initial",
            "scenario.toml:9:",
            "takes joint `knee` to 2 rad, outside its limits [-1.5, 1.5] rad",
        ],
    );
}
