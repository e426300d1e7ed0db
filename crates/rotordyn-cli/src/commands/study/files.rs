//! The study's files: `study.csv`, `study_points.csv`, `study.json` and the map, written from
//! the plan and the finished points alike by an unsharded run and by `rotordyn merge` (so the
//! two agree byte for byte, apart from the fields named `wall_s`); and the shard file.

use super::map::HeatMap;
pub use super::record::{Plan, PlanKey};
use super::record::{PointOutcome, PointResult};
use super::summary::{summarize, PointSummary};
use anyhow::{bail, Context, Result};
use rotordyn_io::output::{csv_row, csv_string, num, write_atomic};
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::path::Path;

/// The canonical order, as `study.json` states it.
pub const ORDER: &str = "Cartesian product of study.vary in the order the study file writes \
                         the keys, the last key fastest; study_index from 0";

/// A shard file: block `shard` of `shards` of the canonical order, with its finished points.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardFile {
    /// Always `rotordyn-study-shard`.
    pub kind: String,
    /// 1-based index.
    pub shard: usize,
    /// Number of shards.
    pub shards: usize,
    /// The study's configuration hash.
    pub hash: String,
    /// First study index of the block.
    pub first: usize,
    /// One past the last.
    pub end: usize,
    /// The study.
    pub plan: Plan,
    /// The block's points, in order.
    pub points: Vec<PointResult>,
    /// SHA-256 of the JSON of `points` ([`content_sha`](super::trust::content_sha)): what
    /// `rotordyn merge` checks them against.
    pub points_sha256: String,
}

/// The kind tag of shard files.
pub const SHARD_KIND: &str = "rotordyn-study-shard";

/// The shard file's name: `shard-0002-of-0003.json`.
pub fn shard_name(i: usize, n: usize) -> String {
    format!("shard-{i:04}-of-{n:04}.json")
}

/// Study indices of shard `i` (1-based) of `n` over `total` points: a contiguous block,
/// `[⌊(i−1)·total/n⌋, ⌊i·total/n⌋)`.
pub fn shard_range(i: usize, n: usize, total: usize) -> std::ops::Range<usize> {
    ((i - 1) * total / n)..(i * total / n)
}

/// The header of `study.csv`: `study_index`, the varied keys, the analysis's columns.
fn study_header(plan: &Plan, points: &[PointResult]) -> Result<Vec<String>> {
    let mut analysis: Option<&Vec<String>> = None;
    for p in points.iter().filter(|p| !p.header.is_empty()) {
        match analysis {
            None => analysis = Some(&p.header),
            Some(h) if h != &p.header => bail!(
                "study point {} has the columns {:?}, point {} had {:?}",
                p.study_index,
                p.header,
                points[0].study_index,
                h
            ),
            _ => {}
        }
    }
    Ok(std::iter::once("study_index".to_string())
        .chain(plan.vary.iter().map(|v| v.key.clone()))
        .chain(analysis.into_iter().flatten().cloned())
        .collect())
}

/// The rows of one point in `study.csv`.
pub fn study_rows(plan: &Plan, p: &PointResult) -> Vec<Vec<String>> {
    let lead: Vec<String> = std::iter::once(p.study_index.to_string())
        .chain(plan.vary.iter().zip(&p.values).map(|(k, &v)| k.show(v)))
        .collect();
    p.rows
        .iter()
        .map(|r| lead.iter().cloned().chain(r.iter().cloned()).collect())
        .collect()
}

/// Streams `study.csv` rows into `study.csv.partial` while a run goes on.
pub struct Stream {
    file: std::fs::File,
    header_written: bool,
}

impl Stream {
    /// Starts `study.csv.partial` in `out`.
    pub fn create(out: &Path) -> Result<Self> {
        let path = rotordyn_io::output::temp_path(&out.join("study.csv"));
        let file = rotordyn_io::output::create_stream(&path)?;
        Ok(Stream {
            file,
            header_written: false,
        })
    }

