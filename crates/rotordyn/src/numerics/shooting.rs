//! Periodic orbits by single shooting: Newton's method on the period map of a periodically
//! forced [`SecondOrderSystem`], with the variational equations integrated by the same DOP853.
//!
//! For `y = [q, q̇]` (`2n`) and a forcing period `T`, the period map from time `t0` is
//! `P(y₀) = φ(t0 + T; t0, y₀)`. A periodic orbit is a zero of `F(y₀) = P(y₀) − y₀`, whose
//! Jacobian is `Φ(T) − I`, with the fundamental matrix `Φ` of the variational equations
//!
//! ```text
//! Φ̇ = A(t) Φ,   A = [[0, I], [−M⁻¹ K(q, t), −M⁻¹ D]],   K = ∂f/∂q,   Φ(t0) = I,
//! ```
//!
//! integrated together with the state (`2n + 4n²` unknowns). At a solution `Φ(T)` is the
//! monodromy matrix: its eigenvalues are the Floquet multipliers, and the orbit is
//! asymptotically stable when all lie inside the unit circle.
//!
//! [`PeriodMap::solve`] is a Newton–chord iteration: the Jacobian is computed (one tangent
//! integration) at the first iterate and again only when the iteration contracts poorly;
//! the other iterations integrate the `2n` state alone. Each plain iteration returns the
//! *next* correction `δ = (Φ − I)⁻¹ F(y)` of the current iterate, which estimates the distance
//! of `y` from the orbit to first order; the caller's acceptance test sees it together with
//! the orbit just integrated (for its extremes), so an accepted orbit comes with an error
//! estimate of its own.
//!
//! # References
//!
//! * R. Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer 2010,
//!   ch. 7.1–7.3 (shooting, monodromy matrix).
//! * A. H. Nayfeh, B. Balachandran, *Applied Nonlinear Dynamics*, Wiley 1995, ch. 6.

use crate::numerics::integrate::second_order::Summation;
use crate::numerics::integrate::{
    Control, DenseStep, Dop853, Dop853Options, FirstOrderForm, IntegrateError,
};
use crate::numerics::linalg::DenseLu;
use crate::numerics::SecondOrderSystem;
use faer::{c64, Mat};

/// Settings of the shooting iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingOptions {
    /// Relative tolerance of DOP853.
    pub rtol: f64,
    /// Absolute tolerance of DOP853 (units of the state; the fundamental matrix uses
    /// `atol_tangent`).
    pub atol: f64,
    /// Relative tolerance of DOP853 in the iterations with the variational equations (they
    /// only supply Newton directions and the multipliers; the orbit is accepted on a plain
    /// iteration at `rtol`).
    pub rtol_tangent: f64,
    /// Absolute tolerance of DOP853 on the entries of `Φ`.
    pub atol_tangent: f64,
    /// Largest number of iterations (tangent and plain together).
    pub max_iterations: usize,
    /// A plain iteration whose correction shrinks by less than this factor triggers a new
    /// Jacobian.
    pub contraction: f64,
}

impl Default for ShootingOptions {
    fn default() -> Self {
        ShootingOptions {
            rtol: 1e-8,
            atol: 1e-12,
            rtol_tangent: 1e-6,
            atol_tangent: 1e-9,
            max_iterations: 12,
            contraction: 0.3,
        }
    }
}

/// Failures of the shooting iteration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum ShootingError {
    /// The time integration failed.
    #[error("integration failed in shooting iteration {iteration}: {source}")]
    Integration {
        /// Iteration (1-based).
        iteration: usize,
        /// What the integrator said.
        #[source]
        source: IntegrateError,
    },
    /// The observer of the orbit stopped the integration (for example a displacement bound).
    #[error("stopped by the observer in shooting iteration {iteration}")]
    Stopped {
        /// Iteration (1-based).
        iteration: usize,
    },
    /// `Φ(T) − I` is singular: a multiplier at 1 (a fold or a free phase).
    #[error("singular shooting Jacobian Φ(T) − I in iteration {iteration}")]
    Singular {
        /// Iteration (1-based).
        iteration: usize,
    },
    /// No accepted iterate within the iteration limit.
    #[error(
        "no convergence in {iterations} shooting iterations (last correction {correction:.3e})"
    )]
    NoConvergence {
        /// Iterations done.
        iterations: usize,
        /// Max-norm of the last correction.
        correction: f64,
    },
}

