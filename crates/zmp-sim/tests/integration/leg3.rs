//! `models/leg3.urdf`: a three-joint leg (ankle, knee, hip) through zmp-core's `any`.

use crate::common;

use zmp_core::any::AnyChain;
use zmp_core::forward_kinematics;
use zmp_core::momentum::angular_momentum_psi;
use zmp_sim::{RobotModel, Sample, SimConfig, Simulation, Waveform};

fn leg3() -> SimConfig {
    SimConfig {
        model: common::models().join("leg3.urdf"),
        ..SimConfig::default()
    }
}

fn sine(amplitude: f64, frequency: f64, phase: f64) -> Waveform {
    Waveform::Sine {
        offset: 0.0,
        amplitude,
        frequency,
        phase,
    }
}

#[test]
fn it_loads_as_three_joints() {
    let model = RobotModel::load(common::models().join("leg3.urdf")).unwrap();
    assert_eq!(model.dof(), 3);
    assert_eq!(model.joint_names(), ["ankle", "knee", "hip"]);
    let names: Vec<&str> = model.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["foot", "shank", "thigh", "trunk"]);
    assert_eq!(model.ankle_height, 0.04);
    let mut points: Vec<(&str, usize)> = model
        .points
        .iter()
        .map(|p| (p.name.as_str(), p.body))
        .collect();
    points.sort_unstable();
    assert_eq!(points, [("A", 3), ("B", 3), ("C", 3)]);
    let chain = model.any_chain(9.81).unwrap();
    assert!(matches!(chain, AnyChain::N3(_)));
    assert!((chain.total_mass() - 1.35).abs() < 1e-12);
    // A slender bar's I_yy = m (L^2 + a^2) / 12 about its COM.
    let thigh = chain.links()[1];
    assert!((thigh.inertia - 0.35 * (0.14f64.powi(2) + 0.03f64.powi(2)) / 12.0).abs() < 1e-8);
    assert_eq!(thigh.joint.z, 0.14);
}

#[test]
fn it_stands_with_nothing_but_a_model_and_a_duration() {
    let text = format!(
        "model = {:?}\nduration = 3.0\n",
        common::models().join("leg3.urdf").display().to_string()
    );
    let config: SimConfig = toml::from_str(&text).unwrap();
    assert!(config.joints.is_empty());
    let sim = Simulation::new(config).unwrap();
    let names = sim.joint_names();
    let out = sim.run();
    assert!(out.fall_time.is_none(), "{:?}", out.events);
    assert_eq!(out.samples.len(), 3000);
    let last = out.samples.last().unwrap();
    assert_eq!(last.joint_count, 3);
    let k = common::rms(out.samples.iter().map(|s| s.momentum_true));
    let columns = zmp_sim::signals::columns(&names);
    assert!(zmp_sim::signals::find(&columns, "joints.hip.angle_true").is_ok());
    println!(
        "leg3 with defaults: K {k:.2e} N m s RMS, final joints {:?}",
        last.joints()
            .iter()
            .map(|j| j.angle_true)
            .collect::<Vec<_>>()
    );
    assert!(k < 1e-3, "K {k} N m s RMS");
    for j in last.joints() {
        assert!(j.angle_true.abs() < 0.05, "{:?}", last.joints());
    }
}

fn swinging(duration: f64) -> Vec<Sample> {
    swinging_on(duration, |_| {})
}

/// [`swinging`] with the ground changed by `ground`.
fn swinging_on(duration: f64, ground: impl Fn(&mut zmp_sim::GroundConfig)) -> Vec<Sample> {
    let mut config = leg3();
    config.duration = duration;
    ground(&mut config.ground);
    config.sensors = common::ideal_sensors();
    config.joint_mut("knee").servo.reference = Some(sine(0.3, 1.0, 0.0));
    config.joint_mut("hip").servo.reference = Some(sine(-0.3, 0.7, 0.5));
    let out = Simulation::new(config).unwrap().run();
    assert!(out.fall_time.is_none(), "{:?}", out.events);
    out.samples
}

#[test]
fn knee_and_hip_swinging_true_cop_matches_zmp_from_motion() {
    let samples = swinging(2.0);
    let s: Vec<&Sample> = samples
        .iter()
        .filter(|s| s.time >= 0.2 && s.time <= 2.0)
        .collect();
    let rms = common::rms(s.iter().map(|s| s.cop_x_true - s.zmp_motion_true));
    let swing = s.iter().map(|s| s.cop_x_true).fold(f64::MIN, f64::max)
        - s.iter().map(|s| s.cop_x_true).fold(f64::MAX, f64::min);
    println!(
        "leg3 CoP vs ZMP from motion: {:.4} mm RMS (CoP swing {:.2} mm)",
        rms * 1e3,
        swing * 1e3
    );
    assert!(rms <= 5e-5, "true CoP vs ZMP from motion: {rms} m RMS");
    assert!(
        swing > 1e-3,
        "the motion must move the CoP (swing {swing} m)"
    );
    for j in [1, 2] {
        let track = common::rms(
            s.iter()
                .map(|s| s.joints[j].angle_true - s.joints[j].reference),
        );
        assert!(track < 0.05, "joint {j} tracking {track} rad RMS");
    }
}

