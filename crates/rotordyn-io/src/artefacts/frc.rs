//! The harmonic-balance curve's artefacts: `frc.csv` (streamed into `frc.csv.partial` as
//! points are found, rewritten at the end with the bifurcations), `frc.json` with the coverage
//! and `frc_<coord>.svg/png`.

use super::stream::StreamedCsv;
use super::COORDS;
use crate::output::write_atomic;
use crate::plot::{Chart, LineStyle, Series};
use crate::table::{Cell, Kind, Table};
use anyhow::Result;
use rotordyn::analysis::frc::{
    bifurcation_name, branch_end_name, Coverage, Frc, FrcOptions, FrcPoint, FrcStep, FrcSweep,
    StabilityMethod, StartMethod,
};
use rotordyn::model::system::RotorBearingSystem;
use serde_json::json;
use std::path::{Path, PathBuf};

/// The CSV header of `frc.csv`.
pub const HEADER: [&str; 17] = [
    "branch",
    "point",
    "omega_bar",
    "spin_bar",
    "p2p_xA",
    "p2p_yA",
    "p2p_xB",
    "p2p_yB",
    "p2p_zA",
    "stable",
    "bifurcation",
    "residual",
    "harmonics",
    "iterations",
    "harmonic_share",
    "max_real_exponent",
    "stability_source",
];

/// The type of each column of [`HEADER`].
pub const KINDS: [Kind; 17] = [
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
    Kind::Int,
    Kind::Int,
    Kind::Float,
    Kind::Float,
    Kind::Text,
];

fn cells(p: &FrcPoint, w1: f64, z0: f64) -> Vec<Cell> {
    let mut r = vec![
        Cell::count(p.branch),
        Cell::count(p.index),
        Cell::num(p.omega_rad_s / w1),
        Cell::num(p.spin_rad_s / w1),
    ];
    r.extend(p.p2p_m.iter().map(|v| Cell::num(v / z0)));
    r.push(Cell::Bool(p.stable));
    r.push(Cell::text(
        p.bifurcation.map_or("", |b| bifurcation_name(b)),
    ));
    r.push(Cell::num(p.residual));
    r.push(Cell::count(p.harmonics));
    r.push(Cell::count(p.iterations));
    r.push(Cell::num(p.harmonic_share));
    r.push(Cell::Float(p.max_real_exponent));
    r.push(Cell::text(match (p.stable, p.stability_inferred) {
        (None, _) => "",
        (Some(_), false) => "computed",
        (Some(_), true) => "inferred",
    }));
    r
}

/// `frc.csv` (`--method hbm`) of `points` as a table: the columns of [`HEADER`].
pub fn table<'a>(points: impl IntoIterator<Item = &'a FrcPoint>, w1: f64, z0: f64) -> Table {
    let mut t = Table::new(&HEADER, &KINDS);
    for p in points {
        t.push(cells(p, w1, z0));
    }
    t
}

/// One row of `frc.csv`, as streamed.
pub fn row(p: &FrcPoint, w1: f64, z0: f64) -> Vec<String> {
    table([p], w1, z0).row_text(0)
}

/// The swept variable's symbol: Ω̄ for a spin sweep, ω̄ otherwise.
pub fn variable(sweep: FrcSweep) -> &'static str {
    if matches!(sweep, FrcSweep::Spin) {
        "Ω̄"
    } else {
        "ω̄"
    }
}

/// The curve's files as it is continued: rows stream into `<stem>.csv.partial`
/// ([`StreamedCsv`]: opened with the first point, so that a case the continuation rejects
/// writes nothing; opened afresh for each round of harmonic convergence), with a spinner on a
/// terminal or a line every few seconds off one.
pub struct FrcWriter {
    out: PathBuf,
    csv: StreamedCsv,
    spinner: crate::progress::Spinner,
    quiet: bool,
    sweep: FrcSweep,
    range: (f64, f64),
    w1: f64,
    z0: f64,
    restart: bool,
}

impl FrcWriter {
    /// A writer of `<stem>.csv` in `out` for the continuation `sweep` with `opts`.
    pub fn new(
        s: &RotorBearingSystem,
        sweep: FrcSweep,
        opts: &FrcOptions,
        out: &Path,
        stem: &str,
        quiet: bool,
    ) -> Self {
        FrcWriter {
            out: out.to_path_buf(),
            csv: StreamedCsv::new(out, &format!("{stem}.csv"), &HEADER),
            spinner: crate::progress::Spinner::new(quiet),
            quiet,
            sweep,
            range: (opts.from_bar, opts.to_bar),
            w1: s.omega1(),
            z0: s.reference_length_m(),
            restart: false,
        }
    }

    /// Streams a point; `fresh`: the first point of a new round, whose rows replace the last
    /// round's.
    pub fn point(&mut self, p: &FrcPoint, fresh: bool) {
        if fresh {
            self.csv.restart();
        }
        self.csv.row(&row(p, self.w1, self.z0));
        self.progress(p);
    }

