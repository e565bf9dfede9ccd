//! Sensing and commands: the sensor models on the true state, zmp-core's controller, the
//! ankle mode and the joint servos.
//!
//! - **Encoders** give each joint's angle (rad, whole counts) and rate (rad/s); **FSR cells**
//!   the four raw corner readings, calibrated with the controller's `Calibration`
//!   (`f_k = gain_k (raw_k - offset_k)`, N).
//! - **Controller**: [`zmp_core::any::AnyController::tick`] on the encoder readings and the
//!   raw cells with `K_ref(t)` gives `K_Psi` (N m s), `F_N`, `F_T` (N), the CoP (m) and the
//!   law's ankle torque (eq. 14 through eq. 6, N m).
//! - **Ankle** (joint 0): `ankle_control` picks that torque, a ZMP reference through eq. 6
//!   (`tau = m_0 g x_0 - F_N p`, with `F_T = 0`), a stiff PID servo, an open-loop torque or
//!   zero. Outside the law and ZMP modes the logged `zmp_command` is the ZMP the torque
//!   produces (eq. 5 inverted).
//! - **Joints above the ankle**: each a PID servo ([`Servo`]) on its encoder (with fault
//!   detection or the estimator on, on the controller's joint state) following its reference, `tau = kp e + ki int e dt + kd (qd_ref - qd)` with `e = q_ref - q`.

use zmp_core::any::MAX_LINKS;
use zmp_core::{
    CopReading,
    ankle::{ankle_torque_for_zmp, zmp_for_ankle_torque},
    cop::center_of_pressure,
    reaction::GroundReaction,
};

use super::Simulation;
use crate::config::{AnkleControl, ServoConfig, Waveform};
use crate::sample::{Event, EventKind, Sample};

/// A PID position servo on an encoder.
#[derive(Clone, Debug)]
pub(super) struct Servo {
    kp: f64,
    ki: f64,
    kd: f64,
    reference: Waveform,
    integral: f64,
}

impl Servo {
    /// The servo of `config`; without a reference it holds `initial` (rad).
    pub(super) fn new(config: &ServoConfig, initial: f64) -> Self {
        Self {
            kp: config.kp,
            ki: config.ki,
            kd: config.kd,
            reference: config.reference_or(initial),
            integral: 0.0,
        }
    }

    /// The reference angle at `t`, rad.
    pub(super) fn reference(&self, t: f64) -> f64 {
        self.reference.at(t)
    }

    /// The torque (N m) for angle `q` and rate `qd` at `t`, integrating the error over `dt`.
    pub(super) fn torque(&mut self, t: f64, dt: f64, q: f64, qd: f64) -> f64 {
        let error = self.reference.at(t) - q;
        self.integral += error * dt;
        self.kp * error + self.ki * self.integral + self.kd * (self.reference.rate(t) - qd)
    }
}

/// A saturation flag that reports its edges as events.
#[derive(Clone, Debug, Default)]
pub(super) struct Edge {
    on: bool,
}

impl Edge {
    pub(super) fn update(&mut self, on: bool, time: f64, source: &str, events: &mut Vec<Event>) {
        if on != self.on {
            let source = source.to_string();
            events.push(Event {
                time,
                kind: if on {
                    EventKind::SaturationStart { source }
                } else {
                    EventKind::SaturationEnd { source }
                },
            });
            self.on = on;
        }
    }
}

const FSR_SOURCES: [&str; 4] = ["fsr_0", "fsr_1", "fsr_2", "fsr_3"];

