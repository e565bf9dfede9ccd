//! How long a run is, and the bound on it: a run is refused before anything is allocated
//! when it has no tick at all, or more physics work than [`DEFAULT_MAX_STEPS`] (or the
//! caller's limit) allows.

use crate::SimError;
use crate::config::SimConfig;

/// The default bound on a run's physics work, in solver steps: ticks × substeps, with
/// `ticks = round(duration / dt)`. 10^8 steps are 25 000 000 ticks at the default 4 substeps,
/// about 7 simulated hours at the default `dt = 1 ms` and tens of minutes of wall time. A
/// front end may raise or lower it (`zmp run --max-steps N`, `run_scenario(max_steps=N)`).
pub const DEFAULT_MAX_STEPS: u64 = 100_000_000;

/// The number of ticks of `config`, `round(duration / dt)`, checked: at least one, and
/// `ticks × substeps <= max_steps`. The error names the key most likely at fault: `dt` when
/// it is above its default (no tick) or below it (too many ticks), `substeps` when the
/// ticks alone fit the limit, `duration` otherwise.
pub(crate) fn ticks(config: &SimConfig, max_steps: u64) -> Result<u64, SimError> {
    let (duration, dt) = (config.duration, config.dt);
    let default_dt = SimConfig::default().dt;
    let exact = (duration / dt).round();
    // NaN (from 0/0 or inf/inf) counts as no tick, like anything below 1.
    if exact.is_nan() || exact < 1.0 {
        let key = if dt > default_dt { "dt" } else { "duration" };
        return Err(SimError::config(
            key,
            format!(
                "gives no tick: duration = {duration:?} s at dt = {dt:?} s is {exact} ticks \
                 (round(duration / dt) must be at least 1)"
            ),
        ));
    }
    // Saturated at u64::MAX: a count that large is refused below.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let ticks = exact.min(u64::MAX as f64) as u64;
    let substeps = config.substeps as u128;
    let steps = u128::from(ticks) * substeps;
    if exact > u64::MAX as f64 || steps > u128::from(max_steps) {
        let key = if u128::from(ticks) <= u128::from(max_steps) {
            "substeps"
        } else if dt < default_dt {
            "dt"
        } else {
            "duration"
        };
        // Whole numbers while they are exact, powers of ten beyond.
        let (ticks_text, steps_text) = if exact <= 1e18 {
            (ticks.to_string(), steps.to_string())
        } else {
            (
                format!("{exact:.3e}"),
                format!("{:.3e}", exact * substeps as f64),
            )
        };
        return Err(SimError::config(
            key,
            format!(
                "makes the run too long: duration = {duration:?} s at dt = {dt:?} s is {ticks_text} \
                 ticks × {substeps} substeps = {steps_text} physics steps, over the limit of \
                 {max_steps} (raise it with `--max-steps` or `max_steps=`)"
            ),
        ));
    }
    Ok(ticks)
}
