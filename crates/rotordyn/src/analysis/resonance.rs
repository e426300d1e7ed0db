//! Identification of the resonances of a frequency response: every distinct peak, labelled as
//! `ω̄ₖ/n` (mode k of the linearised system, integer n ≥ 1: main resonance for n = 1,
//! super-resonance for n ≥ 2) or as a combination resonance `(ω̄ₖ − mΩ̄)/n` (the response tone
//! `nω + mΩ` meets mode k), with its soft / hard character.
//!
//! # Method
//! 1. **Peaks.** For every coordinate and sweep direction, a point is a peak when it is a local
//!    maximum whose *prominence* — its ratio to the higher of the two valleys that separate it
//!    from higher ground on either side — is at least `min_prominence`, and whose height is at
//!    least `min_relative_height` of that coordinate's maximum.
//! 2. **Clusters.** Peaks of all coordinates and both directions closer than `cluster_width`
//!    (relative) are one resonance; the most prominent one represents it.
//! 3. **Label.** Every candidate `ω̄ₖ/n` (n ≤ `max_n`) and `(ω̄ₖ − mΩ̄)/n` (0 < |m| ≤ 2, n ≤ 3)
//!    is scored by its relative distance to the peak plus a small penalty per order
//!    (0.01 per harmonic, 0.03 per multiple of Ω); candidates farther than `match_tolerance`
//!    are dropped. With an orbit at the peak ([`refine_with_orbit`]), a candidate's resonant
//!    tone `nω + mΩ` must carry at least 30 % of the amplitude of the strongest candidate tone
//!    (a super-resonance ω̄ₖ/n shows its n-th harmonic), and its mode class must match the
//!    tone's motion (axial, or forward / backward whirl); the best-scored candidate passing both
//!    is taken. Neighbouring resonances that end with the same label are then merged
//!    ([`merge_same_labels`]).
//!    A hysteretic peak leans away from its linear frequency, so candidates on the wrong side
//!    of it (above a hard peak, below a soft one) are penalised by 0.1.
//! 4. **Character.** With hysteresis (up and down sweeps differing by more than 5 % near the
//!    peak), *soft* when the down sweep carries the larger response where they differ (it
//!    follows the upper branch of a left-leaning curve down to its fold), *hard* when the up
//!    sweep does. Without hysteresis, from the
//!    lean of the peak relative to the linear frequency: more than 2 % below is soft, above is
//!    hard, otherwise *linear*.

use super::modes::{Mode, ModeShape, Whirl};
use super::orbit::Orbit;
use super::steady::Outcome;
use super::sweep::{Direction, SweepPoint};

/// Settings of the identification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResonanceOptions {
    /// Minimum ratio of a peak to its higher neighbouring valley.
    pub min_prominence: f64,
    /// Minimum height relative to the coordinate's largest value.
    pub min_relative_height: f64,
    /// Relative width within which peaks are one resonance.
    pub cluster_width: f64,
    /// Largest relative distance between a peak and its label's linear frequency.
    pub match_tolerance: f64,
    /// Largest harmonic order n of a super-resonance.
    pub max_n: usize,
}

impl Default for ResonanceOptions {
    fn default() -> Self {
        ResonanceOptions {
            min_prominence: 1.15,
            min_relative_height: 0.01,
            cluster_width: 0.06,
            match_tolerance: 0.2,
            max_n: 6,
        }
    }
}

/// Soft, hard or linear.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Character {
    /// Leans to lower frequencies (softening).
    Soft,
    /// Leans to higher frequencies (hardening).
    Hard,
    /// No measurable lean or hysteresis.
    Linear,
}

impl Character {
    /// `soft`, `hard` or `linear`.
    pub fn as_str(self) -> &'static str {
        match self {
            Character::Soft => "soft",
            Character::Hard => "hard",
            Character::Linear => "linear",
        }
    }
}

