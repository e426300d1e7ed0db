//! The report's observer: a progress line per stage, the sweep's bar, the resonance study's
//! progress, and the files that stream while the pipeline runs (`sweep.csv.partial`,
//! `frc.csv.partial`, `frc_qp.csv`).

use super::stage_files::{StageFiles, Streams};
use anyhow::Result;
use rotordyn::analysis::frc::FrcSweep;
use rotordyn::analysis::observe::{Flow, Observer, Progress};
use rotordyn::analysis::report::{ReportData, ReportEvent, ReportOptions, ReportStage};
use rotordyn::analysis::torus::STABILITY_STAGE;
use rotordyn::model::system::RotorBearingSystem;
use rotordyn_io::artefacts::frc::FrcWriter;
use rotordyn_io::artefacts::resonances::ProbeProgress;
use rotordyn_io::artefacts::sweep::SweepWriter;
use rotordyn_io::artefacts::torus::TorusWriter;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Watches the report: prints `[n/8] stage (t s)`, streams the files of the stages that have
/// them, writes each stage's files when it ends ([`StageFiles`]), and keeps the first file
/// error (which stops the report).
pub struct ReportProgress<'a> {
    system: RotorBearingSystem,
    opts: ReportOptions,
    out: PathBuf,
    quiet: bool,
    clock: Instant,
    stage: Option<(ReportStage, Instant)>,
    sweep: Option<SweepWriter>,
    probes: Option<ProbeProgress>,
    frc: Option<FrcWriter>,
    torus: Option<TorusWriter>,
    files: StageFiles<'a>,
    error: Option<anyhow::Error>,
}

impl<'a> ReportProgress<'a> {
    /// The observer of the report of `system` with `opts`, writing into `out`; `files` writes
    /// each stage's files as it ends.
    pub fn new(
        system: &RotorBearingSystem,
        opts: &ReportOptions,
        out: &Path,
        quiet: bool,
        files: StageFiles<'a>,
    ) -> Self {
        ReportProgress {
            system: system.clone(),
            opts: opts.clone(),
            out: out.to_path_buf(),
            quiet,
            clock: Instant::now(),
            stage: None,
            sweep: None,
            probes: None,
            frc: None,
            torus: None,
            files,
            error: None,
        }
    }

    /// The stages' files and the wall-clock time of the whole pipeline (s); the first file
    /// error of the run.
    pub fn finish(self) -> Result<(StageFiles<'a>, f64)> {
        if let Some(p) = self.probes {
            p.finish();
        }
        if let Some(e) = self.error {
            return Err(e);
        }
        Ok((self.files, self.clock.elapsed().as_secs_f64()))
    }

    /// A stage ended: its streamed writers go to its files.
    fn finished(&mut self, stage: ReportStage, data: &ReportData) -> Result<()> {
        if let Some(p) = self.probes.take() {
            p.finish();
        }
        let mut streams = Streams::default();
        match stage {
            ReportStage::Sweep => {
                let wall = self.stage.map_or(0.0, |(_, t)| t.elapsed().as_secs_f64());
                streams.sweep = self.sweep.take().map(|w| (w, wall));
            }
            ReportStage::HarmonicBalance => streams.frc = self.frc.take(),
            ReportStage::Torus => streams.torus = self.torus.take(),
            _ => {}
        }
        self.files.stage_done(stage, data, streams)
    }

    /// A stage starts: the line, the end of the previous stage's display, the new stage's
    /// writer.
    fn start(&mut self, stage: ReportStage) -> Result<()> {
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
            ReportEvent::Finished(stage, data) => self.finished(*stage, data)?,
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
            // the stability pass reports each point again: it is written already
            ReportEvent::Torus(_) if progress.stage == STABILITY_STAGE => {}
            ReportEvent::Torus(p) => {
                if self.torus.is_none() {
                    self.torus = Some(TorusWriter::create(
                        &self.system,
                        &self.out,
                        "frc_qp",
                        self.quiet,
                    ));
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

impl<'a> Observer<ReportEvent<'a>> for ReportProgress<'_> {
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
