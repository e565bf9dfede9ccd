//! Fuzz target `urdf`: zmp-sim's URDF loader ([`RobotModel::from_urdf_str`]), then what a
//! scenario naming the model does with it: the zmp-core chain and the simulation (with the
//! default configuration), not run.
//!
//! Properties: no panic (nor a stack overflow, unbounded memory or time); every error
//! displays; a model that loads is a chain of 1 to 6 joints whose every number is finite,
//! with masses and principal inertias `>= 0` and joint limits `lower <= upper`.

use zmp_core::any::MAX_LINKS;
use zmp_sim::{RobotModel, SimConfig, Simulation};

/// Runs the case in `data` (UTF-8 URDF text; other bytes end the case).
pub fn run(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let model = match RobotModel::from_urdf_str(text, "fuzz.urdf") {
        Ok(model) => model,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    check_model(&model);
    if let Err(e) = model.any_chain(9.81) {
        let _ = e.to_string();
    }
    if let Err(e) = Simulation::from_model(SimConfig::default(), model) {
        let _ = e.to_string();
    }
}

fn check_model(m: &RobotModel) {
    let dof = m.dof();
    assert!(
        (1..=MAX_LINKS).contains(&dof) && m.bodies.len() == dof + 1 && m.joints.len() == dof,
        "{dof} joints, {} bodies loaded",
        m.bodies.len()
    );
    let finite = |what: &str, values: &[f64]| {
        assert!(
            values.iter().all(|v| v.is_finite()),
            "{what}: {values:?} loaded without an error"
        );
    };
    for b in &m.bodies {
        finite(&format!("link `{}` mass", b.name), &[b.mass]);
        finite(&format!("link `{}` com", b.name), &b.com);
        finite(
            &format!("link `{}` inertia", b.name),
            b.inertia.as_flattened(),
        );
        assert!(b.mass >= 0.0, "link `{}`: mass {}", b.name, b.mass);
        for k in 0..3 {
            assert!(
                b.inertia[k][k] >= 0.0,
                "link `{}`: inertia {:?} loaded",
                b.name,
                b.inertia
            );
        }
    }
    for j in &m.joints {
        let limits = j.limits.unwrap_or_default();
        finite(&format!("joint `{}` origin", j.name), &j.origin);
        finite(&format!("joint `{}` limits", j.name), &limits);
        finite(
            &format!("joint `{}` effort, damping, friction", j.name),
            &[j.effort, j.damping, j.friction],
        );
        assert!(
            limits[0] <= limits[1],
            "joint `{}`: limits {limits:?} loaded",
            j.name
        );
    }
    let s = &m.sole;
    finite("sole", &[s.heel, s.toe, s.right, s.left, m.ankle_height]);
    finite("corners", m.corners.map(|c| [c.x, c.y]).as_flattened());
    for p in &m.points {
        finite(&format!("point `{}`", p.name), &p.offset);
        assert!(p.body <= dof, "point `{}` on body {}", p.name, p.body);
    }
}
