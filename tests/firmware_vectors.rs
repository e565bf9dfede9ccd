//! The test vectors of the Cortex-M4F firmware (`examples/firmware-m4`): an input sequence
//! recorded from a closed-loop run of the desktop leg, and the host's f32 controller outputs
//! for it, written as `examples/firmware-m4/src/vectors.rs` (the Rust firmware) and as
//! `examples/firmware-c/vectors.h` (the C firmware and the host C test of zmp-ffi): one
//! sequence, two renderings.
//!
//! `cargo test -p zmp-tests --test firmware_vectors` regenerates both files in memory and
//! fails if a committed one differs; `ZMP_WRITE_VECTORS=1` with the same command rewrites them.
//!
//! The run: the leg (`reference::DESKTOP_LEG`) on a fixed foot, integrated in f64 with
//! `dynamics::forward_dynamics` (four semi-implicit Euler substeps per 1 ms tick). The ankle
//! gets the torque of the f32 `MomentumController` with every addition on (`ControllerConfig::with_additions`: posture loop, estimator with `F_T` from its model and the leg's joint friction, disturbance observer) and
//! `K_ref = 0` (a step to 0.002 N m s at 0.3 s); the knee is a PD servo on a 1 Hz, 0.3 rad
//! sinusoid that fades in over 0.1 s. The controller sees what sensors give, rounded to f32:
//! encoder angles quantised to 2^14 counts per turn, rates, and four corner forces made from
//! the ground reaction and ZMP of the previous step with a deterministic +-20 mN noise. After
//! the closed-loop ticks come ticks that drive the other paths of the tick: a large `K_ref`
//! (clamp, saturation), an unloaded foot, negative and non-finite cell readings, non-finite
//! joints and reference, finite inputs that overflow (cells, angles and rates near
//! `f32::MAX`, a huge `K_ref`), subnormal cells, and a recovery.

use std::fmt::Write as _;
use zmp_core::{
    ControllerConfig, JointState, MomentumController, TickInput, TickOutput, dynamics,
    forward_kinematics, reaction,
    reference::{DESKTOP_LEG, DESKTOP_LEG_FRICTION},
};

const DT: f64 = 1e-3;
const SUBSTEPS: usize = 4;
const CLOSED_LOOP_TICKS: usize = 500;
const VECTORS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../examples/firmware-m4/src/vectors.rs"
);
const C_VECTORS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../examples/firmware-c/vectors.h"
);
/// Links of the recorded chain (the desktop leg).
const LINKS: usize = 2;

/// A small deterministic generator (xorshift32) for the force noise.
struct Noise(u32);

impl Noise {
    /// Uniform in [-1, 1).
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 17;
        self.0 ^= self.0 << 5;
        f64::from(self.0) / 2_147_483_648.0 - 1.0
    }
}

fn knee_servo(t: f64, q: f64, qd: f64) -> f64 {
    use std::f64::consts::PI;
    let (amp, w, t_in) = (0.3, 2.0 * PI, 0.1);
    let (e, ed) = if t < t_in {
        let a = PI * t / t_in;
        (0.5 - 0.5 * a.cos(), 0.5 * PI / t_in * a.sin())
    } else {
        (1.0, 0.0)
    };
    let (s, c) = (w * t).sin_cos();
    let (q_ref, qd_ref) = (amp * e * s, amp * (ed * s + e * w * c));
    8.0 * (q_ref - q) + 0.3 * (qd_ref - qd)
}

/// Four corner forces (N) with total `normal` and centre of pressure `(p, 0)`, split between
/// the heel and toe rows of the leg's corners, plus noise.
fn corner_forces(normal: f64, p: f64, noise: &mut Noise) -> [f32; 4] {
    let corners = &DESKTOP_LEG.foot.corners;
    let (heel, toe) = (corners[0].x, corners[2].x);
    let toe_share = ((p - heel) / (toe - heel)).clamp(0.0, 1.0);
    let split = [1.0 - toe_share, 1.0 - toe_share, toe_share, toe_share];
    split.map(|s| (0.5 * normal * s + 0.02 * noise.next()) as f32)
}

