//! `rotordyn resonances`: the sweep, then the engine's resonance study
//! ([`rotordyn::analysis::resonance::study`]): every candidate peak named by the tone that grows
//! there (ω̄ₖ, ω̄ₖ/n, n·ω̄ₖ or a combination with Ω) with its evidence, its soft/hard character
//! and the loops of its orbit; the candidates nothing explains listed apart.

use crate::artefacts::resonances::{study_json, table, write_figures, write_table, ProbeProgress};
use crate::artefacts::sweep::plot_coordinates;
use crate::cli::{Cli, SweepArgs};
use crate::output::Format;
use crate::sweep_control::{check_outcomes, execute, plan_for};
use anyhow::Result;
use rotordyn::analysis::observe::{Flow, Progress};
use rotordyn::analysis::orbit::OrbitOptions;
use rotordyn::analysis::resonance::{study, Probe, StudyOptions};
use rotordyn::analysis::steady::SteadyOptions;

/// The study options of the CLI: the configured steady-state options, the orbit records of the
/// report (16384 samples over eight windows) and `--threads`.
pub fn study_options(cli: &Cli, steady: SteadyOptions) -> StudyOptions {
    StudyOptions {
        orbit: OrbitOptions {
            steady,
            ..OrbitOptions::default()
        },
        threads: cli.threads().clamp(1, 1024),
        ..StudyOptions::default()
    }
}

pub fn run(cli: &Cli, args: &SweepArgs) -> Result<()> {
    let ctx = crate::context::setup(cli)?;
    let plan = plan_for(&ctx, &args.request(), "resonances")?;
    let coords = plot_coordinates(&args.plot)?;
    let run = execute(&ctx, cli, &plan, &coords, args.linear_y, &cli.out)?;
    let s = &ctx.system;
    let mut progress = ProbeProgress::new(cli.quiet);
    let mut watch = |p: &Probe, pr: Progress<'_>| {
        progress.probe(p, pr.done, pr.total);
        Flow::Continue
    };
    let st = study(
        s,
        &run.points,
        &run.modes.modes,
        &study_options(cli, plan.steady),
        &mut watch,
    )?;
    progress.finish();
    let z0 = s.reference_length_m();
    let csv = write_table(&st, z0, &cli.out)?;
    write_figures(s, &run.points, &run.modes.modes, &st, &cli.out)?;
    match cli.format {
        Format::Csv => print!("{csv}"),
        Format::Json => println!("{}", serde_json::to_string_pretty(&study_json(&st, z0))?),
        Format::Table => {
            print!("{}", table(&st, z0));
            if !cli.quiet {
                eprintln!(
                    "wrote {}/resonances.csv and the sweep files",
                    cli.out.display()
                );
            }
        }
    }
    check_outcomes(&run.points, args.strict)
}
