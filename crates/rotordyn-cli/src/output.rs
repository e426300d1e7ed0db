//! Output plumbing: formats, atomic files, CSV writers.

use anyhow::{Context, Result};
use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// `--format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Human-readable tables.
    Table,
    /// One JSON object.
    Json,
    /// CSV with a header row.
    Csv,
}

/// Writes `bytes` to `path` atomically (a temporary file in the same folder, then a rename), so
/// that a reader never sees half a file. A file of the run's output folder is recorded in its
/// manifest ([`will_write`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    will_write(path)?;
    write_atomic_raw(path, bytes)
}

fn write_atomic_raw(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the folder {}", dir.display()))?;
    let tmp = temp_path(path);
    {
        let mut f = std::fs::File::create(&tmp)
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        f.write_all(bytes)
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        f.sync_all().ok();
    }
    std::fs::rename(&tmp, path)
        .with_context(|| format!("cannot move {} into place", path.display()))?;
    Ok(())
}

/// The temporary sibling of `path` used by atomic writes.
pub fn temp_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".partial");
    path.with_file_name(name)
}

/// Renders rows to CSV text.
pub fn csv_string(header: &[&str], rows: &[Vec<String>]) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    if !header.is_empty() {
        w.write_record(header)?;
    }
    for r in rows {
        w.write_record(r)?;
    }
    Ok(String::from_utf8(
        w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?,
    )?)
}

/// Renders one CSV row (no header), as streamed to a file while a run goes on.
pub fn csv_row(row: &[String]) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(row)?;
    Ok(String::from_utf8(
        w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?,
    )?)
}

/// A number for CSV: full precision, round-trippable.
pub fn num(x: f64) -> String {
    format!("{x:e}")
}

/// A number for bulky CSV (time histories, spectra): 7 significant digits.
pub fn short(x: f64) -> String {
    format!("{x:.6e}")
}

/// A 5×5 matrix as nested JSON arrays.
pub fn matrix_json(m: &[[f64; 5]; 5]) -> serde_json::Value {
    serde_json::Value::Array(m.iter().map(|r| serde_json::json!(r.to_vec())).collect())
}

/// A 5×5 matrix as an aligned text table with the coordinate names.
pub fn matrix_table(m: &[[f64; 5]; 5]) -> String {
    let names = ["x1", "y1", "x2", "y2", "z"];
    let mut s = format!("{:>6}", "");
    for n in names {
        s.push_str(&format!("{n:>13}"));
    }
    s.push('\n');
    // entries below 1e-12 of the largest are round-off of exact zeros: print them as 0
    let big = m.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
    for (i, row) in m.iter().enumerate() {
        s.push_str(&format!("{:>6}", names[i]));
        for v in row {
            let v = if v.abs() <= 1e-12 * big { 0.0 } else { *v };
            s.push_str(&format!("{v:>13.4e}"));
        }
        s.push('\n');
    }
    s
}

// ---------------------------------------------------------------------------------------------
// The output folder: a manifest of the files each command's latest run wrote, and no files of
// an earlier run of that command left beside them.

/// Name of the manifest in an output folder.
pub const MANIFEST: &str = "manifest.json";

/// One command's latest run in a folder.
#[derive(Debug, Clone, PartialEq)]
struct RunEntry {
    command: String,
    complete: bool,
    files: BTreeSet<String>,
}

impl RunEntry {
    fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "command": self.command,
            "complete": self.complete,
            "files": self.files.iter().collect::<Vec<_>>(),
        })
    }

    fn from_json(v: &serde_json::Value) -> Option<Self> {
        Some(RunEntry {
            command: v.get("command")?.as_str()?.to_string(),
            complete: v.get("complete")?.as_bool()?,
            files: v
                .get("files")?
                .as_array()?
                .iter()
                .filter_map(|f| f.as_str())
                // a manifest names plain files of its folder, nothing else
                .filter(|f| !f.contains('/') && !f.contains('\\') && *f != ".." && *f != ".")
                .map(str::to_string)
                .collect(),
        })
    }
}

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

/// Names this tool gives its outputs: what may be removed from a folder that has no manifest
/// (written by a version before manifests).
pub fn is_tool_output(name: &str) -> bool {
    const EXACT: &[&str] = &[
        MANIFEST,
        "index.html",
        "summary.json",
        "modes.csv",
        "modes.txt",
        "resonances.csv",
    ];
    const PREFIXES: &[&str] = &["sweep", "frc", "campbell", "orbit_", "resonance_"];
    const EXTENSIONS: &[&str] = &[".csv", ".json", ".jsonl", ".svg", ".png", ".partial"];
    EXACT.contains(&name)
        || (PREFIXES.iter().any(|p| name.starts_with(p))
            && EXTENSIONS.iter().any(|e| name.ends_with(e)))
}

/// Declares the output folder of this run (nothing happens on disk until the first file is
/// written): `command` names the run in the manifest; `keep` lists files of an earlier run that
/// this run reads and must not remove (a resumed sweep's checkpoint).
pub fn start_run(dir: &Path, command: &str, keep: &[&str]) {
    *RUN.lock().expect("run lock") = Some(RunFolder {
        dir: dir.to_path_buf(),
        run: RunEntry {
            command: command.to_string(),
            complete: false,
            files: BTreeSet::new(),
        },
        others: Vec::new(),
        keep: keep.iter().map(|s| s.to_string()).collect(),
        begun: false,
    });
}

