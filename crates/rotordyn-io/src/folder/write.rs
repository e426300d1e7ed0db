//! Creating files in an output folder without following links.
//!
//! Every file the tool writes is either renamed into place from a temporary created here
//! (`rename` replaces a link at the final name, it never writes through it) or created here
//! directly (a streamed `X.partial`, a checkpoint). Creation uses `O_CREAT | O_EXCL`
//! (`create_new`), which fails on any existing name, a link included, dangling or not: a link
//! planted where the tool writes is refused with an error naming it, never followed.

use crate::error::ConfigError;
use anyhow::{Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The suffix of this tool's temporaries (`.NAME.PID.SEQ.rotordyn-tmp`): a name no user file
/// has, so that a temporary left by a killed run can be recognised and removed.
pub const TEMP_SUFFIX: &str = ".rotordyn-tmp";

static SEQ: AtomicU64 = AtomicU64::new(0);

/// A temporary name beside `path`, unique to this process and call: `.NAME.PID.SEQ.rotordyn-tmp`
/// (hidden, so a listing of the folder shows the results only).
pub fn unique_temp(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let seq = SEQ.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.{}.{seq}{TEMP_SUFFIX}", std::process::id()))
}

/// Whether `name` is one of this tool's temporaries (see [`unique_temp`]).
pub fn is_temp_name(name: &str) -> bool {
    temp_pid(name).is_some()
}

/// The process id in the name of one of this tool's temporaries (`None`: not one of them).
pub fn temp_pid(name: &str) -> Option<u32> {
    let body = name.strip_prefix('.')?.strip_suffix(TEMP_SUFFIX)?;
    let mut parts = body.rsplitn(3, '.');
    let seq = parts.next()?;
    let pid = parts.next()?;
    let stem = parts.next()?;
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    if stem.is_empty() || !digits(seq) || !digits(pid) {
        return None;
    }
    pid.parse().ok()
}

/// The error for a link where the tool expects to write a file or a folder (exit status 2).
pub fn link_refused(path: &Path) -> anyhow::Error {
    ConfigError(format!(
        "{}: is a symbolic link; rotordyn writes its files in place and never through a link \
         (remove the link or choose another --out)",
        path.display()
    ))
    .into()
}

/// Whether `path` itself (not what it points to) is a symbolic link.
pub fn is_link(path: &Path) -> bool {
    std::fs::symlink_metadata(path)
        .map(|m| m.file_type().is_symlink())
        .unwrap_or(false)
}

/// Creates `path` afresh for writing: refused where `path` is a link or anything but a plain
/// file; a plain file of that name (the caller's own file of an earlier run, e.g. a stale
/// `X.partial`) is removed first. The new file is created with `create_new`, so a link planted
/// between the removal and the creation is refused too.
///
/// # Errors
///
/// A link or a folder at `path` ([`ConfigError`], exit status 2), or the I/O error.
pub fn create_fresh(path: &Path) -> Result<std::fs::File> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => return Err(link_refused(path)),
        Ok(m) if m.is_file() => std::fs::remove_file(path)
            .with_context(|| format!("cannot replace {}", path.display()))?,
        Ok(_) => {
            return Err(ConfigError(format!(
                "{}: is not a plain file; rotordyn would write its output there",
                path.display()
            ))
            .into())
        }
        Err(_) => {}
    }
    create_new(path)
}

/// Creates `path`, which must not exist (`O_CREAT | O_EXCL`: never through a link).
fn create_new(path: &Path) -> Result<std::fs::File> {
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)
        .map_err(|e| {
            if e.kind() == std::io::ErrorKind::AlreadyExists && is_link(path) {
                link_refused(path)
            } else {
                anyhow::Error::new(e).context(format!("cannot write {}", path.display()))
            }
        })
}

/// Creates the folder `dir` (and its parents) where missing, refusing a link at `dir` itself:
/// the folders the tool makes inside `--out` must be real folders.
///
/// # Errors
///
/// A link at `dir` ([`ConfigError`]), or the I/O error.
pub fn create_dir(dir: &Path) -> Result<()> {
    if is_link(dir) {
        return Err(link_refused(dir));
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the folder {}", dir.display()))
}

/// The folder `path` is written into (`.` for a bare name).
pub fn parent_of(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Writes `bytes` to `path` atomically: a unique temporary in the same folder, synced, then
/// renamed over `path` (a link at `path` is replaced, not followed). A failure removes the
/// temporary.
///
/// # Errors
///
/// The folder cannot be created or the file written.
pub fn atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = parent_of(path);
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the folder {}", dir.display()))?;
    let tmp = unique_temp(path);
    let written = (|| -> Result<()> {
        let mut f = create_new(&tmp)?;
        f.write_all(bytes)
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        f.sync_all().ok();
        std::fs::rename(&tmp, path)
            .with_context(|| format!("cannot move {} into place", path.display()))
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporaries_are_recognised_by_their_whole_pattern() {
        let t = unique_temp(Path::new("out/sweep.csv"));
        let name = t.file_name().unwrap().to_str().unwrap();
        assert!(is_temp_name(name), "{name}");
        assert!(!is_temp_name("sweep.csv"));
        assert!(!is_temp_name(".sweep.csv.rotordyn-tmp"));
        assert!(!is_temp_name(".sweep.csv.12.x3.rotordyn-tmp"));
        assert!(!is_temp_name("notes.12.3.rotordyn-tmp"));
        assert_ne!(unique_temp(Path::new("a")), unique_temp(Path::new("a")));
    }

    #[cfg(unix)]
    #[test]
    fn a_planted_link_is_refused_and_its_target_untouched() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("precious.txt");
        std::fs::write(&target, "keep me").unwrap();
        let link = dir.path().join("sweep.csv.partial");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        let err = create_fresh(&link).unwrap_err();
        assert!(err.downcast_ref::<ConfigError>().is_some(), "{err:#}");
        assert!(format!("{err:#}").contains("symbolic link"), "{err:#}");
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
        // a dangling link too
        let dangling = dir.path().join("frc.csv.partial");
        std::os::unix::fs::symlink(dir.path().join("nowhere"), &dangling).unwrap();
        assert!(create_fresh(&dangling).is_err());
        assert!(!dir.path().join("nowhere").exists());
        // the atomic write replaces a link at the final name instead of writing through it
        let final_link = dir.path().join("sweep.json");
        std::os::unix::fs::symlink(&target, &final_link).unwrap();
        atomic(&final_link, b"new").unwrap();
        assert!(!is_link(&final_link));
        assert_eq!(std::fs::read_to_string(&final_link).unwrap(), "new");
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
    }
}
