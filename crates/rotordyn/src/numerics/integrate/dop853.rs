//! Adaptive explicit Runge–Kutta integrator of Dormand & Prince, order 8(5,3), with
//! 7th-order dense output ("DOP853").
//!
//! The method advances the solution with the 12-stage 8th-order formula of Dormand and
//! Prince, estimates the local error with the combined 5th- and 3rd-order embedded
//! formulas of Hairer's DOP853 code, and reuses the derivative at the end of an
//! accepted step as the first stage of the next one (FSAL). Three further stages give a
//! continuous extension of order 7 on every accepted step (Hairer's `CONTD8`). The
//! step-size controller, the initial step-size heuristic (`HINIT`) and all default
//! parameters follow the published Fortran code; stiffness detection is not
//! implemented.
//!
//! # Conventions
//!
//! * `t` is the independent variable (time, in whatever unit the [`OdeSystem`] uses);
//!   step sizes are in the same unit.
//! * Tolerances are scalar and mixed: the local error of component `i` is kept roughly
//!   below `rtol * |y_i| + atol` (with `|y_i|` the larger of its values at both ends
//!   of the step), measured in the root-mean-square norm over all components.
//! * Integration runs from `t0` to `t_end` exactly (the last step is shortened) in
//!   either direction (`t_end < t0` integrates backwards). Step sizes given in
//!   [`Dop853Options`] and reported in [`Stats`] are magnitudes.
//!
//! # Example
//!
//! ```
//! use rotordyn::numerics::integrate::{Control, Dop853, Dop853Options, OdeSystem};
//!
//! /// Undamped oscillator q'' + ω² q = 0 as y = [q, q'].
//! struct Oscillator {
//!     omega: f64,
//! }
//!
//! impl OdeSystem for Oscillator {
//!     fn dim(&self) -> usize {
//!         2
//!     }
//!     fn rhs(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
//!         dydt[0] = y[1];
//!         dydt[1] = -self.omega * self.omega * y[0];
//!     }
//! }
//!
//! let mut sys = Oscillator { omega: 2.0 };
//! let options = Dop853Options { rtol: 1e-10, atol: 1e-12, ..Default::default() };
//! let mut solver = Dop853::new(2, options);
//! let mut y = [1.0, 0.0];
//! // Sample q at t = 0.1, 0.2, ... with the dense output while integrating to t = 1.
//! let mut samples = Vec::new();
//! let mut next = 0.1;
//! let stats = solver
//!     .integrate(&mut sys, 0.0, &mut y, 1.0, |step| {
//!         while next <= step.t() {
//!             samples.push(step.eval_component(0, next));
//!             next += 0.1;
//!         }
//!         Control::Continue
//!     })
//!     .unwrap();
//! assert!((y[0] - 2.0f64.cos()).abs() < 1e-9);
//! assert!((samples[0] - 0.2f64.cos()).abs() < 1e-9);
//! assert_eq!(stats.n_steps, stats.n_accepted + stats.n_rejected);
//! ```
//!
//! # References
//!
//! * E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I:
//!   Nonstiff Problems*, 2nd ed., Springer Series in Computational Mathematics 8,
//!   Springer, Berlin 1993: §II.4 (step-size selection, starting step size), §II.5
//!   (the 8th-order Dormand–Prince method), §II.6 (dense output), §II.10 (the code
//!   DOP853 and its 8(5,3) error estimator).
//! * E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed.,
//!   Springer 1996, §IV.2 (stabilised step-size control, [`Dop853Options::beta`]).
//! * P. J. Prince, J. R. Dormand, *High order embedded Runge–Kutta formulae*,
//!   J. Comput. Appl. Math. 7 (1981) 67–75.
//! * E. Hairer, G. Wanner, Fortran code `DOP853` (version of October 11, 2009),
//!   <http://www.unige.ch/~hairer/software.html>: source of the published
//!   coefficients transcribed in this module, of the controller and of `HINIT`.
//!
//! # Validation
//!
//! The tests reproduce two runs of the Fortran code on Van der Pol's equation (step
//! counts exactly; end state, step sizes and dense output to 1e-13 relative), check
//! the tableau (row sums, quadrature conditions), the observed order 8 with fixed
//! steps, the dense output, conservation, a forced response against the exact FRF,
//! and the Arenstorf orbit.

use std::cell::{Ref, RefCell};

use super::ode::OdeSystem;

/// Rounding unit used by the step-size underflow test (the Fortran code uses 2.3e-16).
const UROUND: f64 = f64::EPSILON;

/// Total number of stage derivatives stored per step: 12 stages of the method, the FSAL
/// derivative at the step end, and 3 stages for the dense output.
const N_STAGES: usize = 16;

/// Index of the FSAL stage `k13 = f(t + h, y_new)`.
const FSAL: usize = 12;

/// Options of [`Dop853`]. The defaults are those of Hairer's Fortran code except for
/// the tolerances and the step limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dop853Options {
    /// Relative tolerance (≥ 0). Default `1e-8`.
    pub rtol: f64,
    /// Absolute tolerance (> 0), in the units of the state. Default `1e-10`.
    pub atol: f64,
    /// Magnitude of the first trial step (limited to `h_max`). `None` (default) uses
    /// Hairer's `HINIT` heuristic, which costs one extra right-hand-side evaluation.
    /// Pass [`Stats::last_h`] of a previous run to restart efficiently.
    pub h_initial: Option<f64>,
    /// Largest step magnitude. `None` (default) means `|t_end - t0|`.
    pub h_max: Option<f64>,
    /// Largest number of attempted (accepted + rejected) steps per call of
    /// [`Dop853::integrate`]. Default `1_000_000`.
    pub max_steps: usize,
    /// Safety factor of the step-size prediction, in `(1e-4, 1)`. Default `0.9`.
    pub safety: f64,
    /// Lower bound of `h_new / h_old`, in `(0, 1]`. Default `0.333`.
    pub fac_min: f64,
    /// Upper bound of `h_new / h_old`, ≥ 1. Default `6.0`.
    pub fac_max: f64,
    /// Exponent of the Lund stabilisation of the controller (Hairer's `BETA`),
    /// in `[0, 0.2]`; values up to `0.04` smooth the step-size sequence. Default `0.0`.
    pub beta: f64,
    /// `Some(h)` integrates with the constant step magnitude `h` (the last step is
    /// shortened to end at `t_end`) and disables error control; every step is
    /// accepted and `h_initial`, `h_max`, the tolerances and the controller parameters
    /// are ignored. Intended for convergence studies. Default `None`.
    pub fixed_step: Option<f64>,
}

