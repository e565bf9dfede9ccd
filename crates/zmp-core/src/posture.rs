//! The posture outer loop: a momentum reference that brings the centre of mass back over a
//! chosen point, so that the leg stands for minutes instead of creeping until it falls.
//!
//! The paper's law (eq. 15) regulates `K_Psi`, not where the body is: with `K_ref = 0` any
//! lean is an equilibrium, and the small errors of a real loop integrate into a drift of the
//! centre of mass. The outer loop closes that integral.
//!
//! ## Derivation
//! For a leg that moves mostly as one body about its ankle (the knee's swing only adds a
//! zero-mean term), `K_Psi = sum_i [I_i omega_i + m_i ((z_i + phi1) x_dot_i - x_i z_dot_i)]`
//! (eq. 8) is, to first order about upright (`z_dot_i ~ 0`), the linear momentum's moment
//! about `Psi`: `K ~ M z~ x_dot_c`, with `M` the total mass, `x_c` the centre of mass and
//! `z~ = z_c + phi1` its height above `Psi`. With the inner loop `dK/dt = k (K_ref - K)` and
//!
//! ```text
//! K_ref = K_user - M z~ lambda (x_c - x_ref)
//! ```
//!
//! the lean `e = x_c - x_ref` (at `K_user = 0`) obeys `M z~ e_ddot = dK/dt = -k M z~ (lambda e + e_dot)`,
//! that is
//!
//! ```text
//! e_ddot + k e_dot + k lambda e = 0,
//! ```
//!
//! a second-order loop whose poles are `-k/2 +- sqrt(k²/4 - k lambda)`. **The rule:**
//! `lambda = k / 4` puts both at `-k/2` (critical damping: no overshoot of the lean, the
//! fastest return that leaves the inner loop its own bandwidth). A larger `lambda` rings, a
//! smaller one returns more slowly. The gain on the lean, `k_c = M z~ lambda` (N s), comes
//! from the model (`M`) and the posture (`z~`), evaluated each tick.
//!
//! The inner loop, eq. (15), is untouched: the outer loop only moves its reference. A
//! constant `K_user` is followed in the short term; in the long term the outer loop wins (a
//! steady `K` means a steady lean rate, which it stops).

use crate::{Real, Sagittal};

/// The posture loop's settings. With the `serde` feature every field may be left out, and an
/// empty table (`[posture]`) turns the loop on at its defaults.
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
pub struct PostureConfig<T> {
    /// Where the whole centre of mass (foot included) is held, x relative to the ankle, m.
    /// Default 0: over the ankle, where the ankle motor works least.
    pub x_ref: T,
    /// Rate `lambda` of the return, 1/s. `None` (default): [`critical_rate`] of the gain.
    pub rate: Option<T>,
}

impl<T: Real> Default for PostureConfig<T> {
    fn default() -> Self {
        Self {
            x_ref: T::zero(),
            rate: None,
        }
    }
}

impl<T: Real> PostureConfig<T> {
    /// `x_ref` finite and the rate, if given, finite and `>= 0`.
    pub fn is_valid(&self) -> bool {
        self.x_ref.is_finite() && self.rate.is_none_or(|r| r.is_finite() && r >= T::zero())
    }

    /// The rate in force for the inner gain `gain` (1/s).
    pub fn rate_for(&self, gain: T) -> T {
        self.rate.unwrap_or_else(|| critical_rate(gain))
    }
}

/// The posture rate that makes the two loops critically damped, `lambda = k / 4`, 1/s
/// (see the module documentation).
pub fn critical_rate<T: Real>(gain: T) -> T {
    gain * T::lit(0.25)
}

/// The momentum reference `K_ref = K_user - M z~ lambda (x_c - x_ref)`, N m s, for the
/// total mass `mass` (kg), the centre of mass `com` (m, ankle frame), the depth `phi1` of
/// `Psi` (m), the wanted `x_ref` (m) and the rate `rate` (1/s). The height `z~ = z_c + phi1`
/// is taken as 0 if negative (a leg hanging below `Psi` is not balanced by this loop).
pub fn posture_reference<T: Real>(
    k_user: T,
    mass: T,
    com: Sagittal<T>,
    phi1: T,
    x_ref: T,
    rate: T,
) -> T {
    // A comparison, not `max`: `max` is a libm call (`fmaxf`) on a Cortex-M4F. A NaN height
    // gives 0, as `max` would.
    let above = com.z + phi1;
    let height = if above > T::zero() { above } else { T::zero() };
    k_user - mass * height * rate * (com.x - x_ref)
}
