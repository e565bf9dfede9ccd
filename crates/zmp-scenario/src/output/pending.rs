//! One file being written: locked, checked, written to its own temporary name, synced and
//! renamed onto its target ([`Pending`]).
//!
//! Its stages, in order, are the names of [`STAGES`]. A kill at any of them leaves the target
//! as it was before (`locked`, `created`, `written`, `synced`: the earlier file or nothing,
//! plus at most the writer's own temporary file and a lock file that locks nothing) or the
//! new file whole (`renamed`); never half a file, never two runs spliced.

use std::fs::{File, OpenOptions};
use std::path::{Path, PathBuf};

use super::lock::Lock;
use super::{FileKind, Rules, check_file, temp_path};
use crate::error::{Error, Result};

/// The environment variable that makes a writer kill itself (SIGKILL) on reaching the stage
/// it names, one of [`STAGES`]: for the tests that check a kill loses nothing.
pub const KILL_AT: &str = "ZMP_TEST_KILL_AT";

/// A writer's stages: the lock taken (`locked`), the temporary file made (`created`), its
/// contents written (`written`), synced to the disk (`synced`), renamed onto the target
/// (`renamed`, the lock not yet released).
pub const STAGES: [&str; 5] = ["locked", "created", "written", "synced", "renamed"];

/// Kills this process if [`KILL_AT`] names `stage`.
pub(crate) fn stage(stage: &str) {
    if std::env::var_os(KILL_AT).is_some_and(|v| v == stage) {
        #[cfg(unix)]
        {
            let _ = rustix::process::kill_process(
                rustix::process::getpid(),
                rustix::process::Signal::KILL,
            );
        }
        std::process::abort();
    }
}

/// The temporary name of this process for `target` that no file has yet: made (empty) by
/// `make`, which fails with `AlreadyExists` if the name is taken (a killed earlier process
/// of the same id left it; it is kept, never reused).
pub(crate) fn make_temp(
    target: &Path,
    suffix: &str,
    make: impl Fn(&Path) -> std::io::Result<()>,
) -> Result<PathBuf> {
    for n in 0..1000 {
        let temp = temp_path(target, std::process::id(), n, suffix);
        match make(&temp) {
            Ok(()) => return Ok(temp),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(Error::io(&temp, e)),
        }
    }
    Err(Error::io(
        target,
        std::io::Error::other("no free temporary name beside it"),
    ))
}

/// Syncs the directory holding `path`, so that a rename into it survives a crash. Best
/// effort: not every filesystem lets a directory be opened or synced.
pub(crate) fn sync_dir_of(path: &Path) {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
}

/// A file being written to its temporary name ([`Self::temp`]), its target locked. Dropped
/// without [`Self::commit`] or [`Self::keep`], it removes the temporary file (a failed write
/// leaves nothing behind) and releases the lock.
#[derive(Debug)]
pub struct Pending {
    target: PathBuf,
    temp: PathBuf,
    /// Whether a file was at the target when the write began (replaced with `replace`).
    replaces: bool,
    done: bool,
    _lock: Lock,
}

/// Where a finished write left its file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Finished {
    /// The file: the target, or the temporary file kept beside an earlier file.
    pub path: PathBuf,
    /// Whether it was kept beside the earlier file rather than replacing it.
    pub kept_beside: bool,
}

