//! Scenario files: a `[scenario]` header, optional `[expect]`ations, the `[sim]`
//! configuration of zmp-sim and the `[output]` options of the log, parsed strictly: unknown keys are errors, and every error names
//! the line, column and key, taken from the TOML parser's spans.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use toml::de::{DeTable, DeValue};
use zmp_sim::{ResolvedModel, SimConfig, SimError, Simulation};

use crate::assets::{self, BUILTIN_PREFIX};
use crate::error::{Error, Location, Result};
use crate::expect::Expectations;
use crate::figures::{self, Figure};
use crate::log::Encoding;

/// The `[scenario]` header.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// Short name, e.g. `momentum-zero`.
    pub name: String,
    /// One line: what the scenario reproduces.
    #[serde(default)]
    pub description: String,
    /// The figures `zmp run --plots` and `zmp plot` draw, by name (`fig4`, `fig9`, `fig10`,
    /// `fig11`, `fig12`, `fig13`, `torques`, `com`, `corner_forces`; see
    /// [`crate::figures`]). Absent: [`crate::figures::defaults`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub figures: Option<Vec<Figure>>,
}

/// The `[output]` table: how the run's log is written.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// The encoding of the log's messages: `"json"` (the default) or `"protobuf"` (see
    /// [`crate::log::encoding`]); `zmp run --encoding` replaces it.
    #[serde(default)]
    pub encoding: Encoding,
}

impl Output {
    fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// A whole scenario document.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name and description.
    pub scenario: Header,
    /// Checks at the end.
    #[serde(default)]
    pub expect: Expectations,
    /// The simulation.
    #[serde(default)]
    pub sim: SimConfig,
    /// How the log is written (absent: the defaults).
    #[serde(default, skip_serializing_if = "Output::is_default")]
    pub output: Output,
}

/// A scenario with where it came from.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The parsed scenario.
    pub scenario: Scenario,
    /// The TOML text (attached to the MCAP log; for a scenario built in memory, its
    /// serialisation).
    pub text: String,
    /// The directory a relative model path resolves against (`None` for built-ins, whose
    /// models must be `builtin:`).
    pub base_dir: Option<PathBuf>,
    /// Where it came from: a path as given, `builtin:<name>`, `<string>` or `<dict>`.
    pub origin: String,
    /// Whether `text` is the source the user wrote (so error locations refer to it).
    has_source: bool,
    /// The scenario file it was read from (`None` for a built-in, a string, a dict).
    file: Option<PathBuf>,
}

/// Loads a scenario by path, or by built-in name if no such file exists.
pub fn load(arg: &str) -> Result<Loaded> {
    let path = Path::new(arg);
    if path.exists() {
        let text = read_text(path)?;
        let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let mut loaded = parse(&text, arg, Some(base_dir))?;
        loaded.file = Some(path.to_path_buf());
        return Ok(loaded);
    }
    match assets::scenario(arg) {
        Some(asset) => parse(asset.text, &format!("{BUILTIN_PREFIX}{}", asset.name), None),
        None => Err(Error::config(
            arg,
            "no such file, and not a built-in scenario (see `zmp list`)",
        )),
    }
}

