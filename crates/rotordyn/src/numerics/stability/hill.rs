//! Stability of harmonic-balance solutions by Hill's method.
//!
//! # Method
//!
//! A perturbation of the periodic solution is sought as `Δq(t) = e^{Λt} p(τ)` with `p`
//! periodic and expanded in the same truncated Fourier basis as the solution (coefficients
//! `u`, layout of [`crate::numerics::hbm::aft`]). Inserting it into the linearised equations
//! `M Δq̈ + D Δq̇ + K(t) Δq = 0` and projecting (Galerkin) gives the quadratic eigenproblem
//!
//! ```text
//! (Λ² Δ2 + Λ Δ1 + J) u = 0,   Δ2 = blkdiag(M),   Δ1 = blkdiag(D) + 2 M ∇,
//! ```
//!
//! where `J = ∂R/∂X` is the (unscaled) HB Jacobian and `∇` the time derivative in the
//! coefficient basis (`(Uck, Usk) ↦ kω (Usk, −Uck)`, `ω = Ω/ν`). With `z = [u; Λu]` it is
//! solved as the standard eigenproblem of the `2m × 2m` matrix (`m = n(2H+1)`, `M`
//! invertible)
//!
//! ```text
//! A = [ 0          I          ]
//!     [ −Δ2⁻¹ J    −Δ2⁻¹ Δ1   ].
//! ```
//!
//! # Selection of the 2n Floquet exponents
//!
//! The `2m` Hill eigenvalues approximate the `2n` Floquet exponents and their copies shifted
//! by `i k ω` (`k ∈ ℤ`); copies shifted far are polluted by the truncation. Two rules are
//! available ([`SelectionRule`]):
//!
//! * [`SelectionRule::CentralHarmonics`] (default): each eigenvector `u` is written in the
//!   complex basis `p(τ) = Σ_{k=−H..H} c_k e^{ikτ}` and its *spectral centroid*
//!   `κ = Σ k |c_k|² / Σ |c_k|²` is computed. A shift of the exponent by `ijω` moves the
//!   centroid by `−j`, so the copy whose eigenvector is concentrated in the central harmonics
//!   (smallest `|κ|`) is the best-resolved one; this is the symmetry criterion recommended by
//!   Lazarus & Thomas and Krack & Gross. It stays reliable when the exponents' imaginary parts
//!   are large compared with `ω/2` (lightly damped modes far above the excitation).
//! * [`SelectionRule::SmallestImaginary`]: the eigenvalues with the smallest `|Im Λ|` (the
//!   strip `|Im Λ| ≤ ω/2`), the classical rule; cheaper to explain, but ambiguous at
//!   `|Im Λ| ≈ ω/2`.
//!
//! Candidates are taken in the order of the rule; a candidate that differs from an already
//! selected exponent by a nonzero integer multiple of `iω` (the same multiplier, e.g. the
//! pair `a ± iω/2` at a period doubling) is skipped, so the `2n` selected exponents stand
//! for `2n` distinct multipliers.
//!
//! The solution is stable if all selected exponents have `Re Λ < tolerance · ω`.
//!
//! # References
//!
//! * A. Lazarus, O. Thomas, *A harmonic-based method for computing the stability of periodic
//!   solutions of dynamical systems*, C. R. Mécanique 338 (2010) 510–517.
//! * M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019,
//!   ch. 3.5 (Hill's method, selection of the Floquet exponents).

use faer::{c64, Mat};

use crate::numerics::hbm::aft::{cos_index, sin_index};
use crate::numerics::hbm::forced::PeriodicallyForced;
use crate::numerics::hbm::harmonic_balance::HarmonicBalance;
use crate::numerics::linalg::DenseLu;
use crate::numerics::stability::floquet::FloquetSpectrum;

/// How the `2n` Floquet exponents are picked from the `2n(2H+1)` Hill eigenvalues.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SelectionRule {
    /// Eigenvectors most concentrated in the central harmonics (smallest spectral centroid).
    #[default]
    CentralHarmonics,
    /// Eigenvalues with the smallest `|Im Λ|`.
    SmallestImaginary,
}

/// Options of Hill's method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HillOptions {
    /// Selection rule for the Floquet exponents.
    pub rule: SelectionRule,
    /// Stability threshold relative to `ω = Ω/ν`: unstable if `Re Λ ≥ tolerance · ω`.
    pub tolerance: f64,
}

