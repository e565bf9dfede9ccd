//! The C API called as C calls it (the `extern "C"` functions, through raw pointers), checked
//! against zmp-core's Rust API on the same inputs: every error code from the init it names,
//! ticks bit-identical to `AnyController::tick` for every link count, the filter state moved
//! between controllers, null and uninitialised controllers, and the status constants
//! against zmp-core's flags.

#![allow(unsafe_code)] // calls the C API as C does: through raw pointers

use core::ffi::CStr;
use core::ptr;
use zmp_core::any::{AnyChain, AnyController};
use zmp_core::{ConfigError, ControllerConfig, ModelError, Status, reference::DESKTOP_LEG};
use zmp_ffi::*;

/// A zeroed controller, as a C `static zmp_controller ctl;` is.
fn zeroed() -> Box<zmp_controller> {
    Box::new(zmp_controller {
        opaque: [0; ZMP_CONTROLLER_WORDS],
    })
}

fn leg() -> zmp_model {
    zmp_model_desktop_leg()
}

/// `zmp_config_with_additions(zmp_config_default(model))`.
fn full_config(model: &zmp_model) -> zmp_config {
    // SAFETY: a valid model pointer.
    zmp_config_with_additions(unsafe { zmp_config_default(model) })
}

fn init(model: &zmp_model, config: &zmp_config) -> (Box<zmp_controller>, i32) {
    let mut ctl = zeroed();
    // SAFETY: valid pointers.
    let code = unsafe { zmp_controller_init(&mut *ctl, model, config) };
    (ctl, code)
}

fn error_str(code: i32) -> String {
    // SAFETY: zmp_error_str returns a static NUL-terminated string.
    unsafe { CStr::from_ptr(zmp_error_str(code)) }
        .to_str()
        .expect("ASCII")
        .to_owned()
}

/// The desktop leg through the C structs is zmp-core's leg cast to f32, and the C default
/// configuration (with additions) is zmp-core's `for_chain(..).with_additions()`, the
/// configuration of the firmware vectors.
#[test]
fn built_in_model_and_default_config_are_zmp_cores() {
    let chain = AnyChain::N2(DESKTOP_LEG.cast::<f32>());
    assert_eq!(leg().to_chain(), Ok(chain));
    let rust = ControllerConfig::for_chain(&DESKTOP_LEG.cast::<f32>());
    // SAFETY: a valid model pointer.
    let c = unsafe { zmp_config_default(&leg()) };
    assert_eq!(c.to_rust(), Ok(rust));
    assert_eq!(full_config(&leg()).to_rust(), Ok(rust.with_additions()));
    // An addition turned on from C by its flag alone takes zmp-core's default parameters.
    let mut on = c;
    on.estimator.enabled = 1;
    let want = ControllerConfig {
        estimator: Some(zmp_core::EstimatorConfig::default()),
        ..rust
    };
    assert_eq!(on.to_rust(), Ok(want));
    // A null model gives a NaN phi1, which init refuses.
    // SAFETY: null is allowed.
    let null = unsafe { zmp_config_default(ptr::null()) };
    assert!(null.phi1.is_nan());
    assert_eq!(init(&leg(), &null).1, ZMP_ERR_PHI1);
}

