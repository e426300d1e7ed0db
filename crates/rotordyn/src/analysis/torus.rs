//! The rotor's quasi-periodic response to the joint excitation — unbalance at the spin Ω and
//! support vibration at ω — as an invariant 2-torus in the phases `(Ωt, ωt)`, by quasi-periodic
//! harmonic balance ([`crate::numerics::qphbm`]), continued in ω̄ at fixed Ω̄ through folds and
//! rational ratios ω/Ω alike, with its envelope (the peak-to-peak over the torus, with an error
//! bound), conditioning indicators at every point, and stability by Lyapunov exponents of the
//! map strobed at 2π/Ω, confirmed at sampled points by a direct time integration from the
//! torus.
//!
//! Conventions: `θ₁ = Ωt` (the unbalance: mass centre at angle Ωt from +x), `θ₂ = ωt` (the
//! support vibration `sin ωt`, phase ψ = 0). Displacements are scaled by z0 and ω by ω₁ for
//! the arclength; residuals by the preload force. The fixed cage only (the restoring force
//! must not depend on time).

use super::curve::{
    cover, stability_points, Cover, Coverage, CurveMethod, CurvePlan, CurveRun, Refine, Segment,
    SegmentSpec, Traced,
};
use super::observe::{Flow, Observer, Progress};
use super::options::InvalidOption;
use crate::model::drive::{Drive, DrivenRotor};
use crate::model::pair::Cage;
use crate::model::system::{RotorBearingSystem, Support};
use crate::numerics::continuation::{
    trace, ContinuationError, ContinuationOptions, ObserverControl, StopReason,
};
use crate::numerics::linalg::norm2;
use crate::numerics::linalg::Vec5;
use crate::numerics::qphbm::envelope::{envelope, state_at};
use crate::numerics::qphbm::lyapunov::{
    torus_lyapunov, torus_time_check, LyapunovOptions, LyapunovSpectrum, TimeCheck,
};
use crate::numerics::qphbm::{QuasiPeriodicBalance, QuasiPeriodicallyForced, Truncation};
use crate::numerics::SecondOrderSystem;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use thiserror::Error;

/// The rotor as a quasi-periodically forced system.
#[derive(Debug, Clone)]
pub struct RotorQp {
    rotor: DrivenRotor,
    omega: [f64; 2],
}

impl RotorQp {
    /// Wraps `system` (fixed cage only).
    ///
    /// # Errors
    ///
    /// [`TorusError::RotatingCage`] for a rotating cage.
    pub fn new(system: &RotorBearingSystem) -> Result<Self, TorusError> {
        if let Support::Ball(p) = system.support() {
            if p.cage() == Cage::Rotating {
                return Err(TorusError::RotatingCage);
            }
        }
        let rotor = DrivenRotor::configured(system);
        Ok(Self {
            omega: [rotor.spin(), rotor.support_frequency()],
            rotor,
        })
    }

    /// The wrapped (immutable) model.
    pub fn system(&self) -> &RotorBearingSystem {
        self.rotor.system()
    }

    /// The model at the current frequencies.
    pub fn rotor(&self) -> &DrivenRotor {
        &self.rotor
    }
}

impl SecondOrderSystem for RotorQp {
    fn dim(&self) -> usize {
        5
    }
    fn mass(&self, out: &mut [f64]) {
        self.rotor.mass(out)
    }
    fn velocity_matrix(&self, out: &mut [f64]) {
        self.rotor.velocity_matrix(out)
    }
    fn restoring_force(&self, _t: f64, q: &[f64], f: &mut [f64]) {
        self.rotor.restoring_force(0.0, q, f)
    }
    fn restoring_force_and_stiffness(&self, _t: f64, q: &[f64], f: &mut [f64], k: &mut [f64]) {
        self.rotor.restoring_force_and_stiffness(0.0, q, f, k)
    }
    fn excitation(&self, t: f64, p: &mut [f64]) {
        self.torus_excitation([self.omega[0] * t, self.omega[1] * t], p)
    }
}

impl QuasiPeriodicallyForced for RotorQp {
    fn set_frequencies(&mut self, omega: [f64; 2]) {
        self.omega = omega;
        self.rotor.set_drive(Drive {
            spin_rad_s: omega[0],
            support_frequency_rad_s: omega[1],
            support_phase_rad: 0.0,
        });
    }
    fn frequencies(&self) -> [f64; 2] {
        self.omega
    }
    fn torus_excitation(&self, theta: [f64; 2], p: &mut [f64]) {
        let e = self.rotor.system().excitation();
        let w2 = self.omega[0] * self.omega[0];
        let (s, c) = theta[0].sin_cos();
        let (ua, ub) = (e.unbalance_per_spin2[0] * w2, e.unbalance_per_spin2[1] * w2);
        let sw = theta[1].sin();
        let (a, g) = (&e.support_force_n, &e.gravity_force_n);
        p[0] = ua * c + a[0] * sw + g[0];
        p[1] = ua * s + a[1] * sw + g[1];
        p[2] = ub * c + a[2] * sw + g[2];
        p[3] = ub * s + a[3] * sw + g[3];
        p[4] = a[4] * sw + g[4];
    }
}