/// A candidate label of a resonance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Label {
    /// Mode number k (1-based, by frequency at the configured spin).
    pub mode: usize,
    /// Harmonic order n of the support frequency in the resonant tone.
    pub n: usize,
    /// Multiple m of the spin in the resonant tone `nω + mΩ` (0 for `ω̄ₖ/n`).
    pub m: i32,
    /// The linear frequency of the label, `(ω̄ₖ − mΩ̄)/n`.
    pub omega_bar: f64,
    /// Shape of mode k.
    pub shape: ModeShape,
    /// Whirl of mode k.
    pub whirl: Whirl,
    /// Score (lower is better).
    pub score: f64,
}

impl Label {
    /// `main` (n = 1, m = 0), `super` (n ≥ 2, m = 0) or `combination`.
    pub fn kind(&self) -> &'static str {
        match (self.n, self.m) {
            (1, 0) => "main",
            (_, 0) => "super",
            _ => "combination",
        }
    }

    /// Text such as `ω̄3`, `ω̄3/2`, `(ω̄5 − Ω̄)/2`.
    pub fn text(&self) -> String {
        let base = match self.m {
            0 => format!("ω̄{}", self.mode),
            m if m > 0 => format!(
                "(ω̄{} − {}Ω̄)",
                self.mode,
                if m == 1 { String::new() } else { m.to_string() }
            ),
            m => format!(
                "(ω̄{} + {}Ω̄)",
                self.mode,
                if m == -1 {
                    String::new()
                } else {
                    (-m).to_string()
                }
            ),
        };
        if self.n == 1 {
            base
        } else {
            format!("{base}/{}", self.n)
        }
    }
}

/// One identified resonance.
#[derive(Debug, Clone, PartialEq)]
pub struct Resonance {
    /// Peak frequency ω̄ (of the most prominent peak of the cluster).
    pub omega_bar: f64,
    /// Peak frequency in the up sweep, if the peak shows there.
    pub omega_bar_up: Option<f64>,
    /// Peak frequency in the down sweep, if the peak shows there.
    pub omega_bar_down: Option<f64>,
    /// Direction of the representative peak.
    pub direction: Direction,
    /// Coordinate (q index) of the representative peak.
    pub coordinate: usize,
    /// Peak-to-peak value there (m).
    pub p2p_m: f64,
    /// Prominence ratio of the representative peak.
    pub prominence: f64,
    /// The chosen label, if any candidate is within tolerance.
    pub label: Option<Label>,
    /// All candidates within tolerance, best first.
    pub candidates: Vec<Label>,
    /// Soft, hard or linear.
    pub character: Character,
    /// Largest relative difference between up and down sweeps near the peak.
    pub hysteresis: f64,
    /// Loops of the journal orbit per period 2π/ω (from an orbit, when computed).
    pub loops: Option<usize>,
}

struct Peak {
    direction: Direction,
    coordinate: usize,
    omega_bar: f64,
    value: f64,
    prominence: f64,
}

fn series(points: &[SweepPoint], d: Direction, c: usize, w1: f64) -> Vec<(f64, f64)> {
    let mut s: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.direction == d && !matches!(p.result.outcome, Outcome::Failed(_)))
        .map(|p| (p.result.omega_rad_s / w1, p.result.p2p_m[c]))
        .collect();
    s.sort_by(|a, b| a.0.total_cmp(&b.0));
    s
}

fn peaks_of(s: &[(f64, f64)], opts: &ResonanceOptions) -> Vec<(usize, f64)> {
    let top = s.iter().map(|p| p.1).fold(0.0, f64::max);
    let mut out = Vec::new();
    for i in 1..s.len().saturating_sub(1) {
        let v = s[i].1;
        if !(v >= s[i - 1].1 && v > s[i + 1].1) || v < opts.min_relative_height * top {
            continue;
        }
        let mut left = v;
        let mut j = i;
        while j > 0 && s[j - 1].1 <= v {
            j -= 1;
            left = left.min(s[j].1);
        }
        let mut right = v;
        let mut j = i;
        while j + 1 < s.len() && s[j + 1].1 <= v {
            j += 1;
            right = right.min(s[j].1);
        }
        let valley = left.max(right).max(1e-300);
        let prominence = v / valley;
        if prominence >= opts.min_prominence {
            out.push((i, prominence));
        }
    }
    out
}

