//! The momentum controller: the ZMP as the actuating signal of a loop on `K_Psi` (Section 4).
//!
//! Each tick, from the joint encoders (angles, rates) and the four corner force sensors:
//!
//! 1. `K_Psi` (eq. 8) and the gravity moment `G = g sum_i m_i x_i` from the encoders;
//!    `F_N` and the measured centre of pressure from the corner forces.
//! 2. The law (eq. 14 with a gain `k` in 1/s, our sign convention):
//!    `delta'_law = (G + k (K_Psi - K_ref)) / F_N`, so that `dK_Psi/dt = G - F_N delta'`
//!    (eq. 12) becomes `dK_Psi/dt = k (K_ref - K_Psi)` (eq. 15). Because the torque is held
//!    for a tick `dt`, `G` is taken at the middle of the hold, `G + g P_x dt / 2`
//!    (`P_x = sum_i m_i x_dot_i`, the rate at which gravity's moment drifts).
//! 3. The ZMP this asks for on the ground, `p = delta' + (phi1 - h) F_T / F_N`, is clamped into
//!    the sole less a margin (a ZMP outside the sole does not exist: the foot would tip), and
//!    `delta'` recomputed from the clamped `p`.
//! 4. The ankle torque `tau = m_0 g x_0 - phi1 F_T - F_N delta'` (eq. 6 with `phi1` for `h`),
//!    saturated at the torque limit.
//!
//! ## The tangential force `F_T`
//! The corner sensors measure only normal forces, but `F_T` enters wherever `phi1 != 0`.
//! [`TangentialForce::MomentumDerivative`] (the default) estimates it as the time derivative of
//! the chain's linear momentum `P_x = sum_i m_i x_dot_i` from the encoders (`F_T = dP_x/dt`,
//! Newton), by differencing at the tick rate through a first-order low-pass filter.
//! [`TangentialForce::Zero`] takes the quasi-static `F_T = 0`.
//!
//! ## Safe output
//! When the foot is unloaded (`F_N` below the minimum), an input is not finite, or finite but
//! extreme inputs overflow, the law is not applied: the ankle torque is **zero** (the motor
//! lets go, so an airborne foot is not spun and a standing foot's ZMP settles under the
//! ankle), every output is finite, and the status says why. The filter state is kept across
//! such ticks only while the encoders stay valid.
//!
//! Every output is either the honest value or a substituted **zero**, and a zero is
//! substituted only with a flag that says why:
//!
//! | output | zero when |
//! |---|---|
//! | `momentum`, `gravity_moment` | `INVALID_JOINT` (a non-finite angle or rate), or `OVERFLOW` if it is not finite from finite encoders (rates near `MAX`, an angle sum beyond `MAX`) |
//! | `tangential_force` | `INVALID_JOINT`, or `OVERFLOW` if `P_x`, its difference quotient or the filter is not finite (the filter restarts) |
//! | `normal_force`, `cop_x`, `cop_y` | `INVALID_FORCE` (a non-finite cell reading), or `OVERFLOW` if finite readings overflow in the calibration, in `F_N` or in the moments; `cop_*` also when `UNLOADED` (`normal_force` then is the small measured total) |
//! | `ankle_torque`, `delta_prime_law`, `delta_prime`, `zmp_command` | the law is not applied (any flag of [`Status::INVALID`] or `UNLOADED`), or `OVERFLOW` if one of them is not finite |

use crate::{
    Calibration, Chain, CopReading, Foot, JointState, ModelError, Real, Status,
    ankle::ankle_torque_for_point_p,
    cop::center_of_pressure,
    forward_kinematics,
    momentum::{angular_momentum_psi, gravity_moment, linear_momentum},
    reaction::GroundReaction,
};

