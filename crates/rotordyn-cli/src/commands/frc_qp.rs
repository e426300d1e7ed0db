//! `rotordyn frc --method qp`: the quasi-periodic response to the joint excitation (unbalance
//! at Ω, support vibration at ω) as a 2-torus, by quasi-periodic harmonic balance, continued in
//! ω̄ at the configured spin, with stability by Lyapunov exponents.

use super::sweep::COORDS;
use super::{setup, Context};
use crate::cli::{Cli, FrcArgs};
use crate::config::ConfigError;
use crate::output::{csv_row, csv_string, write_atomic, Format};
use crate::plot::{Chart, LineStyle, Series};
use crate::table::{Cell, Kind, Table};
use anyhow::{Context as _, Result};
use rotordyn::analysis::torus::{
    continue_torus, solve_torus_points, Quality, StabilitySource, TorusCurve, TorusError,
    TorusOptions, TorusPoint,
};
use rotordyn::numerics::qphbm::Truncation;
use serde_json::json;
use std::io::Write;
use std::path::Path;

/// Options of `rotordyn frc` that only `--method qp` uses.
#[derive(Debug, Clone, clap::Args)]
pub struct QpArgs {
    /// (qp) Solve at exactly these ω̄ (comma-separated), each started from the previous one,
    /// instead of continuing over --from/--to.
    #[arg(long, value_delimiter = ',')]
    pub omega_bars: Option<Vec<f64>>,
    /// (qp) Truncation set of the harmonics (k₁, k₂) of (Ω, ω): `box` (|k₁| ≤ --spin-harmonics,
    /// |k₂| ≤ --support-harmonics) or `diamond` (|k₁| + |k₂| ≤ --diamond-order).
    #[arg(long, default_value = "box")]
    pub truncation: String,
    /// (qp) Largest harmonic of the spin Ω in the box.
    #[arg(long, default_value_t = 2)]
    pub spin_harmonics: usize,
    /// (qp) Largest harmonic of the support frequency ω in the box.
    #[arg(long, default_value_t = 8)]
    pub support_harmonics: usize,
    /// (qp) Largest order |k₁| + |k₂| of the diamond.
    #[arg(long, default_value_t = 8)]
    pub diamond_order: usize,
    /// (qp) Points confirmed by a direct time integration started on the torus (the first
    /// and both sides of the stability changes).
    #[arg(long, default_value_t = 4)]
    pub time_checks: usize,
}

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
fn row(p: &TorusPoint, grid: (usize, usize), w1: f64, z0: f64) -> Vec<String> {
    table([p], grid, w1, z0).row_text(0)
}

