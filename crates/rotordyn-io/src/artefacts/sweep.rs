//! The sweep's artefacts: `sweep.csv` (streamed into `sweep.csv.partial` with the checkpoint
//! as points finish, then written in canonical order), `sweep.json` and the frequency-response
//! charts `sweep_<coord>.svg/png`.

use super::COORDS;
use crate::error::ConfigError;
use crate::output::{csv_row, csv_string, write_atomic};
use crate::plot::{Chart, LineStyle, Marker, Series};
use crate::table::{Cell, Kind, Table};
use anyhow::{Context, Result};
use indicatif::ProgressBar;
use rotordyn::analysis::modes::ModalResult;
use rotordyn::analysis::steady::{Method, Outcome};
use rotordyn::analysis::sweep::{Direction, PointDone, SweepOptions, SweepPoint};
use rotordyn::model::system::RotorBearingSystem;
use serde_json::json;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The CSV header of a sweep.
pub const HEADER: [&str; 25] = [
    "direction",
    "index",
    "omega_bar",
    "omega_rad_s",
    "p2p_xA",
    "p2p_yA",
    "p2p_xB",
    "p2p_yB",
    "p2p_zA",
    "steady",
    "outcome",
    "windows",
    "window_s",
    "simulated_s",
    "rhs_evaluations",
    "method",
    "error_estimate",
    "stable",
    "max_multiplier",
    "phases",
    "phase_spread",
    "phase_resolution_deg",
    "decay_rate_1_s",
    "min_time_s",
    "message",
];

/// The type of each column of [`HEADER`].
pub const KINDS: [Kind; 25] = [
    Kind::Text,
    Kind::Int,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Bool,
    Kind::Text,
    Kind::Int,
    Kind::Float,
    Kind::Float,
    Kind::Int,
    Kind::Text,
    Kind::Float,
    Kind::OptBool,
    Kind::Float,
    Kind::Int,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Text,
];

fn cells(p: &SweepPoint, w1: f64, z0: f64) -> Vec<Cell> {
    let r = &p.result;
    let mut v = vec![
        Cell::text(p.direction.as_str()),
        Cell::count(p.index),
        Cell::num(r.omega_rad_s / w1),
        Cell::num(r.omega_rad_s),
    ];
    let failed = matches!(r.outcome, Outcome::Failed(_));
    v.extend(
        r.p2p_m
            .iter()
            .map(|x| Cell::Float((!failed).then_some(x / z0))),
    );
    v.push(Cell::flag(r.outcome == Outcome::Steady));
    v.push(Cell::text(r.outcome.as_str()));
    v.push(Cell::count(r.windows));
    v.push(Cell::num(r.window_s));
    v.push(Cell::num(r.simulated_s));
    v.push(Cell::count(r.rhs_evaluations));
    let d = &r.diagnostics;
    v.push(Cell::text(d.method.as_str()));
    v.push(Cell::Float((!failed).then_some(d.error_estimate)));
    v.push(Cell::Bool(d.stability.map(|s| s.stable)));
    v.push(Cell::Float(d.stability.map(|s| s.max_multiplier)));
    v.push(Cell::count(d.phases));
    v.push(Cell::Float(d.phase_spread));
    v.push(Cell::Float(d.phase_resolution_deg));
    v.push(Cell::num(d.decay_rate_1_s));
    v.push(Cell::num(d.min_time_s));
    v.push(Cell::text(match (&r.outcome, &d.note) {
        (Outcome::Failed(m), _) => m.to_string(),
        (_, Some(n)) => n.clone(),
        _ => String::new(),
    }));
    v
}

/// `sweep.csv` of `points` (in the order given) as a table: the columns of [`HEADER`].
pub fn table<'a>(points: impl IntoIterator<Item = &'a SweepPoint>, w1: f64, z0: f64) -> Table {
    let mut t = Table::new(&HEADER, &KINDS);
    for p in points {
        t.push(cells(p, w1, z0));
    }
    t
}

/// One row of `sweep.csv`, as streamed and checkpointed.
pub fn row(p: &SweepPoint, w1: f64, z0: f64) -> Vec<String> {
    table([p], w1, z0).row_text(0)
}

