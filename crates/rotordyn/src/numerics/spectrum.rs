//! Amplitude spectra of sampled signals by real FFT (realfft, plan reused per length).
//!
//! The signal's mean is removed and a Hann window applied; amplitudes are scaled by the
//! window's coherent gain so that a sinusoid `A sin(2π f t)` on a bin shows a peak of `A`.

use realfft::RealFftPlanner;

/// One-sided amplitude spectrum of `x` sampled every `dt` seconds: `(frequency in Hz,
/// amplitude)` for bins `0..=N/2`.
///
/// ```
/// use rotordyn::numerics::spectrum::amplitude_spectrum;
/// let dt = 1e-3;
/// let x: Vec<f64> = (0..4000).map(|i| 2.0 * (2.0 * std::f64::consts::PI * 50.0 * i as f64 * dt).sin()).collect();
/// let s = amplitude_spectrum(&x, dt);
/// let peak = s.iter().cloned().fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
/// assert!((peak.0 - 50.0).abs() < 0.5 && (peak.1 - 2.0).abs() < 0.02);
/// ```
pub fn amplitude_spectrum(x: &[f64], dt: f64) -> Vec<(f64, f64)> {
    let n = x.len();
    assert!(n >= 2, "a spectrum needs at least two samples");
    let mean = x.iter().sum::<f64>() / n as f64;
    let window: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())
        .collect();
    let gain: f64 = window.iter().sum::<f64>() / n as f64;
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut input: Vec<f64> = x.iter().zip(&window).map(|(v, w)| (v - mean) * w).collect();
    let mut output = fft.make_output_vec();
    fft.process(&mut input, &mut output)
        .expect("buffer sizes match the plan");
    let df = 1.0 / (n as f64 * dt);
    output
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let scale = if k == 0 || (n.is_multiple_of(2) && k == n / 2) {
                1.0
            } else {
                2.0
            };
            (k as f64 * df, scale * c.norm() / (n as f64 * gain))
        })
        .collect()
}

/// Local maxima of a spectrum above `threshold`, strongest first: `(frequency, amplitude)`.
pub fn peaks(spectrum: &[(f64, f64)], threshold: f64) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = (1..spectrum.len().saturating_sub(1))
        .filter(|&k| {
            let a = spectrum[k].1;
            a >= threshold && a > spectrum[k - 1].1 && a >= spectrum[k + 1].1
        })
        .map(|k| {
            // parabolic interpolation of the peak on the log amplitude
            let (l, c, r) = (
                spectrum[k - 1].1.max(1e-300).ln(),
                spectrum[k].1.ln(),
                spectrum[k + 1].1.max(1e-300).ln(),
            );
            let den = l - 2.0 * c + r;
            let shift = if den.abs() > 0.0 {
                (0.5 * (l - r) / den).clamp(-0.5, 0.5)
            } else {
                0.0
            };
            let df = spectrum[1].0 - spectrum[0].0;
            (
                spectrum[k].0 + shift * df,
                (c - 0.25 * (l - r) * shift).exp(),
            )
        })
        .collect();
    p.sort_by(|a, b| b.1.total_cmp(&a.1));
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn two_tones_are_resolved_with_their_amplitudes() {
        let dt = 1e-4;
        let n = 20_000;
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                0.3 + 1.5 * (2.0 * PI * 120.0 * t).sin() + 0.2 * (2.0 * PI * 310.0 * t + 0.4).cos()
            })
            .collect();
        let s = amplitude_spectrum(&x, dt);
        let p = peaks(&s, 0.05);
        assert!(p.len() >= 2);
        assert!(
            (p[0].0 - 120.0).abs() < 0.2 && (p[0].1 - 1.5).abs() < 0.01,
            "{:?}",
            p[0]
        );
        assert!(
            (p[1].0 - 310.0).abs() < 0.2 && (p[1].1 - 0.2).abs() < 0.005,
            "{:?}",
            p[1]
        );
        // the mean does not leak into the spectrum
        assert!(s[0].1 < 1e-6);
    }
}
