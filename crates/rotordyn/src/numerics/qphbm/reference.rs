//! Reference problems under two-frequency excitation, for tests, examples and benches.
//!
//! * [`QpDuffing`]: `μ q̈ + d q̇ + κ q + γ q³ = P₁ cos θ₁ + P₂ cos θ₂`;
//! * [`QpLinear`]: a linear n-dof system `M q̈ + D q̇ + K q = F₁ cos θ₁ + F₂ sin θ₂`, whose
//!   steady response is the superposition of the two exact FRF responses
//!   ([`QpLinear::exact_response`]).

use faer::c64;

use super::forced::QuasiPeriodicallyForced;
use crate::numerics::problem::SecondOrderSystem;

/// Duffing oscillator under two harmonic loads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpDuffing {
    /// Mass `μ`.
    pub mass: f64,
    /// Damping `d`.
    pub damping: f64,
    /// Linear stiffness `κ`.
    pub stiffness: f64,
    /// Cubic stiffness `γ`.
    pub cubic: f64,
    /// Load amplitudes `[P₁, P₂]`.
    pub force: [f64; 2],
    omega: [f64; 2],
}

impl QpDuffing {
    /// A Duffing oscillator; frequencies initially `[1, 1]`.
    pub fn new(mass: f64, damping: f64, stiffness: f64, cubic: f64, force: [f64; 2]) -> Self {
        Self {
            mass,
            damping,
            stiffness,
            cubic,
            force,
            omega: [1.0, 1.0],
        }
    }
}

impl SecondOrderSystem for QpDuffing {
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
        self.torus_excitation([self.omega[0] * t, self.omega[1] * t], p);
    }
}

impl QuasiPeriodicallyForced for QpDuffing {
    fn set_frequencies(&mut self, omega: [f64; 2]) {
        self.omega = omega;
    }
    fn frequencies(&self) -> [f64; 2] {
        self.omega
    }
    fn torus_excitation(&self, theta: [f64; 2], p: &mut [f64]) {
        p[0] = self.force[0] * theta[0].cos() + self.force[1] * theta[1].cos();
    }
}

/// Linear system `M q̈ + D q̇ + K q = F₁ cos θ₁ + F₂ sin θ₂` (row-major matrices).
#[derive(Debug, Clone, PartialEq)]
pub struct QpLinear {
    /// Number of coordinates.
    pub n: usize,
    /// Mass matrix.
    pub mass: Vec<f64>,
    /// Velocity matrix (damping, possibly gyroscopic).
    pub damping: Vec<f64>,
    /// Stiffness matrix.
    pub stiffness: Vec<f64>,
    /// Load at the first frequency (cosine).
    pub f1: Vec<f64>,
    /// Load at the second frequency (sine).
    pub f2: Vec<f64>,
    omega: [f64; 2],
}

impl QpLinear {
    /// A 2-dof example with non-proportional damping and a skew (gyroscopic-like) term.
    pub fn example() -> Self {
        Self {
            n: 2,
            mass: vec![1.0, 0.0, 0.0, 0.5],
            damping: vec![0.06, 0.3, -0.3, 0.03],
            stiffness: vec![2.0, -1.0, -1.0, 1.5],
            f1: vec![1.0, 0.2],
            f2: vec![-0.3, 0.7],
            omega: [1.0, 1.0],
        }
    }

    /// Exact steady response `(Qc, Qs)` (per coordinate) to a load `F cos wt` (`sine =
    /// false`) or `F sin wt` (`sine = true`): `Ẑ = (K − w²M + iwD)⁻¹ F̂`, `F̂ = F` or `−iF`,
    /// `Qc = Re Ẑ`, `Qs = −Im Ẑ`. Solved by complex Gaussian elimination.
    pub fn exact_response(&self, w: f64, sine: bool) -> (Vec<f64>, Vec<f64>) {
        let n = self.n;
        let f = if sine { &self.f2 } else { &self.f1 };
        let mut a: Vec<c64> = (0..n * n)
            .map(|i| {
                c64::new(
                    self.stiffness[i] - w * w * self.mass[i],
                    w * self.damping[i],
                )
            })
            .collect();
        let mut b: Vec<c64> = f
            .iter()
            .map(|v| {
                if sine {
                    c64::new(0.0, -v)
                } else {
                    c64::new(*v, 0.0)
                }
            })
            .collect();
        for c in 0..n {
            let p = (c..n)
                .max_by(|&i, &j| a[i * n + c].norm().total_cmp(&a[j * n + c].norm()))
                .expect("rows");
            for j in 0..n {
                a.swap(c * n + j, p * n + j);
            }
            b.swap(c, p);
            for r in c + 1..n {
                let l = a[r * n + c] / a[c * n + c];
                for j in c..n {
                    let v = a[c * n + j];
                    a[r * n + j] -= l * v;
                }
                let v = b[c];
                b[r] -= l * v;
            }
        }
        let mut z = vec![c64::new(0.0, 0.0); n];
        for r in (0..n).rev() {
            let mut s = b[r];
            for j in r + 1..n {
                s -= a[r * n + j] * z[j];
            }
            z[r] = s / a[r * n + r];
        }
        (
            z.iter().map(|v| v.re).collect(),
            z.iter().map(|v| -v.im).collect(),
        )
    }
}

impl SecondOrderSystem for QpLinear {
    fn dim(&self) -> usize {
        self.n
    }
    fn mass(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.mass);
    }
    fn velocity_matrix(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.damping);
    }
    fn restoring_force(&self, _t: f64, q: &[f64], f: &mut [f64]) {
        let n = self.n;
        for i in 0..n {
            f[i] = (0..n).map(|j| self.stiffness[i * n + j] * q[j]).sum();
        }
    }
    fn restoring_force_and_stiffness(&self, t: f64, q: &[f64], f: &mut [f64], k: &mut [f64]) {
        self.restoring_force(t, q, f);
        k.copy_from_slice(&self.stiffness);
    }
    fn excitation(&self, t: f64, p: &mut [f64]) {
        self.torus_excitation([self.omega[0] * t, self.omega[1] * t], p);
    }
}

impl QuasiPeriodicallyForced for QpLinear {
    fn set_frequencies(&mut self, omega: [f64; 2]) {
        self.omega = omega;
    }
    fn frequencies(&self) -> [f64; 2] {
        self.omega
    }
    fn torus_excitation(&self, theta: [f64; 2], p: &mut [f64]) {
        let (c, s) = (theta[0].cos(), theta[1].sin());
        for i in 0..self.n {
            p[i] = self.f1[i] * c + self.f2[i] * s;
        }
    }
}
