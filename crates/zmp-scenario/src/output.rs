//! Writing output files without losing anything: an output never goes over an input of the
//! run (compared by device and inode, so a symlink or a hard link to the scenario counts),
//! never over something that is not a regular file (`/dev/full`, a directory), and never
//! over an earlier output unless the caller asks (`replace`, the CLI's `--force`).
//!
//! A file is written to `<target>.partial` in the target's directory and renamed onto the
//! target only when it is complete ([`commit`]): a rename within one directory is atomic on
//! POSIX filesystems, so the target holds either the earlier file or the new one, never half
//! of one. A failed write removes the partial file ([`discard`]); a process killed with
//! SIGKILL leaves it (a log's partial file can be rewritten as a finished log by
//! [`crate::recover()`]), and a later write refuses to replace it unless asked.

use std::fs::{File, OpenOptions};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The suffix of the file a target is written to before it is renamed onto the target.
pub const PARTIAL_SUFFIX: &str = ".partial";

/// `<target>.partial`, in the target's directory.
pub fn partial_path(target: &Path) -> PathBuf {
    let mut name = target.file_name().unwrap_or_default().to_os_string();
    name.push(PARTIAL_SUFFIX);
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
fn same_file(a: &Path, b: &Path) -> bool {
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

/// What kind of thing is at `path`, for an error message.
fn kind_of(m: &std::fs::Metadata) -> &'static str {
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
    } else {
        "not a regular file"
    }
}

fn refuse(path: &Path, message: impl Into<String>) -> Error {
    Error::config(path.display().to_string(), message)
}

/// Checks that `target` may be written: it is none of `inputs` (`what` says which input in
/// the error), it is a regular file if it exists, and it (and its partial file) does not
/// exist unless `replace`. Creates the target's directory. Nothing is written.
pub fn check(target: &Path, inputs: &[(&str, PathBuf)], replace: bool) -> Result<()> {
    let partial = partial_path(target);
    for (what, input) in inputs {
        for path in [target, partial.as_path()] {
            if same_file(path, input) {
                return Err(refuse(
                    path,
                    format!(
                        "is the {what} of this run ({}): refusing to write over it",
                        input.display()
                    ),
                ));
            }
        }
    }
    if let Ok(m) = std::fs::metadata(target) {
        if !m.is_file() {
            return Err(refuse(
                target,
                format!(
                    "is {}, not a regular file: an output is written to a regular file",
                    kind_of(&m)
                ),
            ));
        }
        if !replace {
            return Err(refuse(
                target,
                "already exists: refusing to replace it (--force replaces it)",
            ));
        }
    }
    if std::fs::symlink_metadata(&partial).is_ok() && !replace {
        return Err(refuse(
            &partial,
            "already exists: another zmp is writing it, or one was killed (`zmp recover` \
             rewrites a killed run's log as a finished one); refusing to replace it (--force \
             replaces it)",
        ));
    }
    if let Some(dir) = target.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    Ok(())
}

/// Creates `<target>.partial` for writing (after [`check`]); an existing partial file is
/// replaced only if `replace`.
pub fn create_partial(target: &Path, replace: bool) -> Result<(PathBuf, File)> {
    let partial = partial_path(target);
    let mut options = OpenOptions::new();
    options.write(true).read(true);
    if replace {
        options.create(true).truncate(true);
    } else {
        options.create_new(true);
    }
    let file = options.open(&partial).map_err(|e| Error::io(&partial, e))?;
    Ok((partial, file))
}

/// Moves the complete `partial` onto `target`: its data is synced to the disk first, so a
/// crash after the rename cannot leave a target with missing data.
pub fn commit(partial: &Path, target: &Path) -> Result<()> {
    File::open(partial)
        .and_then(|f| f.sync_all())
        .map_err(|e| Error::io(partial, e))?;
    std::fs::rename(partial, target).map_err(|e| Error::io(target, e))
}

/// Removes a partial file that will not be committed (a failed write). Best effort: the
/// error being reported is the write's, not this one's.
pub fn discard(partial: &Path) {
    let _ = std::fs::remove_file(partial);
}

/// Writes `target` through its partial file: `fill` writes the contents; on success the file
/// is committed, on failure discarded.
pub fn write_file<E: From<Error>>(
    target: &Path,
    inputs: &[(&str, PathBuf)],
    replace: bool,
    fill: impl FnOnce(&mut File) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    check(target, inputs, replace)?;
    let (partial, mut file) = create_partial(target, replace)?;
    let filled = fill(&mut file).and_then(|()| {
        drop(file);
        commit(&partial, target).map_err(E::from)
    });
    if filled.is_err() {
        discard(&partial);
    }
    filled
}

