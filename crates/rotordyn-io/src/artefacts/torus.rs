//! The torus curve's artefacts (`frc --method qp` and the report's `frc_qp.*`): `<stem>.csv`
//! (streamed into `<stem>.csv.partial` as points are found, written whole at the end with
//! stability), `<stem>.json` and the charts `<stem>_<coord>.svg/png`, and the torus beside the
//! time-domain sweep.

use super::stream::StreamedCsv;
use super::COORDS;
use crate::output::write_atomic;
use crate::plot::{Chart, LineStyle, Series};
use crate::table::{Cell, Kind, Table};
use anyhow::Result;
use rotordyn::analysis::steady::Outcome;
use rotordyn::analysis::sweep::{Direction, SweepPoint};
use rotordyn::analysis::torus::{Quality, StabilitySource, TorusCurve, TorusEvent, TorusPoint};
use rotordyn::model::system::RotorBearingSystem;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The CSV header of `frc.csv` for `--method qp`.
pub const HEADER: [&str; 25] = [
    "segment",
    "point",
    "omega_bar",
    "spin_bar",
    "p2p_xA",
    "p2p_yA",
    "p2p_xB",
    "p2p_yB",
    "p2p_zA",
    "stable",
    "event",
    "residual",
    "fine_residual",
    "harmonics",
    "grid",
    "iterations",
    "harmonic_share",
    "max_lyapunov",
    "stability_source",
    "time_check",
    "time_check_rate",
    "envelope_error",
    "min_divisor",
    "pivot_ratio",
    "quality",
];

/// The type of each column of [`HEADER`].
pub const KINDS: [Kind; 25] = [
    Kind::Int,
    Kind::Int,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::OptBool,
    Kind::Text,
    Kind::Float,
    Kind::Float,
    Kind::Int,
    Kind::Text,
    Kind::Int,
    Kind::Float,
    Kind::Float,
    Kind::Text,
    Kind::Text,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Text,
];

fn cells(p: &TorusPoint, grid: (usize, usize), w1: f64, z0: f64) -> Vec<Cell> {
    let mut r = vec![
        Cell::count(p.segment),
        Cell::count(p.index),
        Cell::num(p.omega_rad_s / w1),
        Cell::num(p.spin_rad_s / w1),
    ];
    r.extend(p.p2p_m.iter().map(|v| Cell::num(v / z0)));
    r.push(Cell::Bool(p.stable));
    r.push(Cell::text(p.event.map_or("", |e| e.name())));
    r.push(Cell::num(p.residual));
    r.push(Cell::num(p.fine_residual));
    r.push(Cell::count(p.harmonics));
    r.push(Cell::text(format!("{}x{}", grid.0, grid.1)));
    r.push(Cell::count(p.iterations));
    r.push(Cell::num(p.harmonic_share));
    r.push(Cell::Float(p.max_lyapunov));
    r.push(Cell::text(match p.stability_source {
        None => "",
        Some(StabilitySource::Lyapunov) => "lyapunov",
        Some(StabilitySource::Inferred) => "inferred",
    }));
    r.push(Cell::text(p.time_check.as_ref().map_or("", |c| {
        if p.stable == Some(c.stable) {
            "agrees"
        } else {
            "disagrees"
        }
    })));
    r.push(Cell::Float(p.time_check.as_ref().map(|c| c.rate)));
    r.push(Cell::num(p.envelope_error_m / z0));
    r.push(Cell::num(p.min_divisor_bar));
    r.push(Cell::num(p.pivot_ratio));
    r.push(Cell::text(p.quality.name()));
    r
}

/// `frc.csv` (`--method qp`) of `points` as a table: the columns of [`HEADER`]; `grid` is the
/// AFT grid N₁×N₂ of the curve.
pub fn table<'a>(
    points: impl IntoIterator<Item = &'a TorusPoint>,
    grid: (usize, usize),
    w1: f64,
    z0: f64,
) -> Table {
    let mut t = Table::new(&HEADER, &KINDS);
    for p in points {
        t.push(cells(p, grid, w1, z0));
    }
    t
}

/// One row of `frc.csv`, as streamed (before the grid is known).
pub fn row(p: &TorusPoint, grid: (usize, usize), w1: f64, z0: f64) -> Vec<String> {
    table([p], grid, w1, z0).row_text(0)
}

/// The curve's files as it is continued: rows stream into `<stem>.csv.partial` as points are
/// found (before the grid is known; [`StreamedCsv`], as `frc --method hbm` does), with a
/// spinner unless quiet.
pub struct TorusWriter {
    out: PathBuf,
    csv: StreamedCsv,
    bar: indicatif::ProgressBar,
    clock: Instant,
    w1: f64,
    z0: f64,
}

