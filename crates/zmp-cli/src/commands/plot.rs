//! `zmp plot`: the figures again, from a log alone (one cut short by a killed run too).

use std::path::Path;

use zmp_scenario::log::Series;
use zmp_scenario::output;

use crate::exit::Failure;
use crate::plots;

/// Reads `log` and writes its figures into `dir` (a non-empty `dir` only with `force`).
pub fn plot(log: &Path, dir: &Path, force: bool) -> Result<(), Failure> {
    output::check_dir(dir, force)?;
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
    let inputs = [("log", log.to_path_buf())];
    for p in output::write_dir(dir, &inputs, force, |tmp| plots::write_all(&series, tmp))? {
        println!("{}", p.display());
    }
    Ok(())
}
