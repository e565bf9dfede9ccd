//! Forward kinematics of the chain with the foot flat and still (the paper's standing phase).
//!
//! Link `i`'s frame has its origin at its joint and is rotated by the absolute pitch
//! `theta_i = q_0 + ... + q_i` about +y. A vector `r = (r_x, r_z)` in that frame is
//! `R(theta) r = (cos theta r_x + sin theta r_z, -sin theta r_x + cos theta r_z)` in the
//! ankle frame, so a positive pitch moves the top of an upright link toward +x.
//!
//! For a point `p = o + R r` of a link with pitch rate `omega` and acceleration `alpha`
//! (with `v = R r`):
//!
//! ```text
//! p_dot  = o_dot  + omega (v_z, -v_x)
//! p_ddot = o_ddot + alpha (v_z, -v_x) - omega^2 (v_x, v_z)
//! ```
//!
//! which is `omega × r` and `alpha × r - omega² r` for `omega` along +y.

use crate::{Chain, Real, Sagittal};

/// Joint coordinates of the `N` joints above the foot (joint 0 = ankle): angles in rad,
/// rates in rad/s, accelerations in rad/s², each about +y (child relative to parent).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointState<T, const N: usize> {
    /// Joint angles `q`, rad.
    pub q: [T; N],
    /// Joint rates `q_dot`, rad/s.
    pub qd: [T; N],
    /// Joint accelerations `q_ddot`, rad/s².
    pub qdd: [T; N],
}

impl<T: Real, const N: usize> JointState<T, N> {
    /// A state with the given angles, at rest.
    pub fn at_rest(q: [T; N]) -> Self {
        Self {
            q,
            qd: [T::zero(); N],
            qdd: [T::zero(); N],
        }
    }

    /// The same angles with rates `qd` (rad/s).
    pub fn with_rates(mut self, qd: [T; N]) -> Self {
        self.qd = qd;
        self
    }

    /// `true` if every coordinate is finite.
    pub fn is_finite(&self) -> bool {
        self.q
            .iter()
            .chain(self.qd.iter())
            .chain(self.qdd.iter())
            .all(|v| v.is_finite())
    }
}

/// The state of one link in the ankle frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState<T> {
    /// Position of the link's joint `(x, z)`, m.
    pub joint: Sagittal<T>,
    /// Position of the centre of mass `(x_i, z_i)`, m.
    pub com: Sagittal<T>,
    /// Velocity of the centre of mass, m/s.
    pub com_vel: Sagittal<T>,
    /// Acceleration of the centre of mass, m/s².
    pub com_acc: Sagittal<T>,
    /// Absolute pitch `theta_i`, rad.
    pub pitch: T,
    /// Absolute pitch rate `omega_i`, rad/s.
    pub pitch_rate: T,
    /// Absolute pitch acceleration `omega_dot_i`, rad/s².
    pub pitch_acc: T,
}

impl<T: Real> BodyState<T> {
    fn still(joint: Sagittal<T>) -> Self {
        Self {
            joint,
            com: joint,
            com_vel: Sagittal::zeros(),
            com_acc: Sagittal::zeros(),
            pitch: T::zero(),
            pitch_rate: T::zero(),
            pitch_acc: T::zero(),
        }
    }
}

/// The states of the `N` links above the foot (the foot itself is still at its model pose).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainState<T, const N: usize> {
    /// `links[i]` is the state of `chain.links[i]`.
    pub links: [BodyState<T>; N],
}

/// Forward kinematics: each link's COM position, velocity and acceleration, absolute pitch,
/// pitch rate and pitch acceleration, from the joint state, with the foot flat and still.
///
/// These are the `(x_i, y_i)`, their derivatives and `omega_i`, `omega_dot_i` that enter the
/// paper's eqs. (1)–(4) and (8) (its `y` is our `z`). Units: m, m/s, m/s², rad, rad/s, rad/s².
pub fn forward_kinematics<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    joints: &JointState<T, N>,
) -> ChainState<T, N> {
    kinematics::<T, N, true>(chain, &joints.q, &joints.qd, &joints.qdd)
}

/// [`forward_kinematics`] without the accelerations, for the controller's tick, which reads
/// only positions and velocities (`K_Psi` of eq. 8, `G`, `P_x`): `com_acc` and `pitch_acc`
/// are left **zero**, not the centripetal values a zero `q_ddot` gives, so the result must
/// not reach anything that reads them (the dynamics). `chain` must be finite (validated):
/// the ankle's still frame is then skipped, to the same bits.
#[inline]
pub(crate) fn forward_velocities<T: Real, const N: usize>(
    chain: &Chain<T, N>,
    q: &[T; N],
    qd: &[T; N],
) -> ChainState<T, N> {
    kinematics::<T, N, false>(chain, q, qd, &[T::zero(); N])
}

