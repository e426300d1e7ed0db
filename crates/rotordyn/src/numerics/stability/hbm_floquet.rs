//! Floquet multipliers of a harmonic-balance solution from its monodromy matrix, by a
//! fourth-order Magnus integrator of the variational equations along the known periodic
//! solution.
//!
//! # Method
//!
//! The periodic solution `q(t)` is known as a Fourier series, so the variational equations
//! are linear with known periodic coefficients:
//!
//! ```text
//! Φ̇ = A(t) Φ,   A(t) = [[0, I], [−M⁻¹ K(q(t), t), −M⁻¹ D]],   Φ(0) = I,
//! ```
//!
//! with `K = ∂f/∂q` the tangent stiffness (`2n × 2n` matrices: 10 × 10 for the rotor). Over
//! `N` equal intervals of the period `T = 2πν/Ω`, each interval's propagator is
//! `exp(Ω_k)` with the fourth-order Magnus exponent of the two Gauss points
//! `t_{1,2} = t_k + h(½ ∓ √3/6)`:
//!
//! ```text
//! Ω_k = h/2 (A₁ + A₂) + (√3/12) h² [A₂, A₁],
//! ```
//!
//! and `Φ(T) = exp(Ω_{N−1}) ⋯ exp(Ω_0)`. The exponential is taken by scaling and squaring
//! with a degree-12 Taylor polynomial. The multipliers are the eigenvalues of `Φ(T)`.
//! Unlike Hill's method there is no eigenproblem of size `2n(2H+1)` and no selection of
//! exponents; unlike [`monodromy`](crate::numerics::stability::monodromy) the orbit is not
//! integrated (it is the HB solution), so the cost is `N` small matrix exponentials.
//! Integrators of the Magnus type are exact for constant `A`, so the fast modes far above
//! the excitation cost nothing extra; the error comes from the variation of `K(t)` within an
//! interval.
//!
//! # References
//!
//! * S. Blanes, F. Casas, J. A. Oteo, J. Ros, *The Magnus expansion and some of its
//!   applications*, Phys. Rep. 470 (2009) 151–238, §5.2 (fourth-order Gauss–Magnus).
//! * N. J. Higham, *Functions of Matrices*, SIAM 2008, ch. 10 (scaling and squaring).
//! * M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019,
//!   ch. 3.5 (Floquet theory, monodromy from the HB solution).

use std::f64::consts::PI;

use faer::{c64, Mat};

use crate::numerics::hbm::aft::{cos_index, sin_index};
use crate::numerics::hbm::forced::PeriodicallyForced;
use crate::numerics::hbm::harmonic_balance::HarmonicBalance;
use crate::numerics::stability::floquet::FloquetSpectrum;
use crate::numerics::stability::hill::StabilityError;

/// Options of [`hbm_floquet`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HbmFloquetOptions {
    /// Magnus intervals per period; `None`: `max(AFT samples, 128)`.
    pub intervals: Option<usize>,
    /// Stability threshold relative to `ω = Ω/ν`: unstable if `Re λ ≥ tolerance · ω` (as in
    /// [`HillOptions::tolerance`](crate::numerics::stability::hill::HillOptions::tolerance)).
    pub tolerance: f64,
}

impl Default for HbmFloquetOptions {
    fn default() -> Self {
        Self {
            intervals: None,
            tolerance: 1e-6,
        }
    }
}

/// The monodromy matrix `Φ(T)` (row-major `2n × 2n`) of the HB solution `x` at excitation
/// frequency `omega`, by `intervals` fourth-order Magnus steps.
///
/// # Errors
///
/// [`StabilityError::SingularMass`].
pub fn hbm_monodromy_matrix<S: PeriodicallyForced>(
    hb: &mut HarmonicBalance<S>,
    x: &[f64],
    omega: f64,
    intervals: usize,
) -> Result<Vec<f64>, StabilityError> {
    let n = hb.coordinates();
    let h_harm = hb.harmonics();
    assert_eq!(x.len(), hb.unknowns(), "x must have n(2H+1) entries");
    let (mass, damping) = hb.linear_matrices(omega);
    let (mass, damping) = (mass.to_vec(), damping.to_vec());
    let minv = crate::numerics::linalg::inverse(&mass, n).ok_or(StabilityError::SingularMass)?;
    let nn = 2 * n;
    let mut minv_d = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            minv_d[i * n + j] = (0..n).map(|l| minv[i * n + l] * damping[l * n + j]).sum();
        }
    }
    let w = hb.base_frequency(omega);
    let period = 2.0 * PI / w;
    let steps = intervals.max(1);
    let h = period / steps as f64;
    let c = 3f64.sqrt() / 6.0;
    let mut work = Work::new(nn);
    let mut q = vec![0.0; n];
    let mut f = vec![0.0; n];
    let mut k = vec![0.0; n * n];
    let mut phi = identity(nn);
    let mut a1 = vec![0.0; nn * nn];
    let mut a2 = vec![0.0; nn * nn];
    let fill_a = |t: f64, a: &mut [f64], q: &mut [f64], f: &mut [f64], k: &mut [f64]| {
        synthesize(x, n, h_harm, w * t, q);
        hb.system().restoring_force_and_stiffness(t, q, f, k);
        a.fill(0.0);
        for i in 0..n {
            a[i * nn + n + i] = 1.0;
            for j in 0..n {
                let mk: f64 = (0..n).map(|l| minv[i * n + l] * k[l * n + j]).sum();
                a[(n + i) * nn + j] = -mk;
                a[(n + i) * nn + n + j] = -minv_d[i * n + j];
            }
        }
    };
    for s in 0..steps {
        let t0 = s as f64 * h;
        fill_a(t0 + h * (0.5 - c), &mut a1, &mut q, &mut f, &mut k);
        fill_a(t0 + h * (0.5 + c), &mut a2, &mut q, &mut f, &mut k);
        // Ω = h/2 (A1 + A2) + √3/12 h² (A2 A1 − A1 A2)
        matmul(&a2, &a1, &mut work.p, nn);
        matmul(&a1, &a2, &mut work.q, nn);
        let g = 3f64.sqrt() / 12.0 * h * h;
        for i in 0..nn * nn {
            work.omega[i] = 0.5 * h * (a1[i] + a2[i]) + g * (work.p[i] - work.q[i]);
        }
        work.exp_omega(nn);
        matmul(&work.e, &phi, &mut work.p, nn);
        phi.copy_from_slice(&work.p);
    }
    Ok(phi)
}

