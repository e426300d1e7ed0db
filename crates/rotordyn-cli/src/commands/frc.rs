//! `rotordyn frc --method hbm`: frequency-response curves by harmonic balance and
//! pseudo-arclength continuation, with stability (Hill) and bifurcations.

use super::sweep::COORDS;
use super::{setup, Context};
use crate::cli::{Cli, FrcArgs, FrcSweepArg};
use crate::config::ConfigError;
use crate::output::{csv_row, csv_string, write_atomic, Format};
use crate::plot::{Chart, LineStyle, Series};
use crate::table::{Cell, Kind, Table};
use anyhow::{Context as _, Result};
use rotordyn::analysis::frc::{
    bifurcation_name, branch_end_name, continue_frc_observed, converge, Frc, FrcError, FrcOptions,
    FrcPoint, FrcStep, FrcSweep, HarmonicConvergence, StabilityMethod, StartMethod,
};
use rotordyn::analysis::observe::{Flow, Progress};
use serde_json::json;
use std::io::Write;
use std::path::Path;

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
fn row(p: &FrcPoint, w1: f64, z0: f64) -> Vec<String> {
    table([p], w1, z0).row_text(0)
}

/// Parses `--lock-ratio` as `p/q` or a decimal (turned into the nearest fraction with q ≤ 12).
pub fn parse_ratio(s: &str) -> Result<(u32, u32), ConfigError> {
    let bad = || {
        ConfigError(format!(
            "--lock-ratio: expected a positive ratio such as 2, 3/2 or 0.5, got `{s}`"
        ))
    };
    let (p, q) = if let Some((a, b)) = s.split_once('/') {
        (
            a.trim().parse::<u32>().map_err(|_| bad())?,
            b.trim().parse::<u32>().map_err(|_| bad())?,
        )
    } else {
        let r: f64 = s.trim().parse().map_err(|_| bad())?;
        if !(r.is_finite() && r > 0.0) {
            return Err(bad());
        }
        let (mut best, mut err) = ((1u32, 1u32), f64::INFINITY);
        for q in 1..=12u32 {
            let p = (r * q as f64).round().max(1.0) as u32;
            let e = (p as f64 / q as f64 - r).abs();
            if e < err - 1e-12 {
                best = (p, q);
                err = e;
            }
        }
        if err > 1e-9 * r {
            return Err(ConfigError(format!(
                "--lock-ratio: {r} is not a ratio of small integers; give it as p/q (nearest: {}/{})",
                best.0, best.1
            )));
        }
        best
    };
    if p == 0 || q == 0 {
        return Err(bad());
    }
    let g = gcd(p, q);
    Ok((p / g, q / g))
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// An engine error of the continuation in the CLI's words (its flags, keys and commands in
/// place of the engine's types and fields): a case it cannot take is the user's
/// ([`ConfigError`]).
pub fn error(e: FrcError) -> anyhow::Error {
    let message = match &e {
        FrcError::RotatingCage => "harmonic balance needs bearing.cage = \"fixed\": a rotating cage adds the incommensurate ball-pass excitation; use `rotordyn sweep` for it".to_string(),
        FrcError::JointExcitationNotLocked => "unbalance and support vibration together are not periodic unless their frequencies are locked: give --lock-ratio r (ω = r·Ω), or switch one off (--set excitation.unbalance_eccentricity_m=0); the quasi-periodic case is computed by `rotordyn sweep`".to_string(),
        FrcError::SpinSweepWithSupport => "a spin sweep with support vibration is not periodic unless the frequencies are locked: give --lock-ratio r (ω = r·Ω), or switch the support vibration off (--set excitation.support_acceleration_m_s2=[0,0,0,0,0])".to_string(),
        FrcError::LockRatioNotPositive { .. } => "--lock-ratio must be positive".to_string(),
        FrcError::TooFewHarmonics { p, q, harmonics } => format!(
            "--lock-ratio {p}/{q}: the support vibration is harmonic {p} and the unbalance harmonic {q} of the base frequency Ω/{q}, so the harmonic balance needs --harmonics of at least {} (H = {harmonics})",
            p.max(q)
        ),
        other => other.to_string(),
    };
    if e.is_input_error() {
        anyhow::Error::new(ConfigError(message))
    } else {
        anyhow::anyhow!("{message}")
    }
}

/// Runs a continuation and writes `frc.csv` (rows as they are found), `frc.json` and plots.
pub fn execute(
    ctx: &Context,
    cli: &Cli,
    sweep: FrcSweep,
    opts: &FrcOptions,
    out: &Path,
    stem: &str,
) -> Result<Frc> {
    execute_converging(ctx, cli, sweep, opts, None, out, stem).map(|(frc, _)| frc)
}

/// [`execute`] with optional harmonic convergence ([`converge`]): each round streams its rows
/// afresh, and the files are those of the last round. Returns the curve and its H.
pub fn execute_converging(
    ctx: &Context,
    cli: &Cli,
    sweep: FrcSweep,
    opts: &FrcOptions,
    convergence: Option<&HarmonicConvergence>,
    out: &Path,
    stem: &str,
) -> Result<(Frc, usize)> {
    let s = &ctx.system;
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let path = out.join(format!("{stem}.csv"));
    // rows stream into `<stem>.csv.partial`, which becomes `<stem>.csv` at the end; it is
    // opened with the first point, so that a case the continuation rejects writes nothing
    let partial = crate::output::temp_path(&path);
    let open_partial = || -> std::io::Result<std::fs::File> {
        std::fs::create_dir_all(out)?;
        crate::output::will_write(&partial).map_err(std::io::Error::other)?;
        let mut f = std::fs::File::create(&partial)?;
        f.write_all(
            csv_string(&HEADER, &[])
                .map_err(std::io::Error::other)?
                .as_bytes(),
        )?;
        Ok(f)
    };
    let mut file: Option<std::fs::File> = None;
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let bar = if cli.quiet || !terminal {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new_spinner()
    };
    let var = if matches!(sweep, FrcSweep::Spin) {
        "Ω̄"
    } else {
        "ω̄"
    };
    let mut io_error = None;
    let clock = std::time::Instant::now();
    let mut last_line = clock;
    let mut total = 0usize;
    // `fresh`: the first point of a new round of harmonic convergence, whose rows replace the
    // last round's (the partial file is created anew)
    let mut on_point = |p: &FrcPoint, fresh: bool| {
        if fresh {
            file = None;
            total = 0;
        }
        if file.is_none() && io_error.is_none() {
            match open_partial() {
                Ok(f) => file = Some(f),
                Err(e) => io_error = Some(e),
            }
        }
        let Some(f) = file.as_mut() else { return };
        if let Err(e) = csv_row(&row(p, w1, z0))
            .map_err(std::io::Error::other)
            .and_then(|l| f.write_all(l.as_bytes()))
        {
            io_error.get_or_insert(e);
        }
        total += 1;
        let x = if matches!(sweep, FrcSweep::Spin) {
            p.spin_rad_s / w1
        } else {
            p.omega_rad_s / w1
        };
        let message = format!(
            "continuation: branch {}, {} points, {var} = {x:.4} (range {}–{})",
            p.branch, total, opts.from_bar, opts.to_bar
        );
        if terminal {
            bar.set_message(message);
            bar.tick();
        } else if !cli.quiet && last_line.elapsed().as_secs_f64() >= 3.0 {
            // off a terminal: a line every few seconds
            last_line = std::time::Instant::now();
            eprintln!("{message}, {:.0} s", clock.elapsed().as_secs_f64());
        }
    };
    let (frc, harmonics) = match convergence {
        None => {
            let mut watch = |p: &FrcPoint, _: Progress<'_>| {
                on_point(p, false);
                Flow::Continue
            };
            let frc = continue_frc_observed(s, sweep, opts, &mut watch).map_err(error)?;
            (frc, opts.harmonics)
        }
        Some(c) => {
            let mut restart = false;
            let mut watch = |step: &FrcStep, _: Progress<'_>| {
                match step {
                    FrcStep::Point(p) => {
                        on_point(p, restart);
                        restart = false;
                    }
                    FrcStep::Raise { to, .. } => {
                        restart = true;
                        if !cli.quiet {
                            eprintln!("highest-harmonic share above {:e}: H = {to}", c.tolerance);
                        }
                    }
                    _ => {}
                }
                Flow::Continue
            };
            let done = converge(s, sweep, opts, c, &mut watch).map_err(error)?;
            (done.frc, done.harmonics)
        }
    };
    bar.finish_and_clear();
    if let Some(e) = io_error {
        return Err(e).with_context(|| format!("writing {}", path.display()));
    }
    let wall = clock.elapsed().as_secs_f64();
    // the final file carries the bifurcations, which are known only at the end
    let table = table(&frc.points, w1, z0);
    drop(file);
    write_atomic(&path, table.to_csv()?.as_bytes())?;
    crate::output::remove_output(&partial)?;
    let x_spin = matches!(sweep, FrcSweep::Spin);
    for c in [3usize, 0, 1, 2, 4] {
        frc_chart(&frc, c, w1, z0, x_spin, ctx.system.preload().is_some())
            .save(&out.join(format!("{stem}_{}", COORDS[c])), (1100, 650))?;
    }
    let run_opts = FrcOptions {
        harmonics,
        ..opts.clone()
    };
    let meta = meta(s, sweep, &run_opts, &frc, wall);
    write_atomic(
        &out.join(format!("{stem}.json")),
        serde_json::to_string_pretty(&meta)?.as_bytes(),
    )?;
    Ok((frc, harmonics))
}