impl Simulation {
    /// Reads the sensors for `s` (true values already in it) and computes the next commands.
    pub(super) fn sense_and_control(&mut self, s: &mut Sample) {
        let dt = self.config.dt;
        let t = s.time;
        let dof = self.motors.len();
        let mut q = [0.0; MAX_LINKS];
        let mut qd = [0.0; MAX_LINKS];
        self.faults.update(t, &mut self.events);
        for (j, joint) in s.joints.iter().enumerate().take(dof) {
            let encoder = &mut self.encoders[j];
            let seen = self
                .faults
                .encoder_angle(j, joint.angle_true, encoder.counts_per_rad());
            (q[j], qd[j]) = encoder.read(seen, joint.rate_true, dt);
        }
        for (k, (fsr, edge)) in self.fsrs.iter_mut().zip(&mut self.fsr_edges).enumerate() {
            let (raw, saturated) = fsr.read(s.corner_force_true[k], &mut self.rng);
            s.corner_raw[k] = raw;
            edge.update(saturated, t, FSR_SOURCES[k], &mut self.events);
        }
        self.faults
            .cells(&mut s.corner_raw, self.config.sensors.fsr.range, dt);
        self.faults
            .readings(&mut q[..dof], &mut qd[..dof], &mut s.corner_raw);
        for (j, joint) in s.joints.iter_mut().enumerate().take(dof) {
            joint.angle = q[j];
            joint.rate = qd[j];
        }
        let config = *self.controller.config();
        s.corner_force = config.calibration.apply(&s.corner_raw);

        let k_ref = self.config.k_ref.at(t);
        s.momentum_reference = k_ref;
        // The torques commanded over the hold that ends now (the estimator's model input).
        let mut torques = [0.0; MAX_LINKS];
        torques[..dof].copy_from_slice(&self.commands);
        let out = self
            .controller
            .tick(&q[..dof], &qd[..dof], &torques[..dof], s.corner_raw, k_ref);
        s.momentum = out.momentum;
        s.law_reference = out.momentum_reference;
        s.disturbance = out.disturbance;
        s.cop_x = out.cop_x;
        s.cop_y = out.cop_y;
        s.normal_force = out.normal_force;
        s.tangential_force = out.tangential_force;
        s.status = out.status.bits();
        // With fault detection or the estimator on, the servos read the joint state the
        // controller uses, as a robot's firmware would: a stale or jumping encoder would
        // otherwise drive them too, and a servo's `kd qd` on the raw quantised counts makes
        // a noisy knee torque that reaches the ankle's `F_T` through the estimator's model.
        let (q, qd) = if config.fault_detection.is_some() || config.estimator.is_some() {
            self.controller.joint_state()
        } else {
            (q, qd)
        };

        let foot = *self.chain.foot();
        let g = self.config.gravity;
        let loaded = matches!(
            center_of_pressure(&foot, &s.corner_force, config.min_normal_force),
            CopReading::Loaded(_)
        );
        let reaction = GroundReaction {
            tangential: 0.0,
            normal: out.normal_force,
        };
        let mut law_limited = false;
        let ankle = match &self.config.ankle_control {
            AnkleControl::Momentum => {
                s.zmp_command = out.zmp_command;
                law_limited = out
                    .status
                    .intersects(zmp_core::Status::CLAMPED | zmp_core::Status::SATURATED);
                out.ankle_torque
            }
            AnkleControl::Zmp(z) => {
                if loaded {
                    let p = z.reference.at(t) + z.lean_gain * q[0] + z.lean_rate_gain * qd[0];
                    s.zmp_command = p;
                    ankle_torque_for_zmp(&foot, g, reaction, p)
                } else {
                    0.0
                }
            }
            AnkleControl::Stiff(_) => match self.ankle_servo.as_mut() {
                Some(servo) => {
                    s.joints[0].reference = servo.reference(t);
                    servo.torque(t, dt, q[0], qd[0])
                }
                None => 0.0,
            },
            AnkleControl::Torque { torque } => torque.at(t),
            AnkleControl::Off => 0.0,
        };
        if !matches!(
            self.config.ankle_control,
            AnkleControl::Momentum | AnkleControl::Zmp(_)
        ) && loaded
        {
            s.zmp_command = zmp_for_ankle_torque(&foot, g, reaction, ankle);
        }
        self.law_edge
            .update(law_limited, t, "ankle_law", &mut self.events);
        s.joints[0].torque_command = ankle;
        self.commands[0] = ankle;
        for (j, servo) in self.servos.iter_mut().enumerate() {
            let j = j + 1;
            s.joints[j].reference = servo.reference(t);
            let torque = servo.torque(t, dt, q[j], qd[j]);
            s.joints[j].torque_command = torque;
            self.commands[j] = torque;
        }
    }
}