/// One case per error code: a model or configuration with one defect, the code init
/// returns, and the zmp-core error of the same defect through the Rust API (so the code is
/// the one of the error zmp-core finds, not a guess).
#[test]
fn every_error_code_comes_from_its_defect() {
    type Edit = fn(&mut zmp_model, &mut zmp_config);
    let cases: [(i32, Option<ConfigError>, Edit); 25] = [
        (
            ZMP_ERR_MODEL_NOT_FINITE,
            Some(ConfigError::Model(ModelError::NotFinite)),
            |m, _| m.links[1].com.z = f32::NAN,
        ),
        (
            ZMP_ERR_MODEL_NON_POSITIVE_MASS,
            Some(ConfigError::Model(ModelError::NonPositiveMass { link: 2 })),
            |m, _| m.links[1].mass = 0.0,
        ),
        (
            ZMP_ERR_MODEL_NEGATIVE_INERTIA,
            Some(ConfigError::Model(ModelError::NegativeInertia { link: 1 })),
            |m, _| m.links[0].inertia = -1e-4,
        ),
        (
            ZMP_ERR_MODEL_EMPTY_SOLE,
            Some(ConfigError::Model(ModelError::EmptySole)),
            |m, _| m.foot.sole.heel = 0.2,
        ),
        (
            ZMP_ERR_MODEL_CORNER_OUTSIDE_SOLE,
            Some(ConfigError::Model(ModelError::CornerOutsideSole)),
            |m, _| m.foot.corners[3].y = -0.5,
        ),
        (
            ZMP_ERR_MODEL_DEGENERATE_CORNERS,
            Some(ConfigError::Model(ModelError::DegenerateCorners)),
            |m, _| m.foot.corners = [m.foot.corners[0]; 4],
        ),
        (
            ZMP_ERR_MODEL_NEGATIVE_ANKLE_HEIGHT,
            Some(ConfigError::Model(ModelError::NegativeAnkleHeight)),
            |m, _| m.foot.ankle_height = -0.01,
        ),
        (
            ZMP_ERR_MODEL_FIRST_JOINT_NOT_AT_ANKLE,
            Some(ConfigError::Model(ModelError::FirstJointNotAtAnkle)),
            |m, _| m.links[0].joint.z = 0.01,
        ),
        (
            ZMP_ERR_MODEL_NON_POSITIVE_GRAVITY,
            Some(ConfigError::Model(ModelError::NonPositiveGravity)),
            |m, _| m.gravity = -9.81,
        ),
        (
            ZMP_ERR_MODEL_LINK_COUNT,
            Some(ConfigError::Model(ModelError::LinkCount { links: 0 })),
            |m, _| m.n_links = 0,
        ),
        (ZMP_ERR_MODEL_LINK_COUNT, None, |m, _| m.n_links = 7),
        (ZMP_ERR_GAIN, Some(ConfigError::Gain), |_, c| c.gain = -1.0),
        (ZMP_ERR_PHI1, Some(ConfigError::Phi1), |_, c| {
            c.phi1 = f32::INFINITY;
        }),
        (
            ZMP_ERR_SOLE_MARGIN,
            Some(ConfigError::SoleMargin),
            |_, c| {
                c.sole_margin = 0.08;
            },
        ),
        (
            ZMP_ERR_TORQUE_LIMIT,
            Some(ConfigError::TorqueLimit),
            |_, c| {
                c.torque_limit = 0.0;
            },
        ),
        (
            ZMP_ERR_MIN_NORMAL_FORCE,
            Some(ConfigError::MinNormalForce),
            |_, c| c.min_normal_force = f32::NAN,
        ),
        (ZMP_ERR_DT, Some(ConfigError::Dt), |_, c| c.dt = 1e-45),
        (ZMP_ERR_CUTOFF, Some(ConfigError::Cutoff), |_, c| {
            c.tangential.kind = ZMP_TANGENTIAL_MOMENTUM_DERIVATIVE;
            c.tangential.cutoff = 0.0;
        }),
        (
            ZMP_ERR_CALIBRATION,
            Some(ConfigError::Calibration),
            |_, c| {
                c.calibration.offset[2] = f32::NEG_INFINITY;
            },
        ),
        (ZMP_ERR_POSTURE, Some(ConfigError::Posture), |_, c| {
            c.posture.has_rate = 1;
            c.posture.rate = -2.0;
        }),
        (ZMP_ERR_ESTIMATOR, Some(ConfigError::Estimator), |_, c| {
            c.estimator.angle_noise = 0.0;
        }),
        (ZMP_ERR_OBSERVER, Some(ConfigError::Observer), |_, c| {
            c.observer.has_rate = 1;
            c.observer.rate = f32::NAN;
        }),
        (
            ZMP_ERR_MODEL_NEEDS_ESTIMATOR,
            Some(ConfigError::ModelNeedsEstimator),
            |_, c| c.estimator.enabled = 0,
        ),
        (
            ZMP_ERR_FAULT_DETECTION,
            Some(ConfigError::FaultDetection),
            |_, c| {
                c.fault_detection.enabled = 1;
                c.fault_detection.stale_time = -1.0;
            },
        ),
        (
            ZMP_ERR_CORNER_PAIRS,
            Some(ConfigError::CornerPairs),
            |m, c| {
                // Corner 1 moved off corner 0's x: the heel cells no longer pair up.
                m.foot.corners[1].x += 0.02;
                c.fault_detection.enabled = 1;
            },
        ),
    ];
    let mut seen = std::collections::BTreeSet::new();
    for (code, rust_error, edit) in cases {
        let (mut model, mut config) = (leg(), full_config(&leg()));
        edit(&mut model, &mut config);
        let (ctl, got) = init(&model, &config);
        assert_eq!(got, code, "{}", error_str(code));
        if let Some(want) = rust_error {
            let rust = model
                .to_chain()
                .map_err(ConfigError::Model)
                .and_then(|chain| AnyController::new(chain, config.to_rust().expect("kind")));
            assert_eq!(rust.err(), Some(want), "{}", error_str(code));
            assert_eq!(config_error_code(want), code);
        }
        // A refused init leaves the controller unusable: the tick reports NOT_RUN.
        let mut ctl = ctl;
        let mut out = zmp_output::default();
        // SAFETY: valid pointers.
        unsafe { zmp_controller_tick(&mut *ctl, &zmp_input::default(), &mut out) };
        assert_eq!(out.status, ZMP_STATUS_NOT_RUN);
        seen.insert(code);
    }
    // The codes of the C API itself.
    let (model, mut config) = (leg(), full_config(&leg()));
    config.tangential.kind = 7;
    assert_eq!(init(&model, &config).1, ZMP_ERR_TANGENTIAL_KIND);
    seen.insert(ZMP_ERR_TANGENTIAL_KIND);
    let config = full_config(&model);
    let mut ctl = zeroed();
    // SAFETY: null pointers are allowed and reported.
    unsafe {
        assert_eq!(
            zmp_controller_init(ptr::null_mut(), &model, &config),
            ZMP_ERR_NULL_POINTER
        );
        assert_eq!(
            zmp_controller_init(&mut *ctl, ptr::null(), &config),
            ZMP_ERR_NULL_POINTER
        );
        assert_eq!(
            zmp_controller_init(&mut *ctl, &model, ptr::null()),
            ZMP_ERR_NULL_POINTER
        );
        assert_eq!(
            zmp_controller_set_config(&mut *ctl, &config),
            ZMP_ERR_NOT_INITIALIZED
        );
    }
    seen.extend([ZMP_ERR_NULL_POINTER, ZMP_ERR_NOT_INITIALIZED, ZMP_OK]);
    // Every code of the table was produced, and each string names its code.
    let table: std::collections::BTreeSet<i32> = ERRORS.iter().map(|(c, _)| *c).collect();
    assert_eq!(seen, table);
    assert_eq!(table.len(), ERRORS.len(), "duplicate codes");
    for (code, text) in ERRORS {
        let s = error_str(code);
        assert_eq!(s.as_bytes(), text.to_bytes());
        let name = s.split(':').next().expect("a name");
        assert!(name.starts_with("ZMP_"), "{s}");
        let header = include_str!("../../../include/zmp.h");
        assert!(
            header.contains(&format!("#define {name} {code}\n")),
            "{name} is not #defined as {code} in the header"
        );
    }
    assert_eq!(error_str(-5), "unknown zmp error code");
}

