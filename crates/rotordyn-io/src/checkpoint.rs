//! The checkpoint of a sweep, `sweep.state.jsonl`: what `rotordyn sweep --resume` continues
//! from.
//!
//! One JSON object per line, appended and flushed as each point finishes: first the
//! fingerprint of the run (merged configuration, grid, directions, start, steady-state
//! options), then one line per finished point with its CSV row (as written, so the file follows
//! whatever columns `sweep.csv` has), its result and its *carry* — the state the next point of
//! its direction starts from. Every `f64` of a result or state is written as the 16 hex digits
//! of its bits, so a resumed sweep starts from exactly the state an uninterrupted one had and
//! repeats it bit for bit. A line cut short by a kill is ignored; per direction the longest run
//! of indices 0, 1, …, k counts.

use crate::error::ConfigError;
use anyhow::{Context, Result};
use rotordyn::analysis::steady::{
    Diagnostics, Failure, Method, OrbitStability, Outcome, RunState, SteadyResult,
};
use rotordyn::analysis::sweep::{Direction, Resume, SweepPoint};
use serde_json::{json, Value};
use std::io::Write;
use std::path::Path;
use std::sync::Mutex;

/// File name of the checkpoint in the output folder.
pub const STATE_FILE: &str = "sweep.state.jsonl";

fn hex(v: f64) -> Value {
    Value::String(format!("{:016x}", v.to_bits()))
}

/// A decoding error: the field (`result.p2p_m[2]`) and what is wrong with it.
type Bad = (String, String);

fn bad(field: &str, why: &str) -> Bad {
    (field.to_string(), why.to_string())
}

/// `v[key]` of an object, as the field `at.key`.
fn get<'a>(v: &'a Value, at: &str, key: &str) -> Result<(&'a Value, String), Bad> {
    let field = if at.is_empty() {
        key.to_string()
    } else {
        format!("{at}.{key}")
    };
    match v.as_object().and_then(|o| o.get(key)) {
        Some(x) => Ok((x, field)),
        None => Err(bad(&field, "missing")),
    }
}

fn unhex(v: &Value, field: &str) -> Result<f64, Bad> {
    v.as_str()
        .filter(|s| s.len() == 16)
        .and_then(|s| u64::from_str_radix(s, 16).ok())
        .map(f64::from_bits)
        .ok_or_else(|| bad(field, "not the 16 hex digits of a number"))
}

fn hexes(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|x| hex(*x)).collect())
}

fn unhexes<const N: usize>(v: &Value, field: &str) -> Result<[f64; N], Bad> {
    let a = v
        .as_array()
        .filter(|a| a.len() == N)
        .ok_or_else(|| bad(field, &format!("not a list of {N} numbers")))?;
    let mut out = [0.0; N];
    for (i, (o, x)) in out.iter_mut().zip(a).enumerate() {
        *o = unhex(x, &format!("{field}[{i}]"))?;
    }
    Ok(out)
}

/// `v[key]` decoded by `f`.
fn field<T>(
    v: &Value,
    at: &str,
    key: &str,
    f: impl Fn(&Value, &str) -> Result<T, Bad>,
) -> Result<T, Bad> {
    let (x, name) = get(v, at, key)?;
    f(x, &name)
}

fn count(v: &Value, field: &str) -> Result<usize, Bad> {
    v.as_u64()
        .and_then(|n| usize::try_from(n).ok())
        .ok_or_else(|| bad(field, "not a whole number ≥ 0"))
}

fn text(v: &Value, field: &str) -> Result<String, Bad> {
    v.as_str()
        .map(str::to_string)
        .ok_or_else(|| bad(field, "not a string"))
}

fn encode_state(s: &RunState) -> Value {
    json!({
        "t": hex(s.t),
        "y": hexes(&s.y),
        "support_phase": hex(s.support_phase),
        "omega": hex(s.omega),
        "step_hint_s": s.step_hint_s.map(hex),
    })
}

fn decode_state(v: &Value, at: &str) -> Result<RunState, Bad> {
    Ok(RunState {
        t: field(v, at, "t", unhex)?,
        y: field(v, at, "y", unhexes::<10>)?,
        support_phase: field(v, at, "support_phase", unhex)?,
        omega: field(v, at, "omega", unhex)?,
        step_hint_s: field(v, at, "step_hint_s", opt_unhex)?,
    })
}

