//! Newton's method with full steps on a dense residual, shared by the harmonic-balance engines.

use super::lu::DenseLu;
use super::vector::norm2;

/// Why [`newton`] stopped without a solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NewtonFailure {
    /// `max_iter` iterations without `|R| ≤ tol`, or a non-finite residual.
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// `|R|` (2-norm) at the end.
        residual_norm: f64,
    },
    /// The Jacobian could not be factorised.
    Singular,
}

/// Newton's method on `R(x) = 0` (`m` unknowns, `x` updated in place) with full steps, for
/// the harmonic-balance engines: `eval(x, r, j)` writes the residual and its row-major
/// Jacobian. Returns the iterations used once `|R|₂ ≤ tol`.
pub fn newton(
    x: &mut [f64],
    tol: f64,
    max_iter: usize,
    mut eval: impl FnMut(&[f64], &mut [f64], &mut [f64]),
) -> Result<usize, NewtonFailure> {
    let m = x.len();
    let mut r = vec![0.0; m];
    let mut jx = vec![0.0; m * m];
    for it in 0..=max_iter {
        eval(x, &mut r, &mut jx);
        let norm = norm2(&r);
        if norm <= tol {
            return Ok(it);
        }
        if it == max_iter || !norm.is_finite() {
            return Err(NewtonFailure::NotConverged {
                iterations: it,
                residual_norm: norm,
            });
        }
        if !DenseLu::new(&jx, m).solve_in_place(&mut r) {
            return Err(NewtonFailure::Singular);
        }
        x.iter_mut().zip(&r).for_each(|(xi, d)| *xi -= d);
    }
    unreachable!("the loop returns at it == max_iter")
}
