//! Periodic harmonic balance (HBM) with the AFT scheme for
//! `M q̈ + D q̇ + f(q, t) = p(t)` driven at the excitation frequency `Ω`.
//!
//! # Conventions
//!
//! * The response is sought with the fundamental frequency `ω = Ω/ν` (`ν ≥ 1` the
//!   sub-harmonic factor, period `T = 2πν/Ω`) as the truncated Fourier series of
//!   [`crate::numerics::hbm::aft`] in the phase `τ = ωt ∈ [0, 2π)`:
//!   `q(τ) = Q0 + Σ_{k=1..H} (Qck cos kτ + Qsk sin kτ)`, unknowns
//!   `X = [Q0 (n), Qc1 (n), Qs1 (n), …, QcH (n), QsH (n)]` (length `n(2H+1)`, in the units
//!   of `q`). Phase `τ = 0` is time `t = 0`.
//! * The system is evaluated at the absolute times `t_j = τ_j/ω` of the `N` AFT samples, after
//!   [`PeriodicallyForced::set_frequency`]`(Ω)`; `M` and `D` are re-queried after every
//!   frequency change.
//! * Residual (units of force, divided by the optional [`residual scale`](HarmonicBalance::set_residual_scale)):
//!   `R(X, Ω) = S(Ω) X + F_nl(X) − P`, where `S` is block diagonal with the blocks
//!   `[[−(kω)² M, kω D], [−kω D, −(kω)² M]]` acting on `(Qck, Qsk)` (zero for the mean),
//!   `F_nl` the AFT coefficients of `f(q(τ_j), t_j)` and `P` those of `p(t_j)`.
//! * Jacobians are dense and **row-major**: `jx[r·m + c] = ∂R_r/∂X_c` with
//!   `m = n(2H+1)`. `∂F_nl/∂X` is assembled analytically from the tangent stiffness
//!   `∂f/∂q` at the samples ([`Aft::product_matrix`]), without finite differences.
//! * `∂R/∂Ω`: with [`FrequencyDerivative::PhaseOnly`] (default) `f` and `p` are assumed to
//!   depend on `t` only through the phase `Ωt` and `M`, `D`, the excitation amplitudes not
//!   on `Ω`, so `F_nl` and `P` do not depend on `Ω` at fixed `X` and
//!   `∂R/∂Ω = S'(Ω) X` analytically. Systems with `Ω`-dependent `D` (gyroscopic), `M` or
//!   amplitudes (unbalance `∝ Ω²`) must select [`FrequencyDerivative::CentralDifference`],
//!   which differentiates the complete residual numerically in `Ω` (two extra residuals).
//!
//! # References
//!
//! * M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019,
//!   ch. 2 (HB, AFT) and 4 (analytic gradients, scaling).
//! * T. M. Cameron, J. H. Griffin, *An alternating frequency/time domain method for
//!   calculating the steady-state response of nonlinear dynamic systems*, J. Appl. Mech. 56
//!   (1989) 149–154.

use std::f64::consts::PI;

mod homotopy;
mod response;

pub use homotopy::{solve_by_amplitude_homotopy, AmplitudeHomotopy, HomotopyOptions};

use crate::numerics::hbm::aft::{cos_index, sin_index, Aft};
use crate::numerics::hbm::forced::PeriodicallyForced;
use crate::numerics::linalg::NewtonFailure;

/// How [`HarmonicBalance::residual_and_jacobian`] computes `∂R/∂Ω`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrequencyDerivative {
    /// Analytic `S'(Ω) X`; valid if `M`, `D`, `f` and `p` depend on `Ω` only through the
    /// excitation phase `Ωt` (see the module documentation).
    PhaseOnly,
    /// Central difference of the whole residual with the step `relative_step · |Ω|`; valid
    /// for any smooth `Ω` dependence (gyroscopic `D(Ω)`, unbalance amplitudes).
    CentralDifference {
        /// Step relative to `|Ω|`, e.g. `1e-6`.
        relative_step: f64,
    },
}

