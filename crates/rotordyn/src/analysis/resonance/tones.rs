//! The tones of a steady response: the complex amplitude of every coordinate at the exact
//! combination frequencies `(n/q)·ω + m·Ω` of the two excitations, by a Hann-windowed Fourier
//! projection of a recorded time history.
//!
//! A tone `A cos(f t + φ)` of the record projects to `Z = A e^{iφ}` (so `q(t) ≈ Re(Z e^{i f t})`,
//! the convention of the modal vectors, whose eigenvalue has `Im s > 0`); the Hann window keeps
//! the leakage of the other tones below 1e-3 of their amplitude once they are more than about
//! four resolution widths `2π/T` apart. Tones closer than two widths cannot be told apart: the
//! one of lower order is kept and the others are recorded as its aliases (at a locked ratio
//! `ω/Ω = p/q` several combinations are the same frequency).

use crate::numerics::linalg::Vec5;
use faer::c64;

/// A combination tone `(n/q)·ω + m·Ω`: `q = 1` a harmonic or combination of the support
/// frequency ω and the spin Ω; `n = 1, q ≥ 2` a subharmonic ω/q.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Tone {
    /// Multiple of ω/q (≥ 1).
    pub n: usize,
    /// Divisor of ω (1 unless a subharmonic).
    pub q: usize,
    /// Multiple of the spin Ω.
    pub m: i32,
}

impl Tone {
    /// Frequency (rad/s) at support frequency `omega` and spin `spin` (may be ≤ 0: such a tone
    /// is not in the set [`tone_set`] keeps).
    pub fn frequency(&self, omega: f64, spin: f64) -> f64 {
        self.n as f64 / self.q as f64 * omega + self.m as f64 * spin
    }

    /// Order used to prefer the simpler of two coincident tones: `n + |m| + (q − 1)`.
    pub fn order(&self) -> usize {
        self.n + self.m.unsigned_abs() as usize + (self.q - 1)
    }

    /// Text such as `ω`, `2ω`, `ω − Ω`, `3ω + 2Ω`, `ω/2`.
    pub fn text(&self) -> String {
        let w = match (self.n, self.q) {
            (1, 1) => "ω".to_string(),
            (n, 1) => format!("{n}ω"),
            (1, q) => format!("ω/{q}"),
            (n, q) => format!("{n}ω/{q}"),
        };
        match self.m {
            0 => w,
            1 => format!("{w} + Ω"),
            -1 => format!("{w} − Ω"),
            m if m > 0 => format!("{w} + {m}Ω"),
            m => format!("{w} − {}Ω", -m),
        }
    }
}

/// The tones examined at a peak: `nω + mΩ` for `1 ≤ n ≤ max_n`, `|m| ≤ max_m`, and the
/// subharmonics `ω/2 + mΩ`, `ω/3 + mΩ` with `|m| ≤ 1`; lower orders first.
pub fn tone_set(max_n: usize, max_m: i32) -> Vec<Tone> {
    let mut out = Vec::new();
    for n in 1..=max_n {
        for m in -max_m..=max_m {
            out.push(Tone { n, q: 1, m });
        }
    }
    for q in [2, 3] {
        for m in -1..=1 {
            out.push(Tone { n: 1, q, m });
        }
    }
    out.sort_by_key(|t| (t.order(), t.m.unsigned_abs(), t.q, t.n));
    out
}

/// One tone of a response.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ToneAmplitude {
    /// The tone.
    pub tone: Tone,
    /// Its frequency (rad/s).
    pub omega_rad_s: f64,
    /// Complex amplitude of every coordinate (m), `q(t) ≈ Re(z e^{i f t})`.
    pub z: [c64; 5],
    /// Tones at the same frequency (within two resolution widths), of higher order.
    pub aliases: Vec<Tone>,
}

impl ToneAmplitude {
    /// The amplitude in coordinate `c` (m).
    pub fn amplitude(&self, c: usize) -> f64 {
        self.z[c].norm()
    }
}

/// The tones of one steady response.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ToneSpectrum {
    /// Support frequency ω (rad/s).
    pub omega_rad_s: f64,
    /// Spin Ω (rad/s).
    pub spin_rad_s: f64,
    /// Frequency resolution of the record, 2π/T (rad/s).
    pub resolution_rad_s: f64,
    /// The distinct tones, in the order of [`tone_set`].
    pub tones: Vec<ToneAmplitude>,
}

impl ToneSpectrum {
    /// The entry of `tone` (directly or as an alias).
    pub fn get(&self, tone: &Tone) -> Option<&ToneAmplitude> {
        self.tones
            .iter()
            .find(|t| t.tone == *tone || t.aliases.contains(tone))
    }
}

