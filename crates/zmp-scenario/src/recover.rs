//! Rewriting a log that was cut short (a run killed with SIGKILL, a full disk, a copy that
//! stopped) as a finished, indexed one, like the mcap CLI's `recover`: every schema, channel,
//! attachment, metadata record and message of the whole chunks is copied, in file order, into
//! a new file written with the log's own options ([`crate::log::write_options`]), which is
//! then finished (summary, indexes, footer). Every whole chunk is kept, wherever it is: a
//! damaged one is left out (a chunk's records are copied only once it has been read whole
//! and its CRC checked) and counted, with the messages it held when the log says, and the
//! chunks after it are found and kept whether the summary and its index are intact or not
//! ([`crate::log::read::scan`]). A log of which no message can be kept is an error: no
//! empty "recovered" file is written.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::path::Path;

use mcap::records::{MessageHeader, Record};

use crate::error::{Error, Result};
use crate::log::{self, read::Scan};
use crate::output;

/// What [`recover()`] kept.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Recovered {
    /// The read of the input: chunks and messages kept, bytes kept of its size, and why it
    /// stopped early (`cut`), if it did.
    pub scan: Scan,
    /// Channels copied.
    pub channels: u64,
    /// Attachments copied.
    pub attachments: u64,
    /// Metadata records copied.
    pub metadata: u64,
    /// Messages left out because no channel record declares their channel (damage too).
    pub orphans: u64,
}

/// Reads the log `input` up to its first damage and writes what it holds to `output` as a
/// finished log. `output` is written through [`output::Pending`] and renamed when finished;
/// it is refused if it is `input`, and if it exists unless `replace` (and then unless it is a
/// finished log).
pub fn recover(input: &Path, output: &Path, replace: bool) -> Result<Recovered> {
    log::read::open(input)?;
    let inputs = [("input log", input.to_path_buf())];
    let pending = output::Pending::begin(
        output,
        output::FileKind::Mcap,
        &output::Rules::cli(&inputs, replace),
    )?;
    let recovered = copy(input, pending.temp(), pending.open()?)?;
    pending.commit()?;
    Ok(recovered)
}

fn copy(input: &Path, partial: &Path, file: std::fs::File) -> Result<Recovered> {
    let err = |e: mcap::McapError| log::mcap_error(partial, e);
    let mut w = mcap::Writer::with_options(file, log::write_options()).map_err(err)?;
    // Input ids to output ids (the writer numbers its own).
    let mut schemas: BTreeMap<u16, u16> = BTreeMap::new();
    let mut channels: BTreeMap<u16, u16> = BTreeMap::new();
    let (mut attachments, mut metadata, mut orphans) = (0, 0, 0);
    let scan = log::read::scan(input, |record| {
        match record {
            Record::Schema { header, data } => {
                let id = w
                    .add_schema(&header.name, &header.encoding, data)
                    .map_err(err)?;
                schemas.insert(header.id, id);
            }
            Record::Channel(c) => {
                let schema = match c.schema_id {
                    0 => 0,
                    id => *schemas.get(&id).ok_or_else(|| Error::Log {
                        path: input.to_path_buf(),
                        message: format!(
                            "channel {} (`{}`) names schema {id}, which comes before no schema \
                             record",
                            c.id, c.topic
                        ),
                    })?,
                };
                let id = w
                    .add_channel(schema, &c.topic, &c.message_encoding, &c.metadata)
                    .map_err(err)?;
                channels.insert(c.id, id);
            }
            Record::Message { header, data } => {
                // A message on a channel never declared is damage too: it is left out, counted.
                match channels.get(&header.channel_id) {
                    Some(&channel_id) => {
                        let header = MessageHeader {
                            channel_id,
                            ..*header
                        };
                        w.write_to_known_channel(&header, data).map_err(err)?;
                    }
                    None => orphans += 1,
                }
            }
            Record::Attachment { header, data, .. } => {
                w.attach(&mcap::Attachment {
                    log_time: header.log_time,
                    create_time: header.create_time,
                    name: header.name.clone(),
                    media_type: header.media_type.clone(),
                    data: Cow::Borrowed(data),
                })
                .map_err(err)?;
                attachments += 1;
            }
            Record::Metadata(m) => {
                w.write_metadata(m).map_err(err)?;
                metadata += 1;
            }
            _ => {}
        }
        Ok(())
    })?;
    if scan.messages == orphans {
        let why = match (&scan.cut, scan.damaged.first()) {
            (_, Some(d)) => format!(
                "{} damaged part(s), the first {}",
                scan.damaged.len(),
                d.why
            ),
            (Some(cut), None) => format!("it ends {cut}"),
            (None, None) => "it holds no message".to_owned(),
        };
        return Err(Error::Log {
            path: input.to_path_buf(),
            message: format!("nothing to recover: no message could be kept ({why})"),
        });
    }
    w.finish().map_err(err)?;
    Ok(Recovered {
        scan,
        channels: channels.len() as u64,
        attachments,
        metadata,
        orphans,
    })
}
