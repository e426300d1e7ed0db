//! The 2-D alternating frequency–time transform between quasi-periodic Fourier coefficients
//! ([`super::lattice`]) and samples on a uniform `N₁ × N₂` grid of the torus.
//!
//! # Conventions
//!
//! Samples are taken at `θ = (2πj₁/N₁, 2πj₂/N₂)`; grid point `j = j₁N₂ + j₂` (row-major in
//! `θ₁`). Multi-coordinate samples are sample-major: entry `j·n + i` is coordinate `i` at grid
//! point `j`, so that one sample is a contiguous vector for a system's force function.
//!
//! The forward direction is the discrete projection `Q0 = ⟨u⟩`, `Qc_k = 2⟨u cos k·θ⟩`,
//! `Qs_k = 2⟨u sin k·θ⟩` with `⟨·⟩` the grid mean; it inverts the synthesis exactly if
//! `N₁ > 2 max|k₁|` and `N₂ > 2 max|k₂| + 1` (checked in [`Aft2::new`]), and aliases the
//! harmonics of a nonlinear function that fall outside the grid's band onto the kept ones
//! (hence the oversampling). The transform is a real FFT along `θ₂` and a complex FFT along
//! `θ₁` (the half spectrum `m₂ = 0 … N₂/2`, all `m₁`).
//!
//! # References
//!
//! * M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019,
//!   ch. 2.7 (multi-dimensional AFT for quasi-periodic HB).

use std::f64::consts::PI;
use std::fmt;
use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::{Fft, FftPlanner};

use super::lattice::{cos_index, sin_index, HarmonicSet};
use crate::numerics::hbm::aft::fft_friendly_even;

/// Reusable 2-D AFT transforms for a [`HarmonicSet`] on an `N₁ × N₂` grid. Plans and scratch
/// space are made once; the transforms do not allocate.
pub struct Aft2 {
    set: HarmonicSet,
    n1: usize,
    n2: usize,
    h2c: usize,
    row_forward: Arc<dyn RealToComplex<f64>>,
    row_inverse: Arc<dyn ComplexToReal<f64>>,
    col_forward: Arc<dyn Fft<f64>>,
    col_inverse: Arc<dyn Fft<f64>>,
    spectrum: Vec<Complex<f64>>,
    row_time: Vec<f64>,
    row_spec: Vec<Complex<f64>>,
    column: Vec<Complex<f64>>,
    scratch_row_f: Vec<Complex<f64>>,
    scratch_row_i: Vec<Complex<f64>>,
    scratch_col: Vec<Complex<f64>>,
    coeff: Vec<f64>,
    grid: Vec<f64>,
}

impl fmt::Debug for Aft2 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Aft2")
            .field("harmonics", &self.set.len())
            .field("grid", &(self.n1, self.n2))
            .finish_non_exhaustive()
    }
}

impl Clone for Aft2 {
    fn clone(&self) -> Self {
        Self::new(self.set.clone(), self.n1, self.n2)
    }
}

impl Aft2 {
    /// Transforms for `set` on an `n1 × n2` grid.
    ///
    /// # Panics
    ///
    /// If the grid cannot represent the set: `n1 ≤ 2 max|k₁|` or `n2 ≤ 2 max|k₂| + 1`.
    pub fn new(set: HarmonicSet, n1: usize, n2: usize) -> Self {
        let [e1, e2] = set.truncation().extent();
        assert!(
            n1 > 2 * e1 && n2 > 2 * e2 + 1 && n1 >= 1 && n2 >= 2,
            "2-D AFT grid {n1}×{n2} too coarse for max |k1| = {e1}, |k2| = {e2}"
        );
        let mut rp = RealFftPlanner::<f64>::new();
        let row_forward = rp.plan_fft_forward(n2);
        let row_inverse = rp.plan_fft_inverse(n2);
        let mut cp = FftPlanner::<f64>::new();
        let col_forward = cp.plan_fft_forward(n1);
        let col_inverse = cp.plan_fft_inverse(n1);
        let h2c = n2 / 2 + 1;
        let scratch_col = vec![
            Complex::new(0.0, 0.0);
            col_forward
                .get_inplace_scratch_len()
                .max(col_inverse.get_inplace_scratch_len())
        ];
        Self {
            coeff: vec![0.0; set.coefficients()],
            set,
            n1,
            n2,
            h2c,
            spectrum: vec![Complex::new(0.0, 0.0); n1 * h2c],
            row_time: row_forward.make_input_vec(),
            row_spec: row_forward.make_output_vec(),
            column: vec![Complex::new(0.0, 0.0); n1],
            scratch_row_f: row_forward.make_scratch_vec(),
            scratch_row_i: row_inverse.make_scratch_vec(),
            scratch_col,
            grid: vec![0.0; n1 * n2],
            row_forward,
            row_inverse,
            col_forward,
            col_inverse,
        }
    }

