//! Naming a peak by the tone that grows there: a candidate peak at ω̄ is a resonance of mode k
//! when the tone `(n/q)ω + mΩ` carrying the growth of the response at the peak lies within mode
//! k's band and the growing part of that tone has mode k's shape.
//!
//! - **Growth.** In the coordinate that peaks, the amplitude of each tone at the peak minus the
//!   smaller of its amplitudes at the two neighbouring sweep points (same direction): the side
//!   the peak rises from (at a jump the other side is on another branch). Its *share* is that
//!   growth over the summed positive growth of all tones.
//! - **Band.** `|f − ω_k| ≤ (band_damping · ζ_k + s_k + n·h/(2q·ω̄_k)) · ω_k`: the damping width,
//!   the nonlinear shift `s_k` of mode k's main resonance seen on the sweep (the relative
//!   distance of its largest peak from ω̄_k), and the tone's uncertainty from the grid step `h`.
//! - **Shape.** The growing part of the tone (its phasor at the peak minus the neighbours',
//!   each turned to the peak's phase, since the points have their own time origins) is
//!   correlated with the linearised mode vectors: `MAC = |φᴴg|² / (|φ|²|g|²)` with each mode,
//!   and the projection on the span of the modes in band with their whirl partners (a planar
//!   excitation drives a pair of forward and backward whirl modes together, each with MAC ≈ ½).
//!   When the tone grows by less than half its size from the lower neighbour (a broad peak
//!   finely sampled) the difference is mostly the change of the forced shape with frequency,
//!   and the peak's own phasor is correlated instead. The gate is the span's correlation; the label takes the in-band mode nearest in frequency
//!   (relative to its band) among those with a MAC of at least half the gate.
//! - **Shift.** The nonlinear shift seen at the main resonance applies in full at its amplitude
//!   and proportionally less at a smaller one (a backbone through the origin): the band of a
//!   small super-resonance is nearly the linear one.
//!
//! Tones are tried in order of growth, among those with at least `min_share` of it; the first
//! that passes band and shape names the resonance. Without one the candidate is unexplained.

use super::label::Label;
use super::options::ResonanceOptions;
use super::tones::{Tone, ToneAmplitude, ToneSpectrum};
use crate::analysis::modes::{Mode, ModeShape, Whirl};
use faer::c64;

/// What the identification needs of a mode.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ModeBand {
    /// Mode number (1-based).
    pub index: usize,
    /// Linear natural frequency ω̄ₖ.
    pub omega_bar: f64,
    /// Damping ratio ζₖ.
    pub damping_ratio: f64,
    /// Shape class.
    pub shape: ModeShape,
    /// Whirl.
    pub whirl: Whirl,
    /// Displacement part of the mode vector.
    pub vector: [c64; 5],
    /// Nonlinear shift of the main resonance seen on the sweep, relative to ω̄ₖ.
    pub shift: f64,
    /// The mode's dominant coordinate (q index).
    pub coordinate: usize,
    /// The p2p of that coordinate at the main resonance (m): the amplitude at which the shift
    /// was seen (0: no main resonance on the sweep).
    pub peak_p2p_m: f64,
}

impl ModeBand {
    /// A mode whose main resonance shows the shift `shift` at p2p `peak_p2p_m` of its
    /// dominant coordinate.
    pub fn new(m: &Mode, shift: f64, peak_p2p_m: f64) -> Self {
        ModeBand {
            index: m.index,
            omega_bar: m.omega_bar,
            damping_ratio: m.damping_ratio,
            shape: m.shape,
            whirl: m.whirl,
            vector: m.shape_vector,
            shift,
            coordinate: m.dominant_coordinate(),
            peak_p2p_m,
        }
    }