/// Failures of a torus computation.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum TorusError {
    /// A rotating cage adds a third, ball-pass frequency: not a 2-torus.
    #[error(
        "quasi-periodic harmonic balance needs a fixed cage (PairSpec::cage = Cage::Fixed): a rotating cage adds a third, ball-pass frequency; the time-domain sweep (analysis::sweep) computes that case"
    )]
    RotatingCage,
    /// An option outside its range (the field of [`TorusOptions`], or `omega_bars`); the
    /// message is the reason alone.
    #[error("{}", .0.reason)]
    InvalidOption(InvalidOption),
    /// The continuation could not start.
    #[error("quasi-periodic continuation failed: {0}")]
    Continuation(#[from] ContinuationError),
    /// No point converged in the range.
    #[error("quasi-periodic continuation failed: no point converged between ω̄ = {from_bar} and {to_bar}")]
    NoPoint {
        /// Start of the range (ω̄).
        from_bar: f64,
        /// End of the range (ω̄).
        to_bar: f64,
    },
}

impl TorusError {
    /// Whether the error is about the case or the options (the user's input) rather than a
    /// numerical failure.
    pub fn is_input_error(&self) -> bool {
        matches!(
            self,
            TorusError::RotatingCage | TorusError::InvalidOption(_)
        )
    }
}

/// How trustworthy a point is (the worst indicator wins).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Quality {
    /// All indicators within their limits.
    Ok,
    /// The outer shell of harmonics carries more than [`TorusOptions::shell_tolerance`]:
    /// the harmonic set is too small.
    Truncated,
    /// The residual on the 2× finer grid exceeds [`TorusOptions::fine_tolerance`] of the
    /// load: the grid aliases (non-smooth contact law).
    Aliased,
    /// The Jacobian's pivot ratio is below [`TorusOptions::pivot_tolerance`] (small
    /// divisors / a singular linearisation).
    IllConditioned,
    /// Newton did not converge (the point of `--omega-bars` is absent).
    NotConverged,
}

impl Quality {
    /// Name for outputs.
    pub fn name(self) -> &'static str {
        match self {
            Quality::Ok => "ok",
            Quality::Truncated => "truncated",
            Quality::Aliased => "aliased",
            Quality::IllConditioned => "ill_conditioned",
            Quality::NotConverged => "not_converged",
        }
    }
}

/// How a point's stability verdict was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum StabilitySource {
    /// Lyapunov exponents evaluated at this point.
    Lyapunov,
    /// Taken from the evaluated neighbours, which agree.
    Inferred,
}

/// Marks on the curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum TorusEvent {
    /// A fold (limit point in ω) between the previous point and this one.
    Fold,
    /// The largest Lyapunov exponent crossed zero upwards between the previous evaluated
    /// point and this one.
    StabilityLoss,
    /// It crossed zero downwards.
    StabilityGain,
    /// The continuation failed before this point and restarted here (a gap in the curve).
    Restart,
    /// The segment ended here: a step failed, the point budget ran out, the branch ran back
    /// more than [`TorusOptions::max_backtrack`] below the farthest ω̄ it had reached, or
    /// [`TorusOptions::max_truncated_run`] consecutive points were truncated.
    SegmentEnd,
}

impl TorusEvent {
    /// Name for outputs.
    pub fn name(self) -> &'static str {
        match self {
            TorusEvent::Fold => "fold",
            TorusEvent::StabilityLoss => "stability_loss",
            TorusEvent::StabilityGain => "stability_gain",
            TorusEvent::Restart => "restart",
            TorusEvent::SegmentEnd => "segment_end",
        }
    }
}

/// Settings of the torus computation ([`torus_study`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TorusOptions {
    /// Truncation set of harmonics `(k₁, k₂)` of `(Ω, ω)`.
    pub truncation: Truncation,
    /// Grid `N_i = oversampling · (2 max|k_i| + 1)` (FFT-friendly), at least 3.
    pub oversampling: usize,
    /// Range of ω̄.
    pub from_bar: f64,
    /// End of the range.
    pub to_bar: f64,
    /// Initial, minimum and maximum arclength steps (scaled: z0, ω₁).
    pub ds: (f64, f64, f64),
    /// Largest number of points per segment.
    pub max_points: usize,
    /// Gap (in ω̄) skipped before restarting after a failed segment.
    pub restart_gap: f64,
    /// A segment that runs back more than this (in ω̄) below the farthest ω̄ it reached is
    /// ended (a spurious loop; real bistable bands of this rotor are narrower).
    pub max_backtrack: f64,
    /// A segment is ended after this many consecutive points whose outer shell of harmonics
    /// carries more than [`TorusOptions::shell_tolerance`]: the harmonic set cannot represent
    /// the response there (contact loss, irregular motion), and the continuation restarts
    /// beyond the band instead of wandering in it.
    pub max_truncated_run: usize,
    /// Compute stability (Lyapunov exponents).
    pub stability: bool,
    /// Exponents on every N-th point, the last, the folds' neighbours and every point of an
    /// interval whose ends disagree; the others are inferred.
    pub stability_stride: usize,
    /// Lyapunov settings.
    pub lyapunov: LyapunovOptions,
    /// Threads for the Lyapunov exponents (default: the available cores).
    pub threads: usize,
    /// Points confirmed by a direct time integration: the first evaluated point and both
    /// sides of the first stability changes, up to this number.
    pub time_checks: usize,
    /// Relative accuracy asked of the envelope's peak-to-peak values.
    pub envelope_accuracy: f64,
    /// Limit of the outer-shell share ([`Quality::Truncated`]).
    pub shell_tolerance: f64,
    /// Limit of the fine-grid residual relative to the load norm ([`Quality::Aliased`]).
    pub fine_tolerance: f64,
    /// Limit of the LU pivot ratio ([`Quality::IllConditioned`]).
    pub pivot_tolerance: f64,
}

