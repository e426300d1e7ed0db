//! Reference problems with known answers, for tests, examples and timing.
//!
//! * [`Duffing`]: `μ q̈ + d q̇ + κ q + γ q³ = P cos Ωt` with the single-term harmonic balance
//!   frequency response `[(κ − μΩ² + ¾γa²)² + (dΩ)²] a² = P²` and its folds.
//! * [`LinearTwoDof`]: a linear 2-dof system under multi-harmonic forcing with its exact
//!   steady-state response from the complex FRF `(K − w²M + iwD)⁻¹`.
//! * [`TwoDofNonlinear`]: a 2-dof system with cubic and quadratic springs, a parametric
//!   (phase-dependent) stiffness, a constant load, optionally gyroscopic `D(Ω)` and an
//!   unbalance load `∝ Ω²`; used to check Jacobians.
//!
//! All quantities are dimensionless (consistent units).
//!
//! # References
//!
//! * M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019,
//!   ch. 1 and 2 (Duffing oscillator, single-term HB).
//! * A. H. Nayfeh, D. T. Mook, *Nonlinear Oscillations*, Wiley 1979, ch. 4 (Duffing FRC,
//!   super-harmonic resonances).

use faer::c64;

use crate::numerics::hbm::forced::PeriodicallyForced;
use crate::numerics::problem::SecondOrderSystem;

/// Duffing oscillator `μ q̈ + d q̇ + κ q + γ q³ = P cos Ωt` (`n = 1`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Duffing {
    /// Mass `μ`.
    pub mass: f64,
    /// Viscous damping `d`.
    pub damping: f64,
    /// Linear stiffness `κ`.
    pub stiffness: f64,
    /// Cubic stiffness `γ`.
    pub cubic: f64,
    /// Forcing amplitude `P`.
    pub force: f64,
    omega: f64,
}

impl Duffing {
    /// A Duffing oscillator, excitation frequency initially 1.
    pub fn new(mass: f64, damping: f64, stiffness: f64, cubic: f64, force: f64) -> Self {
        Self {
            mass,
            damping,
            stiffness,
            cubic,
            force,
            omega: 1.0,
        }
    }

    /// Coefficients `[c3, c2, c1, c0]` of the single-term FRC as a cubic in `z = a²`:
    /// `c² z³ + 2Ac z² + (A² + d²Ω²) z − P² = 0`, `A = κ − μΩ²`, `c = ¾γ`.
    fn frc_cubic(&self, omega: f64) -> [f64; 4] {
        let a = self.stiffness - self.mass * omega * omega;
        let c = 0.75 * self.cubic;
        let dw = self.damping * omega;
        [
            c * c,
            2.0 * a * c,
            a * a + dw * dw,
            -self.force * self.force,
        ]
    }

    /// First-harmonic amplitudes `a > 0` of the single-term harmonic balance at `Ω`,
    /// ascending (one or three values).
    pub fn single_term_amplitudes(&self, omega: f64) -> Vec<f64> {
        let [c3, c2, c1, c0] = self.frc_cubic(omega);
        let mut z: Vec<f64> = if c3 == 0.0 {
            vec![-c0 / c1]
        } else {
            real_cubic_roots(c3, c2, c1, c0)
        };
        z.retain(|v| *v > 0.0);
        z.sort_by(f64::total_cmp);
        z.iter().map(|v| v.sqrt()).collect()
    }

    /// Frequencies of the folds of the single-term FRC in `(omega_min, omega_max)`: the
    /// zeros of the discriminant of the cubic in `a²`, bracketed on `scan` intervals and
    /// bisected to machine precision.
    pub fn single_term_folds(&self, omega_min: f64, omega_max: f64, scan: usize) -> Vec<f64> {
        let disc = |w: f64| {
            let [a, b, c, d] = self.frc_cubic(w);
            18.0 * a * b * c * d - 4.0 * b.powi(3) * d + b * b * c * c
                - 4.0 * a * c.powi(3)
                - 27.0 * a * a * d * d
        };
        let mut folds = Vec::new();
        let h = (omega_max - omega_min) / scan as f64;
        for i in 0..scan {
            let (mut lo, mut hi) = (omega_min + i as f64 * h, omega_min + (i + 1) as f64 * h);
            let (flo, fhi) = (disc(lo), disc(hi));
            if flo * fhi >= 0.0 {
                continue;
            }
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if disc(mid) * flo > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            folds.push(0.5 * (lo + hi));
        }
        folds
    }
}

