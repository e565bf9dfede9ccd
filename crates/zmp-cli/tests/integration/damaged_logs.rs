//! Damaged logs (issue 31, item 2): one flipped bit in one chunk of a finished log loses that
//! chunk only. `zmp recover` keeps every other chunk (with the summary and its index damaged
//! too), says what it kept and lost, and fails when nothing can be kept; `zmp plot` draws
//! the figures with a warning that counts the messages lost, and the captions say so.

use crate::common;

use common::{scenario, stderr, stdout, stream, zmp};

/// The `(start, length)` of each chunk of the finished log `bytes`, and the messages in
/// chunk `k`, by its chunk index and message indexes.
fn chunks_and_count(bytes: &[u8], k: usize) -> (Vec<(u64, u64)>, usize) {
    let summary = mcap::Summary::read(bytes).unwrap().expect("indexed");
    let chunks = summary
        .chunk_indexes
        .iter()
        .map(|c| (c.chunk_start_offset, c.chunk_length))
        .collect();
    let n = summary
        .read_message_indexes(bytes, &summary.chunk_indexes[k])
        .unwrap()
        .values()
        .map(Vec::len)
        .sum();
    (chunks, n)
}

#[test]
fn one_flipped_bit_loses_one_chunk_only() {
    let dir = tempfile::tempdir().unwrap();
    scenario(dir.path(), "run.toml", "damage", 3.0);
    let o = zmp(
        &["run", "run.toml", "-o", "d.mcap", "--no-plots"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let clean = std::fs::read(dir.path().join("d.mcap")).unwrap();
    let (total, _) = stream(&clean);
    let count = mcap::Summary::read(&clean)
        .unwrap()
        .unwrap()
        .chunk_indexes
        .len();
    assert!(count >= 5, "{count} chunks");
    let (chunks, lost) = chunks_and_count(&clean, count / 2);
    // One bit in the compressed data of a chunk in the middle.
    let (start, length) = chunks[count / 2];
    let mut bytes = clean.clone();
    bytes[usize::try_from(start + length / 2).unwrap()] ^= 0x10;
    std::fs::write(dir.path().join("d.mcap"), &bytes).unwrap();

    let o = zmp(&["recover", "d.mcap", "-o", "r.mcap"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    let kept = total - lost;
    assert!(
        out.contains(&format!(
            "kept {kept} messages in {} chunks",
            chunks.len() - 1
        )),
        "{out}"
    );
    assert!(
        out.contains(&format!("lost {lost} messages: 1 damaged part(s)")),
        "{out}"
    );
    let recovered = std::fs::read(dir.path().join("r.mcap")).unwrap();
    assert_eq!(stream(&recovered), (kept, None));

    // The summary and its chunk index damaged as well: the same chunks are kept.
    let summary_start = clean.len() - 200;
    bytes[summary_start] ^= 0xFF;
    bytes[summary_start + 7] ^= 0x01;
    std::fs::write(dir.path().join("d2.mcap"), &bytes).unwrap();
    let o = zmp(&["recover", "d2.mcap", "-o", "r2.mcap"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains(&format!(
            "kept {kept} messages in {} chunks",
            chunks.len() - 1
        )),
        "{}",
        stdout(&o)
    );

    let o = zmp(&["plot", "d.mcap", "-o", "plots"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("warning") && err.contains(&format!("{lost} messages lost")),
        "{err}"
    );
    let svg = std::fs::read_to_string(dir.path().join("plots/fig10_momentum.svg")).unwrap();
    assert!(
        svg.contains("messages lost to damage"),
        "the caption says so"
    );
    assert!(dir.path().join("plots/fig10_momentum.png").exists());
}

#[test]
fn nothing_to_recover_fails() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = mcap::MAGIC.to_vec();
    bytes.extend_from_slice(&[0xAB; 300]);
    std::fs::write(dir.path().join("g.mcap"), &bytes).unwrap();
    let o = zmp(&["recover", "g.mcap", "-o", "r.mcap"], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    assert!(stderr(&o).contains("nothing to recover"), "{}", stderr(&o));
    assert!(!dir.path().join("r.mcap").exists());
    assert!(!dir.path().join("r.mcap.partial").exists());
}