/// Projects the record `(t, q)` (uniform samples) on every tone of `tones` at support frequency
/// `omega` and spin `spin` (rad/s). Tones at or below two resolution widths, or coinciding with
/// an earlier (lower-order) tone, are not separate entries (see the module documentation).
pub fn project(t: &[f64], q: &[Vec5], omega: f64, spin: f64, tones: &[Tone]) -> ToneSpectrum {
    assert_eq!(t.len(), q.len(), "one sample per time");
    assert!(t.len() >= 4, "a record needs samples");
    let span = (t[t.len() - 1] - t[0]) * t.len() as f64 / (t.len() - 1) as f64;
    let resolution = 2.0 * std::f64::consts::PI / span;
    let mut kept: Vec<ToneAmplitude> = Vec::new();
    for &tone in tones {
        let f = tone.frequency(omega, spin);
        if f <= 2.0 * resolution {
            continue;
        }
        if let Some(k) = kept
            .iter_mut()
            .find(|k| (k.omega_rad_s - f).abs() < 2.0 * resolution)
        {
            k.aliases.push(tone);
            continue;
        }
        kept.push(ToneAmplitude {
            tone,
            omega_rad_s: f,
            z: project_one(t, q, f),
            aliases: Vec::new(),
        });
    }
    ToneSpectrum {
        omega_rad_s: omega,
        spin_rad_s: spin,
        resolution_rad_s: resolution,
        tones: kept,
    }
}

/// `Z = 2 Σ w_j q_j e^{−i f t_j} / Σ w_j` with the Hann window `w_j` over the record.
fn project_one(t: &[f64], q: &[Vec5], f: f64) -> [c64; 5] {
    let n = t.len();
    let mut z = [c64::new(0.0, 0.0); 5];
    let mut wsum = 0.0;
    // the phasor e^{−i f t_j} by recurrence on uniform samples, renormalised now and then
    let dt = if n > 1 { t[1] - t[0] } else { 0.0 };
    let step = c64::new((f * dt).cos(), -(f * dt).sin());
    let mut e = c64::new((f * t[0]).cos(), -(f * t[0]).sin());
    for (j, qj) in q.iter().enumerate() {
        if j % 256 == 0 {
            e = c64::new((f * t[j]).cos(), -(f * t[j]).sin());
        }
        let w = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * j as f64 / n as f64).cos();
        wsum += w;
        for c in 0..5 {
            z[c] += e * (w * qj[c]);
        }
        e *= step;
    }
    z.map(|v| v * (2.0 / wsum))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn tones_read_as_combinations() {
        assert_eq!(Tone { n: 1, q: 1, m: 0 }.text(), "ω");
        assert_eq!(Tone { n: 2, q: 1, m: -1 }.text(), "2ω − Ω");
        assert_eq!(Tone { n: 3, q: 1, m: 2 }.text(), "3ω + 2Ω");
        assert_eq!(Tone { n: 1, q: 2, m: 0 }.text(), "ω/2");
        let set = tone_set(6, 2);
        assert_eq!(set[0], Tone { n: 1, q: 1, m: 0 });
        assert_eq!(set.len(), 6 * 5 + 6);
    }

    /// A record of two tones with known amplitudes and phases is projected back to them, and a
    /// tone absent from the record projects to (almost) nothing.
    #[test]
    fn projection_recovers_amplitude_and_phase_of_each_tone() {
        let (omega, spin) = (1.7, 1.0);
        let n = 20000;
        let dt = 2.0 * std::f64::consts::PI / spin * 60.0 / n as f64;
        let t: Vec<f64> = (0..n).map(|j| 3.0 + j as f64 * dt).collect();
        let q: Vec<Vec5> = t
            .iter()
            .map(|&t| {
                let a = 0.7 * (omega * t + 0.4).cos();
                let b = 0.2 * ((2.0 * omega - spin) * t - 1.1).cos();
                [a, b, a + b, 0.0, b]
            })
            .collect();
        let s = project(&t, &q, omega, spin, &tone_set(4, 2));
        let w = s.get(&Tone { n: 1, q: 1, m: 0 }).unwrap();
        assert_relative_eq!(w.amplitude(0), 0.7, max_relative = 1e-4);
        assert_relative_eq!(w.z[0].arg(), 0.4, epsilon = 1e-4);
        assert!(w.amplitude(1) < 1e-4);
        let c = s.get(&Tone { n: 2, q: 1, m: -1 }).unwrap();
        assert_relative_eq!(c.amplitude(1), 0.2, max_relative = 1e-4);
        assert_relative_eq!(c.z[4].arg(), -1.1, epsilon = 1e-4);
        let absent = s.get(&Tone { n: 3, q: 1, m: 1 }).unwrap();
        assert!(absent.amplitude(0) < 1e-4, "{:?}", absent.z);
    }

    /// At a locked ratio ω = 2Ω the tones ω and 2Ω are one frequency: the lower-order one
    /// stays, the other is its alias.
    #[test]
    fn coincident_tones_are_aliases_of_the_simplest() {
        let (omega, spin) = (2.0, 1.0);
        let n = 4096;
        let t: Vec<f64> = (0..n).map(|j| j as f64 * 0.05).collect();
        let q: Vec<Vec5> = t.iter().map(|&t| [(omega * t).cos(); 5]).collect();
        let s = project(&t, &q, omega, spin, &tone_set(2, 2));
        let w = s.get(&Tone { n: 1, q: 1, m: 0 }).unwrap();
        assert_eq!(w.tone, Tone { n: 1, q: 1, m: 0 });
        assert!(w.aliases.contains(&Tone { n: 2, q: 1, m: -2 }), "{w:?}");
    }
}
