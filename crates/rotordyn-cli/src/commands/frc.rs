//! `rotordyn frc --method hbm`: frequency-response curves by harmonic balance and
//! pseudo-arclength continuation, with stability (Hill) and bifurcations.

use crate::artefacts::frc::{coverage_lines, variable, FrcWriter};
use crate::cli::{field_error, flag, Cli, FrcArgs};
use crate::config::SweepConfig;
use crate::context::Context;
use crate::error::ConfigError;
use crate::output::Format;
use anyhow::Result;
use rotordyn::analysis::frc::{
    bifurcation_name, continue_frc_observed, converge, Frc, FrcOptions, FrcPoint, FrcStep,
    FrcSweep, HarmonicConvergence,
};
use rotordyn::analysis::observe::{Flow, Progress};
use rotordyn::request::frc::FrcRequest;
use rotordyn::request::limits::FieldError;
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

/// The periodic method's options from the request of `rotordyn frc`, the range's defaults from
/// `[sweep]`.
///
/// # Errors
///
/// A [`ConfigError`] naming the flag, or the configuration key of a default.
pub fn options(ctx: &Context, req: &FrcRequest) -> Result<(FrcSweep, FrcOptions)> {
    options_named(ctx, req, &|f| flag("frc", f))
}

/// [`options`] with each field the user gave shown by `name` (the bindings: the keyword).
///
/// # Errors
///
/// A [`ConfigError`] naming the field, or the configuration key of a default.
pub fn options_named(
    ctx: &Context,
    req: &FrcRequest,
    name: &dyn Fn(&str) -> String,
) -> Result<(FrcSweep, FrcOptions)> {
    let cfg = &ctx.loaded.config.sweep;
    req.hbm_options((cfg.omega_bar_from, cfg.omega_bar_to))
        .map_err(|e| frc_error(req, &e, name).into())
}

/// A request's error in `rotordyn frc`: a field the request left to `[sweep]` by its key, the
/// others by `name`.
pub fn frc_error(req: &FrcRequest, e: &FieldError, name: &dyn Fn(&str) -> String) -> ConfigError {
    let given = |f: &str| match f {
        "omega_from" => req.omega_from.is_some(),
        "omega_to" => req.omega_to.is_some(),
        _ => true,
    };
    field_error(e, |f| SweepConfig::shown(f, given(f), name))
}

pub fn run(cli: &Cli, args: &FrcArgs) -> Result<()> {
    let ctx = crate::context::setup(cli)?;
    let (sweep, mut opts) = options(&ctx, &args.request())?;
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
