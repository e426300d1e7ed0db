//! Stability of a quasi-periodic torus: Lyapunov exponents of the variational equations along
//! the torus, strobed at the period `T₁ = 2π/Ω₁` of the first excitation, with QR
//! re-orthogonalisation (Benettin et al.), and its check by a direct time integration started
//! on the torus.
//!
//! # Method
//!
//! The torus `q = Q(Ω₁t, Ω₂t + φ)` from the harmonic balance carries the linearised flow
//! `ẏ = A(t) y`, `A = [[0, I], [−M⁻¹K(Q(t)), −M⁻¹D]]` (`K = ∂f/∂q`). The map strobed at `T₁`
//! acts on the invariant circle `θ₁ = 0`; its Lyapunov exponents are those of the flow. The
//! state space of the forced system has no direction along the torus (both phases are
//! imposed), so all `2n` exponents are transverse: the torus is stable when the largest one is
//! negative. The fundamental matrix is integrated over one strobe period at a time from an
//! orthonormal basis, factorised `Y = QR` (modified Gram–Schmidt), and `ln |R_ii|` is
//! accumulated after a number of discarded strobes; `λ_i = Σ ln|R_ii| / (N T₁)`.
//!
//! The time check integrates the full nonlinear equations from the torus state at `t = 0`
//! plus a small perturbation and measures the displacement distance to the torus at the
//! strobe times: a stable torus attracts (the distance decays at about the largest
//! exponent), an unstable one repels.
//!
//! # References
//!
//! * G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn, *Lyapunov characteristic
//!   exponents for smooth dynamical systems and for Hamiltonian systems; a method for
//!   computing all of them*, Meccanica 15 (1980) 9–30.
//! * T. S. Parker, L. O. Chua, *Practical Numerical Algorithms for Chaotic Systems*,
//!   Springer 1989, ch. 5.

use std::f64::consts::PI;

use super::balance::QuasiPeriodicBalance;
use super::envelope::state_at;
use super::forced::QuasiPeriodicallyForced;
use super::lattice::{cos_index, sin_index, HarmonicSet};
use crate::numerics::integrate::second_order::{LinearPart, Summation};
use crate::numerics::integrate::{Control, Dop853, Dop853Options, FirstOrderForm, OdeSystem};
use crate::numerics::problem::SecondOrderSystem;

/// Settings of [`torus_lyapunov`] and [`torus_time_check`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovOptions {
    /// Strobe periods `T₁` over which the exponents are averaged (at most).
    pub strobes: usize,
    /// Early end: after at least `min_strobes` averaged strobes, stop once the largest
    /// exponent times the averaging time exceeds `confidence` in magnitude (its sign is then
    /// beyond the O(1) error of the log-growth of a not yet aligned basis). `confidence = ∞`
    /// always averages `strobes` periods.
    pub min_strobes: usize,
    /// See [`LyapunovOptions::min_strobes`].
    pub confidence: f64,
    /// Strobe periods discarded first (alignment of the basis with the dominant directions).
    pub discard: usize,
    /// DOP853 relative tolerance.
    pub rtol: f64,
    /// DOP853 absolute tolerance (fundamental-matrix entries are of order 1).
    pub atol: f64,
    /// Phase `φ` of the second excitation at `t = 0`: the point of the invariant circle.
    pub phase2: f64,
    /// Relative size of the perturbation of the time check (of the largest peak-to-peak
    /// amplitude of the torus).
    pub perturbation: f64,
}

impl Default for LyapunovOptions {
    fn default() -> Self {
        Self {
            strobes: 30,
            min_strobes: 8,
            confidence: f64::INFINITY,
            discard: 3,
            rtol: 1e-7,
            atol: 1e-9,
            phase2: 0.0,
            perturbation: 1e-3,
        }
    }
}

/// Lyapunov exponents of a torus.
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovSpectrum {
    /// The `2n` exponents (1/unit time), in decreasing order.
    pub exponents: Vec<f64>,
    /// The largest exponent.
    pub max: f64,
    /// `max < 0`.
    pub stable: bool,
    /// Strobe periods averaged.
    pub strobes: usize,
    /// Right-hand-side evaluations of the variational equations.
    pub rhs_evaluations: usize,
}

