//! Reading a log's data section record by record, straight from its file, in memory bounded
//! by one chunk (not by the file), past any damage: a run killed with SIGKILL leaves a file
//! whose last chunk is cut short and which has no summary, and a flipped bit on a disk or in a
//! copy damages one chunk of an otherwise finished log. Every record that is whole is read;
//! a damaged chunk (its CRC, its compression, its framing) is skipped and counted
//! ([`Scan::damaged`], with the messages it held when its message index or the summary's
//! statistics say), and [`Scan::cut`] says why and where reading stopped before the end of a
//! finished file.
//!
//! **Finding the next record after damage.** A record is an opcode, a 64-bit length and a
//! body; when a length or opcode is not plausible (a record past the end of the file, longer
//! than [`MAX_RECORD`], an opcode MCAP does not define), or a damaged chunk is not followed by
//! a plausible record, the file is searched forward, byte by byte, for the next chunk: an
//! opcode 0x06 whose length, compression name and inner length agree with one another
//! (`chunk_at`: 24 bytes that must be consistent, which compressed data does not mimic by
//! chance), whose CRC is then checked as every chunk's. This needs neither the summary nor
//! the chunk index, so it works whether they are intact or not.
//!
//! **The channels of a lost chunk.** zmp's writer puts the schema and channel records in the
//! chunks, the first of them mostly, and repeats them in the summary. Once damage is found,
//! every schema and channel the summary declares and the file has not yet given is handed to
//! `visit` (when the summary is readable), so that the messages of the chunks after a lost
//! first chunk still have their channels.
//!
//! Before reading, the file must be a regular file (not `/dev/zero`, a FIFO, a directory)
//! that starts with the MCAP magic bytes.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::{ErrorKind, Read, Seek, SeekFrom};
use std::path::Path;

use mcap::records::Record;

use crate::error::{Error, Result};

/// The largest record read (a chunk, an attachment), bytes: zmp writes chunks of
/// [`super::CHUNK_SIZE`]; a length field above this is damage, not a reason to allocate it.
pub const MAX_RECORD: u64 = 256 << 20;

/// A stretch of a log that was skipped as damaged.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Damage {
    /// Its first byte.
    pub offset: u64,
    /// Its length, bytes (up to the next record read).
    pub bytes: u64,
    /// What is damaged (`chunk 12: its CRC does not match its data`).
    pub why: String,
    /// The messages it held, when the message index that follows it says (`None`: unknown).
    pub messages: Option<u64>,
}

/// How a read of a log's data section went.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Scan {
    /// Chunks read whole (each checked against its CRC).
    pub chunks: u64,
    /// Messages in them (and outside chunks).
    pub messages: u64,
    /// The file's size, bytes.
    pub size: u64,
    /// Bytes of the records read whole (with the magic bytes at the start).
    pub kept: u64,
    /// The stretches skipped as damaged, in file order.
    pub damaged: Vec<Damage>,
    /// The message count of the summary's statistics, if the file has a readable summary.
    pub expected: Option<u64>,
    /// Why reading stopped before the end of a finished file, with the byte offset; `None`
    /// for a finished file (data, summary, footer all read).
    pub cut: Option<String>,
}

