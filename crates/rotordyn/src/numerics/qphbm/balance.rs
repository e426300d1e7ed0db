//! Quasi-periodic harmonic balance of `M q̈ + D q̇ + f(q) = p(Ω₁t, Ω₂t)`.
//!
//! # Formulation
//!
//! The steady response is sought as a function on the torus, `q(t) = Q(Ω₁t, Ω₂t)`, truncated
//! to a [`HarmonicSet`] (layout in [`super::lattice`]). With `w_k = k₁Ω₁ + k₂Ω₂` the time
//! derivative acts on harmonic `k` as in the periodic case with `kω` replaced by `w_k`, so
//!
//! ```text
//! R(X, Ω₂) = S(Ω₂) X + F_nl(X) − P,   S_k = [[−w_k² M, w_k D], [−w_k D, −w_k² M]]
//! ```
//!
//! on `(Qc_k, Qs_k)` (zero on the mean), `F_nl` the 2-D AFT coefficients of `f(Q(θ_j))` on the
//! grid and `P` those of `p(θ_j)`. Both frequencies are imposed: no phase condition and no
//! frequency unknown. The continuation parameter is `Ω₂` at fixed `Ω₁`;
//! `∂R/∂Ω₂ = S'(Ω₂) X` with `∂w_k/∂Ω₂ = k₂` (the contract of [`QuasiPeriodicallyForced`]).
//! `∂F_nl/∂X` is analytic: block `(i, c)` is the Galerkin matrix of `∂f_i/∂q_c(θ)`
//! ([`Aft2::product_matrix`]). Jacobians are dense and row-major.
//!
//! # Conditioning
//!
//! Near a rational ratio `Ω₂/Ω₁ = p/q` some `w_k` of the set are small (small divisors): the
//! inertia and damping of those harmonics vanish and the stiffness alone must carry them.
//! [`QuasiPeriodicBalance::conditioning`] reports the smallest divisor, the pivot ratio of
//! the Jacobian's LU factors, the share of the outer shell of harmonics in the solution and
//! the residual re-evaluated on a grid twice as fine in each direction (aliasing of the
//! non-smooth contact law).
//!
//! # References
//!
//! * M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019,
//!   ch. 2.7 and 4.3.
//! * L. Guillot, A. Lazarus, O. Thomas, C. Vergez, B. Cochelin, *A purely frequency based
//!   Floquet–Hill formulation…*, J. Comput. Phys. 416 (2020).

use super::aft2::Aft2;
use super::forced::QuasiPeriodicallyForced;
use super::lattice::{cos_index, sin_index, HarmonicSet, Truncation};
use crate::numerics::continuation::ContinuationProblem;
use crate::numerics::linalg::{norm2, DenseLu, NewtonFailure};

/// Failures of the fixed-frequency Newton solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum QpError {
    /// Newton did not reach the tolerance.
    #[error("quasi-periodic harmonic balance did not converge at Ω₂ = {omega2} in {iterations} iterations (|R| = {residual_norm:e})")]
    NotConverged {
        /// Continued frequency.
        omega2: f64,
        /// Iterations performed.
        iterations: usize,
        /// Residual norm reached.
        residual_norm: f64,
    },
    /// The Jacobian was numerically singular.
    #[error("singular quasi-periodic harmonic balance Jacobian at Ω₂ = {omega2}")]
    SingularJacobian {
        /// Continued frequency.
        omega2: f64,
    },
}

/// Conditioning indicators of a solution (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditioning {
    /// Smallest `|k₁Ω₁ + k₂Ω₂|` over the set (rad per unit time).
    pub min_divisor: f64,
    /// The harmonic where it occurs.
    pub min_divisor_harmonic: [i32; 2],
    /// Ratio of the smallest to the largest pivot of the Jacobian's LU factors.
    pub pivot_ratio: f64,
    /// Share of the outer shell of harmonics in the solution norm.
    pub shell_share: f64,
    /// Residual norm (scaled) re-evaluated on the grid twice as fine in each direction.
    pub fine_residual: f64,
}

/// Quasi-periodic harmonic balance of a [`QuasiPeriodicallyForced`] system.
#[derive(Debug, Clone)]
pub struct QuasiPeriodicBalance<S: QuasiPeriodicallyForced> {
    system: S,
    n: usize,
    set: HarmonicSet,
    aft: Aft2,
    omega1: f64,
    residual_scale: f64,
    cached_omega2: Option<f64>,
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
    f_coeff: Vec<f64>,
}

