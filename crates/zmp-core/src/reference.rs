//! Reference models: the desktop leg of `models/leg.urdf` as a `const`, for tests, examples,
//! benches and firmware that have no URDF loader. The simulator's loader test asserts that
//! the URDF gives exactly this chain, so the two cannot drift apart.

use crate::{
    Chain, Foot, JointFriction, Link, Sagittal, Sole, SolePoint, estimator::DEFAULT_STICTION_RATE,
};

/// The paper's experimental leg (Fig. 8) at desktop size: a 0.25 kg foot with a 160 × 80 mm
/// sole and the ankle 40 mm above it, a 0.35 kg shank of 160 mm on the ankle, and a 0.45 kg
/// upper link on the knee. 1.05 kg and 0.36 m in all. Joint 0 = ankle, joint 1 = knee.
pub const DESKTOP_LEG: Chain<f64, 2> = Chain {
    gravity: 9.81,
    foot: Foot {
        mass: 0.25,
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
    links: [
        Link {
            mass: 0.35,
            inertia: 7.5e-4,
            com: Sagittal::new(0.0, 0.08),
            joint: Sagittal::new(0.0, 0.0),
        },
        Link {
            mass: 0.45,
            inertia: 1.2e-3,
            com: Sagittal::new(0.0, 0.10),
            joint: Sagittal::new(0.0, 0.16),
        },
    ],
};

/// The desktop leg's joint friction (`models/leg.urdf`'s `<dynamics friction damping>`:
/// ankle 4 mN m Coulomb, knee 2 mN m, both 0.5 mN m s/rad viscous), as the estimator's
/// friction model takes it. The same loader test holds it to the URDF.
pub const DESKTOP_LEG_FRICTION: JointFriction<f64> = JointFriction {
    coulomb: [0.004, 0.002, 0.0, 0.0, 0.0, 0.0],
    viscous: [0.0005, 0.0005, 0.0, 0.0, 0.0, 0.0],
    stiction_rate: DEFAULT_STICTION_RATE,
};
