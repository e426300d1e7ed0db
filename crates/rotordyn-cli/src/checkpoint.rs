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

use crate::config::ConfigError;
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

fn unhex(v: &Value) -> Option<f64> {
    u64::from_str_radix(v.as_str()?, 16)
        .ok()
        .map(f64::from_bits)
}

fn hexes(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|x| hex(*x)).collect())
}

fn unhexes<const N: usize>(v: &Value) -> Option<[f64; N]> {
    let a = v.as_array()?;
    if a.len() != N {
        return None;
    }
    let mut out = [0.0; N];
    for (o, x) in out.iter_mut().zip(a) {
        *o = unhex(x)?;
    }
    Some(out)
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

fn decode_state(v: &Value) -> Option<RunState> {
    Some(RunState {
        t: unhex(&v["t"])?,
        y: unhexes::<10>(&v["y"])?,
        support_phase: unhex(&v["support_phase"])?,
        omega: unhex(&v["omega"])?,
        step_hint_s: match &v["step_hint_s"] {
            Value::Null => None,
            h => Some(unhex(h)?),
        },
    })
}

fn opt_hex(v: Option<f64>) -> Value {
    v.map_or(Value::Null, hex)
}

fn opt_unhex(v: &Value) -> Option<Option<f64>> {
    match v {
        Value::Null => Some(None),
        h => Some(Some(unhex(h)?)),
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

fn decode_diagnostics(v: &Value) -> Option<Diagnostics> {
    let method = match v["method"].as_str()? {
        "shooting" => Method::Shooting,
        "transient" => Method::Transient,
        "torus" => Method::Torus,
        _ => return None,
    };
    let stability = match (&v["stable"], opt_unhex(&v["max_multiplier"])?) {
        (Value::Bool(stable), Some(max_multiplier)) => Some(OrbitStability {
            stable: *stable,
            max_multiplier,
        }),
        _ => None,
    };
    Some(Diagnostics {
        method,
        error_m: unhexes::<5>(&v["error_m"])?,
        error_estimate: unhex(&v["error_estimate"])?,
        stability,
        phases: v["phases"].as_u64()? as usize,
        phase_spread: opt_unhex(&v["phase_spread"])?,
        phase_resolution_deg: opt_unhex(&v["phase_resolution_deg"])?,
        decay_rate_1_s: unhex(&v["decay_rate_1_s"])?,
        min_time_s: unhex(&v["min_time_s"])?,
        note: v["note"].as_str().map(str::to_string),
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

fn decode_result(v: &Value) -> Option<SteadyResult> {
    let outcome = match v["outcome"].as_str()? {
        "steady" => Outcome::Steady,
        "not_steady" => Outcome::NotSteady,
        "failed" => Outcome::Failed(Failure::Recorded(v["message"].as_str()?.to_string())),
        _ => return None,
    };
    Some(SteadyResult {
        omega_rad_s: unhex(&v["omega_rad_s"])?,
        p2p_m: unhexes::<5>(&v["p2p_m"])?,
        min_m: unhexes::<5>(&v["min_m"])?,
        max_m: unhexes::<5>(&v["max_m"])?,
        mean_m: unhexes::<5>(&v["mean_m"])?,
        rms_m: unhexes::<5>(&v["rms_m"])?,
        outcome,
        windows: v["windows"].as_u64()? as usize,
        window_s: unhex(&v["window_s"])?,
        simulated_s: unhex(&v["simulated_s"])?,
        rhs_evaluations: v["rhs_evaluations"].as_u64()? as usize,
        end: decode_state(&v["end"])?,
        diagnostics: decode_diagnostics(&v["diagnostics"])?,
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
        let mut text = serde_json::to_string(&json!({ "fingerprint": fingerprint }))?;
        text.push('\n');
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

fn line(p: &SweepPoint, carry: &RunState, row: &[String]) -> Result<String> {
    let mut s = serde_json::to_string(&json!({
        "direction": p.direction.as_str(),
        "index": p.index,
        "wall_s": p.wall_s,
        "row": row,
        "result": encode_result(&p.result),
        "carry": encode_state(carry),
    }))?;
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

/// Reads the checkpoint of `dir` for a run with `fingerprint`: the finished points (per
/// direction the longest run of indices from 0) and where each direction resumes. A missing
/// checkpoint or one of another run is the user's error (exit 2).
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
    let mut lines = text.lines();
    let head: Value = lines
        .next()
        .and_then(|l| serde_json::from_str(l).ok())
        .ok_or_else(|| ConfigError(format!("--resume: {} is not a checkpoint", path.display())))?;
    let saved = &head["fingerprint"];
    if saved != fingerprint {
        let differs: Vec<&str> = [
            "config",
            "grid_rad_s",
            "directions",
            "start",
            "steady",
            "header",
        ]
        .into_iter()
        .filter(|k| saved[*k] != fingerprint[*k])
        .collect();
        return Err(ConfigError(format!(
            "--resume: the sweep in {} was run with other settings ({} differ); give the same \
             configuration and options, or run without --resume",
            dir.display(),
            differs.join(", ")
        ))
        .into());
    }
    let mut restored: Vec<Restored> = Vec::new();
    for l in lines {
        // a line cut short by a kill, or anything else unreadable, ends the usable record
        let Ok(v) = serde_json::from_str::<Value>(l) else {
            break;
        };
        let parsed = (|| {
            let direction = direction_of(v["direction"].as_str()?)?;
            let index = v["index"].as_u64()? as usize;
            let row = v["row"]
                .as_array()?
                .iter()
                .map(|c| c.as_str().map(str::to_string))
                .collect::<Option<Vec<_>>>()?;
            Some(Restored {
                point: SweepPoint {
                    direction,
                    index,
                    result: decode_result(&v["result"])?,
                    wall_s: v["wall_s"].as_f64().unwrap_or(0.0),
                },
                carry: decode_state(&v["carry"])?,
                row,
            })
        })();
        match parsed {
            Some(r) => restored.push(r),
            None => break,
        }
    }
    let mut kept = Vec::new();
    let mut resume = Vec::new();
    for d in [Direction::Up, Direction::Down] {
        let mut next = 0;
        let mut carry = rest;
        for r in restored.iter().filter(|r| r.point.direction == d) {
            if r.point.index != next {
                break;
            }
            next += 1;
            carry = r.carry;
            kept.push(r.clone());
        }
        resume.push(Resume {
            direction: d,
            next_index: next,
            state: carry,
        });
    }
    Ok((kept, resume))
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
        let d = decode_state(&encode_state(&s)).unwrap();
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
        assert_eq!(decode_result(&encode_result(&r)).unwrap(), r);
    }
}