/// How the controller obtains the tangential ground force `F_T`.
///
/// With the `serde` feature, an internally tagged map: `{ kind = "zero" }` or
/// `{ kind = "momentum_derivative", cutoff = 30.0 }` (`cutoff` may be left out: 30 Hz; any
/// other key is an error). Written by hand, not derived: serde's derive of an internally
/// tagged enum buffers the map and needs `alloc`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TangentialForce<T> {
    /// Quasi-static: `F_T = 0`.
    Zero,
    /// `F_T = dP_x/dt` by differencing the encoder estimate of the linear momentum, low-pass
    /// filtered at `cutoff` Hz (first order, bilinear-free backward Euler).
    MomentumDerivative {
        /// Cut-off frequency of the low-pass filter, Hz. Default 30.
        cutoff: T,
    },
}

#[cfg(feature = "serde")]
mod tangential_force_serde {
    use super::{Real, TangentialForce, default_cutoff};
    use core::fmt;
    use core::marker::PhantomData;
    use serde::de::{self, MapAccess, Visitor};
    use serde::ser::SerializeStruct;

    const FIELDS: &[&str] = &["kind", "cutoff"];

    #[derive(serde::Deserialize)]
    #[serde(field_identifier, rename_all = "snake_case")]
    enum Key {
        Kind,
        Cutoff,
    }

    #[derive(serde::Deserialize)]
    #[serde(variant_identifier, rename_all = "snake_case")]
    enum Kind {
        Zero,
        MomentumDerivative,
    }

    impl<T: Real + serde::Serialize> serde::Serialize for TangentialForce<T> {
        fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
            match self {
                Self::Zero => {
                    let mut map = serializer.serialize_struct("TangentialForce", 1)?;
                    map.serialize_field("kind", "zero")?;
                    map.end()
                }
                Self::MomentumDerivative { cutoff } => {
                    let mut map = serializer.serialize_struct("TangentialForce", 2)?;
                    map.serialize_field("kind", "momentum_derivative")?;
                    map.serialize_field("cutoff", cutoff)?;
                    map.end()
                }
            }
        }
    }

    impl<'de, T: Real + serde::Deserialize<'de>> serde::Deserialize<'de> for TangentialForce<T> {
        fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
            deserializer.deserialize_struct(
                "TangentialForce",
                FIELDS,
                TangentialVisitor(PhantomData),
            )
        }
    }

    struct TangentialVisitor<T>(PhantomData<T>);

    impl<'de, T: Real + serde::Deserialize<'de>> Visitor<'de> for TangentialVisitor<T> {
        type Value = TangentialForce<T>;

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a map with `kind` (\"zero\" or \"momentum_derivative\") and `cutoff`")
        }

        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
            let (mut kind, mut cutoff) = (None, None);
            while let Some(key) = map.next_key::<Key>()? {
                match key {
                    Key::Kind if kind.is_some() => return Err(de::Error::duplicate_field("kind")),
                    Key::Kind => kind = Some(map.next_value::<Kind>()?),
                    Key::Cutoff if cutoff.is_some() => {
                        return Err(de::Error::duplicate_field("cutoff"));
                    }
                    Key::Cutoff => cutoff = Some(map.next_value::<T>()?),
                }
            }
            match kind {
                None => Err(de::Error::missing_field("kind")),
                Some(Kind::Zero) if cutoff.is_some() => Err(de::Error::custom(
                    "`cutoff` is not a field of kind \"zero\"",
                )),
                Some(Kind::Zero) => Ok(TangentialForce::Zero),
                Some(Kind::MomentumDerivative) => Ok(TangentialForce::MomentumDerivative {
                    cutoff: cutoff.unwrap_or_else(default_cutoff),
                }),
            }
        }
    }
}

/// The default cut-off of the `F_T` filter, 30 Hz.
fn default_cutoff<T: Real>() -> T {
    T::lit(30.0)
}

/// The default source of `F_T`: the momentum derivative filtered at 30 Hz.
impl<T: Real> Default for TangentialForce<T> {
    fn default() -> Self {
        Self::MomentumDerivative {
            cutoff: default_cutoff(),
        }
    }
}

