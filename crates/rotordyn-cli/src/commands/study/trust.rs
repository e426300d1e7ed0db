//! The study's files read back as untrusted input: the shard files `rotordyn merge` reads and
//! the `point.json` records `--resume` keeps. Each field is checked before it is used (sizes
//! before anything is allocated, indices before anything is indexed), the plan against its own
//! hash (recomputed from its content) and the points against the SHA-256 of their JSON
//! recorded beside them, so an edited or damaged file is refused with its name and the field,
//! never trusted and never a panic.

use super::record::{Plan, PlanKey};
use super::record::{PointOutcome, PointResult};
use rotordyn_io::error::ConfigError;
use rotordyn_io::validate::{grid_size, MAX_LIST};

pub use rotordyn_io::digest::{content_sha, is_sha};

/// The study's configuration hash: SHA-256 of the canonical JSON of the tool version, the
/// study (`analysis`, `options`, `command`, `vary`) and the merged configuration.
pub fn study_hash(version: &str, study: &serde_json::Value, config: &serde_json::Value) -> String {
    let canonical = serde_json::json!({
        "version": version,
        "study": study,
        "config": config,
    });
    content_sha(&canonical)
}

fn bad(file: &str, field: &str, why: impl std::fmt::Display) -> ConfigError {
    ConfigError(format!("{file}: {field}: {why}"))
}

/// A plan read back from `file` (field `at`, e.g. `plan`): its keys and values within the
/// limits, its point count the product of their value counts, and its hash that of its content.
pub fn check_plan(file: &str, at: &str, plan: &Plan) -> Result<(), ConfigError> {
    if !is_sha(&plan.hash) {
        return Err(bad(
            file,
            &format!("{at}.hash"),
            "not a SHA-256 (64 hex digits)",
        ));
    }
    if super::spec::Analysis::parse(&plan.analysis).is_none() {
        return Err(bad(
            file,
            &format!("{at}.analysis"),
            "not an analysis of a study",
        ));
    }
    if plan.command.first() != Some(&plan.analysis) {
        return Err(bad(
            file,
            &format!("{at}.command"),
            "does not start with the analysis",
        ));
    }
    rotordyn_io::validate::list_len(&format!("{file}: {at}.vary"), plan.vary.len())?;
    for (k, key) in plan.vary.iter().enumerate() {
        check_key(file, &format!("{at}.vary[{k}]"), key)?;
        if plan.vary[..k].iter().any(|o| o.key == key.key) {
            return Err(bad(file, &format!("{at}.vary[{k}].key"), "given twice"));
        }
    }
    let counts: Vec<(&str, usize)> = plan
        .vary
        .iter()
        .map(|v| (v.key.as_str(), v.values.len()))
        .collect();
    let total = grid_size(&format!("{file}: {at}.vary"), &counts)?;
    if plan.points != total {
        return Err(bad(
            file,
            &format!("{at}.points"),
            format!("{} points, the varied keys give {total}", plan.points),
        ));
    }
    let study = serde_json::json!({
        "analysis": plan.analysis,
        "options": plan.options,
        "command": plan.command,
        "vary": plan.vary.iter().map(|v| serde_json::json!({"key": v.key, "values": v.values})).collect::<Vec<_>>(),
    });
    if study_hash(&plan.version, &study, &plan.config) != plan.hash {
        return Err(bad(
            file,
            at,
            "its content does not match its hash (the file was edited or damaged)",
        ));
    }
    Ok(())
}

/// One varied key of a plan: 1 … [`MAX_LIST`] finite values, whole numbers (within ±2⁵³) for
/// an integer key.
fn check_key(file: &str, at: &str, key: &PlanKey) -> Result<(), ConfigError> {
    if key.key.is_empty() {
        return Err(bad(file, &format!("{at}.key"), "empty"));
    }
    let n = key.values.len();
    if n == 0 || n > MAX_LIST {
        return Err(bad(
            file,
            &format!("{at}.values"),
            format!("{n} values, need 1 to {MAX_LIST}"),
        ));
    }
    let whole = |v: f64| v.fract() == 0.0 && v.abs() <= 9_007_199_254_740_992.0;
    if let Some((i, v)) = key
        .values
        .iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite() || (key.integer && !whole(**v)))
    {
        return Err(bad(
            file,
            &format!("{at}.values[{i}]"),
            format!("{v} is not a value of this key"),
        ));
    }
    Ok(())
}

/// What a point read back must be: point `index` of the study `hash`, with its `values`.
pub struct Expect<'a> {
    /// Its place in the canonical order.
    pub index: usize,
    /// The varied values there.
    pub values: &'a [f64],
    /// The study's configuration hash.
    pub hash: &'a str,
    /// The analysis is `orbit`, the one whose points carry the command's JSON summary.
    pub orbit: bool,
}

/// A point read back from `file` (field `at`): the point `want` describes, an outcome that
/// agrees with its exit status, every row as wide as the header, a finite time.
pub fn check_point(
    file: &str,
    at: &str,
    p: &PointResult,
    want: &Expect<'_>,
) -> Result<(), ConfigError> {
    let field = |f: &str| format!("{at}.{f}");
    if p.study_index != want.index {
        return Err(bad(
            file,
            &field("study_index"),
            format!("{}, expected {}", p.study_index, want.index),
        ));
    }
    if p.hash != want.hash {
        return Err(bad(file, &field("hash"), "not the study's hash"));
    }
    let same = p.values.len() == want.values.len()
        && p.values
            .iter()
            .zip(want.values)
            .all(|(a, b)| a.to_bits() == b.to_bits());
    if !same {
        return Err(bad(
            file,
            &field("values"),
            format!("{:?}, the grid has {:?} there", p.values, want.values),
        ));
    }
    check_outcome(file, at, p)?;
    if let Some(i) = p.rows.iter().position(|r| r.len() != p.header.len()) {
        return Err(bad(
            file,
            &field(&format!("rows[{i}]")),
            format!(
                "{} cells, the header has {}",
                p.rows[i].len(),
                p.header.len()
            ),
        ));
    }
    if p.info.is_some() && !want.orbit {
        return Err(bad(file, &field("info"), "only an orbit's point has one"));
    }
    if !(p.wall_s.is_finite() && p.wall_s >= 0.0) {
        return Err(bad(file, &field("wall_s"), "not a time in seconds"));
    }
    Ok(())
}

/// `ok` with exit status 0 and no message; `failed` with a status the study records (not 0, 2
/// or 130, which are success, a refusal and an interruption).
fn check_outcome(file: &str, at: &str, p: &PointResult) -> Result<(), ConfigError> {
    let fits = match p.outcome {
        PointOutcome::Ok => p.exit_code == Some(0) && p.message.is_empty(),
        PointOutcome::Failed => {
            matches!(p.exit_code, Some(c) if c != 0 && c != 2 && c != crate::interrupt::EXIT_INTERRUPTED as i32)
        }
    };
    if !fits {
        return Err(bad(
            file,
            &format!("{at}.exit_code"),
            format!("{:?} does not go with its outcome", p.exit_code),
        ));
    }
    Ok(())
}