/// Parses `--plot` names (`yB`, `all`, …) into coordinate indices.
pub fn plot_coordinates(list: &str) -> Result<Vec<usize>, ConfigError> {
    if list.trim() == "all" {
        return Ok((0..5).collect());
    }
    list.split(',')
        .map(|name| {
            let n = name.trim();
            COORDS
                .iter()
                .position(|c| c.eq_ignore_ascii_case(n))
                .ok_or_else(|| {
                    ConfigError(format!(
                        "--plot: unknown coordinate `{n}`; use {} or all",
                        COORDS.join(", ")
                    ))
                })
        })
        .collect()
}

/// A finished sweep.
pub struct SweepRun {
    /// The points, up sweep then down, each in grid order.
    pub points: Vec<SweepPoint>,
    /// The modes at the configured spin (the charts' natural frequencies).
    pub modes: rotordyn::analysis::modes::ModalResult,
    /// `sweep.json`.
    pub meta: serde_json::Value,
    /// Wall-clock time of the computed points (s).
    pub wall_s: f64,
    /// Stopped before every point was done (`points` are those done).
    pub interrupted: bool,
}

/// The sweep's files as it runs: rows stream into `sweep.csv.partial` (and, with a
/// fingerprint, each finished point into the checkpoint `sweep.state.jsonl`), with a progress
/// bar on a terminal.
pub struct SweepWriter {
    csv_path: PathBuf,
    partial_path: PathBuf,
    file: Mutex<std::fs::File>,
    checkpoint: Option<crate::checkpoint::Checkpoint>,
    bar: ProgressBar,
    write_error: Mutex<Option<std::io::Error>>,
    w1: f64,
    z0: f64,
}

impl SweepWriter {
    /// Opens `out/sweep.csv.partial` with the rows of the `restored` points, and the
    /// checkpoint when `fingerprint` is given; the bar counts to `total` points.
    pub fn create(
        s: &RotorBearingSystem,
        out: &Path,
        total: usize,
        restored: &[crate::checkpoint::Restored],
        fingerprint: Option<&serde_json::Value>,
        quiet: bool,
    ) -> Result<Self> {
        std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
        let csv_path = out.join("sweep.csv");
        let partial_path = crate::output::temp_path(&csv_path);
        let mut file = crate::output::create_stream(&partial_path)?;
        let restored_rows: Vec<Vec<String>> = restored.iter().map(|r| r.row.clone()).collect();
        file.write_all(csv_string(&HEADER, &restored_rows)?.as_bytes())?;
        let checkpoint = fingerprint
            .map(|fp| crate::checkpoint::Checkpoint::create(out, fp, restored))
            .transpose()?;
        let bar = crate::progress::points_bar("sweep", total, quiet);
        bar.set_position(restored.len() as u64);
        Ok(SweepWriter {
            csv_path,
            partial_path,
            file: Mutex::new(file),
            checkpoint,
            bar,
            write_error: Mutex::new(None),
            w1: s.omega1(),
            z0: s.reference_length_m(),
        })
    }

    /// Appends a finished point's row (and its checkpoint line); the first write error is kept
    /// for [`SweepWriter::finish`].
    pub fn point(&self, done: &PointDone) {
        let (p, carry) = (&done.point, &done.carry);
        let r = row(p, self.w1, self.z0);
        let mut f = self.file.lock().expect("csv lock");
        let written = csv_row(&r)
            .map_err(std::io::Error::other)
            .and_then(|line| f.write_all(line.as_bytes()))
            .and_then(|_| f.flush())
            .and_then(|_| match &self.checkpoint {
                Some(c) => c.append(p, carry, &r),
                None => Ok(()),
            });
        if let Err(e) = written {
            self.write_error.lock().expect("lock").get_or_insert(e);
        }
        self.bar.set_message(format!(
            "{} ω̄ = {:.4}",
            p.direction.as_str(),
            p.result.omega_rad_s / self.w1
        ));
        self.bar.inc(1);
    }