    /// The relative band around ω̄ₖ for a tone `tone` of complex amplitudes `z` at a peak of
    /// a sweep with step `grid_step`: `band_damping·ζₖ`, the shift scaled by the tone's p2p in
    /// the mode's coordinate relative to half the main resonance's (a backbone through the origin
    /// and the main peak), and the tone's uncertainty from the grid.
    pub fn band(&self, tone: &Tone, z: &[c64; 5], grid_step: f64, band_damping: f64) -> f64 {
        // the tone's p2p 2|z| against half the main peak's p2p (an envelope over the torus, of
        // which the resonant tone is a part): the full shift from half the main amplitude up
        let scale = if self.peak_p2p_m > 0.0 {
            (4.0 * z[self.coordinate].norm() / self.peak_p2p_m).min(1.0)
        } else {
            0.0
        };
        band_damping * self.damping_ratio
            + self.shift * scale
            + tone.n as f64 * grid_step / (2.0 * tone.q as f64 * self.omega_bar)
    }
}

/// The evidence of one tone at a candidate peak.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ToneEvidence {
    /// The tone.
    pub tone: Tone,
    /// Its frequency over ω₁ at the peak.
    pub tone_omega_bar: f64,
    /// Its amplitude at the peak in the peak's coordinate (m).
    pub amplitude_m: f64,
    /// Its growth at the peak over the neighbours' mean (m).
    pub growth_m: f64,
    /// Its share of the summed positive growth of all tones.
    pub share: f64,
    /// The nearest mode (by relative detuning).
    pub mode: Option<usize>,
    /// `(f − ω_k)/ω_k` to that mode.
    pub detuning: f64,
    /// The band allowed around that mode (relative).
    pub band: f64,
    /// Correlation of the growing part with the span of the modes in band (0 when none is).
    pub shape_correlation: f64,
    /// MAC of the growing part with the nearest mode (or the labelled one).
    pub mode_correlation: f64,
    /// Tones at the same frequency here (a locked ratio ω/Ω), indistinguishable from it.
    pub aliases: Vec<Tone>,
}

/// The outcome of [`explain`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Explanation {
    /// The growing tones examined, largest growth first (at most 4).
    pub tones: Vec<ToneEvidence>,
    /// The label and the index in `tones` of the tone that carries it.
    pub label: Option<(Label, usize)>,
}

fn dot(a: &[c64; 5], b: &[c64; 5]) -> c64 {
    a.iter().zip(b).map(|(x, y)| x.conj() * y).sum()
}

fn norm2(a: &[c64; 5]) -> f64 {
    a.iter().map(|x| x.norm_sqr()).sum()
}

/// `|φᴴg|² / (|φ|²|g|²)`.
pub fn mac(phi: &[c64; 5], g: &[c64; 5]) -> f64 {
    let d = norm2(phi) * norm2(g);
    if d > 0.0 {
        dot(phi, g).norm_sqr() / d
    } else {
        0.0
    }
}

/// `|P g|² / |g|²`, `P` the orthogonal projector on the span of `basis`.
pub fn span_correlation(basis: &[[c64; 5]], g: &[c64; 5]) -> f64 {
    let mut ortho: Vec<[c64; 5]> = Vec::new();
    for b in basis {
        let mut v = *b;
        for o in &ortho {
            let c = dot(o, &v);
            for i in 0..5 {
                v[i] -= o[i] * c;
            }
        }
        let n = norm2(&v).sqrt();
        if n > 1e-9 * norm2(b).sqrt().max(1e-300) {
            ortho.push(v.map(|x| x / n));
        }
    }
    let g2 = norm2(g);
    if g2 == 0.0 {
        return 0.0;
    }
    ortho.iter().map(|o| dot(o, g).norm_sqr()).sum::<f64>() / g2
}

/// The mode vectors the shape gate projects on: the modes in band and their whirl partners
/// (the modes of the same shape class within 15 % in frequency: a planar excitation drives a
/// forward and a backward whirl mode together).
fn basis_of(modes: &[ModeBand], in_band: &[&ModeBand]) -> Vec<[c64; 5]> {
    modes
        .iter()
        .filter(|m| {
            in_band.iter().any(|b| {
                b.index == m.index
                    || (b.shape == m.shape
                        && (b.omega_bar - m.omega_bar).abs() <= 0.15 * b.omega_bar)
            })
        })
        .map(|m| m.vector)
        .collect()
}