fn opt_hex(v: Option<f64>) -> Value {
    v.map_or(Value::Null, hex)
}

fn opt_unhex(v: &Value, field: &str) -> Result<Option<f64>, Bad> {
    match v {
        Value::Null => Ok(None),
        h => Ok(Some(unhex(h, field)?)),
    }
}

fn encode_diagnostics(d: &Diagnostics) -> Value {
    json!({
        "method": d.method.as_str(),
        "error_m": hexes(&d.error_m),
        "error_estimate": hex(d.error_estimate),
        "stable": d.stability.map(|s| s.stable),
        "max_multiplier": opt_hex(d.stability.map(|s| s.max_multiplier)),
        "phases": d.phases,
        "phase_spread": opt_hex(d.phase_spread),
        "phase_resolution_deg": opt_hex(d.phase_resolution_deg),
        "decay_rate_1_s": hex(d.decay_rate_1_s),
        "min_time_s": hex(d.min_time_s),
        "note": d.note,
    })
}

fn decode_diagnostics(v: &Value, at: &str) -> Result<Diagnostics, Bad> {
    let method = field(v, at, "method", |m, f| match m.as_str() {
        Some("shooting") => Ok(Method::Shooting),
        Some("transient") => Ok(Method::Transient),
        Some("torus") => Ok(Method::Torus),
        _ => Err(bad(f, "not shooting, transient or torus")),
    })?;
    let max_multiplier = field(v, at, "max_multiplier", opt_unhex)?;
    let stability = field(v, at, "stable", |s, f| match (s, max_multiplier) {
        (Value::Bool(stable), Some(max_multiplier)) => Ok(Some(OrbitStability {
            stable: *stable,
            max_multiplier,
        })),
        (Value::Null, None) => Ok(None),
        _ => Err(bad(f, "does not go with max_multiplier")),
    })?;
    Ok(Diagnostics {
        method,
        error_m: field(v, at, "error_m", unhexes::<5>)?,
        error_estimate: field(v, at, "error_estimate", unhex)?,
        stability,
        phases: field(v, at, "phases", count)?,
        phase_spread: field(v, at, "phase_spread", opt_unhex)?,
        phase_resolution_deg: field(v, at, "phase_resolution_deg", opt_unhex)?,
        decay_rate_1_s: field(v, at, "decay_rate_1_s", unhex)?,
        min_time_s: field(v, at, "min_time_s", unhex)?,
        note: field(v, at, "note", |n, f| match n {
            Value::Null => Ok(None),
            n => text(n, f).map(Some),
        })?,
    })
}

fn encode_result(r: &SteadyResult) -> Value {
    let (kind, message) = match &r.outcome {
        Outcome::Steady => ("steady", String::new()),
        Outcome::NotSteady => ("not_steady", String::new()),
        Outcome::Failed(m) => ("failed", m.to_string()),
    };
    json!({
        "omega_rad_s": hex(r.omega_rad_s),
        "p2p_m": hexes(&r.p2p_m),
        "min_m": hexes(&r.min_m),
        "max_m": hexes(&r.max_m),
        "mean_m": hexes(&r.mean_m),
        "rms_m": hexes(&r.rms_m),
        "outcome": kind,
        "message": message,
        "windows": r.windows,
        "window_s": hex(r.window_s),
        "simulated_s": hex(r.simulated_s),
        "rhs_evaluations": r.rhs_evaluations,
        "end": encode_state(&r.end),
        "diagnostics": encode_diagnostics(&r.diagnostics),
    })
}

