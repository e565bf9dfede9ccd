//! The corner cells' checks: pair agreement isolated by the model, and stuck readings (see
//! the [module above](super) for the derivation).

use super::FaultConfig;
use crate::{Chain, Real, Status, scalar::all_finite};

/// The corners as two pairs `(a, b)` of the same `x` (within 1% of the sole's length),
/// opposite in `y`, the two pairs at different `x`; `None` if the corners do not form such
/// pairs.
pub fn pairs<T: Real, const N: usize>(chain: &Chain<T, N>) -> Option<[(usize, usize); 2]> {
    let c = &chain.foot.corners;
    let tol = chain.foot.sole.length() * T::lit(0.01);
    let mirror = |a: usize, b: usize| match (c.get(a), c.get(b)) {
        (Some(p), Some(q)) => (p.y > T::zero()) != (q.y > T::zero()) && (p.x - q.x).abs() <= tol,
        _ => false,
    };
    // Corner 0 pairs with exactly one corner; the other two must pair with each other.
    let mut partners = (1..4).filter(|&j| mirror(0, j));
    let p = partners.next()?;
    if partners.next().is_some() {
        return None;
    }
    let mut rest = (1..4).filter(|&j| j != p);
    let (a, b) = (rest.next()?, rest.next()?);
    let apart = match (c.first(), c.get(a)) {
        (Some(z), Some(q)) => (z.x - q.x).abs() > tol,
        _ => false,
    };
    (mirror(a, b) && apart).then_some([(0, p), (a, b)])
}

/// The reading of cell `k` (0 for an index out of range, which the pairs never give; the
/// callers mask `k & 3`, so the test compiles away).
fn at<T: Real>(f: &[T; 4], k: usize) -> T {
    f.get(k).copied().unwrap_or(T::zero())
}

/// What the checks remember of one cell.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
struct Cell {
    /// Ticks the cell has held its reading while another's changed.
    unchanged: u16,
    /// Ticks of plausible readings it still needs before it is believed (0: believed).
    clear: u16,
}

/// What the cell checks remember from tick to tick, and the constants they need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellMonitor<T> {
    pairs: [(usize, usize); 2],
    /// `x` of each corner relative to the ankle, m.
    x: [T; 4],
    /// `x_p / l²` of each pair, 1/m (the weight of the moment residual).
    lever: [T; 2],
    /// The weight `M g` of the whole leg, N.
    weight: T,
    /// The largest change of one cell's reading in one tick, N: a quarter of the weight.
    max_step: T,
    tolerance: T,
    relative: T,
    stale_ticks: u16,
    clear_ticks: u16,
    /// The last raw readings, and the last calibrated ones (N).
    previous: [T; 4],
    previous_force: [T; 4],
    cells: [Cell; 4],
    /// The cells not believed after the last tick, bit `k` for cell `k`.
    excluded: u8,
    /// The cells whose `unchanged` count is not zero, bit `k` for cell `k`.
    holding: u8,
    /// Ticks before the checks start: the contact settles after the foot is first loaded.
    settling: u16,
}

impl<T: Real> CellMonitor<T> {
    /// The monitor for `chain`'s foot; `None` if its corners do not form two pairs.
    pub fn new<const N: usize>(
        chain: &Chain<T, N>,
        config: &FaultConfig<T>,
        stale_ticks: u16,
        clear_ticks: u16,
    ) -> Option<Self> {
        let pairs = pairs(chain)?;
        let x = chain.foot.corners.map(|c| c.x);
        let l2 = x.iter().fold(T::zero(), |a, &v| a + v * v) * T::lit(0.25);
        let lever = pairs.map(|(a, b)| (at(&x, a) + at(&x, b)) * T::lit(0.5) / l2);
        Some(Self {
            pairs,
            x,
            lever,
            weight: chain.total_mass() * chain.gravity,
            max_step: chain.total_mass() * chain.gravity * T::lit(0.25),
            tolerance: config.cell_tolerance,
            relative: config.cell_relative,
            stale_ticks,
            clear_ticks,
            previous: [T::zero(); 4],
            previous_force: [T::zero(); 4],
            cells: [Cell::default(); 4],
            excluded: 0,
            holding: 0,
            settling: clear_ticks,
        })
    }