/// The controller's settings as a user or a scenario file gives them: the parameters of the
/// law (paper eqs. 6, 11, 14) with their defaults, declared here once. What depends on the
/// robot and the host — the tick period, the calibration of the cells, the motor's torque
/// limit and the ankle height for `phi1` — is supplied by [`ControllerSettings::resolve`].
///
/// With the `serde` feature, every field may be left out (it takes its default) and an
/// unknown field is an error, e.g. in TOML:
///
/// ```toml
/// gain = 10.0
/// phi1 = 0.04                 # or absent: the ankle height
/// sole_margin = 0.005
/// torque_limit = 2.0          # or absent: the host's default (the motor's limit)
/// min_normal_force = 0.5
/// tangential_force = { kind = "momentum_derivative", cutoff = 30.0 }   # or { kind = "zero" }
/// ```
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
pub struct ControllerSettings<T> {
    /// Gain `k` of the law, 1/s: `dK/dt = k (K_ref - K)` (eq. 15). Default 10.
    pub gain: T,
    /// Depth `phi1` of `Psi` below the ankle, m. `None` (default): the ankle height `h`, so
    /// `Psi` is on the ground as in the paper's experiment.
    pub phi1: Option<T>,
    /// Margin between the commanded ZMP and the heel and toe edges, m. Default 0.005.
    pub sole_margin: T,
    /// Limit of the ankle torque magnitude, N m. `None` (default): the `default_torque_limit`
    /// given to [`ControllerSettings::resolve`] (the ankle motor's limit).
    pub torque_limit: Option<T>,
    /// Normal force below which the foot counts as unloaded, N. Default 0.5.
    pub min_normal_force: T,
    /// Source of `F_T`. Default: the momentum derivative filtered at 30 Hz.
    pub tangential_force: TangentialForce<T>,
}

impl<T: Real> Default for ControllerSettings<T> {
    fn default() -> Self {
        Self {
            gain: T::lit(10.0),
            phi1: None,
            sole_margin: T::lit(0.005),
            torque_limit: None,
            min_normal_force: T::lit(0.5),
            tangential_force: TangentialForce::default(),
        }
    }
}

impl<T: Real> ControllerSettings<T> {
    /// The full configuration for a robot with this foot (its ankle height is the default
    /// `phi1`), a tick period `dt` (s), the cells' `calibration`, and the torque limit (N m)
    /// to use when the settings give none. Not validated: [`MomentumController::new`] does.
    pub fn resolve(
        &self,
        foot: &Foot<T>,
        dt: T,
        calibration: Calibration<T>,
        default_torque_limit: T,
    ) -> ControllerConfig<T> {
        ControllerConfig {
            gain: self.gain,
            phi1: self.phi1.unwrap_or(foot.ankle_height),
            sole_margin: self.sole_margin,
            torque_limit: self.torque_limit.unwrap_or(default_torque_limit),
            min_normal_force: self.min_normal_force,
            dt,
            tangential_force: self.tangential_force,
            calibration,
        }
    }

    /// The settings that [`resolve`](Self::resolve) to `config`, both optional values given
    /// (the inverse up to the host-supplied parts: `dt` and the calibration).
    pub fn from_config(config: &ControllerConfig<T>) -> Self {
        Self {
            gain: config.gain,
            phi1: Some(config.phi1),
            sole_margin: config.sole_margin,
            torque_limit: Some(config.torque_limit),
            min_normal_force: config.min_normal_force,
            tangential_force: config.tangential_force,
        }
    }
}

/// Parameters of the controller. All may be changed between ticks with
/// [`MomentumController::set_config`]; `K_ref` comes with every tick. Built from
/// [`ControllerSettings::resolve`] or [`ControllerConfig::for_chain`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        deny_unknown_fields,
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct ControllerConfig<T> {
    /// Gain `k` of the law, 1/s: `dK/dt = k (K_ref - K)`. `k = 1` is the paper's eq. (14).
    pub gain: T,
    /// Depth `phi1` of the reference point `Psi` below the ankle, m (`h` puts it on the ground).
    pub phi1: T,
    /// Margin kept between the commanded ZMP and the heel and toe edges, m.
    pub sole_margin: T,
    /// Limit of the ankle torque magnitude, N m.
    pub torque_limit: T,
    /// Normal force below which the foot counts as unloaded, N.
    pub min_normal_force: T,
    /// Tick period, s (used by the `F_T` estimate).
    pub dt: T,
    /// Source of the tangential force.
    pub tangential_force: TangentialForce<T>,
    /// Calibration of the four corner cells.
    pub calibration: Calibration<T>,
}

