//! One writer per run folder. `DIR/.lock` holds the process id of the run
//! that writes DIR; a second run on the same folder (a `--resume` started
//! while the interrupted run is still writing its checkpoint and frames,
//! say) is refused with a one-line error instead of both writing the same
//! frame parts. The lock goes when the run ends (also by an error or a
//! panic); a lock left by a killed run names a process that no longer
//! exists and is taken over.

use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

/// The lock file's name inside a run folder.
pub const FILE: &str = ".lock";

/// Held while a run writes its folder; removes the lock file when dropped.
#[derive(Debug)]
pub struct RunLock {
    path: PathBuf,
}

impl RunLock {
    /// Takes the lock of the existing folder `dir`, or fails naming the
    /// folder and the process that holds it.
    pub fn acquire(dir: &Path) -> Result<RunLock> {
        let path = dir.join(FILE);
        // Two tries: the second after removing a stale lock.
        for _ in 0..2 {
            match std::fs::OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(mut file) => {
                    write!(file, "{}", std::process::id())
                        .with_context(|| format!("{}: cannot write", path.display()))?;
                    return Ok(RunLock { path });
                }
                Err(e) if e.kind() == ErrorKind::AlreadyExists => {
                    let holder = std::fs::read_to_string(&path).unwrap_or_default();
                    match holder.trim().parse::<u32>() {
                        Ok(pid) if process_exists(pid) => bail!(
                            "{}: another run (process {pid}) is writing this folder; wait for it to end \
                             (or remove {} if that process is not a run)",
                            dir.display(),
                            path.display()
                        ),
                        // A killed run's lock, or an unreadable one: take it over.
                        _ => {
                            let _ = std::fs::remove_file(&path);
                        }
                    }
                }
                Err(e) => return Err(e).with_context(|| format!("{}: cannot create", path.display())),
            }
        }
        bail!("{}: another run took the lock at the same moment", dir.display())
    }
}

impl Drop for RunLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Whether a process with this id runs now. Where /proc is absent (not
/// Linux) every holder is taken to be alive: the error says how to clear it.
fn process_exists(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.is_dir() || proc.join(pid.to_string()).exists()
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
        assert!(!lock.exists(), "the lock goes with its run");
        let second = RunLock::acquire(dir.path()).unwrap();
        drop(second);
    }

    #[test]
    #[cfg(target_os = "linux")]
    fn a_killed_runs_lock_is_taken_over() {
        let dir = tempfile::tempdir().unwrap();
        let lock = dir.path().join(FILE);
        // Above Linux's largest process id (2^22): no such process.
        std::fs::write(&lock, "99999999").unwrap();
        let taken = RunLock::acquire(dir.path()).unwrap();
        assert_eq!(std::fs::read_to_string(&lock).unwrap(), std::process::id().to_string());
        drop(taken);
        std::fs::write(&lock, "not a pid").unwrap();
        assert!(RunLock::acquire(dir.path()).is_ok(), "an unreadable lock is stale");
    }
}
