//! Pseudo-arclength continuation of solution branches `R(x, λ) = 0`, `R: ℝ^m × ℝ → ℝ^m`.
//!
//! # Algorithm
//!
//! Work is done in scaled variables `ỹ = (x ./ x_scale, λ / λ_scale)`; arclength, tangents
//! and step sizes are measured there.
//!
//! * **Start**: Newton in `x` at the fixed `λ₀` ([`ContinuationOptions::lambda_start`], or
//!   `λ_min` for `direction = +1`, `λ_max` for `−1`); the initial tangent has its
//!   `λ`-component along `direction`.
//! * **Scaling**: `x_scale` and `lambda_scale` are fixed scales, or with
//!   [`ContinuationOptions::scale_by_solution`] lower bounds of a solution-relative scale
//!   `max(x_scale_j, ‖x‖₂)` re-evaluated at every step (the tangent is transformed with
//!   it), so that the step length is a relative change of the solution.
//! * **Predictor**: `ỹ_p = ỹ_i + Δs t_i` with the unit tangent `t_i`, the null vector of the
//!   scaled Jacobian `[R_x R_λ]`, obtained from the bordered system
//!   `[R_x R_λ; t_{i−1}ᵀ] t = e_{m+1}` and thereby oriented along the previous tangent.
//! * **Corrector**: Newton on the bordered system `R(ỹ) = 0`,
//!   `t_iᵀ (ỹ − ỹ_i) = Δs` (Keller's pseudo-arclength condition).
//! * **Step control**: after success `Δs ← Δs · clamp(target/iterations, ½, 2)` within
//!   `[ds_min, ds_max]`, and before the predictor `Δs` is cut so that the predicted
//!   relative change of `x` stays below `max_relative_change`; on failure (no convergence,
//!   Newton updates contracting by less than `max_contraction`, or the tangent turned by
//!   more than `max_turn_angle`) `Δs` is halved and the step retried; below `ds_min` the
//!   step fails with [`ContinuationError::StepTooSmall`].
//! * **Closure**: a step whose chord passes the first point again, in the direction the
//!   branch left it, ends the branch ([`StopReason::Closed`]): an isola or a loop.
//! * **Range ends**: a corrected point beyond `[λ_min, λ_max]` is replaced by a point solved
//!   at exactly the crossed bound (Newton at fixed `λ` from the interpolated guess); it is
//!   marked [`Point::at_end`] and the driver stops.
//! * **Folds** (limit points in `λ`): a sign change of the `λ`-component of the tangent
//!   between consecutive points. With [`ContinuationOptions::locate_folds`] the fold is
//!   located by the Illinois variant of regula falsi on that component as a function of the
//!   arclength (each trial point corrected on the arclength hyperplane), and stored in
//!   [`Point::fold`] of the point after it.
//! * **Branch points**: [`Point::det_sign`] is the sign of the determinant of the augmented
//!   (bordered) Jacobian `[R_x R_λ; tᵀ]`; it is continuous through folds and changes sign at
//!   simple branch points.
//!
//! The stepper ([`PseudoArclength`]) only takes steps; the driver ([`trace`]) owns
//! termination and reports a [`StopReason`].
//!
//! # References
//!
//! * E. L. Allgower, K. Georg, *Introduction to Numerical Continuation Methods*, SIAM 2003,
//!   ch. 2 (predictor–corrector), 6 (step length), 8 (branch points and orientation).
//! * R. Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer 2010,
//!   ch. 4 (pseudo-arclength, step control, fold location).
//! * M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019,
//!   ch. 4.5 (continuation of HB solutions).

mod arclength;
mod driver;
mod fixed;
mod options;
mod point;
#[cfg(test)]
mod tests;
pub mod workspace;

pub use arclength::PseudoArclength;
pub use driver::{trace, Branch, ObserverControl, StopReason};
pub use fixed::{linear_guess, solve_at};
pub use options::{ContinuationError, ContinuationOptions};
pub use point::{Fold, Point};

/// A parametrised nonlinear system `R(x, λ) = 0` with `m = dim()` unknowns `x`.
pub trait ContinuationProblem {
    /// Number of unknowns `m`, without the parameter.
    fn dim(&self) -> usize;
    /// Residual `R(x, λ)` (`m` entries) into `r`.
    fn residual(&mut self, x: &[f64], lambda: f64, r: &mut [f64]);
    /// Residual, `∂R/∂x` (dense, row-major `m × m`: `jx[i·m + j] = ∂R_i/∂x_j`) and `∂R/∂λ`.
    fn jacobian(
        &mut self,
        x: &[f64],
        lambda: f64,
        r: &mut [f64],
        jx: &mut [f64],
        jlambda: &mut [f64],
    );
}

impl<T: ContinuationProblem + ?Sized> ContinuationProblem for &mut T {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn residual(&mut self, x: &[f64], lambda: f64, r: &mut [f64]) {
        (**self).residual(x, lambda, r);
    }
    fn jacobian(
        &mut self,
        x: &[f64],
        lambda: f64,
        r: &mut [f64],
        jx: &mut [f64],
        jlambda: &mut [f64],
    ) {
        (**self).jacobian(x, lambda, r, jx, jlambda);
    }
}
