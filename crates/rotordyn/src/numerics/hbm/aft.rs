//! Alternating frequency–time (AFT) transforms between truncated real Fourier series and
//! uniformly sampled periods, built on real FFTs.
//!
//! # Conventions
//!
//! A periodic signal of the normalised time (phase) `τ ∈ [0, 2π)` is truncated to `H`
//! harmonics,
//!
//! ```text
//! q(τ) = Q0 + Σ_{k=1..H} ( Qck cos kτ + Qsk sin kτ ),
//! ```
//!
//! and stored as `2H + 1` real *coefficients* `[Q0, Qc1, Qs1, …, QcH, QsH]`: coefficient
//! `0` is the mean, `2k − 1` ([`cos_index`]) the cosine and `2k` ([`sin_index`]) the sine of
//! harmonic `k`. For `n` coordinates the coefficient vector is block-wise,
//! `X = [Q0 (n), Qc1 (n), Qs1 (n), …, QcH (n), QsH (n)]`, i.e. entry `b·n + i` is coefficient
//! `b` of coordinate `i`.
//!
//! Samples are taken at `τ_j = 2πj/N`, `j = 0 … N−1`. Multi-coordinate samples are stored
//! sample-major: entry `j·n + i` is coordinate `i` at `τ_j`, so that one sample is a
//! contiguous vector that can be handed to a system's force function.
//!
//! The time-to-frequency direction is the discrete projection
//! `Q0 = (1/N) Σ_j q_j`, `Qck = (2/N) Σ_j q_j cos kτ_j`, `Qsk = (2/N) Σ_j q_j sin kτ_j`.
//! It inverts the synthesis exactly for band-limited signals when `N ≥ 2H + 1`; for the
//! samples of a nonlinear function of a band-limited signal it aliases the harmonics above
//! `N − H` onto the retained ones (e.g. a cubic nonlinearity is transformed exactly if
//! `N > 4H`). [`Aft::with_oversampling`] picks `N` from an oversampling factor.
//!
//! # References
//!
//! * T. M. Cameron, J. H. Griffin, *An alternating frequency/time domain method for
//!   calculating the steady-state response of nonlinear dynamic systems*, J. Appl. Mech. 56
//!   (1989) 149–154.
//! * M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019,
//!   ch. 2.4 (AFT) and 4.3 (analytic Jacobian via AFT).

use std::f64::consts::PI;
use std::fmt;
use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};

/// Index of the cosine coefficient of harmonic `k ≥ 1` within one coordinate's `2H + 1`
/// coefficients.
pub const fn cos_index(k: usize) -> usize {
    2 * k - 1
}

/// Index of the sine coefficient of harmonic `k ≥ 1` within one coordinate's `2H + 1`
/// coefficients.
pub const fn sin_index(k: usize) -> usize {
    2 * k
}

/// Harmonic number of coefficient index `b` (`0` for the mean, `k` for `2k − 1` and `2k`).
pub const fn harmonic_of(b: usize) -> usize {
    b.div_ceil(2)
}

/// Smallest even number `≥ n` (and `≥ 2`) of the form `2^a 3^b 5^c`, a size the FFT handles
/// with its fastest kernels.
pub fn fft_friendly_even(n: usize) -> usize {
    let mut m = n.max(2);
    if m % 2 == 1 {
        m += 1;
    }
    loop {
        let mut r = m;
        for p in [2, 3, 5] {
            while r.is_multiple_of(p) {
                r /= p;
            }
        }
        if r == 1 {
            return m;
        }
        m += 2;
    }
}

/// Reusable AFT transforms for `H` harmonics and `N` samples per period.
///
/// The FFT plans and all scratch space are created once in the constructor; the transforms
/// do not allocate.
pub struct Aft {
    harmonics: usize,
    samples: usize,
    forward: Arc<dyn RealToComplex<f64>>,
    inverse: Arc<dyn ComplexToReal<f64>>,
    time: Vec<f64>,
    spectrum: Vec<Complex<f64>>,
    scratch_forward: Vec<Complex<f64>>,
    scratch_inverse: Vec<Complex<f64>>,
    coefficient_buffer: Vec<f64>,
    column_buffer: Vec<f64>,
}

impl fmt::Debug for Aft {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Aft")
            .field("harmonics", &self.harmonics)
            .field("samples", &self.samples)
            .finish_non_exhaustive()
    }
}

impl Clone for Aft {
    fn clone(&self) -> Self {
        Self::new(self.harmonics, self.samples)
    }
}

