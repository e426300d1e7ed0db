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
//! The right-hand side is the cost: at every evaluation the torus displacement is synthesised
//! (the multiples of each phase by the angle-addition recurrence, one `sin_cos` per phase),
//! the bearing force and stiffness are evaluated once, and `Ẏ`'s lower half is the product of
//! the `n × 2n` block `[M⁻¹K | M⁻¹D]` with `Y`, allocation-free. The default tolerance is that
//! of a logarithm averaged over whole strobes ([`LyapunovOptions::rtol`]), and the standard
//! error of the largest exponent is reported; an early end on it is optional
//! ([`LyapunovOptions::significance`]).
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
use super::lattice::HarmonicSet;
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
    /// Early end, second condition: the largest exponent's mean growth per strobe is at
    /// least this many standard errors (of the per-strobe growths, over `√m`) away from
    /// zero. 0 leaves [`LyapunovOptions::confidence`] alone.
    pub significance: f64,
    /// Strobe periods discarded first (alignment of the basis with the dominant directions).
    pub discard: usize,
    /// DOP853 relative tolerance (default `1e-5`). The exponents are logarithms of growth
    /// over whole strobes: a relative error `ε` of the fundamental matrix moves them by about
    /// `ε / T₁`, far below the finite-time error of the average
    /// ([`LyapunovSpectrum::standard_error`]); near contact loss, where the stiffness along the
    /// torus has kinks, the step count grows steeply with the accuracy asked.
    pub rtol: f64,
    /// DOP853 absolute tolerance (fundamental-matrix entries are of order 1; default `1e-7`).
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
            significance: 0.0,
            discard: 3,
            rtol: 1e-5,
            atol: 1e-7,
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
    /// Standard error of the largest exponent (1/unit time): the sample standard deviation of
    /// its direction's growth per strobe over `√strobes`, divided by the strobe period.
    pub standard_error: f64,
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

/// The torus displacement `Q(Ω₁t, Ω₂t + φ)` by harmonic synthesis, allocation-free: the
/// multiples `m θ` of each phase by the angle-addition recurrence from one `sin_cos` per
/// phase (rounding grows like `m ε`, `m ≤` the truncation's extent), then
/// `Q = X₀ + Σ_j (a_j cos(k_j·θ) + b_j sin(k_j·θ))`.
struct TorusSynthesis {
    n: usize,
    /// Per harmonic `j`: `(|k₁|, |k₂|, sign k₁, sign k₂)`.
    terms: Vec<(usize, usize, f64, f64)>,
    x: Vec<f64>,
    omega: [f64; 2],
    phase2: f64,
    /// `(sin mθ_d, cos mθ_d)` for `m = 0 … extent_d`.
    trig: [Vec<(f64, f64)>; 2],
}

impl TorusSynthesis {
    fn new(set: &HarmonicSet, n: usize, x: &[f64], omega: [f64; 2], phase2: f64) -> Self {
        let sign = |k: i32| if k < 0 { -1.0 } else { 1.0 };
        let terms = set
            .harmonics()
            .iter()
            .map(|k| {
                let (m1, m2) = (k[0].unsigned_abs() as usize, k[1].unsigned_abs() as usize);
                (m1, m2, sign(k[0]), sign(k[1]))
            })
            .collect();
        let [e1, e2] = set.truncation().extent();
        TorusSynthesis {
            n,
            terms,
            x: x.to_vec(),
            omega,
            phase2,
            trig: [vec![(0.0, 1.0); e1 + 1], vec![(0.0, 1.0); e2 + 1]],
        }
    }

