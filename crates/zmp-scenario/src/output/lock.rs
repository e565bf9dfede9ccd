//! The advisory lock a writer holds on its target: `flock(LOCK_EX | LOCK_NB)` on the file
//! `<target>.lock` beside it, from before the target is checked until after it is renamed
//! into place. A second writer of the same target (another `zmp run -o same.mcap --force`,
//! another thread calling `run_scenario(mcap=...)`) is refused at once, naming the first
//! one's process, instead of both writing and one rename silently replacing the other's log.
//!
//! `flock` locks belong to an open file description, so the kernel drops the lock of a
//! process that dies, however it dies: a lock file a killed writer left behind locks nothing,
//! and the next writer takes it over. The holder removes the lock file while it still holds
//! the lock; a writer that opened the file just before that removal would then hold a lock on
//! a file no longer at the path, so after locking, a writer checks that the path still names
//! the file it locked (device and inode), and starts again if not.
//!
//! Advisory: only writers that take the lock are kept out (every zmp writer does). Where
//! `flock` does not exist (not Unix) the lock is taken as granted.

use std::fs::{File, OpenOptions};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// A held lock on a target; dropping it removes the lock file and releases the lock.
#[derive(Debug)]
pub struct Lock {
    path: PathBuf,
    /// The open lock file, whose open file description holds the lock.
    _file: File,
}

/// `<target>.lock`.
pub fn lock_path(target: &Path) -> PathBuf {
    let mut name = target.file_name().unwrap_or_default().to_os_string();
    name.push(".lock");
    target.with_file_name(name)
}

impl Lock {
    /// Takes the lock of `target` without waiting: an error names the process holding it.
    pub fn acquire(target: &Path) -> Result<Self> {
        let path = lock_path(target);
        // A bound on the restarts, each of which needs another writer to remove the file
        // between this one's open and lock.
        for _ in 0..64 {
            let mut file = OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(&path)
                .map_err(|e| Error::io(&path, e))?;
            if !try_lock(&file).map_err(|e| Error::io(&path, e))? {
                let mut holder = String::new();
                let _ = file.read_to_string(&mut holder);
                let holder = holder.trim();
                let who = if holder.is_empty() {
                    "another writer".to_owned()
                } else {
                    format!("another writer (process {holder})")
                };
                return Err(Error::io(
                    target,
                    std::io::Error::new(
                        std::io::ErrorKind::WouldBlock,
                        format!(
                            "{who} is writing it now (it holds {}): refusing to write it at \
                             the same time",
                            path.display()
                        ),
                    ),
                ));
            }
            if !still_there(&file, &path) {
                continue;
            }
            file.set_len(0)
                .and_then(|()| write!(file, "{}", std::process::id()))
                .map_err(|e| Error::io(&path, e))?;
            return Ok(Self { path, _file: file });
        }
        Err(Error::io(
            &path,
            std::io::Error::other("the lock file kept being replaced while it was locked"),
        ))
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        // Removed while held (the file is closed after this), so that a waiting writer that
        // locks the removed file sees it is gone and starts again.
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Locks `file` exclusively if no one else holds it: `Ok(false)` if someone does.
#[cfg(unix)]
fn try_lock(file: &File) -> std::io::Result<bool> {
    use rustix::fs::{FlockOperation, flock};
    match flock(file, FlockOperation::NonBlockingLockExclusive) {
        Ok(()) => Ok(true),
        Err(rustix::io::Errno::WOULDBLOCK) => Ok(false),
        Err(e) => Err(e.into()),
    }
}

#[cfg(not(unix))]
fn try_lock(_file: &File) -> std::io::Result<bool> {
    Ok(true)
}

/// Whether `path` still names the open `file` (it was not removed and made again between
/// this writer's open and its lock).
#[cfg(unix)]
fn still_there(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => (a.dev(), a.ino()) == (b.dev(), b.ino()),
        _ => false,
    }
}

#[cfg(not(unix))]
fn still_there(_file: &File, path: &Path) -> bool {
    path.exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_writer_is_refused_until_the_first_releases() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("x.mcap");
        let first = Lock::acquire(&target).unwrap();
        let e = Lock::acquire(&target).unwrap_err().to_string();
        assert!(
            e.contains(&format!("another writer (process {})", std::process::id())),
            "{e}"
        );
        assert!(e.contains("refusing to write it at the same time"), "{e}");
        drop(first);
        assert!(
            !lock_path(&target).exists(),
            "the lock file goes with the lock"
        );
        let again = Lock::acquire(&target).unwrap();
        drop(again);
    }

    #[test]
    fn a_stale_lock_file_locks_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("x.mcap");
        // What a killed writer leaves: the file, no lock.
        std::fs::write(lock_path(&target), "999999").unwrap();
        let lock = Lock::acquire(&target).unwrap();
        assert_eq!(
            std::fs::read_to_string(lock_path(&target)).unwrap(),
            std::process::id().to_string()
        );
        drop(lock);
    }
}