/// `frc.json` (`--method hbm`): the run's summary (harmonics, counts, bifurcations, coverage
/// with every branch, timing).
pub fn meta(
    s: &rotordyn::model::system::RotorBearingSystem,
    sweep: FrcSweep,
    opts: &FrcOptions,
    frc: &Frc,
    wall: f64,
) -> serde_json::Value {
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let x_spin = matches!(sweep, FrcSweep::Spin);
    let var = if x_spin { "Ω̄" } else { "ω̄" };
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
    let c = &frc.coverage;
    json!({
        "requested": [c.requested.0, c.requested.1],
        "complete": c.complete(),
        "fraction": c.fraction(),
        "intervals": c.covered.iter().map(|(a, b)| json!([a, b])).collect::<Vec<_>>(),
        "gaps": c.gaps.iter().map(|g| json!({"from": g.from_bar, "to": g.to_bar, "reason": g.reason})).collect::<Vec<_>>(),
        "branches": frc.branches.iter().map(|b| json!({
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
        })).collect::<Vec<_>>(),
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

/// The sweep and the options of `--method hbm` from the command line (the range falls back on
/// `sweep.omega_bar_from`/`to`).
///
/// # Errors
///
/// A [`ConfigError`] naming the flag.
pub fn options(ctx: &Context, args: &FrcArgs) -> Result<(FrcSweep, FrcOptions)> {
    let cfg = &ctx.loaded.config.sweep;
    let sweep = match (args.lock_ratio.as_deref(), args.sweep) {
        (Some(r), _) => {
            let (p, q) = parse_ratio(r)?;
            FrcSweep::Locked { p, q }
        }
        (None, FrcSweepArg::Frequency) => FrcSweep::Frequency,
        (None, FrcSweepArg::Spin) => FrcSweep::Spin,
    };
    let (from, to) = (
        args.from.unwrap_or(cfg.omega_bar_from),
        args.to.unwrap_or(cfg.omega_bar_to),
    );
    if !(from.is_finite() && to.is_finite() && from > 0.0 && to > from) {
        return Err(
            ConfigError(format!("--from/--to: need 0 < from < to, got {from}, {to}")).into(),
        );
    }
    if !(1..=60).contains(&args.harmonics) {
        return Err(ConfigError(format!(
            "--harmonics: must be between 1 and 60, got {}",
            args.harmonics
        ))
        .into());
    }
    if !(2..=64).contains(&args.oversampling) {
        return Err(ConfigError(format!(
            "--oversampling: must be between 2 and 64, got {}",
            args.oversampling
        ))
        .into());
    }
    if args.stability_stride == 0 {
        return Err(ConfigError("--stability-stride: must be at least 1".into()).into());
    }
    let stability_method = match args.stability_method.as_str() {
        "monodromy" => StabilityMethod::Monodromy,
        "hill" => StabilityMethod::Hill,
        other => {
            return Err(ConfigError(format!(
                "--stability-method: `{other}` is not available; use monodromy or hill"
            ))
            .into())
        }
    };
    if args.max_points < 2 {
        return Err(ConfigError("--max-points: must be at least 2".into()).into());
    }
    if args.max_branches == 0 {
        return Err(ConfigError("--max-branches: must be at least 1".into()).into());
    }
    let opts = FrcOptions {
        harmonics: args.harmonics,
        oversampling: args.oversampling,
        from_bar: from,
        to_bar: to,
        stability: !args.no_stability,
        stability_stride: args.stability_stride,
        stability_method,
        max_points: args.max_points,
        max_branches: args.max_branches,
        ..Default::default()
    };
    Ok((sweep, opts))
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

pub fn run(cli: &Cli, args: &FrcArgs) -> Result<()> {
    if args.method == "qp" {
        return super::frc_qp::run(cli, args);
    }
    if args.method != "hbm" {
        return Err(ConfigError(format!(
            "--method: `{}` is not available; use hbm or qp (the time-domain response is `rotordyn sweep`)",
            args.method
        ))
        .into());
    }
    let ctx = setup(cli)?;
    let (sweep, mut opts) = options(&ctx, args)?;
    let (from, to) = (opts.from_bar, opts.to_bar);
    // optional harmonic convergence: raise H until the share of the top harmonics is small
    let convergence = args.harmonic_tolerance.map(|tol| HarmonicConvergence {
        tolerance: tol,
        max_harmonics: args.max_harmonics,
        increment: 4,
    });
    let (frc, harmonics) = execute_converging(
        &ctx,
        cli,
        sweep,
        &opts,
        convergence.as_ref(),
        &cli.out,
        "frc",
    )?;
    opts.harmonics = harmonics;
    let w1 = ctx.system.omega1();
    let z0 = ctx.system.reference_length_m();
    let var = if matches!(sweep, FrcSweep::Spin) {
        "Ω̄"
    } else {
        "ω̄"
    };
    match cli.format {
        Format::Csv => print!("{}", std::fs::read_to_string(cli.out.join("frc.csv"))?),
        Format::Json => print!("{}", std::fs::read_to_string(cli.out.join("frc.json"))?),
        Format::Table => {
            println!(
                "Harmonic balance H = {} ({} samples/period): {} points on {} branch(es), {:.1} % of {var} {}–{} covered; {} stable, {} unstable",
                opts.harmonics,
                frc.samples,
                frc.points.len(),
                frc.branches.len(),
                100.0 * frc.coverage.fraction(),
                from,
                to,
                frc.points.iter().filter(|p| p.stable == Some(true)).count(),
                frc.points.iter().filter(|p| p.stable == Some(false)).count()
            );
            for line in coverage_lines(&frc, (from, to), var) {
                println!("  {line}");
            }
            for p in frc.points.iter().filter(|p| p.bifurcation.is_some()) {
                println!(
                    "  {:<16} branch {} at ω̄ = {:.5}, Ω̄ = {:.5}, p2p y_B = {:.4}",
                    bifurcation_name(p.bifurcation.expect("filtered")),
                    p.branch,
                    p.omega_rad_s / w1,
                    p.spin_rad_s / w1,
                    p.p2p_m[3] / z0
                );
            }
            if !cli.quiet {
                eprintln!(
                    "wrote {}/frc.csv, frc.json, frc_<coord>.svg/png",
                    cli.out.display()
                );
            }
        }
    }
    if let Some(message) = uncovered(&frc, (from, to), var) {
        if args.allow_partial {
            if !cli.quiet {
                eprintln!("warning: {message}");
            }
        } else {
            anyhow::bail!("{message} (the results are written; --allow-partial accepts them with exit code 0)");
        }
    }
    Ok(())
}