/// The C tick is bit-identical to zmp-core's `AnyController::tick` for chains of 1 to 6
/// links, on a sequence that visits the law, clamping, an unloaded foot and invalid inputs.
#[test]
fn tick_equals_zmp_cores_for_every_link_count() {
    let base = leg();
    for n in 1..=ZMP_MAX_LINKS {
        let mut model = base;
        model.n_links = n as u32;
        for link in model.links.iter_mut().take(n).skip(2) {
            *link = zmp_link {
                mass: 0.1,
                inertia: 1e-4,
                com: zmp_sagittal { x: 0.0, z: 0.05 },
                joint: zmp_sagittal { x: 0.0, z: 0.1 },
            };
        }
        let config = full_config(&model);
        let (mut ctl, code) = init(&model, &config);
        assert_eq!(code, ZMP_OK, "{n} links: {}", error_str(code));
        let mut rust = AnyController::new(
            model.to_chain().expect("valid"),
            config.to_rust().expect("kind"),
        )
        .expect("valid");
        let mut statuses = 0;
        for k in 0..200 {
            let t = k as f32 * 1e-3;
            let mut input = zmp_input {
                q: core::array::from_fn(|j| 0.02 * (t * 7.0 + j as f32).sin()),
                qd: core::array::from_fn(|j| 0.1 * (t * 5.0 + j as f32).cos()),
                corner_forces: [2.5, 2.4, 2.6 + t, 2.5],
                k_ref: if k > 100 { 0.004 } else { 0.0 },
                torques: core::array::from_fn(|j| 0.01 * j as f32),
            };
            match k {
                150..=154 => input.k_ref = 0.5,
                160 => input.corner_forces = [0.1; 4],
                170 => input.q[0] = f32::NAN,
                _ => {}
            }
            let mut out = zmp_output::default();
            // SAFETY: valid pointers.
            unsafe { zmp_controller_tick(&mut *ctl, &input, &mut out) };
            let want = rust.tick(
                &input.q[..n],
                &input.qd[..n],
                &input.torques[..n],
                input.corner_forces,
                input.k_ref,
            );
            assert_eq!(out.status, want.status.bits(), "{n} links, tick {k}");
            assert_eq!(
                out.values().map(f32::to_bits),
                want.values().map(f32::to_bits),
                "{n} links, tick {k}"
            );
            statuses |= out.status;
        }
        for flag in [
            ZMP_STATUS_CLAMPED,
            ZMP_STATUS_UNLOADED,
            ZMP_STATUS_INVALID_JOINT,
        ] {
            assert!(statuses & flag != 0, "{n} links: flag {flag:#x} never set");
        }
    }
}

