//! Solving a [`ContinuationProblem`] at one fixed parameter: Newton's method, and the one
//! Newton step from `x = 0` that gives the response of the problem linearised about `x = 0`
//! (a starting guess for either). Shared by the periodic and the quasi-periodic harmonic
//! balance, whose own error types add the parameter's name and value.

use super::ContinuationProblem;
use crate::numerics::linalg::{newton, DenseLu, NewtonFailure};

/// Newton's method on `R(x, λ) = 0` at the fixed `lambda`, from the guess `x` (overwritten by
/// the solution); converged when `‖R‖₂ ≤ tol` (in the problem's own scaling). Returns the
/// iterations used.
///
/// # Errors
///
/// [`NewtonFailure::NotConverged`] after `max_iter` iterations or on a non-finite residual,
/// [`NewtonFailure::Singular`] on a numerically singular `∂R/∂x`.
pub fn solve_at<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    x: &mut [f64],
    lambda: f64,
    tol: f64,
    max_iter: usize,
) -> Result<usize, NewtonFailure> {
    let mut jlambda = vec![0.0; problem.dim()];
    newton(x, tol, max_iter, |x, r, jx| {
        problem.jacobian(x, lambda, r, jx, &mut jlambda)
    })
}

/// One Newton step from `x = 0` at `lambda`: `x = −(∂R/∂x)⁻¹ R(0, λ)`, the exact solution
/// when `R` is affine in `x`. `None` when `∂R/∂x` at `x = 0` is numerically singular (for a
/// harmonic balance: at a resonance of the undamped linearisation).
pub fn linear_guess<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    lambda: f64,
) -> Option<Vec<f64>> {
    let m = problem.dim();
    let x = vec![0.0; m];
    let mut r = vec![0.0; m];
    let mut jx = vec![0.0; m * m];
    let mut jlambda = vec![0.0; m];
    problem.jacobian(&x, lambda, &mut r, &mut jx, &mut jlambda);
    if !DenseLu::new(&jx, m).solve_in_place(&mut r) {
        return None;
    }
    Some(r.iter().map(|v| -v).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `R(x, λ) = A x − λ (1, 0) + c·(x₀³, 0)`: affine for `c = 0`.
    struct Cubic {
        c: f64,
    }

    impl ContinuationProblem for Cubic {
        fn dim(&self) -> usize {
            2
        }
        fn residual(&mut self, x: &[f64], lambda: f64, r: &mut [f64]) {
            r[0] = 3.0 * x[0] + x[1] - lambda + self.c * x[0].powi(3);
            r[1] = x[0] + 2.0 * x[1];
        }
        fn jacobian(
            &mut self,
            x: &[f64],
            lambda: f64,
            r: &mut [f64],
            jx: &mut [f64],
            jlambda: &mut [f64],
        ) {
            self.residual(x, lambda, r);
            jx.copy_from_slice(&[3.0 + 3.0 * self.c * x[0] * x[0], 1.0, 1.0, 2.0]);
            jlambda.copy_from_slice(&[-1.0, 0.0]);
        }
    }

    #[test]
    fn the_linear_guess_solves_an_affine_problem() {
        // 3x + y = λ, x + 2y = 0 at λ = 5: x = 2, y = −1
        let x = linear_guess(&mut Cubic { c: 0.0 }, 5.0).unwrap();
        assert!(
            (x[0] - 2.0).abs() < 1e-14 && (x[1] + 1.0).abs() < 1e-14,
            "{x:?}"
        );
    }

    #[test]
    fn newton_at_a_fixed_parameter_solves_the_cubic() {
        let mut p = Cubic { c: 0.5 };
        let mut x = linear_guess(&mut p, 5.0).unwrap();
        let it = solve_at(&mut p, &mut x, 5.0, 1e-13, 20).unwrap();
        let mut r = [0.0; 2];
        p.residual(&x, 5.0, &mut r);
        assert!(it > 0 && r.iter().all(|v| v.abs() < 1e-13), "{it} {r:?}");
    }

    #[test]
    fn a_singular_jacobian_is_reported() {
        struct Flat;
        impl ContinuationProblem for Flat {
            fn dim(&self) -> usize {
                1
            }
            fn residual(&mut self, _: &[f64], lambda: f64, r: &mut [f64]) {
                r[0] = lambda;
            }
            fn jacobian(
                &mut self,
                x: &[f64],
                l: f64,
                r: &mut [f64],
                jx: &mut [f64],
                jl: &mut [f64],
            ) {
                self.residual(x, l, r);
                jx[0] = 0.0;
                jl[0] = 1.0;
            }
        }
        assert!(linear_guess(&mut Flat, 1.0).is_none());
        assert_eq!(
            solve_at(&mut Flat, &mut [0.0], 1.0, 1e-12, 5),
            Err(NewtonFailure::Singular)
        );
    }
}
