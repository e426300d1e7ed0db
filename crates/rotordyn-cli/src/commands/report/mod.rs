//! `rotordyn report` (and `rotordyn` without a command): everything the seed paper shows and
//! more, in one folder — modes, Campbell diagram, the frequency response of every coordinate
//! from the up/down sweep, the resonances found and named, orbits and spectra at each of them
//! and at the paper's own ω̄, `summary.json` and a self-contained `index.html`.
//!
//! The pipeline is one engine call ([`rotordyn::analysis::report::run`]); here: the options
//! from the configuration, the progress lines and streamed files while it runs, then every
//! stage's files, `summary.json` and the page.

mod html;
mod progress;
mod stage_files;
mod summary;

use crate::cli::run::{App, Format, Global, Run};
use crate::sweep_control::plan_for;
use anyhow::{Context as _, Result};
use html::Page;
use progress::ReportProgress;
use rotordyn::analysis::campbell::CampbellOptions;
use rotordyn::analysis::report::ReportStage;
use rotordyn::analysis::report::{run as run_report, ReportOptions};
use rotordyn::analysis::sweep::SweepOptions;
use rotordyn::request::sweep::SweepRequest;
use rotordyn_io::artefacts::resonances::table;
use rotordyn_io::context::Context;
use rotordyn_io::output::write_atomic;
use rotordyn_io::summary::modes_table;
use stage_files::{StageFiles, Written};

/// `rotordyn report`: parse → the engine's report → its files and page.
/// Options of `rotordyn report`.
#[derive(Debug, Default, clap::Args)]
pub struct ReportArgs {
    /// Leave out the time-history CSVs of the orbits (the bulk of the folder); plots, spectra
    /// and lines are still written.
    #[arg(long)]
    pub light: bool,
}

impl Run for ReportArgs {
    fn folder(&self) -> Option<&'static str> {
        Some("report")
    }

    fn run(&self, g: &Global, _: &App) -> Result<()> {
        run(g, self)
    }
}

fn run(cli: &Global, args: &ReportArgs) -> Result<()> {
    let ctx = cli.setup()?;
    let out = cli.out.clone();
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let plan = plan_for::<ReportArgs>(&ctx, &SweepRequest::default())?;
    let opts = options(&ctx, cli, &plan);
    let files = StageFiles::new(&ctx, cli, &plan, &opts, args.light);
    let mut progress = ReportProgress::new(&ctx.system, &opts, &out, cli.quiet, files);
    run_report(&ctx.system, &opts, &mut progress)?;
    let (files, wall) = progress.finish()?;
    let written = files.written(wall)?;
    stage_line(
        cli,
        ReportStage::ALL.len() + 1,
        "summary.json and index.html",
        written.wall,
    );
    let summary = summary::summary_json(&ctx, &written, args.light);
    write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    let page = Page {
        ctx: &ctx,
        out: &out,
        modes: &written.modes,
        found: &written.found,
        orbit_files: &written.orbit_files,
        paper: &written.paper,
        hbm: written.hbm.as_ref(),
        sweep_meta: &written.sweep.meta,
        qp: written.qp.as_ref(),
        paper_rows: &written.paper_rows,
    };
    write_atomic(&out.join("index.html"), html::index_html(&page).as_bytes())?;
    print_result(cli, &ctx, &plan, &written, &summary)
}

/// The report's options from the configuration: the configured sweep (both directions in
/// parallel with two threads or more), the configured Campbell range, `--threads` for the
/// resonance study.
fn options(ctx: &Context, cli: &Global, plan: &SweepOptions) -> ReportOptions {
    let s = &ctx.system;
    let threads = cli.threads();
    let sweep = SweepOptions {
        parallel: threads >= 2,
        ..plan.clone()
    };
    let mut opts = ReportOptions::new(s, sweep);
    let cc = &ctx.loaded.config.campbell;
    opts.campbell = CampbellOptions {
        points: cc.points.clamp(2, 100_000),
        ..*cc
    };
    opts.resonances.threads = threads.clamp(1, 1024);
    opts
}

/// A progress line `[n/8] what (t s)` on standard error unless `--quiet`.
fn stage_line(cli: &Global, n: usize, what: &str, seconds: f64) {
    if !cli.quiet {
        eprintln!(
            "[{n}/{}] {what} ({seconds:.1} s)",
            ReportStage::ALL.len() + 1
        );
    }
}

/// Standard output: `summary.json` (json), `resonances.csv` (csv) or the modes and the
/// resonances (table).
fn print_result(
    cli: &Global,
    ctx: &Context,
    plan: &SweepOptions,
    written: &Written,
    summary: &serde_json::Value,
) -> Result<()> {
    let s = &ctx.system;
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    match cli.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(summary)?),
        Format::Csv => print!(
            "{}",
            std::fs::read_to_string(cli.out.join("resonances.csv"))?
        ),
        Format::Table => {
            print!("{}", modes_table(s, &written.modes));
            println!();
            println!(
                "Resonances of the sweep (ω̄ {:.4}…{:.4}, {} points, up and down):",
                plan.omegas_rad_s[0] / w1,
                plan.omegas_rad_s[plan.omegas_rad_s.len() - 1] / w1,
                plan.omegas_rad_s.len()
            );
            print!("{}", table(&written.found, z0));
            println!();
            println!(
                "Report written to {}/index.html ({:.1} s)",
                cli.out.display(),
                written.wall
            );
        }
    }
    Ok(())
}