/// The text of the scenario file `path`: a directory or a device is refused before it is
/// read (a FIFO is read: `zmp run <(...)`), and text that is not UTF-8 is refused at the
/// line, column and byte offset of its first bad byte. Both are configuration errors.
fn read_text(path: &Path) -> Result<String> {
    let origin = path.display().to_string();
    let m = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    #[cfg(unix)]
    let device = {
        use std::os::unix::fs::FileTypeExt;
        m.file_type().is_char_device() || m.file_type().is_block_device()
    };
    #[cfg(not(unix))]
    let device = false;
    if m.is_dir() || device {
        let what = if m.is_dir() {
            "a directory"
        } else {
            "a device"
        };
        return Err(Error::config(
            origin,
            format!("is {what}, not a scenario file (a TOML file, or a built-in name: `zmp list`)"),
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let text = String::from_utf8_lossy(&bytes[..offset]);
        let mut at = locate(&text, offset, None);
        at.key = key_at(&text, offset);
        Error::Config {
            origin,
            at: Some(at),
            message: format!(
                "not UTF-8: byte {offset} (0x{:02x}) is not valid UTF-8; a scenario is UTF-8 \
                 text",
                bytes.get(offset).copied().unwrap_or_default()
            ),
        }
    })
}

/// Parses scenario text; `origin` names it in errors; relative model paths resolve against
/// `base_dir` (`None`: only `builtin:` models are allowed).
pub fn parse(text: &str, origin: &str, base_dir: Option<PathBuf>) -> Result<Loaded> {
    // Said of the document, not of whichever key happens to come first.
    if DeTable::parse(text).is_ok_and(|root| !root.get_ref().contains_key("scenario")) {
        return Err(Error::Config {
            origin: origin.to_owned(),
            at: Some(Location {
                line: 1,
                column: 1,
                key: None,
            }),
            message: "no `[scenario]` table: a scenario has one, with at least its `name` \
                      (`[scenario]` then `name = \"...\"`)"
                .to_owned(),
        });
    }
    let scenario: Scenario = toml::from_str(text).map_err(|e| Error::Config {
        origin: origin.to_owned(),
        at: e
            .span()
            .map(|s| locate(text, s.start, key_at(text, s.start))),
        message: e.message().trim_end().to_owned(),
    })?;
    let loaded = Loaded {
        scenario,
        text: text.to_owned(),
        base_dir,
        origin: origin.to_owned(),
        has_source: true,
        file: None,
    };
    loaded.figures()?;
    Ok(loaded)
}

impl Loaded {
    /// The same scenario with the other controller, for a side-by-side comparison: the
    /// paper's pure law (eq. 14) if the scenario turns on any addition, otherwise the law
    /// with the estimator (and `F_T` from its model) and the disturbance observer, plus the
    /// posture loop when `K_ref` is constant (a posture loop holds the lean, so it would fight
    /// a scheduled change of `K`). Returns the counterpart and its label.
    pub fn counterpart(&self) -> (Self, &'static str) {
        let mut scenario = self.scenario.clone();
        let sim = &mut scenario.sim;
        let label = if sim.controller.is_paper_law() {
            let constant = matches!(sim.k_ref, zmp_sim::Waveform::Constant { .. });
            let posture = sim.controller.posture;
            sim.controller = sim.controller.with_additions();
            if !constant {
                sim.controller.posture = posture;
            }
            "with the additions"
        } else {
            sim.controller = sim.controller.paper_law();
            "paper's law"
        };
        let counterpart = Self {
            scenario,
            text: String::new(),
            base_dir: self.base_dir.clone(),
            origin: self.origin.clone(),
            has_source: false,
            file: self.file.clone(),
        };
        let text = toml::to_string(&counterpart.scenario).unwrap_or_default();
        (
            Self {
                text,
                ..counterpart
            },
            label,
        )
    }

    /// A scenario built in memory (e.g. converted from a Python dict): errors name keys,
    /// not lines.
    pub fn from_scenario(scenario: Scenario, origin: &str, base_dir: Option<PathBuf>) -> Self {
        let text = toml::to_string(&scenario).unwrap_or_default();
        Self {
            scenario,
            text,
            base_dir,
            origin: origin.to_owned(),
            has_source: false,
            file: None,
        }
    }

    /// The files a run of this scenario reads, which no output of the run may replace
    /// ([`crate::output`]): the scenario file (if it was read from one) and the model file
    /// (unless it is `builtin:`), resolved as [`Self::model`] resolves it.
    pub fn input_files(&self) -> Vec<(&'static str, PathBuf)> {
        let mut out = Vec::new();
        if let Some(file) = &self.file {
            out.push(("scenario file", file.clone()));
        }
        let model = &self.scenario.sim.model;
        if !model
            .to_string_lossy()
            .starts_with(zmp_sim::builtin::PREFIX)
        {
            let path = self
                .base_dir
                .as_deref()
                .map_or_else(|| model.clone(), |base| base.join(model));
            out.push(("model file", path));
        }
        out
    }

    /// The scenario's name in a log's metadata (`source`): its file's name (`taps.toml`,
    /// never the path as typed, so the same run from another directory writes the same
    /// bytes), `builtin:<name>`, `<string>` or `<dict>`.
    pub fn source_name(&self) -> String {
        self.file
            .as_deref()
            .and_then(Path::file_name)
            .map_or_else(|| self.origin.clone(), |n| n.to_string_lossy().into_owned())
    }

    /// The figures to draw: those `[scenario] figures` declares, or the defaults for this
    /// scenario ([`figures::defaults`]). A declared figure the scenario cannot draw, listed
    /// twice, or an empty list is an error naming the entry's line and key.
    pub fn figures(&self) -> Result<Vec<Figure>> {
        let sim = &self.scenario.sim;
        match &self.scenario.scenario.figures {
            None => Ok(figures::defaults(sim)),
            Some(list) => match figures::check(list, sim) {
                Ok(()) => Ok(list.clone()),
                Err((_, why)) if list.is_empty() => Err(self.key_error("scenario.figures", why)),
                Err((i, why)) => Err(self.key_error(&format!("scenario.figures.{i}"), why)),
            },
        }
    }

    /// A configuration error about the dotted key `key` (`sim.controller.gain`), located in
    /// the source text when there is one.
    pub fn key_error(&self, key: &str, message: impl Into<String>) -> Error {
        let at = if self.has_source {
            span_of_key(&self.text, key).map(|start| {
                let mut at = locate(&self.text, start, None);
                at.key = Some(key.to_owned());
                at
            })
        } else {
            None
        };
        let message = message.into();
        Error::Config {
            origin: self.origin.clone(),
            at: at.clone(),
            message: if at.is_some() {
                message
            } else {
                format!("`{key}`: {message}")
            },
        }
    }

    /// Checks that the log of a run on `model` can be written in `encoding` (`None`: the
    /// scenario's `[output] encoding`): in protobuf, every message is derived from the
    /// signal table and the model's joint names, which must be protobuf identifiers. Refused
    /// as a configuration error at `output.encoding`, so `zmp validate` finds it before `zmp
    /// run` would fail to create the log.
    pub fn check_encoding(&self, model: &ResolvedModel, encoding: Option<Encoding>) -> Result<()> {
        if encoding.unwrap_or(self.scenario.output.encoding) != Encoding::Protobuf {
            return Ok(());
        }
        let joints = model.model.joint_names();
        for topic in zmp_sim::signals::topics() {
            let refused = |why: String| {
                self.key_error(
                    "output.encoding",
                    format!("the protobuf log cannot be written for this model: {why}"),
                )
            };
            let schema =
                zmp_sim::signals::schema(topic, &joints).map_err(|e| refused(e.to_string()))?;
            let message = format!(
                "zmp.{}",
                crate::log::proto::type_name(topic.trim_start_matches('/'))
            );
            crate::log::proto::from_json_schema(&message, &schema).map_err(refused)?;
        }
        Ok(())
    }

    /// Resolves and loads `sim.model`: `builtin:<name>`, or a path relative to the
    /// scenario's file.
    pub fn model(&self) -> Result<ResolvedModel> {
        zmp_sim::builtin::resolve(&self.scenario.sim.model, self.base_dir.as_deref())
            .map_err(|e| self.sim_error(e))
    }

    /// Builds the simulation of `model`, of at most `max_steps` physics steps (ticks ×
    /// substeps; [`zmp_sim::DEFAULT_MAX_STEPS`] unless the user raised it), turning a
    /// configuration error into one that names the key and its place in the text.
    pub fn simulation(&self, model: &ResolvedModel, max_steps: u64) -> Result<Simulation> {
        Simulation::from_model_limited(self.scenario.sim.clone(), model.model.clone(), max_steps)
            .map_err(|e| self.sim_error(e))
    }

    /// Maps a simulator error to this library's kinds.
    fn sim_error(&self, e: SimError) -> Error {
        match e {
            SimError::Config { field, reason } => {
                self.key_error(&format!("sim.{}", dotted(&field)), reason)
            }
            SimError::MissingJoint { ref name, .. } => {
                self.key_error(&format!("sim.joints.{name}"), e.to_string())
            }
            SimError::MissingPoint { .. } => self.key_error("sim.disturbances", e.to_string()),
            SimError::Controller(c) => self.key_error(controller_key(&c), e.to_string()),
            SimError::Physics(_) | SimError::PhysicsInvalid { .. } => Error::Simulation {
                origin: self.origin.clone(),
                source: e,
            },
            other => Error::Model {
                origin: self.origin.clone(),
                source: other,
            },
        }
    }
}

/// `disturbances[1].force` → `disturbances.1.force`.
fn dotted(field: &str) -> String {
    field.replace('[', ".").replace(']', "")
}

/// 1-based line and column (in characters) of a byte offset, with an optional key.
fn locate(text: &str, offset: usize, key: Option<String>) -> Location {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    Location { line, column, key }
}

/// The byte offset of the value (or table) of the dotted key `key` in TOML `text`, from the
/// parser's spans; `None` if the key is not written in the text (a default).
/// The scenario key of a setting zmp-core's controller refused (`sim.controller` when the
/// settings have no single key for it).
fn controller_key(e: &zmp_core::ConfigError) -> &'static str {
    use zmp_core::ConfigError as C;
    match e {
        C::Gain => "sim.controller.gain",
        C::Phi1 => "sim.controller.phi1",
        C::SoleMargin => "sim.controller.sole_margin",
        C::TorqueLimit => "sim.controller.torque_limit",
        C::MinNormalForce => "sim.controller.min_normal_force",
        C::Dt => "sim.dt",
        C::Cutoff => "sim.controller.tangential_force.cutoff",
        _ => "sim.controller",
    }
}

