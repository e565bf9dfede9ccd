//! The signal table: every logged signal of a [`Sample`], declared once.
//!
//! Each [`Signal`] names its MCAP topic, its field within the topic's JSON message, its unit,
//! a description, its [`Kind`], its [`Multiplicity`] and how it is read from a sample.
//! Everything downstream derives from [`SIGNALS`] and lists no field itself: the MCAP
//! channels ([`topics`], [`schema`], [`message`]), the flat table of a run ([`columns`],
//! [`Column::read`]), the plots' series and the Python `samples` dict.
//!
//! ## Expansion and naming (one rule)
//!
//! A signal expands into concrete **columns** for a model's joint names:
//!
//! - [`Multiplicity::Scalar`]: one column, field path `<field>`;
//! - [`Multiplicity::PerCorner`]: four columns, field paths `<field>[k]` for `k = 0..3` (the
//!   model's corner order); the message holds `<field>` as a JSON array of four;
//! - [`Multiplicity::PerJoint`]: one column per URDF joint name, field paths
//!   `<joint>.<field>`; the message nests an object per joint,
//!   `{"ankle": {"angle": .., ..}, "knee": {..}}`.
//!
//! The **column path** is `<topic without its leading slash>.<field path>`:
//! `momentum.true`, `joints.knee.angle`, `corner_forces.raw[0]`, `sim.time`. Prefixed with
//! `/` it is exactly the Foxglove message path of the value (`/joints.knee.angle`,
//! `/corner_forces.raw[0]`), so a column name pastes into a Foxglove plot as is. It is the key
//! of the Python `samples` dict and the name of a plot series. Joint names are URDF names;
//! for Foxglove they should be identifiers (`[A-Za-z_][A-Za-z0-9_]*`), as the shipped
//! models' are.
//!
//! ## Typed handles
//!
//! [`SignalId`] has one variant per table entry, so a misspelt signal is a compile error;
//! [`SignalId::path`] gives its column path for a joint or corner index, and [`find`] looks
//! up a column by a string path with an error naming every column.
//!
//! ## Types
//!
//! [`Kind::Float`] values are JSON numbers (a NaN, which the simulator does not produce,
//! would be `null`); [`Kind::Integer`] are JSON integers (the status bits);
//! [`Kind::Boolean`] are JSON booleans. [`Column::read`] gives every kind as an `f64`
//! (booleans 0 or 1).

mod json;

pub use json::{Layout, Message, message, schema};

use crate::sample::{JointSample, Sample};

/// The type of a signal's values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A real number (JSON `number`).
    Float,
    /// An integer (JSON `integer`), e.g. status bits.
    Integer,
    /// A flag (JSON `boolean`), read as 0 or 1.
    Boolean,
}

impl Kind {
    /// The JSON Schema type name.
    pub fn json_type(self) -> &'static str {
        match self {
            Self::Float => "number",
            Self::Integer => "integer",
            Self::Boolean => "boolean",
        }
    }
}

/// How many values a signal has per sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Multiplicity {
    /// One value.
    Scalar,
    /// One per corner cell (4, in the model's corner order).
    PerCorner,
    /// One per actuated joint of the model, by URDF joint name.
    PerJoint,
}

/// The number of corner cells.
pub const CORNERS: usize = 4;

/// One declared signal.
#[derive(Clone, Copy, Debug)]
pub struct Signal {
    /// Its typed handle.
    pub id: SignalId,
    /// The pattern of its column paths, e.g. `joints.{joint}.angle`, `corner_forces.raw[{k}]`.
    pub name: &'static str,
    /// The MCAP topic (channel), e.g. `/joints`.
    pub topic: &'static str,
    /// The field within the topic's message (under the joint name for a per-joint signal).
    pub field: &'static str,
    /// The unit (SI; `1` for a dimensionless value).
    pub unit: &'static str,
    /// A one-line description.
    pub description: &'static str,
    /// The type of the values.
    pub kind: Kind,
    /// Scalar, per corner or per joint.
    pub multiplicity: Multiplicity,
    /// Reads the value of corner or joint `index` (ignored for a scalar) from a sample.
    pub read: fn(&Sample, usize) -> f64,
}