    /// Writes `sweep.csv` in canonical order (up, then down) from the `restored` rows as they
    /// were written and the `computed` points, replacing the streamed file; drops the
    /// checkpoint when the run is `complete` (every one of `total` points done). Returns the
    /// points in that order and whether the run is complete.
    pub fn finish(
        self,
        restored: Vec<crate::checkpoint::Restored>,
        computed: Vec<SweepPoint>,
        total: usize,
    ) -> Result<(Vec<SweepPoint>, bool)> {
        self.bar.finish_and_clear();
        drop(self.file);
        if let Some(e) = self.write_error.into_inner().expect("lock") {
            return Err(e).with_context(|| format!("writing {}", self.partial_path.display()));
        }
        let (w1, z0) = (self.w1, self.z0);
        // the rows of restored points as they were written, the others from their results
        let mut rows_of: Vec<(SweepPoint, Vec<String>)> = restored
            .into_iter()
            .map(|r| (r.point, r.row))
            .chain(computed.into_iter().map(|p| {
                let r = row(&p, w1, z0);
                (p, r)
            }))
            .collect();
        rows_of.sort_by_key(|(p, _)| (p.direction, p.index));
        let complete = rows_of.len() == total;
        let (result, rows): (Vec<SweepPoint>, Vec<Vec<String>>) = rows_of.into_iter().unzip();
        let csv = csv_string(&HEADER, &rows)?;
        write_atomic(&self.csv_path, csv.as_bytes())?;
        crate::output::remove_output(&self.partial_path)?;
        if complete {
            let dir = self.csv_path.parent().unwrap_or(Path::new("."));
            crate::output::remove_output(&dir.join(crate::checkpoint::STATE_FILE))?;
        }
        Ok((result, complete))
    }
}

/// Writes the charts `sweep_<coord>.svg/png` of `coords` and `sweep.json`; returns the
/// finished run.
#[allow(clippy::too_many_arguments)]
pub fn write_run(
    s: &RotorBearingSystem,
    plan: &SweepOptions,
    points: Vec<SweepPoint>,
    modes: ModalResult,
    info: &RunInfo,
    coords: &[usize],
    linear_y: bool,
    out: &Path,
) -> Result<SweepRun> {
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    for &c in coords {
        frc_chart(
            &points,
            &modes.modes,
            c,
            w1,
            z0,
            s.preload().is_some(),
            linear_y,
        )
        .save(&out.join(format!("sweep_{}", COORDS[c])), (1100, 650))?;
    }
    let meta = meta(s, plan, &points, &modes, info, coords);
    write_atomic(
        &out.join("sweep.json"),
        serde_json::to_string_pretty(&meta)?.as_bytes(),
    )?;
    Ok(SweepRun {
        points,
        modes,
        meta,
        wall_s: info.wall_s,
        interrupted: !info.complete,
    })
}

/// How a sweep ran, for `sweep.json`.
pub struct RunInfo {
    /// Wall-clock time of the computed points (s).
    pub wall_s: f64,
    /// Worker threads available.
    pub threads: usize,
    /// Every point of the plan is done.
    pub complete: bool,
    /// Continued from a checkpoint.
    pub resumed: bool,
}

