//! Every file zmp writes, from every front end (the CLI's `run -o`, `--plots`, `sweep -o`,
//! `--plot`, `recover`, `plot`; Python's `run_scenario(..., mcap=)`), goes through this
//! module, so that nothing is lost and no two writers splice one file:
//!
//! - **Written beside, renamed when complete.** A file is written to a temporary name in the
//!   target's directory, unique to the process (`<target>.<pid>.partial`, see
//!   [`temp_path`]), synced to the disk, and renamed onto the target ([`Pending`]): a rename
//!   within one directory is atomic on POSIX filesystems, so the target holds the earlier
//!   file or the new one, never half of one. A failed write removes its temporary file; a
//!   process killed with SIGKILL leaves it (a log's can be rewritten as a finished log by
//!   [`crate::recover()`]), and no later writer touches it: each has its own name.
//! - **Locked while written.** An advisory lock ([`lock`], `flock` on `<target>.lock`) is held
//!   from the checks to the rename: a second writer of the same target is refused at once
//!   with an error naming the first one's process, instead of splicing one file out of two.
//! - **Never over an input, another output, or what zmp did not make** ([`Rules`],
//!   [`check_file`]): the target is refused if it is an input of the run (compared by device
//!   and inode, so a symlink or a hard link to the scenario counts), the same path as (or a
//!   path under, or over) another output of the same command, something other than a regular
//!   file, or under a path that is a file. An existing target is replaced only if the caller
//!   asks (`--force`, `overwrite=True`), and even then only if it is a finished file of the
//!   same kind ([`FileKind`]: a finished MCAP log over a log, never over a scenario or a
//!   half-written log). A plot directory gets the same rules per file ([`write_dir`]), and
//!   zmp writes only into a new or empty directory or one it made.
//!
//! A test (and only a test) may kill a writer at one of its [`STAGES`] by setting
//! [`KILL_AT`] in its environment, to check that a kill at any point loses nothing.

mod dir;
mod kind;
pub mod lock;
mod pending;

use std::path::{Component, Path, PathBuf};

use crate::error::{Error, Result};

pub use dir::{MARKER, check_dir, write_dir};
pub use kind::FileKind;
pub use pending::{Finished, KILL_AT, Pending, STAGES, write_file};

/// The rules a target is checked against.
#[derive(Clone, Copy, Debug)]
pub struct Rules<'a> {
    /// The files the command reads (`what`, path): the scenario, the model, an input log.
    pub inputs: &'a [(&'a str, PathBuf)],
    /// The command's other outputs (`what`, path): the log beside its plot directory, the
    /// CSV beside its map.
    pub others: &'a [(&'a str, PathBuf)],
    /// Whether an existing finished file of the same kind may be replaced.
    pub replace: bool,
    /// How the user asks for `replace`, for the messages: `--force`, `overwrite=True`.
    pub flag: &'a str,
}

impl<'a> Rules<'a> {
    /// Rules with no other output, `replace` asked with `--force`.
    pub fn cli(inputs: &'a [(&'a str, PathBuf)], replace: bool) -> Self {
        Self {
            inputs,
            others: &[],
            replace,
            flag: "--force",
        }
    }

    /// The same rules with `others` as the command's other outputs.
    pub fn with_others(self, others: &'a [(&'a str, PathBuf)]) -> Self {
        Self { others, ..self }
    }
}

/// The temporary file or directory `target` is written to by the process `pid` (the `n`-th
/// free name: `n = 0` is `<name>.<pid>.partial`, then `<name>.<pid>-<n>.partial`), with
/// `suffix` after it (an image's extension, by which its encoder picks the format).
pub fn temp_path(target: &Path, pid: u32, n: u32, suffix: &str) -> PathBuf {
    let mut name = target.file_name().unwrap_or_default().to_os_string();
    match n {
        0 => name.push(format!(".{pid}.partial{suffix}")),
        n => name.push(format!(".{pid}-{n}.partial{suffix}")),
    }
    target.with_file_name(name)
}

