//! The two stance chains of one biped describe one robot: the chain built from the URDF's
//! frames, the encoder vector's flip, and COM, `P` and `K` about any point from either foot.

use proptest::prelude::*;
use zmp_core::biped::{
    DESKTOP_BIPED, Side, StanceChains, from_stance, stance_joint_state, to_stance,
};
use zmp_core::momentum::{angular_momentum_about, center_of_mass, linear_momentum};
use zmp_core::{Chain, ChainState, Sagittal, forward_kinematics};

use super::{lopsided, models};
use crate::common::assert_close;

/// A body's COM (m) and absolute pitch (rad).
type Pose = (Sagittal<f64>, f64);

/// The robot walked the URDF's way, from the pelvis (at the origin, pitch `pelvis`), with the
/// encoder angles `q` (URDF order): each body's COM and pitch, in the order pelvis, left
/// thigh, shank, foot, right thigh, shank, foot, and the two ankles.
fn urdf_walk(
    biped: &zmp_core::biped::Biped<f64>,
    pelvis: f64,
    q: &[f64; 6],
) -> ([Pose; 7], [Sagittal<f64>; 2]) {
    let rot = |v: Sagittal<f64>, th: f64| v.rotated(th.sin(), th.cos());
    let mut bodies = [(Sagittal::zeros(), 0.0); 7];
    bodies[0] = (rot(biped.pelvis.com, pelvis), pelvis);
    let mut ankles = [Sagittal::zeros(); 2];
    for (side, leg) in biped.legs.iter().enumerate() {
        let [qh, qk, qa] = [q[3 * side], q[3 * side + 1], q[3 * side + 2]];
        let hip = rot(leg.hip, pelvis);
        let th = pelvis + qh;
        let knee = hip + rot(leg.knee, th);
        let ts = th + qk;
        let ankle = knee + rot(leg.ankle, ts);
        let tf = ts + qa;
        bodies[1 + 3 * side] = (hip + rot(leg.thigh.com, th), th);
        bodies[2 + 3 * side] = (knee + rot(leg.shank.com, ts), ts);
        bodies[3 + 3 * side] = (ankle + rot(leg.foot.com, tf), tf);
        ankles[side] = ankle;
    }
    (bodies, ankles)
}

/// Each body's COM and pitch with the left foot flat and its ankle at the origin: the URDF
/// walk with the pelvis pitched so that the left foot's pitch is 0, shifted to the ankle.
fn from_left_foot(biped: &zmp_core::biped::Biped<f64>, q: &[f64; 6]) -> [Pose; 7] {
    let pelvis = -(q[0] + q[1] + q[2]);
    let (bodies, ankles) = urdf_walk(biped, pelvis, q);
    bodies.map(|(c, th)| (c - ankles[0], th))
}

/// The left chain's bodies in the walk's order: pelvis = links[2], left thigh = links[1],
/// left shank = links[0], left foot = the base, right thigh, shank, foot = links[3..6].
fn chain_bodies(chain: &Chain<f64, 6>, s: &ChainState<f64, 6>) -> [Pose; 7] {
    let l = &s.links;
    let body = |i: usize| (l[i].com, l[i].pitch);
    [
        body(2),
        body(1),
        body(0),
        (chain.foot.com, 0.0),
        body(3),
        body(4),
        body(5),
    ]
}

