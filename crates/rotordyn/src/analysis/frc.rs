//! Frequency-response curves of the rotor by periodic harmonic balance and pseudo-arclength
//! continuation, covering the requested range with as many branches as needed, with
//! stability (Floquet multipliers of the monodromy along the HB solution, or Hill's method)
//! and the bifurcations located.
//!
//! [`continue_frc_observed`] returns the branches ([`FrcBranch`]: where and how each started, why it
//! ended, its span and folds) and the [`Coverage`] of the range (covered intervals, gaps
//! with their reasons); [`FrcBranch::describe_start`] and [`FrcBranch::describe_end`] say
//! it in words, in ω̄ or Ω̄.
//!
//! Three periodic cases (the joint excitation is quasi-periodic unless the frequencies are
//! locked):
//! - [`FrcSweep::Frequency`] — support vibration only, swept in ω at the configured spin
//!   (gyroscopic terms on); the base frequency is ω.
//! - [`FrcSweep::Spin`] — unbalance only, swept in Ω (the classic unbalance response); the
//!   base frequency is Ω, and the gyroscopic matrix and the unbalance force follow it.
//! - [`FrcSweep::Locked`] — both, with `ω = (p/q) Ω` (p, q coprime), swept together; the base
//!   frequency is `Ω/q = ω/p`, so the unbalance is harmonic `q` and the support vibration
//!   harmonic `p` of the response.
//!
//! The HBM needs a time-invariant restoring force apart from the excitation phase: the fixed
//! cage (the paper's model). Displacements are scaled by the reference length z0 and the
//! parameter by ω₁ for the arclength.

use super::observe::{Flow, Observer, Progress};
use super::options::{positive, InvalidOption};
use crate::model::drive::DrivenRotor;
use crate::model::pair::Cage;
use crate::model::system::{RotorBearingSystem, Support};
use crate::numerics::continuation::{
    trace, ContinuationOptions, ObserverControl, Point, StopReason,
};
use crate::numerics::hbm::harmonic_balance::{solve_by_amplitude_homotopy, HomotopyOptions};
use crate::numerics::hbm::{FrequencyDerivative, HarmonicBalance, PeriodicallyForced};
use crate::numerics::linalg::Vec5;
use crate::numerics::stability::bifurcation::Bifurcation;
use crate::numerics::stability::floquet::FloquetSpectrum;
use crate::numerics::stability::hbm_floquet::{hbm_floquet, HbmFloquetOptions};
use crate::numerics::stability::hill::{hill_stability, HillOptions};
use crate::numerics::SecondOrderSystem;
use thiserror::Error;

/// Which periodic case is continued.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FrcSweep {
    /// Support vibration only, swept in ω at fixed Ω.
    Frequency,
    /// Unbalance only, swept in Ω.
    Spin,
    /// Both with `ω = (p/q) Ω`, swept together.
    Locked {
        /// Numerator of the ratio ω/Ω.
        p: u32,
        /// Denominator of the ratio ω/Ω.
        q: u32,
    },
}

impl FrcSweep {
    /// `(support harmonic, spin harmonic)` of the base frequency: ω = a·base, Ω = b·base.
    fn multiples(self) -> (f64, f64) {
        match self {
            FrcSweep::Frequency => (1.0, 0.0),
            FrcSweep::Spin => (0.0, 1.0),
            FrcSweep::Locked { p, q } => (p as f64, q as f64),
        }
    }
}

/// Failure of a continuation set-up or run. `Display` names the engine's types and fields
/// (`FrcSweep::Locked`, `FrcOptions::harmonics`, `SystemSpec::…`); a front end words it in its
/// own terms from the variant's data (the command-line tool names its flags and keys).
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum FrcError {
    /// A rotating cage adds the incommensurate ball-pass excitation: not periodic.
    #[error(
        "harmonic balance needs a fixed cage (`PairSpec::cage` = `Cage::Fixed`): a rotating cage adds the incommensurate ball-pass excitation; the time-domain sweep (`analysis::sweep`) takes it"
    )]
    RotatingCage,
    /// A frequency sweep with both excitations on, not locked: quasi-periodic.
    #[error(
        "unbalance and support vibration together are not periodic unless their frequencies are locked: sweep `FrcSweep::Locked {{ p, q }}` (ω = (p/q)·Ω), or switch one off (`SystemSpec::unbalance_eccentricity_m` = 0); the quasi-periodic case is computed by the time-domain sweep (`analysis::sweep`) or as a torus (`analysis::torus`)"
    )]
    JointExcitationNotLocked,
    /// A spin sweep with support vibration, not locked: quasi-periodic.
    #[error(
        "a spin sweep (`FrcSweep::Spin`) with support vibration is not periodic unless the frequencies are locked: sweep `FrcSweep::Locked {{ p, q }}` (ω = (p/q)·Ω), or switch the support vibration off (`SystemSpec::support_acceleration_m_s2` = [0; 5])"
    )]
    SpinSweepWithSupport,
    /// A lock ratio `p/q` with a zero term.
    #[error("`FrcSweep::Locked {{ p: {p}, q: {q} }}`: p and q must be positive")]
    LockRatioNotPositive {
        /// Numerator (support harmonic).
        p: u32,
        /// Denominator (unbalance harmonic).
        q: u32,
    },
    /// The lock ratio's harmonics exceed the truncation.
    #[error(
        "`FrcSweep::Locked {{ p: {p}, q: {q} }}`: the support vibration is harmonic {p} and the unbalance harmonic {q} of the base frequency Ω/{q}, so `FrcOptions::harmonics` must be at least {needed} (it is {harmonics})",
        needed = (*p).max(*q)
    )]
    TooFewHarmonics {
        /// Numerator (support harmonic).
        p: u32,
        /// Denominator (unbalance harmonic).
        q: u32,
        /// The truncation H.
        harmonics: usize,
    },
    /// No branch could be started anywhere in the range.
    #[error(
        "continuation failed: no periodic solution could be started anywhere in {variable} = {from_bar}–{to_bar}: Newton from the linear response and the continuation in the excitation amplitude failed at {variable} = {}",
        failed_at_bar.iter().map(|f| format!("{f:.4}")).collect::<Vec<_>>().join(", ")
    )]
    NoBranch {
        /// The swept variable's symbol (`ω̄` or `Ω̄`).
        variable: &'static str,
        /// Start of the range (dimensionless).
        from_bar: f64,
        /// End of the range (dimensionless).
        to_bar: f64,
        /// Where starts were tried and failed (dimensionless).
        failed_at_bar: Vec<f64>,
    },
    /// An option outside its range (the engine field is named).
    #[error(transparent)]
    InvalidOption(#[from] InvalidOption),
}

