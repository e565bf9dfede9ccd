//! `zmp validate`: parse a scenario, resolve its model and build the simulation, run nothing.

use crate::exit::Failure;

/// Checks the scenario (a run of at most `max_steps` physics steps) and prints one line
/// about it.
pub fn validate(scenario: &str, max_steps: u64) -> Result<(), Failure> {
    let loaded = zmp_scenario::load(scenario)?;
    let model = loaded.model()?;
    let sim = loaded.simulation(&model, max_steps)?;
    println!(
        "{}: ok ({} from {}, {} joints, {:.3} s at dt = {} s)",
        loaded.origin,
        sim.model().name,
        model.reference,
        sim.model().dof(),
        sim.config().duration,
        sim.config().dt
    );
    Ok(())
}