impl<T: Real> ControllerConfig<T> {
    /// The tick period of [`ControllerConfig::for_chain`], s (1 kHz).
    pub const DESKTOP_DT: f64 = 0.001;
    /// The torque limit of [`ControllerConfig::for_chain`], N m (the desktop leg's motor).
    pub const DESKTOP_TORQUE_LIMIT: f64 = 2.0;

    /// Defaults for a desktop leg at 1 kHz: [`ControllerSettings::default`] (`k = 10 /s`,
    /// `phi1 = h`, 5 mm margin, 0.5 N minimum load, `F_T` from the momentum derivative
    /// filtered at 30 Hz) resolved with `dt` = [`Self::DESKTOP_DT`], a torque limit of
    /// [`Self::DESKTOP_TORQUE_LIMIT`] and unit calibration.
    pub fn for_chain<const N: usize>(chain: &Chain<T, N>) -> Self {
        ControllerSettings::default().resolve(
            &chain.foot,
            T::lit(Self::DESKTOP_DT),
            Calibration::identity(),
            T::lit(Self::DESKTOP_TORQUE_LIMIT),
        )
    }
}

/// Why a configuration is refused. `Copy`, usable without `std`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConfigError {
    /// The chain model is not physical.
    Model(ModelError),
    /// The gain is negative or not finite.
    Gain,
    /// `phi1` is not finite.
    Phi1,
    /// The margin is negative, not finite, or leaves no room on the sole.
    SoleMargin,
    /// The torque limit is not positive and finite.
    TorqueLimit,
    /// The minimum normal force is not positive and finite.
    MinNormalForce,
    /// The tick period is not positive and finite, or so small that the tick rate `1/dt`
    /// overflows.
    Dt,
    /// The filter cut-off is not positive and finite.
    Cutoff,
    /// A calibration gain or offset is not finite.
    Calibration,
}

impl core::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Model(e) => write!(f, "model: {e}"),
            Self::Gain => f.write_str("gain k must be finite and >= 0"),
            Self::Phi1 => f.write_str("phi1 must be finite"),
            Self::SoleMargin => {
                f.write_str("sole margin must be finite, >= 0 and less than half the sole length")
            }
            Self::TorqueLimit => f.write_str("torque limit must be finite and > 0"),
            Self::MinNormalForce => f.write_str("minimum normal force must be finite and > 0"),
            Self::Dt => f.write_str("dt must be finite and > 0, with a finite 1/dt"),
            Self::Cutoff => f.write_str("F_T filter cut-off must be finite and > 0"),
            Self::Calibration => f.write_str("calibration gains and offsets must be finite"),
        }
    }
}

impl core::error::Error for ConfigError {}

/// The sensor readings and the reference of one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickInput<T, const N: usize> {
    /// Encoder joint angles, rad (joint 0 = ankle).
    pub q: [T; N],
    /// Encoder joint rates, rad/s.
    pub qd: [T; N],
    /// Raw readings of the four corner cells, in the order of the model's corners.
    pub corner_forces: [T; 4],
    /// Momentum reference `K_ref`, N m s.
    pub k_ref: T,
}

/// What one tick computed. Every field is finite whatever the input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickOutput<T> {
    /// Ankle torque to command (on the shank, about +y), after saturation, N m.
    pub ankle_torque: T,
    /// Estimated `K_Psi` from the encoders, N m s (0 if the encoders are invalid).
    pub momentum: T,
    /// Point P from the law before clamping, `delta'_law`, m.
    pub delta_prime_law: T,
    /// Point P after clamping, `delta'`, m.
    pub delta_prime: T,
    /// The ZMP on the ground the commanded torque produces (after clamp and saturation), m.
    pub zmp_command: T,
    /// Measured centre of pressure x, m (0 when unloaded or invalid).
    pub cop_x: T,
    /// Measured centre of pressure y, m (0 when unloaded or invalid).
    pub cop_y: T,
    /// Measured total normal force `F_N`, N (0 when invalid).
    pub normal_force: T,
    /// Estimated tangential force `F_T`, N.
    pub tangential_force: T,
    /// Gravity moment `g sum_i m_i x_i`, N m.
    pub gravity_moment: T,
    /// What happened.
    pub status: Status,
}