    /// `Q` at time `t` (s) into `q` (`n`).
    fn displacement(&mut self, t: f64, q: &mut [f64]) {
        let n = self.n;
        let theta = [self.omega[0] * t, self.omega[1] * t + self.phase2];
        for (table, th) in self.trig.iter_mut().zip(theta) {
            let (s1, c1) = th.sin_cos();
            for m in 1..table.len() {
                let (s, c) = table[m - 1];
                table[m] = (s * c1 + c * s1, c * c1 - s * s1);
            }
        }
        q.copy_from_slice(&self.x[..n]);
        for (ab, &(m1, m2, g1, g2)) in self.x[n..].chunks_exact(2 * n).zip(&self.terms) {
            let (s1, c1) = self.trig[0][m1];
            let (s2, c2) = self.trig[1][m2];
            let (s1, s2) = (s1 * g1, s2 * g2);
            let (s, c) = (s1 * c2 + c1 * s2, c1 * c2 - s1 * s2);
            let (a, b) = ab.split_at(n);
            for ((qi, ai), bi) in q.iter_mut().zip(a).zip(b) {
                *qi += ai * c + bi * s;
            }
        }
    }
}

/// The variational equations `Ẏ = A(t) Y` along the torus (state: the `2n × 2n` matrix `Y`,
/// column-major), `A = [[0, I], [−M⁻¹K, −M⁻¹D]]` from the shared first-order form
/// ([`LinearPart`]). The lower rows of `A` are held as one `n × 2n` block `[M⁻¹K | M⁻¹D]`
/// (row-major; the `M⁻¹D` half is constant), so that each column of `Ẏ` is `n` contiguous dot
/// products of length `2n`.
struct Variational<S> {
    system: S,
    n: usize,
    synthesis: TorusSynthesis,
    linear: LinearPart,
    q: Vec<f64>,
    f: Vec<f64>,
    k: Vec<f64>,
    minv_k: Vec<f64>,
    lower: Vec<f64>,
    evaluations: usize,
}

impl<S: SecondOrderSystem> Variational<S> {
    fn new(system: S, synthesis: TorusSynthesis, linear: LinearPart) -> Self {
        let n = synthesis.n;
        let mut lower = vec![0.0; 2 * n * n];
        for (row, md) in lower
            .chunks_exact_mut(2 * n)
            .zip(linear.minv_d().chunks_exact(n))
        {
            row[n..].copy_from_slice(md);
        }
        Variational {
            system,
            n,
            synthesis,
            linear,
            q: vec![0.0; n],
            f: vec![0.0; n],
            k: vec![0.0; n * n],
            minv_k: vec![0.0; n * n],
            lower,
            evaluations: 0,
        }
    }
}

impl<S: SecondOrderSystem> OdeSystem for Variational<S> {
    fn dim(&self) -> usize {
        4 * self.n * self.n
    }
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let n = self.n;
        self.synthesis.displacement(t, &mut self.q);
        self.system
            .restoring_force_and_stiffness(0.0, &self.q, &mut self.f, &mut self.k);
        self.evaluations += 1;
        self.linear.minv_times(&self.k, &mut self.minv_k);
        for (row, mk) in self
            .lower
            .chunks_exact_mut(2 * n)
            .zip(self.minv_k.chunks_exact(n))
        {
            row[..n].copy_from_slice(mk);
        }
        for (yc, dc) in y.chunks_exact(2 * n).zip(dydt.chunks_exact_mut(2 * n)) {
            let (top, bottom) = dc.split_at_mut(n);
            top.copy_from_slice(&yc[n..]);
            for (out, row) in bottom.iter_mut().zip(self.lower.chunks_exact(2 * n)) {
                let mut a = 0.0;
                for (r, v) in row.iter().zip(yc) {
                    a += r * v;
                }
                *out = -a;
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
    let synthesis = TorusSynthesis::new(qb.set(), n, x, omega, opts.phase2);
    let mut var = Variational::new(qb.system().clone(), synthesis, linear);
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
    let mut growth = StrobeGrowth::new(dim, opts.strobes);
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
            growth.push(&logs);
            if growth.settled(opts) {
                break;
            }
        }
    }
    let total = growth.strobes().max(1) as f64 * period;
    let mut exponents: Vec<f64> = growth.sums.iter().map(|v| v / total).collect();
    exponents.sort_by(|a, b| b.total_cmp(a));
    let max = exponents[0];
    Ok(LyapunovSpectrum {
        exponents,
        max,
        stable: max < 0.0,
        strobes: growth.strobes(),
        standard_error: growth.standard_error() / period,
        rhs_evaluations: var.evaluations,
    })
}