/// The filter state read from one controller and restored into a fresh one makes the two
/// tick identically from then on (and identically to zmp-core's controller that was never
/// moved); null and uninitialised controllers are reported, and a tick on them is NOT_RUN.
#[test]
fn filter_state_moves_a_running_controller() {
    let model = leg();
    // Fault detection's memory is not part of the filter state (a moved controller judges its
    // sensors afresh), so it is off here: the rest must move bit for bit.
    let mut config = full_config(&model);
    config.fault_detection.enabled = 0;
    let (mut a, _) = init(&model, &config);
    let input = |k: usize| zmp_input {
        q: [0.01 * (k as f32 * 0.01).sin(), 0.05, 0.0, 0.0, 0.0, 0.0],
        qd: [0.02, -0.01, 0.0, 0.0, 0.0, 0.0],
        corner_forces: [2.6, 2.5, 2.4, 2.5],
        k_ref: 0.001,
        torques: [0.01, 0.0, 0.0, 0.0, 0.0, 0.0],
    };
    let mut out = zmp_output::default();
    for k in 0..50 {
        // SAFETY: valid pointers.
        unsafe { zmp_controller_tick(&mut *a, &input(k), &mut out) };
    }
    let mut state = zmp_filter_state::default();
    // SAFETY: valid pointers.
    assert_eq!(
        unsafe { zmp_controller_filter_state(&*a, &mut state) },
        ZMP_OK
    );
    assert!(state.has_joint_estimate != 0 && state.has_observer_previous != 0);
    assert!(
        state.has_previous_momentum == 0,
        "F_T from the model: no P_x kept"
    );
    let (mut b, _) = init(&model, &config);
    // SAFETY: valid pointers.
    assert_eq!(
        unsafe { zmp_controller_set_filter_state(&mut *b, &state) },
        ZMP_OK
    );
    let mut fresh = zmp_filter_state::default();
    // SAFETY: valid pointers.
    unsafe { zmp_controller_filter_state(&*b, &mut fresh) };
    assert_eq!(fresh, state);
    let (mut unmoved, _) = init(&model, &config);
    let (mut oa, mut ob, mut ou) = (
        zmp_output::default(),
        zmp_output::default(),
        zmp_output::default(),
    );
    for k in 50..100 {
        // SAFETY: valid pointers.
        unsafe {
            zmp_controller_tick(&mut *a, &input(k), &mut oa);
            zmp_controller_tick(&mut *b, &input(k), &mut ob);
            zmp_controller_tick(&mut *unmoved, &input(k), &mut ou);
        }
        let bits = |o: &zmp_output| o.values().map(f32::to_bits);
        assert_eq!(bits(&oa), bits(&ob), "tick {k}");
        assert_eq!(oa.status, ob.status);
        if k == 50 {
            // The unmoved fresh controller starts from power-up: the state mattered.
            assert_ne!(bits(&oa), bits(&ou));
        }
    }
    // Reset forgets it: the state equals a fresh controller's.
    // SAFETY: valid pointers.
    unsafe {
        zmp_controller_reset(&mut *b);
        zmp_controller_filter_state(&*b, &mut state);
    }
    let (c, _) = init(&model, &config);
    let mut power_up = zmp_filter_state::default();
    // SAFETY: valid pointers.
    unsafe { zmp_controller_filter_state(&*c, &mut power_up) };
    assert_eq!(state, power_up);
    let z = zeroed();
    // SAFETY: null pointers and zeroed controllers are allowed and reported.
    unsafe {
        assert_eq!(
            zmp_controller_filter_state(&*z, &mut state),
            ZMP_ERR_NOT_INITIALIZED
        );
        assert_eq!(
            zmp_controller_filter_state(ptr::null(), &mut state),
            ZMP_ERR_NULL_POINTER
        );
        assert_eq!(
            zmp_controller_filter_state(&*a, ptr::null_mut()),
            ZMP_ERR_NULL_POINTER
        );
        assert_eq!(
            zmp_controller_set_filter_state(&mut *a, ptr::null()),
            ZMP_ERR_NULL_POINTER
        );
        let mut out = zmp_output {
            ankle_torque: 1.0,
            ..Default::default()
        };
        zmp_controller_tick(ptr::null_mut(), &input(0), &mut out);
        assert_eq!((out.status, out.ankle_torque), (ZMP_STATUS_NOT_RUN, 0.0));
        zmp_controller_tick(&mut *a, ptr::null(), &mut out);
        assert_eq!(out.status, ZMP_STATUS_NOT_RUN);
        zmp_controller_tick(&mut *a, &input(0), ptr::null_mut()); // nothing to write to
    }
}

