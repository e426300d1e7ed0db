//! The report's whole pipeline as one engine call, returning data: [`run`] with
//! [`ReportOptions`] gives a [`ReportData`] with every stage's result (or why it was skipped or
//! failed). The CLI's `report` writes the files and the page from it; what is computed, from
//! which state, and when a stage runs, is decided here.
//!
//! The stages, in order ([`ReportStage`]), each one engine call: modes
//! ([`super::modes::modes_study`]), the Campbell diagram ([`super::campbell::campbell_study`]),
//! the sweep ([`super::sweep::run_sweep`]), the resonances with their orbits
//! ([`super::resonance::study()`]) and the paper's list beside them
//! ([`super::resonance::compare`]), the paper's orbits ([`paper_orbits`]), the periodic
//! response of [`periodic_part`] by harmonic balance with harmonic convergence
//! ([`super::frc::converge`]; only with support vibration) and the torus of the joint
//! excitation ([`super::torus::torus_study`]; only with unbalance and support vibration
//! together). The observer sees each stage as it starts ([`ReportEvent::Stage`]) and the items
//! of the stages that have them (sweep points, recomputed steady states, orbits, continuation
//! points); a [`Flow::Stop`] ends the stage at hand with what it has done, and the later stages
//! are not run ([`ReportData::stopped`]).
//!
//! ```no_run
//! use rotordyn::analysis::observe::Quiet;
//! use rotordyn::analysis::report::{run, ReportOptions};
//! use rotordyn::analysis::sweep::SweepOptions;
//! use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
//!
//! let system = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
//! let grid: Vec<f64> = (0..341).map(|i| 0.2 + 6.8 * i as f64 / 340.0).collect();
//! let opts = ReportOptions::new(&system, SweepOptions::from_omega_bars(&system, &grid));
//! let report = run(&system, &opts, &mut Quiet).unwrap();
//! for f in &report.resonances.unwrap().resonances {
//!     println!("{:.4} {:?}", f.resonance.omega_bar, f.resonance.label.map(|l| l.text()));
//! }
//! ```

use super::campbell::{campbell_study, Campbell, CampbellError, CampbellOptions};
use super::frc::{
    converge, Converged, FrcError, FrcOptions, FrcStep, FrcSweep, HarmonicConvergence,
};
use super::modes::{modes_study, ModalError, ModalResult, ModesOptions};
use super::observe::{Flow, Observer, Progress};
use super::options::InvalidOption;
use super::orbit::{compute_from, state_near, OrbitData, OrbitError, OrbitOptions};
use super::resonance::{compare, study, PaperRow, Probe, ResonanceStudy, StudyOptions};
use super::steady::RunState;
use super::sweep::{run_sweep, Direction, PointDone, SweepOptions, SweepPoint, Swept};
use super::torus::{torus_study, TorusCurve, TorusError, TorusOptions, TorusPoint, TorusStudy};
use crate::model::system::RotorBearingSystem;
use thiserror::Error;

/// The seed paper's orbit figures: `(ω̄, journal (0 = A, 1 = B), figure)` — Fig. 3 (ω̄ = 0.9858,
/// journal B), Fig. 4 (0.5619, B), Fig. 5 (0.3746, B), Fig. 6 (0.5098, A).
pub const PAPER_ORBITS: [(f64, usize, &str); 4] = [
    (0.9858, 1, "Fig. 3"),
    (0.5619, 1, "Fig. 4"),
    (0.3746, 1, "Fig. 5"),
    (0.5098, 0, "Fig. 6"),
];

/// One of the paper's orbits computed with this model.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperOrbit {
    /// ω̄ of the figure.
    pub omega_bar: f64,
    /// The journal the figure shows (0 = A, 1 = B).
    pub journal: usize,
    /// The figure (`Fig. 3`, …).
    pub figure: &'static str,
    /// The orbit, or why it could not be computed.
    pub orbit: Result<OrbitData, OrbitError>,
}