impl FrcError {
    /// Whether the error is about the case or the options (the user's input) rather than a
    /// numerical failure.
    pub fn is_input_error(&self) -> bool {
        !matches!(self, FrcError::NoBranch { .. })
    }
}

/// The rotor as a periodically forced system for the harmonic balance.
#[derive(Debug, Clone)]
pub struct RotorHbm {
    rotor: DrivenRotor,
    sweep: FrcSweep,
    base: f64,
}

impl RotorHbm {
    /// Wraps `system` for `sweep`; checks that the case is periodic.
    pub fn new(system: &RotorBearingSystem, sweep: FrcSweep) -> Result<Self, FrcError> {
        if let Support::Ball(p) = system.support() {
            if p.cage() == Cage::Rotating {
                return Err(FrcError::RotatingCage);
            }
        }
        let support = system.support_vibration_active();
        match sweep {
            FrcSweep::Frequency if system.unbalance_active() => {
                return Err(FrcError::JointExcitationNotLocked)
            }
            FrcSweep::Spin if support => return Err(FrcError::SpinSweepWithSupport),
            FrcSweep::Locked { p, q } if p == 0 || q == 0 => {
                return Err(FrcError::LockRatioNotPositive { p, q })
            }
            _ => {}
        }
        Ok(RotorHbm {
            rotor: DrivenRotor::configured(system),
            sweep,
            base: 0.0,
        })
    }

    /// The wrapped (immutable) model.
    pub fn system(&self) -> &RotorBearingSystem {
        self.rotor.system()
    }

    /// The model at the current frequency.
    pub fn rotor(&self) -> &DrivenRotor {
        &self.rotor
    }
}

impl SecondOrderSystem for RotorHbm {
    fn dim(&self) -> usize {
        5
    }
    fn mass(&self, out: &mut [f64]) {
        self.rotor.mass(out)
    }
    fn velocity_matrix(&self, out: &mut [f64]) {
        self.rotor.velocity_matrix(out)
    }
    fn restoring_force(&self, t: f64, q: &[f64], f: &mut [f64]) {
        self.rotor.restoring_force(t, q, f)
    }
    fn restoring_force_and_stiffness(&self, t: f64, q: &[f64], f: &mut [f64], k: &mut [f64]) {
        self.rotor.restoring_force_and_stiffness(t, q, f, k)
    }
    fn excitation(&self, t: f64, p: &mut [f64]) {
        SecondOrderSystem::excitation(&self.rotor, t, p)
    }
}

impl PeriodicallyForced for RotorHbm {
    fn set_frequency(&mut self, omega: f64) {
        self.base = omega;
        let (a, b) = self.sweep.multiples();
        let mut drive = *self.rotor.drive();
        if a > 0.0 {
            drive.support_frequency_rad_s = a * omega;
        }
        if b > 0.0 {
            drive.spin_rad_s = b * omega;
        }
        self.rotor.set_drive(drive);
    }
    fn frequency(&self) -> f64 {
        self.base
    }
}

/// How the stability of the periodic solutions is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum StabilityMethod {
    /// Floquet multipliers of the monodromy matrix integrated along the harmonic-balance
    /// solution (4th-order Magnus, [`crate::numerics::stability::hbm_floquet`]): `2n × 2n`
    /// matrices only, about a millisecond per point.
    #[default]
    Monodromy,
    /// Hill's method: the full `2n(2H+1)` eigenproblem with eigenvectors
    /// ([`crate::numerics::stability::hill`]).
    Hill,
}

