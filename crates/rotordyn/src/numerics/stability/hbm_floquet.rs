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
use crate::numerics::integrate::second_order::LinearPart;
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
/// The state is balanced as `[q, q̇/ω_s]` with `ω_s² = ‖M⁻¹K(0)‖∞` so that both blocks of
/// `A` have norms of order `ω_s` (fewer squarings in the exponentials); `Φ` is returned for
/// the unbalanced state `[q, q̇]`. Fixed-size kernels for `2n ≤ 12`.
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
    assert_eq!(x.len(), hb.unknowns(), "x must have n(2H+1) entries");
    let linear = {
        let (mass, velocity_matrix) = hb.linear_matrices(omega);
        LinearPart::new(mass, velocity_matrix, n).ok_or(StabilityError::SingularMass)?
    };
    let setup = Setup {
        n,
        harmonics: hb.harmonics(),
        w: hb.base_frequency(omega),
        intervals: intervals.max(1),
        linear,
    };
    macro_rules! fixed {
        ($($k:literal),*) => {
            match 2 * n {
                $($k => Ok(propagate::<$k, S>(hb.system(), x, &setup)),)*
                _ => Ok(propagate_dyn(hb.system(), x, &setup)),
            }
        };
    }
    fixed!(2, 4, 6, 8, 10, 12)
}

/// Inputs of the propagation.
struct Setup {
    n: usize,
    harmonics: usize,
    w: f64,
    intervals: usize,
    /// `M⁻¹`, `D`, `M⁻¹D` of the shared first-order form.
    linear: LinearPart,
}

impl Setup {
    /// Balanced `A(t)` (row-major `2n × 2n`) of the solution `x` into `a`; `q, f, k` are
    /// buffers. `ws` is the velocity scale (0: choose it here and return it).
    #[allow(clippy::too_many_arguments)]
    fn fill<S: PeriodicallyForced>(
        &self,
        system: &S,
        x: &[f64],
        t: f64,
        ws: f64,
        a: &mut [f64],
        q: &mut [f64],
        f: &mut [f64],
        k: &mut [f64],
    ) -> f64 {
        let n = self.n;
        let nn = 2 * n;
        synthesize(x, n, self.harmonics, self.w * t, q);
        system.restoring_force_and_stiffness(t, q, f, k);
        a.fill(0.0);
        let mut norm: f64 = 0.0;
        for i in 0..n {
            let mut row = 0.0;
            for j in 0..n {
                let mk = self.linear.minv_k_entry(k, i, j);
                a[(n + i) * nn + j] = -mk;
                row += mk.abs();
            }
            norm = norm.max(row);
        }
        let ws = if ws > 0.0 {
            ws
        } else if norm > 0.0 && norm.is_finite() {
            norm.sqrt()
        } else {
            1.0
        };
        for i in 0..n {
            a[i * nn + n + i] = ws;
            for j in 0..n {
                a[(n + i) * nn + j] /= ws;
                a[(n + i) * nn + n + j] = -self.linear.minv_d()[i * n + j];
            }
        }
        ws
    }
}

/// A fixed-size square matrix.
type Square<const N: usize> = [[f64; N]; N];

/// Fixed-size propagation (`N = 2n`).
fn propagate<const N: usize, S: PeriodicallyForced>(
    system: &S,
    x: &[f64],
    setup: &Setup,
) -> Vec<f64> {
    let n = setup.n;
    let period = 2.0 * PI / setup.w;
    let h = period / setup.intervals as f64;
    let c = 3f64.sqrt() / 6.0;
    let g = 3f64.sqrt() / 12.0 * h * h;
    let (mut q, mut f, mut k) = (vec![0.0; n], vec![0.0; n], vec![0.0; n * n]);
    let mut flat = vec![0.0; N * N];
    let mut ws = 0.0;
    let mut load = |t: f64, ws: &mut f64| -> [[f64; N]; N] {
        *ws = setup.fill(system, x, t, *ws, &mut flat, &mut q, &mut f, &mut k);
        std::array::from_fn(|i| std::array::from_fn(|j| flat[i * N + j]))
    };
    let mut phi = fixed::identity::<N>();
    // the propagator of an interval whose A(t) samples repeat the previous one's (constant
    // stiffness: a linear system, or a branch point at rest) is reused
    let mut previous: Option<[Square<N>; 3]> = None;
    for s in 0..setup.intervals {
        let t0 = s as f64 * h;
        let a1 = load(t0 + h * (0.5 - c), &mut ws);
        let a2 = load(t0 + h * (0.5 + c), &mut ws);
        let e = match &previous {
            Some([p1, p2, e]) if *p1 == a1 && *p2 == a2 => *e,
            _ => {
                let p = fixed::mul(&a2, &a1);
                let r = fixed::mul(&a1, &a2);
                let omega: [[f64; N]; N] = std::array::from_fn(|i| {
                    std::array::from_fn(|j| {
                        0.5 * h * (a1[i][j] + a2[i][j]) + g * (p[i][j] - r[i][j])
                    })
                });
                let e = fixed::exp(omega);
                previous = Some([a1, a2, e]);
                e
            }
        };
        phi = fixed::mul(&e, &phi);
    }
    // back to [q, q̇]: Φ = S Φ_b S⁻¹ with S = diag(I, ws I)
    let mut out = vec![0.0; N * N];
    for i in 0..N {
        for j in 0..N {
            let si = if i < n { 1.0 } else { ws };
            let sj = if j < n { 1.0 } else { 1.0 / ws };
            out[i * N + j] = si * phi[i][j] * sj;
        }
    }
    out
}

