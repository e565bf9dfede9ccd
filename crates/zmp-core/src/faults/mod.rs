//! Sensor-fault detection: which corner cells and encoders to believe this tick, and what to
//! use instead of the ones not believed (beyond the paper, which trusts every sensor).
//!
//! A dead force cell reads 0 N, a stuck one holds its last value, a loose cable spikes; the
//! law would take the centre of pressure and `F_N` they give at face value, and a stale or
//! jumping encoder corrupts `K_Psi` directly. Each check below compares a sensor with what
//! the rest of the sensors and the model say it should read, as PX4's sensor validators do
//! (stale values, implausible values, a time to clear):
//!
//! - **Cells** ([`cells`]): the sole's four cells are two pairs at the same `x` (heel and
//!   toe) mirrored in `y`. The leg is planar, so the two cells of a pair carry the same load
//!   (to the cells' errors): a pair that disagrees by more than
//!   `cell_tolerance + cell_relative (f_a + f_b)/2` holds a faulty cell, and the model says
//!   which one. A fault of `Delta` on a cell of the pair at `x_p` adds `Delta (1, x_p)` to
//!   the residuals `(sum f - W, sum f x - M)` of the total load against the weight `W = M g`
//!   and of the first moment against eq. (6), `M = m_0 g x_0 - phi1 F_T - tau_0` (the
//!   torque commanded over the last hold). The faulty cell is the one whose excess has the
//!   sign of `r_0 + r_1 x_p / l²` (the residual projected on the fault direction, `l²` the
//!   mean `x_k²` of the corners, which makes N m comparable with N). A cell whose reading
//!   has not changed by a single bit for `stale_time` while another cell's has is **stuck**.
//!   A cell not believed is replaced by its partner (the mirror image), so three cells still
//!   give `F_N` and the CoP in `x` exactly when the load is symmetric in `y`; otherwise the
//!   CoP is off by `(f_b - f_a)(x_p - p_x)/F_N`. With both cells of a pair out (no lever arm
//!   left) the controller falls back to **safe mode**: `F_N = W`, the CoP from eq. (6).
//! - **Encoders** ([`encoders`]): an angle that moves more than `max_angle_step` beyond the
//!   constant-rate prediction `q + q_dot dt` in one tick is a **jump** (a skipped count, a
//!   glitch): it is absorbed as an offset, so a lost count does not become a lean. An angle
//!   that stays bit-identical while the rate says it should have moved more than
//!   `stale_motion` is **stale**: the angle is dead-reckoned at the last trusted rate, and
//!   the first fresh reading re-synchronises. While an encoder is not trusted (and for
//!   `clear_time` after), its rate is differenced from the corrected angles by the detector
//!   (a low-pass at `rate_cutoff`), since the interface's rate carries the glitch.
//! - **A dropped tick**: every reading bit-identical to the last tick's means the controller
//!   got no new data; it repeats its last output (the torque is held) and updates nothing.
//!
//! The cell checks start `clear_time` after the foot is first loaded (the contact settles).
//! Each fault and each fallback has its flag in [`Status`], and every excluded cell and
//! distrusted encoder its own bit ([`Status::cell`], [`Status::encoder`]). A sensor comes
//! back when it has read plausibly for `clear_time`.

pub mod cells;
pub mod encoders;

use crate::{Chain, Real, Status, TickInput, TickOutput, scalar::all_finite};
use cells::CellMonitor;
use encoders::EncoderMonitor;

/// The detectors' thresholds. With the `serde` feature every field may be left out; in a
/// scenario `fault_detection = true` (or an empty table) turns detection on at these
/// defaults, `fault_detection = false` leaves it off.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        default,
        deny_unknown_fields,
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct FaultConfig<T> {
    /// Disagreement allowed between the two cells of a pair, N, on top of `cell_relative`
    /// of their mean. Default 0.5 (the default cells' noise is 0.03 N; a 0.5 N bias is the
    /// smallest fault seen).
    pub cell_tolerance: T,
    /// The part of the pair's mean load the two cells may differ by (a real foot is not
    /// loaded quite symmetrically). Default 0.2.
    pub cell_relative: T,
    /// How long a loaded cell may hold a bit-identical reading while another cell's changes
    /// before it counts as stuck, s. Default 0.015 (a 12-bit cell with 0.03 N noise repeats
    /// a reading with probability ~0.25 per tick: 15 in a row at 1 kHz, ~1e-9).
    pub stale_time: T,
    /// How long a faulty sensor must read plausibly before it is believed again, s.
    /// Default 0.02.
    pub clear_time: T,
    /// Largest change of a joint angle in one tick beyond `q + q_dot dt`, rad. Default 1e-3
    /// (a change of rate of 1 rad/s within a 1 ms tick; 33 counts of the default encoder).
    pub max_angle_step: T,
    /// The motion the trusted rate must predict before an unchanged angle counts as stale,
    /// rad. Default 3e-4 (10 counts of the default encoder).
    pub stale_motion: T,
    /// Cut-off of the detector's own rate of a distrusted joint, Hz. Default 100 (the
    /// default encoder interface's).
    pub rate_cutoff: T,
}

