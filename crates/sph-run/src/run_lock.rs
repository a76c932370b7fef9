//! One writer per run folder. A run holds an advisory lock (flock) on
//! `DIR/.lock` while it writes DIR, and writes its process id there; a
//! second run on the same folder (a `--resume` started while the
//! interrupted run is still writing its checkpoint and frames, say) is
//! refused with a one-line error naming that process instead of both
//! writing the same frame parts. The system lets go of the lock when the
//! process ends, however it ends (a SIGKILL too), so a lock is never stale;
//! the file itself stays (removing it would let two runs lock two files).

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::Path;

use anyhow::{bail, Context, Result};

/// The lock file's name inside a run folder.
pub const FILE: &str = ".lock";

/// Held while a run writes its folder; the lock goes with it.
#[derive(Debug)]
pub struct RunLock {
    _file: File,
}

impl RunLock {
    /// Takes the lock of the existing folder `dir`, or fails naming the
    /// folder and the process that holds it.
    pub fn acquire(dir: &Path) -> Result<RunLock> {
        let path = dir.join(FILE);
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .with_context(|| format!("{}: cannot open", path.display()))?;
        match file.try_lock() {
            Ok(()) => {
                let pid = std::process::id().to_string();
                file.set_len(0)
                    .and_then(|_| file.seek(SeekFrom::Start(0)))
                    .and_then(|_| file.write_all(pid.as_bytes()))
                    .with_context(|| format!("{}: cannot write", path.display()))?;
                Ok(RunLock { _file: file })
            }
            Err(TryLockError::WouldBlock) => {
                let mut holder = String::new();
                let _ = file.read_to_string(&mut holder);
                bail!(
                    "{}: another run (process {}) is writing this folder; wait for it to end",
                    dir.display(),
                    holder.trim()
                )
            }
            Err(TryLockError::Error(e)) => Err(e).with_context(|| format!("{}: cannot lock", path.display())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_writer_is_refused_until_the_first_lets_go() {
        let dir = tempfile::tempdir().unwrap();
        let first = RunLock::acquire(dir.path()).unwrap();
        let lock = dir.path().join(FILE);
        assert_eq!(std::fs::read_to_string(&lock).unwrap(), std::process::id().to_string());
        let err = RunLock::acquire(dir.path()).unwrap_err().to_string();
        assert!(
            err.contains(&format!("process {}", std::process::id())) && err.contains("is writing this folder"),
            "{err}"
        );
        assert!(!err.contains('\n'), "one line: {err}");
        drop(first);
        let second = RunLock::acquire(dir.path()).unwrap();
        drop(second);
    }

    #[test]
    fn a_lock_file_left_behind_is_no_lock() {
        let dir = tempfile::tempdir().unwrap();
        let lock = dir.path().join(FILE);
        // A killed run's file: its process held the lock, not the file.
        std::fs::write(&lock, "99999999 and more").unwrap();
        let taken = RunLock::acquire(dir.path()).unwrap();
        assert_eq!(std::fs::read_to_string(&lock).unwrap(), std::process::id().to_string());
        drop(taken);
    }
}