/// The angle in whole counts of the simulator's default encoder (204,800 per turn: fault
/// detection's default thresholds are ten of its counts).
fn quantise_angle(q: f64) -> f32 {
    let count = std::f64::consts::TAU / 204_800.0;
    ((q / count).round() * count) as f32
}

/// The input sequence and the host's f32 outputs for it.
fn generate() -> Vec<(TickInput<f32, LINKS>, TickOutput<f32>)> {
    let chain = DESKTOP_LEG;
    let chain32 = chain.cast::<f32>();
    let config = ControllerConfig::for_chain(&chain32)
        .with_additions()
        .with_friction(DESKTOP_LEG_FRICTION.cast());
    let mut ctl = MomentumController::new(chain32, config)
        .expect("the reference leg and the configuration with every addition are valid");
    let mut noise = Noise(0x2545_f491);
    let (mut q, mut qd) = ([0.0_f64; 2], [0.0_f64; 2]);
    let mut tau = [0.0, 0.0];
    let mut rows = Vec::new();
    for n in 0..CLOSED_LOOP_TICKS {
        let t = n as f64 * DT;
        let qdd = dynamics::forward_dynamics(&chain, &q, &qd, &tau).expect("M(q) is definite");
        let state = forward_kinematics(&chain, &JointState { q, qd, qdd });
        let r = reaction::ground_reaction(&chain, &state);
        let p = reaction::zmp_from_motion(&chain, &state).expect("the foot is loaded");
        let input = TickInput {
            q: q.map(quantise_angle),
            qd: qd.map(|v| v as f32),
            corner_forces: corner_forces(r.normal, p, &mut noise),
            k_ref: if t >= 0.3 { 0.002 } else { 0.0 },
            torques: tau.map(|v| v as f32),
        };
        let out = ctl.tick(&input);
        rows.push((input, out));
        tau = [f64::from(out.ankle_torque), knee_servo(t, q[1], qd[1])];
        let h = DT / SUBSTEPS as f64;
        for _ in 0..SUBSTEPS {
            let qdd = dynamics::forward_dynamics(&chain, &q, &qd, &tau).expect("definite");
            for i in 0..2 {
                qd[i] += qdd[i] * h;
                q[i] += qd[i] * h;
            }
        }
    }
    // The other paths, from the last closed-loop state (the plant is not integrated here).
    // The leg held still there: the angles stay, the rates are zero but for a flicker of
    // 1e-6 rad/s in turn, so that fault detection sees new readings (a bit-identical tick is
    // a dropped one, the last two below) and no stale encoder (nothing moves).
    let mut last = rows.last().expect("closed-loop ticks").0;
    last.qd = [0.0, 0.0];
    let mut flicker = false;
    let mut special = |f: &dyn Fn(&mut TickInput<f32, LINKS>), count: usize| {
        for _ in 0..count {
            let mut input = last;
            flicker = !flicker;
            input.qd[0] = if flicker { 1e-6 } else { 2e-6 };
            f(&mut input);
            let out = ctl.tick(&input);
            rows.push((input, out));
        }
    };
    special(&|i| i.k_ref = -0.3, 4); // clamped at the toe
    special(&|i| i.k_ref = 0.3, 4); // clamped at the heel
    special(&|i| i.corner_forces = [0.1, 0.05, 0.1, 0.1], 3); // unloaded
    special(&|i| i.corner_forces = [-0.3, 4.0, 0.0, 1.0], 2); // a negative cell
    special(&|i| i.corner_forces[2] = f32::NAN, 2);
    special(&|i| i.corner_forces[0] = f32::INFINITY, 1);
    special(&|i| i.q[1] = f32::NAN, 2);
    special(&|i| i.qd[0] = f32::NEG_INFINITY, 1);
    special(&|i| i.k_ref = f32::NAN, 2);
    special(&|i| i.torques[1] = f32::NAN, 2); // the estimator predicts without the model
    special(&|i| i.torques = [3e38, -3e38], 2); // absurd torques: the prediction overflows
    special(&|i| i.q = [3.0, -2.5], 2); // far from upright: large gravity moment
    special(&|i| i.corner_forces = [1e6, 1e6, 1e6, 1e6], 2); // absurd load
    // Finite inputs that overflow (flagged OVERFLOW, outputs zero where not finite).
    special(&|i| i.corner_forces = [f32::MAX, f32::MAX, 1.0, 1.0], 1); // F_N overflows
    special(&|i| i.q = [f32::MAX, f32::MAX], 1); // the pitch sum overflows
    special(&|i| i.qd = [3e38, 3e38], 2); // K_Psi and P_x overflow
    special(&|i| i.k_ref = f32::MAX, 1); // the law overflows
    special(&|i| i.corner_forces = [1e-40, 0.0, 1e-45, 0.0], 1); // subnormal cells: unloaded
    special(
        &|i| {
            i.corner_forces = [40.0, 40.0, 10.0, 10.0];
            i.k_ref = 5.0;
        },
        2,
    ); // heavy load, far-off reference: clamped and saturated
    special(&|_| {}, 5); // recovery
    // Sensor faults (fault detection is one of the additions).
    special(&|i| i.corner_forces[1] = 0.0, 3); // a dead cell: its partner stands in
    special(&|i| i.q[1] += 0.01, 2); // an encoder jump: absorbed as an offset
    special(&|_| {}, 25); // the offset goes back (a second jump) and the sensors clear
    // A stuck cell (cell 0 holds while the others move), then its partner dead: safe mode.
    for n in 0..18 {
        special(
            &|i| {
                i.corner_forces[0] = 3.0;
                i.corner_forces[2] += 0.01 * n as f32;
                i.corner_forces[1] = if n >= 16 { 0.0 } else { 3.0 };
            },
            1,
        );
    }
    special(&|_| {}, 25); // the cells clear
    // A dropped tick: the same readings again (twice), answered with the last output.
    let again = rows.last().expect("special ticks").0;
    for _ in 0..2 {
        let out = ctl.tick(&again);
        rows.push((again, out));
    }
    rows
}