/// Settings of a rotor continuation.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FrcOptions {
    /// Harmonics H of the base frequency.
    pub harmonics: usize,
    /// AFT samples per period = oversampling · (2H + 1), rounded to an FFT-friendly size.
    pub oversampling: usize,
    /// Range of the swept variable in units of ω₁: ω̄ for `Frequency` and `Locked`, Ω̄ for
    /// `Spin`.
    pub from_bar: f64,
    /// End of the range (same units).
    pub to_bar: f64,
    /// Initial, minimum and maximum arclength steps (scaled units: the solution's size, at
    /// least z0, and ω₁ — or a fiftieth of a range wider than 50).
    pub ds: (f64, f64, f64),
    /// Largest number of points over all branches ([`BranchEnd::MaxPoints`]).
    pub max_points: usize,
    /// Largest number of branches traced to cover the range.
    pub max_branches: usize,
    /// Compute stability.
    pub stability: bool,
    /// How.
    pub stability_method: StabilityMethod,
    /// Stability on every `stability_stride`-th point, at folds and determinant sign
    /// changes and their neighbours, and on every point of an interval whose two ends differ in
    /// their number of unstable exponents; the points between two evaluated points that agree
    /// take their verdict (`stability_inferred`). 1 evaluates every point.
    pub stability_stride: usize,
}

impl Default for FrcOptions {
    fn default() -> Self {
        FrcOptions {
            harmonics: 15,
            oversampling: 4,
            from_bar: 0.2,
            to_bar: 7.0,
            ds: (0.01, 1e-6, 0.08),
            max_points: 20_000,
            max_branches: 8,
            stability: true,
            stability_method: StabilityMethod::Monodromy,
            stability_stride: 1,
        }
    }
}

/// One point of a continued curve.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FrcPoint {
    /// Branch number (1, 2, …; see [`Frc::branches`]).
    pub branch: usize,
    /// Point number along the branch.
    pub index: usize,
    /// Support frequency ω (rad/s).
    pub omega_rad_s: f64,
    /// Spin Ω (rad/s).
    pub spin_rad_s: f64,
    /// Peak-to-peak of every coordinate over one period (m).
    pub p2p_m: Vec5,
    /// Stability (None when not computed or when it failed).
    pub stable: Option<bool>,
    /// Largest real part of the Floquet exponents (1/s), where stability was evaluated.
    pub max_real_exponent: Option<f64>,
    /// The verdict is taken from the evaluated neighbours, which agree (see
    /// [`FrcOptions::stability_stride`]).
    pub stability_inferred: bool,
    /// Bifurcation located between the previous point and this one.
    pub bifurcation: Option<Bifurcation>,
    /// Whether this point is a located fold.
    pub fold: bool,
    /// Residual norm after correction (N, scaled by the residual scale).
    pub residual: f64,
    /// Newton iterations of the corrector.
    pub iterations: usize,
    /// Harmonics used.
    pub harmonics: usize,
    /// Share of the highest 20 % of harmonics in the solution norm (convergence monitor).
    pub harmonic_share: f64,
}

/// How the first point of a branch was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum StartMethod {
    /// Newton from the linear response.
    Newton,
    /// Continuation in the excitation amplitude from the linear response at 1/1000 of the
    /// excitation, after Newton failed; `points` continuation points.
    AmplitudeHomotopy {
        /// Points of the homotopy.
        points: usize,
    },
}

/// Why a branch ended, in the swept variable's units (ω̄ or Ω̄).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum BranchEnd {
    /// A point on an end of the requested range.
    ReachedEnd {
        /// The end reached.
        at_bar: f64,
    },
    /// The branch came back to its first point: a closed curve.
    Closed,
    /// The corrector failed with the smallest step after the point at `at_bar`.
    StepTooSmall {
        /// Last point.
        at_bar: f64,
    },
    /// The point limit ([`FrcOptions::max_points`]) was reached.
    MaxPoints {
        /// Last point.
        at_bar: f64,
    },
    /// The branch ran onto an earlier branch (the rest of the curve is already traced).
    Joined {
        /// The earlier branch.
        branch: usize,
        /// Where.
        at_bar: f64,
    },
}

/// One traced branch.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FrcBranch {
    /// Number (1, 2, …).
    pub index: usize,
    /// Where it started (ω̄ or Ω̄).
    pub start_bar: f64,
    /// Initial direction in the swept variable (+1 up, −1 down).
    pub direction: i32,
    /// How the first point was found.
    pub start: StartMethod,
    /// Why it ended.
    pub end: BranchEnd,
    /// Smallest and largest swept value it reached: it covers this interval.
    pub span_bar: (f64, f64),
    /// Its points are `Frc::points[first_point .. first_point + points]`.
    pub first_point: usize,
    /// Number of points.
    pub points: usize,
    /// Swept values of the folds along it.
    pub folds_bar: Vec<f64>,
}