fn span_of_key(text: &str, key: &str) -> Option<usize> {
    let root = DeTable::parse(text).ok()?;
    let mut span = root.span();
    let mut node: Option<&DeValue<'_>> = None;
    let mut table = Some(root.get_ref());
    for part in key.split('.') {
        let next = match (table, node) {
            (Some(t), _) => t.get(part),
            (None, Some(DeValue::Array(a))) => part.parse::<usize>().ok().and_then(|i| a.get(i)),
            _ => None,
        };
        let Some(next) = next else {
            // The deepest key that is written is the best place to point at.
            break;
        };
        span = next.span();
        node = Some(next.get_ref());
        table = next.get_ref().as_table();
    }
    (span.start > 0 || key.is_empty()).then_some(span.start)
}

/// The dotted path of the innermost key whose name or value contains byte `offset` (a
/// depth-first search of the whole document: a `[table]` header's span does not cover its
/// entries).
fn key_at(text: &str, offset: usize) -> Option<String> {
    /// A child of a table or array: its key, the key's span (tables only), its value.
    type Child<'a, 'i> = (
        String,
        Option<std::ops::Range<usize>>,
        &'a toml::Spanned<DeValue<'i>>,
    );
    fn walk(value: &DeValue<'_>, offset: usize, path: &mut Vec<String>, best: &mut Vec<String>) {
        let children: Vec<Child<'_, '_>> = match value {
            DeValue::Table(t) => t
                .iter()
                .map(|(k, v)| (k.get_ref().to_string(), Some(k.span()), v))
                .collect(),
            DeValue::Array(a) => a
                .iter()
                .enumerate()
                .map(|(i, v)| (i.to_string(), None, v))
                .collect(),
            _ => return,
        };
        for (k, key_span, v) in children {
            path.push(k);
            let hit = key_span.is_some_and(|s| s.contains(&offset)) || v.span().contains(&offset);
            if hit && path.len() > best.len() {
                best.clone_from(path);
            }
            walk(v.get_ref(), offset, path, best);
            path.pop();
        }
    }
    let (root, _) = DeTable::parse_recoverable(text);
    let root = DeValue::Table(root.into_inner());
    let (mut path, mut best) = (Vec::new(), Vec::new());
    walk(&root, offset, &mut path, &mut best);
    (!best.is_empty()).then(|| best.join("."))
}
