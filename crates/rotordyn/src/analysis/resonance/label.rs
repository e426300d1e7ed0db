//! How an identified resonance is named: its label (the tone that meets a mode), its kind, and
//! its character (soft, hard or linear) from the hysteresis and the lean of its peak.

use super::tones::Tone;
use crate::analysis::modes::{ModeShape, Whirl};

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