impl FrcBranch {
    /// Why the branch ended, in words (`var` is the swept variable's name, e.g. `ω̄`).
    pub fn describe_end(&self, var: &str, range: (f64, f64)) -> String {
        let end_name = |at: f64| {
            if (at - range.0).abs() <= (at - range.1).abs() {
                "lower"
            } else {
                "upper"
            }
        };
        let folds = match self.folds_bar.len() {
            0 => String::new(),
            1 => format!(
                " after turning at a fold at {var} = {:.4}",
                self.folds_bar[0]
            ),
            k => format!(" after {k} folds"),
        };
        match self.end {
            BranchEnd::ReachedEnd { at_bar } => {
                let back = (at_bar - self.start_bar).abs() <= 1e-9 * at_bar.abs().max(1e-9);
                format!(
                    "reached the {} end of the range, {var} = {at_bar:.4}{folds}{}",
                    end_name(at_bar),
                    if back { " (back where it started)" } else { "" }
                )
            }
            BranchEnd::Closed => format!(
                "closed on itself{folds}: a closed curve spanning {var} = {:.4}–{:.4}, traced once around",
                self.span_bar.0, self.span_bar.1
            ),
            BranchEnd::StepTooSmall { at_bar } => format!(
                "stopped at {var} = {at_bar:.4}{folds}: the corrector failed even with the smallest step (a non-smooth point such as a change of ball contact, or a bifurcation)"
            ),
            BranchEnd::MaxPoints { at_bar } => format!(
                "stopped at {var} = {at_bar:.4}{folds}: the point limit was reached"
            ),
            BranchEnd::Joined { branch, at_bar } => format!(
                "ran onto branch {branch} at {var} = {at_bar:.4}{folds} (the rest of that curve is already traced)"
            ),
        }
    }

    /// How the branch started, in words.
    pub fn describe_start(&self, var: &str) -> String {
        let dir = if self.direction > 0 { "up" } else { "down" };
        match self.start {
            StartMethod::Newton => format!(
                "started at {var} = {:.4} going {dir}, by Newton from the linear response",
                self.start_bar
            ),
            StartMethod::AmplitudeHomotopy { points } => format!(
                "started at {var} = {:.4} going {dir}, by continuation in the excitation amplitude from the linear response ({points} points; Newton alone did not converge)",
                self.start_bar
            ),
        }
    }
}

/// A part of the requested range that no branch covers.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Gap {
    /// Lower end (ω̄ or Ω̄).
    pub from_bar: f64,
    /// Upper end.
    pub to_bar: f64,
    /// Why it was not covered.
    pub reason: String,
}

/// What part of the requested range the branches cover.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Coverage {
    /// The requested range (ω̄ or Ω̄).
    pub requested: (f64, f64),
    /// The union of the branches' spans, merged and sorted.
    pub covered: Vec<(f64, f64)>,
    /// The uncovered parts with the reason.
    pub gaps: Vec<Gap>,
}

impl Coverage {
    /// Whether the whole requested range is covered.
    pub fn complete(&self) -> bool {
        self.gaps.is_empty()
    }

    /// Covered share of the requested range (0…1).
    pub fn fraction(&self) -> f64 {
        let w = self.requested.1 - self.requested.0;
        let c: f64 = self.covered.iter().map(|(a, b)| b - a).sum();
        (c / w).clamp(0.0, 1.0)
    }
}

/// A continued curve: one or more branches.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Frc {
    /// Points of all branches, branch after branch, each in continuation order.
    pub points: Vec<FrcPoint>,
    /// Why the first branch stopped.
    pub stop: StopReason,
    /// AFT samples per period used.
    pub samples: usize,
    /// The branches.
    pub branches: Vec<FrcBranch>,
    /// What they cover.
    pub coverage: Coverage,
    /// The observer stopped the continuation (the branches are those finished before).
    pub stopped: bool,
}

/// Merged, sorted union of intervals.
fn union(mut spans: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    spans.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (a, b) in spans {
        match out.last_mut() {
            Some(last) if a <= last.1 => last.1 = last.1.max(b),
            _ => out.push((a, b)),
        }
    }
    out
}

/// The parts of `[lo, hi]` outside `covered` (sorted, merged), ignoring slivers below `tol`.
fn complement(lo: f64, hi: f64, covered: &[(f64, f64)], tol: f64) -> Vec<(f64, f64)> {
    let mut gaps = Vec::new();
    let mut at = lo;
    for &(a, b) in covered {
        if a > at + tol {
            gaps.push((at, a.min(hi)));
        }
        at = at.max(b);
    }
    if hi > at + tol {
        gaps.push((at, hi));
    }
    gaps
}

/// A candidate start: swept value and directions to trace from it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Candidate {
    bar: f64,
    directions: &'static [i32],
}

/// Candidate starts for a gap `(a, b)` of `[lo, hi]`, most promising first: the uncovered
/// end of the range (going inwards), then points inside the gap in both directions.
fn candidates(gap: (f64, f64), lo: f64, hi: f64, tol: f64) -> Vec<Candidate> {
    let (a, b) = gap;
    let mut c = Vec::new();
    if a <= lo + tol {
        c.push(Candidate {
            bar: lo,
            directions: &[1],
        });
    }
    if b >= hi - tol {
        c.push(Candidate {
            bar: hi,
            directions: &[-1],
        });
    }
    for f in [0.5, 0.25, 0.75] {
        c.push(Candidate {
            bar: a + f * (b - a),
            directions: &[1, -1],
        });
    }
    c
}

/// Previous branches' points in scaled variables, to recognise a branch that runs onto one
/// of them.
struct Traced {
    /// `(branch, scaled [x, λ])` per point, branch after branch.
    points: Vec<(usize, Vec<f64>)>,
}