impl Default for Dop853Options {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            h_initial: None,
            h_max: None,
            max_steps: 1_000_000,
            safety: 0.9,
            fac_min: 0.333,
            fac_max: 6.0,
            beta: 0.0,
            fixed_step: None,
        }
    }
}

impl Dop853Options {
    /// Checks the options; [`Dop853::integrate`] calls this before doing anything else.
    ///
    /// # Errors
    ///
    /// [`IntegrateError::InvalidOptions`] naming the first offending field.
    pub fn validate(&self) -> Result<(), IntegrateError> {
        let invalid = |reason: String| Err(IntegrateError::InvalidOptions { reason });
        if !(self.rtol.is_finite() && self.rtol >= 0.0) {
            return invalid(format!("rtol must be finite and >= 0, got {}", self.rtol));
        }
        if !(self.atol.is_finite() && self.atol > 0.0) {
            return invalid(format!("atol must be finite and > 0, got {}", self.atol));
        }
        if let Some(h) = self.h_initial {
            if !(h.is_finite() && h != 0.0) {
                return invalid(format!("h_initial must be finite and nonzero, got {h}"));
            }
        }
        if let Some(h) = self.h_max {
            if h.is_nan() || h <= 0.0 {
                return invalid(format!("h_max must be > 0, got {h}"));
            }
        }
        if self.max_steps == 0 {
            return invalid("max_steps must be at least 1".to_string());
        }
        if !(self.safety > 1e-4 && self.safety < 1.0) {
            return invalid(format!("safety must lie in (1e-4, 1), got {}", self.safety));
        }
        if !(self.fac_min > 0.0 && self.fac_min <= 1.0) {
            return invalid(format!("fac_min must lie in (0, 1], got {}", self.fac_min));
        }
        if !(self.fac_max >= 1.0 && self.fac_max.is_finite()) {
            return invalid(format!(
                "fac_max must be finite and >= 1, got {}",
                self.fac_max
            ));
        }
        if !(0.0..=0.2).contains(&self.beta) {
            return invalid(format!("beta must lie in [0, 0.2], got {}", self.beta));
        }
        if let Some(h) = self.fixed_step {
            if !(h.is_finite() && h != 0.0) {
                return invalid(format!("fixed_step must be finite and nonzero, got {h}"));
            }
        }
        Ok(())
    }
}

/// Returned by the observer after each accepted step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Go on integrating.
    Continue,
    /// Stop after this step; [`Dop853::integrate`] returns `Ok` with
    /// [`Stats::stopped_at`] set and the state at the end of the step.
    Stop,
}

/// Counters and final step-size information of one [`Dop853::integrate`] call.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    /// Right-hand-side evaluations actually performed: 1 at `t0`, 1 for the initial
    /// step-size heuristic (only if it ran), 11 per attempted step, 1 (FSAL) per
    /// accepted step, and 3 per step whose dense output was evaluated. Hairer's
    /// Fortran `NFCN` always counts 2 for the start, i.e. one more than this when
    /// `h_initial` is given.
    pub n_rhs: usize,
    /// Attempted steps; always `n_accepted + n_rejected`.
    pub n_steps: usize,
    /// Accepted steps (one observer call each).
    pub n_accepted: usize,
    /// Steps rejected by the error test (including rejections before the first accepted
    /// step, which the Fortran code does not count).
    pub n_rejected: usize,
    /// Step magnitude proposed by the controller for continuing the integration; feed it
    /// into [`Dop853Options::h_initial`] to restart. If the last step was shortened to
    /// hit `t_end`, this is the larger of the proposal after that short step and the
    /// step size the controller wanted before shortening. 0 if no step was taken.
    pub last_h: f64,
    /// `Some(t)` if the observer returned [`Control::Stop`] at the end of the step
    /// reaching `t`; `None` if the integration reached `t_end`.
    pub stopped_at: Option<f64>,
}

/// Failures of [`Dop853::integrate`]. Times and step sizes are in the units of `t`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum IntegrateError {
    /// The step size became negligible relative to `t` (`0.1 |h| <= ε |t|`): a
    /// singularity, a discontinuity the controller cannot pass, or a tolerance too
    /// tight for double precision.
    #[error("step size underflow at t = {t:e}: h = {h:e} is negligible relative to t")]
    StepSizeUnderflow {
        /// Time reached (start of the step that could not be taken).
        t: f64,
        /// The offending step size (signed).
        h: f64,
    },
    /// NaN or infinity in the initial state, in a stage derivative, or in the new state.
    #[error("non-finite value (NaN or infinity) in the state or a stage derivative in the step starting at t = {t:e}")]
    NonFinite {
        /// Time reached (start of the step in which the value appeared).
        t: f64,
    },
    /// [`Dop853Options::max_steps`] steps were attempted before reaching `t_end`.
    #[error(
        "maximum number of steps ({steps}) reached at t = {t:e} before the end of the interval"
    )]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// Number of attempted steps.
        steps: usize,
    },
    /// Inconsistent options or arguments (dimension mismatch, non-finite times, …).
    #[error("invalid options or arguments: {reason}")]
    InvalidOptions {
        /// Human-readable description, including the offending value.
        reason: String,
    },
}

