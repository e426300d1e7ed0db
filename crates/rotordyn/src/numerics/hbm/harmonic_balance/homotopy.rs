//! A start where Newton from the linear response fails: continuation in the excitation
//! amplitude at fixed frequency.
//!
//! At a small fraction `ε₀` of the excitation the response is the linear one, which the
//! linearised guess gives exactly (up to `O(ε₀²)`); the branch `R(X, ε) = S X + F_nl(X) − ε P
//! = 0` is then continued by pseudo-arclength in `ε` up to `ε = 1`, through any folds in the
//! amplitude (the jump onto a resonant branch inside a hysteresis band). Which of several
//! coexisting solutions it arrives at is the one connected to the linear response.
//!
//! # References
//!
//! * E. L. Allgower, K. Georg, *Introduction to Numerical Continuation Methods*, SIAM 2003,
//!   ch. 1 (homotopy methods).
//! * M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019,
//!   ch. 4.5 (initial guesses, continuation in a forcing parameter).

use super::{HarmonicBalance, HbmError};
use crate::numerics::continuation::{
    trace, ContinuationOptions, ContinuationProblem, ObserverControl, StopReason,
};
use crate::numerics::hbm::forced::PeriodicallyForced;

/// `R(X, ε)` of a harmonic balance at fixed `Ω`, the parameter being the excitation
/// factor `ε`.
#[derive(Debug)]
pub struct AmplitudeHomotopy<'a, S: PeriodicallyForced> {
    hb: &'a mut HarmonicBalance<S>,
    omega: f64,
    jomega: Vec<f64>,
    forcing: Vec<f64>,
}

impl<'a, S: PeriodicallyForced> AmplitudeHomotopy<'a, S> {
    /// The homotopy of `hb` at the excitation frequency `omega`.
    pub fn new(hb: &'a mut HarmonicBalance<S>, omega: f64) -> Self {
        let m = hb.unknowns();
        let mut forcing = vec![0.0; m];
        hb.forcing_coefficients(omega, &mut forcing);
        Self {
            hb,
            omega,
            jomega: vec![0.0; m],
            forcing,
        }
    }
}

impl<S: PeriodicallyForced> ContinuationProblem for AmplitudeHomotopy<'_, S> {
    fn dim(&self) -> usize {
        self.hb.unknowns()
    }
    fn residual(&mut self, x: &[f64], lambda: f64, r: &mut [f64]) {
        self.hb.set_forcing_scale(lambda);
        self.hb.residual(x, self.omega, r);
    }
    fn jacobian(
        &mut self,
        x: &[f64],
        lambda: f64,
        r: &mut [f64],
        jx: &mut [f64],
        jlambda: &mut [f64],
    ) {
        self.hb.set_forcing_scale(lambda);
        self.hb
            .residual_and_jacobian(x, self.omega, r, jx, &mut self.jomega);
        for (j, p) in jlambda.iter_mut().zip(&self.forcing) {
            *j = -p;
        }
    }
}

/// Settings of [`solve_by_amplitude_homotopy`].
#[derive(Debug, Clone, PartialEq)]
pub struct HomotopyOptions {
    /// Starting fraction `ε₀` of the excitation.
    pub epsilon0: f64,
    /// Scale of the unknowns (lower bound of the solution-relative scale); empty = ones.
    pub x_scale: Vec<f64>,
    /// Newton tolerance on the (scaled) residual.
    pub newton_tol: f64,
    /// Largest number of continuation points.
    pub max_points: usize,
}

impl Default for HomotopyOptions {
    fn default() -> Self {
        Self {
            epsilon0: 1e-3,
            x_scale: Vec::new(),
            newton_tol: 1e-9,
            max_points: 2000,
        }
    }
}

/// Solves the harmonic balance of `hb` at `omega` by continuation in the excitation factor
/// from `ε₀` (linear response) to 1. Returns the solution and the number of continuation
/// points used. The forcing factor of `hb` is 1 again on return.
///
/// # Errors
///
/// [`HbmError::NotConverged`] if the homotopy does not reach `ε = 1` (its residual is that
/// of the last point, its iterations the points traced).
pub fn solve_by_amplitude_homotopy<S: PeriodicallyForced>(
    hb: &mut HarmonicBalance<S>,
    omega: f64,
    options: &HomotopyOptions,
) -> Result<(Vec<f64>, usize), HbmError> {
    let eps0 = options.epsilon0.clamp(1e-12, 0.5);
    hb.set_forcing_scale(eps0);
    let guess = hb.linearized_guess(omega);
    let result =
        guess.and_then(|x0| {
            let copts = ContinuationOptions {
                lambda_min: eps0,
                lambda_max: 1.0,
                ds_initial: 0.05,
                ds_min: 1e-7,
                ds_max: 0.2,
                max_points: options.max_points,
                newton_tol: options.newton_tol,
                x_scale: options.x_scale.clone(),
                lambda_scale: 1.0,
                scale_by_solution: true,
                max_relative_change: 0.3,
                detect_closure: false,
                locate_folds: false,
                ..Default::default()
            };
            let mut problem = AmplitudeHomotopy::new(hb, omega);
            let branch = trace(&mut problem, &x0, &copts, |_, _| ObserverControl::Continue)
                .map_err(|_| HbmError::NotConverged {
                    iterations: 0,
                    residual_norm: f64::NAN,
                })?;
            let n = branch.points.len();
            let last = branch.points.last().expect("a traced branch has its start");
            if branch.stop == StopReason::ReachedEnd && last.lambda == 1.0 {
                Ok((last.x.clone(), n))
            } else {
                Err(HbmError::NotConverged {
                    iterations: n,
                    residual_norm: last.residual_norm,
                })
            }
        });
    hb.set_forcing_scale(1.0);
    result
}