    /// Screens the `raw` and calibrated readings `f` (N, finite). `moment` is the model's
    /// `sum f x` of eq. (6), N m. Returns the forces to use with an excluded cell replaced by
    /// its partner (`None`: every cell believed, `f` as it is) and, in safe mode, the model's
    /// `(CoP x, F_N)`.
    ///
    /// The cells are handled as bit masks (bit `k` for cell `k`), and the residuals and the
    /// substitution are computed only when a check fails: a healthy tick costs the stuck,
    /// spike and pair tests alone.
    pub fn screen(
        &mut self,
        raw: &[T; 4],
        f: &[T; 4],
        moment: Option<T>,
        status: &mut Status,
    ) -> (Option<[T; 4]>, Option<(T, T)>) {
        let previous = core::mem::replace(&mut self.previous, *raw);
        let previous_force = core::mem::replace(&mut self.previous_force, *f);
        if self.settling > 0 {
            // The first `clear_time` of load: the contact settles, nothing is judged.
            self.settling -= 1;
            return (None, None);
        }
        // Stuck: a loaded cell bit-identical while another cell changed. A spike: a change of
        // more than a quarter of the weight in one tick (the partner of an excluded cell has
        // no other check).
        let mut changed = 0u8;
        for (k, (r, p)) in raw.iter().zip(&previous).enumerate() {
            if r != p {
                changed |= 1 << k;
            }
        }
        let mut stuck = 0u8;
        if changed != 0b1111 || self.holding != 0 {
            // Some cell held its reading now or before: count (the common tick, every cell
            // changed and none held, leaves every count at zero).
            let mut holding = 0u8;
            let cells = self.cells.iter_mut().zip(f);
            for (k, (cell, &f)) in cells.enumerate() {
                if changed & (1 << k) != 0 {
                    cell.unchanged = 0;
                } else if changed != 0 && f > T::zero() {
                    cell.unchanged = cell.unchanged.saturating_add(1);
                }
                if cell.unchanged > 0 {
                    holding |= 1 << k;
                }
                if cell.unchanged >= self.stale_ticks {
                    stuck |= 1 << k;
                }
            }
            self.holding = holding;
        }
        // The sum of the changes first: rounding is monotonic, so its rounded value is at
        // least the largest change, and the per-cell tests run only when it exceeds the step.
        let changes = f.iter().zip(&previous_force).map(|(&f, &p)| (f - p).abs());
        let mut spiked = 0u8;
        if changes.clone().fold(T::zero(), |a, d| a + d) > self.max_step {
            for (k, d) in changes.enumerate() {
                if d > self.max_step {
                    spiked |= 1 << k;
                }
            }
        }
        if stuck != 0 {
            status.insert(Status::CELL_STUCK);
        }
        let mut suspect = stuck | spiked;

        // Implausible: a pair that disagrees; the model's residuals say which cell. The
        // common tick only tests that both pairs agree.
        let disagree = self.pairs.iter().any(|&(a, b)| {
            let (fa, fb) = (at(f, a & 3), at(f, b & 3));
            !self.agree(fa, fb)
        });
        if disagree {
            suspect |= self.blame(f, moment, suspect);
        }
        if disagree || spiked != 0 {
            status.insert(Status::CELL_IMPLAUSIBLE);
        }

        if suspect == 0 && self.excluded == 0 {
            // Every cell believed, and none suspect now: nothing to count down.
            return (None, None);
        }
        let mut excluded = 0u8;
        for (k, cell) in self.cells.iter_mut().enumerate() {
            cell.clear = if suspect & (1 << k) != 0 {
                self.clear_ticks
            } else {
                cell.clear.saturating_sub(1)
            };
            if cell.clear > 0 {
                excluded |= 1 << k;
            }
        }
        self.excluded = excluded;
        if excluded == 0 {
            return (None, None);
        }
        self.substitute(f, moment, excluded, status)
    }