/// The adaptive DOP853 integrator. It owns all work storage (sized for one system
/// dimension at construction), so repeated calls of [`integrate`](Dop853::integrate)
/// do not allocate.
#[derive(Debug, Clone)]
pub struct Dop853 {
    n: usize,
    options: Dop853Options,
    /// Stage derivatives `k1..k16`, stage `s` (0-based) in `k[s*n..(s+1)*n]`.
    k: Vec<f64>,
    /// Argument of the stage being evaluated; error-estimate scratch.
    y_stage: Vec<f64>,
    /// Candidate state at the end of the current step.
    y_new: Vec<f64>,
    /// Dense-output coefficients, 8 rows of length `n` (Hairer's `CONT`).
    cont: Vec<f64>,
    last_h: f64,
}

impl Dop853 {
    /// Creates an integrator for systems of dimension `dim`, allocating all stage and
    /// dense-output storage. The options are checked by [`integrate`](Dop853::integrate).
    pub fn new(dim: usize, options: Dop853Options) -> Self {
        Self {
            n: dim,
            options,
            k: vec![0.0; N_STAGES * dim],
            y_stage: vec![0.0; dim],
            y_new: vec![0.0; dim],
            cont: vec![0.0; 8 * dim],
            last_h: 0.0,
        }
    }

    /// System dimension this integrator was built for.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The current options.
    pub fn options(&self) -> &Dop853Options {
        &self.options
    }

    /// Mutable access to the options, e.g. to set `h_initial` from
    /// [`last_step_size`](Dop853::last_step_size) before a restart.
    pub fn options_mut(&mut self) -> &mut Dop853Options {
        &mut self.options
    }

    /// Step magnitude proposed by the controller after the most recent accepted step
    /// (the value of [`Stats::last_h`] for a completed call); 0 before the first step.
    pub fn last_step_size(&self) -> f64 {
        self.last_h
    }

    /// Integrates `y' = f(t, y)` from `t0` to `t_end` (either direction), starting from
    /// and overwriting `y`.
    ///
    /// After every accepted step `observer` receives a [`DenseStep`] describing it; if
    /// it returns [`Control::Stop`] the integration ends there with `y` holding the
    /// state at [`DenseStep::t`]. On `Ok` without a stop, `y` is the state at `t_end`.
    /// If `t0 == t_end` nothing is evaluated and `Ok` with zero counters is returned.
    ///
    /// # Errors
    ///
    /// * [`IntegrateError::InvalidOptions`] for invalid options, `sys.dim()` or
    ///   `y.len()` different from [`dim`](Dop853::dim) (or zero), or non-finite times;
    /// * [`IntegrateError::NonFinite`], [`IntegrateError::StepSizeUnderflow`],
    ///   [`IntegrateError::TooManySteps`] as documented there. On error `y` holds the
    ///   state at the end of the last accepted step.
    pub fn integrate<S, F>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y: &mut [f64],
        t_end: f64,
        mut observer: F,
    ) -> Result<Stats, IntegrateError>
    where
        S: OdeSystem,
        F: FnMut(&DenseStep<'_>) -> Control,
    {
        let n = self.n;
        let opts = self.options;
        opts.validate()?;
        if n == 0 || sys.dim() != n || y.len() != n {
            return Err(IntegrateError::InvalidOptions {
                reason: format!(
                    "dimension mismatch: solver {n}, system {}, state {} (must be equal and > 0)",
                    sys.dim(),
                    y.len()
                ),
            });
        }
        if !(t0.is_finite() && t_end.is_finite()) {
            return Err(IntegrateError::InvalidOptions {
                reason: format!("t0 = {t0} and t_end = {t_end} must be finite"),
            });
        }
        let mut stats = Stats::default();
        if t0 == t_end {
            return Ok(stats);
        }
        if !all_finite(y) {
            return Err(IntegrateError::NonFinite { t: t0 });
        }

        let posneg = if t_end > t0 { 1.0 } else { -1.0 };
        let h_max = opts.h_max.unwrap_or((t_end - t0).abs());
        let expo1 = 1.0 / 8.0 - opts.beta * 0.2;
        let facc1 = 1.0 / opts.fac_min;
        let facc2 = 1.0 / opts.fac_max;

        sys.rhs(t0, y, &mut self.k[..n]);
        stats.n_rhs += 1;
        if !all_finite(&self.k[..n]) {
            return Err(IntegrateError::NonFinite { t: t0 });
        }
        let mut h = match (opts.fixed_step, opts.h_initial) {
            (Some(hf), _) => posneg * hf.abs(),
            (None, Some(h0)) => posneg * h0.abs().min(h_max),
            (None, None) => {
                stats.n_rhs += 1;
                let (f0, rest) = self.k.split_at_mut(n);
                initial_step(
                    sys,
                    t0,
                    y,
                    t_end,
                    posneg,
                    f0,
                    &mut rest[..n],
                    &mut self.y_stage,
                    h_max,
                    &opts,
                )
            }
        };

        let mut t = t0;
        let mut facold: f64 = 1e-4;
        let mut reject = false;
        loop {
            if stats.n_steps >= opts.max_steps {
                return Err(IntegrateError::TooManySteps {
                    t,
                    steps: stats.n_steps,
                });
            }
            if 0.1 * h.abs() <= t.abs() * UROUND || !h.is_finite() {
                return Err(IntegrateError::StepSizeUnderflow { t, h });
            }
            let h_wanted = h;
            let last = (t + 1.01 * h - t_end) * posneg > 0.0;
            if last {
                h = t_end - t;
            }
            stats.n_steps += 1;

            // Stages 2..=12 (k1 is the FSAL derivative of the previous step).
            for s in 1..FSAL {
                let (done, rest) = self.k.split_at_mut(s * n);
                stage_input(&mut self.y_stage, y, h, tableau::A[s], done, n);
                sys.rhs(t + tableau::C[s] * h, &self.y_stage, &mut rest[..n]);
            }
            stats.n_rhs += FSAL - 1;

            // New state y_new = y + h Σ b_i k_i and error estimate.
            combine(&mut self.y_new, &self.k, n, tableau::A[FSAL]);
            let err = if opts.fixed_step.is_some() {
                let mut finite = true;
                for (yn, &yi) in self.y_new.iter_mut().zip(y.iter()) {
                    *yn = yi + h * *yn;
                    finite &= yn.is_finite();
                }
                if finite {
                    0.0
                } else {
                    f64::NAN
                }
            } else {
                combine(&mut self.y_stage, &self.k, n, tableau::ER);
                error_norm(
                    &mut self.y_new,
                    &self.y_stage,
                    y,
                    &self.k,
                    h,
                    opts.rtol,
                    opts.atol,
                )
            };
            if !err.is_finite() {
                return Err(IntegrateError::NonFinite { t });
            }

            // Step-size proposal (Hairer's FAC11, Lund stabilisation, bounds).
            let fac11 = err.powf(expo1);
            let fac = facc2.max(facc1.min(fac11 / facold.powf(opts.beta) / opts.safety));
            let mut h_new = h / fac;

            if err <= 1.0 {
                // Accepted: FSAL derivative at the new point.
                facold = err.max(1e-4);
                stats.n_accepted += 1;
                let xph = t + h;
                {
                    let (_, rest) = self.k.split_at_mut(FSAL * n);
                    sys.rhs(xph, &self.y_new, &mut rest[..n]);
                }
                stats.n_rhs += 1;
                let t_new = if last { t_end } else { xph };

                if opts.fixed_step.is_some() {
                    h_new = h;
                } else {
                    if h_new.abs() > h_max {
                        h_new = posneg * h_max;
                    }
                    if reject {
                        h_new = posneg * h_new.abs().min(h.abs());
                    }
                }
                reject = false;
                self.last_h = if last {
                    h_new.abs().max(h_wanted.abs())
                } else {
                    h_new.abs()
                };

                let (control, extra_rhs) = {
                    let step = DenseStep {
                        t_old: t,
                        t: t_new,
                        h,
                        y_old: &*y,
                        y: &self.y_new,
                        lazy: RefCell::new(LazyDense {
                            sys: &mut *sys,
                            k: &mut self.k,
                            y_stage: &mut self.y_stage,
                            cont: &mut self.cont,
                            n,
                            extra_rhs: 0,
                            ready: false,
                        }),
                    };
                    let control = observer(&step);
                    let extra_rhs = step.lazy.borrow().extra_rhs;
                    (control, extra_rhs)
                };
                stats.n_rhs += extra_rhs;

                y.copy_from_slice(&self.y_new);
                self.k.copy_within(FSAL * n..(FSAL + 1) * n, 0);
                t = t_new;

                if control == Control::Stop || last {
                    stats.last_h = self.last_h;
                    if control == Control::Stop {
                        stats.stopped_at = Some(t);
                    }
                    return Ok(stats);
                }
            } else {
                // Rejected: shrink without the lower bound FAC2 and Lund term.
                h_new = h / facc1.min(fac11 / opts.safety);
                reject = true;
                stats.n_rejected += 1;
            }
            h = h_new;
        }
    }
}