impl<S: QuasiPeriodicallyForced> QuasiPeriodicBalance<S> {
    /// The balance of `system` on `truncation` at the fixed first frequency `omega1`, with the
    /// grid `N_i = fft_friendly_even(oversampling·(2 max|k_i| + 1))`.
    ///
    /// ```
    /// use rotordyn::numerics::qphbm::{QuasiPeriodicBalance, Truncation};
    /// use rotordyn::numerics::qphbm::reference::QpDuffing;
    /// let duffing = QpDuffing::new(1.0, 0.1, 1.0, 0.5, [0.1, 0.05]);
    /// let mut qb = QuasiPeriodicBalance::new(duffing, Truncation::Diamond { h: 3 }, 3, 0.7);
    /// let mut x = qb.linearized_guess(1.3).unwrap();
    /// qb.solve(&mut x, 1.3, 1e-12, 20).unwrap();
    /// assert!(qb.conditioning(&x, 1.3).fine_residual < 1e-6);
    /// ```
    pub fn new(system: S, truncation: Truncation, oversampling: usize, omega1: f64) -> Self {
        let aft = Aft2::with_oversampling(HarmonicSet::new(truncation), oversampling);
        Self::from_aft(system, aft, omega1)
    }

    /// The balance on an explicit `n1 × n2` grid.
    pub fn with_grid(system: S, truncation: Truncation, n1: usize, n2: usize, omega1: f64) -> Self {
        Self::from_aft(
            system,
            Aft2::new(HarmonicSet::new(truncation), n1, n2),
            omega1,
        )
    }

    fn from_aft(system: S, aft: Aft2, omega1: f64) -> Self {
        let n = system.dim();
        let set = aft.set().clone();
        let nc = set.coefficients();
        let np = aft.points();
        Self {
            system,
            n,
            set,
            omega1,
            residual_scale: 1.0,
            cached_omega2: None,
            mass: vec![0.0; n * n],
            velocity_matrix: vec![0.0; n * n],
            forcing: vec![0.0; n * nc],
            q_samples: vec![0.0; np * n],
            f_samples: vec![0.0; np * n],
            k_samples: vec![0.0; np * n * n],
            g_column: vec![0.0; np],
            g_block: vec![0.0; nc * nc],
            f_coeff: vec![0.0; n * nc],
            aft,
        }
    }

    /// Divides residual and Jacobians by `scale > 0` (a typical force).
    pub fn set_residual_scale(&mut self, scale: f64) {
        assert!(
            scale > 0.0 && scale.is_finite(),
            "residual scale must be > 0"
        );
        self.residual_scale = scale;
    }

    /// The residual scale.
    pub fn residual_scale(&self) -> f64 {
        self.residual_scale
    }

    /// The fixed first frequency `Ω₁`.
    pub fn omega1(&self) -> f64 {
        self.omega1
    }

    /// Number of coordinates `n`.
    pub fn coordinates(&self) -> usize {
        self.n
    }

    /// The harmonic set.
    pub fn set(&self) -> &HarmonicSet {
        &self.set
    }

    /// AFT grid `(N₁, N₂)`.
    pub fn grid(&self) -> (usize, usize) {
        self.aft.grid()
    }

    /// Number of unknowns `n(2|K| + 1)`.
    pub fn unknowns(&self) -> usize {
        self.n * self.set.coefficients()
    }

    /// The wrapped system.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// The wrapped system, mutably (the cached `M`, `D`, `P` are refreshed on next use).
    pub fn system_mut(&mut self) -> &mut S {
        self.cached_omega2 = None;
        &mut self.system
    }

    /// `w_k = k₁Ω₁ + k₂Ω₂` of harmonic `k`.
    pub fn frequency_of(&self, k: [i32; 2], omega2: f64) -> f64 {
        k[0] as f64 * self.omega1 + k[1] as f64 * omega2
    }

    /// `M` and the velocity matrix `D` (damping plus gyroscopic terms, row-major) at `Ω₂`.
    pub fn linear_matrices(&mut self, omega2: f64) -> (&[f64], &[f64]) {
        self.update(omega2);
        (&self.mass, &self.velocity_matrix)
    }