fn decode_result(v: &Value, at: &str) -> Result<SteadyResult, Bad> {
    let message = field(v, at, "message", text)?;
    let outcome = field(v, at, "outcome", |o, f| match o.as_str() {
        Some("steady") => Ok(Outcome::Steady),
        Some("not_steady") => Ok(Outcome::NotSteady),
        Some("failed") => Ok(Outcome::Failed(Failure::Recorded(message.clone()))),
        _ => Err(bad(f, "not steady, not_steady or failed")),
    })?;
    Ok(SteadyResult {
        omega_rad_s: field(v, at, "omega_rad_s", unhex)?,
        p2p_m: field(v, at, "p2p_m", unhexes::<5>)?,
        min_m: field(v, at, "min_m", unhexes::<5>)?,
        max_m: field(v, at, "max_m", unhexes::<5>)?,
        mean_m: field(v, at, "mean_m", unhexes::<5>)?,
        rms_m: field(v, at, "rms_m", unhexes::<5>)?,
        outcome,
        windows: field(v, at, "windows", count)?,
        window_s: field(v, at, "window_s", unhex)?,
        simulated_s: field(v, at, "simulated_s", unhex)?,
        rhs_evaluations: field(v, at, "rhs_evaluations", count)?,
        end: field(v, at, "end", decode_state)?,
        diagnostics: field(v, at, "diagnostics", decode_diagnostics)?,
    })
}

fn direction_of(s: &str) -> Option<Direction> {
    match s {
        "up" => Some(Direction::Up),
        "down" => Some(Direction::Down),
        _ => None,
    }
}

/// The checkpoint being written by a running sweep.
pub struct Checkpoint {
    file: Mutex<std::fs::File>,
}

impl Checkpoint {
    /// Starts `dir/sweep.state.jsonl` with `fingerprint` and the points already finished
    /// (`restored`, when resuming), replacing an earlier file.
    pub fn create(dir: &Path, fingerprint: &Value, restored: &[Restored]) -> Result<Self> {
        let path = dir.join(STATE_FILE);
        let mut text = head_line(fingerprint)?;
        for r in restored {
            text.push_str(&line(&r.point, &r.carry, &r.row)?);
        }
        // a temporary file renamed into place (the old checkpoint stays whole until then),
        // appended to through the same handle: never reopened by name, so never through a link
        crate::folder::prepare(&path)?;
        let tmp = crate::folder::write::unique_temp(&path);
        let mut file = crate::folder::write::create_fresh(&tmp)?;
        let moved = file
            .write_all(text.as_bytes())
            .with_context(|| format!("cannot write {}", tmp.display()))
            .and_then(|()| {
                std::fs::rename(&tmp, &path)
                    .with_context(|| format!("cannot move {} into place", path.display()))
            });
        if moved.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        moved?;
        crate::folder::record(&path, None)?;
        Ok(Checkpoint {
            file: Mutex::new(file),
        })
    }

    /// Appends one finished point with its carry and CSV row.
    pub fn append(&self, p: &SweepPoint, carry: &RunState, row: &[String]) -> std::io::Result<()> {
        let text = line(p, carry, row).map_err(std::io::Error::other)?;
        let mut f = self.file.lock().expect("checkpoint lock");
        f.write_all(text.as_bytes())?;
        f.flush()
    }
}

/// The first line of the checkpoint: the fingerprint and `sha256`, the
/// [`content_sha`](crate::digest::content_sha) of the line without it.
fn head_line(fingerprint: &Value) -> Result<String> {
    let mut v = json!({ "fingerprint": fingerprint });
    v["sha256"] = Value::String(crate::digest::content_sha(&v));
    let mut s = serde_json::to_string(&v)?;
    s.push('\n');
    Ok(s)
}

/// One line of the checkpoint: the point, its carry and row, and `sha256`, the
/// [`content_sha`](crate::digest::content_sha) of the line without it.
fn line(p: &SweepPoint, carry: &RunState, row: &[String]) -> Result<String> {
    let mut v = json!({
        "direction": p.direction.as_str(),
        "index": p.index,
        "wall_s": p.wall_s,
        "row": row,
        "result": encode_result(&p.result),
        "carry": encode_state(carry),
    });
    let sha = crate::digest::content_sha(&v);
    v["sha256"] = Value::String(sha);
    let mut s = serde_json::to_string(&v)?;
    s.push('\n');
    Ok(s)
}

/// A finished point read back from a checkpoint.
#[derive(Debug, Clone)]
pub struct Restored {
    /// The point.
    pub point: SweepPoint,
    /// The state its direction's next point starts from.
    pub carry: RunState,
    /// Its CSV row as written.
    pub row: Vec<String>,
}

