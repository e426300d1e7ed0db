//! Each stage's files of `rotordyn report`, written as the stage ends, and what they were
//! written from.

use crate::cli::run::Global;
use anyhow::Result;
use rotordyn::analysis::frc::Frc;
use rotordyn::analysis::modes::ModalResult;
use rotordyn::analysis::report::{PaperOrbit, ReportData, ReportOptions};
use rotordyn::analysis::report::{ReportStage, StageResult};
use rotordyn::analysis::resonance::{Resonance, ResonanceStudy};
use rotordyn::analysis::sweep::SweepOptions;
use rotordyn::analysis::torus::TorusCurve;
use rotordyn_io::artefacts::frc::FrcWriter;
use rotordyn_io::artefacts::orbit::write_files;
use rotordyn_io::artefacts::resonances::{write_figures, write_table};
use rotordyn_io::artefacts::sweep::SweepWriter;
use rotordyn_io::artefacts::sweep::{write_run, RunInfo, SweepRun};
use rotordyn_io::artefacts::torus::beside_sweep_chart;
use rotordyn_io::artefacts::torus::TorusWriter;
use rotordyn_io::artefacts::COORDS;
use rotordyn_io::context::Context;
use rotordyn_io::output::write_atomic;
use rotordyn_io::summary::modes_table;
use std::path::Path;

/// `(title, orbit svg, spectrum svg)` of each resonance's orbit files.
pub(super) type OrbitFiles = Vec<(String, String, String)>;

/// What the files were written from, for `summary.json`, the page and the console.
pub(super) struct Written {
    pub(super) modes: ModalResult,
    pub(super) campbell: rotordyn::analysis::campbell::Campbell,
    pub(super) sweep: SweepRun,
    pub(super) found: ResonanceStudy,
    pub(super) paper_rows: Vec<rotordyn::analysis::resonance::PaperRow>,
    pub(super) orbit_files: OrbitFiles,
    pub(super) paper: Vec<PaperOrbit>,
    pub(super) hbm: Option<Frc>,
    pub(super) qp: Option<TorusCurve>,
    pub(super) wall: f64,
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
    cli: &'a Global,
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
    pub(super) fn new(
        ctx: &'a Context,
        cli: &'a Global,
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
                        rotordyn_io::summary::modes_csv(modes)?.as_bytes(),
                    )?;
                    self.modes = Some(modes.clone());
                }
            }
            ReportStage::Campbell => {
                if let Some(campbell) = &data.campbell {
                    rotordyn_io::artefacts::campbell::write_campbell(s, campbell, out)?;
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
                        rotordyn_io::wording::frc_error(e.clone(), &|f| crate::cli::run::flag::<
                            crate::commands::frc::FrcArgs,
                        >(
                            f
                        ))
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
                        rotordyn_io::wording::torus_error(e.clone())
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
    pub(super) fn written(self, wall: f64) -> Result<Written> {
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
fn note(cli: &Global, text: &str) {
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
fn write_paper_orbits(
    ctx: &Context,
    cli: &Global,
    paper: &[PaperOrbit],
    light: bool,
) -> Result<()> {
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
    cli: &Global,
    sweep: &SweepRun,
    curve: &TorusCurve,
    writer: rotordyn_io::artefacts::torus::TorusWriter,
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