impl Scan {
    /// The messages of the file that were not read: the summary's count less those read, or
    /// without a summary the sum over the damaged stretches; `None` when damage hides how
    /// many (a damaged stretch whose message index is lost, and no summary).
    pub fn lost(&self) -> Option<u64> {
        match self.expected {
            Some(n) => Some(n.saturating_sub(self.messages)),
            None => self.damaged.iter().map(|d| d.messages).sum(),
        }
    }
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
/// nothing). Damage is skipped and counted ([`Scan::damaged`]); reading stops at the end of
/// the data that can be found, and [`Scan::cut`] says why when that is not a finished end.
/// An error of `visit`, a failed read of the file, or a file [`open`] refuses is an error.
pub fn scan(path: &Path, mut visit: impl FnMut(&Record<'_>) -> Result<()>) -> Result<Scan> {
    let (file, size) = open(path)?;
    let mut f = At { file, path, size };
    let mut out = Scan {
        size,
        kept: mcap::MAGIC.len() as u64,
        ..Scan::default()
    };
    let cut = |at: u64, why: &str| Some(format!("at byte {at} of {size}: {why}"));
    let mut pos = mcap::MAGIC.len() as u64;
    let mut in_summary = false;
    let mut body = Vec::new();
    let mut chunk_buf = Vec::new();
    // The damaged chunk whose message indexes are being counted (they follow it).
    let mut counting: Option<usize> = None;
    // The chunks seen (whole or damaged), to name a damaged one.
    let mut seen_chunks = 0u64;
    // The start of the last record whose frame was read.
    let mut prev = pos;
    // The summary's schemas and channels, for the chunks after a damaged one, and those seen.
    let (declared, expected, summary_start) = summary_declarations(&mut f)?;
    out.expected = expected;
    let mut seen: BTreeSet<(bool, u16)> = BTreeSet::new();
    let mut declared_after = 0;
    loop {
        if out.damaged.len() > declared_after {
            declared_after = out.damaged.len();
            for (opcode, data) in &declared {
                let Ok(r) = mcap::parse_record(*opcode, data) else {
                    continue;
                };
                if let Some(key) = declaration(&r)
                    && seen.insert(key)
                {
                    visit(&r)?;
                }
            }
        }
        if pos == size {
            out.cut = cut(
                pos,
                if in_summary {
                    "the file ends in its summary, with no footer"
                } else {
                    "the file ends after its last whole record, with no data-end record or \
                     summary (an unfinished log: the run was killed)"
                },
            );
            break;
        }
        let head = f.read(pos, 9, &mut body)?;
        let frame = (head.len() == 9).then(|| {
            let mut len = [0; 8];
            len.copy_from_slice(&head[1..9]);
            (head[0], u64::from_le_bytes(len))
        });
        let why = match frame {
            None => Some(EOF_MID_RECORD.to_owned()),
            Some((op, _)) if !(0x01..=0x0F).contains(&op) => {
                Some(format!("0x{op:02x} is no MCAP record opcode (damage)"))
            }
            Some((_, len)) if len > MAX_RECORD => Some(format!(
                "a record of {len} bytes, longer than {} MiB (damage)",
                MAX_RECORD >> 20
            )),
            Some((_, len)) if pos + 9 + len > size => Some(EOF_MID_RECORD.to_owned()),
            Some(_) => None,
        };
        let (opcode, len) = match (why, frame) {
            (None, Some(frame)) => frame,
            (Some(why), _) => {
                if in_summary {
                    // Damage in the summary loses no data: the data section was read.
                    out.damaged.push(Damage {
                        offset: pos,
                        bytes: size - pos,
                        why: format!("the summary, at byte {pos}: {why}"),
                        messages: Some(0),
                    });
                    break;
                }
                // From just after the previous record's start: its length, trusted to get
                // here, may be what is damaged (and may have leapt over a whole chunk).
                match next_chunk(&mut f, prev + 1)? {
                    Some(next) => {
                        counting = None;
                        // A chunk before `pos`: the previous record's length was damaged.
                        let from = if next < pos { prev } else { pos };
                        out.damaged.push(Damage {
                            offset: from,
                            bytes: next - from,
                            why: format!("a record at byte {from}: {why}"),
                            messages: None,
                        });
                        prev = next;
                        pos = next;
                        continue;
                    }
                    None => {
                        out.cut = cut(pos, &why);
                        break;
                    }
                }
            }
            (None, None) => unreachable!("a frame is checked when read"),
        };
        let end = pos + 9 + len;
        prev = pos;
        let data = f.read(pos + 9, len, &mut body)?;
        // A chunk after a data-end record: the data end was damage (a flipped opcode), not
        // the end of the data.
        if in_summary && opcode == 0x06 && summary_start.is_none() {
            in_summary = false;
            out.damaged.push(Damage {
                offset: prev,
                bytes: 0,
                why: format!("a data-end record before a chunk, at byte {pos} (damage)"),
                messages: None,
            });
        }
        if in_summary {
            match opcode {
                0x02 => break, // the footer: a finished file
                0x0B => {
                    if let Ok(Record::Statistics(s)) = mcap::parse_record(opcode, data) {
                        out.expected.get_or_insert(s.message_count);
                    }
                }
                _ => {}
            }
            pos = end;
            continue;
        }
        let record = mcap::parse_record(opcode, data);
        let mut damaged: Option<String> = None;
        match record {
            // The data end where the footer says the summary starts (or, with no footer to
            // say, wherever it is: a chunk after it shows it was damage).
            Ok(Record::DataEnd(_)) if summary_start.is_none_or(|s| s == end) => in_summary = true,
            // The footer only at the end of the file.
            Ok(Record::Footer(_)) if end + mcap::MAGIC.len() as u64 == size => break,
            Ok(Record::DataEnd(_) | Record::Footer(_)) => {
                damaged = Some(format!(
                    "a record (opcode 0x{opcode:02x}) out of place (damage)"
                ));
            }
            Ok(Record::Chunk { header, data }) => {
                seen_chunks += 1;
                match super::chunk::records(&header, &data, MAX_RECORD, &mut chunk_buf) {
                    Ok(records) => {
                        for r in &records {
                            out.messages += u64::from(matches!(r, Record::Message { .. }));
                            if let Some(key) = declaration(r) {
                                seen.insert(key);
                            }
                            visit(r)?;
                        }
                        out.chunks += 1;
                        counting = None;
                    }
                    Err(e) => damaged = Some(format!("chunk {seen_chunks}: {e}")),
                }
            }
            Ok(Record::MessageIndex(index)) => {
                if let Some(d) = counting.and_then(|i| out.damaged.get_mut(i)) {
                    d.messages = Some(d.messages.unwrap_or(0) + index.records.len() as u64);
                }
            }
            Ok(
                r @ (Record::Schema { .. }
                | Record::Channel(_)
                | Record::Message { .. }
                | Record::Attachment { .. }
                | Record::Metadata(_)),
            ) => {
                out.messages += u64::from(matches!(r, Record::Message { .. }));
                if let Some(key) = declaration(&r) {
                    seen.insert(key);
                }
                visit(&r)?;
                counting = None;
            }
            Ok(_) => {}
            Err(e) => {
                if opcode == 0x06 {
                    seen_chunks += 1;
                    damaged = Some(format!("chunk {seen_chunks}: its header: {}", describe(&e)));
                } else {
                    damaged = Some(format!(
                        "a record (opcode 0x{opcode:02x}): {}",
                        describe(&e)
                    ));
                }
            }
        }
        let Some(why) = damaged else {
            // opcode (1 byte) + length (8 bytes) + body.
            out.kept += 9 + len;
            pos = end;
            continue;
        };
        // A damaged record: its length may be damaged too. Trusted when a plausible record
        // (or the end of the file) follows it; otherwise the next chunk is searched for.
        let next = if end == size || plausible(&mut f, end)? {
            Some(end)
        } else {
            next_chunk(&mut f, pos + 1)?
        };
        counting = Some(out.damaged.len());
        let skipped_to = next.unwrap_or(size);
        out.damaged.push(Damage {
            offset: pos,
            bytes: skipped_to - pos,
            why,
            messages: None,
        });
        pos = skipped_to;
    }
    Ok(out)
}

const EOF_MID_RECORD: &str = "the file ends in the middle of a record (an unfinished log: the run \
                              was killed, or the file was cut)";

/// `(is a channel, id)` of a schema or channel record.
fn declaration(r: &Record<'_>) -> Option<(bool, u16)> {
    match r {
        Record::Schema { header, .. } => Some((false, header.id)),
        Record::Channel(c) => Some((true, c.id)),
        _ => None,
    }
}

/// Records as `(opcode, body)`.
type Records = Vec<(u8, Vec<u8>)>;

/// The schema and channel records of the summary (opcode and body), the message count of its
/// statistics and where the summary starts, when the file ends in a footer whose summary
/// reads; nothing otherwise.
fn summary_declarations(f: &mut At<'_>) -> Result<(Records, Option<u64>, Option<u64>)> {
    // The footer: opcode 0x02, length 20, summary start, summary offset start, CRC; then the
    // magic bytes.
    const FOOTER: u64 = 9 + 20;
    let magic = mcap::MAGIC.len() as u64;
    let mut buf = Vec::new();
    let mut out = (Vec::new(), None, None);
    if f.size < 2 * magic + FOOTER {
        return Ok(out);
    }
    let footer_at = f.size - magic - FOOTER;
    let tail = f.read(footer_at, FOOTER + magic, &mut buf)?.to_vec();
    if tail[0] != 0x02 || tail[1..9] != 20u64.to_le_bytes() || tail[29..] != *mcap::MAGIC {
        return Ok(out);
    }
    let mut start = [0; 8];
    start.copy_from_slice(&tail[9..17]);
    let mut pos = u64::from_le_bytes(start);
    if pos == 0 || pos < magic || pos > footer_at {
        return Ok(out);
    }
    out.2 = Some(pos);
    while pos + 9 <= footer_at {
        let head = f.read(pos, 9, &mut buf)?;
        let opcode = head[0];
        let mut len = [0; 8];
        len.copy_from_slice(&head[1..9]);
        let len = u64::from_le_bytes(len);
        if len > MAX_RECORD || pos + 9 + len > footer_at {
            break;
        }
        let body = f.read(pos + 9, len, &mut buf)?;
        match opcode {
            0x03 | 0x04 => out.0.push((opcode, body.to_vec())),
            0x0B => {
                if let Ok(Record::Statistics(s)) = mcap::parse_record(opcode, body) {
                    out.1 = Some(s.message_count);
                }
            }
            _ => {}
        }
        pos += 9 + len;
    }
    Ok(out)
}

/// The file, read at offsets.
struct At<'a> {
    file: File,
    path: &'a Path,
    size: u64,
}

impl At<'_> {
    /// Up to `len` bytes at `offset` (fewer at the end of the file) into `buf`.
    fn read<'b>(&mut self, offset: u64, len: u64, buf: &'b mut Vec<u8>) -> Result<&'b [u8]> {
        let len = len.min(self.size.saturating_sub(offset));
        buf.clear();
        self.file
            .seek(SeekFrom::Start(offset))
            .map_err(|e| Error::io(self.path, e))?;
        let mut taken = (&mut self.file).take(len);
        loop {
            match taken.read_to_end(buf) {
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                other => break other.map(drop).map_err(|e| Error::io(self.path, e))?,
            }
        }
        Ok(buf)
    }
}