impl Traced {
    /// The earlier branch (other than `skip`) one of whose segments passes within a fifth of
    /// its length of `y` (the sagitta of an arc turning by ≤ 0.5 rad is about a sixteenth).
    fn hit(&self, y: &[f64], skip: &[usize]) -> Option<usize> {
        let lam = y.len() - 1;
        for w in self.points.windows(2) {
            let ((ba, a), (bb, b)) = (&w[0], &w[1]);
            if ba != bb || skip.contains(ba) {
                continue;
            }
            let (lo, hi) = (a[lam].min(b[lam]), a[lam].max(b[lam]));
            let mut len2 = 0.0;
            for j in 0..y.len() {
                len2 += (b[j] - a[j]) * (b[j] - a[j]);
            }
            let len = len2.sqrt();
            if y[lam] < lo - 0.2 * len || y[lam] > hi + 0.2 * len || len == 0.0 {
                continue;
            }
            let mut along = 0.0;
            for j in 0..y.len() {
                along += (b[j] - a[j]) * (y[j] - a[j]);
            }
            let theta = (along / len2).clamp(0.0, 1.0);
            let mut d2 = 0.0;
            for j in 0..y.len() {
                let p = a[j] + theta * (b[j] - a[j]);
                d2 += (y[j] - p) * (y[j] - p);
            }
            if d2.sqrt() <= 0.2 * len {
                return Some(*ba);
            }
        }
        None
    }
}