    /// Transforms with `N_i = fft_friendly_even(oversampling·(2 max|k_i| + 1))` (at least 4).
    pub fn with_oversampling(set: HarmonicSet, oversampling: usize) -> Self {
        let [e1, e2] = set.truncation().extent();
        let o = oversampling.max(1);
        let n1 = fft_friendly_even((o * (2 * e1 + 1)).max(4));
        let n2 = fft_friendly_even((o * (2 * e2 + 1)).max(4));
        Self::new(set, n1, n2)
    }

    /// The harmonic set.
    pub fn set(&self) -> &HarmonicSet {
        &self.set
    }

    /// Grid size `(N₁, N₂)`.
    pub fn grid(&self) -> (usize, usize) {
        (self.n1, self.n2)
    }

    /// Number of grid points `N₁N₂`.
    pub fn points(&self) -> usize {
        self.n1 * self.n2
    }

    /// Phases `(θ₁, θ₂)` (rad) of grid point `j = j₁N₂ + j₂`.
    pub fn phase(&self, j: usize) -> [f64; 2] {
        let (j1, j2) = (j / self.n2, j % self.n2);
        [
            2.0 * PI * j1 as f64 / self.n1 as f64,
            2.0 * PI * j2 as f64 / self.n2 as f64,
        ]
    }

    /// The half spectrum from one grid (in `self.grid`), unnormalised.
    fn forward_grid(&mut self) {
        let (n1, n2, h2c) = (self.n1, self.n2, self.h2c);
        for j1 in 0..n1 {
            self.row_time
                .copy_from_slice(&self.grid[j1 * n2..(j1 + 1) * n2]);
            self.row_forward
                .process_with_scratch(
                    &mut self.row_time,
                    &mut self.row_spec,
                    &mut self.scratch_row_f,
                )
                .expect("2-D AFT row FFT: sizes fixed at construction");
            self.spectrum[j1 * h2c..(j1 + 1) * h2c].copy_from_slice(&self.row_spec);
        }
        for m2 in 0..h2c {
            for j1 in 0..n1 {
                self.column[j1] = self.spectrum[j1 * h2c + m2];
            }
            self.col_forward
                .process_with_scratch(&mut self.column, &mut self.scratch_col);
            for m1 in 0..n1 {
                self.spectrum[m1 * h2c + m2] = self.column[m1];
            }
        }
    }

    /// The grid mean `⟨g e^{−i m·θ}⟩` of the last forward transform, for any integer `m`
    /// (aliased onto the grid).
    fn mean(&self, m: [i32; 2]) -> Complex<f64> {
        let (n1, n2) = (self.n1 as i64, self.n2 as i64);
        let r1 = (m[0] as i64).rem_euclid(n1) as usize;
        let r2 = (m[1] as i64).rem_euclid(n2) as usize;
        let scale = 1.0 / (self.n1 * self.n2) as f64;
        if r2 <= self.n2 / 2 {
            self.spectrum[r1 * self.h2c + r2] * scale
        } else {
            let c1 = (self.n1 - r1) % self.n1;
            self.spectrum[c1 * self.h2c + (self.n2 - r2)].conj() * scale
        }
    }

    fn coefficients_from_spectrum(&self, coefficients: &mut [f64]) {
        coefficients[0] = self.mean([0, 0]).re;
        for (j, k) in self.set.harmonics().iter().enumerate() {
            let g = self.mean(*k);
            coefficients[cos_index(j)] = 2.0 * g.re;
            coefficients[sin_index(j)] = -2.0 * g.im;
        }
    }

    /// Synthesis into `self.grid`.
    fn inverse_grid(&mut self, coefficients: &[f64]) {
        let (n1, n2, h2c) = (self.n1, self.n2, self.h2c);
        self.spectrum.fill(Complex::new(0.0, 0.0));
        self.spectrum[0] = Complex::new(coefficients[0], 0.0);
        for (j, k) in self.set.harmonics().iter().enumerate() {
            let c = Complex::new(
                0.5 * coefficients[cos_index(j)],
                -0.5 * coefficients[sin_index(j)],
            );
            let (k1, k2) = (k[0] as i64, k[1]);
            let wrap = |v: i64| v.rem_euclid(n1 as i64) as usize;
            if k2 > 0 {
                self.spectrum[wrap(k1) * h2c + k2 as usize] += c;
            } else if k2 < 0 {
                self.spectrum[wrap(-k1) * h2c + (-k2) as usize] += c.conj();
            } else {
                self.spectrum[wrap(k1) * h2c] += c;
                self.spectrum[wrap(-k1) * h2c] += c.conj();
            }
        }
        for m2 in 0..h2c {
            for m1 in 0..n1 {
                self.column[m1] = self.spectrum[m1 * h2c + m2];
            }
            self.col_inverse
                .process_with_scratch(&mut self.column, &mut self.scratch_col);
            for j1 in 0..n1 {
                self.spectrum[j1 * h2c + m2] = self.column[j1];
            }
        }
        for j1 in 0..n1 {
            self.row_spec
                .copy_from_slice(&self.spectrum[j1 * h2c..(j1 + 1) * h2c]);
            // the m₂ = 0 (and Nyquist) columns are real up to round-off
            self.row_spec[0].im = 0.0;
            if n2 % 2 == 0 {
                self.row_spec[h2c - 1].im = 0.0;
            }
            self.row_inverse
                .process_with_scratch(
                    &mut self.row_spec,
                    &mut self.grid[j1 * n2..(j1 + 1) * n2],
                    &mut self.scratch_row_i,
                )
                .expect("2-D AFT row inverse FFT: sizes fixed at construction");
        }
    }