impl Default for TorusOptions {
    fn default() -> Self {
        Self {
            truncation: Truncation::Box { h1: 2, h2: 8 },
            oversampling: 3,
            from_bar: 0.2,
            to_bar: 7.0,
            ds: (0.01, 1e-5, 0.1),
            max_points: 600,
            restart_gap: 0.02,
            max_backtrack: 0.3,
            max_truncated_run: 40,
            stability: true,
            stability_stride: 6,
            lyapunov: LyapunovOptions::default(),
            threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
            time_checks: 4,
            envelope_accuracy: 1e-3,
            shell_tolerance: 1e-2,
            fine_tolerance: 1e-3,
            pivot_tolerance: 1e-13,
        }
    }
}

impl TorusOptions {
    /// Checks the ranges the solver needs: `oversampling` ≥ 3 (the Hertz law is not smooth),
    /// `0 < from_bar < to_bar`, finite; the error names the field.
    ///
    /// # Errors
    ///
    /// [`TorusError::InvalidOption`].
    pub fn validate(&self) -> Result<(), TorusError> {
        if self.oversampling < 3 {
            return Err(TorusError::InvalidOption(InvalidOption::new(
                "oversampling",
                format!(
                    "oversampling must be at least 3 (the Hertz law is not smooth), got {}",
                    self.oversampling
                ),
            )));
        }
        if !(self.from_bar > 0.0 && self.to_bar > self.from_bar && self.to_bar.is_finite()) {
            return Err(TorusError::InvalidOption(InvalidOption::new(
                "from_bar",
                format!("need 0 < from < to, got {}, {}", self.from_bar, self.to_bar),
            )));
        }
        Ok(())
    }
}

/// One point of the torus curve.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TorusPoint {
    /// Point number.
    pub index: usize,
    /// Segment number (a new one after every restart).
    pub segment: usize,
    /// Support frequency ω (rad/s).
    pub omega_rad_s: f64,
    /// Spin Ω (rad/s).
    pub spin_rad_s: f64,
    /// Peak-to-peak of every coordinate over the torus (m); NaN if not converged.
    pub p2p_m: Vec5,
    /// Bound on the error of the peak-to-peak values (largest over the coordinates, m).
    pub envelope_error_m: f64,
    /// Stability (None when not computed).
    pub stable: Option<bool>,
    /// Largest Lyapunov exponent (1/s), where evaluated.
    pub max_lyapunov: Option<f64>,
    /// How the verdict was obtained.
    pub stability_source: Option<StabilitySource>,
    /// Direct time-integration check, where run.
    pub time_check: Option<TimeCheck>,
    /// Event marked at this point.
    pub event: Option<TorusEvent>,
    /// Residual norm (scaled by the preload force).
    pub residual: f64,
    /// Residual on the 2× finer grid (scaled).
    pub fine_residual: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Harmonics `(k₁, k₂)` kept (mean excluded).
    pub harmonics: usize,
    /// Share of the outer shell of harmonics.
    pub harmonic_share: f64,
    /// Smallest `|k₁Ω + k₂ω| / ω₁` over the set.
    pub min_divisor_bar: f64,
    /// LU pivot ratio of the Jacobian.
    pub pivot_ratio: f64,
    /// The point's quality.
    pub quality: Quality,
    /// The harmonic coefficients (layout of [`crate::numerics::qphbm::lattice`]); empty if
    /// not converged.
    pub x: Vec<f64>,
}

/// A torus curve.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TorusCurve {
    /// The points in continuation order.
    pub points: Vec<TorusPoint>,
    /// Why the last segment stopped.
    pub stop: StopReason,
    /// AFT grid.
    pub grid: (usize, usize),
    /// Truncation.
    pub truncation: Truncation,
    /// Intervals of ω̄ that could not be continued.
    pub gaps: Vec<(f64, f64)>,
    /// Fraction of `[from, to]` covered.
    pub coverage: f64,
    /// The covered intervals of ω̄ and the gaps with their reasons, the periodic curve's
    /// [`Coverage`] (from the points' spans, so the skipped intervals count from the last point
    /// of a segment); `None` for a list of points.
    pub coverage_detail: Option<Coverage>,
    /// Located changes of stability: `(ω̄ by linear interpolation of the largest exponent,
    /// event)`.
    pub stability_changes: Vec<(f64, TorusEvent)>,
}

/// What turns converged coefficients into a [`TorusPoint`] besides the balance: the quality
/// limits, the load norm of the fine-grid test and ω₁ (rad/s). Borrowed apart from the solver
/// so that a point can be made inside the continuation's observer, on the balance it lends.
struct PointScales<'a> {
    opts: &'a TorusOptions,
    load_norm: f64,
    w1: f64,
}

impl PointScales<'_> {
    /// A point from converged coefficients `x` at Ω₂ = `omega` (rad/s), stability not yet
    /// evaluated. The balance's state after it is that of a residual at `omega`: the
    /// continuation's next step is unchanged by it (its caches are keyed by Ω₂).
    fn point(
        &self,
        qb: &mut QuasiPeriodicBalance<RotorQp>,
        x: &[f64],
        omega: f64,
        residual: f64,
        iterations: usize,
    ) -> TorusPoint {
        let n = 5;
        let set = qb.set().clone();
        let env = envelope(&set, n, x, self.opts.envelope_accuracy);
        let p2p = env.peak_to_peak();
        let cond = qb.conditioning(x, omega);
        let quality = if cond.pivot_ratio < self.opts.pivot_tolerance {
            Quality::IllConditioned
        } else if cond.fine_residual > self.opts.fine_tolerance * self.load_norm {
            Quality::Aliased
        } else if cond.shell_share > self.opts.shell_tolerance {
            Quality::Truncated
        } else {
            Quality::Ok
        };
        TorusPoint {
            index: 0,
            segment: 0,
            omega_rad_s: omega,
            spin_rad_s: qb.omega1(),
            p2p_m: std::array::from_fn(|i| p2p[i]),
            envelope_error_m: env.error_bound.iter().fold(0.0, |a: f64, b| a.max(*b)),
            stable: None,
            max_lyapunov: None,
            stability_source: None,
            time_check: None,
            event: None,
            residual,
            fine_residual: cond.fine_residual,
            iterations,
            harmonics: set.len(),
            harmonic_share: cond.shell_share,
            min_divisor_bar: cond.min_divisor / self.w1,
            pivot_ratio: cond.pivot_ratio,
            quality,
            x: x.to_vec(),
        }
    }
}