const NO_JOINT: JointSample = JointSample {
    angle: f64::NAN,
    angle_true: f64::NAN,
    rate: f64::NAN,
    rate_true: f64::NAN,
    acc_true: f64::NAN,
    reference: f64::NAN,
    torque_command: f64::NAN,
    torque_applied: f64::NAN,
};

fn joint(s: &Sample, j: usize) -> &JointSample {
    s.joints.get(j).unwrap_or(&NO_JOINT)
}

fn corner(values: &[f64; CORNERS], k: usize) -> f64 {
    values.get(k).copied().unwrap_or(f64::NAN)
}

macro_rules! signal_table {
    ($($id:ident: $topic:literal, $field:literal, $name:literal, $unit:literal, $kind:ident,
       $mult:ident, $read:expr, $desc:literal;)*) => {
        /// The typed handle of each signal of [`SIGNALS`] (in table order).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum SignalId {
            $(#[doc = $desc] $id,)*
        }

        /// Every logged signal, grouped by topic.
        pub static SIGNALS: &[Signal] = &[$(Signal {
            id: SignalId::$id,
            name: $name,
            topic: $topic,
            field: $field,
            unit: $unit,
            description: $desc,
            kind: Kind::$kind,
            multiplicity: Multiplicity::$mult,
            read: $read,
        },)*];
    };
}

