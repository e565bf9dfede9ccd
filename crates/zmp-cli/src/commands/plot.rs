//! `zmp plot`: the figures again, from a log alone.

use std::path::Path;

use zmp_scenario::log::Series;

use crate::exit::Failure;
use crate::plots;

/// Reads `log` and writes its figures into `output`.
pub fn plot(log: &Path, output: &Path) -> Result<(), Failure> {
    let series = Series::read(log)?;
    if series.time.is_empty() {
        return Err(Failure::Config(format!(
            "{}: no samples in the log",
            log.display()
        )));
    }
    for p in plots::write_all(&series, output)? {
        println!("{}", p.display());
    }
    Ok(())
}
