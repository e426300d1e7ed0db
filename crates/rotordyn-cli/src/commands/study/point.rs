//! One study point: the analysis's own command run on the point's configuration, in its own
//! folder, and its rows read back — the rows of `study.csv` are the command's CSV rows.
//!
//! The point runs as a child process of the same binary (`rotordyn [--config C] [--set …]
//! --set <varied>=<value> … --out DIR/points/NNNNNN --quiet --format csv <analysis>
//! <options>`): the same code path as the command, isolated (a failing point does not take the
//! study down), and a point folder that holds exactly what the command writes.

pub use super::record::{PointOutcome, PointResult};
use super::spec::{set_arg, Analysis, Study};
use anyhow::{Context, Result};
use rotordyn_io::error::ConfigError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// File in a point's folder that records its result once it is finished (the checkpoint
/// `--resume` reads).
pub const POINT_FILE: &str = "point.json";

/// The point's folder under the study's `--out`.
pub fn folder(out: &Path, index: usize) -> PathBuf {
    out.join("points").join(format!("{index:06}"))
}

/// Removes the point folders of `out` whose index is `total` or more: what an earlier run of a
/// larger grid left there, which no row of this study describes. Folders whose name is not a
/// point index, links, and folders that hold neither a point record nor a manifest of this
/// tool are left alone; a link planted as `points/` itself is refused
/// ([`link_refused`](rotordyn_io::folder::write::link_refused), exit status 2: it would lead the
/// removal outside `--out`).
pub fn prune_beyond(out: &Path, total: usize) -> Result<Vec<usize>> {
    let dir = out.join("points");
    if rotordyn_io::folder::write::is_link(&dir) {
        return Err(rotordyn_io::folder::write::link_refused(&dir));
    }
    let mut removed = Vec::new();
    let entries = match std::fs::read_dir(&dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(removed),
        Err(e) => return Err(e.into()),
    };
    for entry in entries {
        let entry = entry?;
        let name = entry.file_name();
        let Some(index) = name
            .to_str()
            .filter(|n| n.len() == 6 && n.bytes().all(|b| b.is_ascii_digit()))
            .and_then(|n| n.parse::<usize>().ok())
        else {
            continue;
        };
        let ours = |d: &Path| {
            d.join(POINT_FILE).is_file()
                || matches!(rotordyn_io::folder::manifest::read(d), Ok(Some(_)))
        };
        if index >= total && entry.file_type()?.is_dir() && ours(&entry.path()) {
            std::fs::remove_dir_all(entry.path())?;
            removed.push(index);
        }
    }
    removed.sort_unstable();
    Ok(removed)
}

/// What the child process is given besides the point's folder and format.
#[derive(Debug, Clone)]
pub struct Invocation {
    /// `--config`, the `--set`s and `--threads` of the study's command line.
    pub global: Vec<String>,
}

impl Invocation {
    /// The full argument list of point `index` (without the program name), up to `--out`.
    pub fn args(&self, study: &Study, base: &toml::Table, index: usize, out: &Path) -> Vec<String> {
        let mut a = self.global.clone();
        for (v, x) in study.vary.iter().zip(study.values(index)) {
            a.push("--set".into());
            a.push(set_arg(v, x, base));
        }
        a.push("--out".into());
        a.push(folder(out, index).display().to_string());
        a.push("--quiet".into());
        a.push("--format".into());
        a.push(
            match study.analysis {
                Analysis::Orbit => "json",
                _ => "csv",
            }
            .into(),
        );
        a.push(study.analysis.as_str().into());
        a.extend(study.option_args.iter().cloned());
        a
    }
}

/// The outcome of running a point: finished, or stopped by a signal.
pub enum Ran {
    /// Finished (successfully or not).
    Done(Box<PointResult>),
    /// The command was interrupted (status 130 or a signal): nothing is recorded.
    Interrupted,
    /// The command refused its input (status 2: a check the study could not make before
    /// running, such as an option relation inside the command): nothing is recorded.
    Refused(String),
}