    fn update(&mut self, omega2: f64) {
        if self.cached_omega2 == Some(omega2) {
            return;
        }
        self.system.set_frequencies([self.omega1, omega2]);
        self.system.mass(&mut self.mass);
        self.system.velocity_matrix(&mut self.velocity_matrix);
        let n = self.n;
        for j in 0..self.aft.points() {
            let th = self.aft.phase(j);
            self.system
                .torus_excitation(th, &mut self.f_samples[j * n..(j + 1) * n]);
        }
        self.aft
            .to_frequency_multi(n, &self.f_samples, &mut self.forcing);
        self.cached_omega2 = Some(omega2);
    }

    /// Adds `S(Ω₂) x` (or `∂S/∂Ω₂ · x`) to `r`.
    fn add_linear(&self, x: &[f64], omega2: f64, derivative: bool, r: &mut [f64]) {
        let n = self.n;
        for (h, k) in self.set.harmonics().iter().enumerate() {
            let w = self.frequency_of(*k, omega2);
            let (a, b) = if derivative {
                let dk = k[1] as f64;
                (-2.0 * w * dk, dk)
            } else {
                (-w * w, w)
            };
            let (c0, s0) = (cos_index(h) * n, sin_index(h) * n);
            for i in 0..n {
                let (mut rc, mut rs) = (0.0, 0.0);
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

    fn raw_residual(&mut self, x: &[f64], omega2: f64, r: &mut [f64], stiffness: bool) {
        let m = self.unknowns();
        assert_eq!(x.len(), m, "QP HBM: x must have n(2|K|+1) = {m} entries");
        assert_eq!(r.len(), m, "QP HBM: r must have n(2|K|+1) = {m} entries");
        self.update(omega2);
        let n = self.n;
        r.fill(0.0);
        self.add_linear(x, omega2, false, r);
        self.aft.to_time_multi(n, x, &mut self.q_samples);
        for j in 0..self.aft.points() {
            let q = &self.q_samples[j * n..(j + 1) * n];
            let f = &mut self.f_samples[j * n..(j + 1) * n];
            if stiffness {
                let k = &mut self.k_samples[j * n * n..(j + 1) * n * n];
                self.system.restoring_force_and_stiffness(0.0, q, f, k);
            } else {
                self.system.restoring_force(0.0, q, f);
            }
        }
        self.aft
            .to_frequency_multi(n, &self.f_samples, &mut self.f_coeff);
        for ((ri, fi), pi) in r.iter_mut().zip(&self.f_coeff).zip(&self.forcing) {
            *ri += fi - pi;
        }
    }

    /// The residual `R(X, Ω₂)` divided by the residual scale.
    pub fn residual(&mut self, x: &[f64], omega2: f64, r: &mut [f64]) {
        self.raw_residual(x, omega2, r, false);
        let s = 1.0 / self.residual_scale;
        r.iter_mut().for_each(|v| *v *= s);
    }

    /// Residual, `∂R/∂X` (row-major `m²`) and `∂R/∂Ω₂`, divided by the residual scale.
    pub fn residual_and_jacobian(
        &mut self,
        x: &[f64],
        omega2: f64,
        r: &mut [f64],
        jx: &mut [f64],
        jomega: &mut [f64],
    ) {
        let m = self.unknowns();
        assert_eq!(jx.len(), m * m, "QP HBM: jx must have m² entries");
        assert_eq!(jomega.len(), m, "QP HBM: jomega must have m entries");
        self.raw_residual(x, omega2, r, true);
        let n = self.n;
        let nc = self.set.coefficients();
        let np = self.aft.points();
        jx.fill(0.0);
        for i in 0..n {
            for c in 0..n {
                let mut nonzero = false;
                for j in 0..np {
                    let v = self.k_samples[j * n * n + i * n + c];
                    self.g_column[j] = v;
                    nonzero |= v != 0.0;
                }
                if !nonzero {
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
        for (h, k) in self.set.harmonics().iter().enumerate() {
            let w = self.frequency_of(*k, omega2);
            let (c0, s0) = (cos_index(h) * n, sin_index(h) * n);
            for i in 0..n {
                for j in 0..n {
                    let (mij, dij) = (self.mass[i * n + j], self.velocity_matrix[i * n + j]);
                    jx[(c0 + i) * m + c0 + j] -= w * w * mij;
                    jx[(c0 + i) * m + s0 + j] += w * dij;
                    jx[(s0 + i) * m + c0 + j] -= w * dij;
                    jx[(s0 + i) * m + s0 + j] -= w * w * mij;
                }
            }
        }
        jomega.fill(0.0);
        self.add_linear(x, omega2, true, jomega);
        let s = 1.0 / self.residual_scale;
        r.iter_mut().for_each(|v| *v *= s);
        jx.iter_mut().for_each(|v| *v *= s);
        jomega.iter_mut().for_each(|v| *v *= s);
    }

    /// Newton at fixed `Ω₂` from `x` (overwritten); converged when the scaled residual norm
    /// is `≤ tol`. Returns the iterations used.
    ///
    /// # Errors
    ///
    /// [`QpError::NotConverged`], [`QpError::SingularJacobian`].
    pub fn solve(
        &mut self,
        x: &mut [f64],
        omega2: f64,
        tol: f64,
        max_iter: usize,
    ) -> Result<usize, QpError> {
        crate::numerics::continuation::solve_at(self, x, omega2, tol, max_iter).map_err(|f| match f
        {
            NewtonFailure::NotConverged {
                iterations,
                residual_norm,
            } => QpError::NotConverged {
                omega2,
                iterations,
                residual_norm,
            },
            NewtonFailure::Singular => QpError::SingularJacobian { omega2 },
        })
    }

    /// One Newton step from `X = 0`: the response of the system linearised about `q = 0`.
    ///
    /// # Errors
    ///
    /// [`QpError::SingularJacobian`].
    pub fn linearized_guess(&mut self, omega2: f64) -> Result<Vec<f64>, QpError> {
        crate::numerics::continuation::linear_guess(self, omega2)
            .ok_or(QpError::SingularJacobian { omega2 })
    }

    /// Share of the outer shell of harmonics ([`Truncation::on_shell`]) in the norm of all
    /// coefficients (the mean excluded from the shell); 0 for `X = 0`.
    pub fn shell_share(&self, x: &[f64]) -> f64 {
        let n = self.n;
        let t = self.set.truncation();
        let (mut hi, mut all) = (0.0, 0.0);
        for (idx, v) in x.iter().enumerate() {
            let k = self.set.harmonic_of(idx / n);
            all += v * v;
            if idx / n > 0 && t.on_shell(k) {
                hi += v * v;
            }
        }
        if all > 0.0 {
            (hi / all).sqrt()
        } else {
            0.0
        }
    }
}

impl<S: QuasiPeriodicallyForced + Clone> QuasiPeriodicBalance<S> {
    /// The scaled residual norm of `x` re-evaluated on a grid twice as fine in each direction.
    pub fn fine_residual(&self, x: &[f64], omega2: f64) -> f64 {
        let (n1, n2) = self.aft.grid();
        let mut fine = Self::from_aft(
            self.system.clone(),
            Aft2::new(self.set.clone(), 2 * n1, 2 * n2),
            self.omega1,
        );
        fine.residual_scale = self.residual_scale;
        let mut r = vec![0.0; x.len()];
        fine.residual(x, omega2, &mut r);
        norm2(&r)
    }

    /// The conditioning indicators at a solution `x`.
    pub fn conditioning(&mut self, x: &[f64], omega2: f64) -> Conditioning {
        let m = self.unknowns();
        let mut r = vec![0.0; m];
        let mut jx = vec![0.0; m * m];
        let mut jw = vec![0.0; m];
        self.residual_and_jacobian(x, omega2, &mut r, &mut jx, &mut jw);
        let pivot_ratio = DenseLu::new(&jx, m).pivot_ratio();
        let (mut min_divisor, mut at) = (f64::INFINITY, [0, 0]);
        for k in self.set.harmonics() {
            let w = self.frequency_of(*k, omega2).abs();
            if w < min_divisor {
                min_divisor = w;
                at = *k;
            }
        }
        Conditioning {
            min_divisor,
            min_divisor_harmonic: at,
            pivot_ratio,
            shell_share: self.shell_share(x),
            fine_residual: self.fine_residual(x, omega2),
        }
    }
}

impl<S: QuasiPeriodicallyForced> ContinuationProblem for QuasiPeriodicBalance<S> {
    fn dim(&self) -> usize {
        self.unknowns()
    }
    fn residual(&mut self, x: &[f64], lambda: f64, r: &mut [f64]) {
        QuasiPeriodicBalance::residual(self, x, lambda, r);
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