/// Continues the case `sweep` of `system` over `opts`' range, calling `observer` on every point
/// as it is found (stage `frc`, `done` the points so far; stability and bifurcations are filled
/// in afterwards in the result); [`Flow::Stop`] ends the branch being traced there and the run
/// after it, with [`Frc::stopped`] set.
///
/// The range is covered by as many branches as needed (up to [`FrcOptions::max_branches`]):
/// the first starts at the lower end going up; while part of the range is uncovered (the
/// branch turned at a fold and left through the lower end, closed on itself, or stopped), a
/// new branch starts at the uncovered end of the range, or inside an interior gap in both
/// directions. A start where Newton from the linear response fails is reached by
/// continuation in the excitation amplitude ([`solve_by_amplitude_homotopy`]). A branch
/// that runs onto an earlier one stops there.
///
/// # Errors
///
/// [`FrcError::RotatingCage`], [`FrcError::JointExcitationNotLocked`],
/// [`FrcError::SpinSweepWithSupport`], [`FrcError::LockRatioNotPositive`],
/// [`FrcError::TooFewHarmonics`] for the case; [`FrcError::NoBranch`] if no branch could be
/// started anywhere in the range.
pub fn continue_frc_observed(
    system: &RotorBearingSystem,
    sweep: FrcSweep,
    opts: &FrcOptions,
    observer: &mut (impl Observer<FrcPoint> + ?Sized),
) -> Result<Frc, FrcError> {
    let mut stopped = false;
    let rotor = RotorHbm::new(system, sweep)?;
    let w1 = system.omega1();
    let (a, b) = sweep.multiples();
    let var = match sweep {
        FrcSweep::Spin => "Ω̄",
        _ => "ω̄",
    };
    // the swept variable in units of ω₁ ↔ base frequency
    let to_base = |bar: f64| match sweep {
        FrcSweep::Spin => bar * w1,
        _ => bar * w1 / a,
    };
    let to_bar = |base: f64| match sweep {
        FrcSweep::Spin => base / w1,
        _ => base * a / w1,
    };
    let h = opts.harmonics.max(1);
    if let FrcSweep::Locked { p, q } = sweep {
        if p.max(q) as usize > h {
            return Err(FrcError::TooFewHarmonics { p, q, harmonics: h });
        }
    }
    let mut hb = HarmonicBalance::new(rotor, h, opts.oversampling.max(2));
    if matches!(sweep, FrcSweep::Spin | FrcSweep::Locked { .. }) {
        hb.set_frequency_derivative(FrequencyDerivative::CentralDifference {
            relative_step: 1e-6,
        });
    }
    let z0 = system.reference_length_m();
    let force_scale = system.preload().map_or(1.0, |p| p.force_n.max(1.0));
    hb.set_residual_scale(force_scale);
    let m = hb.unknowns();
    let (lo_bar, hi_bar) = (opts.from_bar, opts.to_bar);
    let lambda_scale = w1 * ((hi_bar - lo_bar) / 50.0).max(1.0);
    let base_options = ContinuationOptions {
        lambda_min: to_base(lo_bar),
        lambda_max: to_base(hi_bar),
        ds_initial: opts.ds.0,
        ds_min: opts.ds.1,
        ds_max: opts.ds.2,
        max_points: opts.max_points,
        newton_tol: 1e-9,
        x_scale: vec![z0; m],
        lambda_scale,
        scale_by_solution: true,
        max_relative_change: 0.3,
        ..Default::default()
    };
    let tol = 1e-9 * (hi_bar - lo_bar);
    let top = (h / 5).max(1);
    let mut points: Vec<FrcPoint> = Vec::new();
    let mut raw: Vec<Point> = Vec::new();
    let mut branches: Vec<FrcBranch> = Vec::new();
    let mut traced = Traced { points: Vec::new() };
    let mut failed: Vec<f64> = Vec::new();
    let mut first_stop = StopReason::ReachedEnd;
    let mut budget_hit = false;
    let scaled = |x: &[f64], lambda: f64| -> Vec<f64> {
        x.iter()
            .map(|v| v / z0)
            .chain(std::iter::once(lambda / lambda_scale))
            .collect()
    };
    'cover: loop {
        let covered = union(branches.iter().map(|b| b.span_bar).collect());
        let gaps = complement(lo_bar, hi_bar, &covered, tol);
        if gaps.is_empty() || branches.len() >= opts.max_branches || budget_hit || stopped {
            break;
        }
        let Some(cand) = gaps
            .iter()
            .flat_map(|g| candidates(*g, lo_bar, hi_bar, tol))
            .find(|c| !failed.iter().any(|f| (f - c.bar).abs() <= tol))
        else {
            break;
        };
        // the first point: Newton from the linear response, else the amplitude homotopy
        let lambda0 = to_base(cand.bar);
        let mut start = StartMethod::Newton;
        let mut x0 = hb.linearized_guess(lambda0).ok().and_then(|mut x| {
            hb.solve(&mut x, lambda0, base_options.newton_tol, 30)
                .ok()
                .map(|_| x)
        });
        if x0.is_none() {
            let homotopy = HomotopyOptions {
                x_scale: vec![z0; m],
                newton_tol: base_options.newton_tol,
                ..Default::default()
            };
            if let Ok((x, n)) = solve_by_amplitude_homotopy(&mut hb, lambda0, &homotopy) {
                start = StartMethod::AmplitudeHomotopy { points: n };
                x0 = Some(x);
            }
        }
        let Some(x0) = x0 else {
            failed.push(cand.bar);
            continue;
        };
        let siblings_from = branches.len() + 1;
        for &direction in cand.directions {
            let remaining = opts.max_points.saturating_sub(points.len());
            if remaining == 0 || branches.len() >= opts.max_branches {
                budget_hit = remaining == 0;
                break 'cover;
            }
            let index = branches.len() + 1;
            let skip: Vec<usize> = (siblings_from..=index).collect();
            let copts = ContinuationOptions {
                lambda_start: Some(lambda0),
                direction,
                max_points: remaining,
                ..base_options.clone()
            };
            let first_point = points.len();
            let mut joined: Option<usize> = None;
            let mut count = 0usize;
            let result = trace(&mut hb, &x0, &copts, |hb, point| {
                let p2p = hb.peak_to_peak(&point.x);
                let fp = FrcPoint {
                    branch: index,
                    index: count,
                    omega_rad_s: a * point.lambda,
                    spin_rad_s: if b > 0.0 {
                        b * point.lambda
                    } else {
                        system.spin()
                    },
                    p2p_m: std::array::from_fn(|i| p2p[i]),
                    stable: None,
                    max_real_exponent: None,
                    stability_inferred: false,
                    bifurcation: None,
                    fold: point.fold.is_some(),
                    residual: point.residual_norm,
                    iterations: point.iterations,
                    harmonics: h,
                    harmonic_share: hb.harmonic_share(&point.x, top),
                };
                let progress = Progress {
                    stage: "frc",
                    done: points.len() + 1,
                    total: None,
                };
                if observer.item(&fp, progress) == Flow::Stop {
                    stopped = true;
                }
                points.push(fp);
                count += 1;
                if stopped {
                    return ObserverControl::Stop;
                }
                let y = scaled(&point.x, point.lambda);
                if count > 1 {
                    if let Some(k) = traced.hit(&y, &skip) {
                        joined = Some(k);
                        return ObserverControl::Stop;
                    }
                }
                ObserverControl::Continue
            });
            let branch = match result {
                Ok(b) => b,
                Err(_) => {
                    points.truncate(first_point);
                    failed.push(cand.bar);
                    continue 'cover;
                }
            };
            if branches.is_empty() {
                first_stop = branch.stop;
            }
            let last_bar = to_bar(branch.points.last().map_or(lambda0, |p| p.lambda));
            let end = match (branch.stop, joined) {
                (_, Some(k)) => BranchEnd::Joined {
                    branch: k,
                    at_bar: last_bar,
                },
                (StopReason::ReachedEnd, _) => BranchEnd::ReachedEnd { at_bar: last_bar },
                (StopReason::Closed, _) => BranchEnd::Closed,
                (StopReason::StepTooSmall { at }, _) => {
                    BranchEnd::StepTooSmall { at_bar: to_bar(at) }
                }
                (StopReason::ObserverStopped, _) if stopped => {
                    BranchEnd::MaxPoints { at_bar: last_bar }
                }
                (StopReason::MaxPoints | StopReason::ObserverStopped, _) => {
                    budget_hit = true;
                    BranchEnd::MaxPoints { at_bar: last_bar }
                }
            };
            let bars: Vec<f64> = branch.points.iter().map(|p| to_bar(p.lambda)).collect();
            let span = bars
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, u), v| {
                    (l.min(*v), u.max(*v))
                });
            branches.push(FrcBranch {
                index,
                start_bar: cand.bar,
                direction,
                start,
                end,
                span_bar: span,
                first_point,
                points: branch.points.len(),
                folds_bar: branch.folds().map(|f| to_bar(f.lambda)).collect(),
            });
            for p in &branch.points {
                traced.points.push((index, scaled(&p.x, p.lambda)));
            }
            raw.extend(branch.points);
        }
    }
    if branches.is_empty() {
        return Err(FrcError::NoBranch {
            variable: var,
            from_bar: lo_bar,
            to_bar: hi_bar,
            failed_at_bar: failed,
        });
    }
    let covered = union(branches.iter().map(|b| b.span_bar).collect());
    let gaps = complement(lo_bar, hi_bar, &covered, tol)
        .into_iter()
        .map(|(from_bar, to_bar)| {
            let tried: Vec<String> = failed
                .iter()
                .filter(|f| **f >= from_bar - tol && **f <= to_bar + tol)
                .map(|f| format!("{f:.4}"))
                .collect();
            let reason = if stopped {
                "the run was stopped".to_string()
            } else if budget_hit {
                format!("the point limit ({}) was reached", opts.max_points)
            } else if branches.len() >= opts.max_branches {
                format!("the branch limit ({}) was reached", opts.max_branches)
            } else if !tried.is_empty() {
                format!(
                    "no periodic solution could be started there (tried {var} = {}; Newton and the amplitude homotopy failed)",
                    tried.join(", ")
                )
            } else {
                "no branch reached it".to_string()
            };
            Gap {
                from_bar,
                to_bar,
                reason,
            }
        })
        .collect();
    let coverage = Coverage {
        requested: (lo_bar, hi_bar),
        covered,
        gaps,
    };
    if opts.stability {
        for br in &branches {
            let range = br.first_point..br.first_point + br.points;
            assess_stability(
                &mut hb,
                &raw[range.clone()],
                &mut points[range],
                opts.stability_stride.max(1),
                opts.stability_method,
            );
        }
    } else {
        for (p, r) in points.iter_mut().zip(&raw) {
            if r.fold.is_some() {
                p.bifurcation = Some(Bifurcation::Fold);
            }
        }
    }
    Ok(Frc {
        points,
        stop: first_stop,
        samples: hb.samples(),
        branches,
        coverage,
        stopped,
    })
}