/// The orbits at the paper's ω̄ ([`PAPER_ORBITS`]), each started from the up sweep's state
/// nearest to it (its branch), or from rest without a sweep. The observer sees each orbit.
pub fn paper_orbits(
    system: &RotorBearingSystem,
    points: &[SweepPoint],
    opts: &OrbitOptions,
    observer: &mut impl Observer<PaperOrbit>,
) -> Vec<PaperOrbit> {
    let w1 = system.omega1();
    let mut out = Vec::new();
    for (i, (wb, journal, figure)) in PAPER_ORBITS.into_iter().enumerate() {
        let start =
            state_near(points, Direction::Up, wb, w1).unwrap_or_else(|| RunState::rest(system));
        let p = PaperOrbit {
            omega_bar: wb,
            journal,
            figure,
            orbit: compute_from(system, wb, &start, opts),
        };
        let progress = Progress {
            stage: "paper orbits",
            done: i + 1,
            total: Some(PAPER_ORBITS.len()),
        };
        let flow = observer.item(&p, progress);
        out.push(p);
        if flow == Flow::Stop {
            break;
        }
    }
    out
}

/// The periodic part of the configured excitation that harmonic balance continues: the joint
/// excitation is quasi-periodic, so the support vibration alone (unbalance switched off); `None`
/// without support vibration (or when the system without unbalance cannot be assembled).
pub fn periodic_part(system: &RotorBearingSystem) -> Option<RotorBearingSystem> {
    let mut spec = system.spec().clone();
    spec.unbalance_eccentricity_m = 0.0;
    let periodic = RotorBearingSystem::new(&spec).ok()?;
    periodic.support_vibration_active().then_some(periodic)
}

/// The stages of the report, in the order they run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ReportStage {
    /// The linear modes at the configured spin.
    Modes,
    /// The Campbell diagram.
    Campbell,
    /// The up/down frequency sweep by time integration.
    Sweep,
    /// The resonances of the sweep with their orbits, and the paper's list beside them.
    Resonances,
    /// The orbits at the paper's ω̄ (its Figs. 3–6).
    PaperOrbits,
    /// The periodic response of the support vibration alone by harmonic balance.
    HarmonicBalance,
    /// The torus of the joint excitation by quasi-periodic harmonic balance.
    Torus,
}

impl ReportStage {
    /// Every stage, in order.
    pub const ALL: [ReportStage; 7] = [
        ReportStage::Modes,
        ReportStage::Campbell,
        ReportStage::Sweep,
        ReportStage::Resonances,
        ReportStage::PaperOrbits,
        ReportStage::HarmonicBalance,
        ReportStage::Torus,
    ];

    /// What the stage computes, for a progress line.
    pub fn description(self) -> &'static str {
        match self {
            ReportStage::Modes => "modes",
            ReportStage::Campbell => "Campbell diagram",
            ReportStage::Sweep => "frequency sweep, up and down (time integration)",
            ReportStage::Resonances => "resonances and their orbits",
            ReportStage::PaperOrbits => "orbits at the paper's ω̄ (Figs. 3–6)",
            ReportStage::HarmonicBalance => {
                "periodic response by harmonic balance (support vibration only)"
            }
            ReportStage::Torus => {
                "quasi-periodic response by torus continuation (both excitations)"
            }
        }
    }

    /// Its position in [`ReportStage::ALL`].
    pub fn number(self) -> usize {
        ReportStage::ALL
            .iter()
            .position(|s| *s == self)
            .expect("listed")
    }
}

