//! Post-processing of harmonic-balance solutions: time samples, extremes, harmonic
//! amplitudes, convergence monitor, initial state.
//!
//! All functions take the coefficient vector `X` in the layout of [`crate::numerics::hbm::aft`].

use std::f64::consts::PI;

use super::HarmonicBalance;
use crate::numerics::hbm::aft::{cos_index, harmonic_of, sin_index};
use crate::numerics::hbm::forced::PeriodicallyForced;

impl<S: PeriodicallyForced> HarmonicBalance<S> {
    /// `q(τ)` of coordinate `i` at phase `tau` (rad).
    pub fn evaluate(&self, x: &[f64], i: usize, tau: f64) -> f64 {
        let n = self.n;
        let mut v = x[i];
        for k in 1..=self.h {
            let kt = k as f64 * tau;
            v += x[cos_index(k) * n + i] * kt.cos() + x[sin_index(k) * n + i] * kt.sin();
        }
        v
    }

    /// `q` at `n_samples` uniform phases `τ_j = 2πj/n_samples`: `result[j][i]`.
    pub fn time_samples(&self, x: &[f64], n_samples: usize) -> Vec<Vec<f64>> {
        (0..n_samples)
            .map(|j| {
                let tau = 2.0 * PI * j as f64 / n_samples as f64;
                (0..self.n).map(|i| self.evaluate(x, i, tau)).collect()
            })
            .collect()
    }

    /// `(q, dq/dτ, d²q/dτ²)` of coordinate `i` at phase `tau`.
    fn evaluate_with_derivatives(&self, x: &[f64], i: usize, tau: f64) -> (f64, f64, f64) {
        let n = self.n;
        let (mut v, mut d1, mut d2) = (x[i], 0.0, 0.0);
        for k in 1..=self.h {
            let kf = k as f64;
            let (s, c) = (kf * tau).sin_cos();
            let (a, b) = (x[cos_index(k) * n + i], x[sin_index(k) * n + i]);
            v += a * c + b * s;
            d1 += kf * (b * c - a * s);
            d2 -= kf * kf * (a * c + b * s);
        }
        (v, d1, d2)
    }

    /// Extreme values `(min, max)` of coordinate `i` over the period: the best of
    /// `16(2H+1)` samples, refined by Newton's method on `dq/dτ = 0` within the neighbouring
    /// sample intervals.
    pub fn extremes(&self, x: &[f64], i: usize) -> (f64, f64) {
        let ns = 16 * (2 * self.h + 1);
        let dt = 2.0 * PI / ns as f64;
        let values: Vec<f64> = (0..ns)
            .map(|j| self.evaluate(x, i, j as f64 * dt))
            .collect();
        let refine = |j: usize, sign: f64| -> f64 {
            let tau0 = j as f64 * dt;
            let mut tau = tau0;
            let mut best = values[j];
            for _ in 0..8 {
                let (_, d1, d2) = self.evaluate_with_derivatives(x, i, tau);
                if d2 == 0.0 {
                    break;
                }
                let next = tau - d1 / d2;
                if (next - tau0).abs() > dt {
                    break;
                }
                tau = next;
                let v = self.evaluate(x, i, tau);
                if sign * v > sign * best {
                    best = v;
                }
            }
            best
        };
        let arg = |sign: f64| {
            (0..ns)
                .max_by(|&a, &b| (sign * values[a]).total_cmp(&(sign * values[b])))
                .expect("samples")
        };
        (refine(arg(-1.0), -1.0), refine(arg(1.0), 1.0))
    }

    /// Peak-to-peak value `max q_i − min q_i` per coordinate (see [`extremes`](Self::extremes)).
    pub fn peak_to_peak(&self, x: &[f64]) -> Vec<f64> {
        (0..self.n)
            .map(|i| {
                let (lo, hi) = self.extremes(x, i);
                hi - lo
            })
            .collect()
    }

    /// `max |q_i|` over the period per coordinate (see [`extremes`](Self::extremes)).
    pub fn max_abs(&self, x: &[f64]) -> Vec<f64> {
        (0..self.n)
            .map(|i| {
                let (lo, hi) = self.extremes(x, i);
                lo.abs().max(hi.abs())
            })
            .collect()
    }

    /// Amplitude `sqrt(Qck² + Qsk²)` of harmonic `k ≥ 1` of coordinate `dof` (`|Q0|` for
    /// `k = 0`).
    pub fn harmonic_amplitude(&self, x: &[f64], k: usize, dof: usize) -> f64 {
        let n = self.n;
        if k == 0 {
            return x[dof].abs();
        }
        assert!(k <= self.h, "harmonic {k} > H = {}", self.h);
        x[cos_index(k) * n + dof].hypot(x[sin_index(k) * n + dof])
    }

    /// Amplitude of the first harmonic of coordinate `dof`.
    pub fn first_harmonic_amplitude(&self, x: &[f64], dof: usize) -> f64 {
        self.harmonic_amplitude(x, 1, dof)
    }

    /// Convergence monitor: Euclidean norm of the coefficients of the highest `top`
    /// harmonics `H − top + 1 … H` (all coordinates; the mean never counts as one of them)
    /// over the norm of all coefficients; 0 for `X = 0`.
    pub fn harmonic_share(&self, x: &[f64], top: usize) -> f64 {
        let n = self.n;
        let first = (self.h + 1).saturating_sub(top).max(1);
        let (mut hi, mut all) = (0.0, 0.0);
        for (idx, v) in x.iter().enumerate() {
            let k = harmonic_of(idx / n);
            all += v * v;
            if k >= first {
                hi += v * v;
            }
        }
        if all > 0.0 {
            (hi / all).sqrt()
        } else {
            0.0
        }
    }

    /// The state `[q(0), q̇(0)]` (length `2n`) of the HBM solution at `t = 0` for frequency
    /// `Ω`, e.g. to start a time integration on the periodic orbit.
    pub fn initial_state(&self, x: &[f64], omega: f64) -> Vec<f64> {
        let n = self.n;
        let w = self.base_frequency(omega);
        let mut y = vec![0.0; 2 * n];
        for i in 0..n {
            y[i] = x[i];
            for k in 1..=self.h {
                y[i] += x[cos_index(k) * n + i];
                y[n + i] += k as f64 * w * x[sin_index(k) * n + i];
            }
        }
        y
    }
}