/// Harmonic convergence of a continuation: raise the truncation H until the largest share of
/// the top harmonics ([`FrcPoint::harmonic_share`]) over the curve is at most `tolerance`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HarmonicConvergence {
    /// Largest accepted share of the top harmonics (dimensionless, > 0).
    pub tolerance: f64,
    /// H is not raised beyond this.
    pub max_harmonics: usize,
    /// Harmonics added per round (≥ 1).
    pub increment: usize,
}

impl Default for HarmonicConvergence {
    fn default() -> Self {
        HarmonicConvergence {
            tolerance: 1e-3,
            max_harmonics: 40,
            increment: 4,
        }
    }
}

impl HarmonicConvergence {
    /// Checks the ranges; the error names the field.
    pub fn validate(&self) -> Result<(), FrcError> {
        positive("tolerance", self.tolerance)?;
        if self.max_harmonics == 0 {
            return Err(InvalidOption::new("max_harmonics", "must be at least 1, got 0").into());
        }
        if self.increment == 0 {
            return Err(InvalidOption::new("increment", "must be at least 1, got 0").into());
        }
        Ok(())
    }
}

/// What [`converge`] reports as it goes.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum FrcStep {
    /// A point of the current round's continuation.
    Point(FrcPoint),
    /// The round at `from` harmonics ended with a top-harmonic share `share` above the
    /// tolerance: the next round runs at `to`.
    Raise {
        /// H of the round that ended.
        from: usize,
        /// H of the next round.
        to: usize,
        /// Its largest top-harmonic share.
        share: f64,
    },
}

/// The result of [`converge`]: the last round's curve and how it was reached.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Converged {
    /// The curve of the last round.
    pub frc: Frc,
    /// H of the last round.
    pub harmonics: usize,
    /// Rounds run (1 when the first H was enough).
    pub rounds: usize,
    /// The largest top-harmonic share of the last round.
    pub share: f64,
    /// The share is within the tolerance (otherwise `max_harmonics` was reached, or the run
    /// was stopped).
    pub converged: bool,
}

/// The continuation with harmonic convergence: [`continue_frc_observed`] at `opts.harmonics`,
/// then again with `increment` more harmonics (up to `max_harmonics`) while the largest
/// top-harmonic share exceeds `tolerance`. The observer sees every round's points
/// ([`FrcStep::Point`]) and each raise ([`FrcStep::Raise`]); a stop ends the run with the
/// round it interrupted.
///
/// # Errors
///
/// As [`continue_frc_observed`]; [`FrcError::InvalidOption`] for `convergence`.
pub fn converge(
    system: &RotorBearingSystem,
    sweep: FrcSweep,
    opts: &FrcOptions,
    convergence: &HarmonicConvergence,
    observer: &mut (impl Observer<FrcStep> + ?Sized),
) -> Result<Converged, FrcError> {
    convergence.validate()?;
    let mut opts = opts.clone();
    let mut rounds = 0;
    loop {
        rounds += 1;
        let mut stage_stop = false;
        let mut relay = |p: &FrcPoint, progress: Progress<'_>| {
            let flow = observer.item(&FrcStep::Point(p.clone()), progress);
            stage_stop |= flow == Flow::Stop;
            flow
        };
        let frc = continue_frc_observed(system, sweep, &opts, &mut relay)?;
        let share = frc
            .points
            .iter()
            .map(|p| p.harmonic_share)
            .fold(0.0, f64::max);
        let within = share <= convergence.tolerance;
        if within || opts.harmonics >= convergence.max_harmonics || stage_stop {
            return Ok(Converged {
                frc,
                harmonics: opts.harmonics,
                rounds,
                share,
                converged: within,
            });
        }
        let to = (opts.harmonics + convergence.increment).min(convergence.max_harmonics);
        let raise = FrcStep::Raise {
            from: opts.harmonics,
            to,
            share,
        };
        let progress = Progress {
            stage: "frc harmonics",
            done: rounds,
            total: None,
        };
        if observer.item(&raise, progress) == Flow::Stop {
            return Ok(Converged {
                frc,
                harmonics: opts.harmonics,
                rounds,
                share,
                converged: false,
            });
        }
        opts.harmonics = to;
    }
}

