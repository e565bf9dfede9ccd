//! The desktop biped of `models/biped.urdf` as a `const`.

use crate::biped::model::{Biped, BipedLeg, Body};
use crate::{Foot, Sagittal, Sole, SolePoint};

/// One leg of the desktop biped: a 0.30 kg thigh and a 0.25 kg shank of 0.16 m each, and a
/// 0.20 kg foot with the desktop leg's sole, ankle height (0.04 m) and corner cells.
const LEG: BipedLeg<f64> = BipedLeg {
    hip: Sagittal::new(0.0, 0.0),
    thigh: Body {
        mass: 0.30,
        inertia: 6.625e-4,
        com: Sagittal::new(0.0, -0.08),
    },
    knee: Sagittal::new(0.0, -0.16),
    shank: Body {
        mass: 0.25,
        inertia: 5.52083e-4,
        com: Sagittal::new(0.0, -0.08),
    },
    ankle: Sagittal::new(0.0, -0.16),
    foot: Foot {
        mass: 0.20,
        com: Sagittal::new(0.03, -0.03),
        ankle_height: 0.04,
        sole: Sole {
            heel: -0.05,
            toe: 0.11,
            right: -0.04,
            left: 0.04,
        },
        corners: [
            SolePoint::new(-0.045, 0.035),
            SolePoint::new(-0.045, -0.035),
            SolePoint::new(0.105, 0.035),
            SolePoint::new(0.105, -0.035),
        ],
    },
    foot_inertia: 4.33333e-4,
};

/// The planar desktop biped (`models/biped.urdf`): a 0.40 kg pelvis with its COM 0.06 m
/// above the hip axes and two identical legs, 1.9 kg in all, the hips 0.36 m above the ground
/// standing straight. The hips' lateral offsets (±0.06 m in y) do not enter the planar model.
pub const DESKTOP_BIPED: Biped<f64> = Biped {
    gravity: 9.81,
    pelvis: Body {
        mass: 0.40,
        inertia: 6.0e-4,
        com: Sagittal::new(0.0, 0.06),
    },
    legs: [LEG, LEG],
};