/// The inputs of a tick as one row, in the order both renderings document:
/// `q[0..N], qd[0..N], corner_forces[0..4], k_ref, torques[0..N]`.
fn input_row(i: &TickInput<f32, LINKS>) -> Vec<f32> {
    i.q.into_iter()
        .chain(i.qd)
        .chain(i.corner_forces)
        .chain([i.k_ref])
        .chain(i.torques)
        .collect()
}

fn bits(x: f32) -> String {
    format!("0x{:08x}", x.to_bits())
}

fn render(rows: &[(TickInput<f32, LINKS>, TickOutput<f32>)]) -> String {
    let leg = DESKTOP_LEG.cast::<f32>();
    let f = |x: f32| format!("f32::from_bits({})", bits(x));
    let v = |p: zmp_core::Sagittal<f32>| format!("Sagittal::new({}, {})", f(p.x), f(p.z));
    let corner = |p: zmp_core::SolePoint<f32>| format!("SolePoint::new({}, {})", f(p.x), f(p.y));
    let mut s = String::new();
    s.push_str(
        "//! Test vectors of the firmware, generated by `tests/firmware_vectors.rs` (zmp-tests):\n\
         //! do not edit; `ZMP_WRITE_VECTORS=1 cargo test -p zmp-tests --test firmware_vectors`\n\
         //! rewrites this file. Floats are stored as their bits so NaN and infinities survive.\n\n\
         use zmp_core::{Chain, Foot, Link, Sagittal, Sole, SolePoint};\n\n",
    );
    let sole = &leg.foot.sole;
    let link = |l: &zmp_core::Link<f32>| {
        format!(
            "Link {{ mass: {}, inertia: {}, com: {}, joint: {} }}",
            f(l.mass),
            f(l.inertia),
            v(l.com),
            v(l.joint)
        )
    };
    let _ = writeln!(
        s,
        "/// `zmp_core::reference::DESKTOP_LEG` cast to f32.\n\
         pub static LEG: Chain<f32, 2> = Chain {{\n    gravity: {},\n    foot: Foot {{\n        \
         mass: {},\n        com: {},\n        ankle_height: {},\n        \
         sole: Sole {{ heel: {}, toe: {}, right: {}, left: {} }},\n        \
         corners: [{}, {}, {}, {}],\n    }},\n    links: [{}, {}],\n}};\n",
        f(leg.gravity),
        f(leg.foot.mass),
        v(leg.foot.com),
        f(leg.foot.ankle_height),
        f(sole.heel),
        f(sole.toe),
        f(sole.right),
        f(sole.left),
        corner(leg.foot.corners[0]),
        corner(leg.foot.corners[1]),
        corner(leg.foot.corners[2]),
        corner(leg.foot.corners[3]),
        link(&leg.links[0]),
        link(&leg.links[1]),
    );
    let _ = writeln!(
        s,
        "/// Ticks in the sequence: first the closed-loop ones, then the special paths.\n\
         pub const TICKS: usize = {};\n\n\
         /// The closed-loop ticks at the start of the sequence.\n\
         pub const CLOSED_LOOP_TICKS: usize = {CLOSED_LOOP_TICKS};\n",
        rows.len()
    );
    s.push_str(
        "/// Inputs per tick: `q[0], q[1], qd[0], qd[1], corner_forces[0..4], k_ref, torques[0..2]`.\n\
         pub static INPUTS: [[u32; 11]; TICKS] = [\n",
    );
    for (i, _) in rows {
        let row: Vec<String> = input_row(i).into_iter().map(bits).collect();
        let _ = writeln!(s, "    [{}],", row.join(", "));
    }
    s.push_str(
        "];\n\n/// Host outputs per tick: `ankle_torque, momentum, delta_prime_law, delta_prime,\n\
         /// zmp_command, cop_x, cop_y, normal_force, tangential_force, gravity_moment,\n\
         /// momentum_reference, disturbance`.\n\
         pub static OUTPUTS: [[u32; 12]; TICKS] = [\n",
    );
    for (_, o) in rows {
        let row: Vec<String> = o.values().into_iter().map(bits).collect();
        let _ = writeln!(s, "    [{}],", row.join(", "));
    }
    s.push_str("];\n\n/// Host status bits per tick (`Status::bits`).\npub static STATUS: [u32; TICKS] = [\n");
    for chunk in rows.chunks(16) {
        let row: Vec<String> = chunk
            .iter()
            .map(|(_, o)| o.status.bits().to_string())
            .collect();
        let _ = writeln!(s, "    {},", row.join(", "));
    }
    s.push_str("];\n");
    s
}