    /// Appends a finished point's rows (the header with the first point that has rows).
    pub fn push(&mut self, plan: &Plan, p: &PointResult) -> Result<()> {
        use std::io::Write;
        if !self.header_written && !p.header.is_empty() {
            let h = study_header(plan, std::slice::from_ref(p))?;
            self.file.write_all(csv_row(&h)?.as_bytes())?;
            self.header_written = true;
        }
        for r in study_rows(plan, p) {
            self.file.write_all(csv_row(&r)?.as_bytes())?;
        }
        self.file.flush()?;
        Ok(())
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), num)
}

/// Writes `study.csv`, `study_points.csv`, `study.json` and, for two varied keys, the map
/// `study_map.svg/png` into `out`, from the plan and the points done (in any order). Returns the
/// `study.json` value.
pub fn finish(out: &Path, plan: &Plan, points: &[PointResult]) -> Result<serde_json::Value> {
    let mut points: Vec<PointResult> = points.to_vec();
    points.sort_by_key(|p| p.study_index);
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let header = study_header(plan, &points)?;
    let rows: Vec<Vec<String>> = points.iter().flat_map(|p| study_rows(plan, p)).collect();
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    write_atomic(&out.join("study.csv"), csv_string(&h, &rows)?.as_bytes())?;
    rotordyn_io::output::remove_output(&rotordyn_io::output::temp_path(&out.join("study.csv")))?;

    let summaries: Vec<PointSummary> = points.iter().map(summarize).collect();
    let (ph, prow) = points_table(plan, &points, &summaries);
    let phr: Vec<&str> = ph.iter().map(String::as_str).collect();
    write_atomic(
        &out.join("study_points.csv"),
        csv_string(&phr, &prow)?.as_bytes(),
    )?;

    let mut files = vec!["study.csv", "study_points.csv", "study.json"];
    let map = if plan.vary.len() == 2 && summaries.iter().any(|s| s.max_p2p.is_some()) {
        draw_map(out, plan, &points, &summaries)?;
        files.extend(["study_map.svg", "study_map.png"]);
        json!({"file": "study_map", "x": plan.vary[1].key, "y": plan.vary[0].key, "value": "max_p2p"})
    } else {
        serde_json::Value::Null
    };
    let failed = points
        .iter()
        .filter(|p| p.outcome == PointOutcome::Failed)
        .count();
    let meta = json!({
        "kind": "rotordyn-study",
        "version": plan.version,
        "hash": plan.hash,
        "analysis": plan.analysis,
        "command": plan.command,
        "options": plan.options,
        "vary": plan.vary,
        "order": ORDER,
        "grid": (0..plan.points).map(|i| grid_values(plan, i)).collect::<Vec<_>>(),
        "config": plan.config,
        "points_total": plan.points,
        "points_done": points.len(),
        "points_failed": failed,
        "complete": points.len() == plan.points,
        "columns": header,
        "rows": rows.len(),
        "map": map,
        "points": points.iter().zip(&summaries).map(|(p, s)| json!({
            "study_index": p.study_index,
            "values": plan.vary.iter().zip(&p.values).map(|(k, v)| (k.key.clone(), json!(v))).collect::<serde_json::Map<_, _>>(),
            "folder": format!("points/{:06}", p.study_index),
            "outcome": outcome_str(p.outcome),
            "exit_code": p.exit_code,
            "message": p.message,
            "rows": p.rows.len(),
            "summary": s,
            "info": p.info,
            "wall_s": p.wall_s,
        })).collect::<Vec<_>>(),
        "wall_s": points.iter().map(|p| p.wall_s).sum::<f64>(),
        "files": files,
    });
    write_atomic(
        &out.join("study.json"),
        serde_json::to_string_pretty(&meta)?.as_bytes(),
    )?;
    Ok(meta)
}