/// Result of [`torus_time_check`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TimeCheck {
    /// Displacement distance to the torus at the first strobe after the start.
    pub initial_distance: f64,
    /// Distance at the last strobe.
    pub final_distance: f64,
    /// `ln(final/initial) / elapsed` (1/unit time): about the largest exponent.
    pub rate: f64,
    /// The perturbation decayed.
    pub stable: bool,
}

/// Failures of the stability computations.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LyapunovError {
    /// The integrator failed.
    #[error("torus stability: integration failed: {0}")]
    Integration(String),
    /// Singular mass matrix.
    #[error("torus stability: singular mass matrix")]
    SingularMass,
}

/// The variational equations `Ẏ = A(t) Y` along the torus (state: the `2n × 2n` matrix `Y`,
/// column-major), with `A` from the shared first-order form ([`LinearPart`]).
struct Variational<S> {
    system: S,
    n: usize,
    set: HarmonicSet,
    x: Vec<f64>,
    omega: [f64; 2],
    phase2: f64,
    linear: LinearPart,
    q: Vec<f64>,
    f: Vec<f64>,
    k: Vec<f64>,
    minv_k: Vec<f64>,
    trig: [Vec<(f64, f64)>; 2],
    evaluations: usize,
}

impl<S: SecondOrderSystem> Variational<S> {
    fn torus_displacement(&mut self, t: f64) {
        let n = self.n;
        let theta = [self.omega[0] * t, self.omega[1] * t + self.phase2];
        // cos, sin of k·θ by the addition theorem from the multiples of each phase
        for (d, table) in self.trig.iter_mut().enumerate() {
            for (m, cs) in table.iter_mut().enumerate() {
                *cs = (m as f64 * theta[d]).sin_cos();
            }
        }
        self.q.copy_from_slice(&self.x[..n]);
        for (j, k) in self.set.harmonics().iter().enumerate() {
            let (s1, c1) = self.trig[0][k[0].unsigned_abs() as usize];
            let (s2, c2) = self.trig[1][k[1].unsigned_abs() as usize];
            let (s1, s2) = (s1 * k[0].signum() as f64, s2 * k[1].signum() as f64);
            let (s, c) = (s1 * c2 + c1 * s2, c1 * c2 - s1 * s2);
            for i in 0..n {
                self.q[i] += self.x[cos_index(j) * n + i] * c + self.x[sin_index(j) * n + i] * s;
            }
        }
    }
}

impl<S: SecondOrderSystem> OdeSystem for Variational<S> {
    fn dim(&self) -> usize {
        4 * self.n * self.n
    }
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let n = self.n;
        self.torus_displacement(t);
        self.system
            .restoring_force_and_stiffness(0.0, &self.q, &mut self.f, &mut self.k);
        self.evaluations += 1;
        self.linear.minv_times(&self.k, &mut self.minv_k);
        for c in 0..2 * n {
            let col = c * 2 * n;
            dydt[col..col + n].copy_from_slice(&y[col + n..col + 2 * n]);
            for i in 0..n {
                dydt[col + n + i] = self
                    .linear
                    .tangent_entry(&self.minv_k, i, y, col, col + n, 1);
            }
        }
    }
}

/// Modified Gram–Schmidt on the `2n` columns of `y` (column-major) in place, in the inner
/// product with weights `w` (velocities scaled by a natural frequency, so that displacement
/// and velocity count alike and the finite-time estimates are not dominated by the
/// non-normal exchange between them); returns `ln |R_ii|`.
fn orthonormalise(y: &mut [f64], dim: usize, w: &[f64]) -> Vec<f64> {
    let mut logs = Vec::with_capacity(dim);
    for c in 0..dim {
        for p in 0..c {
            let d: f64 = (0..dim)
                .map(|i| w[i] * y[c * dim + i] * y[p * dim + i])
                .sum();
            for i in 0..dim {
                y[c * dim + i] -= d * y[p * dim + i];
            }
        }
        let norm = (0..dim)
            .map(|i| w[i] * y[c * dim + i].powi(2))
            .sum::<f64>()
            .sqrt();
        logs.push(norm.ln());
        for i in 0..dim {
            y[c * dim + i] /= norm;
        }
    }
    logs
}