/// Real roots of `a z³ + b z² + c z + d` (`a ≠ 0`), polished by Newton's method.
fn real_cubic_roots(a: f64, b: f64, c: f64, d: f64) -> Vec<f64> {
    let (b, c, d) = (b / a, c / a, d / a);
    let p = c - b * b / 3.0;
    let q = 2.0 * b.powi(3) / 27.0 - b * c / 3.0 + d;
    let shift = -b / 3.0;
    let disc = (q / 2.0).powi(2) + (p / 3.0).powi(3);
    let mut roots = if disc > 0.0 {
        let s = disc.sqrt();
        vec![(-q / 2.0 + s).cbrt() + (-q / 2.0 - s).cbrt() + shift]
    } else {
        let r = (-p / 3.0).sqrt();
        let phi = if r > 0.0 {
            (-q / (2.0 * r.powi(3))).clamp(-1.0, 1.0).acos()
        } else {
            0.0
        };
        (0..3)
            .map(|k| 2.0 * r * ((phi + 2.0 * std::f64::consts::PI * k as f64) / 3.0).cos() + shift)
            .collect()
    };
    for z in &mut roots {
        for _ in 0..3 {
            let f = ((*z + b) * *z + c) * *z + d;
            let df = (3.0 * *z + 2.0 * b) * *z + c;
            if df != 0.0 {
                *z -= f / df;
            }
        }
    }
    roots
}

impl SecondOrderSystem for Duffing {
    fn dim(&self) -> usize {
        1
    }
    fn mass(&self, out: &mut [f64]) {
        out[0] = self.mass;
    }
    fn velocity_matrix(&self, out: &mut [f64]) {
        out[0] = self.damping;
    }
    fn restoring_force(&self, _t: f64, q: &[f64], f: &mut [f64]) {
        f[0] = self.stiffness * q[0] + self.cubic * q[0].powi(3);
    }
    fn restoring_force_and_stiffness(&self, t: f64, q: &[f64], f: &mut [f64], k: &mut [f64]) {
        self.restoring_force(t, q, f);
        k[0] = self.stiffness + 3.0 * self.cubic * q[0] * q[0];
    }
    fn excitation(&self, t: f64, p: &mut [f64]) {
        p[0] = self.force * (self.omega * t).cos();
    }
}

impl PeriodicallyForced for Duffing {
    fn set_frequency(&mut self, omega: f64) {
        self.omega = omega;
    }
    fn frequency(&self) -> f64 {
        self.omega
    }
}

/// Linear 2-dof system `M q̈ + D q̇ + K q = Σ_k (Fck cos kΩt + Fsk sin kΩt)`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearTwoDof {
    /// Mass matrix, row-major.
    pub mass: [f64; 4],
    /// Damping matrix, row-major.
    pub damping: [f64; 4],
    /// Stiffness matrix, row-major.
    pub stiffness: [f64; 4],
    /// Forcing harmonics `(k, Fck, Fsk)`.
    pub forcing: Vec<(usize, [f64; 2], [f64; 2])>,
    omega: f64,
}

impl LinearTwoDof {
    /// A default test case: coupled masses with non-proportional damping, forced at the
    /// first and third harmonic.
    pub fn example() -> Self {
        Self {
            mass: [1.0, 0.0, 0.0, 0.5],
            damping: [0.06, -0.02, -0.02, 0.03],
            stiffness: [2.0, -1.0, -1.0, 1.5],
            forcing: vec![(1, [1.0, 0.2], [0.0, -0.5]), (3, [0.1, 0.0], [0.0, 0.3])],
            omega: 1.0,
        }
    }

