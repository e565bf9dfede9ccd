//! The biped as the serial chain from its stance foot, and the encoder vector mapped onto it.
//!
//! In single support the stance foot is the chain's base (link 0), and the six joints are
//! walked from it: stance ankle, knee, hip, then swing hip, knee, ankle, with the swing foot
//! the last link. The stance leg is walked **against** the URDF (child to parent); the swing
//! leg with it.
//!
//! **Links.** Each link keeps the axes of its URDF frame; only its origin moves to the joint
//! that carries it in the chain. A point `r` of the URDF frame is `r - o` in the chain frame,
//! where `o` is the new origin in URDF coordinates:
//!
//! | chain link | body | origin (`o`) | COM | joint, in the parent's chain frame |
//! |---|---|---|---|---|
//! | 0 (base) | stance foot | ankle | `foot.com` | — |
//! | `links[0]` | stance shank | ankle | `shank.com - ankle` | `(0, 0)` (the ankle) |
//! | `links[1]` | stance thigh | knee | `thigh.com - knee` | knee `= -ankle` (shank frame) |
//! | `links[2]` | pelvis | stance hip | `pelvis.com - hip_s` | hip `= -knee` (thigh frame) |
//! | `links[3]` | swing thigh | swing hip | `thigh.com` | `hip_w - hip_s` (pelvis frame) |
//! | `links[4]` | swing shank | swing knee | `shank.com` | `knee` |
//! | `links[5]` | swing foot | swing ankle | `foot.com` | `ankle` |
//!
//! **Angles.** Both walks see the same segments with the same absolute pitches; only the
//! relative angle of a joint changes sign when it is crossed from child to parent. The URDF
//! angle `q` of a joint is `theta_child - theta_parent`; in the chain the roles swap, so the
//! chain angle is `theta_parent - theta_child = -q`. With `s` the stance leg's three joints
//! and `w` the swing leg's (URDF order hip, knee, ankle):
//!
//! ```text
//! chain q' = ( -q_s.ankle, -q_s.knee, -q_s.hip, +q_w.hip, +q_w.knee, +q_w.ankle )
//! ```
//!
//! The map is linear, so rates and accelerations map the same way. Joint torques map the same
//! way too: a URDF motor torque `tau` acts `+tau` on the URDF child and `-tau` on the parent;
//! the chain's joint torque acts on the *chain's* child, which is the URDF parent on the
//! stance leg, so `tau' = -tau` there (and the power `tau' q'_dot = tau q_dot` is the same).
//! With the stance foot flat (`theta = 0`) the pelvis pitch is
//! `theta_pelvis = -(q_s.ankle + q_s.knee + q_s.hip)`, as the URDF's closure
//! `theta_foot = theta_pelvis + q_s.hip + q_s.knee + q_s.ankle = 0` says.

use crate::biped::model::{ANKLE, Biped, BipedError, HIP, KNEE, Side};
use crate::{Chain, JointState, Link, Real, Sagittal};

/// The chain from the foot `stance`: its foot the base, then the stance shank, thigh, the
/// pelvis, the swing thigh, shank and foot (the module's table). Built by value, with no
/// allocation.
pub(crate) fn stance_chain<T: Real>(biped: &Biped<T>, stance: Side) -> Chain<T, 6> {
    let s = biped.leg(stance);
    let w = biped.leg(stance.other());
    let link = |mass: T, inertia: T, com: Sagittal<T>, joint: Sagittal<T>| Link {
        mass,
        inertia,
        com,
        joint,
    };
    Chain {
        gravity: biped.gravity,
        foot: s.foot,
        links: [
            link(
                s.shank.mass,
                s.shank.inertia,
                s.shank.com - s.ankle,
                Sagittal::zeros(),
            ),
            link(
                s.thigh.mass,
                s.thigh.inertia,
                s.thigh.com - s.knee,
                -s.ankle,
            ),
            link(
                biped.pelvis.mass,
                biped.pelvis.inertia,
                biped.pelvis.com - s.hip,
                -s.knee,
            ),
            link(w.thigh.mass, w.thigh.inertia, w.thigh.com, w.hip - s.hip),
            link(w.shank.mass, w.shank.inertia, w.shank.com, w.knee),
            link(w.foot.mass, w.foot_inertia, w.foot.com, w.ankle),
        ],
    }
}

/// The biped's two stance chains, built and validated once at configuration time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StanceChains<T> {
    /// The chain from the left foot, then from the right.
    chains: [Chain<T, 6>; 2],
}

impl<T: Real> StanceChains<T> {
    /// Both chains of `biped`, or why the model is not usable.
    pub fn new(biped: &Biped<T>) -> Result<Self, BipedError> {
        biped.validate()?;
        Ok(Self {
            chains: Side::BOTH.map(|side| stance_chain(biped, side)),
        })
    }

    /// The chain from the foot `stance`.
    pub fn get(&self, stance: Side) -> &Chain<T, 6> {
        match stance {
            Side::Left => &self.chains[0],
            Side::Right => &self.chains[1],
        }
    }
}

/// One encoder-ordered vector (URDF order: left hip, knee, ankle, right hip, knee, ankle) in
/// the order and signs of the chain from `stance`: angles, rates, accelerations or torques
/// (the module's derivation).
pub fn to_stance<T: Real>(stance: Side, v: &[T; 6]) -> [T; 6] {
    let (s, w) = (stance, stance.other());
    let at = |side: Side, joint: usize| match v.get(side.index(joint)) {
        Some(&x) => x,
        None => T::zero(),
    };
    [
        -at(s, ANKLE),
        -at(s, KNEE),
        -at(s, HIP),
        at(w, HIP),
        at(w, KNEE),
        at(w, ANKLE),
    ]
}

/// The inverse of [`to_stance`]: a vector of the chain from `stance` back in URDF order.
pub fn from_stance<T: Real>(stance: Side, v: &[T; 6]) -> [T; 6] {
    let [a, k, h, wh, wk, wa] = *v;
    let mut out = [T::zero(); 6];
    let mut put = |side: Side, joint: usize, x: T| {
        if let Some(o) = out.get_mut(side.index(joint)) {
            *o = x;
        }
    };
    put(stance, ANKLE, -a);
    put(stance, KNEE, -k);
    put(stance, HIP, -h);
    let w = stance.other();
    put(w, HIP, wh);
    put(w, KNEE, wk);
    put(w, ANKLE, wa);
    out
}

/// The chain from `stance`'s joint state (accelerations zero) from the encoder angles `q`
/// (rad) and rates `qd` (rad/s) in URDF order.
pub fn stance_joint_state<T: Real>(stance: Side, q: &[T; 6], qd: &[T; 6]) -> JointState<T, 6> {
    JointState::at_rest(to_stance(stance, q)).with_rates(to_stance(stance, qd))
}
