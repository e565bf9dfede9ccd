//! Each sensor-fault detector of `zmp_core::faults` on a recorded fault-free sequence and on
//! the same sequence with one fault injected: the closed loop of the desktop leg on its fixed
//! foot (the knee swinging, the ankle on the controller's torque), with the simulator's
//! default sensors modelled here: 204,800-count encoders with the rate differenced through a
//! 100 Hz low-pass, and 12-bit cells with 0.03 N of noise. The knee's servo reads the
//! controller's screened joint state (`MomentumController::joint_state`). No flag over the fault-free run;
//! each fault flagged within its stated latency, on the right sensor.

use zmp_core::{
    ControllerConfig, FaultConfig, JointState, MomentumController, Status, TickInput, dynamics,
    forward_kinematics, reaction, reference::DESKTOP_LEG,
};

const DT: f64 = 0.001;
const TICKS: usize = 2000;
/// When each fault starts, tick.
const ONSET: usize = 1200;

/// A deterministic noise in [-1, 1) (xorshift).
struct Noise(u32);

impl Noise {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 17;
        self.0 ^= self.0 << 5;
        f64::from(self.0) / 2_147_483_648.0 - 1.0
    }
}

/// What goes wrong from `ONSET` on.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Fault {
    None,
    /// A corner cell reads 0.
    Dead(usize),
    /// A corner cell holds its reading.
    Stuck(usize),
    /// A corner cell reads 15 N more for one tick.
    Spike(usize),
    /// A corner cell reads 2 N more.
    Bias(usize),
    /// The knee's count jumps by 100.
    Jump,
    /// The knee's count holds for 50 ms.
    Stale,
    /// The controller is handed the last tick's readings once.
    Dropped,
}

/// The statuses of the run with `fault`.
fn run(fault: Fault) -> Vec<Status> {
    let chain = DESKTOP_LEG;
    let config = ControllerConfig {
        fault_detection: Some(FaultConfig::default()),
        ..ControllerConfig::for_chain(&chain)
    };
    let mut ctl = MomentumController::new(chain, config).unwrap();
    let counts_per_rad = 204_800.0 / std::f64::consts::TAU;
    let lsb = 111.0 / 4095.0;
    let alpha = {
        let w = std::f64::consts::TAU * 100.0 * DT;
        w / (1.0 + w)
    };
    let mut noise = Noise(0x1234_5678);
    let (mut q, mut qd) = ([0.0_f64; 2], [0.0_f64; 2]);
    let mut tau = [0.0_f64; 2];
    let (mut measured, mut rate) = ([0.0_f64; 2], [0.0_f64; 2]);
    let mut held_knee = None;
    let mut held_cell = None;
    let mut last: Option<TickInput<f64, 2>> = None;
    let mut statuses = Vec::with_capacity(TICKS);
    for n in 0..TICKS {
        let t = n as f64 * DT;
        let on = n >= ONSET;
        // The sensors: encoder counts and the differenced rate.
        for j in 0..2 {
            let mut angle = q[j];
            if on && j == 1 && fault == Fault::Jump {
                angle += 100.0 / counts_per_rad;
            }
            if on && n < ONSET + 50 && j == 1 && fault == Fault::Stale {
                angle = *held_knee.get_or_insert(angle);
            }
            let m = (angle * counts_per_rad).floor() / counts_per_rad;
            if n > 0 {
                rate[j] += alpha * ((m - measured[j]) / DT - rate[j]);
            }
            measured[j] = m;
        }
        // The cells: the ZMP from the motion split between heel and toe, symmetric in y.
        let qdd = dynamics::forward_dynamics(&chain, &q, &qd, &tau).unwrap();
        let state = forward_kinematics(&chain, &JointState { q, qd, qdd });
        let normal = reaction::ground_reaction(&chain, &state).normal;
        let Some(p) = reaction::zmp_from_motion(&chain, &state) else {
            panic!(
                "{fault:?}: the foot unloaded at tick {n}, q {q:?} qd {qd:?}, last {:?}",
                statuses.last()
            );
        };
        let corners = &chain.foot.corners;
        let toe = ((p - corners[0].x) / (corners[2].x - corners[0].x)).clamp(0.0, 1.0);
        let mut cells = [1.0 - toe, 1.0 - toe, toe, toe]
            .map(|share| ((0.5 * normal * share + 0.03 * noise.next()) / lsb).round() * lsb);
        match fault {
            Fault::Dead(k) if on => cells[k] = 0.0,
            Fault::Stuck(k) if on => cells[k] = *held_cell.get_or_insert(cells[k]),
            Fault::Spike(k) if n == ONSET => cells[k] += 15.0,
            Fault::Bias(k) if on => cells[k] += 2.0,
            _ => {}
        }
        let mut input = TickInput {
            q: measured,
            qd: rate,
            corner_forces: cells,
            k_ref: 0.0,
            torques: tau,
        };
        if fault == Fault::Dropped && n == ONSET {
            input = last.unwrap();
            input.torques = tau;
        }
        last = Some(input);
        let out = ctl.tick(&input);
        statuses.push(out.status);
        // The plant: the ankle on the controller's torque, the knee a servo on the joint state
        // the controller screened (as a host with fault detection does).
        let (sq, sqd) = ctl.joint_state();
        let (e, ed) = (0.3 * (std::f64::consts::TAU * t).sin() - sq[1], -sqd[1]);
        tau = [out.ankle_torque, 8.0 * e + 0.3 * ed];
        let h = DT / 4.0;
        for _ in 0..4 {
            let qdd = dynamics::forward_dynamics(&chain, &q, &qd, &tau).unwrap();
            for j in 0..2 {
                qd[j] += qdd[j] * h;
                q[j] += qd[j] * h;
            }
        }
    }
    statuses
}