/// Reads the qp options from the command line.
///
/// # Errors
///
/// A [`ConfigError`] naming the flag.
pub fn options(ctx: &Context, args: &FrcArgs) -> Result<(TorusOptions, Option<Vec<f64>>)> {
    let cfg = &ctx.loaded.config.sweep;
    let q = &args.qp;
    let truncation = match q.truncation.as_str() {
        "box" => {
            if q.support_harmonics == 0 || q.support_harmonics > 40 || q.spin_harmonics > 20 {
                return Err(ConfigError(format!(
                    "--support-harmonics/--spin-harmonics: need 1 ≤ support ≤ 40 and spin ≤ 20, got {} and {}",
                    q.support_harmonics, q.spin_harmonics
                ))
                .into());
            }
            Truncation::Box {
                h1: q.spin_harmonics,
                h2: q.support_harmonics,
            }
        }
        "diamond" => {
            if !(1..=30).contains(&q.diamond_order) {
                return Err(ConfigError(format!(
                    "--diamond-order: must be between 1 and 30, got {}",
                    q.diamond_order
                ))
                .into());
            }
            Truncation::Diamond { h: q.diamond_order }
        }
        other => {
            return Err(ConfigError(format!(
                "--truncation: `{other}` is not one of box, diamond"
            ))
            .into())
        }
    };
    if !(3..=64).contains(&args.oversampling) {
        return Err(ConfigError(format!(
            "--oversampling: with --method qp must be between 3 and 64 (the Hertz law is not smooth), got {}",
            args.oversampling
        ))
        .into());
    }
    if args.stability_stride == 0 {
        return Err(ConfigError("--stability-stride: must be at least 1".into()).into());
    }
    let bars = match &q.omega_bars {
        Some(list) => {
            if args.from.is_some() || args.to.is_some() {
                return Err(ConfigError(
                    "--omega-bars: give either --omega-bars or --from/--to, not both".into(),
                )
                .into());
            }
            if list.is_empty() || list.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(ConfigError(format!(
                    "--omega-bars: need positive numbers, got {list:?}"
                ))
                .into());
            }
            Some(list.clone())
        }
        None => None,
    };
    let (from, to) = (
        args.from.unwrap_or(cfg.omega_bar_from),
        args.to.unwrap_or(cfg.omega_bar_to),
    );
    if bars.is_none() && !(from.is_finite() && to.is_finite() && from > 0.0 && to > from) {
        return Err(
            ConfigError(format!("--from/--to: need 0 < from < to, got {from}, {to}")).into(),
        );
    }
    if ctx.system.spin() == 0.0 {
        return Err(ConfigError(
            "--method qp: the spin is zero, the response is periodic: use --method hbm".into(),
        )
        .into());
    }
    let opts = TorusOptions {
        truncation,
        oversampling: args.oversampling,
        from_bar: from,
        to_bar: to,
        stability: !args.no_stability,
        stability_stride: args.stability_stride,
        time_checks: q.time_checks,
        ..Default::default()
    };
    Ok((opts, bars))
}

/// An engine error of the torus: a case or options it cannot take are the user's
/// ([`ConfigError`]).
pub fn error(e: TorusError) -> anyhow::Error {
    if e.is_input_error() {
        anyhow::Error::new(ConfigError(e.to_string()))
    } else {
        anyhow::anyhow!("{e}")
    }
}

/// Runs the continuation (or the explicit points) and writes `<stem>.csv` (rows as they are
/// found, rewritten at the end with stability), `<stem>.json` and `<stem>_<coord>.svg/png`.
pub fn execute(
    ctx: &Context,
    cli: &Cli,
    opts: &TorusOptions,
    omega_bars: Option<&[f64]>,
    out: &Path,
    stem: &str,
) -> Result<TorusCurve> {
    let s = &ctx.system;
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let path = out.join(format!("{stem}.csv"));
    let mut file =
        std::fs::File::create(&path).with_context(|| format!("cannot write {}", path.display()))?;
    file.write_all(csv_string(&HEADER, &[])?.as_bytes())?;
    let bar = if cli.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new_spinner()
    };
    let mut io_error = None;
    let clock = std::time::Instant::now();
    let grid_guess = (0, 0);
    let observer = |p: &TorusPoint| {
        if let Err(e) = csv_row(&row(p, grid_guess, w1, z0))
            .map_err(std::io::Error::other)
            .and_then(|l| file.write_all(l.as_bytes()))
        {
            io_error.get_or_insert(e);
        }
        bar.set_message(format!(
            "torus continuation: {} points, ω̄ = {:.4}",
            p.index + 1,
            p.omega_rad_s / w1
        ));
        bar.tick();
    };
    let curve = match omega_bars {
        Some(list) => solve_torus_points(s, list, opts, observer),
        None => continue_torus(s, opts, observer),
    }
    .map_err(error)?;
    bar.finish_and_clear();
    if let Some(e) = io_error {
        return Err(e).with_context(|| format!("writing {}", path.display()));
    }
    let wall = clock.elapsed().as_secs_f64();
    write_atomic(
        &path,
        table(&curve.points, curve.grid, w1, z0)
            .to_csv()?
            .as_bytes(),
    )?;
    for c in [3usize, 0, 1, 2, 4] {
        chart(&curve, c, w1, z0, s.preload().is_some())
            .save(&out.join(format!("{stem}_{}", COORDS[c])), (1100, 650))?;
    }
    let meta = meta(s, &curve, wall);
    write_atomic(
        &out.join(format!("{stem}.json")),
        serde_json::to_string_pretty(&meta)?.as_bytes(),
    )?;
    Ok(curve)
}

