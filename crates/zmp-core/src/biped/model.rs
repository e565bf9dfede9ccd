//! The biped model: a pelvis and two legs (hip, knee, ankle), planar, every joint about +y.
//!
//! Frames follow the URDF (`models/biped.urdf`): the pelvis frame is at the hip axes; each
//! leg's thigh frame is at its hip, the shank's at its knee and the foot's at its ankle, each
//! rotated by the segment's absolute pitch. The legs hang down: with every angle 0 the robot
//! stands straight, both feet flat.
//!
//! **Joint order** (the encoder vector, the URDF's order): `left hip, left knee, left ankle,
//! right hip, right knee, right ankle`, index `3 * side + joint` ([`Side::index`], with
//! [`HIP`], [`KNEE`], [`ANKLE`]). A joint angle is the child's pitch relative to its parent
//! (the pelvis → thigh → shank → foot of the URDF), about +y.

use crate::{Chain, Foot, ModelError, Real, Sagittal};

/// Index of the hip within a leg's three joints.
pub const HIP: usize = 0;
/// Index of the knee within a leg's three joints.
pub const KNEE: usize = 1;
/// Index of the ankle within a leg's three joints.
pub const ANKLE: usize = 2;

/// A leg, or the foot it stands on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Side {
    /// The left leg (+y), `legs[0]`, joints 0..3.
    Left,
    /// The right leg (−y), `legs[1]`, joints 3..6.
    Right,
}

impl Side {
    /// Both sides, in the order of `Biped::legs` and of the encoder vector.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// The other leg.
    pub const fn other(self) -> Self {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// 0 for the left leg, 1 for the right (the index into `legs` and per-foot arrays).
    pub const fn number(self) -> usize {
        match self {
            Side::Left => 0,
            Side::Right => 1,
        }
    }

    /// The index of this leg's `joint` ([`HIP`], [`KNEE`], [`ANKLE`]) in the encoder vector.
    pub const fn index(self, joint: usize) -> usize {
        3 * self.number() + joint
    }
}

/// A rigid segment in its own frame (origin at the joint that carries it in the URDF).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Body<T> {
    /// Mass, kg.
    pub mass: T,
    /// Moment of inertia about the axis through the COM parallel to y, kg m².
    pub inertia: T,
    /// Centre of mass `(x, z)` in the segment's frame, m.
    pub com: Sagittal<T>,
}

/// One leg, hanging from the pelvis.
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
pub struct BipedLeg<T> {
    /// The hip axis `(x, z)` in the pelvis frame, m.
    pub hip: Sagittal<T>,
    /// The thigh, its frame at the hip.
    pub thigh: Body<T>,
    /// The knee axis in the thigh frame, m.
    pub knee: Sagittal<T>,
    /// The shank, its frame at the knee.
    pub shank: Body<T>,
    /// The ankle axis in the shank frame, m.
    pub ankle: Sagittal<T>,
    /// The foot, its frame at the ankle: mass, COM, ankle height, sole and corner cells, as a
    /// chain's base foot takes them.
    pub foot: Foot<T>,
    /// The foot's moment of inertia about its COM (y axis), kg m²: it counts when the foot
    /// swings (the last link of the other foot's chain).
    pub foot_inertia: T,
}

/// A planar biped: the pelvis (trunk) and the two legs, `legs[Side::number()]`.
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
pub struct Biped<T> {
    /// Gravitational acceleration `g`, m/s², acting along −z.
    pub gravity: T,
    /// The pelvis, its frame at the hip axes.
    pub pelvis: Body<T>,
    /// The left and the right leg.
    pub legs: [BipedLeg<T>; 2],
}

/// Why a biped model is not usable: the [`ModelError`] of the chain from the foot `stance`
/// ([`Biped::stance_chain`]; its links are numbered from that foot: 0 the stance foot, 1
/// its shank, 2 its thigh, 3 the pelvis, 4–6 the other thigh, shank and foot).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BipedError {
    /// The foot whose chain refused the model.
    pub stance: Side,
    /// What is wrong, in that chain's numbering.
    pub error: ModelError,
}

impl core::fmt::Display for BipedError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let side = match self.stance {
            Side::Left => "left",
            Side::Right => "right",
        };
        write!(f, "the chain from the {side} foot: {}", self.error)
    }
}

impl core::error::Error for BipedError {}

impl<T: Real> Biped<T> {
    /// The leg on `side`.
    pub fn leg(&self, side: Side) -> &BipedLeg<T> {
        match side {
            Side::Left => &self.legs[0],
            Side::Right => &self.legs[1],
        }
    }

    /// Checks both stance chains ([`Chain::validate`]): every number finite, masses positive,
    /// inertias not negative, each sole and its corners usable.
    pub fn validate(&self) -> Result<(), BipedError> {
        for stance in Side::BOTH {
            self.stance_chain(stance)
                .validate()
                .map_err(|error| BipedError { stance, error })?;
        }
        Ok(())
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> T {
        self.legs.iter().fold(self.pelvis.mass, |m, leg| {
            m + leg.thigh.mass + leg.shank.mass + leg.foot.mass
        })
    }

    /// Converts every parameter to another scalar type (e.g. the `f64` [`DESKTOP_BIPED`] to
    /// `f32` for a microcontroller).
    ///
    /// [`DESKTOP_BIPED`]: crate::biped::DESKTOP_BIPED
    pub fn cast<U: Real>(&self) -> Biped<U> {
        let c = |x: T| U::lit(nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN));
        let v = |p: Sagittal<T>| Sagittal::new(c(p.x), c(p.z));
        let body = |b: &Body<T>| Body {
            mass: c(b.mass),
            inertia: c(b.inertia),
            com: v(b.com),
        };
        // A chain of no links carries the foot through `Chain::cast`.
        let foot = |f: &Foot<T>| {
            let chain: Chain<T, 0> = Chain {
                gravity: self.gravity,
                foot: *f,
                links: [],
            };
            chain.cast::<U>().foot
        };
        let leg = |l: &BipedLeg<T>| BipedLeg {
            hip: v(l.hip),
            thigh: body(&l.thigh),
            knee: v(l.knee),
            shank: body(&l.shank),
            ankle: v(l.ankle),
            foot: foot(&l.foot),
            foot_inertia: c(l.foot_inertia),
        };
        Biped {
            gravity: c(self.gravity),
            pelvis: body(&self.pelvis),
            legs: [leg(&self.legs[0]), leg(&self.legs[1])],
        }
    }

    /// The chain from the foot `stance` (see [`crate::biped::chains`]).
    pub fn stance_chain(&self, stance: Side) -> Chain<T, 6> {
        crate::biped::chains::stance_chain(self, stance)
    }
}
