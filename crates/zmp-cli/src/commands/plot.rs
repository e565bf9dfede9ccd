//! `zmp plot`: the figures again, from a log alone (one cut short by a killed run too).

use std::path::Path;

use zmp_scenario::figures;
use zmp_scenario::log::Series;
use zmp_scenario::output::{self, Rules};

use crate::exit::Failure;
use crate::plots;

/// Reads `log` and writes its figures into `dir` (under [`output::write_dir`]'s rules: an
/// existing directory of plots only with `force`).
pub fn plot(log: &Path, dir: &Path, force: bool) -> Result<(), Failure> {
    let inputs = [("log", log.to_path_buf())];
    let rules = Rules::cli(&inputs, force);
    output::check_dir(dir, &rules)?;
    let series = Series::read(log)?;
    if series.time.is_empty() {
        return Err(Failure::Config(format!(
            "{}: no samples in the log",
            log.display()
        )));
    }
    if let Some(cut) = &series.truncated {
        eprintln!(
            "zmp: warning: {}: the log is truncated (it ends {cut}); plotting the {} ticks \
             before the cut, up to t = {:.3} s (`zmp recover` rewrites it as a finished log)",
            log.display(),
            series.time.len(),
            series.time.last().copied().unwrap_or_default()
        );
    }
    if series.losses.any() {
        eprintln!(
            "zmp: warning: {}: {}; plotting the {} ticks kept (each figure's caption says so)",
            log.display(),
            series.losses.describe(),
            series.time.len()
        );
    }
    // The scenario attached to the log, and the figures its metadata lists (a log from
    // before the list was recorded: the scenario's own list or defaults).
    let text = series.scenario_text.as_deref().ok_or_else(|| {
        Failure::Config(format!(
            "{}: the log has no scenario attached (`scenario.toml`), which the figures need",
            log.display()
        ))
    })?;
    let origin = format!("{}:scenario.toml", log.display());
    let loaded = zmp_scenario::parse(text, &origin, None)?;
    let figures = match series.metadata.get(figures::METADATA_KEY) {
        Some(list) => figures::parse_list(list).map_err(|e| {
            Failure::Config(format!(
                "{}: metadata `{}`: {e}",
                log.display(),
                figures::METADATA_KEY
            ))
        })?,
        None => loaded.figures()?,
    };
    let input = plots::Input {
        series: &series,
        scenario: &loaded.scenario,
        figures: &figures,
    };
    for p in output::write_dir(dir, &rules, |tmp| plots::write_all(&input, tmp))? {
        println!("{}", p.display());
    }
    Ok(())
}