/// Candidate labels for a peak at `omega_bar`, best first.
pub fn candidates(
    omega_bar: f64,
    modes: &[Mode],
    spin_bar: f64,
    opts: &ResonanceOptions,
) -> Vec<Label> {
    let mut out = Vec::new();
    for m in modes {
        for n in 1..=opts.max_n {
            for mm in -2i32..=2 {
                if mm != 0 && n > 3 {
                    continue;
                }
                let lin = (m.omega_bar - mm as f64 * spin_bar) / n as f64;
                if lin <= 0.0 {
                    continue;
                }
                let dist = (omega_bar - lin).abs() / lin;
                if dist > opts.match_tolerance {
                    continue;
                }
                out.push(Label {
                    mode: m.index,
                    n,
                    m: mm,
                    omega_bar: lin,
                    shape: m.shape,
                    whirl: m.whirl,
                    score: dist + 0.01 * (n as f64 - 1.0) + 0.03 * mm.abs() as f64,
                });
            }
        }
    }
    out.sort_by(|a, b| a.score.total_cmp(&b.score));
    out
}

/// Finds and labels the resonances of a sweep (see the module documentation).
pub fn identify_resonances(
    points: &[SweepPoint],
    modes: &[Mode],
    omega1: f64,
    spin_bar: f64,
    opts: &ResonanceOptions,
) -> Vec<Resonance> {
    let mut all: Vec<Peak> = Vec::new();
    for d in [Direction::Up, Direction::Down] {
        for c in 0..5 {
            let s = series(points, d, c, omega1);
            for (i, prominence) in peaks_of(&s, opts) {
                all.push(Peak {
                    direction: d,
                    coordinate: c,
                    omega_bar: s[i].0,
                    value: s[i].1,
                    prominence,
                });
            }
        }
    }
    all.sort_by(|a, b| a.omega_bar.total_cmp(&b.omega_bar));
    let mut clusters: Vec<Vec<Peak>> = Vec::new();
    for p in all {
        match clusters.last_mut() {
            Some(c)
                if (p.omega_bar - c[0].omega_bar).abs() <= opts.cluster_width * c[0].omega_bar =>
            {
                c.push(p)
            }
            _ => clusters.push(vec![p]),
        }
    }
    clusters
        .into_iter()
        .map(|c| {
            let rep = c
                .iter()
                .max_by(|a, b| a.prominence.total_cmp(&b.prominence))
                .expect("non-empty cluster");
            // where each sweep direction peaks on the representative coordinate, within the
            // cluster's span (a jump may put the two directions' peaks apart)
            let lo = c.iter().map(|p| p.omega_bar).fold(f64::INFINITY, f64::min) * 0.97;
            let hi = c.iter().map(|p| p.omega_bar).fold(0.0, f64::max) * 1.03;
            let at = |d: Direction| {
                series(points, d, rep.coordinate, omega1)
                    .into_iter()
                    .filter(|(x, _)| *x >= lo && *x <= hi)
                    .max_by(|a, b| a.1.total_cmp(&b.1))
                    .map(|(x, _)| x)
            };
            let (up, down) = (at(Direction::Up), at(Direction::Down));
            // hysteresis near the peak, on the representative coordinate
            let su = series(points, Direction::Up, rep.coordinate, omega1);
            let sd = series(points, Direction::Down, rep.coordinate, omega1);
            let mut hysteresis: f64 = 0.0;
            let mut lean = 0.0; // Σ (down − up) where they differ: > 0 soft, < 0 hard
            for (x, vu) in &su {
                if (x - rep.omega_bar).abs() > 0.08 * rep.omega_bar {
                    continue;
                }
                if let Some((_, vd)) = sd
                    .iter()
                    .find(|(xd, _)| (xd - x).abs() < 1e-9 * x.abs().max(1.0))
                {
                    let rel = (vu - vd).abs() / vu.max(*vd).max(1e-300);
                    hysteresis = hysteresis.max(rel);
                    if rel > 0.05 {
                        lean += vd - vu;
                    }
                }
            }
            let mut cands = candidates(rep.omega_bar, modes, spin_bar, opts);
            // a hysteretic peak leans away from its linear frequency: soft peaks lie below it,
            // hard ones above; candidates on the wrong side are penalised
            let (lo, hi) = (0.99 * rep.omega_bar, 1.01 * rep.omega_bar);
            match hysteretic_character(hysteresis, lean) {
                Some(Character::Soft) => cands
                    .iter_mut()
                    .filter(|c| c.omega_bar < hi)
                    .for_each(|c| c.score += 0.1),
                Some(Character::Hard) => cands
                    .iter_mut()
                    .filter(|c| c.omega_bar > lo)
                    .for_each(|c| c.score += 0.1),
                _ => {}
            }
            cands.sort_by(|a, b| a.score.total_cmp(&b.score));
            let label = cands.first().copied();
            let character = character_of(hysteresis, lean, rep.omega_bar, label.as_ref());
            Resonance {
                omega_bar: rep.omega_bar,
                omega_bar_up: up,
                omega_bar_down: down,
                direction: rep.direction,
                coordinate: rep.coordinate,
                p2p_m: rep.value,
                prominence: rep.prominence,
                label,
                candidates: cands,
                character,
                hysteresis,
                loops: None,
            }
        })
        .collect()
}