impl<T: Real> TickOutput<T> {
    /// The names of the numeric outputs, in the order of [`TickOutput::values`].
    pub const NAMES: [&'static str; 10] = [
        "ankle_torque",
        "momentum",
        "delta_prime_law",
        "delta_prime",
        "zmp_command",
        "cop_x",
        "cop_y",
        "normal_force",
        "tangential_force",
        "gravity_moment",
    ];

    /// Every numeric output, in the order of [`TickOutput::NAMES`] (the status apart).
    pub fn values(&self) -> [T; 10] {
        [
            self.ankle_torque,
            self.momentum,
            self.delta_prime_law,
            self.delta_prime,
            self.zmp_command,
            self.cop_x,
            self.cop_y,
            self.normal_force,
            self.tangential_force,
            self.gravity_moment,
        ]
    }

    fn safe(status: Status) -> Self {
        let z = T::zero();
        Self {
            ankle_torque: z,
            momentum: z,
            delta_prime_law: z,
            delta_prime: z,
            zmp_command: z,
            cop_x: z,
            cop_y: z,
            normal_force: z,
            tangential_force: z,
            gravity_moment: z,
            status,
        }
    }
}

/// The filter state of the `F_T` estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
struct TangentialEstimate<T> {
    /// Low-pass coefficient `a = w dt / (1 + w dt)`, `w = 2 pi cutoff`; 0 for `Zero`.
    alpha: T,
    /// `P_x` of the previous valid tick, kg m/s, if any.
    previous: Option<T>,
    /// The filtered `F_T`, N.
    value: T,
}

impl<T: Real> TangentialEstimate<T> {
    fn new(source: TangentialForce<T>, dt: T) -> Self {
        let alpha = match source {
            TangentialForce::Zero => T::zero(),
            TangentialForce::MomentumDerivative { cutoff } => {
                // A finite cut-off and period whose product overflows filter nothing out.
                let w = T::two_pi() * cutoff * dt;
                if w.is_finite() {
                    w / (T::one() + w)
                } else {
                    T::one()
                }
            }
        };
        Self {
            alpha,
            previous: None,
            value: T::zero(),
        }
    }

    /// Feeds `P_x` (kg m/s) of this tick and returns the filtered `F_T` (N), or `None` when
    /// the estimate is not finite (an overflow of `P_x`, of the difference quotient or of the
    /// filter): the filter then starts afresh, as after power-up, so that one extreme tick
    /// does not poison it for good.
    fn update(&mut self, momentum_x: T, inv_dt: T) -> Option<T> {
        if let Some(previous) = self.previous {
            let raw = (momentum_x - previous) * inv_dt;
            self.value += self.alpha * (raw - self.value);
        }
        self.previous = Some(momentum_x);
        if self.value.is_finite() && momentum_x.is_finite() {
            Some(self.value)
        } else {
            self.value = T::zero();
            self.previous = None;
            None
        }
    }
}

/// The state the controller carries from tick to tick: the `F_T` estimate's filter. Read it
/// with [`MomentumController::filter_state`] and restore it with
/// [`MomentumController::set_filter_state`] to move a running controller (e.g. pickling it).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct FilterState<T> {
    /// `P_x` of the previous valid tick, kg m/s (`None` right after power-up or a gap).
    pub previous_momentum: Option<T>,
    /// The filtered `F_T`, N.
    pub tangential_force: T,
}

/// The momentum controller for a chain of `N` links above the foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MomentumController<T, const N: usize> {
    chain: Chain<T, N>,
    config: ControllerConfig<T>,
    inv_dt: T,
    tangential: TangentialEstimate<T>,
}

fn finite_all<T: Real>(values: &[T]) -> bool {
    values.iter().all(|v| v.is_finite())
}

