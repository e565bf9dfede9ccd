//! What a tick takes in and gives out.

use crate::{Real, Status};

/// The sensor readings and the reference of one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickInput<T, const N: usize> {
    /// Encoder joint angles, rad (joint 0 = ankle).
    pub q: [T; N],
    /// Encoder joint rates, rad/s.
    pub qd: [T; N],
    /// Raw readings of the four corner cells, in the order of the model's corners.
    pub corner_forces: [T; 4],
    /// Momentum reference `K_ref`, N m s (the user's; the posture loop, if on, adds to it).
    pub k_ref: T,
    /// The joint torques commanded over the hold that ends at this tick, N m, about +y
    /// (joint 0 the ankle: the torque this controller asked for last tick, or what the host
    /// actually applied). Only the [estimator](crate::estimator) reads them, to predict the
    /// motion through the chain's dynamics; zeros are fine without it.
    pub torques: [T; N],
}

/// One declaration of the tick's numeric outputs: each field's name, unit and
/// documentation. [`TickOutput`] (with its `status`), [`TickOutput::NAMES`],
/// [`TickOutput::FIELDS`], [`TickOutput::values`] and [`TickOutput::from_values`] follow here;
/// the C API's `zmp_output`, the Python `StepResult`, its stub and its TypedDicts are
/// generated from [`TickOutput::FIELDS`] (`tests/tick_io.rs` of the workspace checks them).
/// Adding an output is one entry here, its value in the tick, and a regeneration.
macro_rules! tick_outputs {
    ($( $(#[doc = $doc:literal])+ $name:ident: $unit:literal, )*) => {
        /// What one tick computed. Every field is finite whatever the input.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct TickOutput<T> {
            $( $(#[doc = $doc])+ #[doc = concat!("\n\nUnit: ", $unit, ".")] pub $name: T, )*
            /// What happened.
            pub status: Status,
        }

        /// The number of numeric outputs of a tick ([`TickOutput::NAMES`]).
        pub const TICK_OUTPUTS: usize = [$(stringify!($name)),*].len();

        impl<T: Real> TickOutput<T> {
            /// The names of the numeric outputs, in the order of [`TickOutput::values`].
            pub const NAMES: [&'static str; TICK_OUTPUTS] = [$(stringify!($name)),*];

            /// Each numeric output's name, unit and documentation, in the order of
            /// [`TickOutput::values`].
            pub const FIELDS: [OutputSpec; TICK_OUTPUTS] = [$(OutputSpec {
                name: stringify!($name),
                unit: $unit,
                doc: concat!($($doc, "\n"),+),
            }),*];

            /// Every numeric output, in the order of [`TickOutput::NAMES`] (the status apart).
            pub fn values(&self) -> [T; TICK_OUTPUTS] {
                [$(self.$name),*]
            }

            /// The output of these `values` (in the order of [`TickOutput::NAMES`]) and
            /// `status`: the inverse of [`TickOutput::values`].
            pub fn from_values(values: [T; TICK_OUTPUTS], status: Status) -> Self {
                let [$($name),*] = values;
                Self { $($name,)* status }
            }

            /// Every numeric output zero, with `status`.
            pub(super) fn safe(status: Status) -> Self {
                Self { $($name: T::zero(),)* status }
            }
        }
    };
}

/// A numeric output of the tick as [`TickOutput::FIELDS`] declares it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutputSpec {
    /// The field's name (`"ankle_torque"`).
    pub name: &'static str,
    /// Its SI unit (`"N m"`; `"m"`...).
    pub unit: &'static str,
    /// Its documentation, one line of the declaration per line (each with a leading space).
    pub doc: &'static str,
}

/// The tick's numeric outputs, declared once: calls `$callback! { ... }` with one entry
/// `$(#[doc = ...])+ name: "unit",` per output, in the order of [`TickOutput::values`].
/// zmp-core builds [`TickOutput`] from it (`tick_outputs!`), and a crate that mirrors the
/// outputs (zmp-py's `StepResult`) builds its copy from it at compile time, so no list of the
/// outputs is written twice:
///
/// ```
/// macro_rules! names {
///     ($( $(#[doc = $doc:literal])+ $name:ident: $unit:literal, )*) => {
///         [$(stringify!($name)),*]
///     };
/// }
/// assert_eq!(zmp_core::for_tick_outputs!(names), zmp_core::TickOutput::<f64>::NAMES);
/// ```
#[macro_export]
macro_rules! for_tick_outputs {
    ($callback:ident) => {
        $callback! {
            /// Ankle torque to command (on the shank, about +y), after saturation:
            /// `tau = m_0 g x_0 - phi1 F_T - F_N delta'` (eq. 6 with `phi1` for `h`).
            ankle_torque: "N m",
            /// `K_Psi`, the angular momentum about `Psi` from the encoders (eq. 8; 0 if the encoders
            /// are invalid).
            momentum: "N m s",
            /// Point P from the law (eq. 14) before the sole clamp, `delta'_law`.
            delta_prime_law: "m",
            /// Point P after the sole clamp, `delta'`.
            delta_prime: "m",
            /// The ZMP on the ground the commanded torque produces, after clamp and saturation
            /// (eqs. 5-6).
            zmp_command: "m",
            /// Measured centre of pressure x (0 when unloaded or invalid).
            cop_x: "m",
            /// Measured centre of pressure y (0 when unloaded or invalid).
            cop_y: "m",
            /// Measured total normal force `F_N` (0 when invalid).
            normal_force: "N",
            /// Estimated tangential force `F_T`.
            tangential_force: "N",
            /// Gravity moment `G = g sum_i m_i x_i` (eq. 12).
            gravity_moment: "N m",
            /// The momentum reference the law followed: the input's `K_ref` plus the posture loop's
            /// term (0 when the reference or the encoders are invalid).
            momentum_reference: "N m s",
            /// The disturbance observer's estimate of the unmodelled moment `d` in
            /// `dK/dt = G - F_N delta' + d` (0 without the observer).
            disturbance: "N m",
        }
    };
}

for_tick_outputs!(tick_outputs);