/// Soft or hard from the up/down hysteresis alone (`None` without hysteresis): where the two
/// sweeps differ, the one that stays on the large-amplitude branch tells the lean — the down
/// sweep for a soft (left-leaning) resonance, the up sweep for a hard one.
fn hysteretic_character(hysteresis: f64, lean: f64) -> Option<Character> {
    if hysteresis <= 0.05 {
        None
    } else if lean > 0.0 {
        Some(Character::Soft)
    } else if lean < 0.0 {
        Some(Character::Hard)
    } else {
        None
    }
}

fn character_of(hysteresis: f64, lean: f64, peak: f64, label: Option<&Label>) -> Character {
    if let Some(c) = hysteretic_character(hysteresis, lean) {
        return c;
    }
    match label {
        Some(l) if peak < l.omega_bar * 0.98 => Character::Soft,
        Some(l) if peak > l.omega_bar * 1.02 => Character::Hard,
        _ => Character::Linear,
    }
}

/// Refines a resonance with an orbit computed at its peak: counts the loops of the journal
/// with the larger radial motion, and, among the candidates, prefers those whose mode class
/// (axial, or forward / backward whirl) matches the resonant tone `nω + mΩ` of the orbit's
/// spectrum.
pub fn refine_with_orbit(r: &mut Resonance, orbit: &Orbit, spin: f64, omega: f64, loops: usize) {
    r.loops = Some(loops);
    let measured = |l: &Label| tone_class(orbit, l.n as f64 * omega + l.m as f64 * spin);
    let strongest = r
        .candidates
        .iter()
        .map(|c| measured(c).2)
        .fold(0.0, f64::max);
    let agreeing = r
        .candidates
        .iter()
        .find(|c| {
            let (axial, fwd, amplitude) = measured(c);
            if amplitude < 0.3 * strongest {
                return false;
            }
            match c.shape {
                ModeShape::Axial => axial,
                _ if axial => false,
                _ => match c.whirl {
                    Whirl::Forward => fwd > 0.0,
                    Whirl::Backward => fwd < 0.0,
                    Whirl::None => true,
                },
            }
        })
        .copied();
    if let Some(a) = agreeing {
        r.label = Some(a);
    }
}

