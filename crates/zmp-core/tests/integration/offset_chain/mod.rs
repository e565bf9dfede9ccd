//! An asymmetric three-link chain and an independent reference for its motion.
//!
//! The desktop leg has every link's COM and joint on the link's axis (`x = 0` in the link
//! frame), so a formula that swaps or drops an `x` term can agree with the truth there. This
//! chain offsets every COM and joint (and the foot's COM) along both axes. The reference
//! below computes each link's COM and absolute pitch directly from the joint angles (the
//! rotation written out, not `Sagittal::rotated`), and the velocities and accelerations by
//! five-point finite differences along a smooth trajectory, so it shares no code with
//! `forward_kinematics` beyond the model numbers.
#![allow(dead_code)]

use crate::common::Trajectory;
use zmp_core::{Chain, Foot, Link, Sagittal, Sole, SolePoint};

/// The asymmetric chain (valid: `validate()` accepts it). 2.05 kg above a 0.3 kg foot.
pub fn offset_chain() -> Chain<f64, 3> {
    Chain {
        gravity: 9.81,
        foot: Foot {
            mass: 0.3,
            com: Sagittal::new(0.025, -0.02),
            ankle_height: 0.05,
            sole: Sole {
                heel: -0.06,
                toe: 0.14,
                right: -0.045,
                left: 0.045,
            },
            corners: [
                SolePoint::new(-0.055, 0.04),
                SolePoint::new(-0.055, -0.04),
                SolePoint::new(0.135, 0.04),
                SolePoint::new(0.135, -0.04),
            ],
        },
        links: [
            Link {
                mass: 0.4,
                inertia: 9.0e-4,
                com: Sagittal::new(0.012, 0.09),
                joint: Sagittal::new(0.0, 0.0),
            },
            Link {
                mass: 0.55,
                inertia: 1.4e-3,
                com: Sagittal::new(-0.015, 0.11),
                joint: Sagittal::new(0.01, 0.18),
            },
            Link {
                mass: 1.1,
                inertia: 3.0e-3,
                com: Sagittal::new(0.02, 0.12),
                joint: Sagittal::new(-0.008, 0.21),
            },
        ],
    }
}

/// The COM `[x, z]`, joint position `[x, z]` and absolute pitch of every link at joint
/// angles `q`, from the rotation
/// `R(theta) (a, b) = (a cos theta + b sin theta, b cos theta - a sin theta)` (a positive
/// pitch turns +z toward +x, docs/CONVENTIONS.md), accumulated joint by joint.
pub fn poses<const N: usize>(
    chain: &Chain<f64, N>,
    q: &[f64; N],
) -> [([f64; 2], [f64; 2], f64); N] {
    let mut out = [([0.0; 2], [0.0; 2], 0.0); N];
    let (mut origin, mut theta) = ([0.0, 0.0], 0.0_f64);
    for ((link, qi), pose) in chain.links.iter().zip(q.iter()).zip(out.iter_mut()) {
        // The joint sits in the parent's frame (pitch before adding this joint's angle).
        let (s, c) = theta.sin_cos();
        origin = [
            origin[0] + link.joint.x * c + link.joint.z * s,
            origin[1] + link.joint.z * c - link.joint.x * s,
        ];
        theta += qi;
        let (s, c) = theta.sin_cos();
        let com = [
            origin[0] + link.com.x * c + link.com.z * s,
            origin[1] + link.com.z * c - link.com.x * s,
        ];
        *pose = (com, origin, theta);
    }
    out
}

/// One link's motion by the reference: COM position, velocity, acceleration (`[x, z]`) and
/// absolute pitch, rate and acceleration.
#[derive(Clone, Copy, Debug)]
pub struct RefBody {
    /// COM `[x, z]`, m.
    pub c: [f64; 2],
    /// COM velocity, m/s.
    pub v: [f64; 2],
    /// COM acceleration, m/s².
    pub a: [f64; 2],
    /// Joint position `[x, z]`, m.
    pub joint: [f64; 2],
    /// Absolute pitch, rate, acceleration.
    pub theta: [f64; 3],
}

/// The reference motion of every link at time `t` of `traj`: positions from [`poses`],
/// derivatives by the five-point stencils (step 1e-3 s; truncation error ~1e-9 relative for
/// these trajectories, rounding ~1e-10).
pub fn reference<const N: usize>(
    chain: &Chain<f64, N>,
    traj: &Trajectory<N>,
    t: f64,
) -> [RefBody; N] {
    const H: f64 = 1e-3;
    let at = |dt: f64| poses(chain, &traj.at::<f64>(t + dt).q);
    let samples = [at(-2.0 * H), at(-H), at(0.0), at(H), at(2.0 * H)];
    let d1 = |f: &dyn Fn(usize) -> f64| (f(0) - 8.0 * f(1) + 8.0 * f(3) - f(4)) / (12.0 * H);
    let d2 = |f: &dyn Fn(usize) -> f64| {
        (-f(0) + 16.0 * f(1) - 30.0 * f(2) + 16.0 * f(3) - f(4)) / (12.0 * H * H)
    };
    core::array::from_fn(|i| {
        let x = |k: usize| samples[k][i].0[0];
        let z = |k: usize| samples[k][i].0[1];
        let th = |k: usize| samples[k][i].2;
        RefBody {
            c: samples[2][i].0,
            v: [d1(&x), d1(&z)],
            a: [d2(&x), d2(&z)],
            joint: samples[2][i].1,
            theta: [th(2), d1(&th), d2(&th)],
        }
    })
}