/// `value` if finite; otherwise zero, with [`Status::OVERFLOW`] set in `status`.
fn finite_or_zero<T: Real>(value: T, status: &mut Status) -> T {
    if value.is_finite() {
        value
    } else {
        status.insert(Status::OVERFLOW);
        T::zero()
    }
}

impl<T: Real, const N: usize> MomentumController<T, N> {
    /// A controller for `chain` with `config`, both validated.
    pub fn new(chain: Chain<T, N>, config: ControllerConfig<T>) -> Result<Self, ConfigError> {
        chain.validate().map_err(ConfigError::Model)?;
        validate_config(&chain, &config)?;
        Ok(Self {
            chain,
            inv_dt: T::one() / config.dt,
            tangential: TangentialEstimate::new(config.tangential_force, config.dt),
            config,
        })
    }

    /// The model the controller uses.
    pub fn chain(&self) -> &Chain<T, N> {
        &self.chain
    }

    /// The configuration in force.
    pub fn config(&self) -> &ControllerConfig<T> {
        &self.config
    }

    /// Replaces the configuration (gain, phi1, limits...) between ticks. On error the old one
    /// stays in force. The `F_T` filter keeps its state unless its source or rate changed.
    pub fn set_config(&mut self, config: ControllerConfig<T>) -> Result<(), ConfigError> {
        validate_config(&self.chain, &config)?;
        if config.tangential_force != self.config.tangential_force || config.dt != self.config.dt {
            self.tangential = TangentialEstimate::new(config.tangential_force, config.dt);
        }
        self.inv_dt = T::one() / config.dt;
        self.config = config;
        Ok(())
    }

    /// The filter state carried between ticks.
    pub fn filter_state(&self) -> FilterState<T> {
        FilterState {
            previous_momentum: self.tangential.previous,
            tangential_force: self.tangential.value,
        }
    }

    /// Restores a state read with [`Self::filter_state`]. A non-finite value resets the
    /// filter instead, as after power-up.
    pub fn set_filter_state(&mut self, state: FilterState<T>) {
        let finite = state.tangential_force.is_finite()
            && state.previous_momentum.is_none_or(|p| p.is_finite());
        if finite {
            self.tangential.previous = state.previous_momentum;
            self.tangential.value = state.tangential_force;
        } else {
            self.reset();
        }
    }

    /// Forgets the filter state, as after power-up.
    pub fn reset(&mut self) {
        self.tangential = TangentialEstimate::new(self.config.tangential_force, self.config.dt);
    }

