//! Identification of the resonances of a frequency response by their spectra: every local peak
//! of any coordinate's p2p is a candidate, and it is named by the tone that grows there.
//!
//! # Method
//! 1. **Candidates** ([`peaks`]). For every coordinate and sweep direction, a local maximum of
//!    the p2p whose *prominence* — its ratio to the higher of the two valleys that separate it
//!    from higher ground on either side — is at least `min_prominence` (a few per cent), and
//!    whose height is at least `min_relative_height` of that coordinate's maximum. Peaks of
//!    several coordinates at one sweep point are one candidate (represented by the most
//!    prominent); the two directions' candidates at one ω̄ are one when both sweeps are on the
//!    same branch there.
//! 2. **Tones** ([`tones`], [`study()`]). The sweep's points carry their spectra only implicitly:
//!    at the candidate and its two neighbours the steady state is recomputed from the sweep's own
//!    state at each (so on the branch that carries the peak) and recorded, and every tone
//!    `(n/q)ω + mΩ` is projected out.
//! 3. **Name** ([`identify`]). The tone that grows at the peak must lie within the band of a
//!    mode k (its damping width, the nonlinear shift of its main resonance seen on the sweep
//!    and the grid step), and its growing part must have mode k's shape (correlation with the
//!    linearised mode vector). The label is *main* (`ω̄ₖ`: tone ω), *super* (`ω̄ₖ/n`: tone nω),
//!    *sub* (`q·ω̄ₖ`: tone ω/q) or *combination* (`(ω̄ₖ − mΩ̄)/n`: tone nω + mΩ). Candidates that
//!    fit nothing stay in an *unexplained* list with their evidence.
//! 4. **Merge.** Neighbouring candidates with the same label within `cluster_width` are one
//!    resonance, represented by the most prominent.
//! 5. **Character.** With hysteresis (up and down sweeps differing by more than 5 % near the
//!    peak), *soft* when the down sweep carries the larger response where they differ (it
//!    follows the upper branch of a left-leaning curve down to its fold), *hard* when the up
//!    sweep does. Without hysteresis, from the lean of the peak relative to the label's linear
//!    frequency: more than 2 % below is soft, above is hard, otherwise *linear*.
//! 6. **Orbit.** The orbit of a resonance is the recorded steady state at its peak; its loops
//!    per period 2π/ω are the winding of the journal's orbit about its centre, set beside the
//!    seed paper's rule (n loops at ω̄ₖ/n) with a note where they differ.

pub mod identify;
pub mod paper;
pub mod peaks;
pub mod study;
pub mod tones;

pub use identify::{explain, Explanation, ModeBand, ToneEvidence};
pub use paper::{compare, PaperRow};
pub use peaks::{find_candidates, Candidate};
pub use study::{study, Found, Probe, ResonanceStudy, StudyOptions};
pub use tones::{project, tone_set, Tone, ToneSpectrum};

use super::modes::{ModeShape, Whirl};
use super::sweep::Direction;

/// Settings of the identification; [`ResonanceOptions::validate`] checks them.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ResonanceOptions {
    /// Minimum ratio of a candidate peak to its higher neighbouring valley (recorded as the
    /// resonance's prominence; not a gate alone).
    pub min_prominence: f64,
    /// Minimum height relative to the coordinate's largest value.
    pub min_relative_height: f64,
    /// Relative width within which candidates with the same label are one resonance.
    pub cluster_width: f64,
    /// Multiple of the damping ratio in a mode's band.
    pub band_damping: f64,
    /// Largest nonlinear shift of a main resonance taken from the sweep (relative).
    pub max_shift: f64,
    /// Smallest share of the growth for a tone to name a resonance.
    pub min_share: f64,
    /// Smallest correlation of the growing part with the modes in band.
    pub min_correlation: f64,
    /// Largest multiple n of ω in the tones examined.
    pub max_n: usize,
    /// Largest multiple |m| of Ω in the tones examined.
    pub max_m: i32,
}

impl Default for ResonanceOptions {
    fn default() -> Self {
        ResonanceOptions {
            min_prominence: 1.03,
            min_relative_height: 0.01,
            cluster_width: 0.06,
            band_damping: 3.0,
            max_shift: 0.15,
            min_share: 0.25,
            min_correlation: 0.5,
            max_n: 6,
            max_m: 2,
        }
    }
}

/// An option of the identification out of its range (the field named as in
/// [`ResonanceOptions`] or [`StudyOptions`]).
pub use crate::analysis::options::InvalidOption;

impl ResonanceOptions {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), InvalidOption> {
        let check = |ok: bool, field: &'static str, v: f64, range: &str| {
            if ok {
                Ok(())
            } else {
                Err(InvalidOption::new(
                    field,
                    format!("must be {range}, got {v}"),
                ))
            }
        };
        check(
            self.min_prominence >= 1.0 && self.min_prominence < 100.0,
            "min_prominence",
            self.min_prominence,
            "in [1, 100)",
        )?;
        check(
            (0.0..1.0).contains(&self.min_relative_height),
            "min_relative_height",
            self.min_relative_height,
            "in [0, 1)",
        )?;
        check(
            (0.0..1.0).contains(&self.cluster_width),
            "cluster_width",
            self.cluster_width,
            "in [0, 1)",
        )?;
        check(
            (0.0..=100.0).contains(&self.band_damping),
            "band_damping",
            self.band_damping,
            "in [0, 100]",
        )?;
        check(
            (0.0..1.0).contains(&self.max_shift),
            "max_shift",
            self.max_shift,
            "in [0, 1)",
        )?;
        check(
            (0.0..=1.0).contains(&self.min_share),
            "min_share",
            self.min_share,
            "in [0, 1]",
        )?;
        check(
            (0.0..=1.0).contains(&self.min_correlation),
            "min_correlation",
            self.min_correlation,
            "in [0, 1]",
        )?;
        check(
            (1..=12).contains(&self.max_n),
            "max_n",
            self.max_n as f64,
            "between 1 and 12",
        )?;
        check(
            (0..=6).contains(&self.max_m),
            "max_m",
            self.max_m as f64,
            "between 0 and 6",
        )
    }
}