impl TorusWriter {
    /// A writer of `out/<stem>.csv`; the partial file is created with the first point (its
    /// errors are reported by [`TorusWriter::finish`]).
    pub fn create(s: &RotorBearingSystem, out: &Path, stem: &str, quiet: bool) -> Self {
        let bar = if quiet {
            indicatif::ProgressBar::hidden()
        } else {
            indicatif::ProgressBar::new_spinner()
        };
        TorusWriter {
            out: out.to_path_buf(),
            csv: StreamedCsv::new(out, &format!("{stem}.csv"), &HEADER),
            bar,
            clock: Instant::now(),
            w1: s.omega1(),
            z0: s.reference_length_m(),
        }
    }

    /// Streams a point (the first write error is kept for [`TorusWriter::finish`]).
    pub fn point(&mut self, p: &TorusPoint) {
        self.csv.row(&row(p, (0, 0), self.w1, self.z0));
        self.bar.set_message(format!(
            "torus continuation: {} points, ω̄ = {:.4}",
            p.index + 1,
            p.omega_rad_s / self.w1
        ));
        self.bar.tick();
    }

    /// Writes `<stem>.csv` with the finished curve (stability, grid), removes the partial
    /// file, and writes the charts
    /// `<stem>_<coord>.svg/png` and `<stem>.json`.
    pub fn finish(self, s: &RotorBearingSystem, curve: &TorusCurve, stem: &str) -> Result<()> {
        self.bar.finish_and_clear();
        let wall = self.clock.elapsed().as_secs_f64();
        let (w1, z0) = (self.w1, self.z0);
        self.csv.finish(
            table(&curve.points, curve.grid, w1, z0)
                .to_csv()?
                .as_bytes(),
        )?;
        for c in [3usize, 0, 1, 2, 4] {
            chart(curve, c, w1, z0, s.preload().is_some())
                .save(&self.out.join(format!("{stem}_{}", COORDS[c])), (1100, 650))?;
        }
        let meta = meta(s, curve, wall);
        write_atomic(
            &self.out.join(format!("{stem}.json")),
            serde_json::to_string_pretty(&meta)?.as_bytes(),
        )?;
        Ok(())
    }
}

/// `frc.json` (`--method qp`): the curve's summary (truncation, grid, coverage and gaps, for a
/// continuation the coverage object of `--method hbm` as `coverage_detail`,
/// stability changes, folds, time checks, quality counts, largest residuals, timing).
pub fn meta(s: &RotorBearingSystem, curve: &TorusCurve, wall: f64) -> serde_json::Value {
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let count = |q: Quality| curve.points.iter().filter(|p| p.quality == q).count();
    let checks: Vec<_> = curve
        .points
        .iter()
        .filter_map(|p| {
            p.time_check.as_ref().map(|c| {
                json!({"point": p.index, "omega_bar": p.omega_rad_s / w1, "lyapunov_stable": p.stable,
                       "time_stable": c.stable, "rate_per_s": c.rate, "max_lyapunov_per_s": p.max_lyapunov,
                       "initial_distance_z0": c.initial_distance / z0, "final_distance_z0": c.final_distance / z0})
            })
        })
        .collect();
    let mut v = json!({
        "method": "qp",
        "truncation": curve.truncation.to_string(),
        "harmonics": curve.points.first().map_or(0, |p| p.harmonics),
        "grid": [curve.grid.0, curve.grid.1],
        "fine_grid": [2 * curve.grid.0, 2 * curve.grid.1],
        "spin_bar": s.spin() / w1,
        "points": curve.points.len(),
        "stop": format!("{:?}", curve.stop),
        "coverage": curve.coverage,
        "gaps_omega_bar": curve.gaps.iter().map(|(a, b)| json!([a, b])).collect::<Vec<_>>(),
        "stable_points": curve.points.iter().filter(|p| p.stable == Some(true)).count(),
        "unstable_points": curve.points.iter().filter(|p| p.stable == Some(false)).count(),
        "stability_changes": curve.stability_changes.iter().map(|(w, e)| json!({"omega_bar": w, "kind": e.name()})).collect::<Vec<_>>(),
        "folds": curve.points.iter().filter(|p| p.event == Some(TorusEvent::Fold)).map(|p| p.omega_rad_s / w1).collect::<Vec<_>>(),
        "time_checks": checks,
        "quality": {"ok": count(Quality::Ok), "truncated": count(Quality::Truncated), "aliased": count(Quality::Aliased),
                    "ill_conditioned": count(Quality::IllConditioned), "not_converged": count(Quality::NotConverged)},
        "max_harmonic_share": curve.points.iter().map(|p| p.harmonic_share).filter(|v| v.is_finite()).fold(0.0, f64::max),
        "max_residual": curve.points.iter().map(|p| p.residual).filter(|v| v.is_finite()).fold(0.0, f64::max),
        "max_fine_residual": curve.points.iter().map(|p| p.fine_residual).filter(|v| v.is_finite()).fold(0.0, f64::max),
        "max_envelope_error_z0": curve.points.iter().map(|p| p.envelope_error_m / z0).filter(|v| v.is_finite()).fold(0.0, f64::max),
        "wall_s": wall,
        "reference_length_m": z0,
        "omega1_rad_s": w1,
    });
    if let Some(c) = &curve.coverage_detail {
        v["coverage_detail"] = super::frc::coverage_object(c);
    }
    v
}

