//! The reference for the Python tests: reads a JSON document of inputs on stdin, evaluates
//! zmp-core on them directly (no Python, no zmp-py code) and prints the results as JSON.
//!
//! `cargo run -p zmp-py --example reference < inputs.json`
//!
//! Inputs: `leg` (the dict of `zmp.Leg.to_dict()`, or the string `"desktop"` for zmp-core's
//! `reference::DESKTOP_LEG`), `q`, `qd`, `qdd` (T × n), `point` ([x, z]), `phi1`, `forces`
//! (T × 4), `min_normal_force`, `ankle` (T × [zmp or delta', F_T, F_N, tau]) and `controller`
//! (`config`: the keywords of `zmp.MomentumController`; `q`, `qd`, `forces`, `k_ref`).

use serde_json::{Value, json};
use zmp_core::{
    Calibration, Chain, ControllerConfig, CopReading, Foot, JointState, Link, MomentumController,
    Sagittal, Sole, SolePoint, TangentialForce, TickInput,
    ankle::{ankle_torque_for_point_p, ankle_torque_for_zmp, zmp_for_ankle_torque},
    cop::center_of_pressure,
    dynamics::inverse_dynamics,
    forward_kinematics,
    momentum::{
        angular_momentum_about, angular_momentum_psi, center_of_mass, gravity_moment,
        linear_momentum,
    },
    reaction::{GroundReaction, ground_reaction, zmp_from_motion},
    reference::DESKTOP_LEG,
};

fn num(v: &Value) -> f64 {
    match v {
        Value::Number(n) => n.as_f64().unwrap_or(f64::NAN),
        Value::String(s) if s == "nan" => f64::NAN,
        Value::String(s) if s == "inf" => f64::INFINITY,
        Value::String(s) if s == "-inf" => f64::NEG_INFINITY,
        _ => f64::NAN,
    }
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().map(num).collect())
        .unwrap_or_default()
}

fn table(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .map(|a| a.iter().map(nums).collect())
        .unwrap_or_default()
}

fn arr<const N: usize>(row: &[f64]) -> [f64; N] {
    core::array::from_fn(|i| row.get(i).copied().unwrap_or(f64::NAN))
}

fn pair(v: &Value) -> (f64, f64) {
    let p = nums(v);
    (
        p.first().copied().unwrap_or(f64::NAN),
        p.get(1).copied().unwrap_or(f64::NAN),
    )
}

/// A sagittal point `[x, z]`.
fn sagittal(v: &Value) -> Sagittal<f64> {
    let (x, z) = pair(v);
    Sagittal::new(x, z)
}

/// A sole-plane point `[x, y]`.
fn sole_point(v: &Value) -> SolePoint<f64> {
    let (x, y) = pair(v);
    SolePoint::new(x, y)
}

/// JSON has no NaN: non-finite values are written as null.
fn out(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

fn chain<const N: usize>(leg: &Value) -> Chain<f64, N> {
    let foot = &leg["foot"];
    let sole = nums(&foot["sole"]);
    let corners: Vec<SolePoint<f64>> = foot["corners"]
        .as_array()
        .map(|a| a.iter().map(sole_point).collect())
        .unwrap_or_default();
    let links: Vec<Link<f64>> = leg["links"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|l| Link {
                    mass: num(&l["mass"]),
                    inertia: num(&l["inertia"]),
                    com: sagittal(&l["com"]),
                    joint: sagittal(&l["joint"]),
                })
                .collect()
        })
        .unwrap_or_default();
    Chain {
        gravity: num(&leg["gravity"]),
        foot: Foot {
            mass: num(&foot["mass"]),
            com: sagittal(&foot["com"]),
            ankle_height: num(&foot["ankle_height"]),
            sole: Sole {
                heel: sole[0],
                toe: sole[1],
                right: sole[2],
                left: sole[3],
            },
            corners: core::array::from_fn(|i| corners[i]),
        },
        links: core::array::from_fn(|i| links[i]),
    }
}

fn config<const N: usize>(chain: &Chain<f64, N>, kw: &Value) -> ControllerConfig<f64> {
    let mut c = ControllerConfig::for_chain(chain);
    let get = |k: &str| kw.get(k).filter(|v| !v.is_null()).map(num);
    if let Some(v) = get("gain") {
        c.gain = v;
    }
    if let Some(v) = get("phi1") {
        c.phi1 = v;
    }
    if let Some(v) = get("sole_margin") {
        c.sole_margin = v;
    }
    if let Some(v) = get("torque_limit") {
        c.torque_limit = v;
    }
    if let Some(v) = get("min_normal_force") {
        c.min_normal_force = v;
    }
    if let Some(v) = get("dt") {
        c.dt = v;
    }
    if kw.get("tangential_force").and_then(Value::as_str) == Some("zero") {
        c.tangential_force = TangentialForce::Zero;
    } else if let Some(v) = get("ft_cutoff") {
        c.tangential_force = TangentialForce::MomentumDerivative { cutoff: v };
    }
    let mut cal = Calibration::identity();
    if let Some(g) = kw.get("calibration_gain") {
        cal.gain = arr(&nums(g));
    }
    if let Some(o) = kw.get("calibration_offset") {
        cal.offset = arr(&nums(o));
    }
    c.calibration = cal;
    c
}