prop_compose! {
    fn angles()(v in prop::array::uniform6(-1.2..1.2f64)) -> [f64; 6] { v }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// `from_stance` undoes `to_stance` exactly, for either foot.
    #[test]
    fn the_encoder_map_round_trips(v in angles()) {
        for side in Side::BOTH {
            prop_assert_eq!(from_stance(side, &to_stance(side, &v)), v);
            prop_assert_eq!(to_stance(side, &from_stance(side, &v)), v);
        }
    }

    /// The chain from the left foot puts every body where the URDF's own walk from the
    /// pelvis puts it (left foot flat, at the origin), with the same pitch; and its rates are
    /// the central difference of that walk along `q + t qd`. An independent check of the
    /// chain's construction and of the encoder map's flip.
    #[test]
    fn the_left_chain_is_the_urdf_seen_from_the_left_foot(
        q in angles(), qd in angles(), which in 0..2usize,
    ) {
        let biped = models()[which];
        let chain = biped.stance_chain(Side::Left);
        let state = forward_kinematics(&chain, &stance_joint_state(Side::Left, &q, &qd));
        let walk = from_left_foot(&biped, &q);
        for (i, (c, w)) in chain_bodies(&chain, &state).iter().zip(walk.iter()).enumerate() {
            assert_close(c.0.x, w.0.x, 1e-12, 1.0, &format!("body {i} x"));
            assert_close(c.0.z, w.0.z, 1e-12, 1.0, &format!("body {i} z"));
            let turn = (c.1 - w.1).rem_euclid(std::f64::consts::TAU);
            prop_assert!(turn.min(std::f64::consts::TAU - turn) < 1e-12, "body {} pitch", i);
        }
        let eps = 1e-5;
        let shifted = |t: f64| from_left_foot(&biped, &std::array::from_fn(|j| q[j] + t * qd[j]));
        let (ahead, behind) = (shifted(eps), shifted(-eps));
        let l = &state.links;
        let rates = [(2, 0), (1, 1), (0, 2), (3, 4), (4, 5), (5, 6)];
        for (link, body) in rates {
            let v = (ahead[body].0 - behind[body].0) / (2.0 * eps);
            let w = (ahead[body].1 - behind[body].1) / (2.0 * eps);
            assert_close(l[link].com_vel.x, v.x, 1e-7, 1.0, &format!("link {link} xd"));
            assert_close(l[link].com_vel.z, v.z, 1e-7, 1.0, &format!("link {link} zd"));
            assert_close(l[link].pitch_rate, w, 1e-7, 1.0, &format!("link {link} omega"));
        }
    }

    /// Both chains describe one robot: from the left foot (still), the right foot moves with
    /// the ankle velocity `v_a` and pitch rate `w`; seen from the right foot, every body moves
    /// by that rigid motion less. So the COM, the linear momentum `P` and `K` about any point
    /// `c` from the left chain are those of the right chain carried over: `r = a + R r'`,
    /// `P = M (v_a + w × (c_M - a)) + R P'`, `K(c) = K'(c') + w sum I + sum m (r - c) × (v_a +
    /// w × (r - a))`, to 1e-12.
    #[test]
    fn both_chains_give_one_com_momentum_and_k(
        q in angles(), qd in angles(), cx in -0.3..0.3f64, cz in -0.3..0.5f64, which in 0..2usize,
    ) {
        let biped = models()[which];
        let chains = StanceChains::new(&biped).unwrap();
        let (left, right) = (chains.get(Side::Left), chains.get(Side::Right));
        let sl = forward_kinematics(left, &stance_joint_state(Side::Left, &q, &qd));
        let sr = forward_kinematics(right, &stance_joint_state(Side::Right, &q, &qd));
        // The right foot's motion seen from the left foot.
        let foot = sl.links[5];
        let (a, th, w) = (foot.joint, foot.pitch, foot.pitch_rate);
        let rigid = |r: Sagittal<f64>, va: Sagittal<f64>| va + (r - a).turned_by(w);
        let va = foot.com_vel - (foot.com - a).turned_by(w);
        let rot = |v: Sagittal<f64>| v.rotated(th.sin(), th.cos());
        let mass = biped.total_mass();
        // COM.
        let (cl, cr) = (center_of_mass(left, &sl), center_of_mass(right, &sr));
        let carried = a + rot(cr);
        assert_close(cl.x, carried.x, 1e-12, 1.0, "COM x");
        assert_close(cl.z, carried.z, 1e-12, 1.0, "COM z");
        // P.
        let (pl, pr) = (linear_momentum(left, &sl), linear_momentum(right, &sr));
        let carried = rigid(cl, va) * mass + rot(pr);
        assert_close(pl.x, carried.x, 1e-12, 1.0, "P_x");
        assert_close(pl.z, carried.z, 1e-12, 1.0, "P_z");
        // K about c, and about c' (the same point) from the right chain.
        let c = Sagittal::new(cx, cz);
        let c_right = (c - a).rotated(-th.sin(), th.cos());
        let kl = angular_momentum_about(left, &sl, c);
        let kr = angular_momentum_about(right, &sr, c_right);
        let mut bodies: Vec<(f64, f64, Sagittal<f64>)> = left
            .links
            .iter()
            .zip(sl.links.iter())
            .map(|(l, s)| (l.mass, l.inertia, s.com))
            .collect();
        let left_foot = biped.leg(Side::Left);
        bodies.push((left_foot.foot.mass, left_foot.foot_inertia, left.foot.com));
        let rigid_k: f64 = bodies
            .iter()
            .map(|&(m, i, r)| i * w + m * (r - c).cross(rigid(r, va)))
            .sum();
        assert_close(kl, kr + rigid_k, 1e-12, 1.0, "K about c");
        // The pelvis' pitch, from either foot.
        assert_close(sl.links[2].pitch, th + sr.links[2].pitch, 1e-12, 1.0, "pelvis pitch");
    }
}

