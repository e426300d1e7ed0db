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
mod summary;

use super::Context;
use crate::artefacts::frc::FrcWriter;
use crate::artefacts::orbit::write_files;
use crate::artefacts::resonances::{table, write_figures, write_table};
use crate::artefacts::sweep::SweepWriter;
use crate::artefacts::sweep::{write_run, RunInfo, SweepRun};
use crate::artefacts::torus::beside_sweep_chart;
use crate::artefacts::torus::TorusWriter;
use crate::artefacts::COORDS;
use crate::cli::{Cli, ReportArgs, SweepArgs};
use crate::output::{write_atomic, Format};
use crate::summary::modes_table;
use crate::sweep_control::plan;
use anyhow::{Context as _, Result};
use html::Page;
use progress::ReportProgress;
use rotordyn::analysis::campbell::CampbellOptions;
use rotordyn::analysis::frc::Frc;
use rotordyn::analysis::modes::ModalResult;
use rotordyn::analysis::report::{run as run_report, PaperOrbit, ReportData, ReportOptions};
use rotordyn::analysis::report::{ReportStage, StageResult};
use rotordyn::analysis::resonance::{Resonance, ResonanceStudy};
use rotordyn::analysis::sweep::SweepOptions;
use rotordyn::analysis::torus::TorusCurve;
use std::path::Path;

/// `(title, orbit svg, spectrum svg)` of each resonance's orbit files.
type OrbitFiles = Vec<(String, String, String)>;