fn run<const N: usize>(chain: Chain<f64, N>, input: &Value) -> Value {
    let q = table(&input["q"]);
    let qd = table(&input["qd"]);
    let qdd = table(&input["qdd"]);
    let point = sagittal(&input["point"]);
    let phi1 = num(&input["phi1"]);
    let g = chain.gravity;
    let mut o = serde_json::Map::new();
    let (mut com, mut lin, mut kpsi, mut kabout, mut grav, mut react, mut zmp, mut id, mut fk) = (
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
    );
    for ((q, qd), qdd) in q.iter().zip(&qd).zip(&qdd) {
        let j = JointState {
            q: arr::<N>(q),
            qd: arr(qd),
            qdd: arr(qdd),
        };
        let s = forward_kinematics(&chain, &j);
        let c = center_of_mass(&chain, &s);
        com.push(json!([c.x, c.z]));
        let p = linear_momentum(&chain, &s);
        lin.push(json!([p.x, p.z]));
        kpsi.push(out(angular_momentum_psi(&chain, &s, phi1)));
        kabout.push(out(angular_momentum_about(&chain, &s, point)));
        grav.push(out(gravity_moment(&chain, &s)));
        let r = ground_reaction(&chain, &s);
        react.push(json!([r.tangential, r.normal]));
        zmp.push(zmp_from_motion(&chain, &s).map_or(Value::Null, out));
        id.push(json!(inverse_dynamics(&chain, &j).to_vec()));
        let links: Vec<Value> = s
            .links
            .iter()
            .map(|b| {
                json!({
                    "joint": [b.joint.x, b.joint.z], "com": [b.com.x, b.com.z],
                    "com_vel": [b.com_vel.x, b.com_vel.z], "com_acc": [b.com_acc.x, b.com_acc.z],
                    "pitch": b.pitch, "pitch_rate": b.pitch_rate, "pitch_acc": b.pitch_acc,
                })
            })
            .collect();
        fk.push(Value::Array(links));
    }
    o.insert("com".into(), json!(com));
    o.insert("linear_momentum".into(), json!(lin));
    o.insert("k_psi".into(), json!(kpsi));
    o.insert("k_about".into(), json!(kabout));
    o.insert("gravity_moment".into(), json!(grav));
    o.insert("reaction".into(), json!(react));
    o.insert("zmp".into(), json!(zmp));
    o.insert("inverse_dynamics".into(), json!(id));
    o.insert("fk".into(), json!(fk));

    let min = num(&input["min_normal_force"]);
    let cop: Vec<Value> = table(&input["forces"])
        .iter()
        .map(|f| match center_of_pressure(&chain.foot, &arr(f), min) {
            CopReading::Loaded(c) => json!([c.x, c.y, c.normal_force]),
            CopReading::Unloaded { normal_force } => json!([null, null, normal_force]),
            CopReading::Invalid => json!([null, null, null]),
        })
        .collect();
    o.insert("cop".into(), json!(cop));

    let (mut at, mut atp, mut zt) = (vec![], vec![], vec![]);
    for row in table(&input["ankle"]) {
        let [p, ft, fnn, tau] = arr::<4>(&row);
        let r = GroundReaction {
            tangential: ft,
            normal: fnn,
        };
        at.push(out(ankle_torque_for_zmp(&chain.foot, g, r, p)));
        atp.push(out(ankle_torque_for_point_p(&chain.foot, g, r, p, phi1)));
        zt.push(out(zmp_for_ankle_torque(&chain.foot, g, r, tau)));
    }
    o.insert("ankle_torque".into(), json!(at));
    o.insert("ankle_torque_point_p".into(), json!(atp));
    o.insert("zmp_for_ankle_torque".into(), json!(zt));

    let ctl = &input["controller"];
    if !ctl.is_null() {
        let cfg = config(&chain, &ctl["config"]);
        let result =
            match MomentumController::new(chain, cfg) {
                Ok(mut c) => {
                    let (q, qd, f, k) = (
                        table(&ctl["q"]),
                        table(&ctl["qd"]),
                        table(&ctl["forces"]),
                        nums(&ctl["k_ref"]),
                    );
                    let ticks: Vec<Value> = (0..q.len())
                    .map(|i| {
                        let torques = ctl["torques"].get(i).map_or([0.0; N], |t| arr(&nums(t)));
                        let t = c.tick(&TickInput {
                            q: arr(&q[i]), qd: arr(&qd[i]), corner_forces: arr(&f[i]), k_ref: k[i],
                            torques,
                        });
                        json!({
                            "ankle_torque": t.ankle_torque, "momentum": t.momentum,
                            "delta_prime_law": t.delta_prime_law, "delta_prime": t.delta_prime,
                            "zmp_command": t.zmp_command, "cop_x": t.cop_x, "cop_y": t.cop_y,
                            "normal_force": t.normal_force, "tangential_force": t.tangential_force,
                            "gravity_moment": t.gravity_moment,
                            "momentum_reference": t.momentum_reference,
                            "disturbance": t.disturbance, "status": t.status.bits(),
                        })
                    })
                    .collect();
                    json!(ticks)
                }
                Err(e) => json!({ "error": format!("{e:?}") }),
            };
        o.insert("controller".into(), result);
    }
    Value::Object(o)
}

fn main() {
    let input: Value = match serde_json::from_reader(std::io::stdin()) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("reference: bad JSON on stdin: {e}");
            std::process::exit(2);
        }
    };
    let leg = &input["leg"];
    let result = if leg.as_str() == Some("desktop") {
        run(DESKTOP_LEG, &input)
    } else {
        match leg["links"].as_array().map_or(0, Vec::len) {
            1 => run(chain::<1>(leg), &input),
            2 => run(chain::<2>(leg), &input),
            3 => run(chain::<3>(leg), &input),
            n => {
                eprintln!("reference: {n} links not supported (1 to 3)");
                std::process::exit(2);
            }
        }
    };
    println!("{result}");
}
