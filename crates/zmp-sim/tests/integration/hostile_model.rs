//! Hostile models and configurations (issue 10, defects 1, 2, 5 and 10): each is refused with
//! an error naming the element, file or key, in bounded time and memory. The URDFs are the
//! built-in leg with one edit each, or generated here.

use crate::common;

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use zmp_sim::model::{MAX_BYTES, MAX_DEPTH};
use zmp_sim::{AnkleControl, RobotModel, ServoConfig, SimConfig, SimError, Simulation, Waveform};

/// The built-in leg's URDF text.
fn leg() -> String {
    zmp_sim::builtin::find("builtin:leg")
        .unwrap()
        .text
        .to_owned()
}

/// `text` with `from` (which must occur exactly once) replaced by `to`.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    text.replacen(from, to, 1)
}

/// The leg with `xml` added just before `</robot>`.
fn with(xml: &str) -> String {
    edit(&leg(), "</robot>", &format!("{xml}\n</robot>"))
}

/// `f()` on another thread, which must return within 10 s (a loader that loops or blocks
/// fails the test instead of hanging it).
fn bounded<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || tx.send(f()).ok());
    rx.recv_timeout(Duration::from_secs(10))
        .expect("the loader did not return within 10 s")
}

/// The message of the model error loading `text` gives (within bounded time).
fn model_error(text: String) -> String {
    let err = bounded(move || RobotModel::from_urdf_str(&text, "hostile.urdf"))
        .expect_err("the model must be refused");
    assert!(
        matches!(err, SimError::Model { .. } | SimError::Urdf { .. }),
        "{err:?}"
    );
    err.to_string()
}

fn assert_says(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(message.contains(part), "`{message}` does not say `{part}`");
    }
}

const REVOLUTE: &str =
    r#"<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>"#;

// ---- defect 1: the graph ----------------------------------------------------------------

#[test]
fn a_joint_cycle_is_refused() {
    // upper → shank closes ankle–knee into a loop: shank would have two parents.
    let text = with(&format!(
        r#"<joint name="back" type="revolute"><parent link="upper"/><child link="shank"/>{REVOLUTE}</joint>"#
    ));
    assert_says(
        &model_error(text),
        &["link `shank` is the child of two joints, `ankle` and `back`"],
    );
    // A loop through the foot leaves no root.
    let text = with(&format!(
        r#"<joint name="back" type="revolute"><parent link="upper"/><child link="foot"/>{REVOLUTE}</joint>"#
    ));
    assert_says(&model_error(text), &["no root link", "cycle"]);
    // A loop apart from the chain: every link has one parent, but the root reaches neither.
    let text = with(&format!(
        r#"<link name="a"/><link name="b"/>
        <joint name="a_b" type="revolute"><parent link="a"/><child link="b"/>{REVOLUTE}</joint>
        <joint name="b_a" type="revolute"><parent link="b"/><child link="a"/>{REVOLUTE}</joint>"#
    ));
    assert_says(
        &model_error(text),
        &["the joints `a_b`, `b_a` form a cycle"],
    );
}

#[test]
fn a_self_loop_is_refused() {
    let text = with(&format!(
        r#"<joint name="spin" type="revolute"><parent link="upper"/><child link="upper"/>{REVOLUTE}</joint>"#
    ));
    assert_says(
        &model_error(text),
        &["joint `spin` connects link `upper` to itself"],
    );
}

