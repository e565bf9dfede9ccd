//! The encoders' checks: impossible jumps (absorbed as an offset) and stale counts
//! (dead-reckoned), with the detector's own rate while an encoder is not trusted (see the
//! [module above](super)).

use super::FaultConfig;
use crate::{Real, Status, scalar::all_finite};

/// The largest motion per tick and the largest jump, in `max_angle_step`s, that the checks
/// reason about (100 rad/s and 0.1 rad at the default step and 1 kHz): beyond either a
/// joint's history restarts from the reading.
const PLAUSIBLE_STEPS: f64 = 100.0;

/// What the checks remember of one joint's encoder.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Joint<T> {
    /// The raw angle of the last tick, rad.
    raw: T,
    /// The absorbed jumps, rad (subtracted from the raw angle).
    offset: T,
    /// The angle and rate used last tick, rad and rad/s.
    angle: T,
    rate: T,
    /// The detector's rate from the corrected angles, rad/s.
    own_rate: T,
    /// Ticks the angle has held.
    unchanged: u16,
    /// `true` while the joint is dead-reckoned (its count stale).
    stale: bool,
    /// `true` from a re-synchronisation until the encoder is trusted again: the rate behind
    /// the prediction is the stale spell's, so no jump is judged against it.
    resync: bool,
    /// Ticks the encoder still needs before its rate is believed again.
    clear: u16,
}

impl<T: Real> Joint<T> {
    /// A joint whose history starts at the reading `(q, qd)`.
    fn start(q: T, qd: T) -> Self {
        Self {
            raw: q,
            offset: T::zero(),
            angle: q,
            rate: qd,
            own_rate: qd,
            unchanged: 0,
            stale: false,
            resync: false,
            clear: 0,
        }
    }
}

/// The encoder checks' constants.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Limits<T> {
    dt: T,
    max_step: T,
    /// `PLAUSIBLE_STEPS max_step`, rad.
    plausible: T,
    stale_motion: T,
    /// The low-pass coefficient of the detector's rate, `w / (1 + w)`, `w = 2 pi f_c dt`.
    alpha: T,
    clear_ticks: u16,
}

/// What the encoder checks remember from tick to tick, per joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EncoderMonitor<T, const N: usize> {
    limits: Limits<T>,
    /// Each joint's history (`None` before the first tick).
    joints: Option<[Joint<T>; N]>,
}

impl<T: Real, const N: usize> EncoderMonitor<T, N> {
    /// The monitor for a tick of `dt` (s).
    pub fn new(config: &FaultConfig<T>, dt: T, clear_ticks: u16) -> Self {
        let w = T::two_pi() * config.rate_cutoff * dt;
        Self {
            limits: Limits {
                dt,
                max_step: config.max_angle_step,
                plausible: config.max_angle_step * T::lit(PLAUSIBLE_STEPS),
                stale_motion: config.stale_motion,
                alpha: w / (T::one() + w),
                clear_ticks,
            },
            joints: None,
        }
    }

    /// Forgets every joint's history (the offsets too), as after power-up.
    pub fn reset(&mut self) {
        self.joints = None;
    }

    /// The angles (rad) and rates (rad/s) to use for the finite readings `q`, `qd`.
    pub fn screen(&mut self, q: &[T; N], qd: &[T; N], status: &mut Status) -> ([T; N], [T; N]) {
        let mut used = (*q, *qd);
        let Some(joints) = self.joints.as_mut() else {
            let mut start = [Joint::start(T::zero(), T::zero()); N];
            for (j, (&q, &qd)) in start.iter_mut().zip(q.iter().zip(qd)) {
                *j = Joint::start(q, qd);
            }
            self.joints = Some(start);
            return used;
        };
        let cells = joints.iter_mut().zip(q.iter().zip(qd));
        let outs = used.0.iter_mut().zip(used.1.iter_mut());
        for (index, ((joint, (&q, &qd)), (q_out, qd_out))) in cells.zip(outs).enumerate() {
            let (angle, rate) = step(&self.limits, joint, q, qd, status);
            if joint.clear > 0 {
                status.insert(Status::encoder(index));
            }
            joint.raw = q;
            joint.angle = angle;
            joint.rate = rate;
            (*q_out, *qd_out) = (angle, rate);
        }
        used
    }
}

