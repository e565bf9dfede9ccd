//! `zmp list`: the built-in scenarios and models.

use zmp_scenario::assets;

use crate::exit::Failure;

/// Prints each built-in scenario with its description, then the built-in models.
pub fn list() -> Result<(), Failure> {
    for asset in assets::SCENARIOS {
        let d = zmp_scenario::parse(asset.text, asset.name, None)
            .map(|l| l.scenario.scenario.description)
            .unwrap_or_else(|e| format!("(broken: {e})"));
        println!("{:<22} {d}", asset.name);
    }
    println!();
    println!("models: {}", zmp_sim::builtin::names());
    Ok(())
}
