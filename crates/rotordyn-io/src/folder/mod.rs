//! The output folder of a run: one run at a time ([`lock`]), files created without following
//! links ([`write`](mod@write)), and a manifest ([`manifest`]) of what each command's latest run wrote.
//!
//! What a run promises about the folder:
//! - it writes only inside `--out`, never through a symbolic link planted there;
//! - it removes only files that its command's previous run lists in the manifest and that are
//!   still as that run wrote them (same size and SHA-256), plus that run's streamed
//!   `X.partial` files and this tool's own temporaries left by a killed run
//!   (`.NAME.PID.SEQ.rotordyn-tmp`, of processes no longer running); in a folder without a
//!   manifest it removes nothing and writes beside what is there, and says so on standard
//!   error;
//! - the manifest lists a file only once it is on disk, and says `complete: false` until the
//!   run ends normally;
//! - a second run into the same folder is refused while the first runs (or waits, `--wait`).

pub mod lock;
pub mod manifest;
pub mod write;

use anyhow::{Context, Result};
use manifest::{RunEntry, Written, MANIFEST};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// The output folder of the running command.
#[derive(Debug)]
struct RunFolder {
    dir: PathBuf,
    /// This run.
    run: RunEntry,
    /// The latest runs of the other commands in the folder, as the manifest lists them.
    others: Vec<RunEntry>,
    /// Files of an earlier run kept for this one (a resumed sweep's checkpoint).
    keep: Vec<String>,
    begun: bool,
}

static RUN: Mutex<Option<RunFolder>> = Mutex::new(None);
/// The folder's lock, held to the end of the process. Apart from [`RUN`], so that a signal's
/// [`exit_now`] never waits for a run that waits for the lock.
static FOLDER_LOCK: Mutex<Option<std::fs::File>> = Mutex::new(None);
static QUIET: AtomicBool = AtomicBool::new(false);

/// `--quiet`: no notes on standard error about files left in the folder.
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::SeqCst);
}

fn quiet() -> bool {
    QUIET.load(Ordering::SeqCst)
}

fn run_lock() -> std::sync::MutexGuard<'static, Option<RunFolder>> {
    // a panic elsewhere while holding the lock leaves the data as consistent as before it
    RUN.lock().unwrap_or_else(|e| e.into_inner())
}

/// Declares the output folder of this run (nothing happens on disk until the first file is
/// written, or [`claim`]): `command` names the run in the manifest; `keep` lists files of an
/// earlier run that this run reads and must not remove (a resumed sweep's checkpoint).
pub fn start_run(dir: &Path, command: &str, keep: &[&str]) {
    *run_lock() = Some(RunFolder {
        dir: dir.to_path_buf(),
        run: RunEntry {
            command: command.to_string(),
            ..RunEntry::default()
        },
        others: Vec::new(),
        keep: keep.iter().map(|s| s.to_string()).collect(),
        begun: false,
    });
}

/// Takes the lock of the run's folder now if the folder exists (so that a second run into it
/// is refused before it computes anything); a folder still to be made is locked when it is.
///
/// # Errors
///
/// Another run holds the folder ([`crate::error::ConfigError`]).
pub fn claim() -> Result<()> {
    let dir = run_lock().as_ref().map(|f| f.dir.clone());
    match dir {
        Some(dir) if dir.is_dir() => ensure_locked(&dir),
        _ => Ok(()),
    }
}

/// Takes the lock of `dir` unless this process holds it already.
fn ensure_locked(dir: &Path) -> Result<()> {
    let mut held = FOLDER_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    if held.is_none() {
        *held = Some(lock::acquire(dir, quiet())?);
    }
    Ok(())
}

/// Whether the latest run of `command` in `dir` completed (`None`: no such run listed, or no
/// manifest this tool can read).
pub fn previous_run(dir: &Path, command: &str) -> Option<bool> {
    manifest::read(dir)
        .ok()??
        .into_iter()
        .find(|r| r.command == command)
        .map(|r| r.complete)
}

fn write_manifest(f: &RunFolder) -> Result<()> {
    write::atomic(&f.dir.join(MANIFEST), &manifest::render(&f.others, &f.run)?)
}

/// The run's folder entry for a file at `path`, if `path` is a file of the run's folder.
fn name_in<'a>(f: &RunFolder, path: &'a Path) -> Option<&'a str> {
    (write::parent_of(path) == f.dir.as_path())
        .then(|| path.file_name().and_then(|n| n.to_str()))
        .flatten()
}

/// Called before a file of the run is written: on the first one, creates and locks the folder,
/// reads its manifest, removes what the previous run of this command left (see the module
/// docs) and writes the manifest with this run incomplete. Paths outside the run's folder are
/// not the folder's business.
///
/// # Errors
///
/// The folder is another run's, its manifest is not this tool's, or a file cannot be removed.
pub fn prepare(path: &Path) -> Result<()> {
    let dir = match run_lock().as_ref() {
        Some(f) if !f.begun && name_in(f, path).is_some() => f.dir.clone(),
        _ => return Ok(()),
    };
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("cannot create the folder {}", dir.display()))?;
    ensure_locked(&dir)?;
    let left = begin()?;
    if !left.is_empty() && !quiet() {
        eprintln!("note: {}", left.join("; "));
    }
    Ok(())
}

/// The first write's work, under the folder's lock: the manifest read, the previous run's
/// files tidied, the manifest written with this run incomplete. Returns the notes on what was
/// left.
fn begin() -> Result<Vec<String>> {
    let mut guard = run_lock();
    let Some(f) = guard.as_mut() else {
        return Ok(Vec::new());
    };
    if f.begun {
        return Ok(Vec::new());
    }
    let runs = manifest::read(&f.dir)?;
    f.begun = true;
    remove_dead_temporaries(&f.dir);
    let left = match runs {
        Some(runs) => {
            let mut previous = None;
            for r in runs {
                if r.command == f.run.command {
                    previous = Some(r);
                } else {
                    f.others.push(r);
                }
            }
            previous.map_or_else(Vec::new, |p| tidy_previous(f, p))
        }
        None => unlisted_files(&f.dir),
    };
    write_manifest(f)?;
    Ok(left)
}