/// The solver for one rotor configuration: balance, scales, options.
pub struct TorusSolver {
    qb: QuasiPeriodicBalance<RotorQp>,
    w1: f64,
    z0: f64,
    load_norm: f64,
    opts: TorusOptions,
}

impl std::fmt::Debug for TorusSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TorusSolver")
            .field("truncation", &self.opts.truncation)
            .field("grid", &self.qb.grid())
            .finish_non_exhaustive()
    }
}

impl TorusSolver {
    /// A solver for `system` at its configured spin.
    ///
    /// # Errors
    ///
    /// [`TorusError`] for a rotating cage or bad options.
    pub fn new(system: &RotorBearingSystem, opts: &TorusOptions) -> Result<Self, TorusError> {
        opts.validate()?;
        let rotor = RotorQp::new(system)?;
        let w1 = system.omega1();
        let mut qb =
            QuasiPeriodicBalance::new(rotor, opts.truncation, opts.oversampling, system.spin());
        let force_scale = system.preload().map_or(1.0, |p| p.force_n.max(1.0));
        qb.set_residual_scale(force_scale);
        // the load norm (scaled) at the start, for the fine-grid test
        let m = qb.unknowns();
        let mut r = vec![0.0; m];
        qb.residual(&vec![0.0; m], opts.from_bar * w1, &mut r);
        let load_norm = norm2(&r).max(f64::MIN_POSITIVE);
        Ok(Self {
            qb,
            w1,
            z0: system.reference_length_m(),
            load_norm,
            opts: opts.clone(),
        })
    }

    /// The balance.
    pub fn balance(&mut self) -> &mut QuasiPeriodicBalance<RotorQp> {
        &mut self.qb
    }

    fn continuation_options(&self, from: f64, to: f64, direction: i32) -> ContinuationOptions {
        ContinuationOptions {
            lambda_min: from * self.w1,
            lambda_max: to * self.w1,
            ds_initial: self.opts.ds.0,
            ds_min: self.opts.ds.1,
            ds_max: self.opts.ds.2,
            max_points: self.opts.max_points,
            newton_tol: 1e-9,
            x_scale: vec![self.z0; self.qb.unknowns()],
            lambda_scale: self.w1,
            direction,
            ..Default::default()
        }
    }

    /// A point from converged coefficients (stability not yet evaluated).
    fn point(&mut self, x: &[f64], omega: f64, residual: f64, iterations: usize) -> TorusPoint {
        let scales = PointScales {
            opts: &self.opts,
            load_norm: self.load_norm,
            w1: self.w1,
        };
        scales.point(&mut self.qb, x, omega, residual, iterations)
    }

    fn failed_point(&self, omega: f64) -> TorusPoint {
        TorusPoint {
            index: 0,
            segment: 0,
            omega_rad_s: omega,
            spin_rad_s: self.qb.omega1(),
            p2p_m: [f64::NAN; 5],
            envelope_error_m: f64::NAN,
            stable: None,
            max_lyapunov: None,
            stability_source: None,
            time_check: None,
            event: None,
            residual: f64::NAN,
            fine_residual: f64::NAN,
            iterations: 0,
            harmonics: self.qb.set().len(),
            harmonic_share: f64::NAN,
            min_divisor_bar: f64::NAN,
            pivot_ratio: f64::NAN,
            quality: Quality::NotConverged,
            x: Vec::new(),
        }
    }

    /// Newton at fixed ω̄ from `guess` (or the linearised response), falling back on a
    /// continuation from `from` (a converged point) to the target.
    fn solve_at(
        &mut self,
        omega_bar: f64,
        guess: Option<(&[f64], f64)>,
    ) -> Option<(Vec<f64>, f64, usize)> {
        let omega = omega_bar * self.w1;
        let mut x = match guess {
            Some((x, _)) => x.to_vec(),
            None => self.qb.linearized_guess(omega).ok()?,
        };
        if let Ok(it) = self.qb.solve(&mut x, omega, 1e-9, 25) {
            let mut r = vec![0.0; x.len()];
            self.qb.residual(&x, omega, &mut r);
            return Some((x, norm2(&r), it));
        }
        let (x0, l0) = guess?;
        let (lo, hi, dir) = if omega > l0 {
            (l0 / self.w1, omega_bar, 1)
        } else {
            (omega_bar, l0 / self.w1, -1)
        };
        let copts = self.continuation_options(lo, hi, dir);
        let branch = trace(&mut self.qb, x0, &copts, |_, _| ObserverControl::Continue).ok()?;
        let last = branch.points.last()?;
        (branch.stop == StopReason::ReachedEnd)
            .then(|| (last.x.clone(), last.residual_norm, last.iterations))
    }

    /// Lyapunov exponents of the torus of `p` (see [`torus_lyapunov`]).
    pub fn lyapunov(&mut self, p: &TorusPoint) -> Option<LyapunovSpectrum> {
        if p.x.is_empty() {
            return None;
        }
        torus_lyapunov(&mut self.qb, &p.x, p.omega_rad_s, &self.opts.lyapunov).ok()
    }