/// Runs point `index` and records its result in its folder.
pub fn run(
    study: &Study,
    base: &toml::Table,
    inv: &Invocation,
    out: &Path,
    index: usize,
    hash: &str,
) -> Result<Ran> {
    let dir = folder(out, index);
    // real folders: a link planted at `points/` or a point's folder would lead the point's
    // files outside --out
    if let Some(points) = dir.parent() {
        rotordyn_io::folder::write::create_dir(points)?;
    }
    rotordyn_io::folder::write::create_dir(&dir)?;
    let record = dir.join(POINT_FILE);
    if record.is_file() {
        std::fs::remove_file(&record)
            .with_context(|| format!("cannot remove {}", record.display()))?;
    }
    let exe = std::env::current_exe().context("cannot find the rotordyn executable")?;
    let args = inv.args(study, base, index, out);
    let t0 = std::time::Instant::now();
    // the child watches its standard input and exits when it closes: when this process ends,
    // however it ends (`kill -9` included), the point's computation ends with it
    let mut child = Command::new(&exe)
        .args(&args)
        .env(crate::parent_watch::ENV, "1")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("cannot run {}", exe.display()))?;
    let lifeline = child.stdin.take();
    let output = child
        .wait_with_output()
        .with_context(|| format!("cannot run {}", exe.display()))?;
    drop(lifeline);
    let wall_s = t0.elapsed().as_secs_f64();
    let stderr = String::from_utf8_lossy(&output.stderr).to_string();
    if !stderr.is_empty() {
        rotordyn_io::output::write_atomic(&dir.join("stderr.txt"), stderr.as_bytes())?;
    }
    let code = output.status.code();
    if code.is_none() || code == Some(crate::interrupt::EXIT_INTERRUPTED as i32) {
        return Ok(Ran::Interrupted);
    }
    let stdout = String::from_utf8_lossy(&output.stdout).to_string();
    let (csv_text, info) = match study.analysis {
        Analysis::Orbit => (
            lines_csv(&dir)?,
            serde_json::from_str::<serde_json::Value>(&stdout).ok(),
        ),
        _ => (stdout, None),
    };
    let (header, rows) = parse_csv(&csv_text)
        .with_context(|| format!("reading the output of study point {index}"))?;
    let ok = code == Some(0);
    let message = if ok {
        String::new()
    } else {
        stderr
            .lines()
            .rev()
            .find_map(|l| l.strip_prefix("error: "))
            .unwrap_or_else(|| stderr.lines().last().unwrap_or(""))
            .trim()
            .to_string()
    };
    if code == Some(2) {
        return Ok(Ran::Refused(message));
    }
    let result = PointResult {
        study_index: index,
        values: study.values(index),
        outcome: if ok {
            PointOutcome::Ok
        } else {
            PointOutcome::Failed
        },
        exit_code: code,
        message,
        header,
        rows,
        info,
        wall_s,
        hash: hash.to_string(),
    };
    rotordyn_io::output::write_atomic(&record, record_text(&result)?.as_bytes())?;
    Ok(Ran::Done(Box::new(result)))
}

/// What `point.json` holds: the point's result and the SHA-256 of its JSON
/// ([`content_sha`](super::trust::content_sha)), which `--resume` checks it against.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Record {
    result: PointResult,
    sha256: String,
}

/// The text of `point.json` for `result`: the result with its content hash.
pub fn record_text(result: &PointResult) -> Result<String> {
    let record = Record {
        result: result.clone(),
        sha256: super::trust::content_sha(result),
    };
    Ok(serde_json::to_string(&record)?)
}

/// The finished result of point `index` of the study `hash` recorded in its folder, if any and
/// successful (what `--resume` keeps): `None` without a record, for a point of another study
/// (another hash) and for a failed point, which run again. A record that is not one, does not
/// match its content hash or does not describe point `index` of `study` is the user's error
/// (exit 2) naming the file and the field.
pub fn recorded(
    study: &Study,
    out: &Path,
    index: usize,
    hash: &str,
) -> Result<Option<PointResult>, ConfigError> {
    let path = folder(out, index).join(POINT_FILE);
    let shown = path.display().to_string();
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(ConfigError(format!("{shown}: cannot read it: {e}"))),
    };
    let r = parse_record(&shown, &text)?;
    if r.hash != hash || r.outcome != PointOutcome::Ok {
        return Ok(None);
    }
    let values = study.values(index);
    let want = super::trust::Expect {
        index,
        values: &values,
        hash,
        orbit: study.analysis == Analysis::Orbit,
    };
    super::trust::check_point(&shown, "result", &r, &want)?;
    Ok(Some(r))
}

/// The result in the text of a `point.json` (`file`, for messages), checked against its
/// content hash.
fn parse_record(file: &str, text: &str) -> Result<PointResult, ConfigError> {
    let redo = "remove it to run the point again, or run without --resume";
    let mut de = serde_json::Deserializer::from_str(text);
    let record: Record = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let field = e.path().to_string();
        ConfigError(format!(
            "{file}: not a point record: {field}: {}; {redo}",
            e.inner()
        ))
    })?;
    de.end().map_err(|e| {
        ConfigError(format!(
            "{file}: not a point record: text after the record: {e}; {redo}"
        ))
    })?;
    let fits = super::trust::is_sha(&record.sha256)
        && super::trust::content_sha(&record.result) == record.sha256;
    if !fits {
        return Err(ConfigError(format!(
            "{file}: sha256: the result does not match its content hash (the file was edited \
             or damaged); {redo}"
        )));
    }
    Ok(record.result)
}

/// The orbit's spectral lines (`orbit_X_lines.csv` or `orbit_X_qp_lines.csv`) in a point folder.
fn lines_csv(dir: &Path) -> Result<String> {
    let mut names: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read {}", dir.display()))?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("orbit_") && n.ends_with("_lines.csv"))
        })
        .collect();
    names.sort();
    match names.first() {
        Some(p) => {
            std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))
        }
        None => Ok(String::new()),
    }
}

/// Header and rows of CSV text (empty text: no header, no rows).
pub fn parse_csv(text: &str) -> Result<(Vec<String>, Vec<Vec<String>>)> {
    if text.trim().is_empty() {
        return Ok((Vec::new(), Vec::new()));
    }
    let mut r = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text.as_bytes());
    let header: Vec<String> = r.headers()?.iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|rec| rec.map(|rec| rec.iter().map(str::to_string).collect()))
        .collect::<Result<Vec<Vec<String>>, _>>()?;
    Ok((header, rows))
}