signal_table! {
    Time: "/sim", "time", "sim.time", "s", Float, Scalar, |s, _| s.time,
        "Simulated time at the end of the tick";
    Status: "/sim", "status", "sim.status", "1", Integer, Scalar, |s, _| f64::from(s.status),
        "The controller's status bits (zmp-core Status::bits)";
    Fallen: "/sim", "fallen", "sim.fallen", "1", Boolean, Scalar,
        |s, _| f64::from(u8::from(s.fallen)),
        "Whether a fall has been detected (now or earlier)";

    JointAngle: "/joints", "angle", "joints.{joint}.angle", "rad", Float, PerJoint,
        |s, j| joint(s, j).angle, "Joint angle from the encoder (child relative to parent, about +y)";
    JointAngleTrue: "/joints", "angle_true", "joints.{joint}.angle_true", "rad", Float, PerJoint,
        |s, j| joint(s, j).angle_true, "True joint angle";
    JointRate: "/joints", "rate", "joints.{joint}.rate", "rad/s", Float, PerJoint,
        |s, j| joint(s, j).rate, "Joint rate from the encoder (differenced, low-passed)";
    JointRateTrue: "/joints", "rate_true", "joints.{joint}.rate_true", "rad/s", Float, PerJoint,
        |s, j| joint(s, j).rate_true, "True joint rate";
    JointAccTrue: "/joints", "acc_true", "joints.{joint}.acc_true", "rad/s^2", Float, PerJoint,
        |s, j| joint(s, j).acc_true, "True joint acceleration over the tick";
    JointReference: "/joints", "reference", "joints.{joint}.reference", "rad", Float, PerJoint,
        |s, j| joint(s, j).reference,
        "Position servo reference (the ankle: the stiff servo's, 0 in the other modes)";

    TorqueCommand: "/torques", "command", "torques.{joint}.command", "N m", Float, PerJoint,
        |s, j| joint(s, j).torque_command, "Joint torque commanded (on the child link, about +y)";
    TorqueApplied: "/torques", "applied", "torques.{joint}.applied", "N m", Float, PerJoint,
        |s, j| joint(s, j).torque_applied, "Joint torque the motor applied over the tick";

    CornerRaw: "/corner_forces", "raw", "corner_forces.raw[{k}]", "N", Float, PerCorner,
        |s, k| corner(&s.corner_raw, k), "Raw corner cell reading (factory scale)";
    CornerCalibrated: "/corner_forces", "calibrated", "corner_forces.calibrated[{k}]", "N",
        Float, PerCorner, |s, k| corner(&s.corner_force, k),
        "Calibrated corner force (as the controller sees it)";
    CornerTrue: "/corner_forces", "true", "corner_forces.true[{k}]", "N", Float, PerCorner,
        |s, k| corner(&s.corner_force_true, k), "True corner normal force from the contact solver";

    NormalForce: "/reaction", "normal", "reaction.normal", "N", Float, Scalar,
        |s, _| s.normal_force, "Measured total normal force F_N (calibrated cells)";
    NormalForceTrue: "/reaction", "normal_true", "reaction.normal_true", "N", Float, Scalar,
        |s, _| s.normal_force_true, "True total normal force F_N";
    TangentialForce: "/reaction", "tangential", "reaction.tangential", "N", Float, Scalar,
        |s, _| s.tangential_force, "The controller's estimate of the tangential force F_T";
    TangentialForceTrue: "/reaction", "tangential_true", "reaction.tangential_true", "N",
        Float, Scalar, |s, _| s.tangential_force_true,
        "True tangential force F_T = sum m xdd (the foot included)";

    CopX: "/cop", "x", "cop.x", "m", Float, Scalar, |s, _| s.cop_x,
        "Measured CoP x in the foot frame (0 when unloaded)";
    CopY: "/cop", "y", "cop.y", "m", Float, Scalar, |s, _| s.cop_y, "Measured CoP y";
    CopXTrue: "/cop", "x_true", "cop.x_true", "m", Float, Scalar, |s, _| s.cop_x_true,
        "True CoP x from the contact forces, in the foot frame";
    CopYTrue: "/cop", "y_true", "cop.y_true", "m", Float, Scalar, |s, _| s.cop_y_true,
        "True CoP y";

    ZmpCommand: "/zmp", "command", "zmp.command", "m", Float, Scalar, |s, _| s.zmp_command,
        "The ZMP x the ankle command asks for (0 when unloaded)";
    ZmpMotionTrue: "/zmp", "motion_true", "zmp.motion_true", "m", Float, Scalar,
        |s, _| s.zmp_motion_true, "ZMP x from the true body motion (zmp-core zmp_from_motion)";

    MomentumEstimate: "/momentum", "estimate", "momentum.estimate", "N m s", Float, Scalar,
        |s, _| s.momentum, "K_Psi estimated by the controller from the encoders";
    MomentumTrue: "/momentum", "true", "momentum.true", "N m s", Float, Scalar,
        |s, _| s.momentum_true, "True K_Psi from the body states (foot included)";
    MomentumReference: "/momentum", "reference", "momentum.reference", "N m s", Float, Scalar,
        |s, _| s.momentum_reference, "The reference K_ref";
    MomentumLawReference: "/momentum", "law_reference", "momentum.law_reference", "N m s",
        Float, Scalar, |s, _| s.law_reference,
        "The reference the law followed: K_ref plus the posture loop's term (zmp-core posture)";
    Disturbance: "/momentum", "disturbance", "momentum.disturbance", "N m", Float, Scalar,
        |s, _| s.disturbance,
        "The disturbance observer's estimate of the unmodelled moment (0 without it)";

    ComX: "/com", "x", "com.x", "m", Float, Scalar, |s, _| s.com_x_true,
        "True COM x relative to the ankle";
    ComZ: "/com", "z", "com.z", "m", Float, Scalar, |s, _| s.com_z_true,
        "True COM z relative to the ankle";

    FootX: "/foot", "x", "foot.x", "m", Float, Scalar, |s, _| s.foot_x,
        "True foot (ankle) position x in the world";
    FootZ: "/foot", "z", "foot.z", "m", Float, Scalar, |s, _| s.foot_z,
        "True foot (ankle) position z in the world";
    FootPitch: "/foot", "pitch", "foot.pitch", "rad", Float, Scalar, |s, _| s.foot_pitch,
        "True foot pitch about +y";
}

impl SignalId {
    /// The declaration of this signal.
    pub fn signal(self) -> &'static Signal {
        &SIGNALS[self as usize]
    }

    /// The column path of this signal for joint or corner `index` (ignored for a scalar) of
    /// a model with `joint_names`; `None` if `index` is out of range.
    pub fn path(self, joint_names: &[String], index: usize) -> Option<String> {
        let s = self.signal();
        let field = match s.multiplicity {
            Multiplicity::Scalar => s.field.to_string(),
            Multiplicity::PerCorner if index < CORNERS => format!("{}[{index}]", s.field),
            Multiplicity::PerJoint => format!("{}.{}", joint_names.get(index)?, s.field),
            Multiplicity::PerCorner => return None,
        };
        Some(format!("{}.{field}", topic_name(s.topic)))
    }
}

