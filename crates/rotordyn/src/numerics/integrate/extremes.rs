//! Statistics of a window of a time integration on DOP853's dense output: the extremes of the
//! five displacements, exact on the interpolant (step ends and every interior velocity zero,
//! located by the Illinois method), and the mean and RMS by two-point Gauss quadrature of the
//! cubic Hermite interpolant. The state is `[q, q̇]` with five coordinates.

use super::DenseStep;
use crate::numerics::linalg::Vec5;

/// Statistics of one window: extremes (exact on the dense output), and the integrals of q and
/// q² for the mean and RMS.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Extrema {
    pub(crate) min: Vec5,
    pub(crate) max: Vec5,
    pub(crate) sum: Vec5,
    pub(crate) sum_sq: Vec5,
    pub(crate) duration: f64,
}

/// Two-point Gauss nodes on [0, 1] and the cubic Hermite basis there.
const GAUSS: [f64; 2] = [0.5 - 0.288_675_134_594_812_9, 0.5 + 0.288_675_134_594_812_9];

impl Extrema {
    pub(crate) fn new(q: &[f64]) -> Self {
        let mut e = Extrema {
            min: [f64::INFINITY; 5],
            max: [f64::NEG_INFINITY; 5],
            sum: [0.0; 5],
            sum_sq: [0.0; 5],
            duration: 0.0,
        };
        e.add(q);
        e
    }
    /// Mean of every coordinate over the window.
    pub(crate) fn mean(&self) -> Vec5 {
        std::array::from_fn(|i| self.sum[i] / self.duration)
    }
    /// RMS about the mean of every coordinate over the window.
    pub(crate) fn rms(&self) -> Vec5 {
        std::array::from_fn(|i| {
            let m = self.sum[i] / self.duration;
            (self.sum_sq[i] / self.duration - m * m).max(0.0).sqrt()
        })
    }
    /// The extremes of two windows together.
    pub(crate) fn union(&self, other: &Extrema) -> Extrema {
        let mut u = *self;
        for i in 0..5 {
            u.min[i] = u.min[i].min(other.min[i]);
            u.max[i] = u.max[i].max(other.max[i]);
        }
        u
    }
    #[inline]
    pub(crate) fn add(&mut self, q: &[f64]) {
        for i in 0..5 {
            self.min[i] = self.min[i].min(q[i]);
            self.max[i] = self.max[i].max(q[i]);
        }
    }
    pub(crate) fn p2p(&self) -> Vec5 {
        std::array::from_fn(|i| self.max[i] - self.min[i])
    }
    /// Adds the step's end and every interior velocity zero.
    #[inline]
    pub(crate) fn add_step(&mut self, step: &DenseStep<'_>) {
        let (y0, y1) = (step.y_old(), step.y());
        let h = step.h();
        self.duration += h;
        for g in GAUSS {
            let (h00, h10) = (
                (1.0 + 2.0 * g) * (1.0 - g) * (1.0 - g),
                g * (1.0 - g) * (1.0 - g),
            );
            let (h01, h11) = (g * g * (3.0 - 2.0 * g), g * g * (g - 1.0));
            for i in 0..5 {
                let p = h00 * y0[i] + h10 * h * y0[5 + i] + h01 * y1[i] + h11 * h * y1[5 + i];
                self.sum[i] += 0.5 * h * p;
                self.sum_sq[i] += 0.5 * h * p * p;
            }
        }
        for i in 0..5 {
            let q1 = y1[i];
            self.min[i] = self.min[i].min(q1);
            self.max[i] = self.max[i].max(q1);
            let (v0, v1) = (y0[5 + i], y1[5 + i]);
            if v0 * v1 < 0.0 {
                let tz = velocity_zero(step, 5 + i, step.t_old(), v0, step.t(), v1);
                let q = step.eval_component(i, tz);
                self.min[i] = self.min[i].min(q);
                self.max[i] = self.max[i].max(q);
            }
        }
    }
}

/// Illinois (modified regula falsi) root of component `c` of the dense output on `[a, b]`.
fn velocity_zero(
    step: &DenseStep<'_>,
    c: usize,
    mut a: f64,
    mut fa: f64,
    mut b: f64,
    mut fb: f64,
) -> f64 {
    let mut side = 0;
    let tol = 1e-13 * (b - a).abs().max(1e-300);
    for _ in 0..40 {
        let x = (a * fb - b * fa) / (fb - fa);
        let fx = step.eval_component(c, x);
        if fx == 0.0 || (b - a).abs() < tol {
            return x;
        }
        if fx * fb < 0.0 {
            a = b;
            fa = fb;
            b = x;
            fb = fx;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            b = x;
            fb = fx;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (a + b)
}