/// `rotordyn report`: parse → the engine's report → its files and page.
pub fn run(cli: &Cli, args: &ReportArgs) -> Result<()> {
    let ctx = super::setup(cli)?;
    let out = cli.out.clone();
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let plan = plan(&ctx, &SweepArgs::default())?;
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
fn options(ctx: &Context, cli: &Cli, plan: &SweepOptions) -> ReportOptions {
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
fn stage_line(cli: &Cli, n: usize, what: &str, seconds: f64) {
    if !cli.quiet {
        eprintln!(
            "[{n}/{}] {what} ({seconds:.1} s)",
            ReportStage::ALL.len() + 1
        );
    }
}

/// What the files were written from, for `summary.json`, the page and the console.
struct Written {
    modes: ModalResult,
    campbell: rotordyn::analysis::campbell::Campbell,
    sweep: SweepRun,
    found: ResonanceStudy,
    paper_rows: Vec<rotordyn::analysis::resonance::PaperRow>,
    orbit_files: OrbitFiles,
    paper: Vec<PaperOrbit>,
    hbm: Option<Frc>,
    qp: Option<TorusCurve>,
    wall: f64,
}

/// The writers of the files that streamed during a stage, handed over when it ends.
#[derive(Default)]
pub(super) struct Streams {
    /// The sweep's writer and the stage's wall-clock time (s).
    pub sweep: Option<(SweepWriter, f64)>,
    /// The harmonic balance's writer.
    pub frc: Option<FrcWriter>,
    /// The torus's writer (once a point was found).
    pub torus: Option<TorusWriter>,
}

/// Each stage's files, written as soon as the engine reports that the stage ended
/// ([`ReportEvent::Finished`](rotordyn::analysis::report::ReportEvent::Finished)), so that a
/// report killed midway keeps the files of every stage it finished; what they were written
/// from is kept for `summary.json` and the page.
pub(super) struct StageFiles<'a> {
    ctx: &'a Context,
    cli: &'a Cli,
    plan: &'a SweepOptions,
    opts: &'a ReportOptions,
    light: bool,
    modes: Option<ModalResult>,
    campbell: Option<rotordyn::analysis::campbell::Campbell>,
    sweep: Option<SweepRun>,
    found: Option<ResonanceStudy>,
    paper_rows: Vec<rotordyn::analysis::resonance::PaperRow>,
    orbit_files: OrbitFiles,
    paper: Option<Vec<PaperOrbit>>,
    hbm: Option<Frc>,
    qp: Option<TorusCurve>,
}

impl<'a> StageFiles<'a> {
    fn new(
        ctx: &'a Context,
        cli: &'a Cli,
        plan: &'a SweepOptions,
        opts: &'a ReportOptions,
        light: bool,
    ) -> Self {
        StageFiles {
            ctx,
            cli,
            plan,
            opts,
            light,
            modes: None,
            campbell: None,
            sweep: None,
            found: None,
            paper_rows: Vec::new(),
            orbit_files: Vec::new(),
            paper: None,
            hbm: None,
            qp: None,
        }
    }

    /// Writes the files of `stage`, which has just ended, from the report's `data` so far
    /// and the stage's `streams`.
    pub(super) fn stage_done(
        &mut self,
        stage: ReportStage,
        data: &ReportData,
        streams: Streams,
    ) -> Result<()> {
        let (ctx, cli, out) = (self.ctx, self.cli, &self.cli.out);
        let s = &ctx.system;
        match stage {
            ReportStage::Modes => {
                if let Some(modes) = &data.modes {
                    write_atomic(&out.join("modes.txt"), modes_table(s, modes).as_bytes())?;
                    write_atomic(
                        &out.join("modes.csv"),
                        crate::summary::modes_csv(modes)?.as_bytes(),
                    )?;
                    self.modes = Some(modes.clone());
                }
            }
            ReportStage::Campbell => {
                if let Some(campbell) = &data.campbell {
                    crate::artefacts::campbell::write_campbell(s, campbell, out)?;
                    self.campbell = Some(campbell.clone());
                }
            }
            ReportStage::Sweep => {
                if let (Some(swept), Some((writer, wall_s)), Some(modes)) =
                    (&data.sweep, streams.sweep, &self.modes)
                {
                    self.sweep = Some(self.write_sweep(swept, writer, wall_s, modes)?);
                }
            }
            ReportStage::Resonances => {
                if let (Some(found), Some(sweep)) = (&data.resonances, &self.sweep) {
                    self.orbit_files = write_resonances(ctx, out, sweep, found, self.light)?;
                    self.found = Some(found.clone());
                    self.paper_rows = data.paper_comparison.clone().unwrap_or_default();
                }
            }
            ReportStage::PaperOrbits => {
                if let Some(paper) = &data.paper_orbits {
                    write_paper_orbits(ctx, cli, paper, self.light)?;
                    self.paper = Some(paper.clone());
                }
            }
            ReportStage::HarmonicBalance => match (&data.harmonic_balance, streams.frc) {
                (StageResult::Done(c), Some(w)) => {
                    let frc = &self.opts.harmonic_balance.as_ref().expect("ran").frc;
                    w.finish(s, &c.frc, frc, c.harmonics, "frc")?;
                    self.hbm = Some(c.frc.clone());
                }
                (StageResult::Failed(e), _) => note(
                    cli,
                    &format!(
                        "  harmonic balance: {}",
                        crate::wording::frc_error(e.clone())
                    ),
                ),
                _ => {}
            },
            ReportStage::Torus => match (&data.torus, streams.torus, &self.sweep) {
                (StageResult::Done(c), Some(w), Some(sweep)) => {
                    self.qp = write_torus(ctx, cli, sweep, c, w);
                }
                (StageResult::Failed(e), _, _) => note(
                    cli,
                    &format!(
                        "  quasi-periodic harmonic balance: {}",
                        crate::wording::torus_error(e.clone())
                    ),
                ),
                _ => {}
            },
        }
        Ok(())
    }

    /// The sweep's files from its points and its streamed writer.
    fn write_sweep(
        &self,
        swept: &rotordyn::analysis::sweep::Swept,
        writer: SweepWriter,
        wall_s: f64,
        modes: &ModalResult,
    ) -> Result<SweepRun> {
        let (plan, cli) = (self.plan, self.cli);
        let total = plan.total_points();
        let (points, complete) = writer.finish(Vec::new(), swept.points.clone(), total)?;
        let info = RunInfo {
            wall_s,
            threads: cli.threads(),
            complete,
            resumed: false,
        };
        write_run(
            &self.ctx.system,
            plan,
            points,
            modes.clone(),
            &info,
            &[0, 1, 2, 3, 4],
            false,
            &cli.out,
        )
    }

    /// What was written, once the report has run to its end (`wall`: its wall-clock time, s).
    fn written(self, wall: f64) -> Result<Written> {
        let missing = || anyhow::anyhow!("the report stopped before its end");
        Ok(Written {
            modes: self.modes.ok_or_else(missing)?,
            campbell: self.campbell.ok_or_else(missing)?,
            sweep: self.sweep.ok_or_else(missing)?,
            found: self.found.ok_or_else(missing)?,
            paper_rows: self.paper_rows,
            orbit_files: self.orbit_files,
            paper: self.paper.ok_or_else(missing)?,
            hbm: self.hbm,
            qp: self.qp,
            wall,
        })
    }
}

/// A note on standard error unless `--quiet`.
fn note(cli: &Cli, text: &str) {
    if !cli.quiet {
        eprintln!("{text}");
    }
}

/// The resonances' table, figures and orbit files.
fn write_resonances(
    ctx: &Context,
    out: &Path,
    sweep: &SweepRun,
    found: &ResonanceStudy,
    light: bool,
) -> Result<OrbitFiles> {
    let s = &ctx.system;
    write_table(found, s.reference_length_m(), out)?;
    write_figures(s, &sweep.points, &sweep.modes.modes, found, out)?;
    let mut orbit_files = Vec::new();
    for f in &found.resonances {
        if let Some(o) = &f.orbit {
            let stem = format!("resonance_{:.4}", f.resonance.omega_bar);
            write_files(s, o, o.dominant_journal(), out, &stem, light)?;
            orbit_files.push((
                resonance_title(&f.resonance),
                format!("{stem}.svg"),
                format!("{stem}_spectrum.svg"),
            ));
        }
    }
    Ok(orbit_files)
}

/// The files of the paper's orbits (a failed one is said on the console).
fn write_paper_orbits(ctx: &Context, cli: &Cli, paper: &[PaperOrbit], light: bool) -> Result<()> {
    for p in paper {
        match &p.orbit {
            Ok(o) => {
                let stem = format!("orbit_{:.4}", p.omega_bar);
                write_files(&ctx.system, o, p.journal, &cli.out, &stem, light)?;
            }
            Err(e) => note(cli, &format!("  orbit at ω̄ = {}: {e:#}", p.omega_bar)),
        }
    }
    Ok(())
}

/// The torus files `frc_qp.*` and the torus beside the sweep `frc_qp_sweep_<coord>.svg/png`;
/// `None` (with a note) when they cannot be written.
fn write_torus(
    ctx: &Context,
    cli: &Cli,
    sweep: &SweepRun,
    curve: &TorusCurve,
    writer: crate::artefacts::torus::TorusWriter,
) -> Option<TorusCurve> {
    let s = &ctx.system;
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    if let Err(e) = writer.finish(s, curve, "frc_qp") {
        note(cli, &format!("  quasi-periodic harmonic balance: {e:#}"));
        return None;
    }
    for c in [3usize, 4] {
        let chart = beside_sweep_chart(curve, &sweep.points, c, w1, z0, s.preload().is_some());
        let path = cli.out.join(format!("frc_qp_sweep_{}", COORDS[c]));
        if let Err(e) = chart.save(&path, (1100, 650)) {
            note(cli, &format!("  quasi-periodic plot: {e:#}"));
            return None;
        }
    }
    Some(curve.clone())
}

/// A resonance's heading on the page.
fn resonance_title(r: &Resonance) -> String {
    match r.label {
        Some(l) => format!(
            "{} at ω̄ = {:.4}: {} {} {}, {}, {} loop(s){}",
            l.text(),
            r.omega_bar,
            l.kind().as_str(),
            l.shape.as_str(),
            l.whirl.as_str(),
            r.character.as_str(),
            r.loops.map_or("-".to_string(), |n| n.to_string()),
            r.note.as_ref().map_or(String::new(), |n| format!(" — {n}"))
        ),
        None => format!("unlabelled peak at ω̄ = {:.4}", r.omega_bar),
    }
}

/// Standard output: `summary.json` (json), `resonances.csv` (csv) or the modes and the
/// resonances (table).
fn print_result(
    cli: &Cli,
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