/// `frc.json` (`--method qp`): the curve's summary (truncation, grid, coverage and gaps,
/// stability changes, folds, time checks, quality counts, largest residuals, timing).
pub fn meta(
    s: &rotordyn::model::system::RotorBearingSystem,
    curve: &TorusCurve,
    wall: f64,
) -> serde_json::Value {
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
    json!({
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
        "folds": curve.points.iter().filter(|p| p.event == Some(rotordyn::analysis::torus::TorusEvent::Fold)).map(|p| p.omega_rad_s / w1).collect::<Vec<_>>(),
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
    })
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

/// `rotordyn frc --method qp`.
pub fn run(cli: &Cli, args: &FrcArgs) -> Result<()> {
    let ctx = setup(cli)?;
    if args.lock_ratio.is_some() {
        return Err(ConfigError(
            "--lock-ratio: a locked ratio is periodic; use --method hbm with it".into(),
        )
        .into());
    }
    let (opts, bars) = options(&ctx, args)?;
    let curve = execute(&ctx, cli, &opts, bars.as_deref(), &cli.out, "frc")?;
    let w1 = ctx.system.omega1();
    let z0 = ctx.system.reference_length_m();
    match cli.format {
        Format::Csv => print!("{}", std::fs::read_to_string(cli.out.join("frc.csv"))?),
        Format::Json => print!("{}", std::fs::read_to_string(cli.out.join("frc.json"))?),
        Format::Table => {
            let count = |q: Quality| curve.points.iter().filter(|p| p.quality == q).count();
            println!(
                "Quasi-periodic harmonic balance, {} ({} harmonics, grid {}×{}): {} points, coverage {:.1} %, stop {:?}",
                curve.truncation,
                curve.points.first().map_or(0, |p| p.harmonics),
                curve.grid.0,
                curve.grid.1,
                curve.points.len(),
                100.0 * curve.coverage,
                curve.stop
            );
            println!(
                "  stable {}, unstable {}; quality: ok {}, truncated {}, aliased {}, ill-conditioned {}, not converged {}",
                curve.points.iter().filter(|p| p.stable == Some(true)).count(),
                curve.points.iter().filter(|p| p.stable == Some(false)).count(),
                count(Quality::Ok),
                count(Quality::Truncated),
                count(Quality::Aliased),
                count(Quality::IllConditioned),
                count(Quality::NotConverged)
            );
            for (a, b) in &curve.gaps {
                println!("  not continued: ω̄ {a:.4} … {b:.4}");
            }
            for (w, e) in &curve.stability_changes {
                println!("  {:<16} at ω̄ ≈ {w:.4}", e.name());
            }
            if let Some(p) = curve
                .points
                .iter()
                .filter(|p| p.p2p_m[3].is_finite())
                .max_by(|a, b| a.p2p_m[3].total_cmp(&b.p2p_m[3]))
            {
                println!(
                    "  largest p2p y_B = {:.4} z0 at ω̄ = {:.4}",
                    p.p2p_m[3] / z0,
                    p.omega_rad_s / w1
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
    Ok(())
}

/// The torus envelope of coordinate `c` beside the time-domain sweep (its points: steady up,
/// steady down, not steady): the joint-excitation frequency response two ways.
pub fn beside_sweep_chart(
    curve: &TorusCurve,
    sweep: &[rotordyn::analysis::sweep::SweepPoint],
    c: usize,
    w1: f64,
    z0: f64,
    ball: bool,
) -> Chart {
    use rotordyn::analysis::steady::Outcome;
    use rotordyn::analysis::sweep::Direction;
    let mut chart = chart(curve, c, w1, z0, ball);
    chart.title = format!(
        "Joint excitation: torus continuation (lines) and time-domain sweep (dots), {}",
        COORDS[c]
    );
    let pick = |f: &dyn Fn(&rotordyn::analysis::sweep::SweepPoint) -> bool| -> Vec<(f64, f64)> {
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

/// The report's section: the configured joint excitation continued as a torus, written as
/// `frc_qp.*` and `frc_qp_sweep_<coord>.svg/png`; returns the curve and the HTML of the
/// section (None, with a note on the console, when it cannot run).
pub fn report_section(
    ctx: &Context,
    cli: &Cli,
    out: &Path,
    sweep: &[rotordyn::analysis::sweep::SweepPoint],
    from_bar: f64,
    to_bar: f64,
) -> Option<(TorusCurve, String)> {
    let s = &ctx.system;
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let unbalance = s.unbalance_active();
    let support = s.spec().support_acceleration_m_s2.iter().any(|a| *a != 0.0);
    if !(unbalance && support) {
        return None;
    }
    let opts = TorusOptions {
        from_bar,
        to_bar,
        ..Default::default()
    };
    let curve = match execute(ctx, cli, &opts, None, out, "frc_qp") {
        Ok(c) => c,
        Err(e) => {
            if !cli.quiet {
                eprintln!("  quasi-periodic harmonic balance: {e:#}");
            }
            return None;
        }
    };
    for c in [3usize, 4] {
        if let Err(e) = beside_sweep_chart(&curve, sweep, c, w1, z0, s.preload().is_some()).save(
            &out.join(format!("frc_qp_sweep_{}", COORDS[c])),
            (1100, 650),
        ) {
            if !cli.quiet {
                eprintln!("  quasi-periodic plot: {e:#}");
            }
            return None;
        }
    }
    let count = |q: Quality| curve.points.iter().filter(|p| p.quality == q).count();
    let flagged = curve.points.len() - count(Quality::Ok);
    let mut h = String::new();
    h.push_str(&format!(
        "<h3>The joint excitation as a torus (quasi-periodic harmonic balance)</h3>\n<p>With the unbalance at Ω and the support vibration at ω together the steady response is quasi-periodic: it lives on a 2-torus in the phases (Ωt, ωt). Here the torus itself is continued in ω̄ at Ω̄ = {:.3} ({}, {} harmonics, AFT grid {}×{}), straight through the rational ratios ω/Ω, so its peak-to-peak value is the envelope over the torus — defined at every ω̄ and independent of record length and relative phase — with stability by Lyapunov exponents of the map strobed at 2π/Ω (solid stable, dashed unstable). The dots are the time-domain sweep above. {} points, coverage of the range {:.1} %{}; {} points are flagged (the outer harmonics carry more than 1 %, or the residual on a grid twice as fine exceeds 0.1 % of the load): around the axial resonance the balls lose contact and the harmonic set is too small there, so the curve is shown but not trusted in that band.</p>\n",
        s.spin() / w1,
        curve.truncation,
        curve.points.first().map_or(0, |p| p.harmonics),
        curve.grid.0,
        curve.grid.1,
        curve.points.len(),
        100.0 * curve.coverage,
        if curve.gaps.is_empty() {
            String::new()
        } else {
            format!(
                " (not continued: {})",
                curve
                    .gaps
                    .iter()
                    .map(|(a, b)| format!("ω̄ {a:.3}…{b:.3}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        },
        flagged
    ));
    if !curve.stability_changes.is_empty() {
        h.push_str(&format!(
            "<p>Changes of stability: {}.</p>\n",
            curve
                .stability_changes
                .iter()
                .map(|(w, e)| format!("{} at ω̄ ≈ {w:.4}", e.name().replace('_', " ")))
                .collect::<Vec<_>>()
                .join("; ")
        ));
    }
    Some((curve, h))
}