/// `(axial dominant, forward share, amplitude)` of the orbit's motion at frequency `freq`
/// (rad/s), from the single-frequency Fourier projection of every coordinate over the record;
/// the amplitude is the root sum of squares over all coordinates (m).
fn tone_class(orbit: &Orbit, freq: f64) -> (bool, f64, f64) {
    let n = orbit.t.len() as f64;
    let mut amp = [(0.0f64, 0.0f64); 5];
    for (t, q) in orbit.t.iter().zip(&orbit.q) {
        let (s, c) = (freq * t).sin_cos();
        for i in 0..5 {
            amp[i].0 += 2.0 * q[i] * c / n;
            amp[i].1 -= 2.0 * q[i] * s / n;
        }
    }
    // complex amplitude z = a + ib of q = Re(z e^{iωt}); forward p = x + i y, backward m = x − i y
    let cplx = |i: usize| amp[i];
    let mut fwd = 0.0;
    let mut bwd = 0.0;
    let mut radial = 0.0;
    for (ix, iy) in [(0, 1), (2, 3)] {
        let (x, y) = (cplx(ix), cplx(iy));
        let p = (x.0 - y.1, x.1 + y.0);
        let m = (x.0 + y.1, x.1 - y.0);
        fwd += p.0 * p.0 + p.1 * p.1;
        bwd += m.0 * m.0 + m.1 * m.1;
        radial += x.0 * x.0 + x.1 * x.1 + y.0 * y.0 + y.1 * y.1;
    }
    let axial = amp[4].0 * amp[4].0 + amp[4].1 * amp[4].1;
    (
        axial > radial,
        if fwd + bwd > 0.0 {
            (fwd - bwd) / (fwd + bwd)
        } else {
            0.0
        },
        (axial + radial).sqrt(),
    )
}

