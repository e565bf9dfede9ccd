//! The support sequencer: double support, shift the load onto one foot, lift the other, hold,
//! put it down, shift back; every transition decided from the measured load, with timeouts.
//!
//! It runs beside the momentum law and tells it, tick by tick, which foot is the
//! **reference** (whose chain and `Psi` the `K` loop uses) and whether the robot stands on
//! one foot or two ([`Support`]). The law runs throughout: on two feet
//! [`crate::biped::double::double_support_law`], on one the single-foot law on the
//! reference's chain. The reference is the foot the load goes to, from the start of the
//! shift to the end of the shift back, so `K` is about one point through lift-off and
//! touchdown; it changes only on a request for the other foot, in double support, where the
//! hand-over ([`crate::biped::handover`]) is done (`SequencerOutput::handover`).
//!
//! The rules (`s` the reference foot, `w` the other; `share` = `F_Ns / (F_Ns + F_Nw)` from
//! the cells; "held" = true on every tick for `settle_time`):
//!
//! | phase | support | swing lift reference | leaves when | to |
//! |---|---|---|---|---|
//! | `Double` | two | held | a request for a foot | `Shift` (hand-over if the foot changes) |
//! | `Shift` | two | rises at `unload_rate` (the leg shortens, unloading `w`) | `share >= lift_share` held | `Lift` (lift-off) |
//! | | | | `shift_timeout` | `ShiftBack` (timed out) |
//! | `Lift` | one | minimum jerk to `lift_height` in `lift_time` | the trajectory ends | `Hold` |
//! | `Hold` | one | `lift_height` | `hold_time` | `Lower` |
//! | `Lower` | one | minimum jerk to 0 in `lower_time`, then down at `unload_rate` | `F_Nw >= touch_force` held | `ShiftBack` (touchdown) |
//! | | | | `lower_time + lower_timeout` | `Halted` (timed out: stays on one foot) |
//! | `ShiftBack` | two | down at `unload_rate` (the leg presses, loading `w`) | `share <= back_share` held | `Double` (done) |
//! | | | | `shift_timeout` | `Double` (timed out) |
//! | `Halted` | as it was | held | never (a new [`Sequencer`]) | — |
//!
//! `share_ref` ramps linearly in `shift_time` from the share at the phase's start to 1
//! (`Shift`) or to `back_share` (`ShiftBack`), for a host that shifts the load by force.
//! A non-finite cell makes the tick's load unknown: no condition holds on it (the settle
//! timer restarts), the timeouts run on, `invalid_load` is set, nothing panics.

use crate::Real;
use crate::biped::model::Side;
use crate::biped::swing::minimum_jerk;

/// The sequencer's phase (the module's table).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Phase {
    /// Standing on both feet, waiting for a request.
    Double,
    /// Shifting the load onto the reference foot.
    Shift,
    /// Lifting the other foot.
    Lift,
    /// Holding it up.
    Hold,
    /// Putting it down, until touchdown.
    Lower,
    /// Shifting the load back onto both feet.
    ShiftBack,
    /// Stopped after a timeout on one foot; the references are held.
    Halted,
}

/// On how many feet the robot stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Support {
    /// Both feet: the law on the net ZMP of the eight cells.
    Double,
    /// One foot: the single-foot law on its chain and its four cells.
    Single(Side),
}

/// What a tick decided, if anything.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Event {
    /// A cycle on this foot started (the shift).
    Started(Side),
    /// The other foot's load fell below `1 - lift_share`: lift-off, single support.
    LiftOff,
    /// The lift trajectory ended.
    Lifted,
    /// The hold ended: lowering.
    Lowering,
    /// The swing foot's load reached `touch_force`: touchdown, double support.
    Touchdown,
    /// The shift back ended: the cycle is done.
    Done,
    /// The phase timed out (the phase it left).
    TimedOut(Phase),
}

/// The sequencer's settings, every time in s, forces in N, lengths in m.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct SequencerConfig<T> {
    /// The tick period, s.
    pub dt: T,
    /// The reference foot's share of the load that ends the shift (lift-off), in (0.5, 1].
    pub lift_share: T,
    /// The share that ends the shift back, in (0, 1).
    pub back_share: T,
    /// The swing foot's load that means touchdown, N.
    pub touch_force: T,
    /// How long a load condition must hold, s (≥ 0).
    pub settle_time: T,
    /// The duration of `share_ref`'s ramps, s.
    pub shift_time: T,
    /// The longest shift (either way), s.
    pub shift_timeout: T,
    /// The rate of the swing leg's shortening (shift) and pressing (lowering past zero,
    /// shift back), m/s.
    pub unload_rate: T,
    /// The lift of the swing foot, m.
    pub lift_height: T,
    /// The lift's duration, s.
    pub lift_time: T,
    /// The hold's duration, s.
    pub hold_time: T,
    /// The lowering trajectory's duration, s.
    pub lower_time: T,
    /// How long past `lower_time` touchdown may take, s.
    pub lower_timeout: T,
}

