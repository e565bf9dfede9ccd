//! The controller's settings (what a user gives), its resolved configuration (what a tick
//! uses), and why a configuration is refused.

use super::TangentialForce;
use crate::{
    Calibration, Chain, Foot, ModelError, Real, estimator::EstimatorConfig, faults::FaultConfig,
    observer::ObserverConfig, posture::PostureConfig,
};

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
///
/// # Additions beyond the paper's law, each off unless its table is given:
/// [posture]                   # K_ref from the lean (crate::posture)
/// x_ref = 0.0
/// [estimator]                 # joint state from the dynamics (crate::estimator)
/// angle_noise = 1e-5
/// [observer]                  # disturbance observer on the momentum (crate::observer)
/// rate = 20.0
/// [fault_detection]           # sensor-fault detection (crate::faults); or
/// cell_tolerance = 0.5        #   fault_detection = true / false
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
    /// The posture outer loop (`K_ref` from the lean). Default `None`: the paper's law.
    pub posture: Option<PostureConfig<T>>,
    /// The model-based estimator of the joint state. Default `None`: the encoder readings
    /// are used as they come.
    pub estimator: Option<EstimatorConfig<T>>,
    /// The disturbance observer on the momentum balance (friction, contact compliance).
    /// Default `None`.
    pub observer: Option<ObserverConfig<T>>,
    /// Sensor-fault detection (stuck, dead, biased, spiking cells; jumping and stale
    /// encoders; dropped ticks). Default `None`. With serde, `true` is the default
    /// thresholds and `false` is off, as well as a table.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "flag_or_table::deserialize")
    )]
    pub fault_detection: Option<FaultConfig<T>>,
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
            posture: None,
            estimator: None,
            observer: None,
            fault_detection: None,
        }
    }
}

impl<T: Real> ControllerSettings<T> {
    /// The paper's law with every addition on at its defaults: the posture loop, the
    /// estimator with `F_T` from its model, the disturbance observer and fault detection.
    pub fn with_additions(mut self) -> Self {
        self.posture = Some(PostureConfig::default());
        self.estimator = Some(EstimatorConfig::default());
        self.observer = Some(ObserverConfig::default());
        self.fault_detection = Some(FaultConfig::default());
        self.tangential_force = TangentialForce::Model;
        self
    }

    /// The same settings with every addition off: the paper's pure law (eq. 14), `F_T` from
    /// the momentum derivative if it came from the model.
    pub fn paper_law(mut self) -> Self {
        self.posture = None;
        self.estimator = None;
        self.observer = None;
        self.fault_detection = None;
        if self.tangential_force == TangentialForce::Model {
            self.tangential_force = TangentialForce::default();
        }
        self
    }

    /// `true` if no addition is on (the paper's law).
    pub fn is_paper_law(&self) -> bool {
        self.posture.is_none()
            && self.estimator.is_none()
            && self.observer.is_none()
            && self.fault_detection.is_none()
    }

    /// The full configuration for a robot with this foot (its ankle height is the default
    /// `phi1`), a tick period `dt` (s), the cells' `calibration`, and the torque limit (N m)
    /// to use when the settings give none. Not validated: [`MomentumController::new`](crate::MomentumController::new) does.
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
            posture: self.posture,
            estimator: self.estimator,
            observer: self.observer,
            fault_detection: self.fault_detection,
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
            posture: config.posture,
            estimator: config.estimator,
            observer: config.observer,
            fault_detection: config.fault_detection,
        }
    }
}

