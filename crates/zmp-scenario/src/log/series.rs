//! Reading a log back: [`Series`], the columns of a run by the signal table's paths, from an
//! MCAP file written by [`super::Log`] (in either encoding) or from samples in memory.

use std::{collections::BTreeMap, path::Path};

use mcap::records::Record;
use serde_json::Value;
use zmp_sim::{Event, Sample, signals};

use super::SCENARIO_ATTACHMENT;
use super::decode::Decoder;
use super::foxglove::{self, EVENT_TOPIC};
use crate::error::{Error, Result};

/// Time series read back from a log (or taken from samples in memory), by the signal
/// table's column paths (`momentum.true`, `joints.knee.angle`, `corner_forces.raw[0]`).
pub struct Series {
    /// Time of each tick, s.
    pub time: Vec<f64>,
    /// Values per column path, aligned with `time`.
    pub columns: BTreeMap<String, Vec<f64>>,
    /// The model's joint names, in chain order.
    pub joint_names: Vec<String>,
    /// Events as `(time, message)`: the `/events` message, whose `kind` names the event
    /// (`disturbance_start`, ...) beside its fields (`point`, `index`, `sensor`, ...).
    pub events: Vec<(f64, Value)>,
    /// The scenario attached to the log (`scenario.toml`), for a log read back; `None` for
    /// samples in memory (the caller has the scenario) and for a log without it.
    pub scenario_text: Option<String>,
    /// The metadata record `zmp`.
    pub metadata: BTreeMap<String, String>,
    /// For a log read back that ends before its summary (a killed run), where and why it
    /// ends; `None` for a finished log and for samples in memory.
    pub truncated: Option<String>,
    /// What reading the log lost (nothing for samples in memory).
    pub losses: Losses,
}

/// What a log read back lost: damaged stretches skipped (their messages counted when the
/// log says how many), messages that did not decode, and ticks dropped because a topic's
/// message of that tick was lost. Never silent: `zmp plot` warns with [`Losses::describe`]
/// and every figure's caption carries [`Losses::caption`].
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Losses {
    /// The damaged stretches skipped (see [`super::read::Damage`]), each as `why (N
    /// messages)`.
    pub damaged: Vec<String>,
    /// The messages in the damaged stretches, `None` when the damage hides how many.
    pub lost_messages: Option<u64>,
    /// Messages that did not decode (or were on a channel never declared), and the first
    /// error.
    pub undecodable: u64,
    /// The first decoding error, for the warning.
    pub first_error: Option<String>,
    /// Ticks left out because some topic's message of that tick was lost.
    pub partial_ticks: u64,
}

impl Losses {
    /// Whether anything was lost.
    pub fn any(&self) -> bool {
        !self.damaged.is_empty() || self.undecodable > 0 || self.partial_ticks > 0
    }

    /// The messages lost in words: `1,234`, or `an unknown number of`.
    fn count(&self) -> String {
        self.lost_messages
            .map_or_else(|| "an unknown number of".to_owned(), |n| n.to_string())
    }

    /// One line for a warning: what was skipped and how many messages that lost.
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        if !self.damaged.is_empty() {
            parts.push(format!(
                "{} damaged part(s) skipped, {} messages lost ({})",
                self.damaged.len(),
                self.count(),
                self.damaged.join("; ")
            ));
        }
        if self.undecodable > 0 {
            parts.push(format!(
                "{} messages that do not decode left out (the first: {})",
                self.undecodable,
                self.first_error.as_deref().unwrap_or("?")
            ));
        }
        if self.partial_ticks > 0 {
            parts.push(format!(
                "{} ticks left out whose messages were lost in part",
                self.partial_ticks
            ));
        }
        parts.join("; ")
    }

    /// A short note for a figure's caption (empty when nothing was lost).
    pub fn caption(&self) -> String {
        let mut parts = Vec::new();
        if !self.damaged.is_empty() {
            parts.push(format!("{} messages lost to damage", self.count()));
        }
        if self.undecodable > 0 {
            parts.push(format!("{} undecodable", self.undecodable));
        }
        if self.partial_ticks > 0 {
            parts.push(format!("{} partial ticks left out", self.partial_ticks));
        }
        parts.join(", ")
    }
}

