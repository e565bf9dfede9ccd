//! The biped module: its two chains, the hand-over, the law on two feet, the swing leg and
//! the sequencer.

mod chains;
mod double;
mod handover;
mod sequencer;
mod single;
mod swing;

use zmp_core::biped::{Biped, BipedLeg, Body, DESKTOP_BIPED};
use zmp_core::{Foot, Sagittal, Sole, SolePoint};

/// A biped with nothing symmetric: legs of different lengths and masses, COMs and joints off
/// the segments' axes, the hips apart in x and z, different feet. A chain built or mapped
/// wrong shows on it where the desktop biped's symmetry could hide it.
pub fn lopsided() -> Biped<f64> {
    let foot = |mass, com_x, h, heel, toe| Foot {
        mass,
        com: Sagittal::new(com_x, -0.5 * h),
        ankle_height: h,
        sole: Sole {
            heel,
            toe,
            right: -0.04,
            left: 0.04,
        },
        corners: [
            SolePoint::new(heel + 0.005, 0.035),
            SolePoint::new(heel + 0.005, -0.035),
            SolePoint::new(toe - 0.005, 0.035),
            SolePoint::new(toe - 0.005, -0.035),
        ],
    };
    let left = BipedLeg {
        hip: Sagittal::new(0.01, -0.005),
        thigh: Body {
            mass: 0.32,
            inertia: 7.0e-4,
            com: Sagittal::new(0.004, -0.07),
        },
        knee: Sagittal::new(0.003, -0.17),
        shank: Body {
            mass: 0.21,
            inertia: 5.0e-4,
            com: Sagittal::new(-0.006, -0.09),
        },
        ankle: Sagittal::new(-0.002, -0.15),
        foot: foot(0.22, 0.025, 0.04, -0.05, 0.11),
        foot_inertia: 4.0e-4,
    };
    let right = BipedLeg {
        hip: Sagittal::new(-0.012, 0.004),
        thigh: Body {
            mass: 0.27,
            inertia: 6.1e-4,
            com: Sagittal::new(-0.003, -0.09),
        },
        knee: Sagittal::new(-0.004, -0.14),
        shank: Body {
            mass: 0.26,
            inertia: 5.6e-4,
            com: Sagittal::new(0.005, -0.07),
        },
        ankle: Sagittal::new(0.001, -0.18),
        foot: foot(0.18, 0.035, 0.035, -0.045, 0.12),
        foot_inertia: 3.6e-4,
    };
    Biped {
        gravity: 9.81,
        pelvis: Body {
            mass: 0.43,
            inertia: 6.5e-4,
            com: Sagittal::new(0.008, 0.055),
        },
        legs: [left, right],
    }
}

/// The models every property runs on.
pub fn models() -> [Biped<f64>; 2] {
    [DESKTOP_BIPED, lopsided()]
}