    /// Direct time integration from the torus of `p` (see [`torus_time_check`]).
    pub fn time_check(&mut self, p: &TorusPoint) -> Option<TimeCheck> {
        if p.x.is_empty() {
            return None;
        }
        torus_time_check(&mut self.qb, &p.x, p.omega_rad_s, &self.opts.lyapunov).ok()
    }

    /// The physical trajectory on the torus of `p`: `[q, q̇]` at the times `t` (s).
    pub fn trajectory(&self, p: &TorusPoint, times: &[f64]) -> Vec<Vec<f64>> {
        let omega = [self.qb.omega1(), p.omega_rad_s];
        times
            .iter()
            .map(|t| state_at(self.qb.set(), 5, &p.x, omega, 0.0, *t))
            .collect()
    }
}

/// The stage of the observer's reports of the stability pass: each point again, with its
/// Lyapunov exponents (or time check) filled in, as they are evaluated. A caller that writes
/// the points as they are found skips these (it has written the point already).
pub const STABILITY_STAGE: &str = "torus stability";

/// Lyapunov exponents at the points `idx`, on up to `threads` threads (each with its own copy
/// of the balance), in any order; `on_done` sees each as it is finished, on the calling
/// thread, and [`Flow::Stop`] lets the workers start no further point (true in the result:
/// some points were not evaluated). The exponents do not depend on the order.
#[allow(clippy::type_complexity)]
fn evaluate_batch(
    solver: &TorusSolver,
    points: &[TorusPoint],
    idx: &[usize],
    on_done: &mut dyn FnMut(usize, Option<&LyapunovSpectrum>) -> Flow,
) -> (Vec<(usize, Option<LyapunovSpectrum>)>, bool) {
    let threads = solver.opts.threads.max(1).min(idx.len().max(1));
    let opts = solver.opts.lyapunov;
    let stop = AtomicBool::new(false);
    // each worker takes the next point not yet taken: the points' costs differ by far (the
    // steps per strobe grow with ω̄), so fixed shares would leave a thread idle
    let next = AtomicUsize::new(0);
    let (tx, rx) = std::sync::mpsc::channel::<(usize, Option<LyapunovSpectrum>)>();
    std::thread::scope(|scope| {
        for _ in 0..threads {
            let mut qb = solver.qb.clone();
            let (tx, stop, next) = (tx.clone(), &stop, &next);
            scope.spawn(move || {
                while let Some(&i) = idx.get(next.fetch_add(1, Ordering::Relaxed)) {
                    if stop.load(Ordering::Relaxed) {
                        break;
                    }
                    let p = &points[i];
                    let sp = (!p.x.is_empty())
                        .then(|| torus_lyapunov(&mut qb, &p.x, p.omega_rad_s, &opts).ok())
                        .flatten();
                    // the receiver lives until every worker has ended
                    let _ = tx.send((i, sp));
                }
            });
        }
        drop(tx);
        let mut out = Vec::with_capacity(idx.len());
        let mut stopped = false;
        for (i, sp) in rx {
            if !stopped && on_done(i, sp.as_ref()) == Flow::Stop {
                stopped = true;
                stop.store(true, Ordering::Relaxed);
            }
            out.push((i, sp));
        }
        (out, stopped)
    })
}

/// Reports point `i` of `points` with the stability of `sp` filled in (a copy) to the
/// observer, at stage [`STABILITY_STAGE`] with `done` evaluations so far.
fn report_stability(
    observer: &mut (impl Observer<TorusPoint> + ?Sized),
    points: &[TorusPoint],
    i: usize,
    sp: Option<&LyapunovSpectrum>,
    done: usize,
) -> Flow {
    let mut p = points[i].clone();
    if let Some(s) = sp {
        p.stable = Some(s.stable);
        p.max_lyapunov = Some(s.max);
        p.stability_source = Some(StabilitySource::Lyapunov);
    }
    let progress = Progress {
        stage: STABILITY_STAGE,
        done,
        total: None,
    };
    observer.item(&p, progress)
}

/// The time checks at the points `at` (in order, at most `solver.opts.time_checks` of them,
/// skipping points already checked or without a solution), each reported to the observer at
/// stage [`STABILITY_STAGE`]; false when the observer stopped them.
fn time_checks(
    solver: &mut TorusSolver,
    points: &mut [TorusPoint],
    at: &[usize],
    observer: &mut (impl Observer<TorusPoint> + ?Sized),
) -> bool {
    let mut done = 0;
    for &k in at {
        if done >= solver.opts.time_checks || k >= points.len() {
            break;
        }
        if points[k].time_check.is_none() && !points[k].x.is_empty() {
            points[k].time_check = solver.time_check(&points[k]);
            done += 1;
            let progress = Progress {
                stage: STABILITY_STAGE,
                done,
                total: None,
            };
            if observer.item(&points[k], progress) == Flow::Stop {
                return false;
            }
        }
    }
    true
}

/// The time checks of a list of points: at each of the points `at`, each reported to the
/// observer at stage [`STABILITY_STAGE`]; false when the observer stopped them.
fn time_checks_all(
    solver: &mut TorusSolver,
    points: &mut [TorusPoint],
    at: &[usize],
    observer: &mut (impl Observer<TorusPoint> + ?Sized),
) -> bool {
    for (done, &k) in at.iter().enumerate() {
        points[k].time_check = solver.time_check(&points[k]);
        let progress = Progress {
            stage: STABILITY_STAGE,
            done: done + 1,
            total: None,
        };
        if observer.item(&points[k], progress) == Flow::Stop {
            return false;
        }
    }
    true
}

