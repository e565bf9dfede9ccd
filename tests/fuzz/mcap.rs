//! Fuzz target `mcap`: arbitrary bytes as a log for the reader behind `zmp plot`
//! ([`Series::read`]). Properties: no panic, no unbounded allocation; every error displays.
//!
//! The reader takes a path: the bytes are written to one temporary file per thread (in
//! `/dev/shm` when there is one), overwritten by each case.

use std::io::Write;
use std::path::{Path, PathBuf};

use zmp_scenario::log::Series;

thread_local! {
    static FILE: tempfile::TempPath = {
        let shm = Path::new("/dev/shm");
        let dir = if shm.is_dir() { shm.to_path_buf() } else { std::env::temp_dir() };
        tempfile::Builder::new()
            .prefix("zmp-fuzz-")
            .suffix(".mcap")
            .tempfile_in(dir)
            .expect("a temporary file for the mcap target")
            .into_temp_path()
    };
}

/// Runs the case in `data` (the whole log file).
pub fn run(data: &[u8]) {
    let path: PathBuf = FILE.with(|p| p.to_path_buf());
    let mut file = std::fs::File::create(&path).expect("rewriting the temporary log");
    file.write_all(data).expect("writing the temporary log");
    drop(file);
    match Series::read(&path) {
        Ok(series) => {
            let _ = (series.time.len(), series.columns.len());
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
}