/// Errors of the fixed-frequency Newton solver [`HarmonicBalance::solve`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HbmError {
    /// Newton did not reach the tolerance.
    #[error("harmonic balance Newton did not converge in {iterations} iterations (|R| = {residual_norm:e})")]
    NotConverged {
        /// Iterations performed.
        iterations: usize,
        /// Residual norm reached.
        residual_norm: f64,
    },
    /// The Jacobian was numerically singular.
    #[error("singular harmonic balance Jacobian at Ω = {omega}")]
    SingularJacobian {
        /// Excitation frequency.
        omega: f64,
    },
}

/// Harmonic balance of a [`PeriodicallyForced`] system with `H` harmonics.
#[derive(Debug, Clone)]
pub struct HarmonicBalance<S: PeriodicallyForced> {
    system: S,
    n: usize,
    h: usize,
    nu: usize,
    aft: Aft,
    residual_scale: f64,
    forcing_scale: f64,
    frequency_derivative: FrequencyDerivative,
    cached_omega: Option<f64>,
    /// The mass matrix `M` (row-major `n × n`) at the cached frequency.
    mass: Vec<f64>,
    /// The whole velocity matrix `D` of `M q̈ + D q̇ + f = p` (row-major `n × n`): damping
    /// plus the gyroscopic terms `Ω G`, from [`crate::numerics::SecondOrderSystem::velocity_matrix`] at the
    /// cached frequency.
    velocity_matrix: Vec<f64>,
    forcing: Vec<f64>,
    q_samples: Vec<f64>,
    f_samples: Vec<f64>,
    k_samples: Vec<f64>,
    g_column: Vec<f64>,
    g_block: Vec<f64>,
    r_work: Vec<f64>,
    f_coeff: Vec<f64>,
}

impl<S: PeriodicallyForced> HarmonicBalance<S> {
    /// HBM with `harmonics` harmonics and `N = fft_friendly_even(oversampling·(2H+1))` AFT
    /// samples (see [`Aft::with_oversampling`]; 2 is exact for cubic nonlinearities).
    pub fn new(system: S, harmonics: usize, oversampling: usize) -> Self {
        let aft = Aft::with_oversampling(harmonics, oversampling);
        Self::from_aft(system, aft)
    }

    /// HBM with exactly `samples ≥ 2H + 1` AFT samples per period.
    pub fn with_samples(system: S, harmonics: usize, samples: usize) -> Self {
        Self::from_aft(system, Aft::new(harmonics, samples))
    }

    fn from_aft(system: S, aft: Aft) -> Self {
        let n = system.dim();
        let h = aft.harmonics();
        let ns = aft.samples();
        let m = n * (2 * h + 1);
        Self {
            system,
            n,
            h,
            nu: 1,
            residual_scale: 1.0,
            forcing_scale: 1.0,
            frequency_derivative: FrequencyDerivative::PhaseOnly,
            cached_omega: None,
            mass: vec![0.0; n * n],
            velocity_matrix: vec![0.0; n * n],
            forcing: vec![0.0; m],
            q_samples: vec![0.0; ns * n],
            f_samples: vec![0.0; ns * n],
            k_samples: vec![0.0; ns * n * n],
            g_column: vec![0.0; ns],
            g_block: vec![0.0; (2 * h + 1) * (2 * h + 1)],
            r_work: vec![0.0; m],
            f_coeff: vec![0.0; m],
            aft,
        }
    }

    /// Sets the sub-harmonic factor `ν ≥ 1`: the response has period `2πν/Ω`.
    pub fn with_subharmonic(mut self, nu: usize) -> Self {
        assert!(nu >= 1, "sub-harmonic factor must be at least 1");
        self.nu = nu;
        self.cached_omega = None;
        self
    }

    /// Divides residual and Jacobians by `scale > 0` (a typical force magnitude), so that
    /// tolerances can be given relative to it.
    pub fn set_residual_scale(&mut self, scale: f64) {
        assert!(
            scale > 0.0 && scale.is_finite(),
            "residual scale must be > 0"
        );
        self.residual_scale = scale;
    }

