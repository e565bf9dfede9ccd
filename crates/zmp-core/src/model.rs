//! The planar chain model: the foot (link 0) and `N` links above it.
//!
//! Every field is public and every type is `Copy`, so a model is written as a `const` or
//! `static` item with no allocation:
//!
//! ```
//! use zmp_core::{Chain, Foot, Link, Sagittal, Sole, SolePoint};
//! static LEG: Chain<f32, 2> = Chain {
//!     gravity: 9.81,
//!     foot: Foot {
//!         mass: 0.2,
//!         com: Sagittal::new(0.02, -0.025),
//!         ankle_height: 0.03,
//!         sole: Sole { heel: -0.04, toe: 0.08, right: -0.03, left: 0.03 },
//!         corners: [
//!             SolePoint::new(-0.035, 0.025), SolePoint::new(-0.035, -0.025),
//!             SolePoint::new(0.075, 0.025), SolePoint::new(0.075, -0.025),
//!         ],
//!     },
//!     links: [
//!         Link {
//!             mass: 0.3, inertia: 1.0e-3,
//!             com: Sagittal::new(0.0, 0.08), joint: Sagittal::new(0.0, 0.0),
//!         },
//!         Link {
//!             mass: 0.5, inertia: 2.0e-3,
//!             com: Sagittal::new(0.0, 0.09), joint: Sagittal::new(0.0, 0.16),
//!         },
//!     ],
//! };
//! assert!(LEG.validate().is_ok());
//! ```
//!
//! With the `serde` feature every model type is (de)serialisable: structs as maps with their
//! field names (unknown fields refused), [`Sagittal`] as `{ x, z }`, a [`SolePoint`] corner as
//! `[x, y]`, and `links` as a sequence of exactly `N` links.

use crate::{Real, Sagittal, SolePoint};

/// The sole rectangle in the foot frame (origin at the ankle, x forward, y left), in m.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Sole<T> {
    /// x of the heel edge (the rear edge), m. Usually negative.
    pub heel: T,
    /// x of the toe edge (the front edge), m.
    pub toe: T,
    /// y of the right edge, m. Usually negative.
    pub right: T,
    /// y of the left edge, m.
    pub left: T,
}

impl<T: Real> Sole<T> {
    /// Length of the sole along x, m.
    pub fn length(&self) -> T {
        self.toe - self.heel
    }

    /// Width of the sole along y, m.
    pub fn width(&self) -> T {
        self.left - self.right
    }

    /// Distance of a point `x` on the sole's centre line to the nearer of heel and toe, m
    /// (negative outside the sole).
    pub fn edge_distance(&self, x: T) -> T {
        (x - self.heel).min(self.toe - x)
    }
}

/// Link 0: the foot, flat and still on the ground while the controller runs.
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
pub struct Foot<T> {
    /// Mass of the foot, kg (its weight enters the ankle torque, eq. 6).
    pub mass: T,
    /// Centre of mass `(x_0, z_0)` relative to the ankle, m (sagittal plane).
    pub com: Sagittal<T>,
    /// Height `h` of the ankle axis above the sole, m (the sole is at `z = -h`).
    pub ankle_height: T,
    /// The sole rectangle, the support region of the ZMP.
    pub sole: Sole<T>,
    /// Positions `(x, y)` of the four corner force sensors on the sole plane, m, relative to
    /// the point below the ankle. The order is the order of the force readings.
    pub corners: [SolePoint<T>; 4],
}

/// A rigid link above the foot, attached to its parent by a revolute joint about +y.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Link<T> {
    /// Mass, kg.
    pub mass: T,
    /// Moment of inertia about the axis through the COM parallel to y, kg m².
    pub inertia: T,
    /// Centre of mass `(x, z)` in the link frame (origin at this link's joint, axes rotated
    /// by the link's absolute pitch), m.
    pub com: Sagittal<T>,
    /// Position `(x, z)` of this link's joint in the parent link's frame, m. The first link's
    /// parent is the foot, whose frame origin *is* the ankle joint, so it must be `(0, 0)`.
    pub joint: Sagittal<T>,
}

/// A planar chain: the foot and `N` links above it (joint `i` connects link `i - 1`, or the
/// foot for `i = 0`, to link `i`; joint 0 is the ankle).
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
pub struct Chain<T, const N: usize> {
    /// Gravitational acceleration `g`, m/s², acting along −z.
    pub gravity: T,
    /// Link 0.
    pub foot: Foot<T>,
    /// Links 1..=N of the paper (index 0 here is the shank on the ankle). With `serde`, a
    /// sequence of exactly `N` links.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub links: [Link<T>; N],
}

/// Why a model is not usable. `Copy`, so it crosses any boundary, including `no_std` ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelError {
    /// A number in the model is NaN or infinite.
    NotFinite,
    /// Link `link` (0 = foot, i = `links[i - 1]`) has a mass that is not positive.
    NonPositiveMass {
        /// The offending link in the paper's numbering (0 = foot).
        link: usize,
    },
    /// Link `link` has a negative moment of inertia.
    NegativeInertia {
        /// The offending link in the paper's numbering.
        link: usize,
    },
    /// The sole's heel is not behind its toe, or its right edge not right of its left.
    EmptySole,
    /// A corner sensor lies outside the sole rectangle.
    CornerOutsideSole,
    /// The four corners do not span the sole: the centre of pressure is undetermined.
    DegenerateCorners,
    /// The ankle height is negative.
    NegativeAnkleHeight,
    /// The first link's joint is not at the ankle (the chain origin).
    FirstJointNotAtAnkle,
    /// Gravity is not positive.
    NonPositiveGravity,
    /// A run-time chain ([`crate::any::AnyChain`]) needs 1 to [`crate::any::MAX_LINKS`]
    /// links above the foot.
    LinkCount {
        /// The number of links given.
        links: usize,
    },
}