    fn progress(&mut self, p: &FrcPoint) {
        let var = variable(self.sweep);
        let x = if matches!(self.sweep, FrcSweep::Spin) {
            p.spin_rad_s / self.w1
        } else {
            p.omega_rad_s / self.w1
        };
        let message = format!(
            "continuation: branch {}, {} points, {var} = {x:.4} (range {}–{})",
            p.branch,
            self.csv.rows(),
            self.range.0,
            self.range.1
        );
        self.spinner.say(message);
    }

    /// A step of harmonic convergence: a point (the first after a raise starts the file
    /// afresh) or a raise of H (said on standard error, with the tolerance `tolerance`).
    pub fn step(&mut self, step: &FrcStep, tolerance: f64) {
        match step {
            FrcStep::Point(p) => {
                let fresh = std::mem::take(&mut self.restart);
                self.point(p, fresh);
            }
            FrcStep::Raise { to, .. } => {
                self.restart = true;
                if !self.quiet {
                    eprintln!("highest-harmonic share above {tolerance:e}: H = {to}");
                }
            }
            _ => {}
        }
    }

    /// Writes the final `<stem>.csv` (with the bifurcations, known only at the end), the charts
    /// `<stem>_<coord>.svg/png` and `<stem>.json` of the curve at `harmonics`; drops the
    /// partial file.
    pub fn finish(
        self,
        s: &RotorBearingSystem,
        frc: &Frc,
        opts: &FrcOptions,
        harmonics: usize,
        stem: &str,
    ) -> Result<()> {
        self.spinner.finish();
        let wall = self.spinner.elapsed_s();
        let (w1, z0) = (self.w1, self.z0);
        self.csv
            .finish(table(&frc.points, w1, z0).to_csv()?.as_bytes())?;
        let x_spin = matches!(self.sweep, FrcSweep::Spin);
        for c in [3usize, 0, 1, 2, 4] {
            frc_chart(frc, c, w1, z0, x_spin, s.preload().is_some())
                .save(&self.out.join(format!("{stem}_{}", COORDS[c])), (1100, 650))?;
        }
        let run_opts = FrcOptions {
            harmonics,
            ..opts.clone()
        };
        let meta = meta(s, self.sweep, &run_opts, frc, wall);
        write_atomic(
            &self.out.join(format!("{stem}.json")),
            serde_json::to_string_pretty(&meta)?.as_bytes(),
        )?;
        Ok(())
    }
}

/// `frc.json` (`--method hbm`): the run's summary (harmonics, counts, bifurcations, coverage
/// with every branch, timing).
pub fn meta(
    s: &RotorBearingSystem,
    sweep: FrcSweep,
    opts: &FrcOptions,
    frc: &Frc,
    wall: f64,
) -> serde_json::Value {
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let x_spin = matches!(sweep, FrcSweep::Spin);
    let var = variable(sweep);
    let range = (opts.from_bar, opts.to_bar);
    json!({
        "sweep": match sweep { FrcSweep::Frequency => "frequency".to_string(), FrcSweep::Spin => "spin".into(), FrcSweep::Locked { p, q } => format!("locked {p}/{q}") },
        "swept_variable": if x_spin { "spin_bar" } else { "omega_bar" },
        "harmonics": opts.harmonics,
        "samples_per_period": frc.samples,
        "points": frc.points.len(),
        "complete": true,
        "rows": frc.points.len(),
        "stop": format!("{:?}", frc.stop),
        "stable_points": frc.points.iter().filter(|p| p.stable == Some(true)).count(),
        "unstable_points": frc.points.iter().filter(|p| p.stable == Some(false)).count(),
        "stability_method": if !opts.stability { "none" } else { match opts.stability_method { StabilityMethod::Monodromy => "monodromy", StabilityMethod::Hill => "hill" } },
        "bifurcations": frc.points.iter().filter_map(|p| p.bifurcation.map(|b| json!({"branch": p.branch, "point": p.index, "kind": bifurcation_name(b), "omega_bar": p.omega_rad_s / w1, "spin_bar": p.spin_rad_s / w1}))).collect::<Vec<_>>(),
        "coverage": coverage_json(frc, range, var),
        "max_harmonic_share": frc.points.iter().map(|p| p.harmonic_share).fold(0.0, f64::max),
        "wall_s": wall,
        "reference_length_m": z0,
        "omega1_rad_s": w1,
    })
}

