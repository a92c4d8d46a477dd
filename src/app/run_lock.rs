//! One process at a time in a run directory: an advisory lock on `run.lock`.
//!
//! Ports no routine of either original (SPHM and Liu & Liu write into the working
//! directory and let two runs overwrite each other's files).
//!
//! Input: a run directory. Output: a [`RunLock`] held for the life of the run, or an
//! error naming the process that holds it. The lock is the operating system's
//! (`flock` on Linux, through [`std::fs::File::try_lock`]): it goes with the process, so
//! a run killed by SIGKILL leaves no stale lock, only a stale `run.lock` file that the
//! next run takes over. While a run holds it, `run.lock` says which process it is (its
//! id and command line); the run removes the file when it ends.

use anyhow::{bail, Context, Result};
use std::fs::{self, File, OpenOptions, TryLockError};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Name of the lock file of a run directory.
pub const LOCK_FILE: &str = "run.lock";

/// Attempts to lock a file that is removed under the lock each time.
const RETRIES: usize = 8;

/// The lock of one run directory, released (and its file removed) on drop.
#[derive(Debug)]
pub struct RunLock {
    path: PathBuf,
    file: Option<File>,
}

/// Who holds the lock of `path`, as its file says.
fn holder(path: &Path) -> String {
    let text = fs::read_to_string(path).unwrap_or_default();
    let text = text.trim();
    if text.is_empty() {
        "another process".to_string()
    } else {
        text.replace('\n', " ")
    }
}

impl RunLock {
    /// Take the lock of `dir` (which must exist), or say which process has it.
    pub fn acquire(dir: &Path) -> Result<RunLock> {
        let path = dir.join(LOCK_FILE);
        // A lock taken on a file that its holder removed as it ended is no lock of the
        // directory: take it again on the file now there.
        for _ in 0..RETRIES {
            let file = Self::try_acquire(&path, dir)?;
            if is_current(&file, &path) {
                return Ok(RunLock {
                    path,
                    file: Some(file),
                });
            }
        }
        bail!(
            "cannot lock {}: its lock file keeps being replaced",
            path.display()
        )
    }

    /// The lock of the file at `path`, saying who holds it.
    fn try_acquire(path: &Path, dir: &Path) -> Result<File> {
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .with_context(|| format!("cannot open the lock {}", path.display()))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => bail!(
                "{} is in use: {} is running in it (it holds {}); a second run or a \
                 --restart there would mix their files: wait until it ends, or give \
                 another --out",
                dir.display(),
                holder(path),
                path.display()
            ),
            Err(TryLockError::Error(e)) => {
                return Err(e).with_context(|| format!("cannot lock {}", path.display()))
            }
        }
        let me = format!(
            "process {} ({})",
            std::process::id(),
            std::env::args().collect::<Vec<_>>().join(" ")
        );
        let mut f = &file;
        // (What the file says is for the message of a second run; the lock holds anyway.)
        let _ = file.set_len(0).and_then(|_| f.write_all(me.as_bytes()));
        Ok(file)
    }
}

/// Whether the locked `file` is the one at `path` now.
fn is_current(file: &File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let (Ok(locked), Ok(now)) = (file.metadata(), fs::metadata(path)) else {
            return false;
        };
        locked.ino() == now.ino() && locked.dev() == now.dev()
    }
    #[cfg(not(unix))]
    {
        let _ = (file, path);
        true
    }
}

impl Drop for RunLock {
    fn drop(&mut self) {
        // The file goes first, while the lock is still held, so that no other run can
        // have taken it in between.
        let _ = fs::remove_file(&self.path);
        self.file = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_of_a_directory_is_refused_naming_the_first() {
        let dir = std::env::temp_dir().join(format!("sphm-lock-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let first = RunLock::acquire(&dir).unwrap();
        let e = format!("{:#}", RunLock::acquire(&dir).unwrap_err());
        assert!(e.contains("is in use"), "{e}");
        assert!(
            e.contains(&format!("process {}", std::process::id())),
            "{e}"
        );
        drop(first);
        assert!(!dir.join(LOCK_FILE).exists());
        drop(RunLock::acquire(&dir).unwrap());
        fs::remove_dir_all(&dir).unwrap();
    }
}