/// The recursion of [`forward_kinematics`]; with `ACC` false the accelerations are skipped.
#[inline]
fn kinematics<T: Real, const N: usize, const ACC: bool>(
    chain: &Chain<T, N>,
    q: &[T; N],
    qd: &[T; N],
    qdd: &[T; N],
) -> ChainState<T, N> {
    let mut out = ChainState {
        links: [BodyState::still(Sagittal::zeros()); N],
    };
    // Every link's absolute pitch `theta_i = q_0 + ... + q_i`.
    let mut pitch = T::zero();
    let pitches = q.map(|q| {
        pitch += q;
        pitch
    });
    // Without the accelerations (the paper's law's tick) every sine and cosine first: the
    // recursion waits on them, and so all of them are in flight at once (the same
    // operations, so the same bits, as taking each in the recursion). With them, each in
    // the recursion: on the Cortex-M4F the early ones took the estimator's tick 8 more
    // instructions than this.
    let early = (!ACC).then(|| {
        let mut trig = [(T::zero(), T::one()); N];
        for (t, p) in trig.iter_mut().zip(pitches.iter()) {
            *t = p.sin_cos_rad();
        }
        trig
    });
    let mut early = early.iter().flatten();
    // The parent's frame: pose, joint origin, origin velocity and acceleration.
    let (mut sin, mut cos) = (T::zero(), T::one());
    let (mut rate, mut acc) = (T::zero(), T::zero());
    let mut origin = Sagittal::zeros();
    let mut origin_vel = Sagittal::zeros();
    let mut origin_acc = Sagittal::zeros();
    let links = chain.links.iter().zip(out.links.iter_mut());
    let coords = pitches.iter().zip(qd.iter().zip(qdd.iter()));
    for (i, ((link, body), (&pitch, (qd, qdd)))) in links.zip(coords).enumerate() {
        // Joint position in the parent frame, carried by the parent's motion.
        let j = link.joint.rotated(sin, cos);
        let (joint, joint_vel) = if !ACC && i == 0 {
            // The ankle, on the still foot: for a finite offset `r` (a validated chain) the
            // general step, `0 + R(0) r` and `0 + 0 × r`, is `0 + r` and `(+0, +0)` to the
            // bit (`x + 0 z` is `x` unless `x` is a zero, and `0 + ±0` is `+0`).
            (origin + link.joint, Sagittal::zeros())
        } else {
            (origin + j, origin_vel + j.turned_by(rate))
        };
        let joint_acc = if ACC {
            origin_acc + j.turned_by(acc) - j * (rate * rate)
        } else {
            Sagittal::zeros()
        };
        rate += *qd;
        if ACC {
            acc += *qdd;
        }
        (sin, cos) = match early.next() {
            Some(&trig) => trig,
            None => pitch.sin_cos_rad(),
        };
        let c = link.com.rotated(sin, cos);
        *body = BodyState {
            joint,
            com: joint + c,
            com_vel: joint_vel + c.turned_by(rate),
            com_acc: if ACC {
                joint_acc + c.turned_by(acc) - c * (rate * rate)
            } else {
                Sagittal::zeros()
            },
            pitch,
            pitch_rate: rate,
            pitch_acc: acc,
        };
        origin_acc = joint_acc;
        origin = joint;
        origin_vel = joint_vel;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::DESKTOP_LEG;

    /// `forward_velocities` gives `forward_kinematics`' positions, velocities, pitches and
    /// pitch rates to the bit (the ankle's still frame skipped), for the desktop leg and for
    /// ankle offsets of every sign (zeros of both signs included), in f32 and f64.
    #[test]
    fn forward_velocities_are_forward_kinematics_to_the_bit() {
        fn check<T: Real>() {
            // The shortest round-trip text: equal exactly when the values are (`-0.0` too).
            let bits = |v: T| format!("{v:?}");
            let values = [0.0, -0.0, 0.3, -1.2, 2.9, 1e-9];
            let offsets = [
                (0.0, 0.0),
                (-0.0, -0.0),
                (0.0, -0.0),
                (0.01, -0.02),
                (-0.03, 0.0),
            ];
            for (ox, oz) in offsets {
                let mut chain = DESKTOP_LEG.cast::<T>();
                chain.links[0].joint = Sagittal::new(T::lit(ox), T::lit(oz));
                for (&a, &b) in values.iter().zip(values.iter().rev()) {
                    let (q, qd) = ([T::lit(a), T::lit(b)], [T::lit(b), T::lit(-a)]);
                    let full = forward_kinematics(&chain, &JointState::at_rest(q).with_rates(qd));
                    let fast = forward_velocities(&chain, &q, &qd);
                    for (f, v) in full.links.iter().zip(fast.links.iter()) {
                        let pairs = [
                            (f.joint.x, v.joint.x),
                            (f.joint.z, v.joint.z),
                            (f.com.x, v.com.x),
                            (f.com.z, v.com.z),
                            (f.com_vel.x, v.com_vel.x),
                            (f.com_vel.z, v.com_vel.z),
                            (f.pitch, v.pitch),
                            (f.pitch_rate, v.pitch_rate),
                        ];
                        for (x, y) in pairs {
                            assert_eq!(bits(x), bits(y), "offset ({ox}, {oz}), q {a} {b}");
                        }
                    }
                }
            }
        }
        check::<f32>();
        check::<f64>();
    }
}