    /// The residual scale (1 unless set).
    pub fn residual_scale(&self) -> f64 {
        self.residual_scale
    }

    /// Multiplies the excitation `p(t)` by `ε` (default 1): the residual becomes
    /// `S X + F_nl(X) − ε P`. A homotopy in `ε` from the linear response at small `ε`
    /// reaches solutions Newton cannot find from the linear guess
    /// ([`solve_by_amplitude_homotopy`]).
    pub fn set_forcing_scale(&mut self, epsilon: f64) {
        assert!(epsilon.is_finite(), "forcing scale must be finite");
        self.forcing_scale = epsilon;
    }

    /// The excitation factor `ε` (1 unless set).
    pub fn forcing_scale(&self) -> f64 {
        self.forcing_scale
    }

    /// The Fourier coefficients `P` of the unscaled excitation at `Ω`, divided by the
    /// residual scale: `∂R/∂ε = −P`.
    pub fn forcing_coefficients(&mut self, omega: f64, out: &mut [f64]) {
        self.update_frequency(omega);
        let s = 1.0 / self.residual_scale;
        for (o, p) in out.iter_mut().zip(&self.forcing) {
            *o = p * s;
        }
    }

    /// Chooses how `∂R/∂Ω` is computed.
    pub fn set_frequency_derivative(&mut self, mode: FrequencyDerivative) {
        self.frequency_derivative = mode;
    }

    /// Number of coordinates `n`.
    pub fn coordinates(&self) -> usize {
        self.n
    }

    /// Number of harmonics `H`.
    pub fn harmonics(&self) -> usize {
        self.h
    }

    /// Sub-harmonic factor `ν`.
    pub fn subharmonic(&self) -> usize {
        self.nu
    }

    /// AFT samples per period `N`.
    pub fn samples(&self) -> usize {
        self.aft.samples()
    }

    /// Number of unknowns `n(2H+1)`.
    pub fn unknowns(&self) -> usize {
        self.n * (2 * self.h + 1)
    }

    /// Fundamental response frequency `ω = Ω/ν` (rad per unit time).
    pub fn base_frequency(&self, omega: f64) -> f64 {
        omega / self.nu as f64
    }

    /// Response period `T = 2πν/Ω`.
    pub fn period(&self, omega: f64) -> f64 {
        2.0 * PI / self.base_frequency(omega)
    }

    /// The wrapped system.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// The wrapped system, mutably. Changing its parameters invalidates the cached `M`, `D`,
    /// `P`; they are refreshed on the next evaluation.
    pub fn system_mut(&mut self) -> &mut S {
        self.cached_omega = None;
        &mut self.system
    }

    /// Unwraps the system.
    pub fn into_system(self) -> S {
        self.system
    }

    /// `M` and the velocity matrix `D` (damping plus gyroscopic terms, row-major) at `Ω`, after
    /// setting the system's frequency.
    pub fn linear_matrices(&mut self, omega: f64) -> (&[f64], &[f64]) {
        self.update_frequency(omega);
        (&self.mass, &self.velocity_matrix)
    }

    fn update_frequency(&mut self, omega: f64) {
        if self.cached_omega == Some(omega) {
            return;
        }
        self.system.set_frequency(omega);
        self.system.mass(&mut self.mass);
        self.system.velocity_matrix(&mut self.velocity_matrix);
        let n = self.n;
        let w = self.base_frequency(omega);
        for j in 0..self.aft.samples() {
            let t = self.aft.phase(j) / w;
            self.system
                .excitation(t, &mut self.f_samples[j * n..(j + 1) * n]);
        }
        self.aft
            .to_frequency_multi(n, &self.f_samples, &mut self.forcing);
        self.cached_omega = Some(omega);
    }