/// Fills in stability: Lyapunov exponents on every `stability_stride`-th point, the last, and
/// around folds and restarts; then, wherever two evaluated neighbours disagree, by bisection
/// down to adjacent points ([`stability_points`] with [`Refine::Bisect`]: every change is
/// between two evaluated points); the others take the verdict of the evaluated point before
/// them. Then the located changes and the time checks.
fn stability_pass(
    solver: &mut TorusSolver,
    points: &mut [TorusPoint],
    folds: &[bool],
    observer: &mut (impl Observer<TorusPoint> + ?Sized),
) -> (Vec<(f64, TorusEvent)>, bool) {
    let n = points.len();
    let stride = solver.opts.stability_stride.max(1);
    let (spectra, stopped) = {
        let points: &[TorusPoint] = points;
        let marked = |i: usize| folds[i] || points[i].event == Some(TorusEvent::Restart);
        let verdict = |s: Option<&LyapunovSpectrum>| s.map(|s| s.stable);
        let differ =
            |a: Option<&LyapunovSpectrum>, b: Option<&LyapunovSpectrum>| verdict(a) != verdict(b);
        let mut reported = 0;
        let solver = &*solver;
        let evaluate = |batch: &[usize]| {
            let mut report = |i: usize, sp: Option<&LyapunovSpectrum>| {
                reported += 1;
                report_stability(observer, points, i, sp, reported)
            };
            evaluate_batch(solver, points, batch, &mut report)
        };
        let (spectra, _, stopped) =
            stability_points(n, stride, marked, Refine::Bisect, differ, evaluate);
        (spectra, stopped)
    };
    let mut stopped = stopped;
    for (k, p) in points.iter_mut().enumerate() {
        if let Some(s) = &spectra[k] {
            p.stable = Some(s.stable);
            p.max_lyapunov = Some(s.max);
            p.stability_source = Some(StabilitySource::Lyapunov);
        } else if p.x.is_empty() {
            continue;
        } else {
            let prev = (0..k).rev().find_map(|j| spectra[j].as_ref());
            p.stable = prev.map(|s| s.stable);
            p.stability_source = p.stable.map(|_| StabilitySource::Inferred);
        }
    }
    // changes of stability between consecutive evaluated points of one segment
    let mut changes = Vec::new();
    let mut last: Option<usize> = None;
    let mut checks = vec![0usize];
    for k in 0..n {
        let Some(sk) = &spectra[k] else { continue };
        if let Some(j) = last {
            let sj = spectra[j].as_ref().expect("evaluated");
            if sj.stable != sk.stable && points[j].segment == points[k].segment {
                let (a, b) = (sj.max, sk.max);
                let (wa, wb) = (points[j].omega_rad_s, points[k].omega_rad_s);
                let at = if b != a {
                    wa + (wb - wa) * (-a) / (b - a)
                } else {
                    wb
                };
                let ev = if sk.stable {
                    TorusEvent::StabilityGain
                } else {
                    TorusEvent::StabilityLoss
                };
                changes.push((at / solver.w1, ev));
                if points[k].event.is_none() {
                    points[k].event = Some(ev);
                }
                checks.push(j);
                checks.push(k);
            }
        }
        last = Some(k);
    }
    if !stopped {
        stopped = !time_checks(solver, points, &checks, observer);
    }
    (changes, stopped)
}

/// The torus continuation as a [`CurveMethod`]: the solver, and whether each point found is a
/// fold (for the stability pass), and the stability changes it located.
struct TorusMethod<'a> {
    solver: TorusSolver,
    opts: &'a TorusOptions,
    folds: Vec<bool>,
    changes: Vec<(f64, TorusEvent)>,
}

impl CurveMethod for TorusMethod<'_> {
    type Row = TorusPoint;
    type Start = Vec<f64>;
    const STAGE: &'static str = "torus";

    fn bar(&self, row: &TorusPoint) -> f64 {
        row.omega_rad_s / self.solver.w1
    }

    /// Newton from the linear response, else from the last point found (then a continuation
    /// from it).
    fn start(&mut self, bar: f64, near: Option<&TorusPoint>) -> Option<Vec<f64>> {
        let solver = &mut self.solver;
        let first = solver.solve_at(bar, None).or_else(|| {
            let p = near?;
            solver.solve_at(bar, Some((&p.x, p.omega_rad_s)))
        });
        first.map(|(x, _, _)| x)
    }

    /// One segment up to `opts.to_bar`: each point is made and emitted as it is found, so that
    /// a stop is prompt. The segment ends early where the branch runs back more than
    /// [`TorusOptions::max_backtrack`] below the farthest ω̄ it reached (a spurious loop of an
    /// under-resolved torus, or an isola) or stays truncated
    /// ([`TorusOptions::max_truncated_run`]).
    fn segment(
        &mut self,
        x0: &Vec<f64>,
        spec: &SegmentSpec,
        emit: &mut dyn FnMut(TorusPoint) -> Flow,
    ) -> Result<Traced, ContinuationError> {
        let opts = self.opts;
        let solver = &mut self.solver;
        let w1 = solver.w1;
        let mut copts = solver.continuation_options(spec.start_bar, opts.to_bar, spec.direction);
        copts.max_points = copts.max_points.min(spec.max_points);
        let scales = PointScales {
            opts,
            load_norm: solver.load_norm,
            w1,
        };
        let folds = &mut self.folds;
        let mut farthest = f64::NEG_INFINITY;
        let backtrack = opts.max_backtrack * w1;
        let mut flagged_run = 0;
        let mut count = 0;
        let branch = trace(&mut solver.qb, x0, &copts, |qb, p| {
            farthest = farthest.max(p.lambda);
            if qb.shell_share(&p.x) > opts.shell_tolerance {
                flagged_run += 1;
            } else {
                flagged_run = 0;
            }
            let mut tp = scales.point(qb, &p.x, p.lambda, p.residual_norm, p.iterations);
            tp.index = spec.first_row + count;
            tp.segment = spec.index;
            if p.fold.is_some() {
                tp.event = Some(TorusEvent::Fold);
            }
            if count == 0 && spec.index > 0 {
                tp.event = Some(TorusEvent::Restart);
            }
            count += 1;
            let flow = emit(tp);
            folds.push(p.fold.is_some());
            if flow == Flow::Stop
                || p.lambda < farthest - backtrack
                || flagged_run >= opts.max_truncated_run
            {
                ObserverControl::Stop
            } else {
                ObserverControl::Continue
            }
        })?;
        Ok(Traced {
            stop: branch.stop,
            joined: None,
            folds_bar: branch.folds().map(|f| f.lambda / w1).collect(),
        })
    }

    fn mark_segment_end(&mut self, last: &mut TorusPoint) {
        last.event.get_or_insert(TorusEvent::SegmentEnd);
    }

    fn stability(
        &mut self,
        run: &mut CurveRun<TorusPoint>,
        observer: &mut dyn Observer<TorusPoint>,
    ) -> bool {
        let (changes, stopped) =
            stability_pass(&mut self.solver, &mut run.rows, &self.folds, observer);
        self.changes = changes;
        stopped
    }

    fn variable(&self) -> &'static str {
        "ω̄"
    }

    fn no_start_reason(&self, tried: &str) -> String {
        format!("no quasi-periodic solution could be found there (tried ω̄ = {tried})")
    }
}