/// A topic without its leading slash.
fn topic_name(topic: &str) -> &str {
    topic.strip_prefix('/').unwrap_or(topic)
}

/// One concrete column of a model: a signal for one joint or corner.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// The column path, `<topic without slash>.<field path>` (see the module).
    pub path: String,
    /// The MCAP topic.
    pub topic: &'static str,
    /// The field path within the topic's message (`true`, `raw[0]`, `knee.angle`).
    pub field: String,
    /// The unit.
    pub unit: &'static str,
    /// The description, naming the joint or corner.
    pub description: String,
    /// The type of the values.
    pub kind: Kind,
    /// The signal it expands.
    pub id: SignalId,
    /// The joint or corner index (0 for a scalar).
    pub index: usize,
}

impl Column {
    /// The value in `sample` (booleans as 0 or 1, integers exactly).
    pub fn read(&self, sample: &Sample) -> f64 {
        (self.id.signal().read)(sample, self.index)
    }
}

/// Why a name did not resolve.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SignalError {
    /// No column has this path.
    #[error("no signal `{name}`; the signals are: {available}")]
    UnknownColumn {
        /// The path asked for.
        name: String,
        /// Every column path, comma-separated.
        available: String,
    },
    /// No signal is on this topic.
    #[error("no topic `{topic}`; the topics are: {available}")]
    UnknownTopic {
        /// The topic asked for.
        topic: String,
        /// Every topic, comma-separated.
        available: String,
    },
}

/// The topics of the table, in table order, each once.
pub fn topics() -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for s in SIGNALS {
        if !out.contains(&s.topic) {
            out.push(s.topic);
        }
    }
    out
}

fn signals_of(topic: &str) -> Result<Vec<&'static Signal>, SignalError> {
    let found: Vec<&Signal> = SIGNALS.iter().filter(|s| s.topic == topic).collect();
    if found.is_empty() {
        return Err(SignalError::UnknownTopic {
            topic: topic.to_string(),
            available: topics().join(", "),
        });
    }
    Ok(found)
}

/// The columns of a model with `joint_names` (in chain order), topic by topic: in each
/// topic the scalars and corner signals in table order (corners 0..3), then the per-joint
/// signals joint by joint.
pub fn columns(joint_names: &[String]) -> Vec<Column> {
    let mut out = Vec::new();
    for topic in topics() {
        let signals: Vec<&Signal> = SIGNALS.iter().filter(|s| s.topic == topic).collect();
        let mut push = |s: &Signal, index: usize, description: String| {
            if let Some(path) = s.id.path(joint_names, index) {
                let field = path[topic_name(topic).len() + 1..].to_string();
                out.push(Column {
                    path,
                    topic,
                    field,
                    unit: s.unit,
                    description,
                    kind: s.kind,
                    id: s.id,
                    index,
                });
            }
        };
        for s in &signals {
            match s.multiplicity {
                Multiplicity::Scalar => push(s, 0, s.description.to_string()),
                Multiplicity::PerCorner => {
                    for k in 0..CORNERS {
                        push(s, k, format!("{} (corner {k})", s.description));
                    }
                }
                Multiplicity::PerJoint => {}
            }
        }
        for (j, name) in joint_names.iter().enumerate() {
            for s in signals
                .iter()
                .filter(|s| s.multiplicity == Multiplicity::PerJoint)
            {
                push(s, j, format!("{} (joint `{name}`)", s.description));
            }
        }
    }
    out
}

/// The column with path `name` among `columns`.
pub fn find<'a>(columns: &'a [Column], name: &str) -> Result<&'a Column, SignalError> {
    columns
        .iter()
        .find(|c| c.path == name)
        .ok_or_else(|| SignalError::UnknownColumn {
            name: name.to_string(),
            available: columns
                .iter()
                .map(|c| c.path.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// Every column's value in `sample`, in the order of `columns`.
pub fn values(columns: &[Column], sample: &Sample) -> Vec<f64> {
    columns.iter().map(|c| c.read(sample)).collect()
}