impl<T: Real> SequencerConfig<T> {
    /// Defaults for the desktop biped at the tick `dt` (s): lift-off at 95% of the load, back
    /// at 55%, touchdown at 0.5 N, 20 ms to settle, 1 s ramps (3 s timeout), 5 mm/s of
    /// unloading, a 20 mm lift in 0.5 s, 10 s on one leg, 0.5 s down (1 s more to touch).
    pub fn desktop(dt: T) -> Self {
        Self {
            dt,
            lift_share: T::lit(0.95),
            back_share: T::lit(0.55),
            touch_force: T::lit(0.5),
            settle_time: T::lit(0.02),
            shift_time: T::lit(1.0),
            shift_timeout: T::lit(3.0),
            unload_rate: T::lit(0.005),
            lift_height: T::lit(0.02),
            lift_time: T::lit(0.5),
            hold_time: T::lit(10.0),
            lower_time: T::lit(0.5),
            lower_timeout: T::lit(1.0),
        }
    }

    /// The first setting that is out of range, by its field name.
    pub fn validate(&self) -> Result<(), &'static str> {
        let positive = |v: T| v.is_finite() && v > T::zero();
        let non_negative = |v: T| v.is_finite() && v >= T::zero();
        let half = T::lit(0.5);
        let checks = [
            ("dt", positive(self.dt)),
            (
                "lift_share",
                self.lift_share > half && self.lift_share <= T::one(),
            ),
            (
                "back_share",
                self.back_share > T::zero() && self.back_share < self.lift_share,
            ),
            ("touch_force", positive(self.touch_force)),
            ("settle_time", non_negative(self.settle_time)),
            ("shift_time", non_negative(self.shift_time)),
            ("shift_timeout", positive(self.shift_timeout)),
            ("unload_rate", non_negative(self.unload_rate)),
            ("lift_height", non_negative(self.lift_height)),
            ("lift_time", non_negative(self.lift_time)),
            ("hold_time", non_negative(self.hold_time)),
            ("lower_time", non_negative(self.lower_time)),
            ("lower_timeout", positive(self.lower_timeout)),
        ];
        match checks.iter().find(|(_, ok)| !ok) {
            Some((name, _)) => Err(name),
            None => Ok(()),
        }
    }
}

/// One tick's inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SequencerInput<T> {
    /// The calibrated cells of each foot (`[left, right]`), N.
    pub forces: [[T; 4]; 2],
    /// Stand on this foot (starts a cycle; read in `Double` only).
    pub request: Option<Side>,
}

/// One tick's outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SequencerOutput<T> {
    /// The phase after this tick.
    pub phase: Phase,
    /// On how many feet the law should stand.
    pub support: Support,
    /// The foot whose chain and `Psi` the `K` loop uses.
    pub reference: Side,
    /// The reference changed on this tick (from `reference.other()`): shift `K` and `K_ref`.
    pub handover: bool,
    /// The wanted share of the load on the reference foot.
    pub share_ref: T,
    /// The measured share on the reference foot (the last valid one if this tick's is not).
    pub share: T,
    /// The swing ankle's height reference above where it stood at the shift's start, m
    /// (negative: pressing into the ground).
    pub swing_lift: T,
    /// Time in the phase, s.
    pub phase_time: T,
    /// What this tick decided.
    pub event: Option<Event>,
    /// This tick's cells were not all finite.
    pub invalid_load: bool,
}

/// The support sequencer (the module's rules): `Copy`, no allocation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sequencer<T> {
    config: SequencerConfig<T>,
    phase: Phase,
    support: Support,
    reference: Side,
    /// Time in the phase, and how long the phase's load condition has held, s.
    time: T,
    settled: T,
    /// The swing lift reference, and its value at the phase's start, m.
    lift: T,
    lift_start: T,
    /// `share_ref` and its value at the phase's start; the last measured share.
    share_ref: T,
    share_start: T,
    share: T,
}