/// Floquet multipliers, exponents and the verdict of the HB solution `x` at `omega` from
/// [`hbm_monodromy_matrix`].
///
/// # Errors
///
/// [`StabilityError::SingularMass`], [`StabilityError::Eigen`].
pub fn hbm_floquet<S: PeriodicallyForced>(
    hb: &mut HarmonicBalance<S>,
    x: &[f64],
    omega: f64,
    options: &HbmFloquetOptions,
) -> Result<FloquetSpectrum, StabilityError> {
    let intervals = options.intervals.unwrap_or(hb.samples().max(128));
    let nn = 2 * hb.coordinates();
    let phi = hbm_monodromy_matrix(hb, x, omega, intervals)?;
    let multipliers: Vec<c64> = Mat::<f64>::from_fn(nn, nn, |i, j| phi[i * nn + j])
        .eigenvalues()
        .map_err(|_| StabilityError::Eigen)?;
    let w = hb.base_frequency(omega);
    Ok(FloquetSpectrum::from_multipliers(
        multipliers,
        hb.period(omega),
        options.tolerance * w,
    ))
}

/// `q(τ)` of all coordinates from the coefficients `x` (layout of [`crate::numerics::hbm::aft`]).
fn synthesize(x: &[f64], n: usize, harmonics: usize, tau: f64, q: &mut [f64]) {
    q.copy_from_slice(&x[..n]);
    let (s1, c1) = tau.sin_cos();
    let (mut s, mut c) = (s1, c1);
    for k in 1..=harmonics {
        let (ci, si) = (cos_index(k) * n, sin_index(k) * n);
        for i in 0..n {
            q[i] += x[ci + i] * c + x[si + i] * s;
        }
        // angle addition: (c, s) ← rotation by τ
        let (cn, sn) = (c * c1 - s * s1, s * c1 + c * s1);
        c = cn;
        s = sn;
    }
}

fn identity(n: usize) -> Vec<f64> {
    let mut a = vec![0.0; n * n];
    for i in 0..n {
        a[i * n + i] = 1.0;
    }
    a
}

/// `c = a b` for row-major `n × n`.
fn matmul(a: &[f64], b: &[f64], c: &mut [f64], n: usize) {
    c.fill(0.0);
    for i in 0..n {
        let row = &mut c[i * n..(i + 1) * n];
        for l in 0..n {
            let f = a[i * n + l];
            if f == 0.0 {
                continue;
            }
            for (x, y) in row.iter_mut().zip(&b[l * n..(l + 1) * n]) {
                *x += f * y;
            }
        }
    }
}

/// Buffers of the matrix exponential.
struct Work {
    omega: Vec<f64>,
    e: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
}

impl Work {
    fn new(n: usize) -> Self {
        Self {
            omega: vec![0.0; n * n],
            e: vec![0.0; n * n],
            p: vec![0.0; n * n],
            q: vec![0.0; n * n],
        }
    }

    /// `e = exp(omega)` by scaling and squaring with a degree-12 Taylor polynomial
    /// (`‖X‖₁ ≤ ½` after scaling: truncation below `½¹³/13! ≈ 2e-14`).
    fn exp_omega(&mut self, n: usize) {
        let norm = (0..n)
            .map(|j| (0..n).map(|i| self.omega[i * n + j].abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let squarings = if norm > 0.5 {
            (norm / 0.5).log2().ceil() as i32
        } else {
            0
        };
        let scale = 0.5f64.powi(squarings);
        self.omega.iter_mut().for_each(|v| *v *= scale);
        // Horner: e = I + X(I + X/2(I + X/3(… (I + X/12))))
        let degree = 12;
        self.e.fill(0.0);
        for i in 0..n {
            self.e[i * n + i] = 1.0;
        }
        for d in (1..=degree).rev() {
            matmul(&self.omega, &self.e, &mut self.p, n);
            let inv = 1.0 / d as f64;
            for (e, p) in self.e.iter_mut().zip(&self.p) {
                *e = p * inv;
            }
            for i in 0..n {
                self.e[i * n + i] += 1.0;
            }
        }
        for _ in 0..squarings {
            matmul(&self.e, &self.e, &mut self.p, n);
            std::mem::swap(&mut self.e, &mut self.p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponential_of_a_rotation_and_a_decay() {
        // exp([[a, b], [−b, a]] t) = e^{at} [[cos bt, sin bt], [−sin bt, cos bt]]
        let (a, b) = (-0.3, 5.0);
        let mut w = Work::new(2);
        w.omega.copy_from_slice(&[a, b, -b, a]);
        w.exp_omega(2);
        let r = a.exp();
        let want = [r * b.cos(), r * b.sin(), -r * b.sin(), r * b.cos()];
        for (x, y) in w.e.iter().zip(want) {
            assert!((x - y).abs() < 1e-13, "{x} vs {y}");
        }
    }
}