/// Stability of one point by the chosen method.
fn spectrum_at(
    hb: &mut HarmonicBalance<RotorHbm>,
    p: &Point,
    method: StabilityMethod,
) -> Option<FloquetSpectrum> {
    match method {
        StabilityMethod::Hill => hill_stability(hb, &p.x, p.lambda, &HillOptions::default()).ok(),
        StabilityMethod::Monodromy => {
            hbm_floquet(hb, &p.x, p.lambda, &HbmFloquetOptions::default()).ok()
        }
    }
}

/// Stability along one branch: every `stride`-th point, the last point, folds and
/// determinant sign changes with their neighbours, and every point of an interval whose
/// evaluated ends disagree; the others take the verdict of their agreeing neighbours. Then
/// the bifurcations between consecutive evaluated points.
fn assess_stability(
    hb: &mut HarmonicBalance<RotorHbm>,
    raw: &[Point],
    points: &mut [FrcPoint],
    stride: usize,
    method: StabilityMethod,
) {
    let n = points.len();
    if n == 0 {
        return;
    }
    let mut spectra: Vec<Option<FloquetSpectrum>> = vec![None; n];
    let mut done = vec![false; n];
    let mut evaluate = |i: usize, spectra: &mut Vec<Option<FloquetSpectrum>>| {
        if !done[i] {
            spectra[i] = spectrum_at(hb, &raw[i], method);
            done[i] = true;
        }
    };
    for i in (0..n).step_by(stride) {
        evaluate(i, &mut spectra);
    }
    evaluate(n - 1, &mut spectra);
    for i in 1..n {
        let (a, b) = (&raw[i - 1], &raw[i]);
        if b.fold.is_some() || a.det_sign * b.det_sign < 0.0 {
            for j in i.saturating_sub(1)..(i + 2).min(n) {
                evaluate(j, &mut spectra);
            }
        }
    }
    // every interval whose ends disagree is evaluated in full
    let count = |s: &Option<FloquetSpectrum>| s.as_ref().map(|s| s.unstable_count);
    let mut i = 0;
    while i < n {
        let Some(j) = (i + 1..n).find(|&j| spectra[j].is_some()) else {
            break;
        };
        if j > i + 1 && (count(&spectra[i]) != count(&spectra[j]) || count(&spectra[i]).is_none()) {
            for k in i + 1..j {
                evaluate(k, &mut spectra);
            }
        }
        i = j;
    }
    for (k, p) in points.iter_mut().enumerate() {
        match &spectra[k] {
            Some(sp) => {
                p.stable = Some(sp.stable);
                p.max_real_exponent = Some(sp.max_real);
            }
            None => {
                let prev = (0..k).rev().find_map(|j| spectra[j].as_ref());
                p.stable = prev.map(|s| s.stable);
                p.stability_inferred = p.stable.is_some();
            }
        }
    }
    for k in 1..n {
        if let (Some(a), Some(b)) = (&spectra[k - 1], &spectra[k]) {
            let (pa, pb) = (&raw[k - 1], &raw[k]);
            points[k].bifurcation = crate::numerics::stability::bifurcation::classify(
                a,
                b,
                pb.fold.is_some(),
                pa.det_sign * pb.det_sign < 0.0,
            );
        } else if raw[k].fold.is_some() {
            points[k].bifurcation = Some(Bifurcation::Fold);
        }
    }
}

/// Text of a bifurcation kind for outputs.
pub fn bifurcation_name(b: Bifurcation) -> &'static str {
    match b {
        Bifurcation::Fold => "fold",
        Bifurcation::PeriodDoubling => "period_doubling",
        Bifurcation::NeimarkSacker => "neimark_sacker",
        Bifurcation::BranchPoint => "branch_point",
    }
}

/// Text of a branch end kind for outputs (`frc.json`).
pub fn branch_end_name(e: &BranchEnd) -> &'static str {
    match e {
        BranchEnd::ReachedEnd { .. } => "reached_end",
        BranchEnd::Closed => "closed",
        BranchEnd::StepTooSmall { .. } => "step_too_small",
        BranchEnd::MaxPoints { .. } => "max_points",
        BranchEnd::Joined { .. } => "joined",
    }
}
