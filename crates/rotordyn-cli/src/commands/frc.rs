//! `rotordyn frc --method hbm`: frequency-response curves by harmonic balance and
//! pseudo-arclength continuation, with stability (Hill) and bifurcations.

use crate::artefacts::frc::{coverage_lines, variable, FrcWriter};
use crate::cli::{Cli, FrcArgs, FrcSweepArg};
use crate::context::Context;
use crate::error::ConfigError;
use crate::output::Format;
use anyhow::Result;
use rotordyn::analysis::frc::{
    bifurcation_name, continue_frc_observed, converge, Frc, FrcOptions, FrcPoint, FrcStep,
    FrcSweep, HarmonicConvergence, StabilityMethod,
};
use rotordyn::analysis::observe::{Flow, Progress};
use std::path::Path;

use crate::artefacts::frc::uncovered;

/// Runs a continuation, with optional harmonic convergence ([`converge`]), and writes
/// `<stem>.csv` (rows as they are found; each round of convergence streams its rows afresh),
/// `<stem>.json` and the plots of the last round. Returns the curve and its H.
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
    let mut writer = FrcWriter::new(s, sweep, opts, out, stem, cli.quiet);
    let (frc, harmonics) = match convergence {
        None => {
            let mut watch = |p: &FrcPoint, _: Progress<'_>| {
                writer.point(p, false);
                Flow::Continue
            };
            let frc = continue_frc_observed(s, sweep, opts, &mut watch)
                .map_err(crate::wording::frc_error)?;
            (frc, opts.harmonics)
        }
        Some(c) => {
            let mut watch = |step: &FrcStep, _: Progress<'_>| {
                writer.step(step, c.tolerance);
                Flow::Continue
            };
            let done =
                converge(s, sweep, opts, c, &mut watch).map_err(crate::wording::frc_error)?;
            (done.frc, done.harmonics)
        }
    };
    writer.finish(s, &frc, opts, harmonics, stem)?;
    Ok((frc, harmonics))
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
            let (p, q) = crate::validate::parse_ratio(r)?;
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

pub fn run(cli: &Cli, args: &FrcArgs) -> Result<()> {
    if args.method != "hbm" {
        return Err(ConfigError(format!(
            "--method: `{}` is not available; use hbm or qp (the time-domain response is `rotordyn sweep`)",
            args.method
        ))
        .into());
    }
    let ctx = crate::context::setup(cli)?;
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
    let var = variable(sweep);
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
