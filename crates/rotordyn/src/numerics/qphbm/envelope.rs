//! Reconstruction of a quasi-periodic solution: the torus function, its envelope over the
//! torus with a bound on the sampling error, and the physical trajectory.
//!
//! # Accuracy of the envelope
//!
//! The extremes of `Q_i(θ)` are first taken on a uniform `M × M` grid of spacing
//! `Δ = 2π/M`. At the true maximum `θ*` the gradient vanishes, so for the grid point `θ_g`
//! nearest to it (`|θ_g − θ*|` at most `Δ/2` per component)
//!
//! ```text
//! Q(θ*) − Q(θ_g) ≤ ½ max|δᵀ∇²Q δ| ≤ ½ Σ_k |Q̂_k| (|k₁| + |k₂|)² (Δ/2)²  =: ε,
//! ```
//!
//! with `|Q̂_k| = √(Qc_k² + Qs_k²)`; the same holds for the minimum. `M` is doubled until
//! `2ε` is below the requested fraction of the peak-to-peak value (or `M` reaches 512).
//! The grid extremes are then refined by Newton's method on `∇Q = 0` (a step is kept only if
//! it raises the maximum / lowers the minimum), so the reported values lie between the grid
//! values and the true extremes: the peak-to-peak error is at most `2ε`, reported as
//! [`Envelope::error_bound`].

use std::f64::consts::PI;

use super::aft2::{evaluate, Aft2};
use super::lattice::{cos_index, sin_index, HarmonicSet};

/// Extremes of every coordinate over the torus.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// Minimum per coordinate.
    pub min: Vec<f64>,
    /// Maximum per coordinate.
    pub max: Vec<f64>,
    /// Bound on the error of `max − min` per coordinate (see the module documentation).
    pub error_bound: Vec<f64>,
    /// Grid size `M` per direction used.
    pub grid: usize,
}

impl Envelope {
    /// Peak-to-peak `max − min` per coordinate.
    pub fn peak_to_peak(&self) -> Vec<f64> {
        self.max.iter().zip(&self.min).map(|(a, b)| a - b).collect()
    }
}

/// The coefficients of coordinate `i` out of the block-wise vector `x` of `n` coordinates.
pub fn coordinate(set: &HarmonicSet, n: usize, x: &[f64], i: usize) -> Vec<f64> {
    (0..set.coefficients()).map(|b| x[b * n + i]).collect()
}

/// `(Q, ∇Q, ∇²Q)` of one coordinate at `theta`.
fn value_gradient_hessian(
    set: &HarmonicSet,
    c: &[f64],
    theta: [f64; 2],
) -> (f64, [f64; 2], [f64; 3]) {
    let (mut v, mut g, mut h) = (c[0], [0.0; 2], [0.0; 3]);
    for (j, k) in set.harmonics().iter().enumerate() {
        let (k1, k2) = (k[0] as f64, k[1] as f64);
        let (s, co) = (k1 * theta[0] + k2 * theta[1]).sin_cos();
        let (a, b) = (c[cos_index(j)], c[sin_index(j)]);
        let val = a * co + b * s;
        let der = b * co - a * s;
        v += val;
        g[0] += k1 * der;
        g[1] += k2 * der;
        h[0] -= k1 * k1 * val;
        h[1] -= k1 * k2 * val;
        h[2] -= k2 * k2 * val;
    }
    (v, g, h)
}

fn refine(
    set: &HarmonicSet,
    c: &[f64],
    start: [f64; 2],
    start_value: f64,
    sign: f64,
    cell: f64,
) -> f64 {
    let (mut theta, mut best) = (start, start_value);
    for _ in 0..10 {
        let (_, g, h) = value_gradient_hessian(set, c, theta);
        let det = h[0] * h[2] - h[1] * h[1];
        let size = (h[0].abs() + h[2].abs()).powi(2);
        if !(det.is_finite() && size > 0.0) {
            break;
        }
        let (d0, d1) = if det.abs() > 1e-10 * size {
            (
                (h[2] * g[0] - h[1] * g[1]) / det,
                (h[0] * g[1] - h[1] * g[0]) / det,
            )
        } else {
            // a function of one phase combination only (e.g. one excitation off): Newton along
            // the directions that curve
            let step = |g: f64, h: f64| {
                if h.abs() > 1e-10 * size.sqrt() {
                    g / h
                } else {
                    0.0
                }
            };
            (step(g[0], h[0]), step(g[1], h[2]))
        };
        let next = [theta[0] - d0, theta[1] - d1];
        if (next[0] - start[0]).abs() > cell || (next[1] - start[1]).abs() > cell {
            break;
        }
        let v = evaluate(set, c, next);
        if sign * v <= sign * best {
            break;
        }
        best = v;
        theta = next;
    }
    best
}