/// What the report's observer sees: each stage as it starts, and the items of the stages that
/// have them (with the inner loop's [`Progress`]).
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub enum ReportEvent<'a> {
    /// A stage starts (progress: the stage's number of [`ReportStage::ALL`]).
    Stage(ReportStage),
    /// The modes at one spin of the Campbell diagram.
    CampbellSpin(&'a ModalResult),
    /// A finished sweep point with the state the next one starts from.
    SweepPoint(&'a PointDone),
    /// A steady state recomputed by the resonance study.
    Probe(&'a Probe),
    /// One of the paper's orbits.
    PaperOrbit(&'a PaperOrbit),
    /// A point (or a raise of H) of the harmonic balance.
    Frc(&'a FrcStep),
    /// A point of the torus continuation.
    Torus(&'a TorusPoint),
    /// A stage has ended (run to its end, stopped, or failed as its [`StageResult`]), with
    /// what the report holds so far: the hook for writing each stage's results as soon as they
    /// exist. Not sent for a stage skipped because the report had already stopped.
    Finished(ReportStage, &'a ReportData),
}

/// The harmonic-balance stage: the continuation of the periodic part and its harmonic
/// convergence.
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicBalanceOptions {
    /// The continuation (in ω̄ of the support vibration at the configured spin).
    pub frc: FrcOptions,
    /// When to raise H (`max_harmonics` = `frc.harmonics`: never).
    pub convergence: HarmonicConvergence,
}

/// Settings of [`run`]: each stage's own options; `None` leaves an optional stage out.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportOptions {
    /// The modal analysis.
    pub modes: ModesOptions,
    /// The Campbell diagram.
    pub campbell: CampbellOptions,
    /// The sweep (grid, directions, steady state, threads).
    pub sweep: SweepOptions,
    /// The resonance study on the sweep (identification, orbits, threads).
    pub resonances: StudyOptions,
    /// The orbits at the paper's ω̄.
    pub paper_orbits: OrbitOptions,
    /// The harmonic balance of the periodic part; run only when the case has support vibration.
    pub harmonic_balance: Option<HarmonicBalanceOptions>,
    /// The torus of the joint excitation; run only with unbalance and support vibration.
    pub torus: Option<TorusOptions>,
}

/// The report's harmonic truncation of the periodic part (not raised).
pub const REPORT_HARMONICS: usize = 11;

impl ReportOptions {
    /// The report of the CLI around `sweep`: the modes at the configured spin, the Campbell
    /// diagram over Ω̄ 0…3 (61 spins), the resonance study and the paper's orbits with the
    /// sweep's steady-state options (one thread), the harmonic balance at H =
    /// [`REPORT_HARMONICS`] (not raised) and the torus with its default harmonic set, both
    /// over the sweep's range of ω̄.
    pub fn new(system: &RotorBearingSystem, sweep: SweepOptions) -> Self {
        let w1 = system.omega1();
        let (from_bar, to_bar) = (
            sweep.omegas_rad_s.first().map_or(0.0, |w| w / w1),
            sweep.omegas_rad_s.last().map_or(0.0, |w| w / w1),
        );
        let orbit = OrbitOptions {
            steady: sweep.steady,
            ..OrbitOptions::default()
        };
        ReportOptions {
            modes: ModesOptions::default(),
            campbell: CampbellOptions {
                spin_bar_from: 0.0,
                spin_bar_to: 3.0,
                points: 61,
            },
            resonances: StudyOptions {
                orbit,
                ..StudyOptions::default()
            },
            paper_orbits: orbit,
            harmonic_balance: Some(HarmonicBalanceOptions {
                frc: FrcOptions {
                    harmonics: REPORT_HARMONICS,
                    from_bar,
                    to_bar,
                    ..FrcOptions::default()
                },
                convergence: HarmonicConvergence {
                    max_harmonics: REPORT_HARMONICS,
                    ..HarmonicConvergence::default()
                },
            }),
            torus: Some(TorusOptions {
                from_bar,
                to_bar,
                ..TorusOptions::default()
            }),
            sweep,
        }
    }

    /// Checks the options of the stages that always run (modes, Campbell, sweep, resonances,
    /// paper orbits); the field is the stage's (`sweep`, …) and the reason names the field
    /// within it. The optional stages check their own options when they run, and a failure
    /// there is that stage's ([`StageResult::Failed`]), not the report's.
    ///
    /// # Errors
    ///
    /// [`InvalidOption`] naming the stage and its field.
    pub fn validate(&self) -> Result<(), InvalidOption> {
        fn stage<E: std::fmt::Display>(field: &'static str) -> impl Fn(E) -> InvalidOption {
            move |e| InvalidOption::new(field, e.to_string())
        }
        self.modes.validate().map_err(stage("modes"))?;
        self.campbell.validate().map_err(stage("campbell"))?;
        self.sweep.validate().map_err(stage("sweep"))?;
        self.resonances.validate().map_err(stage("resonances"))?;
        self.paper_orbits
            .validate()
            .map_err(stage("paper_orbits"))?;
        Ok(())
    }
}

/// Why an optional stage did not run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Skip {
    /// Its options were `None`.
    NotRequested,
    /// Harmonic balance: the case has no support vibration (the periodic part is empty).
    NoSupportVibration,
    /// Torus: the case lacks unbalance or support vibration (it is not quasi-periodic).
    NotJointExcitation,
    /// The observer stopped the report before this stage.
    Stopped,
}

/// An optional stage's outcome.
#[derive(Debug, Clone, PartialEq)]
pub enum StageResult<T, E> {
    /// It ran.
    Done(T),
    /// It did not run, and why.
    Skipped(Skip),
    /// It ran and failed (the rest of the report is unaffected).
    Failed(E),
}

impl<T, E> StageResult<T, E> {
    /// The result when the stage ran and succeeded.
    pub fn done(&self) -> Option<&T> {
        match self {
            StageResult::Done(t) => Some(t),
            _ => None,
        }
    }
}

/// Everything the report computes. The stages that always run are `None` only when the
/// observer stopped the report before them ([`ReportData::stopped`]).
#[derive(Debug)]
pub struct ReportData {
    /// The modes at the configured spin.
    pub modes: Option<ModalResult>,
    /// The Campbell diagram.
    pub campbell: Option<Campbell>,
    /// The sweep (stopped early if the observer stopped it).
    pub sweep: Option<Swept>,
    /// The resonances of the sweep with their orbits.
    pub resonances: Option<ResonanceStudy>,
    /// The paper's list beside the resonances found.
    pub paper_comparison: Option<Vec<PaperRow>>,
    /// The orbits at the paper's ω̄.
    pub paper_orbits: Option<Vec<PaperOrbit>>,
    /// The periodic part by harmonic balance.
    pub harmonic_balance: StageResult<Converged, FrcError>,
    /// The torus of the joint excitation.
    pub torus: StageResult<TorusCurve, TorusError>,
    /// The stage during which the observer stopped the report (`None`: it ran to the end).
    pub stopped: Option<ReportStage>,
}

/// Failures that end the report: bad options, or a stage every later one depends on.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ReportError {
    /// An option of a stage out of range.
    #[error(transparent)]
    InvalidOption(#[from] InvalidOption),
    /// The modal analysis failed.
    #[error("modes: {0}")]
    Modes(#[from] ModalError),
    /// The Campbell diagram failed.
    #[error("Campbell diagram: {0}")]
    Campbell(#[from] CampbellError),
}

/// The observer of one report: remembers a stop and where it came.
struct Watch<'o, O: ?Sized> {
    observer: &'o mut O,
    stopped: Option<ReportStage>,
    stage: ReportStage,
}

impl<O: for<'a> Observer<ReportEvent<'a>> + ?Sized> Watch<'_, O> {
    /// Passes `event` on; a stop is remembered (the first one's stage).
    fn see(&mut self, event: ReportEvent<'_>, progress: Progress<'_>) -> Flow {
        let flow = self.observer.item(&event, progress);
        if flow == Flow::Stop && self.stopped.is_none() {
            self.stopped = Some(self.stage);
        }
        if self.stopped.is_some() {
            Flow::Stop
        } else {
            Flow::Continue
        }
    }

    /// Reports that `stage` has ended, with the data so far. A stop asked here stops the
    /// stages after it.
    fn finished(&mut self, stage: ReportStage, data: &ReportData) {
        let progress = Progress {
            stage: stage.description(),
            done: stage.number() + 1,
            total: Some(ReportStage::ALL.len()),
        };
        let flow = self
            .observer
            .item(&ReportEvent::Finished(stage, data), progress);
        if flow == Flow::Stop && self.stopped.is_none() {
            self.stopped = Some(stage);
        }
    }

    /// Announces `stage`; false when the report is (or is now) stopped.
    fn begin(&mut self, stage: ReportStage) -> bool {
        if self.stopped.is_some() {
            return false;
        }
        self.stage = stage;
        let progress = Progress {
            stage: stage.description(),
            done: stage.number() + 1,
            total: Some(ReportStage::ALL.len()),
        };
        self.see(ReportEvent::Stage(stage), progress) == Flow::Continue
    }
}

/// The whole report of `system`: validates `opts`, then runs the stages in order (see the
/// module documentation), reporting to `observer`; returns every stage's result.
///
/// # Errors
///
/// [`ReportError`] for bad options, or when the modes or the Campbell diagram fail (the
/// harmonic balance and the torus fail as their [`StageResult::Failed`]).
pub fn run(
    system: &RotorBearingSystem,
    opts: &ReportOptions,
    observer: &mut (impl for<'a> Observer<ReportEvent<'a>> + ?Sized),
) -> Result<ReportData, ReportError> {
    opts.validate()?;
    let mut w = Watch {
        observer,
        stopped: None,
        stage: ReportStage::Modes,
    };
    let mut data = ReportData {
        modes: None,
        campbell: None,
        sweep: None,
        resonances: None,
        paper_comparison: None,
        paper_orbits: None,
        harmonic_balance: StageResult::Skipped(Skip::Stopped),
        torus: StageResult::Skipped(Skip::Stopped),
        stopped: None,
    };
    if w.begin(ReportStage::Modes) {
        data.modes = Some(modes_study(system, &opts.modes)?);
        w.finished(ReportStage::Modes, &data);
    }
    if w.begin(ReportStage::Campbell) {
        let mut spin = |m: &ModalResult, p: Progress<'_>| w.see(ReportEvent::CampbellSpin(m), p);
        data.campbell = Some(campbell_study(system, &opts.campbell, &mut spin)?);
        w.finished(ReportStage::Campbell, &data);
    }
    if w.begin(ReportStage::Sweep) {
        let mut point = |d: &PointDone, p: Progress<'_>| w.see(ReportEvent::SweepPoint(d), p);
        data.sweep = Some(run_sweep(system, &opts.sweep, &mut point)?);
        w.finished(ReportStage::Sweep, &data);
    }
    if let (Some(swept), Some(modes)) = (&data.sweep, &data.modes) {
        if w.begin(ReportStage::Resonances) {
            let found = resonance_stage(system, opts, &swept.points, modes, &mut w)?;
            data.paper_comparison = Some(compare(
                &found,
                &swept.points,
                &modes.modes,
                system.omega1(),
                &opts.resonances.resonance,
            ));
            data.resonances = Some(found);
            w.finished(ReportStage::Resonances, &data);
        }
        if w.begin(ReportStage::PaperOrbits) {
            let mut orbit = |o: &PaperOrbit, p: Progress<'_>| w.see(ReportEvent::PaperOrbit(o), p);
            data.paper_orbits = Some(paper_orbits(
                system,
                &swept.points,
                &opts.paper_orbits,
                &mut orbit,
            ));
            w.finished(ReportStage::PaperOrbits, &data);
        }
    }
    if w.begin(ReportStage::HarmonicBalance) {
        data.harmonic_balance = harmonic_balance_stage(system, opts, &mut w);
        w.finished(ReportStage::HarmonicBalance, &data);
    }
    if w.begin(ReportStage::Torus) {
        data.torus = torus_stage(system, opts, &mut w);
        w.finished(ReportStage::Torus, &data);
    }
    data.stopped = w.stopped;
    Ok(data)
}

/// The resonance study on the sweep's points, its probes passed to the observer.
fn resonance_stage<O: for<'a> Observer<ReportEvent<'a>> + ?Sized>(
    system: &RotorBearingSystem,
    opts: &ReportOptions,
    points: &[SweepPoint],
    modes: &ModalResult,
    w: &mut Watch<'_, O>,
) -> Result<ResonanceStudy, InvalidOption> {
    let mut probe = |p: &Probe, pr: Progress<'_>| w.see(ReportEvent::Probe(p), pr);
    study(system, points, &modes.modes, &opts.resonances, &mut probe)
        .map_err(|e| InvalidOption::new("resonances", e.to_string()))
}

/// The harmonic balance of [`periodic_part`], when there is one and it was asked for.
fn harmonic_balance_stage<O: for<'a> Observer<ReportEvent<'a>> + ?Sized>(
    system: &RotorBearingSystem,
    opts: &ReportOptions,
    w: &mut Watch<'_, O>,
) -> StageResult<Converged, FrcError> {
    let Some(hb) = &opts.harmonic_balance else {
        return StageResult::Skipped(Skip::NotRequested);
    };
    let Some(periodic) = periodic_part(system) else {
        return StageResult::Skipped(Skip::NoSupportVibration);
    };
    let mut step = |s: &FrcStep, p: Progress<'_>| w.see(ReportEvent::Frc(s), p);
    match converge(
        &periodic,
        FrcSweep::Frequency,
        &hb.frc,
        &hb.convergence,
        &mut step,
    ) {
        Ok(c) => StageResult::Done(c),
        Err(e) => StageResult::Failed(e),
    }
}

/// The torus of the joint excitation, when the case has both excitations and it was asked for.
fn torus_stage<O: for<'a> Observer<ReportEvent<'a>> + ?Sized>(
    system: &RotorBearingSystem,
    opts: &ReportOptions,
    w: &mut Watch<'_, O>,
) -> StageResult<TorusCurve, TorusError> {
    let Some(torus) = &opts.torus else {
        return StageResult::Skipped(Skip::NotRequested);
    };
    if !(system.unbalance_active() && system.support_vibration_active()) {
        return StageResult::Skipped(Skip::NotJointExcitation);
    }
    let mut point = |p: &TorusPoint, pr: Progress<'_>| w.see(ReportEvent::Torus(p), pr);
    match torus_study(system, &TorusStudy::continuation(torus.clone()), &mut point) {
        Ok(c) => StageResult::Done(c),
        Err(e) => StageResult::Failed(e),
    }
}