impl Default for HillOptions {
    fn default() -> Self {
        Self {
            rule: SelectionRule::CentralHarmonics,
            tolerance: 1e-6,
        }
    }
}

/// Failures of Hill's method.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StabilityError {
    /// The mass matrix is singular (the quadratic problem has infinite eigenvalues).
    #[error("singular mass matrix: Hill's method needs an invertible M")]
    SingularMass,
    /// The eigenvalue solver failed.
    #[error("eigenvalue decomposition did not converge")]
    Eigen,
    /// The monodromy integration failed.
    #[error("time integration of the variational equations failed: {0}")]
    Integration(String),
}

/// All `2m` Hill eigenvalues with their spectral centroids (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct HillSpectrum {
    /// Eigenvalues `Λ` (1/time).
    pub eigenvalues: Vec<c64>,
    /// Spectral centroid `κ` of each eigenvector (harmonic index, dimensionless).
    pub centroids: Vec<f64>,
}

/// Solves Hill's quadratic eigenproblem.
///
/// `jx` is the unscaled HB Jacobian (row-major, `m × m`, `m = n(2H+1)`), `mass` and
/// `velocity_matrix` are `M` and `D` (damping plus gyroscopic terms, row-major `n × n`),
/// `omega_base` is `ω = Ω/ν`.
///
/// # Errors
///
/// [`StabilityError::SingularMass`], [`StabilityError::Eigen`].
pub fn hill_spectrum(
    jx: &[f64],
    mass: &[f64],
    velocity_matrix: &[f64],
    n: usize,
    harmonics: usize,
    omega_base: f64,
) -> Result<HillSpectrum, StabilityError> {
    let h = harmonics;
    let nc = 2 * h + 1;
    let m = n * nc;
    assert_eq!(jx.len(), m * m);
    assert_eq!(mass.len(), n * n);
    assert_eq!(velocity_matrix.len(), n * n);
    // M⁻¹ column by column.
    let minv = crate::numerics::linalg::inverse(mass, n).ok_or(StabilityError::SingularMass)?;
    // Δ1 = blkdiag(D) + 2 M ∇ (row-major m × m).
    let mut d1 = vec![0.0; m * m];
    for b in 0..nc {
        for i in 0..n {
            for j in 0..n {
                d1[(b * n + i) * m + b * n + j] = velocity_matrix[i * n + j];
            }
        }
    }
    for k in 1..=h {
        let wk = k as f64 * omega_base;
        let (c0, s0) = (cos_index(k) * n, sin_index(k) * n);
        for i in 0..n {
            for j in 0..n {
                let mij = mass[i * n + j];
                d1[(c0 + i) * m + s0 + j] += 2.0 * wk * mij;
                d1[(s0 + i) * m + c0 + j] -= 2.0 * wk * mij;
            }
        }
    }
    // Δ2⁻¹ = blkdiag(M⁻¹) applied to J and Δ1, block row by block row.
    let apply_minv = |src: &[f64]| -> Vec<f64> {
        let mut out = vec![0.0; m * m];
        for b in 0..nc {
            for i in 0..n {
                let row = (b * n + i) * m;
                for l in 0..n {
                    let f = minv[i * n + l];
                    if f == 0.0 {
                        continue;
                    }
                    let src_row = (b * n + l) * m;
                    for c in 0..m {
                        out[row + c] += f * src[src_row + c];
                    }
                }
            }
        }
        out
    };
    let a21 = apply_minv(jx);
    let a22 = apply_minv(&d1);
    let a = Mat::<f64>::from_fn(2 * m, 2 * m, |r, c| match (r < m, c < m) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(c - m == r)),
        (false, true) => -a21[(r - m) * m + c],
        (false, false) => -a22[(r - m) * m + c - m],
    });
    let evd = a.eigen().map_err(|_| StabilityError::Eigen)?;
    let s = evd.S();
    let u = evd.U();
    let mut eigenvalues = Vec::with_capacity(2 * m);
    let mut centroids = Vec::with_capacity(2 * m);
    let half = c64::new(0.5, 0.0);
    let i_unit = c64::new(0.0, 1.0);
    for col in 0..2 * m {
        eigenvalues.push(s[col]);
        let mut total = 0.0;
        let mut moment = 0.0;
        for i in 0..n {
            total += u[(i, col)].norm_sqr();
        }
        for k in 1..=h {
            for i in 0..n {
                let uc = u[(cos_index(k) * n + i, col)];
                let us = u[(sin_index(k) * n + i, col)];
                let plus = (uc - i_unit * us) * half;
                let minus = (uc + i_unit * us) * half;
                let (ep, em) = (plus.norm_sqr(), minus.norm_sqr());
                total += ep + em;
                moment += k as f64 * (ep - em);
            }
        }
        centroids.push(if total > 0.0 { moment / total } else { 0.0 });
    }
    Ok(HillSpectrum {
        eigenvalues,
        centroids,
    })
}

