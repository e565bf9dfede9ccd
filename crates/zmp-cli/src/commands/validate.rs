//! `zmp validate`: parse a scenario, resolve its model and build the simulation, run nothing.

use serde::Serialize;
use serde_json::json;

use crate::exit::Failure;

/// What a valid scenario would run (the object of `zmp validate --json`, `"ok": true`).
#[derive(Serialize)]
struct Valid {
    /// Where the scenario came from: its path or `builtin:<name>`.
    scenario: String,
    /// Its `[scenario] name`.
    name: String,
    /// The robot's name in the model.
    robot: String,
    /// The model as the scenario names it (`builtin:leg` or a path).
    model: String,
    /// The actuated joints in chain order (the ankle first).
    joints: Vec<String>,
    /// Planned duration, s.
    duration: f64,
    /// Control tick, s.
    dt: f64,
    /// Ticks the run lasts if no fall stops it.
    ticks: u64,
}

/// Loads and builds the scenario (a run of at most `max_steps` physics steps).
fn check(scenario: &str, max_steps: u64) -> Result<Valid, Failure> {
    let loaded = zmp_scenario::load(scenario)?;
    let model = loaded.model()?;
    let sim = loaded.simulation(&model, max_steps)?;
    loaded.check_encoding(&model, None)?;
    Ok(Valid {
        scenario: loaded.origin.clone(),
        name: loaded.scenario.scenario.name.clone(),
        robot: sim.model().name.clone(),
        model: model.reference.clone(),
        joints: sim.joint_names(),
        duration: sim.config().duration,
        dt: sim.config().dt,
        ticks: sim.ticks(),
    })
}

/// Checks the scenario (a run of at most `max_steps` physics steps) and prints one line
/// about it; with `json`, one JSON object: the `Valid` fields and `"ok": true`, or
/// `"ok": false`, the `error` and the `exit_code` (the failure is returned all the same, so
/// the exit code and the message on stderr are those without `--json`).
pub fn validate(scenario: &str, max_steps: u64, json: bool) -> Result<(), Failure> {
    let result = check(scenario, max_steps);
    if json {
        let value = match &result {
            Ok(v) => {
                let mut value =
                    serde_json::to_value(v).map_err(|e| Failure::Runtime(e.to_string()))?;
                if let Some(object) = value.as_object_mut() {
                    object.insert("ok".into(), true.into());
                }
                value
            }
            Err(f) => json!({ "ok": false, "error": f.to_string(), "exit_code": f.code() }),
        };
        println!("{value:#}");
        return result.map(|_| ());
    }
    let v = result?;
    println!(
        "{}: ok ({} from {}, {} joints, {:.3} s at dt = {} s)",
        v.scenario,
        v.robot,
        v.model,
        v.joints.len(),
        v.duration,
        v.dt
    );
    Ok(())
}