/// Parameters of the controller. All may be changed between ticks with
/// [`MomentumController::set_config`](crate::MomentumController::set_config); `K_ref` comes with every tick. Built from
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
    /// The posture outer loop, if on.
    #[cfg_attr(feature = "serde", serde(default))]
    pub posture: Option<PostureConfig<T>>,
    /// The model-based joint-state estimator, if on.
    #[cfg_attr(feature = "serde", serde(default))]
    pub estimator: Option<EstimatorConfig<T>>,
    /// The disturbance observer, if on.
    #[cfg_attr(feature = "serde", serde(default))]
    pub observer: Option<ObserverConfig<T>>,
    /// Sensor-fault detection, if on.
    #[cfg_attr(feature = "serde", serde(default))]
    pub fault_detection: Option<FaultConfig<T>>,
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
        Self::for_chain_paper_law(chain)
    }

    /// The same configuration with every addition on at its defaults
    /// ([`ControllerSettings::with_additions`]).
    pub fn with_additions(self) -> Self {
        let s = ControllerSettings::from_config(&self).with_additions();
        Self {
            tangential_force: s.tangential_force,
            posture: s.posture,
            estimator: s.estimator,
            observer: s.observer,
            fault_detection: s.fault_detection,
            ..self
        }
    }

    /// The same configuration with `friction` in the estimator's model (no change if the
    /// estimator is off).
    pub fn with_friction(mut self, friction: crate::JointFriction<T>) -> Self {
        if let Some(e) = self.estimator.as_mut() {
            e.friction = Some(friction);
        }
        self
    }

    fn for_chain_paper_law<const N: usize>(chain: &Chain<T, N>) -> Self {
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
    /// The posture loop's `x_ref` is not finite or its rate is negative or not finite.
    Posture,
    /// The estimator's noise levels are not positive and finite.
    Estimator,
    /// The observer's rate is negative or not finite.
    Observer,
    /// `F_T` from the model needs the estimator.
    ModelNeedsEstimator,
    /// A fault-detection threshold is not positive and finite.
    FaultDetection,
    /// Fault detection needs the four corners in two pairs (heel and toe) of equal `x`,
    /// mirrored in `y`.
    CornerPairs,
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
            Self::Posture => {
                f.write_str("posture x_ref must be finite and its rate finite and >= 0")
            }
            Self::Estimator => {
                f.write_str("estimator angle and acceleration noise must be finite and > 0")
            }
            Self::Observer => f.write_str("observer rate must be finite and >= 0"),
            Self::ModelNeedsEstimator => {
                f.write_str("tangential_force kind \"model\" needs the estimator")
            }
            Self::FaultDetection => {
                f.write_str("fault detection thresholds must be finite and > 0")
            }
            Self::CornerPairs => f.write_str(
                "fault detection needs the corners in two pairs of equal x (heel, toe), mirrored in y",
            ),
        }
    }
}

impl core::error::Error for ConfigError {}

pub(super) fn validate_config<T: Real, const N: usize>(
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
    if let TangentialForce::MomentumDerivative { cutoff } = cfg.tangential_force
        && !positive(cutoff)
    {
        return Err(ConfigError::Cutoff);
    }
    if !cfg.calibration.is_finite() {
        return Err(ConfigError::Calibration);
    }
    if cfg.posture.is_some_and(|p| !p.is_valid()) {
        return Err(ConfigError::Posture);
    }
    match cfg.estimator {
        Some(e) if !e.is_valid(cfg.dt) => return Err(ConfigError::Estimator),
        None if cfg.tangential_force == TangentialForce::Model => {
            return Err(ConfigError::ModelNeedsEstimator);
        }
        _ => {}
    }
    if cfg.observer.is_some_and(|o| !o.is_valid()) {
        return Err(ConfigError::Observer);
    }
    if let Some(f) = cfg.fault_detection {
        if !f.is_valid() {
            return Err(ConfigError::FaultDetection);
        }
        if crate::faults::cells::pairs(chain).is_none() {
            return Err(ConfigError::CornerPairs);
        }
    }
    Ok(())
}

/// `fault_detection = true | false | { ... }`: a flag for the defaults or off, or a table.
#[cfg(feature = "serde")]
mod flag_or_table {
    use crate::{Real, faults::FaultConfig};
    use core::marker::PhantomData;
    use serde::de::{self, Deserialize, Deserializer, MapAccess, Visitor};

    struct FlagOrTable<T>(PhantomData<T>);

    impl<'de, T: Real + Deserialize<'de>> Visitor<'de> for FlagOrTable<T> {
        type Value = Option<FaultConfig<T>>;

        fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            f.write_str("true, false or a table of fault-detection thresholds")
        }

        fn visit_bool<E: de::Error>(self, on: bool) -> Result<Self::Value, E> {
            Ok(on.then(FaultConfig::default))
        }

        fn visit_none<E: de::Error>(self) -> Result<Self::Value, E> {
            Ok(None)
        }

        fn visit_unit<E: de::Error>(self) -> Result<Self::Value, E> {
            Ok(None)
        }

        fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
            d.deserialize_any(self)
        }

        fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
            FaultConfig::deserialize(de::value::MapAccessDeserializer::new(map)).map(Some)
        }
    }

    pub fn deserialize<'de, T, D>(d: D) -> Result<Option<FaultConfig<T>>, D::Error>
    where
        T: Real + Deserialize<'de>,
        D: Deserializer<'de>,
    {
        d.deserialize_any(FlagOrTable(PhantomData))
    }
}