/// A periodic orbit found by [`PeriodMap::solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicOrbit {
    /// State `[q, q̇]` on the orbit at `t0`.
    pub y0: Vec<f64>,
    /// The estimated remaining correction of `y0` (`(Φ − I)⁻¹ F(y0)`, first order).
    pub correction: Vec<f64>,
    /// The fundamental matrix `Φ(T)` of the last tangent iteration (row-major `2n × 2n`),
    /// the monodromy matrix to first order in the last correction.
    pub monodromy: Vec<f64>,
    /// Eigenvalues of [`PeriodicOrbit::monodromy`], the Floquet multipliers.
    pub multipliers: Vec<c64>,
    /// Iterations done (tangent and plain).
    pub iterations: usize,
    /// Of which with the variational equations.
    pub tangent_iterations: usize,
}

impl PeriodicOrbit {
    /// The largest multiplier modulus.
    pub fn max_multiplier(&self) -> f64 {
        self.multipliers
            .iter()
            .map(|m| m.norm())
            .fold(0.0, f64::max)
    }
}

/// The period map of a second-order system, with and without its Jacobian; owns the
/// integrators and work storage, so repeated solves allocate little.
pub struct PeriodMap<S: SecondOrderSystem> {
    /// The state and variational equations (the shared first-order form, summed as
    /// [`Summation::Premultiplied`]).
    form: FirstOrderForm<S>,
    plain: Dop853,
    tangent: Dop853,
    work: Vec<f64>,
    last_h: Option<f64>,
}

impl<S: SecondOrderSystem> PeriodMap<S> {
    /// The period map of `system` with `options`' tolerances.
    pub fn new(system: S, options: &ShootingOptions) -> Self {
        let n = system.dim();
        let nn = 2 * n;
        let o = |rtol: f64, atol: f64| Dop853Options {
            rtol,
            atol,
            ..Default::default()
        };
        PeriodMap {
            form: FirstOrderForm::with_summation(system, Summation::Premultiplied),
            plain: Dop853::new(nn, o(options.rtol, options.atol)),
            tangent: Dop853::new(
                nn + nn * nn,
                o(options.rtol_tangent.max(options.rtol), options.atol_tangent),
            ),
            work: vec![0.0; nn + nn * nn],
            last_h: None,
        }
    }

    /// The system.
    pub fn system(&self) -> &S {
        self.form.system()
    }

    /// The system, mutably; call [`PeriodMap::refresh`] after changing `M` or `D`.
    pub fn system_mut(&mut self) -> &mut S {
        self.form.system_mut()
    }

    /// Recomputes `M⁻¹` and `M⁻¹D`.
    pub fn refresh(&mut self) {
        self.form.refresh();
    }

    /// Right-hand-side evaluations so far (state and tangent alike).
    pub fn evaluations(&self) -> usize {
        self.form.force_evaluations
    }

    /// Sets the first trial step of the next integration (s).
    pub fn set_step_hint(&mut self, h: Option<f64>) {
        self.last_h = h;
    }

    /// The step the integrator last proposed (s).
    pub fn step_hint(&self) -> Option<f64> {
        self.last_h
    }