impl Aft {
    /// Transforms for `harmonics` harmonics and exactly `samples` samples per period.
    ///
    /// # Panics
    ///
    /// If `samples < 2·harmonics + 1` (the coefficients would not be recoverable).
    pub fn new(harmonics: usize, samples: usize) -> Self {
        assert!(
            samples > 2 * harmonics,
            "AFT needs at least 2H + 1 = {} samples, got {samples}",
            2 * harmonics + 1
        );
        let mut planner = RealFftPlanner::<f64>::new();
        let forward = planner.plan_fft_forward(samples);
        let inverse = planner.plan_fft_inverse(samples);
        Self {
            harmonics,
            samples,
            time: forward.make_input_vec(),
            spectrum: forward.make_output_vec(),
            scratch_forward: forward.make_scratch_vec(),
            scratch_inverse: inverse.make_scratch_vec(),
            coefficient_buffer: vec![0.0; 2 * harmonics + 1],
            column_buffer: vec![0.0; samples],
            forward,
            inverse,
        }
    }

    /// Transforms for `harmonics` harmonics with `N = fft_friendly_even(oversampling·(2H+1))`
    /// samples (`oversampling` is taken as at least 1). `oversampling = 2` transforms cubic
    /// polynomial nonlinearities without aliasing.
    pub fn with_oversampling(harmonics: usize, oversampling: usize) -> Self {
        let n = fft_friendly_even(oversampling.max(1) * (2 * harmonics + 1));
        Self::new(harmonics, n)
    }

    /// Number of harmonics `H`.
    pub fn harmonics(&self) -> usize {
        self.harmonics
    }

    /// Number of samples `N` per period.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Number of real coefficients per coordinate, `2H + 1`.
    pub fn coefficients(&self) -> usize {
        2 * self.harmonics + 1
    }

    /// The sample phase `τ_j = 2πj/N` (rad).
    pub fn phase(&self, j: usize) -> f64 {
        2.0 * PI * j as f64 / self.samples as f64
    }

    /// Synthesises one signal: `coefficients` (`2H + 1`) to `samples` (`N`).
    pub fn to_time(&mut self, coefficients: &[f64], samples: &mut [f64]) {
        let h = self.harmonics;
        assert_eq!(coefficients.len(), 2 * h + 1);
        assert_eq!(samples.len(), self.samples);
        self.spectrum.fill(Complex::new(0.0, 0.0));
        self.spectrum[0] = Complex::new(coefficients[0], 0.0);
        for k in 1..=h {
            self.spectrum[k] = Complex::new(
                0.5 * coefficients[cos_index(k)],
                -0.5 * coefficients[sin_index(k)],
            );
        }
        self.inverse
            .process_with_scratch(&mut self.spectrum, samples, &mut self.scratch_inverse)
            .expect("AFT inverse FFT: buffer sizes are fixed at construction");
    }

    /// Projects one signal: `samples` (`N`) to `coefficients` (`2H + 1`).
    pub fn to_frequency(&mut self, samples: &[f64], coefficients: &mut [f64]) {
        let h = self.harmonics;
        assert_eq!(samples.len(), self.samples);
        assert_eq!(coefficients.len(), 2 * h + 1);
        self.time.copy_from_slice(samples);
        self.forward
            .process_with_scratch(
                &mut self.time,
                &mut self.spectrum,
                &mut self.scratch_forward,
            )
            .expect("AFT forward FFT: buffer sizes are fixed at construction");
        let inv_n = 1.0 / self.samples as f64;
        coefficients[0] = self.spectrum[0].re * inv_n;
        for k in 1..=h {
            coefficients[cos_index(k)] = 2.0 * inv_n * self.spectrum[k].re;
            coefficients[sin_index(k)] = -2.0 * inv_n * self.spectrum[k].im;
        }
    }

    /// Synthesises `n` coordinates: block-wise coefficients `x` (`n(2H+1)`) to sample-major
    /// `samples` (`N·n`, entry `j·n + i`).
    pub fn to_time_multi(&mut self, n: usize, x: &[f64], samples: &mut [f64]) {
        let nc = self.coefficients();
        let ns = self.samples;
        assert_eq!(x.len(), n * nc);
        assert_eq!(samples.len(), n * ns);
        let mut coeff = std::mem::take(&mut self.coefficient_buffer);
        let mut column = std::mem::take(&mut self.column_buffer);
        for i in 0..n {
            for (b, c) in coeff.iter_mut().enumerate() {
                *c = x[b * n + i];
            }
            self.to_time(&coeff, &mut column);
            for (j, v) in column.iter().enumerate() {
                samples[j * n + i] = *v;
            }
        }
        self.coefficient_buffer = coeff;
        self.column_buffer = column;
    }