/// Checks that the directory `dir` may receive new files: it is a directory if it exists,
/// and an existing, non-empty one only if `replace`.
pub fn check_dir(dir: &Path, replace: bool) -> Result<()> {
    match std::fs::metadata(dir) {
        Ok(m) if !m.is_dir() => Err(refuse(dir, format!("is {}, not a directory", kind_of(&m)))),
        Ok(_) => {
            let mut entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
            if entries.next().is_some() && !replace {
                Err(refuse(
                    dir,
                    "is not empty: refusing to write plots into it (--force replaces the \
                     plot files of the same names and nothing else)",
                ))
            } else {
                Ok(())
            }
        }
        Err(_) => Ok(()),
    }
}

/// Writes files into `dir` through `<dir>.partial`: `fill` writes them into the partial
/// directory; then every file it wrote is renamed into `dir`, replacing only files of the
/// same names (refused over any of `inputs`, checked before any is moved). Returns the paths
/// `fill` returned, in `dir`.
pub fn write_dir<E: From<Error>>(
    dir: &Path,
    inputs: &[(&str, PathBuf)],
    replace: bool,
    fill: impl FnOnce(&Path) -> std::result::Result<Vec<PathBuf>, E>,
) -> std::result::Result<Vec<PathBuf>, E> {
    check_dir(dir, replace)?;
    let partial = partial_path(dir);
    if std::fs::symlink_metadata(&partial).is_ok() {
        if !replace {
            return Err(refuse(
                &partial,
                "already exists: another zmp is writing it, or one was killed; refusing to \
                 replace it (--force replaces it)",
            )
            .into());
        }
        std::fs::remove_dir_all(&partial).map_err(|e| Error::io(&partial, e))?;
    }
    std::fs::create_dir_all(&partial).map_err(|e| Error::io(&partial, e))?;
    let result = fill(&partial).and_then(|files| {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        let written = std::fs::read_dir(&partial).map_err(|e| Error::io(&partial, e))?;
        let mut names = Vec::new();
        for entry in written {
            names.push(entry.map_err(|e| Error::io(&partial, e))?.file_name());
        }
        for name in &names {
            check(&dir.join(name), inputs, true)?;
        }
        for name in names {
            let target = dir.join(&name);
            std::fs::rename(partial.join(&name), &target).map_err(|e| Error::io(&target, e))?;
        }
        Ok(files
            .iter()
            .map(|f| dir.join(f.file_name().unwrap_or_default()))
            .collect())
    });
    let _ = std::fs::remove_dir_all(&partial);
    result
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
    fn an_output_is_refused_over_an_input_an_existing_file_or_a_device() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("s.toml");
        std::fs::write(&input, "x").unwrap();
        let link = dir.path().join("link.toml");
        std::fs::hard_link(&input, &link).unwrap();
        let inputs = [("scenario file", input.clone())];
        let e = check(&link, &inputs, true).unwrap_err().to_string();
        assert!(e.contains("is the scenario file of this run"), "{e}");
        let e = check(&dir.path().join("other"), &inputs, false);
        assert!(e.is_ok());
        std::fs::write(dir.path().join("old.mcap"), "old").unwrap();
        let e = check(&dir.path().join("old.mcap"), &inputs, false).unwrap_err();
        assert!(e.to_string().contains("already exists"), "{e}");
        assert!(check(&dir.path().join("old.mcap"), &inputs, true).is_ok());
        let e = check(dir.path(), &inputs, true).unwrap_err().to_string();
        assert!(e.contains("is a directory, not a regular file"), "{e}");
    }

    #[test]
    fn a_failed_write_keeps_the_earlier_file_and_leaves_no_partial() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("rows.csv");
        std::fs::write(&target, "earlier").unwrap();
        let r: Result<()> = write_file(&target, &[], true, |f| {
            use std::io::Write;
            f.write_all(b"half").map_err(|e| Error::io("x", e))?;
            Err(Error::config("x", "failed"))
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "earlier");
        assert!(!partial_path(&target).exists());
        let r: Result<()> = write_file(&target, &[], true, |f| {
            use std::io::Write;
            f.write_all(b"new").map_err(|e| Error::io("x", e))
        });
        assert!(r.is_ok());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
    }
}