    /// Exact steady-state coefficients `(Qck, Qsk)` of harmonic `k` at `Ω` (zero if that
    /// harmonic is not forced): `Ẑ = (K − w²M + iwD)⁻¹ (Fck − i Fsk)`, `w = kΩ`,
    /// `Qck = Re Ẑ`, `Qsk = −Im Ẑ`.
    pub fn exact_harmonic(&self, omega: f64, k: usize) -> ([f64; 2], [f64; 2]) {
        let mut qc = [0.0; 2];
        let mut qs = [0.0; 2];
        for (kk, fc, fs) in &self.forcing {
            if *kk != k {
                continue;
            }
            let w = k as f64 * omega;
            let h = |i: usize| {
                c64::new(
                    self.stiffness[i] - w * w * self.mass[i],
                    w * self.damping[i],
                )
            };
            let (a, b, c, d) = (h(0), h(1), h(2), h(3));
            let det = a * d - b * c;
            let f0 = c64::new(fc[0], -fs[0]);
            let f1 = c64::new(fc[1], -fs[1]);
            let z0 = (d * f0 - b * f1) / det;
            let z1 = (a * f1 - c * f0) / det;
            qc[0] += z0.re;
            qc[1] += z1.re;
            qs[0] -= z0.im;
            qs[1] -= z1.im;
        }
        (qc, qs)
    }
}

impl SecondOrderSystem for LinearTwoDof {
    fn dim(&self) -> usize {
        2
    }
    fn mass(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.mass);
    }
    fn velocity_matrix(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.damping);
    }
    fn restoring_force(&self, _t: f64, q: &[f64], f: &mut [f64]) {
        f[0] = self.stiffness[0] * q[0] + self.stiffness[1] * q[1];
        f[1] = self.stiffness[2] * q[0] + self.stiffness[3] * q[1];
    }
    fn restoring_force_and_stiffness(&self, t: f64, q: &[f64], f: &mut [f64], k: &mut [f64]) {
        self.restoring_force(t, q, f);
        k.copy_from_slice(&self.stiffness);
    }
    fn excitation(&self, t: f64, p: &mut [f64]) {
        p.fill(0.0);
        for (k, fc, fs) in &self.forcing {
            let phase = *k as f64 * self.omega * t;
            let (s, c) = phase.sin_cos();
            for i in 0..2 {
                p[i] += fc[i] * c + fs[i] * s;
            }
        }
    }
}

impl PeriodicallyForced for LinearTwoDof {
    fn set_frequency(&mut self, omega: f64) {
        self.omega = omega;
    }
    fn frequency(&self) -> f64 {
        self.omega
    }
}

/// Nonlinear 2-dof test system:
///
/// ```text
/// M = [[1, 0.1], [0.1, 0.8]],  D = [[0.05, 0.01], [0.01, 0.04]] + Ω g [[0, 1], [−1, 0]],
/// f1 = 2 q1 − q2 + γ1 q1³ + γ12 (q1 − q2)³ + ε cos(Ωt) q1,
/// f2 = −q1 + 1.5 q2 − γ12 (q1 − q2)³ + β q2²,
/// p  = [P1 cos Ωt + p0, P2 sin Ωt] + u Ω² [cos Ωt, sin Ωt].
/// ```
///
/// With `g = u = 0` it satisfies the phase-only assumption of
/// [`FrequencyDerivative::PhaseOnly`](crate::numerics::hbm::harmonic_balance::FrequencyDerivative::PhaseOnly).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoDofNonlinear {
    /// Cubic spring on coordinate 1, `γ1`.
    pub cubic1: f64,
    /// Cubic coupling spring, `γ12`.
    pub cubic12: f64,
    /// Quadratic spring on coordinate 2, `β`.
    pub quadratic2: f64,
    /// Parametric stiffness amplitude `ε`.
    pub parametric: f64,
    /// Harmonic loads `P1`, `P2`.
    pub loads: [f64; 2],
    /// Constant load `p0` on coordinate 1.
    pub static_load: f64,
    /// Gyroscopic coefficient `g` (`D` grows with `Ω`).
    pub gyroscopic: f64,
    /// Unbalance coefficient `u` (load `u Ω²`).
    pub unbalance: f64,
    omega: f64,
}