    /// One control tick (see the module documentation). Never panics, never allocates; every
    /// output is finite.
    pub fn tick(&mut self, input: &TickInput<T, N>) -> TickOutput<T> {
        let mut status = Status::OK;
        let chain = &self.chain;
        let cfg = &self.config;
        let g = chain.gravity;

        let joints_ok = finite_all(&input.q) && finite_all(&input.qd);
        if !joints_ok {
            status.insert(Status::INVALID_JOINT);
            self.tangential.previous = None;
        }
        if !input.k_ref.is_finite() {
            status.insert(Status::INVALID_REFERENCE);
        }
        let forces = cfg.calibration.apply(&input.corner_forces);
        let cop = center_of_pressure(&chain.foot, &forces, cfg.min_normal_force);
        match cop {
            // Finite readings that the calibration, the sum or the moments overflowed.
            CopReading::Invalid if finite_all(&input.corner_forces) => {
                status.insert(Status::OVERFLOW);
            }
            CopReading::Invalid => status.insert(Status::INVALID_FORCE),
            CopReading::Unloaded { .. } => status.insert(Status::UNLOADED),
            CopReading::Loaded(_) => {}
        }

        let mut out = TickOutput::safe(status);
        match cop {
            CopReading::Loaded(c) => {
                out.cop_x = c.x;
                out.cop_y = c.y;
                out.normal_force = c.normal_force;
            }
            CopReading::Unloaded { normal_force } => out.normal_force = normal_force,
            CopReading::Invalid => {}
        }
        if !joints_ok {
            return out;
        }

        let state = forward_kinematics(chain, &JointState::at_rest(input.q).with_rates(input.qd));
        let momentum = angular_momentum_psi(chain, &state, cfg.phi1);
        let gravity = gravity_moment(chain, &state);
        let momentum_x = linear_momentum(chain, &state).x;
        let tangential = match cfg.tangential_force {
            TangentialForce::Zero => Some(T::zero()),
            TangentialForce::MomentumDerivative { .. } => {
                self.tangential.update(momentum_x, self.inv_dt)
            }
        };
        out.momentum = finite_or_zero(momentum, &mut status);
        out.gravity_moment = finite_or_zero(gravity, &mut status);
        out.tangential_force = tangential.unwrap_or_else(|| {
            status.insert(Status::OVERFLOW);
            T::zero()
        });
        out.status = status;
        if !status.law_applied() {
            return out;
        }
        let tangential = out.tangential_force;

        let normal = out.normal_force;
        let reaction = GroundReaction { tangential, normal };
        let h = chain.foot.ankle_height;
        let shift = (cfg.phi1 - h) * tangential / normal;
        // The torque is held for one tick while the body moves on and gravity's moment
        // drifts at dG/dt = g P_x. The law uses its mean over the hold, G + g P_x dt / 2;
        // with G alone the loop settles off K_ref by about g dt / (2 z_com) K_ref.
        let gravity_hold = gravity + g * momentum_x * cfg.dt * T::lit(0.5);
        let delta_law = (gravity_hold + cfg.gain * (momentum - input.k_ref)) / normal;
        let sole = &chain.foot.sole;
        let (lo, hi) = (sole.heel + cfg.sole_margin, sole.toe - cfg.sole_margin);
        let zmp_law = delta_law + shift;
        let zmp = zmp_law.clamp(lo, hi);
        if zmp != zmp_law {
            status.insert(Status::CLAMPED);
        }
        let delta = zmp - shift;
        let raw_torque = ankle_torque_for_point_p(&chain.foot, g, reaction, delta, cfg.phi1);
        let torque = raw_torque.clamp(-cfg.torque_limit, cfg.torque_limit);
        if torque != raw_torque {
            status.insert(Status::SATURATED);
        }
        let zmp_command = zmp + (raw_torque - torque) / normal;

        let all_finite = finite_all(&[delta_law, delta, torque, zmp_command]);
        if !all_finite {
            // Only extreme (finite) inputs get here, e.g. a `K_ref` of 1e38 N m s in f32 or a
            // gravity moment over a subnormal `F_N`; no combination of them may command a
            // non-finite torque. The law is not applied, so it neither clamped nor saturated.
            status.insert(Status::OVERFLOW);
            status.remove(Status::CLAMPED | Status::SATURATED);
            out.status = status;
            return out;
        }
        out.delta_prime_law = delta_law;
        out.delta_prime = delta;
        out.zmp_command = zmp_command;
        out.ankle_torque = torque;
        out.status = status;
        out
    }
}

fn validate_config<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    cfg: &ControllerConfig<T>,
) -> Result<(), ConfigError> {
    let positive = |v: T| v.is_finite() && v > T::zero();
    if !(cfg.gain.is_finite() && cfg.gain >= T::zero()) {
        return Err(ConfigError::Gain);
    }
    if !cfg.phi1.is_finite() {
        return Err(ConfigError::Phi1);
    }
    let room = chain.foot.sole.length() * T::lit(0.5);
    if !(cfg.sole_margin.is_finite() && cfg.sole_margin >= T::zero() && cfg.sole_margin < room) {
        return Err(ConfigError::SoleMargin);
    }
    if !positive(cfg.torque_limit) {
        return Err(ConfigError::TorqueLimit);
    }
    if !positive(cfg.min_normal_force) {
        return Err(ConfigError::MinNormalForce);
    }
    if !(positive(cfg.dt) && (T::one() / cfg.dt).is_finite()) {
        return Err(ConfigError::Dt);
    }
    if let TangentialForce::MomentumDerivative { cutoff } = cfg.tangential_force {
        if !positive(cutoff) {
            return Err(ConfigError::Cutoff);
        }
    }
    if !cfg.calibration.is_finite() {
        return Err(ConfigError::Calibration);
    }
    Ok(())
}