/// A safe file name from a name of anything (a scenario's `name`, which the user writes):
/// ASCII letters, digits, `-` and `_` are kept, every other run of characters (`/`, `.`,
/// spaces, non-ASCII) becomes one `_`, leading and trailing `_` are dropped, at most 100
/// characters; `fallback` if nothing is left. `../../x` → `x`, `momentum-zero` unchanged.
pub fn safe_file_name(name: &str, fallback: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
            out.push(c);
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    let out: String = out.trim_matches('_').chars().take(100).collect();
    if out.is_empty() {
        fallback.to_owned()
    } else {
        out
    }
}

/// Whether `a` and `b` name one existing file (same device and inode on Unix, so links to
/// one file count; the same canonical path elsewhere).
pub(crate) fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (std::fs::metadata(a), std::fs::metadata(b)) {
            (Ok(ma), Ok(mb)) => (ma.dev(), ma.ino()) == (mb.dev(), mb.ino()),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        match (a.canonicalize(), b.canonicalize()) {
            (Ok(ca), Ok(cb)) => ca == cb,
            _ => false,
        }
    }
}

/// Where `path` is, whether it exists or not: absolute, `.` and `..` resolved, and its
/// longest existing ancestor canonicalized (symlinks resolved), so that `out/x.mcap`,
/// `./out/../out/x.mcap` and the same path through a symlinked directory compare equal.
pub(crate) fn place(path: &Path) -> PathBuf {
    let absolute =
        std::env::current_dir().map_or_else(|_| path.to_path_buf(), |cwd| cwd.join(path));
    let mut lexical = PathBuf::new();
    for c in absolute.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                lexical.pop();
            }
            other => lexical.push(other),
        }
    }
    let mut rest = Vec::new();
    let mut head = lexical.as_path();
    loop {
        if let Ok(canonical) = head.canonicalize() {
            return rest.iter().rev().fold(canonical, |p, c| p.join(c));
        }
        match (head.parent(), head.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                head = parent;
            }
            _ => return lexical,
        }
    }
}

/// What kind of thing is at `path`, for an error message.
pub(crate) fn kind_of(m: &std::fs::Metadata) -> &'static str {
    let t = m.file_type();
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else if t.is_file() {
        "a file"
    } else {
        "not a regular file"
    }
}

pub(crate) fn refuse(path: &Path, message: impl Into<String>) -> Error {
    Error::config(path.display().to_string(), message)
}

/// Refuses `target` if a path it would be written under is a file (`-o notes.txt/x.mcap`):
/// the nearest existing ancestor must be a directory.
pub(crate) fn check_parents(target: &Path) -> Result<()> {
    for ancestor in target.ancestors().skip(1) {
        if ancestor.as_os_str().is_empty() {
            return Ok(());
        }
        if let Ok(m) = std::fs::metadata(ancestor) {
            if m.is_dir() {
                return Ok(());
            }
            return Err(refuse(
                ancestor,
                format!(
                    "is {}, not a directory: {} cannot be written under it",
                    kind_of(&m),
                    target.display()
                ),
            ));
        }
    }
    Ok(())
}

/// Refuses `target` if it is one of `rules.inputs`, or the same path as, under or over one
/// of `rules.others`.
pub(crate) fn check_inputs_and_others(target: &Path, rules: &Rules<'_>) -> Result<()> {
    for (what, input) in rules.inputs {
        if same_file(target, input) {
            return Err(refuse(
                target,
                format!(
                    "is the {what} of this run ({}): refusing to write over it",
                    input.display()
                ),
            ));
        }
    }
    let here = place(target);
    for (what, other) in rules.others {
        let there = place(other);
        let relation = if here == there {
            "is also"
        } else if here.starts_with(&there) {
            "is inside"
        } else if there.starts_with(&here) {
            "holds"
        } else {
            continue;
        };
        return Err(refuse(
            target,
            format!(
                "{relation} the {what} of this command ({}): each output needs a place of \
                 its own",
                other.display()
            ),
        ));
    }
    Ok(())
}

