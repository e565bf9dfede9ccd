//! Logs that survive damage (issue 31, item 2): a flipped bit in one chunk of a finished log
//! loses that chunk only, counted; a message that does not decode is counted, not dropped in
//! silence; the series stays aligned around a gap.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use zmp_scenario::log::{Series, read};
use zmp_scenario::{Flow, Options, Tick, load, run};

fn logged(dir: &Path, duration: f64) -> PathBuf {
    let mut loaded = load("momentum-zero").unwrap();
    loaded.scenario.sim.duration = duration;
    let path = dir.join("clean.mcap");
    let options = Options {
        mcap: Some(&path),
        ..Options::default()
    };
    run(&loaded, &options, &mut |_: &Tick<'_>| Flow::Continue).unwrap();
    path
}

#[test]
fn a_damaged_chunk_is_skipped_counted_and_the_rest_kept() {
    let dir = tempfile::tempdir().unwrap();
    let path = logged(dir.path(), 2.0);
    let clean_bytes = std::fs::read(&path).unwrap();
    let clean = Series::read(&path).unwrap();
    assert!(!clean.losses.any(), "{:?}", clean.losses);
    let summary = mcap::Summary::read(&clean_bytes).unwrap().unwrap();
    let total = summary.stats.as_ref().unwrap().message_count;
    let chunks = summary.chunk_indexes.len() as u64;
    let middle = &summary.chunk_indexes[summary.chunk_indexes.len() / 2];
    let in_middle: u64 = summary
        .read_message_indexes(&clean_bytes, middle)
        .unwrap()
        .values()
        .map(|v| v.len() as u64)
        .sum();
    let mut bytes = clean_bytes.clone();
    let at = middle.chunk_start_offset + middle.chunk_length / 2;
    bytes[usize::try_from(at).unwrap()] ^= 0x01;
    let damaged = dir.path().join("damaged.mcap");
    std::fs::write(&damaged, &bytes).unwrap();

    let scan = read::scan(&damaged, |_| Ok(())).unwrap();
    assert_eq!(scan.chunks, chunks - 1);
    assert_eq!(scan.messages, total - in_middle);
    assert_eq!(scan.damaged.len(), 1, "{:?}", scan.damaged);
    assert_eq!(scan.damaged[0].messages, Some(in_middle));
    assert_eq!(scan.lost(), Some(in_middle));
    assert_eq!(scan.cut, None, "the rest of the file is whole");

    let series = Series::read(&damaged).unwrap();
    assert_eq!(series.losses.lost_messages, Some(in_middle));
    let text = series.losses.describe();
    assert!(
        text.contains(&format!("{in_middle} messages lost (chunk ")),
        "{text}"
    );
    assert!(series.time.len() < clean.time.len());
    // Aligned: every column as long as the time axis, and every tick kept equal to the clean
    // log's tick at the same time.
    let at_time: BTreeMap<u64, usize> = clean
        .time
        .iter()
        .enumerate()
        .map(|(i, t)| ((t * 1e9).round() as u64, i))
        .collect();
    for (path, column) in &series.columns {
        assert_eq!(column.len(), series.time.len(), "{path}");
        for (k, t) in series.time.iter().enumerate().step_by(97) {
            let i = at_time[&((t * 1e9).round() as u64)];
            let clean_value = clean.columns[path][i];
            assert!(
                clean_value.to_bits() == column[k].to_bits(),
                "{path} at t = {t}: {clean_value} vs {}",
                column[k]
            );
        }
    }
}

#[test]
fn an_undecodable_message_is_counted() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.mcap");
    let topic = zmp_sim::signals::topics()[0];
    {
        let file = std::fs::File::create(&path).unwrap();
        let mut w = mcap::Writer::new(file).unwrap();
        let schema = w.add_schema("x", "jsonschema", b"{}").unwrap();
        let channel = w
            .add_channel(schema, topic, "json", &BTreeMap::new())
            .unwrap();
        for (i, data) in [&b"{\"a\": 1.0}"[..], b"{not json", b"{\"a\": 2.0}"]
            .iter()
            .enumerate()
        {
            let header = mcap::records::MessageHeader {
                channel_id: channel,
                sequence: 0,
                log_time: i as u64 * 1_000_000,
                publish_time: 0,
            };
            w.write_to_known_channel(&header, data).unwrap();
        }
        w.finish().unwrap();
    }
    let series = Series::read(&path).unwrap();
    assert_eq!(series.losses.undecodable, 1);
    assert!(series.losses.any());
    let text = series.losses.describe();
    assert!(
        text.contains("1 messages that do not decode") && text.contains(topic),
        "{text}"
    );
    assert_eq!(series.time.len(), 2);
    assert!(series.losses.caption().contains("1 undecodable"));
}