/// One accepted step, passed to the observer of [`Dop853::integrate`].
///
/// Gives the step's end points and a continuous approximation of order 7 (Hairer's
/// `CONTD8`) valid on the closed interval between [`t_old`](DenseStep::t_old) and
/// [`t`](DenseStep::t). The three extra stages needed by the interpolant are evaluated
/// on the first call of [`eval`](DenseStep::eval) or
/// [`eval_component`](DenseStep::eval_component) at an interior point, so observers that
/// only look at the end points cost nothing extra. If the right-hand side returns
/// non-finite values at those stages the interpolated values are non-finite.
pub struct DenseStep<'a> {
    t_old: f64,
    t: f64,
    h: f64,
    y_old: &'a [f64],
    y: &'a [f64],
    lazy: RefCell<LazyDense<'a>>,
}

/// Work storage borrowed from the integrator for the lazily computed dense output.
struct LazyDense<'a> {
    sys: &'a mut dyn OdeSystem,
    k: &'a mut [f64],
    y_stage: &'a mut [f64],
    cont: &'a mut [f64],
    n: usize,
    extra_rhs: usize,
    ready: bool,
}

impl LazyDense<'_> {
    /// Evaluates stages 14–16 and the coefficients of the interpolant.
    fn prepare(&mut self, t_old: f64, h: f64, y_old: &[f64], y_new: &[f64]) {
        if self.ready {
            return;
        }
        let n = self.n;
        for s in FSAL + 1..N_STAGES {
            let (done, rest) = self.k.split_at_mut(s * n);
            stage_input(self.y_stage, y_old, h, tableau::A[s], done, n);
            self.sys
                .rhs(t_old + tableau::C[s] * h, self.y_stage, &mut rest[..n]);
        }
        self.extra_rhs += N_STAGES - FSAL - 1;

        let (rows03, rows47) = self.cont.split_at_mut(4 * n);
        for (r, row) in rows47.chunks_exact_mut(n).enumerate() {
            combine(row, self.k, n, &tableau::D[r]);
            for v in row.iter_mut() {
                *v *= h;
            }
        }
        let (c0, rest) = rows03.split_at_mut(n);
        let (c1, rest) = rest.split_at_mut(n);
        let (c2, c3) = rest.split_at_mut(n);
        let k1 = &self.k[..n];
        let k13 = &self.k[FSAL * n..(FSAL + 1) * n];
        for i in 0..n {
            let ydiff = y_new[i] - y_old[i];
            let bspl = h * k1[i] - ydiff;
            c0[i] = y_old[i];
            c1[i] = ydiff;
            c2[i] = bspl;
            c3[i] = ydiff - h * k13[i] - bspl;
        }
        self.ready = true;
    }
}