/// Checks that the file `target` of kind `kind` may be written under `rules`, before anything
/// is written: it is no input and no other output, no path above it is a file, it is a
/// regular file if it exists, and an existing one is replaced only with `rules.replace` and
/// only if it is a finished file of `kind`.
pub fn check_file(target: &Path, kind: FileKind, rules: &Rules<'_>) -> Result<()> {
    check_inputs_and_others(target, rules)?;
    check_parents(target)?;
    let Ok(m) = std::fs::metadata(target) else {
        return Ok(());
    };
    if !m.is_file() {
        return Err(refuse(
            target,
            format!(
                "is {}, not a regular file: an output is written to a regular file",
                kind_of(&m)
            ),
        ));
    }
    if !rules.replace {
        return Err(refuse(
            target,
            format!(
                "already exists: refusing to replace it ({} replaces a finished {})",
                rules.flag,
                kind.name()
            ),
        ));
    }
    match kind.is_finished(target) {
        Ok(true) => Ok(()),
        Ok(false) => Err(refuse(
            target,
            format!(
                "is not a finished {} ({}): {} replaces only a finished {}, so that it cannot \
                 destroy another file or a run's unfinished output",
                kind.name(),
                kind.finished_means(),
                rules.flag,
                kind.name()
            ),
        )),
        Err(e) => Err(Error::io(target, e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_become_safe_file_names() {
        assert_eq!(safe_file_name("momentum-zero", "x"), "momentum-zero");
        assert_eq!(safe_file_name("../../x", "s"), "x");
        assert_eq!(safe_file_name("/etc/passwd", "s"), "etc_passwd");
        assert_eq!(safe_file_name("a b.c", "s"), "a_b_c");
        assert_eq!(safe_file_name("..", "scenario"), "scenario");
        assert_eq!(safe_file_name(&"y".repeat(300), "s").len(), 100);
    }

    #[test]
    fn temporary_names_are_beside_the_target_and_per_process() {
        let t = Path::new("out/x.mcap");
        assert_eq!(temp_path(t, 42, 0, ""), Path::new("out/x.mcap.42.partial"));
        assert_eq!(
            temp_path(t, 42, 2, ".svg"),
            Path::new("out/x.mcap.42-2.partial.svg")
        );
        assert_ne!(temp_path(t, 42, 0, ""), temp_path(t, 43, 0, ""));
    }

    #[test]
    fn an_output_is_refused_over_an_input_an_existing_file_or_a_device() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("s.toml");
        std::fs::write(&input, "x").unwrap();
        let link = dir.path().join("link.toml");
        std::fs::hard_link(&input, &link).unwrap();
        let inputs = [("scenario file", input.clone())];
        let rules = Rules::cli(&inputs, true);
        let e = check_file(&link, FileKind::Mcap, &rules).unwrap_err();
        assert!(
            e.to_string().contains("is the scenario file of this run"),
            "{e}"
        );
        let keep = Rules::cli(&inputs, false);
        assert!(check_file(&dir.path().join("other"), FileKind::Mcap, &keep).is_ok());
        std::fs::write(dir.path().join("old.mcap"), "old").unwrap();
        let e = check_file(&dir.path().join("old.mcap"), FileKind::Mcap, &keep).unwrap_err();
        assert!(e.to_string().contains("already exists"), "{e}");
        let e = check_file(&dir.path().join("old.mcap"), FileKind::Mcap, &rules).unwrap_err();
        assert!(e.to_string().contains("is not a finished MCAP log"), "{e}");
        let e = check_file(dir.path(), FileKind::Mcap, &rules).unwrap_err();
        assert!(
            e.to_string().contains("is a directory, not a regular file"),
            "{e}"
        );
        let e = check_file(&input.join("x.mcap"), FileKind::Mcap, &rules).unwrap_err();
        assert!(e.to_string().contains("is a file, not a directory"), "{e}");
    }

    #[test]
    fn an_output_is_refused_over_another_output_of_the_command() {
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("out.svg");
        let others = [("--plot map", dir.path().join("./sub/../out.svg"))];
        let rules = Rules::cli(&[], true).with_others(&others);
        let e = check_file(&csv, FileKind::Csv, &rules).unwrap_err();
        assert!(e.to_string().contains("is also the --plot map"), "{e}");
        let plots = [("log", dir.path().join("p/x.mcap"))];
        let rules = Rules::cli(&[], true).with_others(&plots);
        let e = check_dir(&dir.path().join("p"), &rules).unwrap_err();
        assert!(
            e.to_string().contains("holds the log of this command"),
            "{e}"
        );
    }
}