#[test]
fn duplicate_names_are_refused() {
    assert_says(
        &model_error(with(r#"<link name="upper"/>"#)),
        &["link `upper` is defined twice"],
    );
    let text = edit(
        &leg(),
        r#"<joint name="point_A_joint""#,
        r#"<joint name="knee""#,
    );
    assert_says(&model_error(text), &["joint `knee` is defined twice"]);
}

#[test]
fn a_joint_to_a_missing_link_is_refused() {
    // Before: the knee and the upper link were dropped and the leg loaded with one joint.
    let text = edit(
        &leg(),
        r#"<parent link="shank"/><child link="upper"/>"#,
        r#"<parent link="shnk"/><child link="upper"/>"#,
    );
    assert_says(
        &model_error(text),
        &["joint `knee`: its parent link `shnk` does not exist"],
    );
    let text = edit(
        &leg(),
        r#"<parent link="shank"/><child link="upper"/>"#,
        r#"<parent link="shank"/><child link="uper"/>"#,
    );
    assert_says(
        &model_error(text),
        &["joint `knee`: its child link `uper` does not exist"],
    );
}

#[test]
fn more_than_one_root_is_refused() {
    assert_says(
        &model_error(with(r#"<link name="stray"/>"#)),
        &["2 root links (`foot`, `stray`)"],
    );
}

#[test]
fn a_branch_is_refused() {
    let text = with(&format!(
        r#"<link name="tail"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
        <joint name="wag" type="revolute"><parent link="shank"/><child link="tail"/>{REVOLUTE}</joint>"#
    ));
    assert_says(
        &model_error(text),
        &["link `shank` carries two actuated joints, `knee` and `wag`"],
    );
    // Below a fixed link, a joint would be dropped from the chain.
    let text = with(&format!(
        r#"<link name="x"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
        <joint name="hidden" type="revolute"><parent link="point_A"/><child link="x"/>{REVOLUTE}</joint>"#
    ));
    assert_says(
        &model_error(text),
        &["fixed link `point_A` (on joint `point_A_joint`) carries joint `hidden`"],
    );
}

#[test]
fn off_plane_geometry_is_refused() {
    let cases = [
        (
            (
                r#"<origin xyz="0 0 0.16" rpy="0 0 0"/>"#,
                r#"<origin xyz="0 0.01 0.16" rpy="0 0 0"/>"#,
            ),
            "joint `knee`: <origin> has y = 0.01 m",
        ),
        (
            (
                r#"<origin xyz="0 0 0.16" rpy="0 0 0"/>"#,
                r#"<origin xyz="0 0 0.16" rpy="0 0.1 0"/>"#,
            ),
            "joint `knee`: <origin> rpy must be 0",
        ),
        (
            (
                r#"<origin xyz="0 0 0.08" rpy="0 0 0"/>
      <mass value="0.35"/>"#,
                r#"<origin xyz="0 0.002 0.08" rpy="0 0 0"/>
      <mass value="0.35"/>"#,
            ),
            "link `shank`: the COM (<inertial> <origin>) has y = 0.002 m",
        ),
        (
            (
                r#"<origin xyz="0.03 0 -0.03" rpy="0 0 0"/>"#,
                r#"<origin xyz="0.03 0.01 -0.03" rpy="0 0 0"/>"#,
            ),
            "link `foot`: the COM (<inertial> <origin>) has y = 0.01 m",
        ),
        (
            (r#"ixx="1.2e-3" ixy="0""#, r#"ixx="1.2e-3" ixy="1e-5""#),
            "link `upper`: <inertia> has ixy = 0.00001",
        ),
        (
            (
                r#"<origin xyz="0.03 0 -0.038" rpy="0 0 0"/>"#,
                r#"<origin xyz="0.03 0 -0.038" rpy="0 0 0.2"/>"#,
            ),
            "link `foot`: the sole <visual> <origin> rpy must be 0",
        ),
    ];
    for ((from, to), says) in cases {
        assert_says(&model_error(edit(&leg(), from, to)), &[says]);
    }
    // A tilted axis, and the reversed one (a sign convention the loader does not guess).
    let knee_axis = r#"<axis xyz="0 1 0"/>
    <limit lower="-1.5""#;
    for axis in ["0 1 0.001", "0 -1 0", "0 2 0"] {
        let text = edit(&leg(), knee_axis, &knee_axis.replace("0 1 0", axis));
        assert_says(
            &model_error(text),
            &["joint `knee`: the axis must be `0 1 0`"],
        );
    }
    // Within the tolerance it loads.
    let text = edit(
        &leg(),
        r#"<origin xyz="0 0 0.16" rpy="0 0 0"/>"#,
        r#"<origin xyz="0 1e-12 0.16" rpy="1e-12 0 0"/>"#,
    );
    RobotModel::from_urdf_str(&text, "near.urdf").unwrap();
}

// ---- defect 2: deep nesting and size ------------------------------------------------------

/// A robot whose root holds `depth - 1` nested unknown elements (`depth` levels in all).
fn nested(depth: usize) -> String {
    format!(
        r#"<robot name="deep">{}{}</robot>"#,
        "<a>".repeat(depth - 1),
        "</a>".repeat(depth - 1)
    )
}

#[test]
fn deep_nesting_is_refused_before_parsing() {
    // 20,000 deep segfaulted Python, 40,000 deep overflowed the CLI's stack.
    for depth in [MAX_DEPTH + 1, 20_000, 40_000, 500_000] {
        let err = bounded(move || RobotModel::from_urdf_str(&nested(depth), "deep.urdf"))
            .expect_err("refused");
        assert!(matches!(err, SimError::Urdf { .. }), "{err:?}");
        assert_says(
            &err.to_string(),
            &[
                "deep.urdf",
                &format!("elements nested more than {MAX_DEPTH} deep (line 1)"),
            ],
        );
    }
    // At the limit the text reaches the parser (and fails for having no links).
    let err = RobotModel::from_urdf_str(&nested(MAX_DEPTH), "deep.urdf").unwrap_err();
    assert!(!err.to_string().contains("nested"), "{err}");
}

#[test]
fn oversized_text_is_refused() {
    let text = edit(
        &leg(),
        "</robot>",
        &format!("<!--{}--></robot>", " ".repeat(MAX_BYTES)),
    );
    let err = RobotModel::from_urdf_str(&text, "big.urdf").unwrap_err();
    assert_says(
        &err.to_string(),
        &["big.urdf", "more than the limit of 4194304 bytes"],
    );
}

// ---- defect 5: values that are not physical -----------------------------------------------

#[test]
fn non_physical_values_are_named() {
    let shank_inertia =
        r#"<inertia ixx="7.5e-4" ixy="0" ixz="0" iyy="7.5e-4" iyz="0" izz="5.0e-5"/>"#;
    let knee_limit = r#"<limit lower="-1.5" upper="1.5" effort="2.0" velocity="10.0"/>"#;
    let cases = [
        (
            (r#"<mass value="0.35"/>"#, r#"<mass value="NaN"/>"#),
            "link `shank`: <mass value> must be finite and >= 0 (got NaN)",
        ),
        (
            (
                shank_inertia,
                &*shank_inertia.replace(r#"ixx="7.5e-4""#, r#"ixx="nan""#),
            ),
            "link `shank`: <inertia> must be finite",
        ),
        (
            (
                shank_inertia,
                &*shank_inertia.replace(r#"iyy="7.5e-4""#, r#"iyy="-7.5e-4""#),
            ),
            "link `shank`: <inertia> iyy is negative (-0.00075 kg m^2)",
        ),
        (
            // ixx > iyy + izz: no mass distribution has these moments.
            (
                shank_inertia,
                &*shank_inertia.replace(r#"ixx="7.5e-4""#, r#"ixx="9e-4""#),
            ),
            "link `shank`: <inertia> is not physical: its principal moments break the triangle inequality",
        ),
        (
            (
                knee_limit,
                &*knee_limit.replace(r#"lower="-1.5""#, r#"lower="NaN""#),
            ),
            "joint `knee`: <limit lower upper> must be finite with lower < upper (got lower = NaN",
        ),
        (
            (
                knee_limit,
                r#"<limit lower="1.5" upper="-1.5" effort="2.0" velocity="10.0"/>"#,
            ),
            "joint `knee`: <limit lower upper> must be finite with lower < upper (got lower = 1.5, upper = -1.5 rad",
        ),
        (
            (
                knee_limit,
                &*knee_limit.replace(r#"effort="2.0""#, r#"effort="NaN""#),
            ),
            "joint `knee`: <limit effort> must be finite and >= 0 (got NaN)",
        ),
        (
            (
                r#"damping="0.0005" friction="0.002""#,
                r#"damping="NaN" friction="0.002""#,
            ),
            "joint `knee`: <dynamics damping> must be finite and >= 0 (got NaN)",
        ),
        (
            (
                r#"<origin xyz="-0.045 0.035 -0.04" rpy="0 0 0"/>"#,
                r#"<origin xyz="NaN 0.035 -0.04" rpy="0 0 0"/>"#,
            ),
            "joint `corner_0_joint`: <origin> xyz must be finite",
        ),
        (
            (
                r#"<origin xyz="0 0 0.15" rpy="0 0 0"/>"#,
                r#"<origin xyz="0 inf 0.15" rpy="0 0 0"/>"#,
            ),
            "joint `point_A_joint`: <origin> xyz must be finite",
        ),
        (
            (
                r#"<box size="0.16 0.08 0.004"/>"#,
                r#"<box size="0.16 NaN 0.004"/>"#,
            ),
            "the sole box size must be finite",
        ),
    ];
    for ((from, to), says) in cases {
        assert_says(&model_error(edit(&leg(), from, to)), &[says]);
    }
}

// ---- defect 5: the configuration against the model ----------------------------------------

fn config_field(config: SimConfig) -> (String, String) {
    match Simulation::new(config) {
        Ok(_) => panic!("the configuration must be refused"),
        Err(SimError::Config { field, reason }) => (field, reason),
        Err(other) => panic!("expected a configuration error, got {other}"),
    }
}

#[test]
fn angles_outside_the_joint_limits_are_refused() {
    let mut config = common::leg();
    config.joint_mut("knee").initial = 1.6;
    let (field, reason) = config_field(config);
    assert_eq!(field, "joints.knee.initial");
    assert_eq!(
        reason,
        "takes joint `knee` to 1.6 rad, outside its limits [-1.5, 1.5] rad (URDF <limit lower upper>)"
    );
    // A sine whose swing leaves the range names its amplitude, one whose offset does its offset.
    for (offset, amplitude, key) in [(0.5, 1.2, "amplitude"), (1.7, 0.1, "offset")] {
        let mut config = common::leg();
        config.joint_mut("knee").servo.reference = Some(Waveform::Sine {
            offset,
            amplitude,
            frequency: 1.0,
            phase: 0.0,
        });
        assert_eq!(
            config_field(config).0,
            format!("joints.knee.servo.reference.{key}")
        );
    }
    let mut config = common::leg();
    config.ankle_control = AnkleControl::Stiff(ServoConfig {
        reference: Some(Waveform::Step {
            before: 0.0,
            after: -0.9,
            time: 1.0,
        }),
        ..ServoConfig::default()
    });
    assert_eq!(config_field(config).0, "ankle_control.reference.after");
    // At the limit it is accepted.
    let mut config = common::leg();
    config.joint_mut("knee").initial = 1.5;
    Simulation::new(config).unwrap();
}

#[test]
fn a_default_initial_angle_outside_the_limits_is_refused() {
    let dir = TempDir::new("limits");
    let text = edit(
        &leg(),
        r#"lower="-0.8" upper="0.8""#,
        r#"lower="0.1" upper="0.8""#,
    );
    std::fs::write(dir.0.join("m.urdf"), text).unwrap();
    let config = SimConfig {
        model: "m.urdf".into(),
        ..SimConfig::default()
    };
    let Err(SimError::Config { field, .. }) = Simulation::with_base_dir(config, &dir.0) else {
        panic!("must be refused")
    };
    assert_eq!(field, "joints.ankle.initial");
}

// ---- defect 10: what the model path is ----------------------------------------------------

/// A fresh directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("zmp-hostile-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.0).ok();
    }
}

fn load_error(path: &Path) -> String {
    let path = path.to_path_buf();
    bounded(move || RobotModel::load(&path))
        .expect_err("must be refused")
        .to_string()
}

#[test]
fn a_model_path_that_is_not_a_regular_file_says_so() {
    let dir = TempDir::new("kinds");
    assert_eq!(
        load_error(&dir.0),
        format!(
            "model file {}: not a regular file (a directory)",
            dir.0.display()
        )
    );
    assert_eq!(
        load_error(Path::new("/dev/zero")),
        "model file /dev/zero: not a regular file (a character device)"
    );
    let fifo = dir.0.join("fifo.urdf");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    // Opening a FIFO would block until a writer comes: it is refused before that.
    assert_eq!(
        load_error(&fifo),
        format!("model file {}: not a regular file (a FIFO)", fifo.display())
    );
    assert_eq!(
        load_error(&dir.0.join("absent.urdf")),
        format!(
            "model file not found: {}",
            dir.0.join("absent.urdf").display()
        )
    );
}

#[test]
fn a_model_file_over_the_size_limit_is_not_read_whole() {
    let dir = TempDir::new("size");
    let path = dir.0.join("big.urdf");
    let file = std::fs::File::create(&path).unwrap();
    // A sparse 2 GiB file: reading it whole would take 2 GiB of memory.
    file.set_len(2 << 30).unwrap();
    assert_eq!(
        load_error(&path),
        format!(
            "model file {}: larger than the limit of 4194304 bytes (4 MiB) for a URDF",
            path.display()
        )
    );
}