impl<'a> DenseStep<'a> {
    /// Start of the step.
    pub fn t_old(&self) -> f64 {
        self.t_old
    }

    /// End of the step (exactly `t_end` for the final step).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Signed step size used for the stages (`t - t_old` up to rounding).
    pub fn h(&self) -> f64 {
        self.h
    }

    /// State at [`t_old`](DenseStep::t_old).
    pub fn y_old(&self) -> &[f64] {
        self.y_old
    }

    /// State at [`t`](DenseStep::t), the end of the step.
    pub fn y(&self) -> &[f64] {
        self.y
    }

    /// Writes the dense-output approximation of the state at `t` into `out`.
    ///
    /// `t` should lie between [`t_old`](DenseStep::t_old) and [`t`](DenseStep::t);
    /// the polynomial is also defined outside, but is then an extrapolation of unknown
    /// accuracy. At the end points the stored states are returned exactly.
    ///
    /// # Panics
    ///
    /// If `out.len()` differs from the system dimension.
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        assert_eq!(out.len(), self.y.len(), "dense output buffer length");
        if let Some(end) = self.end_point(t) {
            out.copy_from_slice(end);
            return;
        }
        let (s, s1) = self.theta(t);
        let lazy = self.coefficients();
        for (i, o) in out.iter_mut().enumerate() {
            *o = contd8(&lazy.cont[..], lazy.n, i, s, s1);
        }
    }

    /// Dense-output approximation of component `i` at `t`; see [`eval`](DenseStep::eval).
    ///
    /// # Panics
    ///
    /// If `i` is not smaller than the system dimension.
    pub fn eval_component(&self, i: usize, t: f64) -> f64 {
        assert!(i < self.y.len(), "component {i} out of range");
        if let Some(end) = self.end_point(t) {
            return end[i];
        }
        let (s, s1) = self.theta(t);
        let lazy = self.coefficients();
        contd8(&lazy.cont[..], lazy.n, i, s, s1)
    }

    fn end_point(&self, t: f64) -> Option<&[f64]> {
        if t == self.t {
            Some(self.y)
        } else if t == self.t_old {
            Some(self.y_old)
        } else {
            None
        }
    }

    fn theta(&self, t: f64) -> (f64, f64) {
        let s = (t - self.t_old) / self.h;
        (s, 1.0 - s)
    }

    fn coefficients(&self) -> Ref<'_, LazyDense<'a>> {
        self.lazy
            .borrow_mut()
            .prepare(self.t_old, self.h, self.y_old, self.y);
        self.lazy.borrow()
    }
}

impl std::fmt::Debug for DenseStep<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DenseStep")
            .field("t_old", &self.t_old)
            .field("t", &self.t)
            .field("h", &self.h)
            .field("y_old", &self.y_old)
            .field("y", &self.y)
            .finish_non_exhaustive()
    }
}

/// Hairer's `CONTD8`: the interpolant at `s = (t - t_old)/h`, `s1 = 1 - s`.
#[inline]
fn contd8(cont: &[f64], n: usize, i: usize, s: f64, s1: f64) -> f64 {
    let c = |r: usize| cont[r * n + i];
    let conpar = c(4) + s * (c(5) + s1 * (c(6) + s * c(7)));
    c(0) + s * (c(1) + s1 * (c(2) + s * (c(3) + s1 * conpar)))
}

/// `out = Σ_j a_j k_j` over the sparse tableau row `row`, summed in stage order as in
/// the Fortran code.
#[inline]
fn combine(out: &mut [f64], k: &[f64], n: usize, row: &[(usize, f64)]) {
    let Some((&(j0, a0), rest)) = row.split_first() else {
        out.fill(0.0);
        return;
    };
    for (o, &kj) in out.iter_mut().zip(&k[j0 * n..(j0 + 1) * n]) {
        *o = a0 * kj;
    }
    for &(j, a) in rest {
        for (o, &kj) in out.iter_mut().zip(&k[j * n..(j + 1) * n]) {
            *o += a * kj;
        }
    }
}

/// Stage argument `out = y + h Σ_j a_j k_j`, rounded as in the Fortran code (which
/// writes the single-term stage 2 as `y + h*a21*k1`).
#[inline]
fn stage_input(out: &mut [f64], y: &[f64], h: f64, row: &[(usize, f64)], k: &[f64], n: usize) {
    if let [(j, a)] = *row {
        for ((o, &yi), &kj) in out.iter_mut().zip(y).zip(&k[j * n..(j + 1) * n]) {
            *o = yi + h * a * kj;
        }
        return;
    }
    combine(out, k, n, row);
    for (o, &yi) in out.iter_mut().zip(y) {
        *o = yi + h * *o;
    }
}

/// Hairer's combined error estimate. On entry `y_new` holds `Σ b_i k_i` and `err5`
/// holds `Σ er_i k_i`; on exit `y_new` holds the new state `y + h Σ b_i k_i`. Returns
/// the scaled error (accept if ≤ 1), NaN if the new state is not finite.
fn error_norm(
    y_new: &mut [f64],
    err5: &[f64],
    y: &[f64],
    k: &[f64],
    h: f64,
    rtol: f64,
    atol: f64,
) -> f64 {
    use tableau::{BHH1, BHH2, BHH3};
    let n = y.len();
    let (k1, k9, k12) = (&k[..n], &k[8 * n..9 * n], &k[11 * n..12 * n]);
    let mut sum5 = 0.0;
    let mut sum3 = 0.0;
    let mut finite = true;
    for i in 0..n {
        let bsum = y_new[i];
        let yn = y[i] + h * bsum;
        finite &= yn.is_finite();
        let sk = atol + rtol * y[i].abs().max(yn.abs());
        let e3 = (bsum - BHH1 * k1[i] - BHH2 * k9[i] - BHH3 * k12[i]) / sk;
        sum3 += e3 * e3;
        let e5 = err5[i] / sk;
        sum5 += e5 * e5;
        y_new[i] = yn;
    }
    if !finite {
        return f64::NAN;
    }
    let mut deno = sum5 + 0.01 * sum3;
    if deno <= 0.0 {
        deno = 1.0;
    }
    h.abs() * sum5 * (1.0 / (n as f64 * deno)).sqrt()
}

