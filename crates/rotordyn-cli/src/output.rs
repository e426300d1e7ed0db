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
// The output folder of a run: a manifest of the files this run wrote, and no files of an
// earlier run left beside them.

/// Name of the manifest in an output folder.
pub const MANIFEST: &str = "manifest.json";

/// The output folder of the running command.
#[derive(Debug)]
struct RunFolder {
    dir: PathBuf,
    command: String,
    /// Files of an earlier run kept for this one (a resumed sweep's checkpoint).
    keep: Vec<String>,
    begun: bool,
    files: BTreeSet<String>,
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
        command: command.to_string(),
        keep: keep.iter().map(|s| s.to_string()).collect(),
        begun: false,
        files: BTreeSet::new(),
    });
}

/// The command recorded in the manifest of `dir`, and whether that run completed.
pub fn previous_run(dir: &Path) -> Option<(String, bool)> {
    let text = std::fs::read_to_string(dir.join(MANIFEST)).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    Some((
        v.get("command")?.as_str()?.to_string(),
        v.get("complete")?.as_bool()?,
    ))
}

fn manifest_json(run: &RunFolder, complete: bool) -> Result<Vec<u8>> {
    Ok(serde_json::to_string_pretty(&serde_json::json!({
        "tool": "rotordyn",
        "version": env!("CARGO_PKG_VERSION"),
        "command": run.command,
        "complete": complete,
        "files": run.files.iter().collect::<Vec<_>>(),
    }))?
    .into_bytes())
}

/// Called before a file of the run is written: on the first one, removes the files of the
/// earlier run in the folder — those its manifest lists or, without a manifest, those named as
/// this tool names its outputs ([`is_tool_output`]) — except `keep`, and writes an incomplete
/// manifest; then records `path` in the manifest. Paths outside the run's folder are not
/// recorded.
pub fn will_write(path: &Path) -> Result<()> {
    let mut guard = RUN.lock().expect("run lock");
    let Some(run) = guard.as_mut() else {
        return Ok(());
    };
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if parent != run.dir.as_path() {
        return Ok(());
    }
    let Some(name) = path
        .file_name()
        .and_then(|n| n.to_str())
        .map(str::to_string)
    else {
        return Ok(());
    };
    let first = !run.begun;
    if first {
        run.begun = true;
        std::fs::create_dir_all(&run.dir)
            .with_context(|| format!("cannot create the folder {}", run.dir.display()))?;
        let stale: Vec<String> = match std::fs::read_to_string(run.dir.join(MANIFEST))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        {
            Some(m) => m["files"]
                .as_array()
                .map(|a| {
                    a.iter()
                        .filter_map(|f| f.as_str())
                        // a manifest names plain files of its folder, nothing else
                        .filter(|f| !f.contains('/') && !f.contains('\\') && *f != "..")
                        .map(str::to_string)
                        .collect()
                })
                .unwrap_or_default(),
            None => std::fs::read_dir(&run.dir)
                .map(|rd| {
                    rd.filter_map(|e| e.ok())
                        .filter(|e| e.file_type().map(|t| t.is_file()).unwrap_or(false))
                        .filter_map(|e| e.file_name().to_str().map(str::to_string))
                        .filter(|n| is_tool_output(n))
                        .collect()
                })
                .unwrap_or_default(),
        };
        for f in stale {
            if f != MANIFEST && !run.keep.contains(&f) {
                let p = run.dir.join(&f);
                if p.is_file() {
                    std::fs::remove_file(&p).with_context(|| {
                        format!("cannot remove {} of an earlier run", p.display())
                    })?;
                }
            }
        }
        for k in &run.keep {
            if run.dir.join(k).is_file() {
                run.files.insert(k.clone());
            }
        }
    }
    let added = name != MANIFEST && run.files.insert(name);
    if added || first {
        let bytes = manifest_json(run, false)?;
        write_atomic_raw(&run.dir.join(MANIFEST), &bytes)?;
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
    if let Some(run) = guard.as_mut() {
        if let Some(name) = path.file_name().and_then(|n| n.to_str()) {
            if run.files.remove(name) && run.begun {
                let bytes = manifest_json(run, false)?;
                write_atomic_raw(&run.dir.join(MANIFEST), &bytes)?;
            }
        }
    }
    Ok(())
}

/// Ends the run: writes the manifest with `complete` (when the run wrote anything).
pub fn finish_run(complete: bool) -> Result<()> {
    let guard = RUN.lock().expect("run lock");
    if let Some(run) = guard.as_ref() {
        if run.begun {
            let bytes = manifest_json(run, complete)?;
            write_atomic_raw(&run.dir.join(MANIFEST), &bytes)?;
        }
    }
    Ok(())
}