    /// `true` if the two cells of a pair (N) agree within `tolerance + relative` of their
    /// mean.
    #[inline]
    fn agree(&self, fa: T, fb: T) -> bool {
        (fa - fb).abs() <= self.tolerance + self.relative * (fa + fb) * T::lit(0.5)
    }

    /// The cells to blame in the pairs that disagree (bit `k` for cell `k`): one of a pair
    /// already `out` (suspect now or excluded) is the faulty one; otherwise the model's
    /// residual decides. Out of line and cold: only a tick with a disagreeing pair gets here
    /// (inlined, the compiler hoisted the residuals into every tick).
    #[cold]
    #[inline(never)]
    fn blame(&self, f: &[T; 4], moment: Option<T>, suspect: u8) -> u8 {
        let mut blamed = 0u8;
        for (&(a, b), &lever) in self.pairs.iter().zip(&self.lever) {
            let (a, b) = (a & 3, b & 3);
            let (fa, fb) = (at(f, a), at(f, b));
            if self.agree(fa, fb) {
                continue;
            }
            let out = suspect | self.excluded;
            let blame = match (out & (1 << a) != 0, out & (1 << b) != 0) {
                (true, false) => a,
                (false, true) => b,
                _ => {
                    if (fa - fb) * self.along_fault(f, moment, lever) > T::zero() {
                        a
                    } else {
                        b
                    }
                }
            };
            blamed |= 1 << blame;
        }
        blamed
    }

    /// The residual of a fault on the pair of `lever = x_p / l²` (1/m) projected on its
    /// direction `(1, x_p)`, `(sum f - W) + (sum f x - M) x_p / l²` (N): positive when the
    /// pair's cells read too much. Without a finite model moment, the total alone.
    fn along_fault(&self, f: &[T; 4], moment: Option<T>, lever: T) -> T {
        let total = f.iter().fold(T::zero(), |a, &v| a + v);
        let first_moment = f
            .iter()
            .zip(&self.x)
            .fold(T::zero(), |a, (&f, &x)| a + f * x);
        let residual = moment
            .map(|m| first_moment - m)
            .filter(|&r| all_finite([r]));
        (total - self.weight) + residual.map_or(T::zero(), |r| r * lever)
    }

    /// The forces to use with the cells of the mask `excluded` (bit `k` for cell `k`) not
    /// believed: each replaced by its partner or, with both of a pair out, safe mode (the
    /// weight and eq. (6)).
    fn substitute(
        &self,
        f: &[T; 4],
        moment: Option<T>,
        excluded: u8,
        status: &mut Status,
    ) -> (Option<[T; 4]>, Option<(T, T)>) {
        status.insert(Status::cells(excluded));
        let mut used = *f;
        let mut safe = false;
        for &(a, b) in &self.pairs {
            for (k, partner) in [(a, b), (b, a)] {
                let (k, partner) = (k & 3, partner & 3);
                if excluded & (1 << k) == 0 {
                    continue;
                }
                if excluded & (1 << partner) != 0 {
                    safe = true;
                } else {
                    if let Some(u) = used.get_mut(k) {
                        *u = at(f, partner);
                    }
                    status.insert(Status::CELLS_DEGRADED);
                }
            }
        }
        if !safe {
            return (Some(used), None);
        }
        // No lever arm left in x: the weight and eq. (6).
        status.remove(Status::CELLS_DEGRADED);
        status.insert(Status::SAFE_MODE);
        let x = moment.map_or(T::zero(), |m| m / self.weight);
        let x = if x.is_finite() { x } else { T::zero() };
        (Some(used), Some((x, self.weight)))
    }
}
