//! The robot models compiled into the simulator (`models/*.urdf` of this crate, linked from
//! the workspace's top-level `models/`), and the resolution of a model reference: a
//! built-in name `builtin:<name>`, or a URDF path relative to a base directory (the folder
//! of the scenario that names it).

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use crate::SimError;
use crate::model::RobotModel;

/// The prefix of a built-in model reference.
pub const PREFIX: &str = "builtin:";

/// A text file compiled into a library: a built-in model here, a built-in scenario in
/// zmp-scenario.
#[derive(Clone, Copy, Debug)]
pub struct Embedded {
    /// The name it is referred to by (`leg` in `builtin:leg`).
    pub name: &'static str,
    /// Its file name in the source tree (`leg.urdf`).
    pub file_name: &'static str,
    /// Its text.
    pub text: &'static str,
}

/// `Embedded { name, file_name: "<name>.<ext>", text }` of the file `<dir>/<name>.<ext>`,
/// relative to the source file that expands it.
#[macro_export]
macro_rules! embed {
    ($dir:literal, $name:literal, $ext:literal) => {
        $crate::builtin::Embedded {
            name: $name,
            file_name: concat!($name, ".", $ext),
            text: include_str!(concat!($dir, "/", $name, ".", $ext)),
        }
    };
}

/// The built-in models: the paper's desktop leg (Fig. 8), a 3-joint leg (ankle, knee, hip),
/// the pendulum rig (Fig. 3) and the planar desktop biped. The biped loads as a
/// [`crate::model::BipedModel`]; a scenario on it is refused with a model error (it is not
/// simulated yet: [`RobotModel`] says so).
pub const MODELS: &[Embedded] = &[
    embed!("../models", "leg", "urdf"),
    embed!("../models", "leg3", "urdf"),
    embed!("../models", "pendulum", "urdf"),
    embed!("../models", "biped", "urdf"),
];

/// The built-in model of `builtin:<name>`, if `reference` is one.
pub fn find(reference: &str) -> Option<&'static Embedded> {
    let name = reference.strip_prefix(PREFIX)?;
    MODELS.iter().find(|m| m.name == name)
}

/// Every built-in reference, comma-separated (for messages).
pub fn names() -> String {
    MODELS
        .iter()
        .map(|m| format!("{PREFIX}{}", m.name))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A model with the text it was loaded from and how to name it.
#[derive(Clone, Debug)]
pub struct ResolvedModel {
    /// The model.
    pub model: RobotModel,
    /// The URDF text (for attaching to logs).
    pub urdf: Cow<'static, str>,
    /// The URDF's file name (`leg.urdf`).
    pub file_name: String,
    /// The reference as written (`builtin:leg`, or the path relative to the base): never
    /// made absolute, so it names the model the same way on every machine.
    pub reference: String,
}

/// Resolves `reference` (see [`read`]) and loads it as a [`RobotModel`].
pub fn resolve(reference: &Path, base: Option<&Path>) -> Result<ResolvedModel, SimError> {
    let text = read(reference, base)?;
    Ok(ResolvedModel {
        model: RobotModel::from_urdf_str(&text.urdf, reference)?,
        urdf: text.urdf,
        file_name: text.file_name,
        reference: text.reference,
    })
}

/// The URDF text of a model reference, not yet parsed.
#[derive(Clone, Debug)]
pub struct ModelText {
    /// The URDF text.
    pub urdf: Cow<'static, str>,
    /// The URDF's file name (`leg.urdf`).
    pub file_name: String,
    /// The reference as written (see [`ResolvedModel::reference`]).
    pub reference: String,
}

/// The text of `reference`: `builtin:<name>`, an absolute path, or a path relative to
/// `base` (`None`: only built-in models and absolute paths are allowed).
pub fn read(reference: &Path, base: Option<&Path>) -> Result<ModelText, SimError> {
    let text = reference.to_string_lossy();
    if text.starts_with(PREFIX) {
        let m = find(&text).ok_or_else(|| SimError::Config {
            field: "model".into(),
            reason: format!("is not a built-in model (there are: {})", names()),
        })?;
        return Ok(ModelText {
            urdf: Cow::Borrowed(m.text),
            file_name: m.file_name.to_owned(),
            reference: text.into_owned(),
        });
    }
    let path: PathBuf = match base {
        _ if reference.is_absolute() => reference.to_path_buf(),
        Some(base) => base.join(reference),
        None => {
            return Err(SimError::Config {
                field: "model".into(),
                reason: format!(
                    "`{text}` is a relative path with nothing to resolve it against: use a \
                     built-in model ({}) or an absolute path",
                    names()
                ),
            });
        }
    };
    let urdf = read_model_file(&path)?;
    Ok(ModelText {
        urdf: Cow::Owned(urdf),
        file_name: reference
            .file_name()
            .map_or("model.urdf".into(), |n| n.to_string_lossy().into_owned()),
        reference: text.into_owned(),
    })
}

/// The text of the URDF file at `path`: a regular file (a directory, a FIFO or a device such
/// as `/dev/zero` is refused before it is opened, so nothing blocks or reads without end) of
/// at most [`crate::model::MAX_BYTES`] (at most that many bytes plus one are read, whatever
/// the file grows to meanwhile).
fn read_model_file(path: &Path) -> Result<String, SimError> {
    use std::io::Read;
    let limit = crate::model::MAX_BYTES;
    let problem = |problem: String| SimError::ModelFile {
        path: path.to_path_buf(),
        problem,
    };
    let io_error = |e: std::io::Error| SimError::Urdf {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let meta = match std::fs::metadata(path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(SimError::ModelNotFound {
                path: path.to_path_buf(),
            });
        }
        Err(e) => return Err(io_error(e)),
    };
    if !meta.is_file() {
        return Err(problem(format!(
            "not a regular file ({})",
            file_kind(meta.file_type())
        )));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(limit as u64 + 1).read_to_end(&mut bytes))
        .map_err(io_error)?;
    if bytes.len() > limit {
        return Err(problem(format!(
            "larger than the limit of {limit} bytes ({} MiB) for a URDF",
            limit >> 20
        )));
    }
    String::from_utf8(bytes).map_err(|e| SimError::Urdf {
        path: path.to_path_buf(),
        message: format!("not UTF-8 text: {e}"),
    })
}

/// What a file that is not a regular file is, for messages.
fn file_kind(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else {
        "of an unknown kind"
    }
}