/// Reads the checkpoint of `dir` for a run with `fingerprint`: the finished points and where
/// each direction resumes. The file is untrusted input: a missing checkpoint, one of another
/// run, and a line that is not one the run wrote (unreadable, not matching its content hash, a
/// field that is not what it should be, a point out of its direction's order or outside the
/// grid) are the user's error (exit 2) naming the file, the line and the field. Only a last line
/// without its end of line, cut short by a kill, is left out.
pub fn read(
    dir: &Path,
    fingerprint: &Value,
    rest: RunState,
) -> Result<(Vec<Restored>, Vec<Resume>)> {
    let path = dir.join(STATE_FILE);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        ConfigError(format!(
            "--resume: no sweep to resume in {} ({}: {e})",
            dir.display(),
            STATE_FILE
        ))
    })?;
    // every line the run finished writing: the last without its newline was cut short
    let mut lines: Vec<&str> = text.split('\n').collect();
    lines.pop();
    let head: Value = lines
        .first()
        .and_then(|l| serde_json::from_str(l).ok())
        .filter(|h: &Value| h.get("fingerprint").is_some())
        .ok_or_else(|| ConfigError(format!("--resume: {} is not a checkpoint", path.display())))?;
    let mut saved = head;
    check_sha(&mut saved).map_err(|(field, why)| {
        ConfigError(format!(
            "--resume: {}: line 1: {field}: {why} (not as the sweep wrote it); run without \
             --resume to start over",
            path.display()
        ))
    })?;
    same_run(dir, &saved["fingerprint"], fingerprint)?;
    let grid = fingerprint["grid_rad_s"].as_array().map_or(0, Vec::len);
    let width = fingerprint["header"].as_array().map_or(0, Vec::len);
    let mut kept: Vec<Restored> = Vec::new();
    let mut resume: Vec<Resume> = Vec::new();
    for (k, l) in lines.iter().enumerate().skip(1) {
        let wrong = |(field, why): Bad| {
            ConfigError(format!(
                "--resume: {}: line {}: {field}: {why} (not as the sweep wrote it); run without \
                 --resume to start over",
                path.display(),
                k + 1
            ))
        };
        let r = restore(l, grid, width).map_err(wrong)?;
        let dir_str = r.point.direction.as_str();
        let wanted = fingerprint["directions"]
            .as_array()
            .is_some_and(|d| d.iter().any(|x| x.as_str() == Some(dir_str)));
        if !wanted {
            return Err(wrong(bad("direction", "not a direction of this sweep")).into());
        }
        let next = kept
            .iter()
            .filter(|o| o.point.direction == r.point.direction)
            .count();
        if r.point.index != next {
            let why = format!(
                "{}, the {dir_str} sweep's next point is {next}",
                r.point.index
            );
            return Err(wrong(bad("index", &why)).into());
        }
        kept.push(r);
    }
    for d in [Direction::Up, Direction::Down] {
        let mine: Vec<&Restored> = kept.iter().filter(|r| r.point.direction == d).collect();
        resume.push(Resume {
            direction: d,
            next_index: mine.len(),
            state: mine.last().map_or(rest, |r| r.carry),
        });
    }
    Ok((kept, resume))
}

/// The checkpoint's fingerprint must be this run's (`--resume` with other settings is refused,
/// naming the settings that differ).
fn same_run(dir: &Path, saved: &Value, fingerprint: &Value) -> Result<(), ConfigError> {
    if saved == fingerprint {
        return Ok(());
    }
    let differs: Vec<&str> = [
        "config",
        "grid_rad_s",
        "directions",
        "start",
        "steady",
        "header",
    ]
    .into_iter()
    .filter(|k| saved.get(*k) != fingerprint.get(*k))
    .collect();
    Err(ConfigError(format!(
        "--resume: the sweep in {} was run with other settings ({} differ); give the same \
         configuration and options, or run without --resume",
        dir.display(),
        differs.join(", ")
    )))
}

