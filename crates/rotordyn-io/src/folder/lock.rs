//! One run per output folder at a time: an advisory lock on the folder itself.
//!
//! The lock is `flock(2)` on an open handle of the folder (no lock file to leave behind or to
//! plant a link at), taken before the run reads the folder's manifest and held until the
//! process exits; the kernel releases it when the process ends, however it ends. Handles are
//! opened close-on-exec, so a child process does not inherit it. A second run into the same
//! folder is refused (exit status 2) or, with `--wait`, waits for the first to end.

use crate::error::ConfigError;
use anyhow::{Context, Result};
use std::fs::{File, TryLockError};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

static WAIT: AtomicBool = AtomicBool::new(false);

/// `--wait`: wait for the lock instead of refusing.
pub fn set_wait(wait: bool) {
    WAIT.store(wait, Ordering::SeqCst);
}

/// Takes the lock of the folder `dir` (which must exist) for this process.
///
/// # Errors
///
/// Another run holds it and `--wait` is off ([`ConfigError`], exit status 2), or the folder
/// cannot be opened.
pub fn acquire(dir: &Path, quiet: bool) -> Result<File> {
    let handle =
        File::open(dir).with_context(|| format!("cannot open the folder {}", dir.display()))?;
    match handle.try_lock() {
        Ok(()) => Ok(handle),
        Err(TryLockError::WouldBlock) if WAIT.load(Ordering::SeqCst) => {
            if !quiet {
                eprintln!(
                    "waiting for the other rotordyn run writing into {} to finish",
                    dir.display()
                );
            }
            handle
                .lock()
                .with_context(|| format!("cannot lock the folder {}", dir.display()))?;
            Ok(handle)
        }
        Err(TryLockError::WouldBlock) => Err(ConfigError(format!(
            "--out {}: another rotordyn run is writing into this folder; wait for it to end, \
             choose another --out, or give --wait",
            dir.display()
        ))
        .into()),
        Err(TryLockError::Error(e)) => {
            Err(anyhow::Error::new(e).context(format!("cannot lock the folder {}", dir.display())))
        }
    }
}
