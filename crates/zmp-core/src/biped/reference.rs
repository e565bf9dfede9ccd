//! The desktop biped of `models/biped.urdf` as a `const`.

use crate::biped::model::{Biped, BipedLeg, Body};
use crate::reference::DESKTOP_LEG;
use crate::{Foot, Sagittal};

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
        // The desktop leg's foot geometry, declared once (`models/leg.urdf`).
        ankle_height: DESKTOP_LEG.foot.ankle_height,
        sole: DESKTOP_LEG.foot.sole,
        corners: DESKTOP_LEG.foot.corners,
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