impl<T: Real> Sequencer<T> {
    /// A sequencer standing on both feet with `reference` the foot of the `K` loop, or the
    /// name of the setting that is out of range.
    pub fn new(config: SequencerConfig<T>, reference: Side) -> Result<Self, &'static str> {
        config.validate()?;
        let half = T::lit(0.5);
        Ok(Self {
            config,
            phase: Phase::Double,
            support: Support::Double,
            reference,
            time: T::zero(),
            settled: T::zero(),
            lift: T::zero(),
            lift_start: T::zero(),
            share_ref: half,
            share_start: half,
            share: half,
        })
    }

    /// The phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The reference foot.
    pub fn reference(&self) -> Side {
        self.reference
    }

    fn enter(&mut self, phase: Phase) {
        self.phase = phase;
        self.time = T::zero();
        self.settled = T::zero();
        self.lift_start = self.lift;
        self.share_start = self.share;
    }

    /// `true` once `condition` has held for `settle_time` (an unknown load never holds).
    fn held(&mut self, condition: Option<bool>) -> bool {
        if condition == Some(true) {
            self.settled += self.config.dt;
            // The first tick counts as one `dt`: `settle_time = 0` passes on the first.
            self.settled >= self.config.settle_time
        } else {
            self.settled = T::zero();
            false
        }
    }

    /// One tick: the measured load moves the phase on (the module's table).
    pub fn tick(&mut self, input: &SequencerInput<T>) -> SequencerOutput<T> {
        let c = self.config;
        // Each foot's load from its cells (a cell only pushes); unknown if one is not finite.
        let mut load = [T::zero(); 2];
        let mut finite = true;
        for (sum, cells) in load.iter_mut().zip(input.forces.iter()) {
            for &f in cells {
                finite &= f.is_finite();
                if f > T::zero() {
                    *sum += f;
                }
            }
        }
        let (s, w) = (self.reference, self.reference.other());
        let of = |side: Side| match side {
            Side::Left => load[0],
            Side::Right => load[1],
        };
        let total = of(s) + of(w);
        let share = (finite && total.is_finite() && total > T::zero()).then(|| of(s) / total);
        let swing_force = (finite && of(w).is_finite()).then(|| of(w));
        if let Some(share) = share {
            self.share = share;
        }
        let mut handover = false;
        let mut event = None;
        self.time += c.dt;
        let t = self.time;
        match self.phase {
            Phase::Double => {
                if let Some(side) = input.request {
                    handover = side != self.reference;
                    self.reference = side;
                    // The share is of the new reference foot.
                    if handover {
                        self.share = T::one() - self.share;
                    }
                    self.enter(Phase::Shift);
                    event = Some(Event::Started(side));
                }
            }
            Phase::Shift => {
                self.share_ref = ramp(self.share_start, T::one(), t, c.shift_time);
                self.lift = self.lift_start + c.unload_rate * t;
                if self.held(share.map(|x| x >= c.lift_share)) {
                    self.support = Support::Single(self.reference);
                    self.enter(Phase::Lift);
                    event = Some(Event::LiftOff);
                } else if t >= c.shift_timeout {
                    self.enter(Phase::ShiftBack);
                    event = Some(Event::TimedOut(Phase::Shift));
                }
            }
            Phase::Lift => {
                let (blend, _) = minimum_jerk(fraction(t, c.lift_time));
                self.lift = self.lift_start + (c.lift_height - self.lift_start) * blend;
                if t >= c.lift_time {
                    self.enter(Phase::Hold);
                    event = Some(Event::Lifted);
                }
            }
            Phase::Hold => {
                if t >= c.hold_time {
                    self.enter(Phase::Lower);
                    event = Some(Event::Lowering);
                }
            }
            Phase::Lower => {
                let (blend, _) = minimum_jerk(fraction(t, c.lower_time));
                self.lift = self.lift_start * (T::one() - blend);
                if t > c.lower_time {
                    self.lift -= c.unload_rate * (t - c.lower_time);
                }
                if self.held(swing_force.map(|f| f >= c.touch_force)) {
                    self.support = Support::Double;
                    self.enter(Phase::ShiftBack);
                    event = Some(Event::Touchdown);
                } else if t >= c.lower_time + c.lower_timeout {
                    self.enter(Phase::Halted);
                    event = Some(Event::TimedOut(Phase::Lower));
                }
            }
            Phase::ShiftBack => {
                self.share_ref = ramp(self.share_start, c.back_share, t, c.shift_time);
                self.lift = self.lift_start - c.unload_rate * t;
                if self.held(share.map(|x| x <= c.back_share)) {
                    self.support = Support::Double;
                    self.enter(Phase::Double);
                    event = Some(Event::Done);
                } else if t >= c.shift_timeout {
                    self.support = Support::Double;
                    self.enter(Phase::Double);
                    event = Some(Event::TimedOut(Phase::ShiftBack));
                }
            }
            Phase::Halted => {}
        }
        SequencerOutput {
            phase: self.phase,
            support: self.support,
            reference: self.reference,
            handover,
            share_ref: self.share_ref,
            share: self.share,
            swing_lift: self.lift,
            phase_time: self.time,
            event,
            invalid_load: !finite,
        }
    }
}

/// `t / duration` (a zero duration is done at once).
fn fraction<T: Real>(t: T, duration: T) -> T {
    if duration > T::zero() {
        t / duration
    } else {
        T::one()
    }
}

/// From `from` to `to` linearly over `duration`, held after.
fn ramp<T: Real>(from: T, to: T, t: T, duration: T) -> T {
    let u = fraction(t, duration);
    let u = if u > T::one() { T::one() } else { u };
    from + (to - from) * u
}
