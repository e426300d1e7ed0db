//! `rotordyn resonances`: the sweep, then the engine's resonance study
//! ([`rotordyn::analysis::resonance::study`]): every candidate peak named by the tone that grows
//! there (ω̄ₖ, ω̄ₖ/n, n·ω̄ₖ or a combination with Ω) with its evidence, its soft/hard character
//! and the loops of its orbit; the candidates nothing explains listed apart.

use crate::cli::run::{flag_error, App, Format, Global, Run};
use crate::commands::sweep::SweepArgs;
use crate::sweep_control::{check_outcomes, execute, plan_for};
use anyhow::Result;
use rotordyn::analysis::observe::{Flow, Progress};
use rotordyn::analysis::resonance::{study, Probe};
use rotordyn_io::artefacts::resonances::{
    study_json, table, write_figures, write_table, ProbeProgress,
};
use rotordyn_io::artefacts::sweep::plot_coordinates;
use rotordyn_io::error::ConfigError;
use rotordyn_io::plan::resonance_study;

/// Options of `rotordyn resonances`: those of the sweep.
#[derive(Debug, clap::Args)]
pub struct ResonancesArgs {
    #[command(flatten)]
    pub sweep: SweepArgs,
}

impl Run for ResonancesArgs {
    fn folder(&self) -> Option<&'static str> {
        Some("resonances")
    }

    fn check(&self) -> Result<(), ConfigError> {
        if self.sweep.resume {
            return Err(ConfigError(
                "--resume: only `rotordyn sweep` resumes; rerun `rotordyn resonances` whole".into(),
            ));
        }
        self.sweep
            .request()
            .validate()
            .map_err(|e| flag_error::<Self>(&e))
    }

    fn run(&self, g: &Global, _: &App) -> Result<()> {
        run(g, &self.sweep)
    }
}

fn run(cli: &Global, args: &SweepArgs) -> Result<()> {
    let ctx = cli.setup()?;
    let plan = plan_for::<ResonancesArgs>(&ctx, &args.request())?;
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
        &resonance_study(cli.threads(), plan.steady),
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