/// `study_points.csv`: one row per point with its varied values, outcome and summary.
fn points_table(
    plan: &Plan,
    points: &[PointResult],
    summaries: &[PointSummary],
) -> (Vec<String>, Vec<Vec<String>>) {
    let mut ph: Vec<String> = vec!["study_index".into()];
    ph.extend(plan.vary.iter().map(|v| v.key.clone()));
    ph.extend(
        [
            "outcome",
            "exit_code",
            "rows",
            "max_p2p",
            "max_p2p_coordinate",
            "max_p2p_omega_bar",
            "max_p2p_curve",
            "stability_rows",
            "unstable_rows",
            "stability_changes",
            "stability_changes_omega_bar",
            "events",
            "natural_omega_bars",
            "message",
        ]
        .map(String::from),
    );
    let prow: Vec<Vec<String>> = points
        .iter()
        .zip(summaries)
        .map(|(p, s)| {
            let mut r: Vec<String> = vec![p.study_index.to_string()];
            r.extend(plan.vary.iter().zip(&p.values).map(|(k, &v)| k.show(v)));
            r.push(outcome_str(p.outcome).into());
            r.push(p.exit_code.map_or(String::new(), |c| c.to_string()));
            r.push(p.rows.len().to_string());
            r.push(opt(s.max_p2p));
            r.push(s.max_p2p_coordinate.clone().unwrap_or_default());
            r.push(opt(s.max_p2p_omega_bar));
            r.push(s.max_p2p_curve.clone().unwrap_or_default());
            r.push(s.stability_rows.to_string());
            r.push(s.unstable_rows.to_string());
            r.push(s.stability_changes.len().to_string());
            r.push(
                s.stability_changes
                    .iter()
                    .map(|c| format!("{}@{}", c.kind, num(c.omega_bar)))
                    .collect::<Vec<_>>()
                    .join(";"),
            );
            r.push(
                s.events
                    .iter()
                    .map(|e| format!("{}@{}", e.kind, num(e.omega_bar)))
                    .collect::<Vec<_>>()
                    .join(";"),
            );
            r.push(
                s.natural_omega_bars
                    .iter()
                    .map(|w| num(*w))
                    .collect::<Vec<_>>()
                    .join(";"),
            );
            r.push(p.message.clone());
            r
        })
        .collect();
    (ph, prow)
}

/// The varied values of point `index` of the canonical order (last key fastest).
pub fn grid_values(plan: &Plan, index: usize) -> Vec<f64> {
    let mut rest = index;
    let mut v = vec![0.0; plan.vary.len()];
    for (k, key) in plan.vary.iter().enumerate().rev() {
        v[k] = key.values[rest % key.values.len()];
        rest /= key.values.len();
    }
    v
}

fn outcome_str(o: PointOutcome) -> &'static str {
    match o {
        PointOutcome::Ok => "ok",
        PointOutcome::Failed => "failed",
    }
}

fn draw_map(
    out: &Path,
    plan: &Plan,
    points: &[PointResult],
    summaries: &[PointSummary],
) -> Result<()> {
    let (ky, kx) = (&plan.vary[0], &plan.vary[1]);
    let (ny, nx) = (ky.values.len(), kx.values.len());
    let mut values = vec![vec![None; nx]; ny];
    let mut stable = vec![vec![None; nx]; ny];
    for (p, s) in points.iter().zip(summaries) {
        let (iy, ix) = (p.study_index / nx, p.study_index % nx);
        values[iy][ix] = s.max_p2p;
        stable[iy][ix] = s.all_stable();
    }
    HeatMap {
        title: format!("Largest p2p of the {} over the study", plan.analysis),
        x_label: kx.key.clone(),
        y_label: ky.key.clone(),
        value_label: "largest p2p / z0 (µm: linear bearings)".into(),
        xs: kx.values.clone(),
        ys: ky.values.clone(),
        values,
        stable,
    }
    .save(&out.join("study_map"), (1000, 720))
}
