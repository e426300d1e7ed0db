//! `rotordyn sweep`: the frequency response by time integration, up and/or down in ω̄, rows
//! written as they are computed.

use crate::cli::{Cli, SweepArgs};
use crate::context::Context as RunContext;
use crate::output::Format;
use crate::sweep_control::{check_outcomes, regime_warning, resume_precheck, Control};
use anyhow::Result;
use rotordyn::analysis::steady::Outcome;

use crate::artefacts::sweep::{plot_coordinates, table, SweepRun};
use crate::sweep_control::{execute_with, plan_for};

pub fn run(cli: &Cli, args: &SweepArgs) -> Result<()> {
    let ctx = crate::context::setup(cli)?;
    let plan = plan_for(&ctx, &args.request(), "sweep")?;
    let coords = plot_coordinates(&args.plot)?;
    if args.resume {
        resume_precheck(&cli.out)?;
    }
    crate::interrupt::stoppable();
    let control = Control {
        resume: args.resume,
        stop: Some(crate::interrupt::flag()),
    };
    let run = execute_with(&ctx, cli, &plan, &coords, args.linear_y, &cli.out, &control)?;
    report_run(cli, &ctx, &plan, &run)?;
    if !cli.quiet {
        if let Some(w) = regime_warning(&ctx, &run.points) {
            eprintln!("warning: {w}");
        }
    }
    let total = plan.total_points();
    if run.interrupted {
        return Err(crate::interrupt::Interrupted(format!(
            "interrupted: {} of {total} points done and kept in {}; continue with the same \
             command and --resume",
            run.points.len(),
            cli.out.display()
        ))
        .into());
    }
    check_outcomes(&run.points, args.strict)
}

fn report_run(
    cli: &Cli,
    ctx: &RunContext,
    plan: &rotordyn::analysis::sweep::SweepOptions,
    run: &SweepRun,
) -> Result<()> {
    let s = &ctx.system;
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let (result, meta, wall) = (&run.points, &run.meta, run.wall_s);
    let dirs = &plan.directions;
    let n = plan.omegas_rad_s.len();
    let (from, to) = (plan.omegas_rad_s[0] / w1, plan.omegas_rad_s[n - 1] / w1);
    let counts = |o: &str| {
        result
            .iter()
            .filter(|p| p.result.outcome.as_str() == o)
            .count()
    };
    let csv = table(result, w1, z0).to_csv()?;
    match cli.format {
        Format::Csv => print!("{csv}"),
        Format::Json => println!("{}", serde_json::to_string_pretty(meta)?),
        Format::Table => {
            println!(
                "Sweep ω̄ {from:.4}…{to:.4}, {n} points × {} direction(s), Ω̄ = {:.4}: {} steady, {} not steady, {} failed; {:.1} s wall",
                dirs.len(),
                s.spin() / w1,
                counts("steady"),
                counts("not_steady"),
                counts("failed"),
                wall
            );
            for d in dirs {
                let peak = result
                    .iter()
                    .filter(|p| {
                        p.direction == *d && !matches!(p.result.outcome, Outcome::Failed(_))
                    })
                    .max_by(|a, b| a.result.p2p_m[3].total_cmp(&b.result.p2p_m[3]));
                if let Some(p) = peak {
                    println!(
                        "  {}: largest p2p y_B = {:.4} z0 at ω̄ = {:.4}",
                        d.as_str(),
                        p.result.p2p_m[3] / z0,
                        p.result.omega_rad_s / w1
                    );
                }
            }
            if !cli.quiet {
                eprintln!(
                    "wrote {}/sweep.csv, sweep.json and plots",
                    cli.out.display()
                );
            }
        }
    }
    Ok(())
}