/// Takes the `sha256` out of a line's object and checks the rest against it.
fn check_sha(v: &mut Value) -> Result<(), Bad> {
    let sha = match v.as_object_mut().map(|o| o.remove("sha256")) {
        None => return Err(bad("(line)", "not an object")),
        Some(None) => return Err(bad("sha256", "missing")),
        Some(Some(s)) => s,
    };
    let fits = sha.as_str().is_some_and(crate::digest::is_sha)
        && sha.as_str() == Some(crate::digest::content_sha(v).as_str());
    if !fits {
        return Err(bad("sha256", "the line does not match its content hash"));
    }
    Ok(())
}

/// One point's line: JSON that matches its content hash, a point of the grid (`grid` points)
/// with a row of `width` cells, its result and carry.
fn restore(line: &str, grid: usize, width: usize) -> Result<Restored, Bad> {
    let mut v: Value =
        serde_json::from_str(line).map_err(|e| bad("(line)", &format!("not JSON: {e}")))?;
    check_sha(&mut v)?;
    let direction = field(&v, "", "direction", |d, f| {
        d.as_str()
            .and_then(direction_of)
            .ok_or_else(|| bad(f, "not up or down"))
    })?;
    let index = field(&v, "", "index", count)?;
    if index >= grid {
        return Err(bad(
            "index",
            &format!("{index}, the grid has {grid} points"),
        ));
    }
    let row = field(&v, "", "row", |r, f| {
        let cells = r
            .as_array()
            .filter(|a| a.len() == width)
            .ok_or_else(|| bad(f, &format!("not a list of {width} cells")))?;
        cells
            .iter()
            .enumerate()
            .map(|(i, c)| text(c, &format!("{f}[{i}]")))
            .collect::<Result<Vec<_>, _>>()
    })?;
    let wall_s = field(&v, "", "wall_s", |w, f| {
        w.as_f64()
            .filter(|w| w.is_finite() && *w >= 0.0)
            .ok_or_else(|| bad(f, "not a time in seconds"))
    })?;
    Ok(Restored {
        point: SweepPoint {
            direction,
            index,
            result: field(&v, "", "result", decode_result)?,
            wall_s,
        },
        carry: field(&v, "", "carry", decode_state)?,
        row,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_and_states_round_trip_bit_for_bit() {
        let s = RunState {
            t: 0.1 + 0.2,
            y: [
                1e-300,
                -0.0,
                f64::MIN_POSITIVE,
                1.0 / 3.0,
                5e-6,
                1.0,
                2.0,
                3.0,
                4.0,
                5.0,
            ],
            support_phase: -1.234_567_890_123_456_7,
            omega: f64::NAN,
            step_hint_s: Some(1.0e-5 / 3.0),
        };
        let d = decode_state(&encode_state(&s), "carry").unwrap();
        assert_eq!(d.t.to_bits(), s.t.to_bits());
        assert_eq!(d.omega.to_bits(), s.omega.to_bits());
        for (a, b) in d.y.iter().zip(&s.y) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        assert_eq!(d.step_hint_s, s.step_hint_s);
        let r = SteadyResult {
            omega_rad_s: 1234.5,
            p2p_m: [1.0, 2.0, 3.0, 4.0, 5.0],
            min_m: [0.1; 5],
            max_m: [0.2; 5],
            mean_m: [0.3; 5],
            rms_m: [0.4; 5],
            outcome: Outcome::Failed(Failure::Recorded("step size underflow at t = 1".into())),
            windows: 7,
            window_s: 0.01,
            simulated_s: 0.07,
            rhs_evaluations: 12345,
            end: RunState {
                omega: 2.0,
                step_hint_s: None,
                ..s
            },
            diagnostics: Diagnostics {
                method: Method::Shooting,
                error_m: [1e-9, 2e-9, 3e-9, 4e-9, 5e-9],
                error_estimate: 1.0 / 7.0,
                stability: Some(OrbitStability {
                    stable: true,
                    max_multiplier: 0.987_654_321,
                }),
                phases: 24,
                phase_spread: Some(0.25),
                phase_resolution_deg: Some(15.0),
                decay_rate_1_s: 8.39,
                min_time_s: 1.0 / 8.39,
                note: Some("shooting converged after 0.1 s of marching".into()),
            },
        };
        assert_eq!(decode_result(&encode_result(&r), "result").unwrap(), r);
    }
}