/// Picks `count` Floquet exponents from a Hill spectrum by `rule` (module docs).
pub fn select_exponents(
    spectrum: &HillSpectrum,
    count: usize,
    omega_base: f64,
    rule: SelectionRule,
) -> Vec<c64> {
    let score = |i: usize| match rule {
        SelectionRule::CentralHarmonics => spectrum.centroids[i].abs(),
        SelectionRule::SmallestImaginary => spectrum.eigenvalues[i].im.abs(),
    };
    let mut order: Vec<usize> = (0..spectrum.eigenvalues.len()).collect();
    order.sort_by(|&a, &b| {
        score(a).total_cmp(&score(b)).then(
            spectrum.eigenvalues[a]
                .im
                .abs()
                .total_cmp(&spectrum.eigenvalues[b].im.abs()),
        )
    });
    let tol = 1e-4;
    let mut chosen: Vec<c64> = Vec::with_capacity(count);
    for &i in &order {
        if chosen.len() == count {
            break;
        }
        let cand = spectrum.eigenvalues[i];
        let is_copy = chosen.iter().any(|e| {
            let d = cand - *e;
            let shift = d.im / omega_base;
            let k = shift.round();
            k != 0.0 && (shift - k).abs() < tol && d.re.abs() < tol * omega_base
        });
        if !is_copy {
            chosen.push(cand);
        }
    }
    chosen
}

/// Hill stability of the HB solution `x` at excitation frequency `omega`: `2n` Floquet
/// exponents, multipliers over the period `T = 2πν/Ω`, and the verdict.
///
/// # Errors
///
/// [`StabilityError::SingularMass`], [`StabilityError::Eigen`].
pub fn hill_stability<S: PeriodicallyForced>(
    hb: &mut HarmonicBalance<S>,
    x: &[f64],
    omega: f64,
    options: &HillOptions,
) -> Result<FloquetSpectrum, StabilityError> {
    let m = hb.unknowns();
    let n = hb.coordinates();
    let mut r = vec![0.0; m];
    let mut jx = vec![0.0; m * m];
    let mut jw = vec![0.0; m];
    hb.residual_and_jacobian(x, omega, &mut r, &mut jx, &mut jw);
    let scale = hb.residual_scale();
    jx.iter_mut().for_each(|v| *v *= scale);
    let w = hb.base_frequency(omega);
    let (mass, velocity_matrix) = hb.linear_matrices(omega);
    let (mass, velocity_matrix) = (mass.to_vec(), velocity_matrix.to_vec());
    let spectrum = hill_spectrum(&jx, &mass, &velocity_matrix, n, hb.harmonics(), w)?;
    let exponents = select_exponents(&spectrum, 2 * n, w, options.rule);
    Ok(FloquetSpectrum::from_exponents(
        exponents,
        hb.period(omega),
        options.tolerance * w,
    ))
}

/// Determinant sign of the HB Jacobian `∂R/∂X` at `(x, Ω)` (changes at folds and branch
/// points, i.e. where a real multiplier crosses +1).
pub fn jacobian_det_sign<S: PeriodicallyForced>(
    hb: &mut HarmonicBalance<S>,
    x: &[f64],
    omega: f64,
) -> f64 {
    let m = hb.unknowns();
    let mut r = vec![0.0; m];
    let mut jx = vec![0.0; m * m];
    let mut jw = vec![0.0; m];
    hb.residual_and_jacobian(x, omega, &mut r, &mut jx, &mut jw);
    DenseLu::new(&jx, m).det_sign()
}