/// The envelope of the `n`-coordinate solution `x` with the peak-to-peak error bound below
/// `relative_accuracy` of each coordinate's peak-to-peak value where `M ≤ 512` allows.
pub fn envelope(set: &HarmonicSet, n: usize, x: &[f64], relative_accuracy: f64) -> Envelope {
    let [e1, e2] = set.truncation().extent();
    let mut m = crate::numerics::hbm::aft::fft_friendly_even(8 * (2 * e1.max(e2) + 1));
    let coords: Vec<Vec<f64>> = (0..n).map(|i| coordinate(set, n, x, i)).collect();
    // Σ |Q̂_k| (|k₁| + |k₂|)² per coordinate
    let curvature: Vec<f64> = coords
        .iter()
        .map(|c| {
            set.harmonics()
                .iter()
                .enumerate()
                .map(|(j, k)| {
                    let o = (k[0].abs() + k[1].abs()) as f64;
                    c[cos_index(j)].hypot(c[sin_index(j)]) * o * o
                })
                .sum()
        })
        .collect();
    let bound = |m: usize, i: usize| {
        let d = PI / m as f64; // Δ/2
        2.0 * 0.5 * curvature[i] * d * d
    };
    let mut aft = Aft2::new(set.clone(), m, m);
    let mut samples = vec![0.0; m * m];
    loop {
        let mut ok = true;
        for (i, c) in coords.iter().enumerate() {
            aft.to_time(c, &mut samples);
            let (lo, hi) = samples
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                });
            if bound(m, i) > relative_accuracy * (hi - lo) {
                ok = false;
                break;
            }
        }
        if ok || m >= 512 {
            break;
        }
        m *= 2;
        aft = Aft2::new(set.clone(), m, m);
        samples = vec![0.0; m * m];
    }
    let cell = 2.0 * PI / m as f64;
    let (mut min, mut max, mut error_bound) = (Vec::new(), Vec::new(), Vec::new());
    for (i, c) in coords.iter().enumerate() {
        aft.to_time(c, &mut samples);
        let arg = |sign: f64| {
            (0..samples.len())
                .max_by(|&a, &b| (sign * samples[a]).total_cmp(&(sign * samples[b])))
                .expect("samples")
        };
        let (jmin, jmax) = (arg(-1.0), arg(1.0));
        min.push(refine(set, c, aft.phase(jmin), samples[jmin], -1.0, cell));
        max.push(refine(set, c, aft.phase(jmax), samples[jmax], 1.0, cell));
        error_bound.push(bound(m, i));
    }
    Envelope {
        min,
        max,
        error_bound,
        grid: m,
    }
}

/// The state `[q, q̇]` (length `2n`) on the trajectory `θ = (Ω₁t, Ω₂t + φ₂)` at time `t`.
pub fn state_at(
    set: &HarmonicSet,
    n: usize,
    x: &[f64],
    omega: [f64; 2],
    phase2: f64,
    t: f64,
) -> Vec<f64> {
    let theta = [omega[0] * t, omega[1] * t + phase2];
    let mut y = vec![0.0; 2 * n];
    y[..n].copy_from_slice(&x[..n]);
    for (j, k) in set.harmonics().iter().enumerate() {
        let w = k[0] as f64 * omega[0] + k[1] as f64 * omega[1];
        let (s, c) = (k[0] as f64 * theta[0] + k[1] as f64 * theta[1]).sin_cos();
        for i in 0..n {
            let (a, b) = (x[cos_index(j) * n + i], x[sin_index(j) * n + i]);
            y[i] += a * c + b * s;
            y[n + i] += w * (b * c - a * s);
        }
    }
    y
}