    /// Synthesises one signal: `2|K| + 1` coefficients to `N₁N₂` samples.
    pub fn to_time(&mut self, coefficients: &[f64], samples: &mut [f64]) {
        assert_eq!(coefficients.len(), self.set.coefficients());
        assert_eq!(samples.len(), self.points());
        self.inverse_grid(coefficients);
        samples.copy_from_slice(&self.grid);
    }

    /// Projects one signal: `N₁N₂` samples to `2|K| + 1` coefficients.
    pub fn to_frequency(&mut self, samples: &[f64], coefficients: &mut [f64]) {
        assert_eq!(samples.len(), self.points());
        assert_eq!(coefficients.len(), self.set.coefficients());
        self.grid.copy_from_slice(samples);
        self.forward_grid();
        self.coefficients_from_spectrum(coefficients);
    }

    /// Synthesises `n` coordinates: block-wise `x` (`n(2|K|+1)`) to sample-major samples.
    pub fn to_time_multi(&mut self, n: usize, x: &[f64], samples: &mut [f64]) {
        let nc = self.set.coefficients();
        let np = self.points();
        assert_eq!(x.len(), n * nc);
        assert_eq!(samples.len(), n * np);
        let mut coeff = std::mem::take(&mut self.coeff);
        for i in 0..n {
            for (b, c) in coeff.iter_mut().enumerate() {
                *c = x[b * n + i];
            }
            self.inverse_grid(&coeff);
            for (j, v) in self.grid.iter().enumerate() {
                samples[j * n + i] = *v;
            }
        }
        self.coeff = coeff;
    }

    /// Projects `n` coordinates: sample-major samples to block-wise coefficients `x`.
    pub fn to_frequency_multi(&mut self, n: usize, samples: &[f64], x: &mut [f64]) {
        let nc = self.set.coefficients();
        let np = self.points();
        assert_eq!(x.len(), n * nc);
        assert_eq!(samples.len(), n * np);
        let mut coeff = std::mem::take(&mut self.coeff);
        for i in 0..n {
            for j in 0..np {
                self.grid[j] = samples[j * n + i];
            }
            self.forward_grid();
            self.coefficients_from_spectrum(&mut coeff);
            for (b, c) in coeff.iter().enumerate() {
                x[b * n + i] = *c;
            }
        }
        self.coeff = coeff;
    }

    /// The Galerkin matrix `G` of multiplication by a sampled function `g(θ)`: for `u` with
    /// coefficients `U`, the AFT coefficients of `g u` are `G U`. Row-major into `out`
    /// (`(2|K|+1)²` entries). Assembled from one 2-D FFT of `g` through the product-to-sum
    /// identities with the grid means `⟨g cos m·θ⟩`, `⟨g sin m·θ⟩` at `m = k ± l` (aliased
    /// onto the grid), so it is the exact derivative of the discrete transform.
    pub fn product_matrix(&mut self, g: &[f64], out: &mut [f64]) {
        let nc = self.set.coefficients();
        assert_eq!(g.len(), self.points());
        assert_eq!(out.len(), nc * nc);
        self.grid.copy_from_slice(g);
        self.forward_grid();
        let cm = |s: &Self, m: [i32; 2]| s.mean(m).re;
        let sm = |s: &Self, m: [i32; 2]| -s.mean(m).im;
        let hs = self.set.harmonics().to_vec();
        out[0] = cm(self, [0, 0]);
        for (l, kl) in hs.iter().enumerate() {
            out[cos_index(l)] = cm(self, *kl);
            out[sin_index(l)] = sm(self, *kl);
        }
        for (k, kk) in hs.iter().enumerate() {
            let rc = cos_index(k) * nc;
            let rs = sin_index(k) * nc;
            out[rc] = 2.0 * cm(self, *kk);
            out[rs] = 2.0 * sm(self, *kk);
            for (l, kl) in hs.iter().enumerate() {
                let d = [kk[0] - kl[0], kk[1] - kl[1]];
                let s = [kk[0] + kl[0], kk[1] + kl[1]];
                let (gd, gs) = (self.mean(d), self.mean(s));
                let (cd, cs, sd, ss) = (gd.re, gs.re, -gd.im, -gs.im);
                out[rc + cos_index(l)] = cd + cs;
                out[rc + sin_index(l)] = ss - sd;
                out[rs + cos_index(l)] = ss + sd;
                out[rs + sin_index(l)] = cd - cs;
            }
        }
    }
}

