//! The report's observer: a progress line per stage, the sweep's bar, the resonance study's
//! progress, and the files that stream while the pipeline runs (`sweep.csv.partial`,
//! `frc.csv.partial`, `frc_qp.csv`).

use crate::artefacts::frc::FrcWriter;
use crate::artefacts::resonances::ProbeProgress;
use crate::artefacts::sweep::SweepWriter;
use crate::artefacts::torus::TorusWriter;
use anyhow::Result;
use rotordyn::analysis::frc::FrcSweep;
use rotordyn::analysis::observe::{Flow, Observer, Progress};
use rotordyn::analysis::report::{ReportEvent, ReportOptions, ReportStage};
use rotordyn::model::system::RotorBearingSystem;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Watches the report: prints `[n/8] stage (t s)`, streams the files of the stages that have
/// them, and keeps the first file error (which stops the report).
pub struct ReportProgress {
    system: RotorBearingSystem,
    opts: ReportOptions,
    out: PathBuf,
    quiet: bool,
    clock: Instant,
    stage: Option<(ReportStage, Instant)>,
    sweep: Option<SweepWriter>,
    sweep_wall_s: f64,
    probes: Option<ProbeProgress>,
    frc: Option<FrcWriter>,
    torus: Option<TorusWriter>,
    error: Option<anyhow::Error>,
}

/// The streamed files when the report has run, for the final writes.
pub struct Streamed {
    /// The sweep's writer.
    pub sweep: SweepWriter,
    /// Wall-clock time of the sweep stage (s).
    pub sweep_wall_s: f64,
    /// The harmonic balance's writer, when the stage ran.
    pub frc: Option<FrcWriter>,
    /// The torus's writer, when a point was found.
    pub torus: Option<TorusWriter>,
    /// Wall-clock time of the whole pipeline so far (s).
    pub wall_s: f64,
}

impl ReportProgress {
    /// The observer of the report of `system` with `opts`, writing into `out`.
    pub fn new(system: &RotorBearingSystem, opts: &ReportOptions, out: &Path, quiet: bool) -> Self {
        ReportProgress {
            system: system.clone(),
            opts: opts.clone(),
            out: out.to_path_buf(),
            quiet,
            clock: Instant::now(),
            stage: None,
            sweep: None,
            sweep_wall_s: 0.0,
            probes: None,
            frc: None,
            torus: None,
            error: None,
        }
    }

    /// The writers of the streamed files; the first file error of the run.
    pub fn finish(self) -> Result<Streamed> {
        if let Some(e) = self.error {
            return Err(e);
        }
        let sweep = self
            .sweep
            .ok_or_else(|| anyhow::anyhow!("the report stopped before its sweep"))?;
        Ok(Streamed {
            sweep,
            sweep_wall_s: self.sweep_wall_s,
            frc: self.frc,
            torus: self.torus,
            wall_s: self.clock.elapsed().as_secs_f64(),
        })
    }

    /// A stage starts: the line, the end of the previous stage's display, the new stage's
    /// writer.
    fn start(&mut self, stage: ReportStage) -> Result<()> {
        if let Some((ReportStage::Sweep, t)) = self.stage {
            self.sweep_wall_s = t.elapsed().as_secs_f64();
        }
        if let Some(p) = self.probes.take() {
            p.finish();
        }
        self.stage = Some((stage, Instant::now()));
        if !self.quiet {
            eprintln!(
                "[{}/{}] {} ({:.1} s)",
                stage.number() + 1,
                ReportStage::ALL.len() + 1,
                stage.description(),
                self.clock.elapsed().as_secs_f64()
            );
        }
        let s = &self.system;
        match stage {
            ReportStage::Sweep => {
                let total = self.opts.sweep.total_points();
                self.sweep = Some(SweepWriter::create(
                    s,
                    &self.out,
                    total,
                    &[],
                    None,
                    self.quiet,
                )?);
            }
            ReportStage::Resonances => self.probes = Some(ProbeProgress::new(self.quiet)),
            ReportStage::HarmonicBalance => {
                if let Some(hb) = &self.opts.harmonic_balance {
                    let w = FrcWriter::new(
                        s,
                        FrcSweep::Frequency,
                        &hb.frc,
                        &self.out,
                        "frc",
                        self.quiet,
                    );
                    self.frc = Some(w);
                }
            }
            _ => {}
        }
        Ok(())
    }

    fn see(&mut self, event: &ReportEvent<'_>, progress: Progress<'_>) -> Result<()> {
        match event {
            ReportEvent::Stage(stage) => self.start(*stage)?,
            ReportEvent::SweepPoint(d) => {
                if let Some(w) = &self.sweep {
                    w.point(d);
                }
            }
            ReportEvent::Probe(p) => {
                if let Some(pr) = self.probes.as_mut() {
                    pr.probe(p, progress.done, progress.total);
                }
            }
            ReportEvent::Frc(step) => {
                let tol = self
                    .opts
                    .harmonic_balance
                    .as_ref()
                    .map_or(0.0, |h| h.convergence.tolerance);
                if let Some(w) = self.frc.as_mut() {
                    w.step(step, tol);
                }
            }
            ReportEvent::Torus(p) => {
                if self.torus.is_none() {
                    self.torus = Some(TorusWriter::create(
                        &self.system,
                        &self.out,
                        "frc_qp",
                        self.quiet,
                    )?);
                }
                if let Some(w) = self.torus.as_mut() {
                    w.point(p);
                }
            }
            _ => {}
        }
        Ok(())
    }
}

impl<'a> Observer<ReportEvent<'a>> for ReportProgress {
    fn item(&mut self, event: &ReportEvent<'a>, progress: Progress<'_>) -> Flow {
        if self.error.is_some() {
            return Flow::Stop;
        }
        match self.see(event, progress) {
            Ok(()) => Flow::Continue,
            Err(e) => {
                self.error = Some(e);
                Flow::Stop
            }
        }
    }
}