/// `coverage` of `frc.json`: the requested interval, the covered intervals, the gaps with
/// their reasons, and every branch with its start, end and folds, in words too.
pub fn coverage_json(frc: &Frc, range: (f64, f64), var: &str) -> serde_json::Value {
    let mut v = coverage_object(&frc.coverage);
    v["branches"] = json!(frc.branches.iter().map(|b| json!({
            "branch": b.index,
            "start": b.start_bar,
            "direction": if b.direction > 0 { "up" } else { "down" },
            "start_method": match b.start { StartMethod::Newton => "newton", StartMethod::AmplitudeHomotopy { .. } => "amplitude_homotopy" },
            "span": [b.span_bar.0, b.span_bar.1],
            "points": b.points,
            "folds": b.folds_bar,
            "end": branch_end_name(&b.end),
            "started": b.describe_start(var),
            "stopped": b.describe_end(var, range),
        })).collect::<Vec<_>>());
    v
}

/// The coverage object of either method's `frc.json` (the response-curve driver's
/// [`Coverage`]): the requested interval, whether and how much of it is covered, the covered
/// intervals and the gaps with their reasons.
pub fn coverage_object(c: &Coverage) -> serde_json::Value {
    json!({
        "requested": [c.requested.0, c.requested.1],
        "complete": c.complete(),
        "fraction": c.fraction(),
        "intervals": c.covered.iter().map(|(a, b)| json!([a, b])).collect::<Vec<_>>(),
        "gaps": c.gaps.iter().map(|g| json!({"from": g.from_bar, "to": g.to_bar, "reason": g.reason})).collect::<Vec<_>>(),
    })
}

/// Lines describing the coverage for a user: one per branch, then the gaps.
pub fn coverage_lines(frc: &Frc, range: (f64, f64), var: &str) -> Vec<String> {
    let mut lines: Vec<String> = frc
        .branches
        .iter()
        .map(|b| {
            format!(
                "branch {} ({} points, {var} {:.4}–{:.4}): {}; {}",
                b.index,
                b.points,
                b.span_bar.0,
                b.span_bar.1,
                b.describe_start(var),
                b.describe_end(var, range)
            )
        })
        .collect();
    for g in &frc.coverage.gaps {
        lines.push(format!(
            "not covered: {var} {:.4}–{:.4} ({})",
            g.from_bar, g.to_bar, g.reason
        ));
    }
    lines
}

/// The continued curve of coordinate `c`: stable parts solid, unstable dashed, bifurcations
/// marked.
pub fn frc_chart(frc: &Frc, c: usize, w1: f64, z0: f64, x_spin: bool, ball: bool) -> Chart {
    let x = |p: &FrcPoint| {
        if x_spin {
            p.spin_rad_s / w1
        } else {
            p.omega_rad_s / w1
        }
    };
    let mut chart = Chart {
        title: format!(
            "Frequency response of {} (harmonic balance, H = {})",
            COORDS[c],
            frc.points.first().map_or(0, |p| p.harmonics)
        ),
        x_label: if x_spin {
            "spin Ω/ω₁".into()
        } else {
            "support frequency ω/ω₁".into()
        },
        y_label: format!(
            "peak-to-peak {} / {}",
            COORDS[c],
            if ball { "z0" } else { "µm" }
        ),
        log_y: true,
        ..Default::default()
    };
    // split into runs of equal stability; NaN separates runs so each draws on its own
    let mut stable = Vec::new();
    let mut unstable = Vec::new();
    let mut unknown = Vec::new();
    for w in frc.points.windows(2) {
        let (a, b) = (&w[0], &w[1]);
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
    if !stable.is_empty() {
        chart.series.push(Series {
            label: "stable".into(),
            points: stable,
            style: LineStyle::Solid,
            color: 0,
        });
    }
    if !unstable.is_empty() {
        chart.series.push(Series {
            label: "unstable".into(),
            points: unstable,
            style: LineStyle::Dashed,
            color: 1,
        });
    }
    if !unknown.is_empty() {
        chart.series.push(Series {
            label: "stability not computed".into(),
            points: unknown,
            style: LineStyle::Solid,
            color: 7,
        });
    }
    let bif: Vec<(f64, f64)> = frc
        .points
        .iter()
        .filter(|p| p.bifurcation.is_some())
        .map(|p| (x(p), p.p2p_m[c] / z0))
        .collect();
    if !bif.is_empty() {
        chart.series.push(Series {
            label: "bifurcations".into(),
            points: bif,
            style: LineStyle::Points,
            color: 2,
        });
    }
    chart
}

/// What part of `range` (in the swept variable `var`) the continuation left uncovered, in
/// words; `None` when it covered all of it.
pub fn uncovered(frc: &Frc, range: (f64, f64), var: &str) -> Option<String> {
    if frc.coverage.complete() {
        return None;
    }
    let gaps: Vec<String> = frc
        .coverage
        .gaps
        .iter()
        .map(|g| format!("{var} {:.4}–{:.4} ({})", g.from_bar, g.to_bar, g.reason))
        .collect();
    Some(format!(
        "the continuation covered {:.1} % of the requested range {var} {}–{}; not covered: {}",
        100.0 * frc.coverage.fraction(),
        range.0,
        range.1,
        gaps.join("; ")
    ))
}
