//! Reading a log's data section record by record, straight from its file, in memory bounded
//! by one chunk (not by the file), and up to its first damage: a run killed with SIGKILL
//! leaves a file whose last chunk is cut short and which has no summary; everything before
//! that chunk is read, and [`Scan::cut`] says why and where reading stopped.
//!
//! Before reading, the file must be a regular file (not `/dev/zero`, a FIFO, a directory)
//! that starts with the MCAP magic bytes.

use std::fs::File;
use std::io::{ErrorKind, Read};
use std::path::Path;

use mcap::records::Record;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

use crate::error::{Error, Result};

/// The largest record read (a chunk, an attachment), bytes: zmp writes chunks of
/// [`super::CHUNK_SIZE`]; a length field above this is damage, not a reason to allocate it.
pub const MAX_RECORD: u64 = 256 << 20;

/// How a read of a log's data section went.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Scan {
    /// Chunks read whole (each checked against its CRC).
    pub chunks: u64,
    /// Messages in them (and outside chunks).
    pub messages: u64,
    /// The file's size, bytes.
    pub size: u64,
    /// Bytes from the start up to the end of the last record read whole.
    pub kept: u64,
    /// Why reading stopped before the end of a finished file, with the byte offset; `None`
    /// for a finished file (data, summary, footer and the closing magic bytes all read).
    pub cut: Option<String>,
}

/// Opens `path` for reading a log: refuses what is not a regular file, and a file that does
/// not start with the MCAP magic bytes, before reading any more of it. A refusal is a
/// configuration (usage) error naming the path.
pub fn open(path: &Path) -> Result<(File, u64)> {
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a directory"
        } else {
            "a device, FIFO or socket"
        };
        return Err(Error::config(
            path.display().to_string(),
            format!("not a regular file ({what}): a log is an MCAP file"),
        ));
    }
    let mut file = File::open(path).map_err(|e| Error::io(path, e))?;
    let mut magic = Vec::with_capacity(mcap::MAGIC.len());
    (&mut file)
        .take(mcap::MAGIC.len() as u64)
        .read_to_end(&mut magic)
        .map_err(|e| Error::io(path, e))?;
    if magic != mcap::MAGIC {
        return Err(Error::config(
            path.display().to_string(),
            "not an MCAP file (it does not start with the MCAP magic bytes)",
        ));
    }
    Ok((file, meta.len()))
}

/// Reads the log at `path` from its start, handing `visit` every schema, channel, message,
/// attachment and metadata record of its data section in file order (the records of a chunk
/// only once the whole chunk has been read and its CRC checked, so a damaged chunk gives
/// nothing). Stops at the first damage and says so in [`Scan::cut`]; an error of `visit`, a
/// failed read of the file, or a file [`open`] refuses is an error.
pub fn scan(path: &Path, mut visit: impl FnMut(&Record<'_>) -> Result<()>) -> Result<Scan> {
    let (mut file, size) = open(path)?;
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_skip_start_magic(true)
            .with_emit_chunks(true)
            .with_record_length_limit(usize::try_from(MAX_RECORD.min(size)).unwrap_or(usize::MAX)),
    );
    let mut out = Scan {
        size,
        kept: mcap::MAGIC.len() as u64,
        ..Scan::default()
    };
    let mut in_summary = false;
    let mut chunk_buf = Vec::new();
    let cut = |at: u64, why: &dyn std::fmt::Display| Some(format!("at byte {at} of {size}: {why}"));
    while let Some(event) = reader.next_event() {
        let (opcode, body) = match event {
            Ok(LinearReadEvent::ReadRequest(need)) => {
                let buf = reader.insert(need);
                let read = loop {
                    match file.read(buf) {
                        Err(e) if e.kind() == ErrorKind::Interrupted => {}
                        other => break other.map_err(|e| Error::io(path, e))?,
                    }
                };
                reader.notify_read(read);
                continue;
            }
            Ok(LinearReadEvent::Record { opcode, data }) => (opcode, data),
            Err(mcap::McapError::UnexpectedEof) if out.kept == size && !in_summary => {
                out.cut = cut(
                    out.kept,
                    &"the file ends after its last whole record, with no data-end record or \
                      summary (an unfinished log: the run was killed)",
                );
                break;
            }
            Err(e) => {
                out.cut = cut(out.kept, &describe(&e));
                break;
            }
        };
        let record = match mcap::parse_record(opcode, body) {
            Ok(r) => r,
            Err(e) => {
                out.cut = cut(out.kept, &describe(&e));
                break;
            }
        };
        match record {
            Record::DataEnd(_) => in_summary = true,
            _ if in_summary => {}
            Record::Chunk { header, data } => {
                let inner = super::chunk::records(&header, &data, MAX_RECORD, &mut chunk_buf);
                match inner {
                    Ok(records) => {
                        for r in &records {
                            out.messages += u64::from(matches!(r, Record::Message { .. }));
                            visit(r)?;
                        }
                        out.chunks += 1;
                    }
                    Err(e) => {
                        out.cut = cut(out.kept, &format!("chunk {}: {e}", out.chunks + 1));
                        break;
                    }
                }
            }
            r @ (Record::Schema { .. }
            | Record::Channel(_)
            | Record::Message { .. }
            | Record::Attachment { .. }
            | Record::Metadata(_)) => {
                out.messages += u64::from(matches!(r, Record::Message { .. }));
                visit(&r)?;
            }
            _ => {}
        }
        // opcode (1 byte) + length (8 bytes) + body.
        out.kept += 9 + body.len() as u64;
    }
    Ok(out)
}

/// The mcap crate's error in words a user reads.
fn describe(e: &mcap::McapError) -> String {
    match e {
        mcap::McapError::UnexpectedEof => {
            "the file ends in the middle of a record (an unfinished log: the run was killed, \
             or the file was cut)"
                .into()
        }
        mcap::McapError::RecordTooLarge { len, .. } => format!(
            "a record of {len} bytes, longer than the file or than {} MiB (an unfinished \
             chunk, or damage)",
            MAX_RECORD >> 20
        ),
        other => other.to_string(),
    }
}