/// The runs listed in the manifest of `dir` (`None` without a readable manifest).
fn read_manifest(dir: &Path) -> Option<Vec<RunEntry>> {
    let text = std::fs::read_to_string(dir.join(MANIFEST)).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    Some(
        v.get("runs")?
            .as_array()?
            .iter()
            .filter_map(RunEntry::from_json)
            .collect(),
    )
}

/// Whether the latest run of `command` in `dir` completed (`None`: no such run listed).
pub fn previous_run(dir: &Path, command: &str) -> Option<bool> {
    read_manifest(dir)?
        .into_iter()
        .find(|r| r.command == command)
        .map(|r| r.complete)
}

fn write_manifest(f: &RunFolder) -> Result<()> {
    let mut runs: Vec<serde_json::Value> = f.others.iter().map(RunEntry::to_json).collect();
    runs.push(f.run.to_json());
    let bytes = serde_json::to_string_pretty(&serde_json::json!({
        "tool": "rotordyn",
        "version": env!("CARGO_PKG_VERSION"),
        "latest": f.run.command,
        "runs": runs,
    }))?
    .into_bytes();
    write_atomic_raw(&f.dir.join(MANIFEST), &bytes)
}

/// Called before a file of the run is written. On the first one: removes the files of the
/// earlier run of this command in the folder — those the manifest lists for it or, in a folder
/// without a manifest, every file named as this tool names its outputs ([`is_tool_output`]) —
/// except `keep`, and writes the manifest with this run incomplete. Then records `path` as this
/// run's (and no longer another command's). Paths outside the run's folder are not recorded.
pub fn will_write(path: &Path) -> Result<()> {
    let mut guard = RUN.lock().expect("run lock");
    let Some(f) = guard.as_mut() else {
        return Ok(());
    };
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if parent != f.dir.as_path() {
        return Ok(());
    }
    let Some(name) = path
        .file_name()
        .and_then(|n| n.to_str())
        .map(str::to_string)
    else {
        return Ok(());
    };
    let first = !f.begun;
    if first {
        f.begun = true;
        std::fs::create_dir_all(&f.dir)
            .with_context(|| format!("cannot create the folder {}", f.dir.display()))?;
        let stale: Vec<String> = match read_manifest(&f.dir) {
            Some(runs) => {
                let mut stale = Vec::new();
                for r in runs {
                    if r.command == f.run.command {
                        stale.extend(r.files);
                    } else {
                        f.others.push(r);
                    }
                }
                stale
            }
            None => std::fs::read_dir(&f.dir)
                .map(|rd| {
                    rd.filter_map(|e| e.ok())
                        .filter(|e| e.file_type().map(|t| t.is_file()).unwrap_or(false))
                        .filter_map(|e| e.file_name().to_str().map(str::to_string))
                        .filter(|n| is_tool_output(n))
                        .collect()
                })
                .unwrap_or_default(),
        };
        for name in stale {
            if name == MANIFEST || f.keep.contains(&name) {
                continue;
            }
            // with the temporary files a kill may have left behind mid-write
            let mut doomed = vec![name.clone(), format!("{name}.partial")];
            if let Some(stem) = name.strip_suffix(".png") {
                doomed.push(format!("{stem}.partial.png"));
            }
            for n in doomed {
                let p = f.dir.join(&n);
                if p.is_file() {
                    std::fs::remove_file(&p).with_context(|| {
                        format!("cannot remove {} of an earlier run", p.display())
                    })?;
                }
            }
        }
        // a manifest update cut short by a kill
        let _ = std::fs::remove_file(temp_path(&f.dir.join(MANIFEST)));
        for k in &f.keep {
            if f.dir.join(k).is_file() {
                f.run.files.insert(k.clone());
            }
        }
    }
    let mut changed = first;
    if name != MANIFEST && f.run.files.insert(name.clone()) {
        changed = true;
        for o in &mut f.others {
            o.files.remove(&name);
        }
        f.others.retain(|o| !o.files.is_empty());
    }
    if changed {
        write_manifest(f)?;
    }
    Ok(())
}

/// Removes a file this run wrote (a partial file renamed, a checkpoint no longer needed) and
/// drops it from the manifest.
pub fn remove_output(path: &Path) -> Result<()> {
    if path.is_file() {
        std::fs::remove_file(path).with_context(|| format!("cannot remove {}", path.display()))?;
    }
    let mut guard = RUN.lock().expect("run lock");
    if let Some(f) = guard.as_mut() {
        if let Some(name) = path.file_name().and_then(|n| n.to_str()) {
            if f.run.files.remove(name) && f.begun {
                write_manifest(f)?;
            }
        }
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
pub fn finish_run(complete: bool) -> Result<()> {
    let mut guard = RUN.lock().expect("run lock");
    if let Some(f) = guard.as_mut() {
        if f.begun {
            f.run.complete = complete;
            write_manifest(f)?;
        }
    }
    Ok(())
}