/// Per topic of the signal table: the log time of each of its messages, and its columns.
type PerTopic<'a> = BTreeMap<&'a str, (Vec<u64>, BTreeMap<String, Vec<f64>>)>;

/// The flat column path of every leaf of a message on `topic`, by the signal table's rule:
/// `<topic without slash>.<key>.<key>` for objects, `<field>[k]` for arrays.
fn flatten(prefix: &str, value: &Value, out: &mut Vec<(String, f64)>) {
    match value {
        Value::Object(m) => {
            for (k, v) in m {
                flatten(&format!("{prefix}.{k}"), v, out);
            }
        }
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                flatten(&format!("{prefix}[{i}]"), v, out);
            }
        }
        Value::Bool(b) => out.push((prefix.to_owned(), f64::from(u8::from(*b)))),
        other => out.push((prefix.to_owned(), other.as_f64().unwrap_or(f64::NAN))),
    }
}

impl Series {
    /// The column `id` for joint or corner `index` (0 for a scalar); an error names the
    /// column if the series does not hold it (a plot never draws an empty line silently).
    pub fn col(&self, id: signals::SignalId, index: usize) -> Result<&[f64]> {
        let path = id.path(&self.joint_names, index).unwrap_or_default();
        self.columns
            .get(&path)
            .map(Vec::as_slice)
            .ok_or_else(|| Error::Log {
                path: std::path::PathBuf::from(self.metadata.get("scenario").map_or("", |s| s)),
                message: format!("no signal `{path}` ({id:?}, index {index}) in the series"),
            })
    }

    /// From samples in memory, with the column paths the log uses.
    pub fn from_samples(
        samples: &[Sample],
        events: &[Event],
        joint_names: &[String],
        metadata: BTreeMap<String, String>,
    ) -> Self {
        let columns = signals::columns(joint_names)
            .into_iter()
            .map(|c| {
                let values = samples.iter().map(|s| c.read(s)).collect();
                (c.path, values)
            })
            .collect();
        let events = events
            .iter()
            .map(|e| (e.time, serde_json::to_value(e).unwrap_or(Value::Null)))
            .collect();
        Self {
            time: samples.iter().map(|s| s.time).collect(),
            columns,
            joint_names: joint_names.to_vec(),
            events,
            metadata,
            scenario_text: None,
            truncated: None,
            losses: Losses::default(),
        }
    }