/// zmp-core's K estimate from ideal encoders against the true K of the free-foot physics, on
/// the default ground and on rapier's soft contact (60 Hz, damping ratio 10), where the foot
/// rocks enough on its contacts to make most of the gap.
#[test]
fn with_ideal_encoders_the_k_estimate_is_the_true_k() {
    let soft = k_gaps(&swinging_on(1.5, |g| {
        (g.contact_frequency, g.contact_damping_ratio) = (60.0, 10.0);
    }));
    let stiff = k_gaps(&swinging(1.5));
    for (name, g) in [("soft", &soft), ("default", &stiff)] {
        println!(
            "leg3 K on the {name} ground (max over 0.2..1.5 s, |K| up to {:.2e} N m s): estimate vs zmp-core on the true joints {:.2e}, estimate vs true {:.2e}, with the foot's rocking (up to {:.2e} rad/s) added {:.2e}",
            g.scale, g.est_vs_zmp_core, g.est_vs_true, g.foot_rate_max, g.rocking_vs_true
        );
        assert!(g.scale > 1e-4, "the swing must move K ({})", g.scale);
        // With ideal encoders the controller's K is zmp-core's K_Psi of the true joint states.
        assert!(
            g.est_vs_zmp_core < 1e-12,
            "estimate off by {} N m s",
            g.est_vs_zmp_core
        );
        assert!(
            g.est_vs_true < 0.4 * g.scale,
            "K estimate vs true {} N m s",
            g.est_vs_true
        );
    }
    // The true K differs from the fixed-foot K by the foot's rocking on its contacts, which
    // zmp-core assumes away: on the soft ground adding it to the ankle removes most of the
    // gap (the rest is the foot's own momentum and translation), and the stiffer default
    // ground leaves less of it.
    assert!(
        soft.rocking_vs_true < 0.2 * soft.est_vs_true,
        "the foot's rocking does not explain the K gap ({} vs {})",
        soft.rocking_vs_true,
        soft.est_vs_true
    );
    assert!(
        stiff.est_vs_true < soft.est_vs_true,
        "the default ground's gap {} vs the soft one's {}",
        stiff.est_vs_true,
        soft.est_vs_true
    );
}

/// The gaps between zmp-core's `K` and the true one over a swing (see the test above), N m s.
struct KGaps {
    est_vs_zmp_core: f64,
    est_vs_true: f64,
    rocking_vs_true: f64,
    scale: f64,
    foot_rate_max: f64,
}

fn k_gaps(samples: &[Sample]) -> KGaps {
    let model = RobotModel::load(common::models().join("leg3.urdf")).unwrap();
    let AnyChain::N3(chain) = model.any_chain(9.81).unwrap() else {
        panic!("three links")
    };
    let phi1 = model.ankle_height;
    let dt = 0.001;
    let k_of = |q: [f64; 3], qd: [f64; 3]| {
        let state = zmp_core::JointState {
            q,
            qd,
            qdd: [0.0; 3],
        };
        angular_momentum_psi(&chain, &forward_kinematics(&chain, &state), phi1)
    };
    let (mut est_vs_zmp_core, mut est_vs_true, mut rocking_vs_true, mut scale) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut foot_rate_max = 0.0f64;
    for w in samples.windows(3).filter(|w| w[1].time >= 0.2) {
        let s = &w[1];
        let q = core::array::from_fn(|j| s.joints[j].angle_true);
        let qd = core::array::from_fn(|j| s.joints[j].rate_true);
        let direct = k_of(q, qd);
        // The foot rocks on its contacts: add its pitch and rate (central difference) to
        // the ankle's, as if the foot were still and the ankle turned by that much more.
        let foot_rate = (w[2].foot_pitch - w[0].foot_pitch) / (2.0 * dt);
        foot_rate_max = foot_rate_max.max(foot_rate.abs());
        let mut qr = q;
        let mut qdr = qd;
        qr[0] += s.foot_pitch;
        qdr[0] += foot_rate;
        let rocking = k_of(qr, qdr);
        est_vs_zmp_core = est_vs_zmp_core.max((s.momentum - direct).abs());
        est_vs_true = est_vs_true.max((s.momentum - s.momentum_true).abs());
        rocking_vs_true = rocking_vs_true.max((rocking - s.momentum_true).abs());
        scale = scale.max(s.momentum_true.abs());
    }
    KGaps {
        est_vs_zmp_core,
        est_vs_true,
        rocking_vs_true,
        scale,
        foot_rate_max,
    }
}