/// `zmp_controller_set_config` changes the configuration in force (a refused one keeps the
/// old), as zmp-core's `set_config`.
#[test]
fn set_config_applies_or_refuses() {
    let model = leg();
    let config = full_config(&model);
    let (mut ctl, _) = init(&model, &config);
    let mut rust = AnyController::new(
        model.to_chain().expect("valid"),
        config.to_rust().expect("k"),
    )
    .expect("valid");
    let mut slower = config;
    slower.gain = 5.0;
    let mut bad = config;
    bad.torque_limit = -1.0;
    // SAFETY: valid pointers.
    unsafe {
        assert_eq!(zmp_controller_set_config(&mut *ctl, &slower), ZMP_OK);
        assert_eq!(
            zmp_controller_set_config(&mut *ctl, &bad),
            ZMP_ERR_TORQUE_LIMIT
        );
    }
    rust.set_config(slower.to_rust().expect("kind"))
        .expect("valid");
    let input = zmp_input {
        corner_forces: [2.5; 4],
        k_ref: 0.01,
        ..Default::default()
    };
    let mut out = zmp_output::default();
    // SAFETY: valid pointers.
    unsafe { zmp_controller_tick(&mut *ctl, &input, &mut out) };
    let want = rust.tick(&[0.0; 2], &[0.0; 2], &[0.0; 2], [2.5; 4], 0.01);
    assert_eq!(
        out.values().map(f32::to_bits),
        want.values().map(f32::to_bits)
    );
}

/// The exported status constants are zmp-core's flags, every bit zmp-core names has one
/// (a new core flag fails here until it is exported), and `ZMP_STATUS_NOT_RUN` is a bit
/// zmp-core does not use.
#[test]
fn status_constants_cover_zmp_cores_flags() {
    let mut covered = 0u32;
    for (bits, flag, name) in STATUS_FLAGS {
        assert_eq!(bits, flag.bits(), "{name}");
        assert_eq!(bits.count_ones(), 1, "{name}");
        covered |= bits;
    }
    for bit in 0..32 {
        let b = 1u32 << bit;
        let named = Status::from_bits(b).names().count() == 1;
        assert_eq!(
            named,
            covered & b != 0,
            "bit {bit}: zmp-core names it {named}, the C API exports it {}",
            covered & b != 0
        );
    }
    assert_eq!(Status::from_bits(ZMP_STATUS_NOT_RUN).names().count(), 0);
    assert_eq!(ZMP_STATUS_INVALID, Status::INVALID.bits());
    let header = include_str!("../../../include/zmp.h");
    for (_, _, name) in STATUS_FLAGS {
        assert!(header.contains(&format!("#define {name} ")), "{name}");
    }
}

/// The C output struct has the fields of zmp-core's `TickOutput::NAMES`, in order, then the
/// status, as the header declares them.
#[test]
fn output_fields_are_tick_output_names() {
    let header = include_str!("../../../include/zmp.h");
    let start = header
        .find("typedef struct zmp_output {")
        .expect("zmp_output");
    let end = start + header[start..].find("} zmp_output;").expect("end");
    let fields: Vec<&str> = header[start..end]
        .lines()
        .filter_map(|l| l.trim().strip_suffix(';'))
        .filter_map(|l| l.split_whitespace().last())
        .collect();
    let mut want: Vec<&str> = zmp_core::TickOutput::<f32>::NAMES.to_vec();
    want.push("status");
    assert_eq!(fields, want);
    assert_eq!(
        size_of::<zmp_output>(),
        4 * (zmp_core::TickOutput::<f32>::NAMES.len() + 1)
    );
}