/// Weights of the inner product of [`orthonormalise`]: 1 for displacements, `1/ω_ref²` for
/// velocities, `ω_ref²` the largest diagonal entry of `M⁻¹K` at the torus mean `q0`.
fn velocity_weights<S: SecondOrderSystem>(system: &S, linear: &LinearPart, q0: &[f64]) -> Vec<f64> {
    let n = q0.len();
    let mut weights = vec![1.0; 2 * n];
    let (mut f0, mut k0) = (vec![0.0; n], vec![0.0; n * n]);
    system.restoring_force_and_stiffness(0.0, q0, &mut f0, &mut k0);
    let minv = linear.mass_inverse();
    let w2 = (0..n)
        .map(|i| (0..n).map(|l| minv[i * n + l] * k0[l * n + i]).sum::<f64>())
        .fold(0.0f64, f64::max);
    if w2.is_finite() && w2 > 0.0 {
        weights[n..].iter_mut().for_each(|v| *v = 1.0 / w2);
    }
    weights
}

/// The Lyapunov exponents of the torus `x` of `qb` at `Ω₂ = omega2`.
///
/// # Errors
///
/// [`LyapunovError`] if the integration fails.
pub fn torus_lyapunov<S: QuasiPeriodicallyForced + Clone>(
    qb: &mut QuasiPeriodicBalance<S>,
    x: &[f64],
    omega2: f64,
    opts: &LyapunovOptions,
) -> Result<LyapunovSpectrum, LyapunovError> {
    let n = qb.coordinates();
    let linear = {
        let (m, d) = qb.linear_matrices(omega2);
        LinearPart::new(m, d, n).ok_or(LyapunovError::SingularMass)?
    };
    let omega = [qb.omega1(), omega2];
    let mut var = Variational {
        system: qb.system().clone(),
        n,
        set: qb.set().clone(),
        x: x.to_vec(),
        omega,
        phase2: opts.phase2,
        linear,
        q: vec![0.0; n],
        f: vec![0.0; n],
        k: vec![0.0; n * n],
        minv_k: vec![0.0; n * n],
        trig: {
            let [e1, e2] = qb.set().truncation().extent();
            [vec![(0.0, 1.0); e1 + 1], vec![(0.0, 1.0); e2 + 1]]
        },
        evaluations: 0,
    };
    let dim = 2 * n;
    let weights = velocity_weights(&var.system, &var.linear, &x[..n]);
    let mut y = vec![0.0; dim * dim];
    for c in 0..dim {
        y[c * dim + c] = 1.0;
    }
    orthonormalise(&mut y, dim, &weights);
    let period = 2.0 * PI / omega[0];
    let mut solver = Dop853::new(
        dim * dim,
        Dop853Options {
            rtol: opts.rtol,
            atol: opts.atol,
            ..Default::default()
        },
    );
    let mut sums = vec![0.0; dim];
    let mut averaged = 0usize;
    let mut h = None;
    for s in 0..opts.discard + opts.strobes {
        let t0 = s as f64 * period;
        solver.options_mut().h_initial = h;
        let stats = solver
            .integrate(&mut var, t0, &mut y, t0 + period, |_| Control::Continue)
            .map_err(|e| LyapunovError::Integration(e.to_string()))?;
        h = Some(stats.last_h.abs()).filter(|v| *v > 0.0);
        let logs = orthonormalise(&mut y, dim, &weights);
        if s >= opts.discard {
            sums.iter_mut().zip(&logs).for_each(|(a, b)| *a += b);
            averaged += 1;
            let largest = sums.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if averaged >= opts.min_strobes && largest.abs() >= opts.confidence {
                break;
            }
        }
    }
    let total = averaged.max(1) as f64 * period;
    let mut exponents: Vec<f64> = sums.iter().map(|v| v / total).collect();
    exponents.sort_by(|a, b| b.total_cmp(a));
    let max = exponents[0];
    Ok(LyapunovSpectrum {
        exponents,
        max,
        stable: max < 0.0,
        strobes: averaged,
        rhs_evaluations: var.evaluations,
    })
}