/// `sweep.json`: the run's summary (counts by outcome and method, the steady-state test,
/// timings, natural frequencies, the files with the plots of `coords`).
pub fn meta(
    s: &RotorBearingSystem,
    plan: &SweepOptions,
    result: &[SweepPoint],
    modes: &ModalResult,
    info: &RunInfo,
    coords: &[usize],
) -> serde_json::Value {
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let (dirs, start, n, opts) = (
        &plan.directions,
        plan.start,
        plan.omegas_rad_s.len(),
        plan.steady,
    );
    let counts = |o: &str| {
        result
            .iter()
            .filter(|p| p.result.outcome.as_str() == o)
            .count()
    };
    json!({
        "omega1_rad_s": w1,
        "spin_rad_s": s.spin(),
        "spin_bar": s.spin() / w1,
        "reference_length_m": z0,
        "p2p_unit": if s.preload().is_some() { "z0 (preload axial approach)" } else { "1 µm (linear bearings)" },
        "directions": dirs.iter().map(|d| d.as_str()).collect::<Vec<_>>(),
        "start": start.as_str(),
        "points_per_direction": n,
        "steady": counts("steady"),
        "not_steady": counts("not_steady"),
        "failed": counts("failed"),
        "methods": {
            "shooting": result.iter().filter(|p| p.result.diagnostics.method == Method::Shooting).count(),
            "torus": result.iter().filter(|p| p.result.diagnostics.method == Method::Torus).count(),
            "transient": result.iter().filter(|p| p.result.diagnostics.method == Method::Transient).count(),
        },
        "largest_error_estimate_steady": result
            .iter()
            .filter(|p| p.result.outcome == Outcome::Steady)
            .map(|p| p.result.diagnostics.error_estimate)
            .fold(0.0, f64::max),
        "unstable_orbits": result.iter().filter(|p| p.result.diagnostics.stability.is_some_and(|s| !s.stable)).count(),
        "largest_phase_spread": result
            .iter()
            .filter_map(|p| p.result.diagnostics.phase_spread.map(|s| json!({"direction": p.direction.as_str(), "omega_bar": p.result.omega_rad_s / w1, "phase_spread": s})))
            .max_by(|a, b| a["phase_spread"].as_f64().unwrap_or(0.0).total_cmp(&b["phase_spread"].as_f64().unwrap_or(0.0))),
        "coarsest_torus_phase_resolution_deg": result
            .iter()
            .filter(|p| p.result.diagnostics.method == Method::Torus)
            .filter_map(|p| p.result.diagnostics.phase_resolution_deg)
            .fold(0.0, f64::max),
        "steady_test": {
            "tolerance": opts.tolerance,
            "error_floor": opts.error_floor,
            "min_decay_times": opts.min_decay_times,
            "phase_resolution_deg": opts.phase_resolution_deg,
            "lock_max_denominator": opts.lock_max_denominator,
            "shooting": opts.shooting,
        },
        "wall_s": info.wall_s,
        "threads": info.threads,
        "point_wall_s": result.iter().map(|p| json!({"direction": p.direction.as_str(), "omega_bar": p.result.omega_rad_s / w1, "wall_s": p.wall_s})).collect::<Vec<_>>(),
        "natural_frequencies_omega_bar": modes.modes.iter().map(|m| json!({"mode": m.index, "omega_bar": m.omega_bar, "shape": m.shape.as_str(), "whirl": m.whirl.as_str()})).collect::<Vec<_>>(),
        "complete": info.complete,
        "rows": result.len(),
        "resumed": info.resumed,
        "files": std::iter::once("sweep.csv".to_string()).chain(coords.iter().flat_map(|&c| [format!("sweep_{}.svg", COORDS[c]), format!("sweep_{}.png", COORDS[c])])).collect::<Vec<_>>(),
    })
}

/// The frequency-response chart of coordinate `c`: up and down sweeps, natural frequencies and
/// their fractions 1/2…1/5 marked.
pub fn frc_chart(
    points: &[SweepPoint],
    modes: &[rotordyn::analysis::modes::Mode],
    c: usize,
    w1: f64,
    z0: f64,
    ball: bool,
    linear_y: bool,
) -> Chart {
    let unit = if ball { "z0" } else { "µm" };
    let mut chart = Chart {
        title: format!("Frequency response of {} (time integration)", COORDS[c]),
        x_label: "support frequency ω/ω₁".into(),
        y_label: format!("peak-to-peak {} / {unit}", COORDS[c]),
        log_y: !linear_y,
        ..Default::default()
    };
    for (k, d) in [Direction::Up, Direction::Down].iter().enumerate() {
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.direction == *d)
            .map(|p| {
                let y = if matches!(p.result.outcome, Outcome::Failed(_)) {
                    f64::NAN
                } else {
                    p.result.p2p_m[c] / z0
                };
                (p.result.omega_rad_s / w1, y)
            })
            .collect();
        if pts.is_empty() {
            continue;
        }
        let mut pts = pts;
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart.series.push(Series {
            label: format!("sweep {}", d.as_str()),
            points: pts,
            style: if k == 0 {
                LineStyle::Solid
            } else {
                LineStyle::Dashed
            },
            color: k,
        });
    }
    let unsteady: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.result.outcome == Outcome::NotSteady)
        .map(|p| (p.result.omega_rad_s / w1, p.result.p2p_m[c] / z0))
        .collect();
    if !unsteady.is_empty() {
        chart.series.push(Series {
            label: "not steady".into(),
            points: unsteady,
            style: LineStyle::Points,
            color: 7,
        });
    }
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            let x = p.result.omega_rad_s / w1;
            (a.min(x), b.max(x))
        });
    for m in modes {
        for n in 1..=5 {
            let x = m.omega_bar / n as f64;
            if x >= lo && x <= hi {
                chart.markers.push(Marker {
                    x,
                    label: if n == 1 {
                        format!("ω̄{}", m.index)
                    } else {
                        format!("{}/{n}", m.index)
                    },
                    major: n == 1,
                });
            }
        }
    }
    chart
}