    /// Integrates the state `y` (`2n`) from `t0` to `t0 + duration` in place, calling
    /// `observer` on every accepted step.
    pub fn flow(
        &mut self,
        t0: f64,
        duration: f64,
        y: &mut [f64],
        observer: impl FnMut(&DenseStep<'_>) -> Control,
    ) -> Result<bool, IntegrateError> {
        self.form.set_variational(false);
        self.plain.options_mut().h_initial = self.last_h;
        let stats = self
            .plain
            .integrate(&mut self.form, t0, y, t0 + duration, observer)?;
        if stats.last_h > 0.0 {
            self.last_h = Some(stats.last_h);
        }
        Ok(stats.stopped_at.is_none())
    }

    /// `P(y0)` into `y_end` and `Φ(T)` into `phi` (row-major `2n × 2n`).
    pub fn flow_with_tangent(
        &mut self,
        t0: f64,
        period: f64,
        y0: &[f64],
        y_end: &mut [f64],
        phi: &mut [f64],
        mut observer: impl FnMut(&[f64]) -> Control,
    ) -> Result<bool, IntegrateError> {
        let nn = y0.len();
        self.form.set_variational(true);
        self.work.fill(0.0);
        self.work[..nn].copy_from_slice(y0);
        for i in 0..nn {
            self.work[nn + i * nn + i] = 1.0;
        }
        self.tangent.options_mut().h_initial = self.last_h;
        let stats = self
            .tangent
            .integrate(&mut self.form, t0, &mut self.work, t0 + period, |s| {
                observer(&s.y()[..nn])
            });
        self.form.set_variational(false);
        let stats = stats?;
        y_end.copy_from_slice(&self.work[..nn]);
        phi.copy_from_slice(&self.work[nn..]);
        Ok(stats.stopped_at.is_none())
    }

    /// Newton–chord iteration for the orbit of period `period` through time `t0`, from
    /// `guess` (`[q, q̇]`). `chord` optionally supplies a Jacobian `Φ` (row-major) to start
    /// with (for example that of a nearby orbit), saving the first tangent integration.
    ///
    /// After each plain iteration `accept(y, δ, orbit_ok)` decides: `y` is the iterate whose
    /// orbit was just integrated (the observer `on_step` saw its steps), `δ` the estimated
    /// correction of `y`. `on_step` returns [`Control::Stop`] to abandon an iterate (for
    /// example beyond a displacement bound); `begin` is called before each plain iteration
    /// (to reset what `on_step` accumulates).
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        t0: f64,
        period: f64,
        guess: &[f64],
        chord: Option<&[f64]>,
        options: &ShootingOptions,
        mut begin: impl FnMut(&[f64]),
        mut on_step: impl FnMut(&DenseStep<'_>) -> Control,
        mut accept: impl FnMut(&[f64], &[f64]) -> bool,
    ) -> Result<PeriodicOrbit, ShootingError> {
        let nn = guess.len();
        let mut y = guess.to_vec();
        let mut y_end = vec![0.0; nn];
        let mut phi = vec![0.0; nn * nn];
        let mut lu: Option<DenseLu> = None;
        let mut have_phi = false;
        if let Some(c) = chord {
            phi.copy_from_slice(c);
            lu = Some(jacobian_lu(&phi, nn));
            have_phi = true;
        }
        let mut need_tangent = lu.is_none();
        let mut previous: Option<f64> = None;
        let mut tangent_iterations = 0;
        let mut last = f64::INFINITY;
        let mut delta = vec![0.0; nn];
        for iteration in 1..=options.max_iterations {
            let tangent = need_tangent;
            let completed = if tangent {
                tangent_iterations += 1;
                self.flow_with_tangent(t0, period, &y, &mut y_end, &mut phi, |_| Control::Continue)
                    .map_err(|source| ShootingError::Integration { iteration, source })?
            } else {
                y_end.copy_from_slice(&y);
                begin(&y);
                self.flow(t0, period, &mut y_end, &mut on_step)
                    .map_err(|source| ShootingError::Integration { iteration, source })?
            };
            if !completed {
                return Err(ShootingError::Stopped { iteration });
            }
            if tangent {
                lu = Some(jacobian_lu(&phi, nn));
                have_phi = true;
            }
            let factor = lu.as_ref().expect("a Jacobian before the first solve");
            if factor.det_sign() == 0.0 {
                return Err(ShootingError::Singular { iteration });
            }
            for i in 0..nn {
                delta[i] = y_end[i] - y[i];
            }
            if !factor.solve_in_place(&mut delta) || delta.iter().any(|d| !d.is_finite()) {
                return Err(ShootingError::Singular { iteration });
            }
            let size = delta.iter().map(|d| d.abs()).fold(0.0, f64::max);
            last = size;
            if !tangent && accept(&y, &delta) {
                debug_assert!(have_phi);
                let multipliers = Mat::<f64>::from_fn(nn, nn, |i, j| phi[i * nn + j])
                    .eigenvalues()
                    .unwrap_or_default();
                return Ok(PeriodicOrbit {
                    y0: y,
                    correction: delta,
                    monodromy: phi,
                    multipliers,
                    iterations: iteration,
                    tangent_iterations,
                });
            }
            need_tangent = !tangent && previous.is_some_and(|p| size > options.contraction * p);
            previous = Some(size);
            for i in 0..nn {
                y[i] -= delta[i];
            }
        }
        Err(ShootingError::NoConvergence {
            iterations: options.max_iterations,
            correction: last,
        })
    }
}

/// LU of `Φ − I`.
fn jacobian_lu(phi: &[f64], nn: usize) -> DenseLu {
    let mut j = phi.to_vec();
    for i in 0..nn {
        j[i * nn + i] -= 1.0;
    }
    DenseLu::new(&j, nn)
}
