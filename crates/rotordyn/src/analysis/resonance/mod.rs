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
pub mod label;
pub mod options;
pub mod paper;
pub mod peaks;
pub mod study;
pub mod tones;

pub use identify::{explain, Explanation, ModeBand, ToneEvidence};
pub use label::{Character, Kind, Label};
pub use options::{InvalidOption, ResonanceOptions};
pub use paper::{compare, PaperRow};
pub use peaks::{find_candidates, Candidate};
pub use study::{study, Found, Probe, Resonance, ResonanceStudy, StudyOptions};
pub use tones::{project, tone_set, Tone, ToneSpectrum};