/// The system driven along the torus phases: `p(t) = p(Ω₁t, Ω₂t + φ)`.
struct TorusDriven<S> {
    system: S,
    omega: [f64; 2],
    phase2: f64,
}

impl<S: QuasiPeriodicallyForced> SecondOrderSystem for TorusDriven<S> {
    fn dim(&self) -> usize {
        self.system.dim()
    }
    fn mass(&self, out: &mut [f64]) {
        self.system.mass(out)
    }
    fn velocity_matrix(&self, out: &mut [f64]) {
        self.system.velocity_matrix(out)
    }
    fn restoring_force(&self, _t: f64, q: &[f64], f: &mut [f64]) {
        self.system.restoring_force(0.0, q, f)
    }
    fn restoring_force_and_stiffness(&self, _t: f64, q: &[f64], f: &mut [f64], k: &mut [f64]) {
        self.system.restoring_force_and_stiffness(0.0, q, f, k)
    }
    fn excitation(&self, t: f64, p: &mut [f64]) {
        self.system
            .torus_excitation([self.omega[0] * t, self.omega[1] * t + self.phase2], p)
    }
}

/// Integrates the full equations from the torus state at `t = 0`, perturbed by
/// `opts.perturbation` times the largest coefficient amplitude in every displacement, over
/// `opts.discard + opts.strobes` strobe periods, and compares with the torus.
///
/// # Errors
///
/// [`LyapunovError::Integration`].
pub fn torus_time_check<S: QuasiPeriodicallyForced + Clone>(
    qb: &mut QuasiPeriodicBalance<S>,
    x: &[f64],
    omega2: f64,
    opts: &LyapunovOptions,
) -> Result<TimeCheck, LyapunovError> {
    let n = qb.coordinates();
    let omega = [qb.omega1(), omega2];
    let set = qb.set().clone();
    let mut sys = qb.system().clone();
    sys.set_frequencies(omega);
    let mut form = FirstOrderForm::with_summation(
        TorusDriven {
            system: sys,
            omega,
            phase2: opts.phase2,
        },
        Summation::ForceLast,
    );
    let scale = x
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let mut y = state_at(&set, n, x, omega, opts.phase2, 0.0);
    for (i, v) in y.iter_mut().take(n).enumerate() {
        *v += opts.perturbation * scale * if i % 2 == 0 { 1.0 } else { -1.0 };
    }
    let period = 2.0 * PI / omega[0];
    let mut solver = Dop853::new(
        2 * n,
        Dop853Options {
            rtol: 1e-10,
            atol: 1e-9 * scale,
            ..Default::default()
        },
    );
    let distance = |y: &[f64], t: f64| {
        let s = state_at(&set, n, x, omega, opts.phase2, t);
        (0..n).map(|i| (y[i] - s[i]).powi(2)).sum::<f64>().sqrt()
    };
    let mut initial = None;
    let mut last = 0.0;
    let total = opts.discard + opts.strobes;
    for s in 0..total {
        let t0 = s as f64 * period;
        solver
            .integrate(&mut form, t0, &mut y, t0 + period, |_| Control::Continue)
            .map_err(|e| LyapunovError::Integration(e.to_string()))?;
        let d = distance(&y, t0 + period);
        if s + 1 == opts.discard.max(1) {
            initial = Some((d, t0 + period));
        }
        last = d;
    }
    let (d0, t_start) = initial.unwrap_or((last, 0.0));
    let elapsed = total as f64 * period - t_start;
    let rate = if elapsed > 0.0 && d0 > 0.0 && last > 0.0 {
        (last / d0).ln() / elapsed
    } else {
        0.0
    };
    Ok(TimeCheck {
        initial_distance: d0,
        final_distance: last,
        rate,
        stable: last < d0,
    })
}
