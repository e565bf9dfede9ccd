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
}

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
        }
    }

    /// Reads a log written by [`super::Log`], straight from the file (memory: the columns
    /// and one chunk). A log cut short (a killed run) gives the ticks of its whole chunks,
    /// every column trimmed to the ticks all topics reached, and [`Self::truncated`] says
    /// where it was cut; a file that is not a regular file or not MCAP is refused before it
    /// is read (see [`super::read::open`]).
    pub fn read(path: &Path) -> Result<Self> {
        let topics = signals::topics();
        let mut decoder = Decoder::default();
        let mut columns: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        let mut time = Vec::new();
        let mut events = Vec::new();
        let mut joint_names: Vec<String> = Vec::new();
        let mut metadata = BTreeMap::new();
        let mut scenario_text = None;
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
                    // A message that does not decode is skipped, as a channel zmp does not read.
                    let Some((topic, Ok(value))) = decoder.message(header.channel_id, data) else {
                        return Ok(());
                    };
                    let t = header.log_time as f64 * 1e-9;
                    if topic == EVENT_TOPIC {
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
                    } else if topics.contains(&topic) {
                        if Some(&topic) == topics.first() {
                            time.push(t);
                        }
                        if topic == "/joints"
                            && joint_names.is_empty()
                            && let Value::Object(j) = &value
                        {
                            joint_names = j.keys().cloned().collect();
                        }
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
        // A cut between the topics of one tick: keep the ticks every topic reached.
        let ticks = columns.values().map(Vec::len).fold(time.len(), usize::min);
        time.truncate(ticks);
        for c in columns.values_mut() {
            c.truncate(ticks);
        }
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
        })
    }
}