/// Continues the torus over `opts.from_bar … opts.to_bar` at the configured spin by the
/// response-curve driver ([`super::curve::cover`] with [`Cover::March`]), restarting
/// [`TorusOptions::restart_gap`] past a segment that ends early or a start that fails (the gap
/// is reported); the observer sees every point as it is found (stage `torus`), then, with
/// stability, every point whose Lyapunov exponents are evaluated (stage [`STABILITY_STAGE`]).
/// [`Flow::Stop`] ends the run after the point reported, with [`TorusCurve::stop`] =
/// [`StopReason::ObserverStopped`]; the stability of the points found is still evaluated,
/// unless the stop came during that evaluation (the points not yet evaluated then keep
/// `stable: None`, or the verdict of an evaluated point before them).
fn continue_curve(
    system: &RotorBearingSystem,
    opts: &TorusOptions,
    observer: &mut (impl Observer<TorusPoint> + ?Sized),
) -> Result<TorusCurve, TorusError> {
    let mut method = TorusMethod {
        solver: TorusSolver::new(system, opts)?,
        opts,
        folds: Vec::new(),
        changes: Vec::new(),
    };
    let w1 = method.solver.w1;
    let plan = CurvePlan {
        from_bar: opts.from_bar,
        to_bar: opts.to_bar,
        max_points: None,
        cover: Cover::March {
            skip_bar: opts.restart_gap,
        },
        stability: opts.stability,
    };
    let mut relay = |p: &TorusPoint, progress: Progress<'_>| observer.item(p, progress);
    let run = cover(&mut method, &plan, &mut relay)?;
    if run.rows.is_empty() {
        return Err(TorusError::NoPoint {
            from_bar: opts.from_bar,
            to_bar: opts.to_bar,
        });
    }
    let stop = match run.segments.last() {
        _ if run.stopped => StopReason::ObserverStopped,
        Some(Segment {
            traced: Some(t), ..
        }) => t.stop,
        Some(seg) => StopReason::StepTooSmall {
            at: seg.start_bar * w1,
        },
        None => StopReason::ReachedEnd,
    };
    let gap_total: f64 = run.skipped.iter().map(|(a, b)| b - a).sum();
    let coverage_detail = Some(run.coverage(&method));
    Ok(TorusCurve {
        coverage_detail,
        points: run.rows,
        stop,
        grid: method.solver.qb.grid(),
        truncation: opts.truncation,
        coverage: (1.0 - gap_total / (opts.to_bar - opts.from_bar)).clamp(0.0, 1.0),
        gaps: run.skipped,
        stability_changes: method.changes,
    })
}

