//! `rotordyn frc --method qp`: the quasi-periodic response to the joint excitation (unbalance
//! at Ω, support vibration at ω) as a 2-torus, by quasi-periodic harmonic balance, continued in
//! ω̄ at the configured spin, with stability by Lyapunov exponents.

use crate::cli::run::{Format, Global};
use anyhow::Result;
use rotordyn::analysis::observe::{Flow, Progress};
use rotordyn::analysis::torus::{
    torus_study, Quality, TorusCurve, TorusOptions, TorusPoint, TorusStudy, STABILITY_STAGE,
};
use rotordyn::request::frc::FrcRequest;
use rotordyn_io::artefacts::torus::TorusWriter;
use rotordyn_io::context::Context;
use rotordyn_io::plan::Name;
use rotordyn_io::wording::torus_error;
use std::path::Path;

/// Runs the torus study (the continuation, or the explicit points) and writes `<stem>.csv`
/// (rows streamed into `<stem>.csv.partial` as they are found, the whole table with stability
/// at the end), `<stem>.json` and `<stem>_<coord>.svg/png`.
pub fn execute(
    ctx: &Context,
    cli: &Global,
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
    let curve = torus_study(s, &study, &mut observer).map_err(torus_error)?;
    writer.finish(s, &curve, stem)?;
    Ok(curve)
}

/// `rotordyn frc --method qp`.
/// `rotordyn frc --method qp` of the request `req`, its fields named by `name` (the flags).
pub fn run(cli: &Global, req: &FrcRequest, name: Name<'_>) -> Result<()> {
    let ctx = cli.setup()?;
    let (opts, bars) = rotordyn_io::plan::torus(&ctx, req, name)?;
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