/// The same vectors as C for `examples/firmware-c` (the host C test of zmp-ffi and the C
/// firmware): `uint32_t` bit patterns (exact for every float, NaN and infinities included),
/// the model as a `zmp_model` of `include/zmp.h`, the row layout as column macros and the
/// outputs as an X-macro over `TickOutput::NAMES` (the field names of `zmp_output`, which
/// zmp-ffi's tests check), so the C side copies no list by hand.
fn render_c(rows: &[(TickInput<f32, LINKS>, TickOutput<f32>)]) -> String {
    let leg = DESKTOP_LEG.cast::<f32>();
    let names = TickOutput::<f32>::NAMES;
    let mut s = String::new();
    s.push_str(
        "/* Test vectors of the C firmware and the host C test, generated by\n \
         * tests/firmware_vectors.rs (zmp-tests) from the sequence of\n \
         * examples/firmware-m4/src/vectors.rs: do not edit;\n \
         * `ZMP_WRITE_VECTORS=1 cargo test -p zmp-tests --test firmware_vectors` rewrites it.\n \
         * Floats are stored as their bits (uint32_t) so NaN and infinities survive.\n \
         * Include it in one translation unit. */\n\
         #ifndef ZMP_VECTORS_H\n#define ZMP_VECTORS_H\n\n#include <stdint.h>\n#include \"zmp.h\"\n\n",
    );
    let n = LINKS;
    let _ = writeln!(
        s,
        "/** Links of the recorded chain. */\n#define ZMP_VEC_LINKS {n}\n\
         /** Ticks in the sequence: first the closed-loop ones, then the special paths. */\n\
         #define ZMP_VEC_TICKS {}\n\
         /** The closed-loop ticks at the start of the sequence. */\n\
         #define ZMP_VEC_CLOSED_LOOP_TICKS {CLOSED_LOOP_TICKS}\n\n\
         /** Columns of an input row: q[0..N], qd[0..N], corner_forces[0..4], k_ref, torques[0..N]. */\n\
         #define ZMP_VEC_COL_Q 0\n#define ZMP_VEC_COL_QD {}\n#define ZMP_VEC_COL_CORNER_FORCES {}\n\
         #define ZMP_VEC_COL_K_REF {}\n#define ZMP_VEC_COL_TORQUES {}\n#define ZMP_VEC_INPUT_WIDTH {}\n",
        rows.len(),
        n,
        2 * n,
        2 * n + 4,
        2 * n + 5,
        3 * n + 5,
    );
    let outputs: Vec<String> = names.iter().map(|name| format!("X({name})")).collect();
    let _ = writeln!(
        s,
        "/** The numeric outputs in the order of an output row (zmp-core's TickOutput::NAMES, the\n    \
         fields of zmp_output): X(field) for each. */\n\
         #define ZMP_VEC_OUTPUTS(X) {}\n#define ZMP_VEC_OUTPUT_WIDTH {}\n",
        outputs.join(" "),
        names.len()
    );
    s.push_str(
        "/** The float of a bit pattern. */\n\
         static inline float zmp_vec_f32(uint32_t bits) {\n    \
         union { uint32_t u; float f; } v;\n    v.u = bits;\n    return v.f;\n}\n\n",
    );
    let mut fields: Vec<(String, f32)> = vec![
        ("gravity".into(), leg.gravity),
        ("foot.mass".into(), leg.foot.mass),
        ("foot.com.x".into(), leg.foot.com.x),
        ("foot.com.z".into(), leg.foot.com.z),
        ("foot.ankle_height".into(), leg.foot.ankle_height),
        ("foot.sole.heel".into(), leg.foot.sole.heel),
        ("foot.sole.toe".into(), leg.foot.sole.toe),
        ("foot.sole.right".into(), leg.foot.sole.right),
        ("foot.sole.left".into(), leg.foot.sole.left),
    ];
    for (k, c) in leg.foot.corners.iter().enumerate() {
        fields.push((format!("foot.corners[{k}].x"), c.x));
        fields.push((format!("foot.corners[{k}].y"), c.y));
    }
    for (k, l) in leg.links.iter().enumerate() {
        fields.push((format!("links[{k}].mass"), l.mass));
        fields.push((format!("links[{k}].inertia"), l.inertia));
        fields.push((format!("links[{k}].com.x"), l.com.x));
        fields.push((format!("links[{k}].com.z"), l.com.z));
        fields.push((format!("links[{k}].joint.x"), l.joint.x));
        fields.push((format!("links[{k}].joint.z"), l.joint.z));
    }
    s.push_str(
        "/** zmp_core::reference::DESKTOP_LEG cast to f32 (links past n_links zero). */\n\
         static inline zmp_model zmp_vec_model(void) {\n    zmp_model m;\n    \
         uint8_t *p = (uint8_t *)&m;\n    \
         for (unsigned i = 0; i < sizeof m; i++) p[i] = 0;\n",
    );
    for (path, v) in &fields {
        let _ = writeln!(s, "    m.{path} = zmp_vec_f32({});", bits(*v));
    }
    let _ = writeln!(s, "    m.n_links = {n};\n    return m;\n}}\n");
    let friction = DESKTOP_LEG_FRICTION.cast::<f32>();
    s.push_str(
        "/** The estimator's friction model of the recorded run:\n    \
         zmp_core::reference::DESKTOP_LEG_FRICTION cast to f32. */\n\
         static inline void zmp_vec_friction(zmp_estimator *e) {\n    e->has_friction = 1;\n",
    );
    for (j, (c, v)) in friction.coulomb.iter().zip(&friction.viscous).enumerate() {
        let _ = writeln!(
            s,
            "    e->coulomb[{j}] = zmp_vec_f32({});\n    e->viscous[{j}] = zmp_vec_f32({});",
            bits(*c),
            bits(*v)
        );
    }
    let _ = writeln!(
        s,
        "    e->stiction_rate = zmp_vec_f32({});\n}}\n",
        bits(friction.stiction_rate)
    );
    let table = |s: &mut String, what: &str, name: &str, width: &str, rows: Vec<Vec<u32>>| {
        let _ = writeln!(
            s,
            "/** {what} */\nstatic const uint32_t {name}[ZMP_VEC_TICKS][{width}] = {{"
        );
        for row in rows {
            let row: Vec<String> = row.iter().map(|b| format!("0x{b:08x}")).collect();
            let _ = writeln!(s, "    {{{}}},", row.join(", "));
        }
        s.push_str("};\n\n");
    };
    table(
        &mut s,
        "Inputs per tick, the columns ZMP_VEC_COL_*.",
        "zmp_vec_inputs",
        "ZMP_VEC_INPUT_WIDTH",
        rows.iter()
            .map(|(i, _)| input_row(i).into_iter().map(f32::to_bits).collect())
            .collect(),
    );
    table(
        &mut s,
        "Host outputs per tick, in the order of ZMP_VEC_OUTPUTS.",
        "zmp_vec_outputs",
        "ZMP_VEC_OUTPUT_WIDTH",
        rows.iter()
            .map(|(_, o)| o.values().into_iter().map(f32::to_bits).collect())
            .collect(),
    );
    s.push_str("/** Host status bits per tick (ZMP_STATUS_* flags). */\nstatic const uint32_t zmp_vec_status[ZMP_VEC_TICKS] = {\n");
    for chunk in rows.chunks(16) {
        let row: Vec<String> = chunk
            .iter()
            .map(|(_, o)| format!("0x{:x}", o.status.bits()))
            .collect();
        let _ = writeln!(s, "    {},", row.join(", "));
    }
    s.push_str("};\n\n#endif /* ZMP_VECTORS_H */\n");
    s
}

