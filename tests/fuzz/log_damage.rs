//! Fuzz target `log_damage`: a real finished log (0.3 s of the built-in `momentum-zero`,
//! a few chunks, written once per process) damaged as the input says: bits flipped at offsets,
//! and the file cut at one. It is read by the reader behind `zmp plot`, `zmp recover` and
//! `Series::read` ([`zmp_scenario::log::read::scan`]), and with the input's bit 1 by
//! [`Series::read`] itself (decoding every message: ten times slower).
//!
//! Input: a first byte (bit 0: cut the file; bit 1: read the series too), then 5 bytes per flip (a 32-bit offset into the
//! file, modulo its size, and a nonzero XOR mask), and with a cut the last 4 bytes its
//! offset.
//!
//! Properties: no panic; every chunk of the log that no flip touched and the cut left whole
//! is read, whatever else is damaged (the magic bytes at the start aside, which make the file
//! no MCAP file); what is kept and lost adds up (kept messages plus known losses at most the
//! log's count).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use zmp_scenario::log::{Series, read};

/// The clean log and the byte ranges of its chunk records.
struct Base {
    bytes: Vec<u8>,
    chunks: Vec<(u64, u64)>,
    messages: u64,
}

fn base() -> &'static Base {
    static BASE: OnceLock<Base> = OnceLock::new();
    BASE.get_or_init(|| {
        let dir = tempfile::tempdir().expect("a temporary directory for the base log");
        let path = dir.path().join("base.mcap");
        let mut loaded = zmp_scenario::load("momentum-zero").expect("the built-in scenario");
        loaded.scenario.sim.duration = 0.3;
        let options = zmp_scenario::Options {
            mcap: Some(&path),
            ..zmp_scenario::Options::default()
        };
        zmp_scenario::run(&loaded, &options, &mut zmp_scenario::runner::Unobserved)
            .expect("the base run");
        let bytes = std::fs::read(&path).expect("reading the base log");
        let summary = mcap::Summary::read(&bytes)
            .expect("the base log's summary")
            .expect("the base log is indexed");
        let chunks = summary
            .chunk_indexes
            .iter()
            .map(|c| (c.chunk_start_offset, c.chunk_start_offset + c.chunk_length))
            .collect();
        let messages = summary.stats.map_or(0, |s| s.message_count);
        Base {
            bytes,
            chunks,
            messages,
        }
    })
}

thread_local! {
    static FILE: tempfile::TempPath = {
        let shm = Path::new("/dev/shm");
        let dir = if shm.is_dir() { shm.to_path_buf() } else { std::env::temp_dir() };
        tempfile::Builder::new()
            .prefix("zmp-fuzz-damage-")
            .suffix(".mcap")
            .tempfile_in(dir)
            .expect("a temporary file for the log_damage target")
            .into_temp_path()
    };
}

/// Runs the case in `data`.
pub fn run(data: &[u8]) {
    let base = base();
    let size = base.bytes.len() as u64;
    let Some((&mode, mut rest)) = data.split_first() else {
        return;
    };
    let mut cut = size;
    if mode & 1 == 1
        && let Some((head, tail)) = rest.split_last_chunk::<4>()
    {
        cut = u64::from(u32::from_le_bytes(*tail)) % (size + 1);
        rest = head;
    }
    let mut bytes = base.bytes.clone();
    let mut touched: Vec<u64> = Vec::new();
    for flip in rest.chunks_exact(5) {
        let offset = u64::from(u32::from_le_bytes([flip[0], flip[1], flip[2], flip[3]])) % size;
        let mask = flip[4].max(1);
        bytes[usize::try_from(offset).unwrap_or(0)] ^= mask;
        touched.push(offset);
    }
    bytes.truncate(usize::try_from(cut).unwrap_or(usize::MAX));
    let path: PathBuf = FILE.with(|p| p.to_path_buf());
    let mut file = std::fs::File::create(&path).expect("rewriting the temporary log");
    file.write_all(&bytes).expect("writing the temporary log");
    drop(file);

    let magic_damaged = touched.iter().any(|&o| o < 8) || cut < 8;
    let intact = base
        .chunks
        .iter()
        .filter(|&&(a, b)| b <= cut && !touched.iter().any(|&o| (a..b).contains(&o)))
        .count() as u64;
    match read::scan(&path, |_| Ok(())) {
        Ok(scan) => {
            assert!(
                scan.chunks >= intact,
                "read {} chunks of the {intact} intact ones: {:?} {:?}",
                scan.chunks,
                scan.damaged,
                scan.cut
            );
            if let Some(lost) = scan.lost() {
                assert!(
                    scan.expected.is_some() || scan.messages + lost <= base.messages,
                    "kept {} and lost {lost} of {} messages",
                    scan.messages,
                    base.messages
                );
            }
        }
        Err(e) => {
            assert!(magic_damaged, "refused a log whose start is intact: {e}");
        }
    }
    if mode & 2 == 0 {
        return;
    }
    match Series::read(&path) {
        Ok(series) => {
            let _ = (series.time.len(), series.losses.describe());
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
}