    /// Reads a log written by [`super::Log`], straight from the file (memory: the columns
    /// and one chunk). A log cut short (a killed run) gives the ticks of its whole chunks and
    /// [`Self::truncated`] says where it was cut; a damaged chunk is skipped and the rest
    /// kept, and a message that does not decode is left out, each counted in
    /// [`Self::losses`]. The ticks kept are those every topic has a message of (so the
    /// columns stay aligned around a gap); a file that is not a regular file or not MCAP is
    /// refused before it is read (see [`super::read::open`]).
    pub fn read(path: &Path) -> Result<Self> {
        let topics = signals::topics();
        let mut decoder = Decoder::default();
        // Per topic of the signal table: the log time of each message and its columns.
        let mut per_topic: PerTopic<'_> = BTreeMap::new();
        let mut events = Vec::new();
        let mut joint_names: Vec<String> = Vec::new();
        let mut metadata = BTreeMap::new();
        let mut scenario_text = None;
        let mut losses = Losses::default();
        let scan = super::read::scan(path, |record| {
            match record {
                Record::Schema { .. } | Record::Channel(_) => {
                    decoder.record(record).map_err(|message| Error::Log {
                        path: path.to_path_buf(),
                        message,
                    })?;
                }
                Record::Metadata(m) => metadata.extend(m.metadata.clone()),
                Record::Attachment { header, data, .. } if header.name == SCENARIO_ATTACHMENT => {
                    scenario_text = Some(String::from_utf8_lossy(data).into_owned());
                }
                Record::Message { header, data } => {
                    let mut undecodable = |why: String| {
                        losses.undecodable += 1;
                        losses.first_error.get_or_insert(why);
                    };
                    let value = match decoder.message(header.channel_id, data) {
                        Some((topic, Ok(value))) => (topic, value),
                        Some((topic, Err(e))) => {
                            undecodable(format!("`{topic}` at t = {} ns: {e}", header.log_time));
                            return Ok(());
                        }
                        // A channel zmp does not read (another encoding) is skipped.
                        None if decoder.knows(header.channel_id) => return Ok(()),
                        None => {
                            undecodable(format!(
                                "a message on channel {}, which no channel record declares",
                                header.channel_id
                            ));
                            return Ok(());
                        }
                    };
                    let (topic, value) = value;
                    if topic == EVENT_TOPIC {
                        let t = header.log_time as f64 * 1e-9;
                        // `foxglove.Log` (name = the kind, message = the other fields) back
                        // into the event object `from_samples` gives; a log written before
                        // it holds the event object itself.
                        let event = match foxglove::read_log(&value) {
                            Some((kind, mut fields)) => {
                                if let Some(m) = fields.as_object_mut() {
                                    m.insert("kind".to_owned(), Value::String(kind));
                                }
                                fields
                            }
                            None => value,
                        };
                        events.push((t, event));
                    } else if let Some(&topic) = topics.iter().find(|&&t| t == topic) {
                        if topic == "/joints"
                            && joint_names.is_empty()
                            && let Value::Object(j) = &value
                        {
                            joint_names = j.keys().cloned().collect();
                        }
                        let (times, columns) = per_topic.entry(topic).or_default();
                        times.push(header.log_time);
                        let mut leaves = Vec::new();
                        flatten(topic.trim_start_matches('/'), &value, &mut leaves);
                        for (k, v) in leaves {
                            columns.entry(k).or_default().push(v);
                        }
                    }
                }
                _ => {}
            }
            Ok(())
        })?;
        if scan.messages == 0
            && let Some(cut) = &scan.cut
        {
            return Err(Error::Log {
                path: path.to_path_buf(),
                message: format!("no whole chunk of messages in the log: it ends {cut}"),
            });
        }
        losses.damaged = scan
            .damaged
            .iter()
            .map(|d| match d.messages {
                Some(n) => format!("{} ({n} messages)", d.why),
                None => d.why.clone(),
            })
            .collect();
        losses.lost_messages = scan.lost();
        let (time, columns, dropped) = align(&topics, per_topic);
        losses.partial_ticks = dropped;
        // The chain order of the joints is in the metadata (JSON objects are unordered).
        if let Some(order) = metadata.get("joints") {
            joint_names = order.split(',').map(str::to_owned).collect();
        }
        Ok(Self {
            time,
            columns,
            joint_names,
            events,
            metadata,
            scenario_text,
            truncated: scan.cut,
            losses,
        })
    }
}

/// The ticks every topic of `per_topic` has a message of (by log time), and each column at
/// those ticks; the count of ticks some topic had and another lost (a cut between the
/// topics of one tick, a damaged chunk between them). The time axis is the log time of the
/// first topic of the signal table, in seconds.
fn align(topics: &[&str], per_topic: PerTopic<'_>) -> (Vec<f64>, BTreeMap<String, Vec<f64>>, u64) {
    // How many topics hold each tick.
    let mut holders: std::collections::HashMap<u64, usize> = std::collections::HashMap::new();
    for (times, _) in per_topic.values() {
        for &t in times {
            *holders.entry(t).or_default() += 1;
        }
    }
    let all = per_topic.len();
    let dropped = holders.values().filter(|&&n| n < all).count() as u64;
    let first = topics.iter().find(|t| per_topic.contains_key(*t));
    let time: Vec<f64> = first
        .and_then(|t| per_topic.get(t))
        .map(|(times, _)| {
            times
                .iter()
                .filter(|t| holders.get(t) == Some(&all))
                .map(|&t| t as f64 * 1e-9)
                .collect()
        })
        .unwrap_or_default();
    let mut columns = BTreeMap::new();
    for (times, cols) in per_topic.into_values() {
        let keep: Vec<bool> = times.iter().map(|t| holders.get(t) == Some(&all)).collect();
        for (path, values) in cols {
            let kept: Vec<f64> = values
                .into_iter()
                .zip(&keep)
                .filter_map(|(v, &k)| k.then_some(v))
                .collect();
            columns.insert(path, kept);
        }
    }
    // A column missing in some messages of its topic: trimmed to the shortest, as before.
    let ticks = columns.values().map(Vec::len).fold(time.len(), usize::min);
    let mut time = time;
    time.truncate(ticks);
    for c in columns.values_mut() {
        c.truncate(ticks);
    }
    (time, columns, dropped)
}