/// `z` turned by the phase that best aligns it with `reference`.
fn aligned(z: &[c64; 5], reference: &[c64; 5]) -> [c64; 5] {
    let d = dot(z, reference);
    if d.norm() == 0.0 {
        return *z;
    }
    let r = d / d.norm();
    z.map(|x| x * r)
}

/// Names the peak whose tones are `peak`, with the neighbours' tones `left`, `right` (either
/// may be missing at the ends of a sweep), in coordinate `coordinate` (q index); `spin_bar` is
/// Ω/ω₁, `omega1` ω₁ (rad/s) and `grid_step` the sweep's step in ω̄ near the peak. See the
/// module documentation.
#[allow(clippy::too_many_arguments)]
pub fn explain(
    peak: &ToneSpectrum,
    left: Option<&ToneSpectrum>,
    right: Option<&ToneSpectrum>,
    coordinate: usize,
    modes: &[ModeBand],
    spin_bar: f64,
    omega1: f64,
    grid_step: f64,
    opts: &ResonanceOptions,
) -> Explanation {
    let neighbours: Vec<&ToneSpectrum> = [left, right].into_iter().flatten().collect();
    let mut ev: Vec<(ToneEvidence, [c64; 5])> = peak
        .tones
        .iter()
        .map(|t| evidence(t, &neighbours, coordinate, modes, omega1, grid_step, opts))
        .collect();
    let total: f64 = ev.iter().map(|(e, _)| e.growth_m.max(0.0)).sum();
    for (e, _) in &mut ev {
        e.share = if total > 0.0 {
            e.growth_m.max(0.0) / total
        } else {
            0.0
        };
    }
    ev.sort_by(|a, b| b.0.growth_m.total_cmp(&a.0.growth_m));
    ev.truncate(4);
    let label = label(&mut ev, peak, modes, spin_bar, grid_step, opts);
    Explanation {
        tones: ev.into_iter().map(|(e, _)| e).collect(),
        label,
    }
}

/// The evidence of the tone `t` at the peak (its share of the growth still 0) and its growing
/// part: the phasor less the smaller of the neighbours' (aligned in phase), or the phasor
/// itself when that part is small.
fn evidence(
    t: &ToneAmplitude,
    neighbours: &[&ToneSpectrum],
    coordinate: usize,
    modes: &[ModeBand],
    omega1: f64,
    grid_step: f64,
    opts: &ResonanceOptions,
) -> (ToneEvidence, [c64; 5]) {
    let others: Vec<[c64; 5]> = neighbours
        .iter()
        .filter_map(|s| s.get(&t.tone))
        .map(|o| aligned(&o.z, &t.z))
        .collect();
    let (base_amp, base) = others
        .iter()
        .min_by(|a, b| a[coordinate].norm().total_cmp(&b[coordinate].norm()))
        .map_or((0.0, [c64::new(0.0, 0.0); 5]), |z| {
            (z[coordinate].norm(), *z)
        });
    let growth = t.amplitude(coordinate) - base_amp;
    let mut g = t.z;
    for i in 0..5 {
        g[i] -= base[i];
    }
    // a tone that grows by less than half its size (a broad peak sampled finely) leaves a
    // growing part that is mostly the change of the forced shape with frequency: the
    // peak's own phasor is then the resonant shape
    if norm2(&g) < 0.25 * norm2(&t.z) {
        g = t.z;
    }
    let f_bar = t.omega_rad_s / omega1;
    let nearest = modes.iter().min_by(|a, b| {
        let da = (f_bar - a.omega_bar).abs() / a.omega_bar;
        let db = (f_bar - b.omega_bar).abs() / b.omega_bar;
        da.total_cmp(&db)
    });
    let band_of = |m: &ModeBand| m.band(&t.tone, &t.z, grid_step, opts.band_damping);
    let in_band: Vec<&ModeBand> = modes
        .iter()
        .filter(|m| (f_bar - m.omega_bar).abs() <= band_of(m) * m.omega_bar)
        .collect();
    let basis = basis_of(modes, &in_band);
    (
        ToneEvidence {
            tone: t.tone,
            tone_omega_bar: f_bar,
            amplitude_m: t.amplitude(coordinate),
            growth_m: growth,
            share: 0.0,
            mode: nearest.map(|m| m.index),
            detuning: nearest.map_or(f64::NAN, |m| (f_bar - m.omega_bar) / m.omega_bar),
            band: nearest.map_or(f64::NAN, band_of),
            shape_correlation: span_correlation(&basis, &g),
            mode_correlation: nearest.map_or(0.0, |m| mac(&m.vector, &g)),
            aliases: t.aliases.clone(),
        },
        g,
    )
}