/// The log-growths `ln |R_ii|` of the averaged strobes: their sums and, per strobe, the
/// values (for the standard error of the running estimate).
struct StrobeGrowth {
    sums: Vec<f64>,
    history: Vec<Vec<f64>>,
}

impl StrobeGrowth {
    fn new(dim: usize, strobes: usize) -> Self {
        StrobeGrowth {
            sums: vec![0.0; dim],
            history: Vec::with_capacity(strobes),
        }
    }

    fn push(&mut self, logs: &[f64]) {
        self.sums.iter_mut().zip(logs).for_each(|(a, b)| *a += b);
        self.history.push(logs.to_vec());
    }

    fn strobes(&self) -> usize {
        self.history.len()
    }

    /// The direction of the largest sum (the largest exponent).
    fn leading(&self) -> usize {
        (0..self.sums.len())
            .max_by(|&a, &b| self.sums[a].total_cmp(&self.sums[b]))
            .unwrap_or(0)
    }

    /// Standard error of the leading direction's mean growth per strobe: the sample standard
    /// deviation of its per-strobe growths over `√m` (`m` strobes; 0 for fewer than two).
    fn standard_error(&self) -> f64 {
        let m = self.history.len();
        if m < 2 {
            return 0.0;
        }
        let c = self.leading();
        let mean = self.sums[c] / m as f64;
        let var = self
            .history
            .iter()
            .map(|g| (g[c] - mean).powi(2))
            .sum::<f64>()
            / (m - 1) as f64;
        (var / m as f64).sqrt()
    }