    /// Adds `S(Ω) x` to `r`, or `S'(Ω) x` if `derivative`.
    fn add_linear(&self, x: &[f64], omega: f64, derivative: bool, r: &mut [f64]) {
        let n = self.n;
        let nu = self.nu as f64;
        for k in 1..=self.h {
            let wk = k as f64 * omega / nu;
            let (a, b) = if derivative {
                // d/dΩ of −(kΩ/ν)² and kΩ/ν.
                (-2.0 * wk * k as f64 / nu, k as f64 / nu)
            } else {
                (-wk * wk, wk)
            };
            let (c0, s0) = (cos_index(k) * n, sin_index(k) * n);
            for i in 0..n {
                let mut rc = 0.0;
                let mut rs = 0.0;
                for j in 0..n {
                    let (mij, dij) = (self.mass[i * n + j], self.velocity_matrix[i * n + j]);
                    let (xc, xs) = (x[c0 + j], x[s0 + j]);
                    rc += a * mij * xc + b * dij * xs;
                    rs += a * mij * xs - b * dij * xc;
                }
                r[c0 + i] += rc;
                r[s0 + i] += rs;
            }
        }
    }

    fn check_len(&self, x: &[f64], r: &[f64]) {
        let m = self.unknowns();
        assert_eq!(x.len(), m, "HBM: x must have n(2H+1) = {m} entries");
        assert_eq!(r.len(), m, "HBM: r must have n(2H+1) = {m} entries");
    }

    /// Unscaled residual into `r`; leaves the samples `q(τ_j)` in `q_samples`.
    fn raw_residual(&mut self, x: &[f64], omega: f64, r: &mut [f64], stiffness: bool) {
        self.update_frequency(omega);
        let n = self.n;
        let w = self.base_frequency(omega);
        r.fill(0.0);
        self.add_linear(x, omega, false, r);
        self.aft.to_time_multi(n, x, &mut self.q_samples);
        for j in 0..self.aft.samples() {
            let t = self.aft.phase(j) / w;
            let q = &self.q_samples[j * n..(j + 1) * n];
            let f = &mut self.f_samples[j * n..(j + 1) * n];
            if stiffness {
                let k = &mut self.k_samples[j * n * n..(j + 1) * n * n];
                self.system.restoring_force_and_stiffness(t, q, f, k);
            } else {
                self.system.restoring_force(t, q, f);
            }
        }
        self.aft
            .to_frequency_multi(n, &self.f_samples, &mut self.f_coeff);
        let eps = self.forcing_scale;
        for ((ri, fi), pi) in r.iter_mut().zip(&self.f_coeff).zip(&self.forcing) {
            *ri += fi - eps * pi;
        }
    }

    /// The residual `R(X, Ω)` (divided by the residual scale) into `r`.
    pub fn residual(&mut self, x: &[f64], omega: f64, r: &mut [f64]) {
        self.check_len(x, r);
        self.raw_residual(x, omega, r, false);
        let s = 1.0 / self.residual_scale;
        r.iter_mut().for_each(|v| *v *= s);
    }