impl core::fmt::Display for ModelError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::NotFinite => f.write_str("a model parameter is NaN or infinite"),
            Self::NonPositiveMass { link } => write!(f, "link {link} has a mass that is not > 0"),
            Self::NegativeInertia { link } => write!(f, "link {link} has a negative inertia"),
            Self::EmptySole => {
                f.write_str("the sole rectangle is empty (heel >= toe or right >= left)")
            }
            Self::CornerOutsideSole => f.write_str("a corner sensor lies outside the sole"),
            Self::DegenerateCorners => {
                f.write_str("the corner sensors do not span the sole in x and y")
            }
            Self::NegativeAnkleHeight => f.write_str("the ankle height is negative"),
            Self::FirstJointNotAtAnkle => {
                f.write_str("the first link's joint must be at the ankle, (0, 0)")
            }
            Self::NonPositiveGravity => f.write_str("gravity must be > 0"),
            Self::LinkCount { links } => write!(
                f,
                "a chain has 1 to {} links above the foot, not {links}",
                crate::any::MAX_LINKS
            ),
        }
    }
}

impl core::error::Error for ModelError {}

impl<T: Real, const N: usize> Chain<T, N> {
    /// Checks that every parameter is physical; the controller refuses a model that is not.
    pub fn validate(&self) -> Result<(), ModelError> {
        let foot = &self.foot;
        let sole = &foot.sole;
        let finite = [
            self.gravity,
            foot.mass,
            foot.com.x,
            foot.com.z,
            foot.ankle_height,
            sole.heel,
            sole.toe,
            sole.right,
            sole.left,
        ]
        .into_iter()
        .chain(foot.corners.iter().flat_map(|c| [c.x, c.y]))
        .chain(
            self.links
                .iter()
                .flat_map(|l| [l.mass, l.inertia, l.com.x, l.com.z, l.joint.x, l.joint.z]),
        )
        .all(|v| v.is_finite());
        if !finite {
            return Err(ModelError::NotFinite);
        }
        if self.gravity <= T::zero() {
            return Err(ModelError::NonPositiveGravity);
        }
        if foot.mass <= T::zero() {
            return Err(ModelError::NonPositiveMass { link: 0 });
        }
        for (i, link) in self.links.iter().enumerate() {
            if link.mass <= T::zero() {
                return Err(ModelError::NonPositiveMass { link: i + 1 });
            }
            if link.inertia < T::zero() {
                return Err(ModelError::NegativeInertia { link: i + 1 });
            }
        }
        if let Some(first) = self.links.first()
            && (first.joint.x != T::zero() || first.joint.z != T::zero())
        {
            return Err(ModelError::FirstJointNotAtAnkle);
        }
        if foot.ankle_height < T::zero() {
            return Err(ModelError::NegativeAnkleHeight);
        }
        if sole.heel >= sole.toe || sole.right >= sole.left {
            return Err(ModelError::EmptySole);
        }
        let inside = |c: &SolePoint<T>| {
            c.x >= sole.heel && c.x <= sole.toe && c.y >= sole.right && c.y <= sole.left
        };
        if !foot.corners.iter().all(inside) {
            return Err(ModelError::CornerOutsideSole);
        }
        let (mut x_min, mut x_max, mut y_min, mut y_max) =
            (sole.toe, sole.heel, sole.left, sole.right);
        for c in &foot.corners {
            x_min = x_min.min(c.x);
            x_max = x_max.max(c.x);
            y_min = y_min.min(c.y);
            y_max = y_max.max(c.y);
        }
        if x_max <= x_min || y_max <= y_min {
            return Err(ModelError::DegenerateCorners);
        }
        Ok(())
    }

    /// Total mass of foot and links, kg.
    pub fn total_mass(&self) -> T {
        self.links
            .iter()
            .fold(self.foot.mass, |acc, link| acc + link.mass)
    }

    /// Converts every parameter to another scalar type (e.g. an `f64` model to `f32`).
    pub fn cast<U: Real>(&self) -> Chain<U, N> {
        let c = |x: T| U::lit(nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN));
        let v = |p: Sagittal<T>| Sagittal::new(c(p.x), c(p.z));
        let corner = |p: SolePoint<T>| SolePoint::new(c(p.x), c(p.y));
        let s = &self.foot.sole;
        Chain {
            gravity: c(self.gravity),
            foot: Foot {
                mass: c(self.foot.mass),
                com: v(self.foot.com),
                ankle_height: c(self.foot.ankle_height),
                sole: Sole {
                    heel: c(s.heel),
                    toe: c(s.toe),
                    right: c(s.right),
                    left: c(s.left),
                },
                corners: self.foot.corners.map(corner),
            },
            links: self.links.map(|l| Link {
                mass: c(l.mass),
                inertia: c(l.inertia),
                com: v(l.com),
                joint: v(l.joint),
            }),
        }
    }
}