/// Whether a plausible record starts at `offset`: an MCAP opcode and a length within the file.
fn plausible(f: &mut At<'_>, offset: u64) -> Result<bool> {
    let mut buf = Vec::new();
    let head = f.read(offset, 9, &mut buf)?;
    if head.len() < 9 {
        return Ok(false);
    }
    let mut len = [0; 8];
    len.copy_from_slice(&head[1..9]);
    let len = u64::from_le_bytes(len);
    Ok((0x01..=0x0F).contains(&head[0]) && len <= MAX_RECORD && offset + 9 + len <= f.size)
}

/// Whether the bytes at the start of `window` (at file offset `offset`) are the start of a
/// chunk record whose fields agree: opcode 0x06, a length within the file and
/// [`MAX_RECORD`], an uncompressed size within [`MAX_RECORD`], a known compression name,
/// and an inner length that is exactly what the record's length leaves for it.
pub(super) fn chunk_at(window: &[u8], offset: u64, size: u64) -> bool {
    let u64_at = |i: usize| -> Option<u64> {
        let b = window.get(i..i + 8)?;
        let mut a = [0; 8];
        a.copy_from_slice(b);
        Some(u64::from_le_bytes(a))
    };
    let u32_at = |i: usize| -> Option<u32> {
        let b = window.get(i..i + 4)?;
        let mut a = [0; 4];
        a.copy_from_slice(b);
        Some(u32::from_le_bytes(a))
    };
    let check = || -> Option<bool> {
        if *window.first()? != 0x06 {
            return Some(false);
        }
        let len = u64_at(1)?;
        let uncompressed = u64_at(25)?;
        let name_len = u64::from(u32_at(37)?);
        if len > MAX_RECORD || offset + 9 + len > size || uncompressed > MAX_RECORD || name_len > 8
        {
            return Some(false);
        }
        let name = window.get(41..41 + usize::try_from(name_len).ok()?)?;
        if !matches!(name, b"" | b"zstd" | b"lz4") {
            return Some(false);
        }
        let inner = u64_at(41 + usize::try_from(name_len).ok()?)?;
        // start time, end time, uncompressed size (8 each), CRC, name length (4 each), the
        // name, the inner length (8).
        Some(len.checked_sub(8 * 3 + 4 * 2 + name_len + 8) == Some(inner))
    };
    check().unwrap_or(false)
}

/// The offset of the next chunk from `from` on (see [`chunk_at`]), searching the file in
/// blocks; `None` if there is none.
fn next_chunk(f: &mut At<'_>, from: u64) -> Result<Option<u64>> {
    const BLOCK: u64 = 1 << 16;
    // The longest consistent chunk header (name of 8 bytes).
    const HEADER: u64 = 41 + 8 + 8;
    let mut buf = Vec::new();
    let mut start = from;
    while start < f.size {
        let window = f.read(start, BLOCK + HEADER, &mut buf)?;
        let scan_to = (window.len() as u64).min(BLOCK);
        for i in 0..usize::try_from(scan_to).unwrap_or(0) {
            if window[i] == 0x06 && chunk_at(&window[i..], start + i as u64, f.size) {
                return Ok(Some(start + i as u64));
            }
        }
        start += BLOCK;
    }
    Ok(None)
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
