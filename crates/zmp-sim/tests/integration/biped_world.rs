//! The rapier world of the biped (`zmp_sim::BipedWorld`): held at its initial angles it
//! stands on both feet, or on one with the other lifted, in the plane, its weight on the
//! corners; let go, it folds (the planar joint holds nothing up).

use zmp_core::biped::Side;
use zmp_sim::model::BipedModel;
use zmp_sim::{BipedWorld, JointHold, SimConfig};

/// What a run of the held biped measured.
#[derive(Debug)]
struct Stand {
    /// Largest distance of the COM from its initial place in the x–z plane, m.
    drift: f64,
    /// Largest `|ΣF / (M g) − 1|` of the eight corners after the first 0.1 s.
    load_error: f64,
    /// Each foot's share of the weight, the mean of the last 0.1 s.
    share: [f64; 2],
    /// Each foot's largest |pitch|, rad.
    pitch: [f64; 2],
    /// The least corner force of each foot after the first 0.1 s, N.
    least: [f64; 2],
    /// Largest departure of the pelvis from the plane (`|y|` m, sine of the tilt of its y axis).
    off_plane: f64,
    /// The pelvis's fall, initial z minus final z, m.
    sag: f64,
    /// M g, N.
    weight: f64,
}

fn stand(initial: [f64; 6], hold: JointHold, seconds: f64) -> Stand {
    let model = BipedModel::load("builtin:biped").unwrap();
    let config = SimConfig::default();
    let mut world = BipedWorld::build(&model, &config, &initial, hold).unwrap();
    let mass = model.biped(config.gravity).unwrap().total_mass();
    assert!((world.mass() - mass).abs() < 1e-12, "{}", world.mass());
    let weight = mass * config.gravity;
    let com0 = world.com();
    let z0 = world.pelvis()[1];
    let steps = (seconds / config.dt).round() as usize;
    let settle = (0.1 / config.dt).round() as usize;
    let mut s = Stand {
        drift: 0.0,
        load_error: 0.0,
        share: [0.0; 2],
        pitch: [0.0; 2],
        least: [f64::INFINITY; 2],
        off_plane: 0.0,
        sag: 0.0,
        weight,
    };
    for step in 0..steps {
        world.step();
        let com = world.com();
        s.drift = s.drift.max((com[0] - com0[0]).hypot(com[2] - com0[2]));
        for side in Side::BOTH {
            let n = side.number();
            s.pitch[n] = s.pitch[n].max(world.foot_pitch(side).abs());
        }
        let [y, tilt] = world.pelvis_off_plane();
        s.off_plane = s.off_plane.max(y).max(tilt);
        if step < settle {
            continue;
        }
        let forces = world.corner_forces();
        let total: f64 = forces.iter().flatten().sum();
        s.load_error = s.load_error.max((total / weight - 1.0).abs());
        for (n, foot) in forces.iter().enumerate() {
            s.least[n] = foot.iter().fold(s.least[n], |a, &b| a.min(b));
            if step >= steps - settle {
                s.share[n] += foot.iter().sum::<f64>() / weight / settle as f64;
            }
        }
    }
    s.sag = z0 - world.pelvis()[1];
    eprintln!("{initial:?}, {hold:?}, {seconds} s: {s:?}");
    s
}

/// A stiff hold: under the crouched robot's weight the knees give a few mrad.
const HOLD: JointHold = JointHold {
    stiffness: 100.0,
    damping: 1.0,
};

/// Foot `n` is flat and on all four corners, carrying about `weight_share` of the weight: a
/// corner with less than 5% of its even part of that has lifted.
fn flat_on(s: &Stand, n: usize, weight_share: f64) {
    let even = weight_share * s.weight / 4.0;
    assert!(s.pitch[n] < 1e-3, "foot {n} tilted: {s:?}");
    assert!(
        s.least[n] > 0.05 * even,
        "a corner of foot {n} lifted: {s:?}"
    );
}

#[test]
fn held_at_its_angles_the_biped_stands_on_both_feet() {
    let s = stand([0.0; 6], HOLD, 2.0);
    assert!(s.drift < 5e-3, "the COM drifted: {s:?}");
    assert!(s.load_error < 0.01, "the corners do not carry M g: {s:?}");
    assert!(s.off_plane < 1e-12, "the pelvis left the plane: {s:?}");
    flat_on(&s, 0, 0.5);
    flat_on(&s, 1, 0.5);
    // Standing straight, mirror images in y: an even split.
    assert!((s.share[0] - 0.5).abs() < 0.01, "{s:?}");
}

#[test]
fn crouched_it_stands_held_and_folds_let_go() {
    // Knees bent 0.4 rad, the hips and ankles back by half: both feet flat, pelvis upright.
    let crouch = [-0.2, 0.4, -0.2, -0.2, 0.4, -0.2];
    let held = stand(crouch, HOLD, 2.0);
    assert!(held.drift < 5e-3, "{held:?}");
    assert!(held.load_error < 0.01, "{held:?}");
    flat_on(&held, 0, 0.5);
    flat_on(&held, 1, 0.5);
    // Let go, the knees buckle: the planar joint (x, z, pitch free) carries no weight.
    let limp = JointHold {
        stiffness: 0.0,
        damping: 0.0,
    };
    let fallen = stand(crouch, limp, 0.5);
    assert!(
        fallen.sag > 0.03,
        "the unheld biped did not fold: {fallen:?}"
    );
    assert!(fallen.off_plane < 1e-12, "{fallen:?}");
}

#[test]
fn a_lifted_foot_reads_nothing_and_the_other_carries_all() {
    // The right knee bent 0.8 rad, hip and ankle back by half: the right ankle straight below
    // its hip, 0.32 (1 - cos 0.4) = 25 mm higher, the foot flat in the air.
    let s = stand([0.0, 0.0, 0.0, -0.4, 0.8, -0.4], HOLD, 2.0);
    assert!(s.drift < 5e-3, "{s:?}");
    assert!(s.load_error < 0.01, "{s:?}");
    flat_on(&s, 0, 1.0);
    assert_eq!(s.share[1], 0.0, "the lifted foot touches: {s:?}");
    assert!((s.share[0] - 1.0).abs() < 0.01, "{s:?}");
}
