//! What a run produces: one [`Sample`] per tick and the [`Event`]s.
//!
//! Units: angles in rad, rates in rad/s, accelerations in rad/s², forces in N, torques in
//! N m (about +y, on the child link), momenta in N m s (about +y), positions in m relative to
//! the ankle (x forward, z up) unless a field says otherwise, time in s. Every field is
//! declared once, with its unit, in [`crate::signals`], which gives the columns, MCAP topics
//! and JSON schemas derived from it.

use serde::Serialize;
use zmp_core::any::MAX_LINKS;

/// The per-joint values of one tick. Joint `j` is the URDF joint carrying `bodies[j + 1]`;
/// joint 0 is the ankle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct JointSample {
    /// Angle from the encoder, rad.
    pub angle: f64,
    /// True angle, rad.
    pub angle_true: f64,
    /// Rate from the encoder, rad/s.
    pub rate: f64,
    /// True rate, rad/s.
    pub rate_true: f64,
    /// True acceleration over the tick, rad/s².
    pub acc_true: f64,
    /// The position servo's reference angle, rad. For the ankle: the stiff servo's reference
    /// when `ankle_control` is `stiff`, 0 in every other mode (the ankle is then not a
    /// position servo).
    pub reference: f64,
    /// Torque commanded (on the child link, about +y), N m.
    pub torque_command: f64,
    /// Torque the motor applied over the tick, N m.
    pub torque_applied: f64,
}

/// Everything measured, commanded and true at the end of one tick (units: see the module).
///
/// Allocation-free: the joints are a fixed array of [`MAX_LINKS`] of which the first
/// `joint_count` are the model's, in chain order; the rest stay zero.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Sample {
    /// Time at the end of the tick, s.
    pub time: f64,
    /// The number of actuated joints of the model (1 to [`MAX_LINKS`]).
    pub joint_count: usize,
    /// Per-joint values: `joints[j]` for joint `j` (0 the ankle), zero from `joint_count` on.
    pub joints: [JointSample; MAX_LINKS],
    /// Raw corner cell readings (sensor units, N after the factory scale), in the model's
    /// corner order.
    pub corner_raw: [f64; 4],
    /// Calibrated corner forces, N.
    pub corner_force: [f64; 4],
    /// True corner normal forces from the contact solver, N.
    pub corner_force_true: [f64; 4],
    /// Measured total normal force `F_N`.
    pub normal_force: f64,
    /// True total normal force.
    pub normal_force_true: f64,
    /// The controller's estimate of the tangential force `F_T`.
    pub tangential_force: f64,
    /// True tangential force `F_T = sum_i m_i x_ddot_i` (Newton, from the body states over
    /// the tick; the foot included).
    pub tangential_force_true: f64,
    /// Measured CoP x (0 when unloaded).
    pub cop_x: f64,
    /// Measured CoP y.
    pub cop_y: f64,
    /// True CoP x from the contact forces, in the foot frame.
    pub cop_x_true: f64,
    /// True CoP y.
    pub cop_y_true: f64,
    /// The ZMP the ankle command asks for (0 when unloaded).
    pub zmp_command: f64,
    /// ZMP from the body motion: zmp-core's `zmp_from_motion` on the true states of the
    /// links (mid-tick positions, accelerations over the tick), about the ankle.
    pub zmp_motion_true: f64,
    /// `K_Psi` estimated by the controller from the encoders.
    pub momentum: f64,
    /// True `K_Psi` from the body states (foot included), about `Psi` fixed to the foot.
    pub momentum_true: f64,
    /// The reference `K_ref` (the scenario's schedule).
    pub momentum_reference: f64,
    /// The reference the law followed: `K_ref` plus the posture loop's term, if on.
    pub law_reference: f64,
    /// The disturbance observer's estimate of the unmodelled moment, N m (0 if off).
    pub disturbance: f64,
    /// True COM x relative to the ankle.
    pub com_x_true: f64,
    /// True COM z relative to the ankle.
    pub com_z_true: f64,
    /// True foot (ankle) position x in the world.
    pub foot_x: f64,
    /// True foot (ankle) position z in the world.
    pub foot_z: f64,
    /// True foot pitch about +y.
    pub foot_pitch: f64,
    /// The controller's status bits (zmp-core `Status::bits`).
    pub status: u32,
    /// Whether a fall has been detected (now or earlier).
    pub fallen: bool,
}

impl Sample {
    /// The model's joints (the first `joint_count` of `joints`).
    pub fn joints(&self) -> &[JointSample] {
        &self.joints[..self.joint_count.min(MAX_LINKS)]
    }

    /// The ankle (joint 0).
    pub fn ankle(&self) -> &JointSample {
        &self.joints[0]
    }
}

/// Why a fall was declared.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum FallReason {
    /// Corner `corner` carried less than `fall.unloaded_force` for longer than
    /// `fall.unloaded_time`.
    CornerUnloaded {
        /// The corner index.
        corner: usize,
    },
    /// The foot pitched (or rolled) beyond `fall.pitch_limit`.
    FootTilted {
        /// The tilt angle, rad.
        angle: f64,
    },
}

/// What happened.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum EventKind {
    /// Disturbance `index` of the configuration started acting at `point`.
    DisturbanceStart {
        /// Index in `SimConfig::disturbances`.
        index: usize,
        /// The named point.
        point: String,
    },
    /// Disturbance `index` stopped acting.
    DisturbanceEnd {
        /// Index in `SimConfig::disturbances`.
        index: usize,
        /// The named point.
        point: String,
    },
    /// The leg fell.
    Fall(FallReason),
    /// A limit started clipping: `source` is `<joint>_motor` (the current limit of the motor
    /// of URDF joint `<joint>`, e.g. `ankle_motor`, `knee_motor`), `ankle_law` (the
    /// controller's torque limit or ZMP clamp) or `fsr_<k>` (cell range).
    SaturationStart {
        /// What saturated.
        source: String,
    },
    /// A limit stopped clipping.
    SaturationEnd {
        /// What saturated.
        source: String,
    },
    /// Injected fault `index` started: `fault` its kind (`cell_dead`, ...), `sensor` what it
    /// hits (`fsr_<k>`, `<joint>_encoder`, `all`). The samples carry the faulty reading beside
    /// the truth (`corner_raw` and `corner_force_true`, a joint's `angle` and `angle_true`).
    FaultStart {
        /// Index in `SimConfig::faults`.
        index: usize,
        /// The kind.
        fault: String,
        /// The sensor.
        sensor: String,
    },
    /// Injected fault `index` ended.
    FaultEnd {
        /// Index in `SimConfig::faults`.
        index: usize,
        /// The kind.
        fault: String,
        /// The sensor.
        sensor: String,
    },
    /// The simulated state stopped being finite: the run ends at this tick
    /// ([`crate::Simulation::physics_invalid`]).
    PhysicsInvalid {
        /// The body (`the foot`, `the link of joint \`knee\``).
        body: String,
        /// Its quantity that is not finite (`position`, `linear velocity`, ...).
        quantity: String,
    },
}

/// A timed event.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Event {
    /// Time, s (the end of the tick in which it was seen).
    pub time: f64,
    /// What happened.
    #[serde(flatten)]
    pub kind: EventKind,
}

/// The result of [`crate::Simulation::run`].
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SimOutput {
    /// One sample per tick.
    pub samples: Vec<Sample>,
    /// The events in time order.
    pub events: Vec<Event>,
    /// Time of the first fall, if any, s.
    pub fall_time: Option<f64>,
}
