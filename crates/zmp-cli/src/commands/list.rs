//! `zmp list`: the built-in scenarios and models.

use serde::Serialize;
use zmp_scenario::assets;

use crate::exit::Failure;

/// One built-in scenario of `zmp list --json`.
#[derive(Serialize)]
struct Entry {
    /// The name `zmp run` takes.
    name: &'static str,
    /// Its `[scenario] description` (`None` if the built-in does not parse, a bug).
    description: Option<String>,
    /// Why it does not parse (`None` when it does).
    error: Option<String>,
}

/// What `zmp list --json` prints.
#[derive(Serialize)]
struct Listing {
    /// The built-in scenarios in `zmp list`'s order.
    scenarios: Vec<Entry>,
    /// The built-in models as a scenario's `sim.model` names them (`builtin:leg`, ...).
    models: Vec<String>,
}

fn entries() -> Vec<Entry> {
    assets::SCENARIOS
        .iter()
        .map(
            |asset| match zmp_scenario::parse(asset.text, asset.name, None) {
                Ok(l) => Entry {
                    name: asset.name,
                    description: Some(l.scenario.scenario.description),
                    error: None,
                },
                Err(e) => Entry {
                    name: asset.name,
                    description: None,
                    error: Some(e.to_string()),
                },
            },
        )
        .collect()
}

/// Prints each built-in scenario with its description, then the built-in models; with
/// `json`, one JSON object (`scenarios`: name, description, error; `models`).
pub fn list(json: bool) -> Result<(), Failure> {
    let scenarios = entries();
    if json {
        let models = zmp_sim::builtin::MODELS
            .iter()
            .map(|m| format!("{}{}", zmp_sim::builtin::PREFIX, m.name))
            .collect();
        let text = serde_json::to_string_pretty(&Listing { scenarios, models })
            .map_err(|e| Failure::Runtime(e.to_string()))?;
        println!("{text}");
        return Ok(());
    }
    for e in scenarios {
        let d = e
            .description
            .unwrap_or_else(|| format!("(broken: {})", e.error.unwrap_or_default()));
        println!("{:<22} {d}", e.name);
    }
    println!();
    println!("models: {}", zmp_sim::builtin::names());
    Ok(())
}
