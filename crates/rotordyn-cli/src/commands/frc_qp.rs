//! `rotordyn frc --method qp`: the quasi-periodic response to the joint excitation (unbalance
//! at Ω, support vibration at ω) as a 2-torus, by quasi-periodic harmonic balance, continued in
//! ω̄ at the configured spin, with stability by Lyapunov exponents.

use super::Context;
use crate::artefacts::torus::TorusWriter;
use crate::cli::{Cli, FrcArgs};
use crate::config::ConfigError;
use crate::output::Format;
use anyhow::Result;
use rotordyn::analysis::observe::{Flow, Progress};
use rotordyn::analysis::torus::{
    torus_study, Quality, TorusCurve, TorusOptions, TorusPoint, TorusStudy, STABILITY_STAGE,
};
use rotordyn::numerics::qphbm::Truncation;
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

/// `--truncation` with its orders.
fn truncation(q: &QpArgs) -> Result<Truncation> {
    let t = match q.truncation.as_str() {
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
    Ok(t)
}

/// Reads the qp options from the command line.
///
/// # Errors
///
/// A [`ConfigError`] naming the flag.
pub fn options(ctx: &Context, args: &FrcArgs) -> Result<(TorusOptions, Option<Vec<f64>>)> {
    let cfg = &ctx.loaded.config.sweep;
    let q = &args.qp;
    let truncation = truncation(q)?;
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
            crate::validate::list_len("--omega-bars", list.len())?;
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

/// Runs the torus study (the continuation, or the explicit points) and writes `<stem>.csv`
/// (rows streamed into `<stem>.csv.partial` as they are found, the whole table with stability
/// at the end), `<stem>.json` and `<stem>_<coord>.svg/png`.
pub fn execute(
    ctx: &Context,
    cli: &Cli,
    opts: &TorusOptions,
    omega_bars: Option<&[f64]>,
    out: &Path,
    stem: &str,
) -> Result<TorusCurve> {
    let s = &ctx.system;
    let study = match omega_bars {
        Some(list) => TorusStudy::points(opts.clone(), list),
        None => TorusStudy::continuation(opts.clone()),
    };
    let mut writer = TorusWriter::create(s, out, stem, cli.quiet);
    let mut observer = |p: &TorusPoint, progress: Progress<'_>| {
        // the stability pass reports each point again: it is streamed already
        if progress.stage != STABILITY_STAGE {
            writer.point(p);
        }
        Flow::Continue
    };
    let curve = torus_study(s, &study, &mut observer).map_err(crate::wording::torus_error)?;
    writer.finish(s, &curve, stem)?;
    Ok(curve)
}

/// `rotordyn frc --method qp`.
pub fn run(cli: &Cli, args: &FrcArgs) -> Result<()> {
    let ctx = super::setup(cli)?;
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