#[test]
fn firmware_vectors_are_current() {
    use zmp_core::Status;
    let rows = generate();
    // The sequence exercises every path it claims to.
    let statuses: Vec<_> = rows.iter().map(|(_, o)| o.status).collect();
    for flag in [
        Status::CLAMPED,
        Status::SATURATED,
        Status::UNLOADED,
        Status::INVALID_FORCE,
        Status::INVALID_JOINT,
        Status::INVALID_REFERENCE,
        Status::INVALID_TORQUE,
        Status::OVERFLOW,
        Status::CELL_STUCK,
        Status::CELL_IMPLAUSIBLE,
        Status::CELLS_DEGRADED,
        Status::SAFE_MODE,
        Status::ENCODER_JUMP,
        Status::INPUT_REPEATED,
        Status::cell(0),
        Status::cell(1),
        Status::encoder(1),
    ] {
        assert!(
            statuses.iter().any(|s| s.contains(flag)),
            "no tick with {flag:?}"
        );
    }
    let ok = statuses[..CLOSED_LOOP_TICKS]
        .iter()
        .filter(|s| s.is_ok())
        .count();
    assert!(
        ok > CLOSED_LOOP_TICKS * 9 / 10,
        "closed loop mostly unclamped: {ok} ok"
    );

    for (path, text) in [(VECTORS, render(&rows)), (C_VECTORS, render_c(&rows))] {
        if std::env::var_os("ZMP_WRITE_VECTORS").is_some() {
            std::fs::write(path, &text).expect("write the vectors");
            continue;
        }
        let committed = std::fs::read_to_string(path).unwrap_or_default();
        assert!(
            committed == text,
            "{path} is stale: run `ZMP_WRITE_VECTORS=1 cargo test -p zmp-tests --test firmware_vectors`"
        );
    }
}