/// Soft, hard or linear.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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

/// The kind of a resonance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Kind {
    /// `ω̄ₖ`: the tone ω meets mode k.
    Main,
    /// `ω̄ₖ/n`, n ≥ 2: the tone nω meets mode k.
    Super,
    /// `q·ω̄ₖ`: the subharmonic ω/q meets mode k.
    Sub,
    /// `(ω̄ₖ − mΩ̄)/n`, m ≠ 0: the tone nω + mΩ meets mode k.
    Combination,
}

impl Kind {
    /// `main`, `super`, `sub` or `combination`.
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Main => "main",
            Kind::Super => "super",
            Kind::Sub => "sub",
            Kind::Combination => "combination",
        }
    }
}

/// The label of a resonance: the tone `(n/q)ω + mΩ` meets mode k.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Label {
    /// Mode number k (1-based, by frequency at the configured spin).
    pub mode: usize,
    /// Multiple n of ω/q in the resonant tone.
    pub n: usize,
    /// Divisor q of ω in the resonant tone (1 unless a subharmonic).
    pub q: usize,
    /// Multiple m of the spin in the resonant tone (0 for `ω̄ₖ/n`).
    pub m: i32,
    /// The linear frequency of the label, `q(ω̄ₖ − mΩ̄)/n`.
    pub omega_bar: f64,
    /// Shape of mode k.
    pub shape: ModeShape,
    /// Whirl of mode k.
    pub whirl: Whirl,
}

impl Label {
    /// Main, super, sub or combination.
    pub fn kind(&self) -> Kind {
        match (self.n, self.q, self.m) {
            (1, 1, 0) => Kind::Main,
            (_, 1, 0) => Kind::Super,
            (_, _, 0) => Kind::Sub,
            _ => Kind::Combination,
        }
    }

    /// The resonant tone.
    pub fn tone(&self) -> Tone {
        Tone {
            n: self.n,
            q: self.q,
            m: self.m,
        }
    }

    /// Text such as `ω̄3`, `ω̄3/2`, `2ω̄1`, `(ω̄5 − Ω̄)/2`.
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
        let base = if self.q == 1 {
            base
        } else {
            format!("{}{base}", self.q)
        };
        if self.n == 1 {
            base
        } else {
            format!("{base}/{}", self.n)
        }
    }
}

/// One identified (or unexplained) resonance.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Resonance {
    /// Peak frequency ω̄ (of the representative candidate).
    pub omega_bar: f64,
    /// Peak frequency in the up sweep, if the peak shows there.
    pub omega_bar_up: Option<f64>,
    /// Peak frequency in the down sweep, if the peak shows there.
    pub omega_bar_down: Option<f64>,
    /// Direction of the representative peak.
    pub direction: Direction,
    /// Coordinate (q index) of the representative peak.
    pub coordinate: usize,
    /// Every coordinate that peaks there (q indices).
    pub coordinates: Vec<usize>,
    /// Peak-to-peak value there (m).
    pub p2p_m: f64,
    /// Prominence ratio of the representative peak.
    pub prominence: f64,
    /// The label, when a growing tone fits a mode.
    pub label: Option<Label>,
    /// The growing tones at the peak, largest growth first.
    pub evidence: Vec<ToneEvidence>,
    /// Index in `evidence` of the tone that carries the label.
    pub resonant_tone: Option<usize>,
    /// Soft, hard or linear.
    pub character: Character,
    /// Largest relative difference between up and down sweeps near the peak.
    pub hysteresis: f64,
    /// Loops of the orbit of the journal that moves most, per period 2π/ω (winding about its
    /// centre), when the orbit was computed.
    pub loops: Option<usize>,
    /// Why the loops differ from the paper's rule (n loops at ω̄ₖ/n), or why there is no
    /// label or orbit.
    pub note: Option<String>,
}

impl Resonance {
    /// The evidence of the resonant tone.
    pub fn resonant(&self) -> Option<&ToneEvidence> {
        self.resonant_tone.and_then(|i| self.evidence.get(i))
    }
}

/// Soft or hard from the up/down hysteresis alone (`None` without hysteresis): where the two
/// sweeps differ, the one that stays on the large-amplitude branch tells the lean — the down
/// sweep for a soft (left-leaning) resonance, the up sweep for a hard one.
pub(crate) fn hysteretic_character(hysteresis: f64, lean: f64) -> Option<Character> {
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

pub(crate) fn character_of(
    hysteresis: f64,
    lean: f64,
    peak: f64,
    label: Option<&Label>,
) -> Character {
    if let Some(c) = hysteretic_character(hysteresis, lean) {
        return c;
    }
    match label {
        Some(l) if peak < l.omega_bar * 0.98 => Character::Soft,
        Some(l) if peak > l.omega_bar * 1.02 => Character::Hard,
        _ => Character::Linear,
    }
}