/// The label of the first tone of `ev` (largest growth first) with enough share and shape
/// correlation that lies in the band of a mode whose own correlation shows it (the nearest
/// such mode relative to its band), with its index; that tone's evidence is set to the mode.
fn label(
    ev: &mut [(ToneEvidence, [c64; 5])],
    peak: &ToneSpectrum,
    modes: &[ModeBand],
    spin_bar: f64,
    grid_step: f64,
    opts: &ResonanceOptions,
) -> Option<(Label, usize)> {
    for (i, (e, g)) in ev.iter_mut().enumerate() {
        if e.share < opts.min_share || e.shape_correlation < opts.min_correlation {
            continue;
        }
        let f = e.tone_omega_bar;
        let z = peak.get(&e.tone).map_or([c64::new(0.0, 0.0); 5], |t| t.z);
        let band_of = |m: &ModeBand| m.band(&e.tone, &z, grid_step, opts.band_damping);
        // the nearest in-band mode (relative to its band) whose own correlation shows it
        let best = modes
            .iter()
            .filter(|m| (f - m.omega_bar).abs() <= band_of(m) * m.omega_bar)
            .filter(|m| mac(&m.vector, g) >= opts.min_correlation / 2.0)
            .min_by(|a, b| {
                let ra = (f - a.omega_bar).abs() / (band_of(a) * a.omega_bar);
                let rb = (f - b.omega_bar).abs() / (band_of(b) * b.omega_bar);
                ra.total_cmp(&rb)
            });
        if let Some(m) = best {
            let t = e.tone;
            e.mode = Some(m.index);
            e.detuning = (f - m.omega_bar) / m.omega_bar;
            e.band = band_of(m);
            e.mode_correlation = mac(&m.vector, g);
            return Some((
                Label {
                    mode: m.index,
                    n: t.n,
                    q: t.q,
                    m: t.m,
                    omega_bar: t.q as f64 * (m.omega_bar - t.m as f64 * spin_bar) / t.n as f64,
                    shape: m.shape,
                    whirl: m.whirl,
                },
                i,
            ));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    //! Synthetic responses with known resonances: time records built from tones with chosen
    //! amplitudes and shapes at a peak and its two neighbours, projected on the tones
    //! ([`super::super::tones::project`]) and explained.
    use super::*;
    use crate::analysis::modes::modal_analysis;
    use crate::analysis::resonance::tones::{project, tone_set};
    use crate::model::system::{RotorBearingSystem, SystemSpec};
    use crate::numerics::linalg::Vec5;

    struct Case {
        bands: Vec<ModeBand>,
        omega1: f64,
        spin_bar: f64,
    }

    fn case() -> Case {
        let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let modes = modal_analysis(&s, s.spin(), None).unwrap().modes;
        Case {
            bands: modes.iter().map(|m| ModeBand::new(m, 0.0, 0.0)).collect(),
            omega1: s.omega1(),
            spin_bar: s.spin() / s.omega1(),
        }
    }

    /// A record at `omega_bar` of the tones `(tone, amplitude, shape)`: `q = Re(a·shape·e^{ift})`.
    fn record(c: &Case, omega_bar: f64, tones: &[(Tone, f64, [c64; 5])]) -> ToneSpectrum {
        let (omega, spin) = (omega_bar * c.omega1, c.spin_bar * c.omega1);
        let n = 16384;
        let span = 2.0 * std::f64::consts::PI / spin * 40.0;
        let t: Vec<f64> = (0..n).map(|j| 0.123 + span * j as f64 / n as f64).collect();
        let q: Vec<Vec5> = t
            .iter()
            .map(|&t| {
                let mut q = [0.0; 5];
                for (tone, a, shape) in tones {
                    let f = tone.frequency(omega, spin);
                    let e = c64::new((f * t).cos(), (f * t).sin());
                    for i in 0..5 {
                        q[i] += (shape[i] * e * *a).re;
                    }
                }
                q
            })
            .collect();
        project(&t, &q, omega, spin, &tone_set(6, 2))
    }

    /// The planar motion of the support vibration: y at both journals, in phase.
    fn planar_y() -> [c64; 5] {
        let z = c64::new(0.0, 0.0);
        [z, c64::new(1.0, 0.0), z, c64::new(0.5, 0.0), z]
    }

    fn tone(n: usize, m: i32) -> Tone {
        Tone { n, q: 1, m }
    }

    /// A super-resonance ω̄₃/2: the tone 2ω grows at the peak with the forward cylindrical
    /// mode's shape while the forced tone ω does not; it is named ω̄₃/2, super, with the 2ω
    /// tone carrying the growth.
    #[test]
    fn a_growing_second_harmonic_in_mode_3_shape_is_the_super_resonance_omega3_over_2() {
        let c = case();
        let m3 = c.bands[2].clone();
        let at = m3.omega_bar / 2.0;
        let h = 0.02;
        let forced = (tone(1, 0), 1e-6, planar_y());
        let s = |x: f64, a2: f64| record(&c, x, &[forced, (tone(2, 0), a2, m3.vector)]);
        let (l, p, r) = (s(at - h, 2e-8), s(at, 1.5e-7), s(at + h, 3e-8));
        let opts = ResonanceOptions::default();
        let ex = explain(
            &p,
            Some(&l),
            Some(&r),
            0,
            &c.bands,
            c.spin_bar,
            c.omega1,
            h,
            &opts,
        );
        let (label, i) = ex.label.expect("named");
        assert_eq!((label.n, label.q, label.m), (2, 1, 0), "{ex:?}");
        assert_eq!(label.mode, 3, "{ex:?}");
        assert_eq!(label.kind(), crate::analysis::resonance::Kind::Super);
        assert_eq!(label.text(), "ω̄3/2");
        let e = &ex.tones[i];
        assert_eq!(e.tone, tone(2, 0));
        assert!(e.share > 0.9, "{e:?}");
        assert!(
            e.shape_correlation > 0.99 && e.mode_correlation > 0.99,
            "{e:?}"
        );
        assert!(
            (e.amplitude_m - 1.5e-7 * m3.vector[0].norm()).abs() < 1e-9,
            "{e:?}"
        );
    }

    /// A combination resonance (ω̄₅ − Ω̄)/2: the tone 2ω + Ω meets the forward conical mode.
    #[test]
    fn a_growing_combination_tone_in_mode_5_shape_is_a_combination_resonance() {
        let c = case();
        let m5 = c.bands[4].clone();
        let at = (m5.omega_bar - c.spin_bar) / 2.0;
        let h = 0.02;
        let forced = (tone(1, 0), 1e-6, planar_y());
        let s = |x: f64, a: f64| record(&c, x, &[forced, (tone(2, 1), a, m5.vector)]);
        let (l, p, r) = (s(at - h, 1e-8), s(at, 1e-7), s(at + h, 1e-8));
        let ex = explain(
            &p,
            Some(&l),
            Some(&r),
            2,
            &c.bands,
            c.spin_bar,
            c.omega1,
            h,
            &ResonanceOptions::default(),
        );
        let (label, _) = ex.label.expect("named");
        assert_eq!((label.mode, label.n, label.m), (5, 2, 1), "{ex:?}");
        assert_eq!(label.kind(), crate::analysis::resonance::Kind::Combination);
        assert_eq!(label.text(), "(ω̄5 − Ω̄)/2");
        assert!((label.omega_bar - at).abs() < 1e-12);
    }

    /// The same growth with the axial shape near a cylindrical mode fits nothing: the shape
    /// gate rejects it and no other tone grows, so the candidate stays unexplained.
    #[test]
    fn a_growing_tone_with_the_wrong_shape_is_left_unexplained() {
        let c = case();
        let m3 = c.bands[2].clone();
        let at = m3.omega_bar / 2.0;
        let h = 0.02;
        let axial = {
            let z = c64::new(0.0, 0.0);
            [z, z, z, z, c64::new(1.0, 0.0)]
        };
        let forced = (tone(1, 0), 1e-6, planar_y());
        let s = |x: f64, a: f64| record(&c, x, &[forced, (tone(2, 0), a, axial)]);
        let (l, p, r) = (s(at - h, 1e-8), s(at, 1e-7), s(at + h, 1e-8));
        let ex = explain(
            &p,
            Some(&l),
            Some(&r),
            4,
            &c.bands,
            c.spin_bar,
            c.omega1,
            h,
            &ResonanceOptions::default(),
        );
        assert!(ex.label.is_none(), "{ex:?}");
        assert_eq!(ex.tones[0].tone, tone(2, 0));
        assert!(ex.tones[0].shape_correlation < 0.01, "{:?}", ex.tones[0]);
    }

    /// A tone growing far from every mode (beyond the damping band) fits nothing either; with
    /// the nonlinear shift seen at the main resonance (and a tone as large as it) the band
    /// widens enough to take it.
    #[test]
    fn the_band_is_the_damping_width_widened_by_the_shift_along_the_backbone() {
        let c = case();
        let mut bands = c.bands.clone();
        let m3 = bands[2].clone();
        let at = 0.9 * m3.omega_bar / 2.0; // 2ω 10 % below ω̄₃
        let h = 0.02;
        let s = |x: f64, a: f64| record(&c, x, &[(tone(2, 0), a, m3.vector)]);
        let (l, p, r) = (s(at - h, 1e-8), s(at, 1e-6), s(at + h, 1e-8));
        let opts = ResonanceOptions::default();
        let ex = explain(
            &p,
            Some(&l),
            Some(&r),
            0,
            &bands,
            c.spin_bar,
            c.omega1,
            h,
            &opts,
        );
        assert!(ex.label.is_none(), "{ex:?}");
        // mode 2 (the backward partner, 1 % below) shows a 12 % shift at a 4 µm main peak
        for b in bands.iter_mut().filter(|b| b.index == 2 || b.index == 3) {
            b.shift = 0.12;
            b.peak_p2p_m = 4e-6;
        }
        let ex = explain(
            &p,
            Some(&l),
            Some(&r),
            0,
            &bands,
            c.spin_bar,
            c.omega1,
            h,
            &opts,
        );
        let (label, _) = ex.label.expect("named with the shift");
        assert_eq!((label.n, label.m), (2, 0));
        // a tone of a tenth of the main peak's amplitude gets a tenth of the shift (4·|z|/p2p): out again
        let p_small = s(at, 1e-7);
        let ex = explain(
            &p_small,
            Some(&l),
            Some(&r),
            0,
            &bands,
            c.spin_bar,
            c.omega1,
            h,
            &opts,
        );
        assert!(ex.label.is_none(), "{ex:?}");
    }

    #[test]
    fn span_correlation_of_a_planar_motion_with_a_whirl_pair_is_one() {
        let i = c64::new(0.0, 1.0);
        let one = c64::new(1.0, 0.0);
        let z = c64::new(0.0, 0.0);
        let fwd = [one, -i, z, z, z];
        let bwd = [one, i, z, z, z];
        let planar = [one, z, z, z, z];
        assert!((mac(&fwd, &planar) - 0.5).abs() < 1e-12);
        assert!(mac(&fwd, &bwd) < 1e-12);
        assert!((span_correlation(&[fwd, bwd], &planar) - 1.0).abs() < 1e-12);
    }
}