impl TwoDofNonlinear {
    /// A phase-only example (no gyroscopic or unbalance terms).
    pub fn example() -> Self {
        Self {
            cubic1: 0.3,
            cubic12: 0.2,
            quadratic2: 0.15,
            parametric: 0.1,
            loads: [0.4, 0.2],
            static_load: 0.05,
            gyroscopic: 0.0,
            unbalance: 0.0,
            omega: 1.0,
        }
    }
}

impl SecondOrderSystem for TwoDofNonlinear {
    fn dim(&self) -> usize {
        2
    }
    fn mass(&self, out: &mut [f64]) {
        out.copy_from_slice(&[1.0, 0.1, 0.1, 0.8]);
    }
    fn velocity_matrix(&self, out: &mut [f64]) {
        let g = self.gyroscopic * self.omega;
        out.copy_from_slice(&[0.05, 0.01 + g, 0.01 - g, 0.04]);
    }
    fn restoring_force(&self, t: f64, q: &[f64], f: &mut [f64]) {
        let u = q[0] - q[1];
        let par = self.parametric * (self.omega * t).cos();
        f[0] =
            2.0 * q[0] - q[1] + self.cubic1 * q[0].powi(3) + self.cubic12 * u.powi(3) + par * q[0];
        f[1] = -q[0] + 1.5 * q[1] - self.cubic12 * u.powi(3) + self.quadratic2 * q[1] * q[1];
    }
    fn restoring_force_and_stiffness(&self, t: f64, q: &[f64], f: &mut [f64], k: &mut [f64]) {
        self.restoring_force(t, q, f);
        let u = q[0] - q[1];
        let c = 3.0 * self.cubic12 * u * u;
        let par = self.parametric * (self.omega * t).cos();
        k[0] = 2.0 + 3.0 * self.cubic1 * q[0] * q[0] + c + par;
        k[1] = -1.0 - c;
        k[2] = -1.0 - c;
        k[3] = 1.5 + c + 2.0 * self.quadratic2 * q[1];
    }
    fn excitation(&self, t: f64, p: &mut [f64]) {
        let (s, c) = (self.omega * t).sin_cos();
        let ub = self.unbalance * self.omega * self.omega;
        p[0] = self.loads[0] * c + self.static_load + ub * c;
        p[1] = self.loads[1] * s + ub * s;
    }
}

impl PeriodicallyForced for TwoDofNonlinear {
    fn set_frequency(&mut self, omega: f64) {
        self.omega = omega;
    }
    fn frequency(&self) -> f64 {
        self.omega
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_roots_and_single_term_frc() {
        let r = real_cubic_roots(1.0, -6.0, 11.0, -6.0);
        let mut r = r.clone();
        r.sort_by(f64::total_cmp);
        for (a, b) in r.iter().zip([1.0, 2.0, 3.0]) {
            assert!((a - b).abs() < 1e-12);
        }
        let duff = Duffing::new(1.0, 0.05, 1.0, 0.1, 0.18);
        for w in [0.5, 1.0, 1.3, 1.5, 1.6] {
            for a in duff.single_term_amplitudes(w) {
                let lhs = ((1.0 - w * w + 0.075 * a * a).powi(2) + (0.05 * w).powi(2)) * a * a;
                assert!((lhs - 0.18f64.powi(2)).abs() < 1e-12, "Ω={w} a={a}");
            }
        }
        assert_eq!(duff.single_term_amplitudes(1.2).len(), 3);
        assert_eq!(duff.single_term_amplitudes(0.5).len(), 1);
        let folds = duff.single_term_folds(0.5, 2.5, 400);
        assert_eq!(folds.len(), 2, "{folds:?}");
    }
}