/// Propagation for any size (row-major buffers).
fn propagate_dyn<S: PeriodicallyForced>(system: &S, x: &[f64], setup: &Setup) -> Vec<f64> {
    let n = setup.n;
    let nn = 2 * n;
    let period = 2.0 * PI / setup.w;
    let h = period / setup.intervals as f64;
    let c = 3f64.sqrt() / 6.0;
    let g = 3f64.sqrt() / 12.0 * h * h;
    let mut work = Work::new(nn);
    let (mut q, mut f, mut k) = (vec![0.0; n], vec![0.0; n], vec![0.0; n * n]);
    let mut phi = identity(nn);
    let mut a1 = vec![0.0; nn * nn];
    let mut a2 = vec![0.0; nn * nn];
    let mut ws = 0.0;
    for s in 0..setup.intervals {
        let t0 = s as f64 * h;
        ws = setup.fill(
            system,
            x,
            t0 + h * (0.5 - c),
            ws,
            &mut a1,
            &mut q,
            &mut f,
            &mut k,
        );
        ws = setup.fill(
            system,
            x,
            t0 + h * (0.5 + c),
            ws,
            &mut a2,
            &mut q,
            &mut f,
            &mut k,
        );
        matmul(&a2, &a1, &mut work.p, nn);
        matmul(&a1, &a2, &mut work.q, nn);
        for i in 0..nn * nn {
            work.omega[i] = 0.5 * h * (a1[i] + a2[i]) + g * (work.p[i] - work.q[i]);
        }
        work.exp_omega(nn);
        matmul(&work.e, &phi, &mut work.p, nn);
        phi.copy_from_slice(&work.p);
    }
    for i in 0..nn {
        for j in 0..nn {
            let si = if i < n { 1.0 } else { ws };
            let sj = if j < n { 1.0 } else { 1.0 / ws };
            phi[i * nn + j] *= si * sj;
        }
    }
    phi
}

/// Fixed-size `N × N` kernels.
mod fixed {
    pub(super) fn identity<const N: usize>() -> [[f64; N]; N] {
        std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))))
    }

    pub(super) fn mul<const N: usize>(a: &[[f64; N]; N], b: &[[f64; N]; N]) -> [[f64; N]; N] {
        let mut c = [[0.0; N]; N];
        for i in 0..N {
            for l in 0..N {
                let f = a[i][l];
                for j in 0..N {
                    c[i][j] += f * b[l][j];
                }
            }
        }
        c
    }

    /// `exp(X)` by scaling and squaring with a Taylor polynomial of the degree that makes
    /// the truncation below `1e-16` for `‖X‖₁ ≤ ½` after scaling.
    pub(super) fn exp<const N: usize>(mut x: [[f64; N]; N]) -> [[f64; N]; N] {
        let norm = (0..N)
            .map(|j| (0..N).map(|i| x[i][j].abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let squarings = if norm > 0.5 {
            (norm / 0.5).log2().ceil() as i32
        } else {
            0
        };
        let scale = 0.5f64.powi(squarings);
        let r = norm * scale;
        x.iter_mut().flatten().for_each(|v| *v *= scale);
        let mut degree = 1;
        let mut term = r;
        while degree < 18 && term * r / (degree + 1) as f64 > 1e-17 {
            degree += 1;
            term *= r / degree as f64;
        }
        let mut e = identity::<N>();
        for d in (1..=degree).rev() {
            let p = mul(&x, &e);
            let inv = 1.0 / d as f64;
            for i in 0..N {
                for j in 0..N {
                    e[i][j] = p[i][j] * inv + f64::from(u8::from(i == j));
                }
            }
        }
        for _ in 0..squarings {
            e = mul(&e, &e);
        }
        e
    }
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
    fn fixed_and_dynamic_exponentials_agree() {
        let x = [[0.3, -1.2, 0.5], [2.0, -0.1, 0.7], [-0.4, 0.9, 0.2]];
        let e = fixed::exp(x);
        let mut w = Work::new(3);
        w.omega.copy_from_slice(&x.concat());
        w.exp_omega(3);
        for i in 0..3 {
            for j in 0..3 {
                assert!((e[i][j] - w.e[i * 3 + j]).abs() < 1e-13);
            }
        }
    }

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