    /// The early end of [`LyapunovOptions::min_strobes`]: enough strobes, the leading sum beyond
    /// `confidence`, and its mean beyond `significance` standard errors.
    fn settled(&self, opts: &LyapunovOptions) -> bool {
        let m = self.history.len();
        if m < opts.min_strobes {
            return false;
        }
        let sum = self.sums[self.leading()];
        sum.abs() >= opts.confidence
            && (sum / m as f64).abs() >= opts.significance * self.standard_error()
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::qphbm::lattice::Truncation;

    /// Two coordinates with a full mass and velocity matrix and cubic springs (the stiffness
    /// depends on both coordinates).
    #[derive(Clone)]
    struct Coupled;

    impl SecondOrderSystem for Coupled {
        fn dim(&self) -> usize {
            2
        }
        fn mass(&self, out: &mut [f64]) {
            out.copy_from_slice(&[2.0, 0.3, 0.3, 1.5]);
        }
        fn velocity_matrix(&self, out: &mut [f64]) {
            out.copy_from_slice(&[0.2, 0.7, -0.7, 0.1]);
        }
        fn restoring_force(&self, t: f64, q: &[f64], f: &mut [f64]) {
            let mut k = [0.0; 4];
            self.restoring_force_and_stiffness(t, q, f, &mut k);
        }
        fn restoring_force_and_stiffness(&self, _t: f64, q: &[f64], f: &mut [f64], k: &mut [f64]) {
            let d = q[0] - q[1];
            f[0] = 3.0 * q[0] + d.powi(3);
            f[1] = 2.0 * q[1] - d.powi(3);
            let c = 3.0 * d * d;
            k.copy_from_slice(&[3.0 + c, -c, -c, 2.0 + c]);
        }
        fn excitation(&self, _t: f64, p: &mut [f64]) {
            p.fill(0.0);
        }
    }

    /// Coefficients of a torus with every harmonic present (not a solution: the right-hand
    /// side is defined for any torus).
    fn coefficients(set: &HarmonicSet, n: usize) -> Vec<f64> {
        (0..n * (2 * set.len() + 1))
            .map(|i| 0.3 * ((i as f64 * 0.737).sin() + 0.1))
            .collect()
    }

    /// The synthesis by the angle-addition recurrence equals the envelope module's
    /// reconstruction (one `sin_cos` per harmonic) to rounding.
    #[test]
    fn the_synthesis_matches_the_reconstruction() {
        let set = HarmonicSet::new(Truncation::Box { h1: 3, h2: 9 });
        let n = 2;
        let x = coefficients(&set, n);
        let omega = [1.3, 1.3 * std::f64::consts::SQRT_2];
        let mut synthesis = TorusSynthesis::new(&set, n, &x, omega, 0.4);
        let mut q = vec![0.0; n];
        for t in [0.0, 0.37, 5.1, 123.4] {
            synthesis.displacement(t, &mut q);
            let want = state_at(&set, n, &x, omega, 0.4, t);
            for i in 0..n {
                assert!(
                    (q[i] - want[i]).abs() < 1e-12,
                    "t = {t}: {} vs {}",
                    q[i],
                    want[i]
                );
            }
        }
    }

    /// The variational right-hand side is the shared first-order form's (the fundamental
    /// matrix transposed: column-major here, row-major there) at the torus state.
    #[test]
    fn the_variational_rhs_matches_the_first_order_form() {
        let set = HarmonicSet::new(Truncation::Diamond { h: 3 });
        let n = 2;
        let x = coefficients(&set, n);
        let omega = [0.9, 0.9 * 1.618_033_988_749_895];
        let linear = LinearPart::of(&Coupled).unwrap();
        let mut var = Variational::new(
            Coupled,
            TorusSynthesis::new(&set, n, &x, omega, 0.0),
            linear,
        );
        let mut form = FirstOrderForm::new(Coupled);
        form.set_variational(true);
        let dim = 2 * n;
        let y: Vec<f64> = (0..dim * dim).map(|i| (i as f64 * 1.31).cos()).collect();
        for t in [0.0, 0.8, 7.7] {
            let mut dy = vec![0.0; dim * dim];
            var.rhs(t, &y, &mut dy);
            let mut state = state_at(&set, n, &x, omega, 0.0, t);
            // Φ row-major = Yᵀ
            state.extend((0..dim * dim).map(|rc| y[(rc % dim) * dim + rc / dim]));
            let mut ds = vec![0.0; state.len()];
            form.rhs(t, &state, &mut ds);
            for r in 0..dim {
                for c in 0..dim {
                    let (a, b) = (dy[c * dim + r], ds[dim + r * dim + c]);
                    assert!(
                        (a - b).abs() < 1e-12 * b.abs().max(1.0),
                        "t = {t}, ({r}, {c}): {a} vs {b}"
                    );
                }
            }
        }
        assert_eq!(var.evaluations, 3);
    }

    /// The standard error of the leading direction's growth and the early end on it.
    #[test]
    fn the_early_end_needs_strobes_size_and_significance() {
        let mut g = StrobeGrowth::new(2, 8);
        // leading direction: growths 1, 3, 1, 3 (mean 2, sample sd 2/√3, se 1/√3)
        for v in [1.0, 3.0, 1.0, 3.0] {
            g.push(&[v, -5.0]);
        }
        assert_eq!(g.strobes(), 4);
        assert!((g.standard_error() - 1.0 / 3f64.sqrt()).abs() < 1e-15);
        let opts = |min_strobes, confidence, significance| LyapunovOptions {
            min_strobes,
            confidence,
            significance,
            ..Default::default()
        };
        // mean 2 = 3.46 standard errors, sum 8
        assert!(g.settled(&opts(4, 8.0, 3.4)));
        assert!(!g.settled(&opts(4, 8.0, 3.5)));
        assert!(!g.settled(&opts(4, 8.1, 0.0)));
        assert!(!g.settled(&opts(5, 0.0, 0.0)));
        assert!(
            !g.settled(&LyapunovOptions::default()),
            "the default averages every strobe"
        );
    }
}
