//! Post-processing of harmonic-balance solutions: time samples, extremes, harmonic
//! amplitudes, convergence monitor, initial state.
//!
//! All functions take the coefficient vector `X` in the layout of [`crate::numerics::hbm::aft`].

use std::f64::consts::PI;

use super::HarmonicBalance;
use crate::numerics::hbm::aft::{cos_index, harmonic_of, sin_index};
use crate::numerics::hbm::forced::PeriodicallyForced;

impl<S: PeriodicallyForced> HarmonicBalance<S> {
    /// `q(τ)` of coordinate `i` at phase `tau` (rad). The `cos kτ, sin kτ` come from one
    /// `sin_cos` and the angle-addition recurrence.
    pub fn evaluate(&self, x: &[f64], i: usize, tau: f64) -> f64 {
        let n = self.n;
        let mut v = x[i];
        let (s1, c1) = tau.sin_cos();
        let (mut s, mut c) = (s1, c1);
        for k in 1..=self.h {
            v += x[cos_index(k) * n + i] * c + x[sin_index(k) * n + i] * s;
            (c, s) = (c * c1 - s * s1, s * c1 + c * s1);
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
        let (s1, c1) = tau.sin_cos();
        let (mut s, mut c) = (s1, c1);
        for k in 1..=self.h {
            let kf = k as f64;
            let (a, b) = (x[cos_index(k) * n + i], x[sin_index(k) * n + i]);
            v += a * c + b * s;
            d1 += kf * (b * c - a * s);
            d2 -= kf * kf * (a * c + b * s);
            (c, s) = (c * c1 - s * s1, s * c1 + c * s1);
        }
        (v, d1, d2)
    }

    /// Extreme values `(min, max)` of coordinate `i` over the period: the best of
    /// `16(2H+1)` samples, refined by Newton's method on `dq/dτ = 0` within the neighbouring
    /// sample intervals.
    pub fn extremes(&self, x: &[f64], i: usize) -> (f64, f64) {
        self.all_extremes(x)[i]
    }

    /// [`extremes`](Self::extremes) of every coordinate; the samples of all coordinates share
    /// one evaluation of `cos kτ, sin kτ` per sample.
    pub fn all_extremes(&self, x: &[f64]) -> Vec<(f64, f64)> {
        let n = self.n;
        let ns = 16 * (2 * self.h + 1);
        let dt = 2.0 * PI / ns as f64;
        // (value, sample) of the smallest and largest sample per coordinate
        let mut lo = vec![(f64::INFINITY, 0usize); n];
        let mut hi = vec![(f64::NEG_INFINITY, 0usize); n];
        let mut q = vec![0.0; n];
        for j in 0..ns {
            q.copy_from_slice(&x[..n]);
            let (s1, c1) = (j as f64 * dt).sin_cos();
            let (mut s, mut c) = (s1, c1);
            for k in 1..=self.h {
                let (ci, si) = (cos_index(k) * n, sin_index(k) * n);
                for (i, v) in q.iter_mut().enumerate() {
                    *v += x[ci + i] * c + x[si + i] * s;
                }
                (c, s) = (c * c1 - s * s1, s * c1 + c * s1);
            }
            for i in 0..n {
                if q[i] < lo[i].0 {
                    lo[i] = (q[i], j);
                }
                if q[i] > hi[i].0 {
                    hi[i] = (q[i], j);
                }
            }
        }
        let refine = |i: usize, (start, j): (f64, usize), sign: f64| -> f64 {
            let tau0 = j as f64 * dt;
            let mut tau = tau0;
            let mut best = start;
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
        (0..n)
            .map(|i| (refine(i, lo[i], -1.0), refine(i, hi[i], 1.0)))
            .collect()
    }

    /// Peak-to-peak value `max q_i − min q_i` per coordinate (see [`extremes`](Self::extremes)).
    pub fn peak_to_peak(&self, x: &[f64]) -> Vec<f64> {
        self.all_extremes(x)
            .iter()
            .map(|(lo, hi)| hi - lo)
            .collect()
    }

    /// `max |q_i|` over the period per coordinate (see [`extremes`](Self::extremes)).
    pub fn max_abs(&self, x: &[f64]) -> Vec<f64> {
        self.all_extremes(x)
            .iter()
            .map(|(lo, hi)| lo.abs().max(hi.abs()))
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