/// One joint's tick: the angle (rad) and rate (rad/s) to use for the reading `(q, qd)`.
#[inline]
fn step<T: Real>(m: &Limits<T>, joint: &mut Joint<T>, q: T, qd: T, status: &mut Status) -> (T, T) {
    let motion = joint.rate * m.dt;
    let predicted = joint.angle + motion;
    let corrected = q - joint.offset;
    let error = corrected - predicted;
    if q != joint.raw
        && joint.clear == 0
        && !joint.stale
        && error.abs() <= m.max_step
        && motion.abs() <= m.plausible
    {
        // The common tick, decided by the tests below in one: a fresh count where the
        // prediction says (a finite error, so both are finite), the encoder trusted.
        joint.unchanged = 0;
        return (corrected, qd);
    }
    let prediction = Prediction {
        motion,
        predicted,
        corrected,
        error,
    };
    uncommon_step(m, joint, q, qd, &prediction, status)
}

/// The prediction of one joint's angle this tick, rad.
struct Prediction<T> {
    /// `rate dt`, the motion the last trusted rate predicts.
    motion: T,
    /// `angle + motion`.
    predicted: T,
    /// The reading less the absorbed jumps.
    corrected: T,
    /// `corrected - predicted`.
    error: T,
}

/// [`step`] for a tick that is not the common one (a repeated or implausible count, an
/// encoder not trusted): out of line and cold, so the common tick stays short.
#[cold]
#[inline(never)]
fn uncommon_step<T: Real>(
    m: &Limits<T>,
    joint: &mut Joint<T>,
    q: T,
    qd: T,
    p: &Prediction<T>,
    status: &mut Status,
) -> (T, T) {
    let Prediction {
        motion,
        predicted,
        corrected,
        error,
    } = *p;
    if !(all_finite([predicted, corrected])
        && motion.abs() <= m.plausible
        && error.abs() <= m.plausible)
    {
        // No motion the checks reason about (a hostile reading was trusted, a jump too
        // large to be lost counts, or the offset overflowed): the history restarts here.
        *joint = Joint::start(q, qd);
        return (q, qd);
    }
    if q == joint.raw {
        joint.unchanged = joint.unchanged.saturating_add(1);
        let moved = joint.rate.abs() * m.dt * T::lit(f64::from(joint.unchanged));
        if joint.stale || moved > m.stale_motion {
            // Stale: dead-reckon at the last trusted rate.
            joint.stale = true;
            status.insert(Status::ENCODER_STALE);
            return hold(m, joint, predicted);
        }
        return trusted(m, joint, corrected, qd);
    }
    joint.unchanged = 0;
    if joint.stale {
        // The first fresh count after a stale spell: re-synchronise, keep the rate.
        joint.stale = false;
        joint.resync = true;
        return hold(m, joint, corrected);
    }
    if !joint.resync && error.abs() > m.max_step {
        // An impossible jump: absorb it as an offset. (Not within `clear_time` of a
        // re-synchronisation: the rate behind the prediction is the stale spell's, and the
        // counts that follow are right.)
        joint.offset += error;
        status.insert(Status::ENCODER_JUMP);
        return hold(m, joint, predicted);
    }
    trusted(m, joint, corrected, qd)
}

/// A tick without a trusted reading: `angle` (rad) at the last trusted rate, and the
/// encoder distrusted for `clear_time`.
fn hold<T: Real>(m: &Limits<T>, joint: &mut Joint<T>, angle: T) -> (T, T) {
    joint.own_rate = joint.rate;
    joint.clear = m.clear_ticks;
    (angle, joint.rate)
}

/// A plausible reading: the corrected angle (rad), and the interface's rate or, within
/// `clear_time` of a fault, the detector's own (rad/s). The detector's rate is filtered only
/// while it is used: [`hold`] restarts it from the last trusted rate at each fault.
fn trusted<T: Real>(m: &Limits<T>, joint: &mut Joint<T>, corrected: T, rate: T) -> (T, T) {
    if joint.clear == 0 {
        return (corrected, rate);
    }
    let differenced = (corrected - joint.angle) / m.dt;
    joint.own_rate += m.alpha * (differenced - joint.own_rate);
    joint.clear -= 1;
    joint.resync = joint.clear > 0;
    (corrected, joint.own_rate)
}