impl<T: Real> Default for FaultConfig<T> {
    fn default() -> Self {
        Self {
            cell_tolerance: T::lit(0.5),
            cell_relative: T::lit(0.2),
            stale_time: T::lit(0.015),
            clear_time: T::lit(0.02),
            max_angle_step: T::lit(1e-3),
            stale_motion: T::lit(3e-4),
            rate_cutoff: T::lit(100.0),
        }
    }
}

impl<T: Real> FaultConfig<T> {
    /// Every threshold positive and finite (`cell_relative` may be 0).
    pub fn is_valid(&self) -> bool {
        let positive = |v: T| v.is_finite() && v > T::zero();
        positive(self.cell_tolerance)
            && self.cell_relative.is_finite()
            && self.cell_relative >= T::zero()
            && positive(self.stale_time)
            && positive(self.clear_time)
            && positive(self.max_angle_step)
            && positive(self.stale_motion)
            && positive(self.rate_cutoff)
    }
}

/// A time in whole ticks of `dt`, rounded up, at least 1 and at most `u16::MAX`.
fn ticks<T: Real>(time: T, dt: T) -> u16 {
    let n = (time / dt).ceil();
    let n: f64 = nalgebra::try_convert(n).unwrap_or(1.0);
    if n >= f64::from(u16::MAX) {
        u16::MAX
    } else if n >= 1.0 {
        n as u16
    } else {
        1
    }
}

/// The cells' and encoders' readings after the screen, with the flags it raised.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Screened<T, const N: usize> {
    /// Joint angles to use, rad.
    pub q: [T; N],
    /// Joint rates to use, rad/s.
    pub qd: [T; N],
    /// Calibrated corner forces to use, N, with an excluded cell replaced by its partner;
    /// `None` when every cell is believed (the readings as they are).
    pub forces: Option<[T; 4]>,
    /// In safe mode, the centre of pressure `(x, F_N)` from the model (m, N).
    pub safe: Option<(T, T)>,
}

/// The detectors of every sensor and what they remember.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FaultDetector<T, const N: usize> {
    cells: CellMonitor<T>,
    encoders: EncoderMonitor<T, N>,
    /// The last tick's readings (for a repeated tick; meaningful once `held` is set).
    previous_q: [T; N],
    previous_qd: [T; N],
    previous_cells: [T; 4],
    /// The last output, repeated on a dropped tick.
    pub held: Option<TickOutput<T>>,
}

impl<T: Real, const N: usize> FaultDetector<T, N> {
    /// A detector for `chain` with `config` at the tick `dt` (s); `None` if the corners do
    /// not form two pairs of equal `x` (see [`cells::pairs`]).
    pub fn new(chain: &Chain<T, N>, config: &FaultConfig<T>, dt: T) -> Option<Self> {
        let stale = ticks(config.stale_time, dt);
        let clear = ticks(config.clear_time, dt);
        Some(Self {
            cells: CellMonitor::new(chain, config, stale, clear)?,
            encoders: EncoderMonitor::new(config, dt, clear),
            previous_q: [T::zero(); N],
            previous_qd: [T::zero(); N],
            previous_cells: [T::zero(); 4],
            held: None,
        })
    }

    /// `true` if every reading of `input` is bit for bit the last tick's (a dropped tick);
    /// records the readings otherwise. Non-finite readings never repeat.
    pub fn repeated(&mut self, input: &TickInput<T, N>) -> bool {
        let same = self.held.is_some()
            && input.corner_forces == self.previous_cells
            && input.q == self.previous_q
            && input.qd == self.previous_qd
            && all_finite(
                input
                    .q
                    .into_iter()
                    .chain(input.qd)
                    .chain(input.corner_forces),
            );
        if !same {
            self.previous_q = input.q;
            self.previous_qd = input.qd;
            self.previous_cells = input.corner_forces;
        }
        same
    }

    /// Screens one tick's finite readings: `forces` calibrated (N), the encoders' `q`
    /// (rad), `qd` (rad/s), and the model's first moment `moment` of eq. (6) (N m, `None`
    /// without a finite commanded torque). Sets the flags in `status`.
    pub fn screen(
        &mut self,
        q: &[T; N],
        qd: &[T; N],
        raw: &[T; 4],
        forces: &[T; 4],
        moment: Option<T>,
        status: &mut Status,
    ) -> Screened<T, N> {
        let (q, qd) = self.encoders.screen(q, qd, status);
        let (forces, safe) = self.cells.screen(raw, forces, moment, status);
        Screened {
            q,
            qd,
            forces,
            safe,
        }
    }

    /// Forgets what depends on the motion (after invalid encoders).
    pub fn forget_motion(&mut self) {
        self.encoders.reset();
        self.held = None;
    }
}