/// `q(θ)` of one coordinate with coefficients `c` (length `2|K| + 1`) at the phases `theta`,
/// by direct summation.
pub fn evaluate(set: &HarmonicSet, c: &[f64], theta: [f64; 2]) -> f64 {
    let mut v = c[0];
    for (j, k) in set.harmonics().iter().enumerate() {
        let a = k[0] as f64 * theta[0] + k[1] as f64 * theta[1];
        let (s, co) = a.sin_cos();
        v += c[cos_index(j)] * co + c[sin_index(j)] * s;
    }
    v
}

#[cfg(test)]
mod tests {
    use super::super::lattice::Truncation;
    use super::*;

    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let v = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
            (v >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    fn naive_projection(set: &HarmonicSet, aft: &Aft2, s: &[f64]) -> Vec<f64> {
        let np = s.len() as f64;
        let mut c = vec![0.0; set.coefficients()];
        for (j, v) in s.iter().enumerate() {
            let th = aft.phase(j);
            c[0] += v / np;
            for (h, k) in set.harmonics().iter().enumerate() {
                let a = k[0] as f64 * th[0] + k[1] as f64 * th[1];
                c[cos_index(h)] += 2.0 * v * a.cos() / np;
                c[sin_index(h)] += 2.0 * v * a.sin() / np;
            }
        }
        c
    }

    #[test]
    fn round_trip_and_projection_match_direct_sums() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for (t, n1, n2) in [
            (Truncation::Diamond { h: 1 }, 3, 4),
            (Truncation::Diamond { h: 3 }, 8, 9),
            (Truncation::Box { h1: 2, h2: 4 }, 6, 12),
            (Truncation::Box { h1: 0, h2: 3 }, 1, 8),
            (Truncation::Box { h1: 3, h2: 0 }, 7, 2),
        ] {
            let set = HarmonicSet::new(t);
            let mut aft = Aft2::new(set.clone(), n1, n2);
            let c: Vec<f64> = (0..set.coefficients()).map(|_| rng.next()).collect();
            let mut s = vec![0.0; aft.points()];
            aft.to_time(&c, &mut s);
            for (j, v) in s.iter().enumerate() {
                let want = evaluate(&set, &c, aft.phase(j));
                assert!((v - want).abs() < 1e-12, "{t}: synthesis {v} vs {want}");
            }
            let mut back = vec![0.0; c.len()];
            aft.to_frequency(&s, &mut back);
            for (a, b) in back.iter().zip(&c) {
                assert!((a - b).abs() < 1e-12, "{t}: round trip {a} vs {b}");
            }
            let r: Vec<f64> = (0..aft.points()).map(|_| rng.next()).collect();
            aft.to_frequency(&r, &mut back);
            for (a, b) in back.iter().zip(naive_projection(&set, &aft, &r)) {
                assert!((a - b).abs() < 1e-12, "{t}: projection {a} vs {b}");
            }
        }
    }

    #[test]
    fn product_matrix_matches_direct_products() {
        let mut rng = Rng(11);
        for (t, n1, n2) in [
            (Truncation::Diamond { h: 2 }, 5, 6),
            (Truncation::Box { h1: 1, h2: 3 }, 4, 10),
        ] {
            let set = HarmonicSet::new(t);
            let mut aft = Aft2::new(set.clone(), n1, n2);
            let nc = set.coefficients();
            let g: Vec<f64> = (0..aft.points()).map(|_| rng.next()).collect();
            let mut gm = vec![0.0; nc * nc];
            aft.product_matrix(&g, &mut gm);
            for b in 0..nc {
                let mut e = vec![0.0; nc];
                e[b] = 1.0;
                let prod: Vec<f64> = (0..aft.points())
                    .map(|j| g[j] * evaluate(&set, &e, aft.phase(j)))
                    .collect();
                let col = naive_projection(&set, &aft, &prod);
                for a in 0..nc {
                    let d = gm[a * nc + b] - col[a];
                    assert!(d.abs() < 1e-12, "{t}: G[{a}][{b}] off by {d}");
                }
            }
        }
    }
}