/// Solves the torus at exactly the given ω̄ values, each started from the previous converged
/// one (Newton, then a continuation from it if Newton fails); points that do not converge are
/// reported with [`Quality::NotConverged`]. The observer sees every point (stage
/// `torus points`, of the list's length); [`Flow::Stop`] ends the list after that point, with
/// [`TorusCurve::stop`] = [`StopReason::ObserverStopped`].
fn solve_points(
    system: &RotorBearingSystem,
    omega_bars: &[f64],
    opts: &TorusOptions,
    observer: &mut (impl Observer<TorusPoint> + ?Sized),
) -> Result<TorusCurve, TorusError> {
    let mut stop = StopReason::ReachedEnd;
    let o = points_options(opts, omega_bars);
    let mut solver = TorusSolver::new(system, &o)?;
    let w1 = solver.w1;
    let mut points = Vec::new();
    let mut last: Option<(Vec<f64>, f64)> = None;
    for (i, &wb) in omega_bars.iter().enumerate() {
        let solved = match &last {
            Some((x, l)) => solver
                .solve_at(wb, Some((x, *l)))
                .or_else(|| solver.solve_at(wb, None)),
            None => solver.solve_at(wb, None),
        };
        let mut p = match solved {
            Some((x, r, it)) => {
                last = Some((x.clone(), wb * w1));
                solver.point(&x, wb * w1, r, it)
            }
            None => solver.failed_point(wb * w1),
        };
        p.index = i;
        let progress = Progress {
            stage: "torus points",
            done: i + 1,
            total: Some(omega_bars.len()),
        };
        let flow = observer.item(&p, progress);
        points.push(p);
        if flow == Flow::Stop {
            stop = StopReason::ObserverStopped;
            break;
        }
    }
    if o.stability {
        let all: Vec<usize> = (0..points.len()).collect();
        let mut reported = 0;
        let mut report = |i: usize, sp: Option<&LyapunovSpectrum>| {
            reported += 1;
            report_stability(observer, &points, i, sp, reported)
        };
        let (found, stopped) = evaluate_batch(&solver, &points, &all, &mut report);
        for (i, sp) in found {
            if let Some(s) = sp {
                let p = &mut points[i];
                p.stable = Some(s.stable);
                p.max_lyapunov = Some(s.max);
                p.stability_source = Some(StabilitySource::Lyapunov);
            }
        }
        // the first points, as many as `time_checks` (those without a solution count)
        let first: Vec<usize> = (0..points.len().min(o.time_checks)).collect();
        if stopped || !time_checks_all(&mut solver, &mut points, &first, observer) {
            stop = StopReason::ObserverStopped;
        }
    }
    let failed = points.iter().filter(|p| p.x.is_empty()).count();
    Ok(TorusCurve {
        grid: solver.qb.grid(),
        truncation: o.truncation,
        coverage: 1.0 - failed as f64 / points.len().max(1) as f64,
        coverage_detail: None,
        gaps: Vec::new(),
        stability_changes: Vec::new(),
        points,
        stop,
    })
}

/// Where the torus study solves.
#[derive(Debug, Clone, PartialEq)]
pub enum TorusRange {
    /// Continued over [`TorusOptions::from_bar`] … [`TorusOptions::to_bar`], through folds and
    /// rational ratios ω/Ω, restarting past failed steps.
    Continuation,
    /// At exactly these ω̄, in the order given, each started from the previous converged one
    /// (`from_bar`/`to_bar` are taken from the list).
    Points(Vec<f64>),
}

/// The quasi-periodic frequency response as a study: the torus settings and where to solve.
#[derive(Debug, Clone, PartialEq)]
pub struct TorusStudy {
    /// The harmonic set, grid, steps, stability and quality limits.
    pub torus: TorusOptions,
    /// A continuation over the range, or a list of points.
    pub range: TorusRange,
}

impl TorusStudy {
    /// The continuation over `torus.from_bar … torus.to_bar`.
    pub fn continuation(torus: TorusOptions) -> Self {
        TorusStudy {
            torus,
            range: TorusRange::Continuation,
        }
    }

    /// The points `omega_bars` (ω̄), each from the previous one.
    pub fn points(torus: TorusOptions, omega_bars: &[f64]) -> Self {
        TorusStudy {
            torus,
            range: TorusRange::Points(omega_bars.to_vec()),
        }
    }

    /// Checks the torus settings and, for a list, that it is not empty and every ω̄ is
    /// positive and finite; the error names the field (`omega_bars`, `oversampling`, …).
    ///
    /// # Errors
    ///
    /// [`TorusError::InvalidOption`].
    pub fn validate(&self) -> Result<(), TorusError> {
        match &self.range {
            TorusRange::Continuation => self.torus.validate(),
            TorusRange::Points(list) => {
                if list.is_empty() || list.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
                    return Err(TorusError::InvalidOption(InvalidOption::new(
                        "omega_bars",
                        format!("need positive finite ω̄, got {list:?}"),
                    )));
                }
                points_options(&self.torus, list).validate()
            }
        }
    }
}

/// The options of a list of points: the range spans the list.
fn points_options(opts: &TorusOptions, omega_bars: &[f64]) -> TorusOptions {
    let lo = omega_bars.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = omega_bars.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut o = opts.clone();
    o.from_bar = lo;
    o.to_bar = if hi > lo { hi } else { lo * 1.001 };
    o
}

/// The torus study: validates `study`, then continues the torus over its range or solves it
/// at its points, at the configured spin. The observer sees every point as it is found (stage
/// `torus` or `torus points`) and may stop the run ([`TorusCurve::stop`] =
/// [`StopReason::ObserverStopped`]); stability is filled in afterwards, in the result.
///
/// ```
/// use rotordyn::analysis::observe::Quiet;
/// use rotordyn::analysis::torus::{torus_study, TorusOptions, TorusStudy};
/// use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
///
/// let system = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
/// let torus = TorusOptions { stability: false, ..TorusOptions::default() };
/// let curve = torus_study(&system, &TorusStudy::points(torus, &[0.4]), &mut Quiet).unwrap();
/// assert_eq!(curve.points.len(), 1);
/// assert!(curve.points[0].p2p_m.iter().all(|v| v.is_finite() && *v > 0.0));
/// ```
///
/// # Errors
///
/// [`TorusError`] for unsupported models, bad options, or (continuation) when no point
/// converges.
pub fn torus_study(
    system: &RotorBearingSystem,
    study: &TorusStudy,
    observer: &mut (impl Observer<TorusPoint> + ?Sized),
) -> Result<TorusCurve, TorusError> {
    study.validate()?;
    match &study.range {
        TorusRange::Continuation => continue_curve(system, &study.torus, observer),
        TorusRange::Points(list) => solve_points(system, list, &study.torus, observer),
    }
}