/// The desktop biped: 1.9 kg, hips 0.36 m above the ground standing straight, the COM
/// 0.1705 m above the ankles, both chains valid, and a lopsided model's chains each with the
/// robot's whole mass.
#[test]
fn the_desktop_biped_stands_as_its_urdf_says() {
    let chains = StanceChains::new(&DESKTOP_BIPED).unwrap();
    let chain = chains.get(Side::Left);
    assert_close(chain.total_mass(), 1.9, 1e-15, 1.0, "mass");
    let state = forward_kinematics(chain, &stance_joint_state(Side::Left, &[0.0; 6], &[0.0; 6]));
    let hip = state.links[2].joint.z + chain.foot.ankle_height;
    assert_close(hip, 0.36, 1e-15, 1.0, "hip height");
    let com = center_of_mass(chain, &state);
    assert_close(com.z, 0.1705263157894737, 1e-12, 1.0, "COM height");
    let lop = lopsided();
    for side in Side::BOTH {
        assert_close(
            lop.stance_chain(side).total_mass(),
            lop.total_mass(),
            1e-15,
            1.0,
            "mass",
        );
    }
}

/// A model the chain refuses names the foot and the link in that chain's numbering.
#[test]
fn a_bad_model_is_refused_with_its_place() {
    let mut biped = DESKTOP_BIPED;
    biped.legs[1].shank.mass = 0.0;
    let err = StanceChains::new(&biped).unwrap_err();
    // From the left foot the right shank is link 5 (links[4]).
    assert_eq!(err.stance, Side::Left);
    assert_eq!(err.error, zmp_core::ModelError::NonPositiveMass { link: 5 });
    let mut biped = DESKTOP_BIPED;
    biped.legs[0].foot_inertia = f64::NAN;
    assert_eq!(
        StanceChains::new(&biped).unwrap_err().error,
        zmp_core::ModelError::NotFinite
    );
    assert!(err.to_string().contains("left foot"));
}

/// In f32 (`Biped::cast`) the chains, the flip and the momenta agree with f64 to f32
/// precision: the module is generic over `Real`, as the firmware needs.
#[test]
fn f32_agrees_with_f64() {
    let b32 = DESKTOP_BIPED.cast::<f32>();
    let q = [0.3, -0.5, 0.2, -0.4, 0.6, -0.1];
    let qd = [1.0, -2.0, 0.5, 1.5, -0.7, 0.2];
    for side in Side::BOTH {
        let (c64, c32) = (DESKTOP_BIPED.stance_chain(side), b32.stance_chain(side));
        assert_eq!(c32, c64.cast::<f32>());
        let s64 = forward_kinematics(&c64, &stance_joint_state(side, &q, &qd));
        let s32 = forward_kinematics(
            &c32,
            &stance_joint_state(side, &q.map(|v| v as f32), &qd.map(|v| v as f32)),
        );
        let k64 = angular_momentum_about(&c64, &s64, Sagittal::new(0.02, -0.04));
        let k32 = f64::from(angular_momentum_about(
            &c32,
            &s32,
            Sagittal::new(0.02, -0.04),
        ));
        assert_close(k32, k64, 1e-5, 0.01, "K in f32");
        let (m64, m32) = (center_of_mass(&c64, &s64), center_of_mass(&c32, &s32));
        assert_close(f64::from(m32.x), m64.x, 1e-5, 0.1, "COM x in f32");
        assert_close(f64::from(m32.z), m64.z, 1e-5, 0.1, "COM z in f32");
    }
}
