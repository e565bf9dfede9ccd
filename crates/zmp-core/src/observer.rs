//! The disturbance observer on the momentum balance: friction, contact compliance and other
//! unmodelled moments, estimated and cancelled by the law.
//!
//! ## Derivation
//! The momentum about `Psi` obeys `dK/dt = G - F_N delta' + d` (eq. 12 in our convention,
//! `G = g sum_i m_i x_i`), where `d` collects what the model leaves out: Coulomb and viscous
//! friction in the ankle (the paper's Fig. 13 offset, `~ friction / k`), the foot's tilt on
//! compliant cells, a motor that does not deliver the torque asked. With an estimate `d^`
//! the law becomes
//!
//! ```text
//! F_N delta'_law = G + d^ + k (K - K_ref)     =>     dK/dt = k (K_ref - K) + (d - d^)
//! ```
//!
//! so a constant `d` leaves no steady error once `d^ = d`. The observer compares each tick's
//! change of `K` with the change the model predicted for the torque actually commanded
//! (after clamping and saturation, so there is no wind-up):
//!
//! ```text
//! r_n   = G_hold,n - F_N,n delta'_n               (the modelled rate over the hold, N m)
//! d_raw = (K_n+1 - K_n) / dt - r_n
//! d^   += a (d_raw - d^),      a = lambda_d dt / (1 + lambda_d dt)
//! ```
//!
//! a first-order estimate of `d` at rate `lambda_d` (backward Euler). Two guards keep one
//! glitch (a finite but absurd encoder reading) from commanding a wrong torque for many
//! ticks: a `d_raw` beyond ten times the torque limit restarts the observer, and `d^` is
//! kept within the torque limit (the motor could not cancel more). The error `d - d^` of a
//! step in `d` decays at `lambda_d`; a step in `K_ref` is fully modelled, so `d^` does not
//! move and the reference response stays the first-order `e^{-k t}` of eq. (15).

use crate::Real;

/// The observer's settings. With the `serde` feature `rate` may be left out, and an empty
/// table (`[observer]`) turns the observer on at its default.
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
pub struct ObserverConfig<T> {
    /// Rate `lambda_d` at which the estimate follows the disturbance, 1/s. `None` (default):
    /// four times the law's gain `k` (fast enough that a friction step costs little of the
    /// first-order rise, slow enough to average the encoder noise in `dK/dt`; measured on
    /// the desktop leg, `2 k` leaves 0.6% of a `K_ref` step at `k = 5`, `4 k` 0.5%).
    pub rate: Option<T>,
}

impl<T: Real> Default for ObserverConfig<T> {
    fn default() -> Self {
        Self { rate: None }
    }
}

impl<T: Real> ObserverConfig<T> {
    /// The rate, if given, finite and `>= 0`.
    pub fn is_valid(&self) -> bool {
        self.rate.is_none_or(|r| r.is_finite() && r >= T::zero())
    }

    /// The filter coefficient `a = lambda_d dt / (1 + lambda_d dt)` for the law's gain `gain`
    /// (1/s) and tick `dt` (s).
    pub fn coefficient(&self, gain: T, dt: T) -> T {
        let w = self.rate.unwrap_or(gain * T::lit(4.0)) * dt;
        if w.is_finite() {
            w / (T::one() + w)
        } else {
            T::one()
        }
    }
}

/// The observer's state: the last tick's `(K, r)` and the estimate `d^`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct DisturbanceObserver<T> {
    /// `K` (N m s) and the modelled rate `r` (N m) of the previous tick, if it applied the law.
    pub(crate) previous: Option<(T, T)>,
    /// The estimate `d^`, N m.
    pub(crate) estimate: T,
}

impl<T: Real> DisturbanceObserver<T> {
    /// No estimate yet.
    pub(crate) fn new() -> Self {
        Self {
            previous: None,
            estimate: T::zero(),
        }
    }

    /// Takes this tick's `K` (N m s) and returns `d^` (N m), within `limit` (the torque
    /// limit, N m), or `None` (state reset) if it is not finite.
    pub(crate) fn update(&mut self, momentum: T, inv_dt: T, coefficient: T, limit: T) -> Option<T> {
        if let Some((k_prev, rate_prev)) = self.previous {
            let raw = (momentum - k_prev) * inv_dt - rate_prev;
            if raw.abs() > limit * T::lit(10.0) {
                *self = Self::new();
                return Some(T::zero());
            }
            self.estimate += coefficient * (raw - self.estimate);
            self.estimate = self.estimate.clamp(-limit, limit);
        }
        if self.estimate.is_finite() {
            Some(self.estimate)
        } else {
            *self = Self::new();
            None
        }
    }

    /// Records this tick's `K` (N m s) and the rate `r` (N m) the model predicts under the
    /// torque commanded.
    pub(crate) fn record(&mut self, momentum: T, rate: T) {
        self.previous = Some((momentum, rate));
    }
}