/// Removes the files of `previous` (this command's earlier run) that are still as it wrote
/// them, keeps `keep` (recorded again for this run), and returns notes on what it left.
fn tidy_previous(f: &mut RunFolder, previous: RunEntry) -> Vec<String> {
    let mut changed = Vec::new();
    for (name, record) in previous.files {
        let path = f.dir.join(&name);
        if f.keep.contains(&name) {
            if path.is_file() {
                f.run.files.insert(name, record);
            }
            continue;
        }
        if name == MANIFEST || std::fs::symlink_metadata(&path).is_err() {
            continue;
        }
        let removable = match &record {
            Some(w) => w.matches(&path),
            // a streamed file cut short by a kill: a plain `X.partial` of the listed name
            None => name.ends_with(".partial") && !write::is_link(&path) && path.is_file(),
        };
        if !(removable && std::fs::remove_file(&path).is_ok()) {
            changed.push(name);
        }
    }
    if changed.is_empty() {
        return Vec::new();
    }
    vec![format!(
        "left {} file(s) of the earlier `{}` run in {} that changed since it wrote them: {}",
        changed.len(),
        f.run.command,
        f.dir.display(),
        changed.join(", ")
    )]
}

/// The note for a folder without a manifest that holds files: they are left as they are.
fn unlisted_files(dir: &Path) -> Vec<String> {
    let n = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .filter(|e| {
                    !e.file_name()
                        .to_string_lossy()
                        .ends_with(write::TEMP_SUFFIX)
                })
                .count()
        })
        .unwrap_or(0);
    if n == 0 {
        return Vec::new();
    }
    vec![format!(
        "{} has no rotordyn manifest: its {n} entries are left as they are and this run writes \
         beside them (a file of the same name as one of this run's is replaced)",
        dir.display()
    )]
}

/// Removes this tool's temporaries in `dir` whose process has ended (a killed run's), where
/// the system says which processes run (`/proc`); elsewhere it leaves them.
fn remove_dead_temporaries(dir: &Path) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.filter_map(|e| e.ok()) {
        let Some(pid) = write::temp_pid(&e.file_name().to_string_lossy()) else {
            continue;
        };
        let alive = Path::new("/proc").join(pid.to_string()).exists();
        if !alive && e.file_type().is_ok_and(|t| t.is_file()) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Records `path` as written by this run (and no longer another command's), with what was
/// written (`None` for a file streamed as it grows), once it is on disk.
///
/// # Errors
///
/// The manifest cannot be written.
pub fn record(path: &Path, written: Option<Written>) -> Result<()> {
    let mut guard = run_lock();
    let Some(f) = guard.as_mut() else {
        return Ok(());
    };
    let Some(name) = name_in(f, path).map(str::to_string) else {
        return Ok(());
    };
    if !f.begun || name == MANIFEST {
        return Ok(());
    }
    if f.run.files.get(&name) == Some(&written) {
        return Ok(());
    }
    f.run.files.insert(name.clone(), written);
    for o in &mut f.others {
        o.files.remove(&name);
    }
    f.others.retain(|o| !o.files.is_empty());
    write_manifest(f)
}

/// Writes `bytes` to `path` atomically ([`write::atomic`]) and records it in the run's
/// manifest once it is in place.
///
/// # Errors
///
/// See [`prepare`] and [`write::atomic`].
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    prepare(path)?;
    write::atomic(path, bytes)?;
    record(path, Some(Written::of(bytes)))
}

/// Creates a file of the run that is written as it grows (a streamed `X.partial`, a
/// checkpoint): never through a link ([`write::create_fresh`]), recorded once it exists.
///
/// # Errors
///
/// See [`prepare`] and [`write::create_fresh`].
pub fn create_stream(path: &Path) -> Result<std::fs::File> {
    prepare(path)?;
    let file = write::create_fresh(path)?;
    record(path, None)?;
    Ok(file)
}

/// Removes a file this run wrote (a partial file renamed, a checkpoint no longer needed): the
/// manifest first, so that it never lists a file that is gone.
///
/// # Errors
///
/// The manifest cannot be written or the file removed.
pub fn remove_output(path: &Path) -> Result<()> {
    {
        let mut guard = run_lock();
        if let Some(f) = guard.as_mut() {
            if let Some(name) = name_in(f, path).map(str::to_string) {
                if f.run.files.remove(&name).is_some() && f.begun {
                    write_manifest(f)?;
                }
            }
        }
    }
    if std::fs::symlink_metadata(path).is_ok_and(|m| m.is_file()) {
        std::fs::remove_file(path).with_context(|| format!("cannot remove {}", path.display()))?;
    }
    Ok(())
}

/// Exits the process with `code` once no manifest update is in progress (for a signal that
/// cannot wait for an orderly stop): the manifest on disk is then whole, and says
/// `complete: false` for this run.
pub fn exit_now(code: i32) -> ! {
    let _guard = RUN.lock();
    std::process::exit(code)
}

/// Ends the run: writes the manifest with `complete` (when the run wrote anything).
///
/// # Errors
///
/// The manifest cannot be written.
pub fn finish_run(complete: bool) -> Result<()> {
    let mut guard = run_lock();
    if let Some(f) = guard.as_mut() {
        if f.begun {
            f.run.complete = complete;
            write_manifest(f)?;
        }
    }
    Ok(())
}