/// Merges neighbouring resonances (in frequency order) that carry the same label into one,
/// represented by the most prominent; unlabelled ones are kept apart.
pub fn merge_same_labels(list: Vec<Resonance>) -> Vec<Resonance> {
    let key = |r: &Resonance| r.label.map(|l| (l.mode, l.n, l.m));
    let mut out: Vec<Resonance> = Vec::new();
    for r in list {
        match out.last_mut() {
            Some(prev) if key(prev).is_some() && key(prev) == key(&r) => {
                let keep_new = r.prominence > prev.prominence;
                let hysteresis = prev.hysteresis.max(r.hysteresis);
                let up = [prev.omega_bar_up, r.omega_bar_up];
                let down = [prev.omega_bar_down, r.omega_bar_down];
                if keep_new {
                    *prev = r;
                }
                prev.hysteresis = hysteresis;
                prev.omega_bar_up = prev.omega_bar_up.or(up[0]).or(up[1]);
                prev.omega_bar_down = prev.omega_bar_down.or(down[0]).or(down[1]);
            }
            _ => out.push(r),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::modes::modal_analysis;
    use crate::model::system::{RotorBearingSystem, SystemSpec};

    #[test]
    fn labels_read_as_the_paper_writes_them() {
        let l = Label {
            mode: 3,
            n: 2,
            m: 0,
            omega_bar: 1.0,
            shape: ModeShape::Cylindrical,
            whirl: Whirl::Forward,
            score: 0.0,
        };
        assert_eq!(l.text(), "ω̄3/2");
        assert_eq!(l.kind(), "super");
        let c = Label { m: 1, n: 1, ..l };
        assert_eq!(c.text(), "(ω̄3 − Ω̄)");
        assert_eq!(c.kind(), "combination");
    }

    #[test]
    fn candidates_rank_the_nearest_low_order_fraction_first() {
        let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let modes = modal_analysis(&s, s.spin(), None).unwrap().modes;
        let w3 = modes[2].omega_bar;
        let c = candidates(w3 / 3.0 * 0.99, &modes, 0.5, &ResonanceOptions::default());
        let best = c[0];
        assert_eq!((best.n, best.m), (3, 0));
        assert!(best.mode == 3 || best.mode == 2, "{best:?}");
    }
}

#[cfg(test)]
mod synthetic {
    use super::*;
    use crate::analysis::modes::modal_analysis;
    use crate::analysis::steady::{RunState, SteadyResult};
    use crate::model::system::{RotorBearingSystem, SystemSpec};

    /// A sweep point with the given peak-to-peak on every coordinate (m).
    fn point(
        direction: Direction,
        index: usize,
        omega: f64,
        p2p: f64,
        rest: RunState,
    ) -> SweepPoint {
        SweepPoint {
            direction,
            index,
            wall_s: 0.0,
            result: SteadyResult {
                omega_rad_s: omega,
                p2p_m: [p2p; 5],
                min_m: [0.0; 5],
                max_m: [p2p; 5],
                mean_m: [0.0; 5],
                rms_m: [p2p / 3.0; 5],
                outcome: Outcome::Steady,
                windows: 2,
                window_s: 0.01,
                simulated_s: 0.02,
                rhs_evaluations: 0,
                end: rest,
                diagnostics: Default::default(),
            },
        }
    }

    /// Lorentzian peak of height `h` at `x0` with half width `w`.
    fn peak(x: f64, x0: f64, h: f64, w: f64) -> f64 {
        h / (1.0 + ((x - x0) / w).powi(2))
    }

    #[test]
    fn synthetic_response_is_labelled_with_mode_fraction_and_character() {
        let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let modes = modal_analysis(&s, s.spin(), None).unwrap().modes;
        let w1 = s.omega1();
        let (w3, w5) = (modes[2].omega_bar, modes[4].omega_bar);
        let rest = RunState::rest(&s);
        let grid: Vec<f64> = (0..700).map(|i| 0.3 + 6.5 * i as f64 / 699.0).collect();
        let mut pts = Vec::new();
        for (dir, k) in [(Direction::Up, 0), (Direction::Down, 1)] {
            for (i, &x) in grid.iter().enumerate() {
                let tail = |x0: f64, h: f64| peak(x, x0, h, 0.02 * x0);
                // soft main resonance of mode 3: an upper branch falling from 0.92 ω̄3 to ω̄3;
                // the down sweep follows it to its left end, the up sweep jumps onto it at
                // 0.96 ω̄3
                let r3 = x / w3;
                let upper3 = 0.8 - 3.0 * (r3 - 0.92);
                let on3 = if k == 1 {
                    (0.92..=1.0).contains(&r3)
                } else {
                    (0.96..=1.0).contains(&r3)
                };
                let soft = if on3 { upper3 } else { tail(w3, 0.08) };
                // hard main resonance of mode 5: an upper branch rising from ω̄5 to 1.05 ω̄5;
                // the up sweep follows it to its right end, the down sweep jumps onto it at
                // 1.01 ω̄5
                let r5 = x / w5;
                let upper5 = 0.3 + 3.0 * (r5 - 1.0);
                let on5 = if k == 0 {
                    (1.0..=1.05).contains(&r5)
                } else {
                    (1.0..=1.01).contains(&r5)
                };
                let hard = if on5 { upper5 } else { tail(w5, 0.05) };
                // a linear super-resonance at ω̄3/2
                let v = 0.01 + soft + hard + peak(x, w3 / 2.0, 0.05, 0.01);
                pts.push(point(dir, i, x * w1, v * 1e-6, rest));
            }
        }
        let found = identify_resonances(&pts, &modes, w1, 0.5, &ResonanceOptions::default());
        let find = |x: f64| {
            found
                .iter()
                .find(|r| (r.omega_bar - x).abs() < 0.06 * x)
                .unwrap_or_else(|| panic!("no resonance near {x}: {found:?}"))
        };
        let main3 = find(0.94 * w3);
        let l = main3.label.unwrap();
        assert!(l.mode == 3 || l.mode == 2, "{l:?}");
        assert_eq!((l.n, l.m), (1, 0));
        assert_eq!(main3.character, Character::Soft);
        let sup = find(w3 / 2.0);
        let l = sup.label.unwrap();
        assert_eq!((l.n, l.m), (2, 0), "{l:?}");
        assert_eq!(sup.character, Character::Linear);
        let main5 = find(1.04 * w5);
        let l = main5.label.unwrap();
        assert!(l.mode == 5 || l.mode == 4);
        assert_eq!(main5.character, Character::Hard);
        assert_eq!(found.len(), 3, "{found:?}");
    }
}