    /// Projects `n` coordinates: sample-major `samples` (`N·n`) to block-wise coefficients
    /// `x` (`n(2H+1)`).
    pub fn to_frequency_multi(&mut self, n: usize, samples: &[f64], x: &mut [f64]) {
        let nc = self.coefficients();
        let ns = self.samples;
        assert_eq!(x.len(), n * nc);
        assert_eq!(samples.len(), n * ns);
        let mut coeff = std::mem::take(&mut self.coefficient_buffer);
        let mut column = std::mem::take(&mut self.column_buffer);
        for i in 0..n {
            for (j, v) in column.iter_mut().enumerate() {
                *v = samples[j * n + i];
            }
            self.to_frequency(&column, &mut coeff);
            for (b, c) in coeff.iter().enumerate() {
                x[b * n + i] = *c;
            }
        }
        self.coefficient_buffer = coeff;
        self.column_buffer = column;
    }

    /// The Galerkin matrix of multiplication by a sampled periodic function `g(τ)`.
    ///
    /// For `u(τ)` with coefficients `U`, the AFT coefficients of the product `g(τ_j) u(τ_j)`
    /// are `G U`; this writes the `(2H+1) × (2H+1)` matrix `G` row-major into `out`
    /// (`out[a·(2H+1) + b] = ∂(AFT(g u))_a / ∂U_b`). With `g` a sampled tangent stiffness
    /// entry `∂f_i/∂q_m`, `G` is the `(i, m)` coordinate block of `∂F_nl/∂X`.
    ///
    /// `G` is assembled from one FFT of `g` through the product-to-sum identities
    /// (`cos aτ cos bτ = ½[cos(a−b)τ + cos(a+b)τ]`, …), using the discrete means
    /// `⟨g cos mτ⟩, ⟨g sin mτ⟩` with `m` taken modulo `N`, so it is the exact derivative of
    /// the discrete transform, aliasing included.
    pub fn product_matrix(&mut self, g: &[f64], out: &mut [f64]) {
        let h = self.harmonics;
        let nc = 2 * h + 1;
        let ns = self.samples;
        assert_eq!(g.len(), ns);
        assert_eq!(out.len(), nc * nc);
        self.time.copy_from_slice(g);
        self.forward
            .process_with_scratch(
                &mut self.time,
                &mut self.spectrum,
                &mut self.scratch_forward,
            )
            .expect("AFT forward FFT: buffer sizes are fixed at construction");
        let inv_n = 1.0 / ns as f64;
        let spectrum = &self.spectrum;
        // Discrete mean ⟨g e^{-i m τ}⟩ for m ≥ 0, via conjugate symmetry for m > N/2.
        let mean = |m: usize| -> Complex<f64> {
            let r = m % ns;
            if r <= ns / 2 {
                spectrum[r] * inv_n
            } else {
                spectrum[ns - r].conj() * inv_n
            }
        };
        // ⟨g cos mτ⟩ and ⟨g sin mτ⟩ for signed m.
        let cm = |m: isize| mean(m.unsigned_abs()).re;
        let sm = |m: isize| -(m.signum() as f64) * mean(m.unsigned_abs()).im;
        out[0] = cm(0);
        for l in 1..=h {
            let li = l as isize;
            out[cos_index(l)] = cm(li);
            out[sin_index(l)] = sm(li);
        }
        for k in 1..=h {
            let ki = k as isize;
            let rc = cos_index(k) * nc;
            let rs = sin_index(k) * nc;
            out[rc] = 2.0 * cm(ki);
            out[rs] = 2.0 * sm(ki);
            for l in 1..=h {
                let li = l as isize;
                let (cd, cs) = (cm(ki - li), cm(ki + li));
                let (sd, ss) = (sm(ki - li), sm(ki + li));
                out[rc + cos_index(l)] = cd + cs;
                out[rc + sin_index(l)] = ss - sd;
                out[rs + cos_index(l)] = ss + sd;
                out[rs + sin_index(l)] = cd - cs;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Small deterministic generator (xorshift64*), uniform in [-1, 1).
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

    fn naive_synthesis(c: &[f64], h: usize, tau: f64) -> f64 {
        let mut v = c[0];
        for k in 1..=h {
            let kt = k as f64 * tau;
            v += c[cos_index(k)] * kt.cos() + c[sin_index(k)] * kt.sin();
        }
        v
    }

    fn naive_projection(s: &[f64], h: usize) -> Vec<f64> {
        let n = s.len() as f64;
        let mut c = vec![0.0; 2 * h + 1];
        for (j, v) in s.iter().enumerate() {
            let tau = 2.0 * PI * j as f64 / n;
            c[0] += v / n;
            for k in 1..=h {
                let kt = k as f64 * tau;
                c[cos_index(k)] += 2.0 * v * kt.cos() / n;
                c[sin_index(k)] += 2.0 * v * kt.sin() / n;
            }
        }
        c
    }

    #[test]
    fn fft_sizes_are_even_and_smooth() {
        assert_eq!(fft_friendly_even(1), 2);
        assert_eq!(fft_friendly_even(3), 4);
        assert_eq!(fft_friendly_even(7), 8);
        assert_eq!(fft_friendly_even(13), 16);
        assert_eq!(fft_friendly_even(15), 16);
        assert_eq!(fft_friendly_even(21), 24);
        assert_eq!(fft_friendly_even(29), 30);
        assert_eq!(fft_friendly_even(43), 48);
        assert_eq!(Aft::with_oversampling(7, 2).samples(), 30);
    }

    #[test]
    fn round_trip_matches_naive_dft() {
        let mut rng = Rng(0x1234_5678_9abc_def1);
        for trial in 0..200 {
            let h = trial % 9;
            let extra = (trial / 9) % 7;
            let ns = 2 * h + 1 + extra; // odd and even sizes, including the minimum
            let mut aft = Aft::new(h, ns);
            let c: Vec<f64> = (0..2 * h + 1).map(|_| rng.next()).collect();
            let mut s = vec![0.0; ns];
            aft.to_time(&c, &mut s);
            for (j, v) in s.iter().enumerate() {
                let want = naive_synthesis(&c, h, aft.phase(j));
                assert!(
                    (v - want).abs() < 1e-13,
                    "synthesis h={h} N={ns}: {v} vs {want}"
                );
            }
            let mut back = vec![0.0; 2 * h + 1];
            aft.to_frequency(&s, &mut back);
            for (a, b) in back.iter().zip(&c) {
                assert!((a - b).abs() < 1e-13, "round trip h={h} N={ns}: {a} vs {b}");
            }
            // Arbitrary (not band-limited) samples: projection equals the naive DFT sums.
            let r: Vec<f64> = (0..ns).map(|_| rng.next()).collect();
            aft.to_frequency(&r, &mut back);
            for (a, b) in back.iter().zip(naive_projection(&r, h)) {
                assert!((a - b).abs() < 1e-13, "projection h={h} N={ns}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn multi_coordinate_layout() {
        let (n, h) = (3, 4);
        let mut aft = Aft::with_oversampling(h, 3);
        let mut rng = Rng(99);
        let x: Vec<f64> = (0..n * (2 * h + 1)).map(|_| rng.next()).collect();
        let mut s = vec![0.0; n * aft.samples()];
        aft.to_time_multi(n, &x, &mut s);
        for j in 0..aft.samples() {
            for i in 0..n {
                let c: Vec<f64> = (0..2 * h + 1).map(|b| x[b * n + i]).collect();
                let want = naive_synthesis(&c, h, aft.phase(j));
                assert!((s[j * n + i] - want).abs() < 1e-13);
            }
        }
        let mut back = vec![0.0; x.len()];
        aft.to_frequency_multi(n, &s, &mut back);
        for (a, b) in back.iter().zip(&x) {
            assert!((a - b).abs() < 1e-13);
        }
    }

    #[test]
    fn product_matrix_matches_direct_products() {
        let mut rng = Rng(7);
        for (h, ns) in [(1, 3), (1, 4), (3, 8), (5, 11), (6, 32), (4, 9)] {
            let mut aft = Aft::new(h, ns);
            let nc = 2 * h + 1;
            let g: Vec<f64> = (0..ns).map(|_| rng.next()).collect();
            let mut gm = vec![0.0; nc * nc];
            aft.product_matrix(&g, &mut gm);
            // Column b of G is the projection of g(τ) φ_b(τ).
            for b in 0..nc {
                let mut e = vec![0.0; nc];
                e[b] = 1.0;
                let prod: Vec<f64> = (0..ns)
                    .map(|j| g[j] * naive_synthesis(&e, h, 2.0 * PI * j as f64 / ns as f64))
                    .collect();
                let col = naive_projection(&prod, h);
                for a in 0..nc {
                    let d = gm[a * nc + b] - col[a];
                    assert!(d.abs() < 1e-13, "h={h} N={ns} G[{a}][{b}] off by {d}");
                }
            }
        }
    }
}