    /// The residual, its Jacobian `∂R/∂X` (dense, row-major, `m²` entries) and `∂R/∂Ω`
    /// (`m` entries), all divided by the residual scale.
    pub fn residual_and_jacobian(
        &mut self,
        x: &[f64],
        omega: f64,
        r: &mut [f64],
        jx: &mut [f64],
        jomega: &mut [f64],
    ) {
        self.check_len(x, r);
        let m = self.unknowns();
        assert_eq!(jx.len(), m * m, "HBM: jx must have m² entries");
        assert_eq!(jomega.len(), m, "HBM: jomega must have m entries");
        self.raw_residual(x, omega, r, true);
        let n = self.n;
        let nc = 2 * self.h + 1;
        let ns = self.aft.samples();
        // Nonlinear part: coordinate block (i, c) of ∂F_nl/∂X is the Galerkin matrix of
        // multiplication by ∂f_i/∂q_c(τ).
        jx.fill(0.0);
        for i in 0..n {
            for c in 0..n {
                for j in 0..ns {
                    self.g_column[j] = self.k_samples[j * n * n + i * n + c];
                }
                // a constant entry (linear or uncoupled terms) multiplies every coefficient
                let g0 = self.g_column[0];
                if self.g_column.iter().all(|g| *g == g0) {
                    if g0 != 0.0 {
                        for a in 0..nc {
                            jx[(a * n + i) * m + a * n + c] = g0;
                        }
                    }
                    continue;
                }
                self.aft.product_matrix(&self.g_column, &mut self.g_block);
                for a in 0..nc {
                    let row = (a * n + i) * m;
                    for b in 0..nc {
                        jx[row + b * n + c] = self.g_block[a * nc + b];
                    }
                }
            }
        }
        // Linear part.
        let nu = self.nu as f64;
        for k in 1..=self.h {
            let wk = k as f64 * omega / nu;
            let (c0, s0) = (cos_index(k) * n, sin_index(k) * n);
            for i in 0..n {
                for j in 0..n {
                    let (mij, dij) = (self.mass[i * n + j], self.velocity_matrix[i * n + j]);
                    jx[(c0 + i) * m + c0 + j] -= wk * wk * mij;
                    jx[(c0 + i) * m + s0 + j] += wk * dij;
                    jx[(s0 + i) * m + c0 + j] -= wk * dij;
                    jx[(s0 + i) * m + s0 + j] -= wk * wk * mij;
                }
            }
        }
        match self.frequency_derivative {
            FrequencyDerivative::PhaseOnly => {
                jomega.fill(0.0);
                self.add_linear(x, omega, true, jomega);
            }
            FrequencyDerivative::CentralDifference { relative_step } => {
                let dw = relative_step * omega.abs().max(f64::MIN_POSITIVE.sqrt());
                let mut plus = std::mem::take(&mut self.r_work);
                self.raw_residual(x, omega + dw, &mut plus, false);
                self.raw_residual(x, omega - dw, jomega, false);
                for (d, p) in jomega.iter_mut().zip(&plus) {
                    *d = (p - *d) / (2.0 * dw);
                }
                self.r_work = plus;
                self.update_frequency(omega);
            }
        }
        let s = 1.0 / self.residual_scale;
        r.iter_mut().for_each(|v| *v *= s);
        jx.iter_mut().for_each(|v| *v *= s);
        jomega.iter_mut().for_each(|v| *v *= s);
    }

    /// Newton's method at fixed `Ω` from the guess `x` (overwritten by the solution).
    /// Converged when the (scaled) residual norm is `≤ tol`. Returns the iterations used.
    ///
    /// # Errors
    ///
    /// [`HbmError::NotConverged`] after `max_iter` iterations, [`HbmError::SingularJacobian`].
    pub fn solve(
        &mut self,
        x: &mut [f64],
        omega: f64,
        tol: f64,
        max_iter: usize,
    ) -> Result<usize, HbmError> {
        crate::numerics::continuation::solve_at(self, x, omega, tol, max_iter).map_err(
            |f| match f {
                NewtonFailure::NotConverged {
                    iterations,
                    residual_norm,
                } => HbmError::NotConverged {
                    iterations,
                    residual_norm,
                },
                NewtonFailure::Singular => HbmError::SingularJacobian { omega },
            },
        )
    }

    /// One Newton step from `X = 0`: the response of the system linearised about `q = 0`
    /// (a starting guess for [`solve`](Self::solve) or continuation).
    ///
    /// # Errors
    ///
    /// [`HbmError::SingularJacobian`] at a resonance of the undamped linearisation.
    pub fn linearized_guess(&mut self, omega: f64) -> Result<Vec<f64>, HbmError> {
        crate::numerics::continuation::linear_guess(self, omega)
            .ok_or(HbmError::SingularJacobian { omega })
    }
}

impl<S: PeriodicallyForced> crate::numerics::continuation::ContinuationProblem
    for HarmonicBalance<S>
{
    fn dim(&self) -> usize {
        self.unknowns()
    }

    fn residual(&mut self, x: &[f64], lambda: f64, r: &mut [f64]) {
        HarmonicBalance::residual(self, x, lambda, r);
    }

    fn jacobian(
        &mut self,
        x: &[f64],
        lambda: f64,
        r: &mut [f64],
        jx: &mut [f64],
        jlambda: &mut [f64],
    ) {
        self.residual_and_jacobian(x, lambda, r, jx, jlambda);
    }
}