impl Pending {
    /// Locks `target`, checks it under `rules` ([`check_file`]), makes its directory and its
    /// empty temporary file. Nothing is written to the target.
    pub fn begin(target: &Path, kind: FileKind, rules: &Rules<'_>) -> Result<Self> {
        // Checked before anything is made (no directory or lock file for a refused target),
        // then again under the lock, against a writer that finished in between.
        check_file(target, kind, rules)?;
        if let Some(dir) = target.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        }
        let lock = Lock::acquire(target)?;
        stage("locked");
        check_file(target, kind, rules)?;
        let replaces = target.exists();
        let temp = make_temp(target, kind.temp_suffix(), |p| {
            OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(p)
                .map(drop)
        })?;
        stage("created");
        Ok(Self {
            target: target.to_path_buf(),
            temp,
            replaces,
            done: false,
            _lock: lock,
        })
    }

    /// The temporary file to write (it exists, empty).
    pub fn temp(&self) -> &Path {
        &self.temp
    }

    /// The target.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Whether a file was at the target when the write began.
    pub fn replaces(&self) -> bool {
        self.replaces
    }

    /// Opens the temporary file for writing.
    pub fn open(&self) -> Result<File> {
        OpenOptions::new()
            .write(true)
            .truncate(true)
            .open(&self.temp)
            .map_err(|e| Error::io(&self.temp, e))
    }

    /// Moves the complete temporary file onto the target: its data is synced to the disk
    /// first (so a crash after the rename cannot leave a target with missing data), then the
    /// rename, then the directory is synced. Returns the target.
    pub fn commit(mut self) -> Result<PathBuf> {
        stage("written");
        File::open(&self.temp)
            .and_then(|f| f.sync_all())
            .map_err(|e| Error::io(&self.temp, e))?;
        stage("synced");
        std::fs::rename(&self.temp, &self.target).map_err(|e| Error::io(&self.target, e))?;
        self.done = true;
        stage("renamed");
        sync_dir_of(&self.target);
        Ok(self.target.clone())
    }

    /// Leaves the temporary file as it is (synced) and returns its path: a run stopped early
    /// does not replace an earlier file, and its own output stays beside it.
    pub fn keep(mut self) -> Result<PathBuf> {
        File::open(&self.temp)
            .and_then(|f| f.sync_all())
            .map_err(|e| Error::io(&self.temp, e))?;
        self.done = true;
        Ok(self.temp.clone())
    }

    /// Ends a write that went through: commits it, unless the run was `interrupted` and a
    /// file was at the target when it began, which an interrupted run never replaces (its
    /// output is kept beside, at the temporary name).
    pub fn finish(self, interrupted: bool) -> Result<Finished> {
        if interrupted && self.replaces {
            Ok(Finished {
                path: self.keep()?,
                kept_beside: true,
            })
        } else {
            Ok(Finished {
                path: self.commit()?,
                kept_beside: false,
            })
        }
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// Writes `target` through a [`Pending`]: `fill` writes the contents into the open
/// temporary file; on success the file is committed, on failure removed.
pub fn write_file<E: From<Error>>(
    target: &Path,
    kind: FileKind,
    rules: &Rules<'_>,
    fill: impl FnOnce(&mut File) -> std::result::Result<(), E>,
) -> std::result::Result<PathBuf, E> {
    let pending = Pending::begin(target, kind, rules)?;
    let mut file = pending.open()?;
    fill(&mut file)?;
    drop(file);
    Ok(pending.commit()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_keeps_the_earlier_file_and_leaves_nothing_beside_it() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("rows.csv");
        std::fs::write(&target, "index,seed\nearlier\n").unwrap();
        let rules = Rules::cli(&[], true);
        let r: Result<PathBuf> = write_file(&target, FileKind::Csv, &rules, |f| {
            use std::io::Write;
            f.write_all(b"half").map_err(|e| Error::io("x", e))?;
            Err(Error::config("x", "failed"))
        });
        assert!(r.is_err());
        assert_eq!(
            std::fs::read_to_string(&target).unwrap(),
            "index,seed\nearlier\n"
        );
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1, "no temporary or lock file left: {left:?}");
        let r: Result<PathBuf> = write_file(&target, FileKind::Csv, &rules, |f| {
            use std::io::Write;
            f.write_all(b"index,seed\nnew\n")
                .map_err(|e| Error::io("x", e))
        });
        assert_eq!(r.unwrap(), target);
        assert_eq!(
            std::fs::read_to_string(&target).unwrap(),
            "index,seed\nnew\n"
        );
    }

    #[test]
    fn a_temporary_name_left_by_a_dead_process_of_the_same_id_is_kept() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("x.mcap");
        let stale = temp_path(&target, std::process::id(), 0, "");
        std::fs::write(&stale, "a killed run's log").unwrap();
        let p = Pending::begin(&target, FileKind::Mcap, &Rules::cli(&[], false)).unwrap();
        assert_ne!(p.temp(), stale);
        drop(p);
        assert_eq!(std::fs::read(&stale).unwrap(), b"a killed run's log");
    }

    #[test]
    fn an_interrupted_write_never_replaces_an_earlier_file() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("rows.csv");
        std::fs::write(&target, "index,seed\nearlier\n").unwrap();
        let p = Pending::begin(&target, FileKind::Csv, &Rules::cli(&[], true)).unwrap();
        std::fs::write(p.temp(), "index,seed\nhalf\n").unwrap();
        let f = p.finish(true).unwrap();
        assert!(f.kept_beside);
        assert_eq!(
            std::fs::read_to_string(&f.path).unwrap(),
            "index,seed\nhalf\n"
        );
        assert_eq!(
            std::fs::read_to_string(&target).unwrap(),
            "index,seed\nearlier\n"
        );
    }
}