/// The torus curve of coordinate `c`: stable solid, unstable dashed, events and flagged
/// points marked.
pub fn chart(curve: &TorusCurve, c: usize, w1: f64, z0: f64, ball: bool) -> Chart {
    let mut chart = Chart {
        title: format!(
            "Quasi-periodic response of {} (torus envelope, {}, Ω/ω₁ = {:.3})",
            COORDS[c],
            curve.truncation,
            curve.points.first().map_or(0.0, |p| p.spin_rad_s / w1)
        ),
        x_label: "support frequency ω/ω₁".into(),
        y_label: format!(
            "peak-to-peak {} / {}",
            COORDS[c],
            if ball { "z0" } else { "µm" }
        ),
        log_y: true,
        ..Default::default()
    };
    let x = |p: &TorusPoint| p.omega_rad_s / w1;
    let (mut stable, mut unstable, mut unknown) = (Vec::new(), Vec::new(), Vec::new());
    for w in curve.points.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a.segment != b.segment || a.x.is_empty() || b.x.is_empty() {
            continue;
        }
        let seg = [
            (x(a), a.p2p_m[c] / z0),
            (x(b), b.p2p_m[c] / z0),
            (f64::NAN, f64::NAN),
        ];
        match (a.stable, b.stable) {
            (Some(true), Some(true)) => stable.extend(seg),
            (Some(false), _) | (_, Some(false)) => unstable.extend(seg),
            _ => unknown.extend(seg),
        }
    }
    for (label, points, style, color) in [
        ("stable torus", stable, LineStyle::Solid, 0),
        ("unstable torus", unstable, LineStyle::Dashed, 1),
        ("stability not computed", unknown, LineStyle::Solid, 7),
    ] {
        if !points.is_empty() {
            chart.series.push(Series {
                label: label.into(),
                points,
                style,
                color,
            });
        }
    }
    let events: Vec<(f64, f64)> = curve
        .points
        .iter()
        .filter(|p| p.event.is_some() && !p.x.is_empty())
        .map(|p| (x(p), p.p2p_m[c] / z0))
        .collect();
    if !events.is_empty() {
        chart.series.push(Series {
            label: "folds, stability changes, restarts".into(),
            points: events,
            style: LineStyle::Points,
            color: 2,
        });
    }
    let flagged: Vec<(f64, f64)> = curve
        .points
        .iter()
        .filter(|p| p.quality != Quality::Ok && !p.x.is_empty())
        .map(|p| (x(p), p.p2p_m[c] / z0))
        .collect();
    if !flagged.is_empty() {
        chart.series.push(Series {
            label: "flagged (harmonics too few / aliased / ill-conditioned)".into(),
            points: flagged,
            style: LineStyle::Points,
            color: 4,
        });
    }
    chart
}

/// The torus envelope of coordinate `c` beside the time-domain sweep (its points: steady up,
/// steady down, not steady): the joint-excitation frequency response two ways.
pub fn beside_sweep_chart(
    curve: &TorusCurve,
    sweep: &[SweepPoint],
    c: usize,
    w1: f64,
    z0: f64,
    ball: bool,
) -> Chart {
    let mut chart = chart(curve, c, w1, z0, ball);
    chart.title = format!(
        "Joint excitation: torus continuation (lines) and time-domain sweep (dots), {}",
        COORDS[c]
    );
    let pick = |f: &dyn Fn(&SweepPoint) -> bool| -> Vec<(f64, f64)> {
        sweep
            .iter()
            .filter(|p| f(p))
            .map(|p| (p.result.omega_rad_s / w1, p.result.p2p_m[c] / z0))
            .collect()
    };
    let up = pick(&|p| p.direction == Direction::Up && p.result.outcome == Outcome::Steady);
    let down = pick(&|p| p.direction == Direction::Down && p.result.outcome == Outcome::Steady);
    let irregular = pick(&|p| p.result.outcome == Outcome::NotSteady);
    for (label, points, color) in [
        ("sweep up (steady)", up, 5),
        ("sweep down (steady)", down, 3),
        ("sweep not steady", irregular, 6),
    ] {
        if !points.is_empty() {
            chart.series.push(Series {
                label: label.into(),
                points,
                style: LineStyle::Points,
                color,
            });
        }
    }
    chart
}