/// The first tick from `ONSET` whose status contains every flag of `flags`.
fn first_flagged(statuses: &[Status], flags: Status) -> Option<usize> {
    (ONSET..statuses.len()).find(|&n| statuses[n].contains(flags))
}

/// The fault-free run raises no flag of fault detection at all.
#[test]
fn no_flag_without_a_fault() {
    let statuses = run(Fault::None);
    let flagged: Vec<_> = (0..TICKS)
        .filter(|&n| statuses[n].intersects(Status::FAULTS))
        .collect();
    assert!(
        flagged.is_empty(),
        "flags at ticks {flagged:?}: {:?}",
        statuses[flagged[0]]
    );
}

/// Each fault: flagged within its latency (0 ticks, the stuck cell `stale_time` = 15), on
/// its own sensor and not on the partner; a cell fault leaves the other cells believed.
#[test]
fn each_fault_is_flagged_within_its_latency() {
    let cases = [
        (
            Fault::Dead(1),
            Status::CELL_IMPLAUSIBLE | Status::cell(1),
            0,
            Status::cell(0),
        ),
        (
            Fault::Stuck(2),
            Status::CELL_STUCK | Status::cell(2),
            16,
            Status::cell(3),
        ),
        (
            Fault::Spike(3),
            Status::CELL_IMPLAUSIBLE | Status::cell(3),
            0,
            Status::cell(2),
        ),
        (
            Fault::Bias(0),
            Status::CELL_IMPLAUSIBLE | Status::cell(0),
            0,
            Status::cell(1),
        ),
        (
            Fault::Jump,
            Status::ENCODER_JUMP | Status::encoder(1),
            0,
            Status::encoder(0),
        ),
        (
            Fault::Stale,
            Status::ENCODER_STALE | Status::encoder(1),
            2,
            Status::encoder(0),
        ),
        (Fault::Dropped, Status::INPUT_REPEATED, 0, Status::FAULTS),
    ];
    for (fault, flags, latency, not) in cases {
        let statuses = run(fault);
        assert!(
            (0..ONSET).all(|n| !statuses[n].intersects(Status::FAULTS)),
            "{fault:?}: a flag before the fault"
        );
        let at = first_flagged(&statuses, flags).unwrap_or_else(|| panic!("{fault:?} not flagged"));
        eprintln!(
            "{fault:?}: flagged {} ticks after the onset: {:?}",
            at - ONSET,
            statuses[at]
        );
        assert!(at - ONSET <= latency, "{fault:?}: {} ticks", at - ONSET);
        if fault != Fault::Dropped {
            assert!(
                !statuses[at].intersects(not),
                "{fault:?}: {:?}",
                statuses[at]
            );
        }
    }
}