/// Hairer's `HINIT` for order 8: a first guess `0.01 ‖y‖/‖f‖`, refined with an
/// explicit Euler step such that `h⁸ max(‖f‖, ‖y''‖) = 0.01`, at most 100 times the
/// first guess. The norms are the (unnormalised) Euclidean norms of the Fortran code,
/// weighted by `atol + rtol |y_i|`. Unlike the Fortran code the first guess is also
/// limited to `|t_end - t|`, so the Euler probe stays in the interval (this matters
/// only when `h_max` exceeds the interval). Uses one evaluation of the right-hand side
/// (`f1`, `y1` are scratch). Returns the signed step.
#[allow(clippy::too_many_arguments)]
fn initial_step<S: OdeSystem>(
    sys: &mut S,
    t: f64,
    y: &[f64],
    t_end: f64,
    posneg: f64,
    f0: &[f64],
    f1: &mut [f64],
    y1: &mut [f64],
    h_max: f64,
    opts: &Dop853Options,
) -> f64 {
    let scale = |yi: f64| opts.atol + opts.rtol * yi.abs();
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for (&yi, &fi) in y.iter().zip(f0) {
        let sk = scale(yi);
        dnf += (fi / sk) * (fi / sk);
        dny += (yi / sk) * (yi / sk);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = posneg * h.min(h_max).min((t_end - t).abs());
    for ((o, &yi), &fi) in y1.iter_mut().zip(y).zip(f0) {
        *o = yi + h * fi;
    }
    sys.rhs(t + h, y1, f1);
    let mut der2 = 0.0;
    for ((&yi, &a), &b) in y.iter().zip(f1.iter()).zip(f0) {
        let d = (a - b) / scale(yi);
        der2 += d * d;
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        1e-6_f64.max(h.abs() * 1e-3)
    } else {
        (0.01 / der12).powf(1.0 / 8.0)
    };
    posneg * (100.0 * h.abs()).min(h1).min(h_max)
}

#[inline]
fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Coefficients of DOP853, transcribed from Hairer & Wanner's Fortran code (version of
/// October 11, 2009), which lists them to 30 significant digits. Stage indices are
/// 0-based: stage `s` is `k_{s+1}` of the Fortran code; rows of `A` list the nonzero
/// `(j, a_{s+1, j+1})` in increasing `j` (the Fortran summation order).
#[allow(clippy::excessive_precision)]
mod tableau {
    // Nodes.
    const C2: f64 = 0.526001519587677318785587544488e-01;
    const C3: f64 = 0.789002279381515978178381316732e-01;
    const C4: f64 = 0.118350341907227396726757197510e+00;
    const C5: f64 = 0.281649658092772603273242802490e+00;
    const C6: f64 = 0.333333333333333333333333333333e+00;
    const C7: f64 = 0.25e+00;
    const C8: f64 = 0.307692307692307692307692307692e+00;
    const C9: f64 = 0.651282051282051282051282051282e+00;
    const C10: f64 = 0.6e+00;
    const C11: f64 = 0.857142857142857142857142857142e+00;
    const C14: f64 = 0.1e+00;
    const C15: f64 = 0.2e+00;
    const C16: f64 = 0.777777777777777777777777777778e+00;

    /// Nodes `c_1..c_16`; `c_12 = c_13 = 1` (stage 13 is the FSAL stage at `t + h`).
    pub(super) const C: [f64; 16] = [
        0.0, C2, C3, C4, C5, C6, C7, C8, C9, C10, C11, 1.0, 1.0, C14, C15, C16,
    ];

    // Weights of the 8th-order solution.
    const B1: f64 = 5.42937341165687622380535766363e-2;
    const B6: f64 = 4.45031289275240888144113950566e0;
    const B7: f64 = 1.89151789931450038304281599044e0;
    const B8: f64 = -5.8012039600105847814672114227e0;
    const B9: f64 = 3.1116436695781989440891606237e-1;
    const B10: f64 = -1.52160949662516078556178806805e-1;
    const B11: f64 = 2.01365400804030348374776537501e-1;
    const B12: f64 = 4.47106157277725905176885569043e-2;

    /// Weights of the 3rd-order embedded formula (stages 1, 9, 12).
    pub(super) const BHH1: f64 = 0.244094488188976377952755905512e+00;
    pub(super) const BHH2: f64 = 0.733846688281611857341361741547e+00;
    pub(super) const BHH3: f64 = 0.220588235294117647058823529412e-01;

    // Differences between the 8th-order and the embedded 5th-order weights.
    const ER1: f64 = 0.1312004499419488073250102996e-01;
    const ER6: f64 = -0.1225156446376204440720569753e+01;
    const ER7: f64 = -0.4957589496572501915214079952e+00;
    const ER8: f64 = 0.1664377182454986536961530415e+01;
    const ER9: f64 = -0.3503288487499736816886487290e+00;
    const ER10: f64 = 0.3341791187130174790297318841e+00;
    const ER11: f64 = 0.8192320648511571246570742613e-01;
    const ER12: f64 = -0.2235530786388629525884427845e-01;

    /// `b_i - b̂_i` (8th minus 5th order weights), sparse.
    pub(super) const ER: &[(usize, f64)] = &[
        (0, ER1),
        (5, ER6),
        (6, ER7),
        (7, ER8),
        (8, ER9),
        (9, ER10),
        (10, ER11),
        (11, ER12),
    ];

    const A21: f64 = 5.26001519587677318785587544488e-2;
    const A31: f64 = 1.97250569845378994544595329183e-2;
    const A32: f64 = 5.91751709536136983633785987549e-2;
    const A41: f64 = 2.95875854768068491816892993775e-2;
    const A43: f64 = 8.87627564304205475450678981324e-2;
    const A51: f64 = 2.41365134159266685502369798665e-1;
    const A53: f64 = -8.84549479328286085344864962717e-1;
    const A54: f64 = 9.24834003261792003115737966543e-1;
    const A61: f64 = 3.7037037037037037037037037037e-2;
    const A64: f64 = 1.70828608729473871279604482173e-1;
    const A65: f64 = 1.25467687566822425016691814123e-1;
    const A71: f64 = 3.7109375e-2;
    const A74: f64 = 1.70252211019544039314978060272e-1;
    const A75: f64 = 6.02165389804559606850219397283e-2;
    const A76: f64 = -1.7578125e-2;
    const A81: f64 = 3.70920001185047927108779319836e-2;
    const A84: f64 = 1.70383925712239993810214054705e-1;
    const A85: f64 = 1.07262030446373284651809199168e-1;
    const A86: f64 = -1.53194377486244017527936158236e-2;
    const A87: f64 = 8.27378916381402288758473766002e-3;
    const A91: f64 = 6.24110958716075717114429577812e-1;
    const A94: f64 = -3.36089262944694129406857109825e0;
    const A95: f64 = -8.68219346841726006818189891453e-1;
    const A96: f64 = 2.75920996994467083049415600797e1;
    const A97: f64 = 2.01540675504778934086186788979e1;
    const A98: f64 = -4.34898841810699588477366255144e1;
    const A101: f64 = 4.77662536438264365890433908527e-1;
    const A104: f64 = -2.48811461997166764192642586468e0;
    const A105: f64 = -5.90290826836842996371446475743e-1;
    const A106: f64 = 2.12300514481811942347288949897e1;
    const A107: f64 = 1.52792336328824235832596922938e1;
    const A108: f64 = -3.32882109689848629194453265587e1;
    const A109: f64 = -2.03312017085086261358222928593e-2;
    const A111: f64 = -9.3714243008598732571704021658e-1;
    const A114: f64 = 5.18637242884406370830023853209e0;
    const A115: f64 = 1.09143734899672957818500254654e0;
    const A116: f64 = -8.14978701074692612513997267357e0;
    const A117: f64 = -1.85200656599969598641566180701e1;
    const A118: f64 = 2.27394870993505042818970056734e1;
    const A119: f64 = 2.49360555267965238987089396762e0;
    const A1110: f64 = -3.0467644718982195003823669022e0;
    const A121: f64 = 2.27331014751653820792359768449e0;
    const A124: f64 = -1.05344954667372501984066689879e1;
    const A125: f64 = -2.00087205822486249909675718444e0;
    const A126: f64 = -1.79589318631187989172765950534e1;
    const A127: f64 = 2.79488845294199600508499808837e1;
    const A128: f64 = -2.85899827713502369474065508674e0;
    const A129: f64 = -8.87285693353062954433549289258e0;
    const A1210: f64 = 1.23605671757943030647266201528e1;
    const A1211: f64 = 6.43392746015763530355970484046e-1;

    // Dense-output stages 14-16 (stage 13 = FSAL derivative).
    const A141: f64 = 5.61675022830479523392909219681e-2;
    const A147: f64 = 2.53500210216624811088794765333e-1;
    const A148: f64 = -2.46239037470802489917441475441e-1;
    const A149: f64 = -1.24191423263816360469010140626e-1;
    const A1410: f64 = 1.5329179827876569731206322685e-1;
    const A1411: f64 = 8.20105229563468988491666602057e-3;
    const A1412: f64 = 7.56789766054569976138603589584e-3;
    const A1413: f64 = -8.298e-3;
    const A151: f64 = 3.18346481635021405060768473261e-2;
    const A156: f64 = 2.83009096723667755288322961402e-2;
    const A157: f64 = 5.35419883074385676223797384372e-2;
    const A158: f64 = -5.49237485713909884646569340306e-2;
    const A1511: f64 = -1.08347328697249322858509316994e-4;
    const A1512: f64 = 3.82571090835658412954920192323e-4;
    const A1513: f64 = -3.40465008687404560802977114492e-4;
    const A1514: f64 = 1.41312443674632500278074618366e-1;
    const A161: f64 = -4.28896301583791923408573538692e-1;
    const A166: f64 = -4.69762141536116384314449447206e0;
    const A167: f64 = 7.68342119606259904184240953878e0;
    const A168: f64 = 4.06898981839711007970213554331e0;
    const A169: f64 = 3.56727187455281109270669543021e-1;
    const A1613: f64 = -1.39902416515901462129418009734e-3;
    const A1614: f64 = 2.9475147891527723389556272149e0;
    const A1615: f64 = -9.15095847217987001081870187138e0;

    /// Sparse rows of the stage matrix for stages 1..16; row 12 (the FSAL stage `k13`
    /// at `t + h`) holds the weights `b` of the 8th-order solution.
    pub(super) const A: [&[(usize, f64)]; 16] = [
        &[],
        &[(0, A21)],
        &[(0, A31), (1, A32)],
        &[(0, A41), (2, A43)],
        &[(0, A51), (2, A53), (3, A54)],
        &[(0, A61), (3, A64), (4, A65)],
        &[(0, A71), (3, A74), (4, A75), (5, A76)],
        &[(0, A81), (3, A84), (4, A85), (5, A86), (6, A87)],
        &[(0, A91), (3, A94), (4, A95), (5, A96), (6, A97), (7, A98)],
        &[
            (0, A101),
            (3, A104),
            (4, A105),
            (5, A106),
            (6, A107),
            (7, A108),
            (8, A109),
        ],
        &[
            (0, A111),
            (3, A114),
            (4, A115),
            (5, A116),
            (6, A117),
            (7, A118),
            (8, A119),
            (9, A1110),
        ],
        &[
            (0, A121),
            (3, A124),
            (4, A125),
            (5, A126),
            (6, A127),
            (7, A128),
            (8, A129),
            (9, A1210),
            (10, A1211),
        ],
        &[
            (0, B1),
            (5, B6),
            (6, B7),
            (7, B8),
            (8, B9),
            (9, B10),
            (10, B11),
            (11, B12),
        ],
        &[
            (0, A141),
            (6, A147),
            (7, A148),
            (8, A149),
            (9, A1410),
            (10, A1411),
            (11, A1412),
            (12, A1413),
        ],
        &[
            (0, A151),
            (5, A156),
            (6, A157),
            (7, A158),
            (10, A1511),
            (11, A1512),
            (12, A1513),
            (13, A1514),
        ],
        &[
            (0, A161),
            (5, A166),
            (6, A167),
            (7, A168),
            (8, A169),
            (12, A1613),
            (13, A1614),
            (14, A1615),
        ],
    ];

    const D41: f64 = -0.84289382761090128651353491142e+01;
    const D46: f64 = 0.56671495351937776962531783590e+00;
    const D47: f64 = -0.30689499459498916912797304727e+01;
    const D48: f64 = 0.23846676565120698287728149680e+01;
    const D49: f64 = 0.21170345824450282767155149946e+01;
    const D410: f64 = -0.87139158377797299206789907490e+00;
    const D411: f64 = 0.22404374302607882758541771650e+01;
    const D412: f64 = 0.63157877876946881815570249290e+00;
    const D413: f64 = -0.88990336451333310820698117400e-01;
    const D414: f64 = 0.18148505520854727256656404962e+02;
    const D415: f64 = -0.91946323924783554000451984436e+01;
    const D416: f64 = -0.44360363875948939664310572000e+01;
    const D51: f64 = 0.10427508642579134603413151009e+02;
    const D56: f64 = 0.24228349177525818288430175319e+03;
    const D57: f64 = 0.16520045171727028198505394887e+03;
    const D58: f64 = -0.37454675472269020279518312152e+03;
    const D59: f64 = -0.22113666853125306036270938578e+02;
    const D510: f64 = 0.77334326684722638389603898808e+01;
    const D511: f64 = -0.30674084731089398182061213626e+02;
    const D512: f64 = -0.93321305264302278729567221706e+01;
    const D513: f64 = 0.15697238121770843886131091075e+02;
    const D514: f64 = -0.31139403219565177677282850411e+02;
    const D515: f64 = -0.93529243588444783865713862664e+01;
    const D516: f64 = 0.35816841486394083752465898540e+02;
    const D61: f64 = 0.19985053242002433820987653617e+02;
    const D66: f64 = -0.38703730874935176555105901742e+03;
    const D67: f64 = -0.18917813819516756882830838328e+03;
    const D68: f64 = 0.52780815920542364900561016686e+03;
    const D69: f64 = -0.11573902539959630126141871134e+02;
    const D610: f64 = 0.68812326946963000169666922661e+01;
    const D611: f64 = -0.10006050966910838403183860980e+01;
    const D612: f64 = 0.77771377980534432092869265740e+00;
    const D613: f64 = -0.27782057523535084065932004339e+01;
    const D614: f64 = -0.60196695231264120758267380846e+02;
    const D615: f64 = 0.84320405506677161018159903784e+02;
    const D616: f64 = 0.11992291136182789328035130030e+02;
    const D71: f64 = -0.25693933462703749003312586129e+02;
    const D76: f64 = -0.15418974869023643374053993627e+03;
    const D77: f64 = -0.23152937917604549567536039109e+03;
    const D78: f64 = 0.35763911791061412378285349910e+03;
    const D79: f64 = 0.93405324183624310003907691704e+02;
    const D710: f64 = -0.37458323136451633156875139351e+02;
    const D711: f64 = 0.10409964950896230045147246184e+03;
    const D712: f64 = 0.29840293426660503123344363579e+02;
    const D713: f64 = -0.43533456590011143754432175058e+02;
    const D714: f64 = 0.96324553959188282948394950600e+02;
    const D715: f64 = -0.39177261675615439165231486172e+02;
    const D716: f64 = -0.14972683625798562581422125276e+03;

    /// Rows 4–7 of the dense-output coefficients: `CONT_r = h Σ_j d_{r,j} k_j`.
    pub(super) const D: [[(usize, f64); 12]; 4] = [
        [
            (0, D41),
            (5, D46),
            (6, D47),
            (7, D48),
            (8, D49),
            (9, D410),
            (10, D411),
            (11, D412),
            (12, D413),
            (13, D414),
            (14, D415),
            (15, D416),
        ],
        [
            (0, D51),
            (5, D56),
            (6, D57),
            (7, D58),
            (8, D59),
            (9, D510),
            (10, D511),
            (11, D512),
            (12, D513),
            (13, D514),
            (14, D515),
            (15, D516),
        ],
        [
            (0, D61),
            (5, D66),
            (6, D67),
            (7, D68),
            (8, D69),
            (9, D610),
            (10, D611),
            (11, D612),
            (12, D613),
            (13, D614),
            (14, D615),
            (15, D616),
        ],
        [
            (0, D71),
            (5, D76),
            (6, D77),
            (7, D78),
            (8, D79),
            (9, D710),
            (10, D711),
            (11, D712),
            (12, D713),
            (13, D714),
            (14, D715),
            (15, D716),
        ],
    ];
}

#[cfg(test)]
mod tests;
