//! The records of one MCAP chunk, decompressed and split here rather than by
//! `mcap::read::ChunkReader`: mcap 0.26's reader reserves the length an inner record declares
//! before checking it against what the chunk holds, so a damaged length field (the fuzz
//! target `mcap` found 3.7e18 bytes) aborts the process with a failed allocation. Here every
//! length is checked against the bytes there are before anything is reserved or sliced.

use std::io::Read;

use mcap::records::{ChunkHeader, Record};

/// Decompresses the chunk `data` described by `header` into `buf` (at most `limit` bytes),
/// checks its size and CRC, and splits it into records (opcode, u64 little-endian length,
/// body, as the MCAP specification lays them out). An error says what is damaged.
pub fn records<'a>(
    header: &ChunkHeader,
    data: &[u8],
    limit: u64,
    buf: &'a mut Vec<u8>,
) -> Result<Vec<Record<'a>>, String> {
    let size = header.uncompressed_size;
    if size > limit {
        return Err(format!(
            "it declares {size} bytes uncompressed, more than the limit of {limit}"
        ));
    }
    buf.clear();
    // One byte more than declared, to tell a chunk that holds more than it says.
    let bound = size + 1;
    match header.compression.as_str() {
        "" => buf.extend_from_slice(
            &data[..data.len().min(usize::try_from(bound).unwrap_or(usize::MAX))],
        ),
        "zstd" => zstd::stream::read::Decoder::new(data)
            .and_then(|d| d.take(bound).read_to_end(buf).map(drop))
            .map_err(|e| format!("its zstd data do not decompress: {e}"))?,
        "lz4" => lz4::Decoder::new(data)
            .and_then(|d| d.take(bound).read_to_end(buf).map(drop))
            .map_err(|e| format!("its lz4 data do not decompress: {e}"))?,
        other => return Err(format!("unknown compression `{other}`")),
    }
    if buf.len() as u64 > size {
        return Err(format!(
            "it declares {size} bytes uncompressed but holds more"
        ));
    }
    if (buf.len() as u64) < size {
        return Err(format!(
            "it declares {size} bytes uncompressed but holds {}",
            buf.len()
        ));
    }
    if header.uncompressed_crc != 0 && crc32fast::hash(buf) != header.uncompressed_crc {
        return Err("its CRC does not match its data".into());
    }
    let mut records = Vec::new();
    let mut rest: &'a [u8] = buf;
    while !rest.is_empty() {
        let (head, tail) = rest
            .split_at_checked(9)
            .ok_or_else(|| format!("a record header cut short ({} bytes)", rest.len()))?;
        let opcode = head[0];
        let mut len = [0; 8];
        len.copy_from_slice(&head[1..]);
        let len = u64::from_le_bytes(len);
        let (body, after) = usize::try_from(len)
            .ok()
            .and_then(|n| tail.split_at_checked(n))
            .ok_or_else(|| format!("a record of {len} bytes where {} are left", tail.len()))?;
        records.push(mcap::parse_record(opcode, body).map_err(|e| e.to_string())?);
        rest = after;
    }
    Ok(records)
}
