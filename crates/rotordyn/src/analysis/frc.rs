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

use super::curve::{
    cover, stability_points, Cover, CurveMethod, CurvePlan, CurveRun, Refine, SegmentSpec, Traced,
};
pub use super::curve::{Coverage, Gap};
use super::observe::{Flow, Observer, Progress};
use super::options::{positive, InvalidOption};
use crate::model::drive::DrivenRotor;
use crate::model::pair::Cage;
use crate::model::system::{RotorBearingSystem, Support};
use crate::numerics::continuation::{
    trace, ContinuationError, ContinuationOptions, ObserverControl, Point, StopReason,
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

/// Previous branches' points in scaled variables, to recognise a branch that runs onto one
/// of them.
struct Earlier {
    /// `(segment, scaled [x, λ])` per point, branch after branch (segments numbered from 0).
    points: Vec<(usize, Vec<f64>)>,
}

impl Earlier {
    /// The earlier segment (other than `skip`) one of whose chords passes within a fifth of
    /// its length of `y` (the sagitta of an arc turning by ≤ 0.5 rad is about a sixteenth).
    fn hit(&self, y: &[f64], skip: &std::ops::Range<usize>) -> Option<usize> {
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

/// The periodic harmonic balance of one case as a [`CurveMethod`]: the balance with its
/// continuation settings, and what the branches traced so far leave for the end (the raw
/// continuation points for the stability pass, their scaled form to recognise a branch that
/// runs onto an earlier one, how each branch started).
struct HbCurve<'a> {
    hb: HarmonicBalance<RotorHbm>,
    sweep: FrcSweep,
    opts: &'a FrcOptions,
    /// Spin of the frequency sweep (rad/s).
    spin: f64,
    /// ω₁ (rad/s).
    w1: f64,
    /// z0 (m).
    z0: f64,
    /// Harmonics H.
    h: usize,
    base_options: ContinuationOptions,
    raw: Vec<Point>,
    earlier: Earlier,
    starts: Vec<StartMethod>,
}

impl<'a> HbCurve<'a> {
    /// The balance of `sweep` of `system` with `opts`, checked.
    fn new(
        system: &RotorBearingSystem,
        sweep: FrcSweep,
        opts: &'a FrcOptions,
    ) -> Result<Self, FrcError> {
        let rotor = RotorHbm::new(system, sweep)?;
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
        let w1 = system.omega1();
        let z0 = system.reference_length_m();
        let force_scale = system.preload().map_or(1.0, |p| p.force_n.max(1.0));
        hb.set_residual_scale(force_scale);
        let m = hb.unknowns();
        let (lo_bar, hi_bar) = (opts.from_bar, opts.to_bar);
        let mut curve = HbCurve {
            hb,
            sweep,
            opts,
            spin: system.spin(),
            w1,
            z0,
            h,
            base_options: ContinuationOptions::default(),
            raw: Vec::new(),
            earlier: Earlier { points: Vec::new() },
            starts: Vec::new(),
        };
        curve.base_options = ContinuationOptions {
            lambda_min: curve.to_base(lo_bar),
            lambda_max: curve.to_base(hi_bar),
            ds_initial: opts.ds.0,
            ds_min: opts.ds.1,
            ds_max: opts.ds.2,
            max_points: opts.max_points,
            newton_tol: 1e-9,
            x_scale: vec![z0; m],
            lambda_scale: w1 * ((hi_bar - lo_bar) / 50.0).max(1.0),
            scale_by_solution: true,
            max_relative_change: 0.3,
            ..Default::default()
        };
        Ok(curve)
    }

    /// The swept variable (units of ω₁) → the base frequency (rad/s).
    fn to_base(&self, bar: f64) -> f64 {
        match self.sweep {
            FrcSweep::Spin => bar * self.w1,
            _ => bar * self.w1 / self.sweep.multiples().0,
        }
    }

    /// The base frequency (rad/s) → the swept variable (units of ω₁).
    fn to_bar(&self, base: f64) -> f64 {
        match self.sweep {
            FrcSweep::Spin => base / self.w1,
            _ => base * self.sweep.multiples().0 / self.w1,
        }
    }

    /// Why the branch of `seg` ended, in the swept variable.
    fn branch_end(&self, traced: &Traced, last_bar: f64) -> BranchEnd {
        match (traced.stop, traced.joined) {
            (_, Some(k)) => BranchEnd::Joined {
                branch: k + 1,
                at_bar: last_bar,
            },
            (StopReason::ReachedEnd, _) => BranchEnd::ReachedEnd { at_bar: last_bar },
            (StopReason::Closed, _) => BranchEnd::Closed,
            (StopReason::StepTooSmall { at }, _) => BranchEnd::StepTooSmall {
                at_bar: self.to_bar(at),
            },
            (StopReason::MaxPoints | StopReason::ObserverStopped, _) => {
                BranchEnd::MaxPoints { at_bar: last_bar }
            }
        }
    }

    /// The curve from the driver's run: the branches with their ends and starts, the coverage.
    fn into_frc(self, run: CurveRun<FrcPoint>) -> Result<Frc, FrcError> {
        if run.segments.is_empty() {
            return Err(FrcError::NoBranch {
                variable: self.variable(),
                from_bar: self.opts.from_bar,
                to_bar: self.opts.to_bar,
                failed_at_bar: run.failed_starts,
            });
        }
        let coverage = run.coverage(&self);
        let branches = run
            .segments
            .iter()
            .zip(&self.starts)
            .map(|(seg, start)| {
                let traced = seg.traced.as_ref().expect("a branch that started");
                let last = &run.rows[seg.first_row + seg.rows - 1];
                FrcBranch {
                    index: seg.index + 1,
                    start_bar: seg.start_bar,
                    direction: seg.direction,
                    start: *start,
                    end: self.branch_end(traced, self.bar(last)),
                    span_bar: seg.span_bar,
                    first_point: seg.first_row,
                    points: seg.rows,
                    folds_bar: traced.folds_bar.clone(),
                }
            })
            .collect();
        let mut points = run.rows;
        if !self.opts.stability {
            for (p, r) in points.iter_mut().zip(&self.raw) {
                if r.fold.is_some() {
                    p.bifurcation = Some(Bifurcation::Fold);
                }
            }
        }
        Ok(Frc {
            points,
            stop: run.segments[0]
                .traced
                .as_ref()
                .map_or(StopReason::ReachedEnd, |t| t.stop),
            samples: self.hb.samples(),
            branches,
            coverage,
            stopped: run.stopped,
        })
    }
}

/// The scaled form `[x / z0, λ / λ_scale]` of a continuation point.
fn scaled(x: &[f64], lambda: f64, z0: f64, lambda_scale: f64) -> Vec<f64> {
    x.iter()
        .map(|v| v / z0)
        .chain(std::iter::once(lambda / lambda_scale))
        .collect()
}

impl CurveMethod for HbCurve<'_> {
    type Row = FrcPoint;
    type Start = (Vec<f64>, StartMethod);
    const STAGE: &'static str = "frc";

    fn bar(&self, row: &FrcPoint) -> f64 {
        match self.sweep {
            FrcSweep::Spin => row.spin_rad_s / self.w1,
            _ => row.omega_rad_s / self.w1,
        }
    }

    /// Newton from the linear response, else the continuation in the excitation amplitude.
    fn start(&mut self, bar: f64, _near: Option<&FrcPoint>) -> Option<Self::Start> {
        let lambda0 = self.to_base(bar);
        let tol = self.base_options.newton_tol;
        let newton = self
            .hb
            .linearized_guess(lambda0)
            .ok()
            .and_then(|mut x| self.hb.solve(&mut x, lambda0, tol, 30).ok().map(|_| x));
        if let Some(x) = newton {
            return Some((x, StartMethod::Newton));
        }
        let homotopy = HomotopyOptions {
            x_scale: vec![self.z0; self.hb.unknowns()],
            newton_tol: tol,
            ..Default::default()
        };
        solve_by_amplitude_homotopy(&mut self.hb, lambda0, &homotopy)
            .ok()
            .map(|(x, n)| (x, StartMethod::AmplitudeHomotopy { points: n }))
    }

    /// A branch by pseudo-arclength continuation; it stops where it runs onto an earlier
    /// branch (other than its sibling from the same start).
    fn segment(
        &mut self,
        start: &Self::Start,
        spec: &SegmentSpec,
        emit: &mut dyn FnMut(FrcPoint) -> Flow,
    ) -> Result<Traced, ContinuationError> {
        let copts = ContinuationOptions {
            lambda_start: Some(self.to_base(spec.start_bar)),
            direction: spec.direction,
            max_points: spec.max_points,
            ..self.base_options.clone()
        };
        let (a, b) = self.sweep.multiples();
        let (z0, ls, spin) = (self.z0, copts.lambda_scale, self.spin);
        let h = self.h;
        let top = (h / 5).max(1);
        let (branch_no, earlier) = (spec.index + 1, &self.earlier);
        let mut joined: Option<usize> = None;
        let mut count = 0usize;
        let branch = trace(&mut self.hb, &start.0, &copts, |hb, point| {
            let p2p = hb.peak_to_peak(&point.x);
            let fp = FrcPoint {
                branch: branch_no,
                index: count,
                omega_rad_s: a * point.lambda,
                spin_rad_s: if b > 0.0 { b * point.lambda } else { spin },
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
            count += 1;
            if emit(fp) == Flow::Stop {
                return ObserverControl::Stop;
            }
            if count > 1 {
                if let Some(k) =
                    earlier.hit(&scaled(&point.x, point.lambda, z0, ls), &spec.siblings)
                {
                    joined = Some(k);
                    return ObserverControl::Stop;
                }
            }
            ObserverControl::Continue
        })?;
        let folds_bar = branch.folds().map(|f| self.to_bar(f.lambda)).collect();
        for p in &branch.points {
            let y = scaled(&p.x, p.lambda, z0, ls);
            self.earlier.points.push((spec.index, y));
        }
        self.starts.push(start.1);
        self.raw.extend(branch.points);
        Ok(Traced {
            stop: branch.stop,
            joined,
            folds_bar,
        })
    }

    fn stability(
        &mut self,
        run: &mut CurveRun<FrcPoint>,
        _observer: &mut dyn Observer<FrcPoint>,
    ) -> bool {
        for seg in &run.segments {
            let range = seg.first_row..seg.first_row + seg.rows;
            assess_stability(
                &mut self.hb,
                &self.raw[range.clone()],
                &mut run.rows[range],
                self.opts.stability_stride.max(1),
                self.opts.stability_method,
            );
        }
        false
    }

    fn variable(&self) -> &'static str {
        match self.sweep {
            FrcSweep::Spin => "Ω̄",
            _ => "ω̄",
        }
    }

    fn no_start_reason(&self, tried: &str) -> String {
        format!(
            "no periodic solution could be started there (tried {} = {tried}; Newton and the amplitude homotopy failed)",
            self.variable()
        )
    }
}

/// Continues the case `sweep` of `system` over `opts`' range, calling `observer` on every point
/// as it is found (stage `frc`, `done` the points so far; stability and bifurcations are filled
/// in afterwards in the result); [`Flow::Stop`] ends the branch being traced there and the run
/// after it, with [`Frc::stopped`] set.
///
/// The range is covered by the response-curve driver ([`super::curve::cover`] with
/// [`Cover::FillGaps`], up to [`FrcOptions::max_branches`] branches): the first starts at the
/// lower end going up; while part of the range is uncovered (the branch turned at a fold and
/// left through the lower end, closed on itself, or stopped), a new branch starts at the
/// uncovered end of the range, or inside an interior gap in both directions. A start where
/// Newton from the linear response fails is reached by continuation in the excitation
/// amplitude ([`solve_by_amplitude_homotopy`]). A branch that runs onto an earlier one stops
/// there.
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
    let mut method = HbCurve::new(system, sweep, opts)?;
    let plan = CurvePlan {
        from_bar: opts.from_bar,
        to_bar: opts.to_bar,
        max_points: Some(opts.max_points),
        cover: Cover::FillGaps {
            max_segments: opts.max_branches,
        },
        stability: opts.stability,
    };
    let mut relay = |p: &FrcPoint, progress: Progress<'_>| observer.item(p, progress);
    // filling gaps treats a continuation that cannot start as a failed start: no error
    let run = match cover(&mut method, &plan, &mut relay) {
        Ok(run) => run,
        Err(_) => unreachable!("Cover::FillGaps does not fail"),
    };
    method.into_frc(run)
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
/// evaluated ends disagree ([`stability_points`] with [`Refine::Fill`]); the others take the
/// verdict of their agreeing neighbours. Then the bifurcations between consecutive evaluated
/// points.
fn assess_stability(
    hb: &mut HarmonicBalance<RotorHbm>,
    raw: &[Point],
    points: &mut [FrcPoint],
    stride: usize,
    method: StabilityMethod,
) {
    let n = points.len();
    let marked =
        |i: usize| i > 0 && (raw[i].fold.is_some() || raw[i - 1].det_sign * raw[i].det_sign < 0.0);
    let count = |s: Option<&FloquetSpectrum>| s.map(|s| s.unstable_count);
    let differ = |a: Option<&FloquetSpectrum>, b: Option<&FloquetSpectrum>| {
        count(a) != count(b) || count(a).is_none()
    };
    let evaluate = |idx: &[usize]| {
        let found = idx
            .iter()
            .map(|&i| (i, spectrum_at(hb, &raw[i], method)))
            .collect();
        (found, false)
    };
    let (spectra, _, _) = stability_points(n, stride, marked, Refine::Fill, differ, evaluate);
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
