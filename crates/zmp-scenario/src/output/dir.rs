//! A directory of files (the plots): written into a temporary directory of this process
//! beside it, then each file renamed into the directory under the rules of one file.
//!
//! zmp writes only into a directory that does not exist, an empty one, or one it made: a
//! directory it made holds [`MARKER`]. Into one of its own it replaces (with `replace`) only
//! finished figures of the same names, and nothing else in it is touched; a temporary
//! directory another process left (`DIR.<pid>.partial/`, a killed run's plots) is never
//! touched either.

use std::path::{Path, PathBuf};

use super::lock::Lock;
use super::pending::{make_temp, stage, sync_dir_of};
use super::{FileKind, Rules, check_file, check_inputs_and_others, check_parents, kind_of, refuse};
use crate::error::{Error, Result};

/// The file that marks a directory zmp made for plots.
pub const MARKER: &str = ".zmp-plots";

/// What [`MARKER`] says to whoever opens it.
const MARKER_TEXT: &str = "This directory holds plots written by zmp: `--force` may replace \
                           its figures of the same names, and nothing else in it.\n";

/// Checks that the directory `dir` may receive new files under `rules`, before anything is
/// written: it is no input, no other output and not under a file; if it exists it is a
/// directory, and a non-empty one is one zmp made, written into only with `rules.replace`.
pub fn check_dir(dir: &Path, rules: &Rules<'_>) -> Result<()> {
    check_inputs_and_others(dir, rules)?;
    check_parents(dir)?;
    let m = match std::fs::metadata(dir) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(Error::io(dir, e)),
    };
    if !m.is_dir() {
        return Err(refuse(dir, format!("is {}, not a directory", kind_of(&m))));
    }
    let mut entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    if entries.next().is_none() {
        return Ok(());
    }
    if !dir.join(MARKER).is_file() {
        return Err(refuse(
            dir,
            format!(
                "is a directory zmp did not make (it has no `{MARKER}`) and is not empty: \
                 refusing to write plots into it, even with {} (zmp writes plots into a new or \
                 empty directory, or one it made)",
                rules.flag
            ),
        ));
    }
    if !rules.replace {
        return Err(refuse(
            dir,
            format!(
                "already holds plots: refusing to replace them ({} replaces the finished \
                 figures of the same names and nothing else)",
                rules.flag
            ),
        ));
    }
    Ok(())
}

/// Writes files into `dir`: `fill` writes them into a temporary directory of this process
/// beside `dir` and returns the paths it wrote; then each file is checked as one output
/// ([`check_file`]: a figure replaces only a finished figure of its kind, never an input),
/// all before any is moved, and renamed into `dir`, which gets [`MARKER`]. Returns the
/// paths in `dir`. `dir` is locked throughout.
pub fn write_dir<E: From<Error>>(
    dir: &Path,
    rules: &Rules<'_>,
    fill: impl FnOnce(&Path) -> std::result::Result<Vec<PathBuf>, E>,
) -> std::result::Result<Vec<PathBuf>, E> {
    check_dir(dir, rules)?;
    if let Some(parent) = dir.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
    }
    let _lock = Lock::acquire(dir)?;
    stage("locked");
    check_dir(dir, rules)?;
    let temp = make_temp(dir, "", |p| std::fs::create_dir(p))?;
    stage("created");
    let result = fill(&temp).and_then(|files| Ok(move_into(dir, &temp, rules, &files)?));
    // The temporary directory is this process's own: what is left in it goes with it.
    let _ = std::fs::remove_dir_all(&temp);
    result
}

/// Moves every file of `temp` into `dir` (see [`write_dir`]); returns `files` in `dir`.
fn move_into(
    dir: &Path,
    temp: &Path,
    rules: &Rules<'_>,
    files: &[PathBuf],
) -> Result<Vec<PathBuf>> {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(temp).map_err(|e| Error::io(temp, e))? {
        names.push(entry.map_err(|e| Error::io(temp, e))?.file_name());
    }
    names.sort();
    for name in &names {
        let target = dir.join(name);
        let Some(kind) = FileKind::of_image(&target) else {
            return Err(refuse(
                &target,
                "is not a figure (.svg or .png): not written",
            ));
        };
        check_file(&target, kind, rules)?;
    }
    stage("written");
    for name in &names {
        std::fs::File::open(temp.join(name))
            .and_then(|f| f.sync_all())
            .map_err(|e| Error::io(temp.join(name), e))?;
    }
    stage("synced");
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let marker = dir.join(MARKER);
    if !marker.exists() {
        std::fs::write(&marker, MARKER_TEXT).map_err(|e| Error::io(&marker, e))?;
    }
    for name in names {
        let target = dir.join(&name);
        std::fs::rename(temp.join(&name), &target).map_err(|e| Error::io(&target, e))?;
    }
    stage("renamed");
    sync_dir_of(&marker);
    Ok(files
        .iter()
        .map(|f| dir.join(f.file_name().unwrap_or_default()))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    const SVG: &str = "<svg>\n</svg>\n";

    fn fill(tmp: &Path) -> Result<Vec<PathBuf>> {
        let f = tmp.join("fig.svg");
        std::fs::write(&f, SVG).map_err(|e| Error::io(&f, e))?;
        Ok(vec![f])
    }

    #[test]
    fn a_directory_zmp_did_not_make_is_refused_and_its_own_is_replaced_with_force() {
        let root = tempfile::tempdir().unwrap();
        let mine = root.path().join("mine");
        std::fs::create_dir(&mine).unwrap();
        std::fs::write(mine.join("notes.txt"), "mine").unwrap();
        let force = Rules::cli(&[], true);
        let e = write_dir(&mine, &force, fill).unwrap_err().to_string();
        assert!(e.contains("is a directory zmp did not make"), "{e}");
        assert_eq!(std::fs::read_dir(&mine).unwrap().count(), 1);

        let plots = root.path().join("plots");
        let written = write_dir(&plots, &Rules::cli(&[], false), fill).unwrap();
        assert_eq!(written, vec![plots.join("fig.svg")]);
        assert!(plots.join(MARKER).is_file());
        let e = write_dir(&plots, &Rules::cli(&[], false), fill).unwrap_err();
        assert!(e.to_string().contains("already holds plots"), "{e}");
        std::fs::write(plots.join("notes.txt"), "kept").unwrap();
        write_dir(&plots, &force, fill).unwrap();
        assert_eq!(
            std::fs::read_to_string(plots.join("notes.txt")).unwrap(),
            "kept"
        );
        // A figure the user replaced by something else is not a finished figure: kept.
        std::fs::write(plots.join("fig.svg"), "my own notes").unwrap();
        let e = write_dir(&plots, &force, fill).unwrap_err().to_string();
        assert!(e.contains("is not a finished SVG figure"), "{e}");
        assert_eq!(
            std::fs::read_to_string(plots.join("fig.svg")).unwrap(),
            "my own notes"
        );
    }

    #[test]
    fn another_process_s_temporary_directory_is_never_touched() {
        let root = tempfile::tempdir().unwrap();
        let plots = root.path().join("p");
        let theirs = root.path().join("p.partial");
        std::fs::create_dir(&theirs).unwrap();
        std::fs::write(theirs.join("half.svg"), "<svg>").unwrap();
        write_dir(&plots, &Rules::cli(&[], true), fill).unwrap();
        assert_eq!(
            std::fs::read_to_string(theirs.join("half.svg")).unwrap(),
            "<svg>"
        );
        let left: Vec<_> = std::fs::read_dir(root.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left.len(), 2, "p and p.partial only: {left:?}");
    }
}
