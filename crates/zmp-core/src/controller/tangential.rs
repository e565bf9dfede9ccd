//! The tangential ground force `F_T`: where the controller takes it from, and the filter of
//! the momentum-derivative estimate.

use crate::Real;

/// How the controller obtains the tangential ground force `F_T`.
///
/// With the `serde` feature, an internally tagged map: `{ kind = "zero" }`,
/// `{ kind = "momentum_derivative", cutoff = 30.0 }` (`cutoff` may be left out: 30 Hz; any
/// other key is an error) or `{ kind = "model" }`. Written by hand, not derived: serde's derive of an internally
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
    /// `F_T = dP_x/dt` from the chain's dynamics: the joint accelerations that the
    /// [estimator](crate::estimator)'s model predicts under the torques of the last hold,
    /// through [`linear_momentum_rate`](crate::dynamics::linear_momentum_rate). Nothing is
    /// differenced, so encoder noise is not amplified. Needs the estimator.
    Model,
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
        Model,
    }

    impl<T: Real + serde::Serialize> serde::Serialize for TangentialForce<T> {
        fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
            match self {
                Self::Zero => {
                    let mut map = serializer.serialize_struct("TangentialForce", 1)?;
                    map.serialize_field("kind", "zero")?;
                    map.end()
                }
                Self::Model => {
                    let mut map = serializer.serialize_struct("TangentialForce", 1)?;
                    map.serialize_field("kind", "model")?;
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
            f.write_str(
                "a map with `kind` (\"zero\", \"momentum_derivative\" or \"model\") and `cutoff`",
            )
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
                Some(Kind::Model) if cutoff.is_some() => Err(de::Error::custom(
                    "`cutoff` is not a field of kind \"model\"",
                )),
                Some(Kind::Model) => Ok(TangentialForce::Model),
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

/// The filter state of the `F_T` estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct TangentialEstimate<T> {
    /// Low-pass coefficient `a = w dt / (1 + w dt)`, `w = 2 pi cutoff`; 0 for `Zero` and
    /// `Model`.
    alpha: T,
    /// `P_x` of the previous valid tick, kg m/s, if any.
    pub(super) previous: Option<T>,
    /// The filtered `F_T`, N.
    pub(super) value: T,
}

impl<T: Real> TangentialEstimate<T> {
    pub(super) fn new(source: TangentialForce<T>, dt: T) -> Self {
        let alpha = match source {
            TangentialForce::Zero | TangentialForce::Model => T::zero(),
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
    pub(super) fn update(&mut self, momentum_x: T, inv_dt: T) -> Option<T> {
        if let Some(previous) = self.previous {
            let raw = (momentum_x - previous) * inv_dt;
            self.value += self.alpha * (raw - self.value);
        }
        self.previous = Some(momentum_x);
        if crate::scalar::all_finite([self.value, momentum_x]) {
            Some(self.value)
        } else {
            self.value = T::zero();
            self.previous = None;
            None
        }
    }
}
