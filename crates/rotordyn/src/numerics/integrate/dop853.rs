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
mod tableau;

#[cfg(test)]
mod tests;
