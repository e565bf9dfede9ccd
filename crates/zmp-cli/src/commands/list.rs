//! `zmp list`: the built-in scenarios and models.

use zmp_scenario::assets;

/// Prints each built-in scenario with its description, then the built-in models.
pub fn list() {
    for asset in assets::SCENARIOS {
        let d = zmp_scenario::parse(asset.text, asset.name, None).map_or_else(
            |e| format!("(broken: {e})"),
            |l| l.scenario.scenario.description,
        );
        println!("{:<22} {d}", asset.name);
    }
    println!();
    println!("models: {}", zmp_sim::builtin::names());
}
