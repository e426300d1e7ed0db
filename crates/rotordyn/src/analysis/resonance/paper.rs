//! The seed paper's list of resonances under joint excitation (ω̄₃, ω̄₃/2, ω̄₃/3, ω̄₃/4, ω̄₃/5,
//! ω̄₄, ω̄₅, ω̄₅/2, ω̄₅/3, and small peaks at other fractions of ω̄₄ and ω̄₅) set beside a study's
//! result: reproduced or not, where, how strong, and why not where not.
//!
//! An entry ω̄ₖ/n is reproduced by a named resonance of kind main or super of order n whose
//! mode is k or indistinguishable from k by frequency (within three damping ratios: the
//! backward and forward cylindrical modes 2 and 3 of this rotor are 1 % apart). Otherwise the
//! reason is read from the study and the sweep: a candidate near ω̄ₖ/n that another tone
//! explains, or that no tone explains; a local peak there below the candidate threshold; or no
//! peak at all.

use super::label::Kind;
use super::options::ResonanceOptions;
use super::peaks::{local_peaks, ordered};
use super::study::{Found, ResonanceStudy};
use crate::analysis::modes::Mode;
use crate::analysis::sweep::{Direction, SweepPoint};
use crate::model::COORDINATE_NAMES;

/// The paper's entries `(mode, n)`.
pub const PAPER_LIST: [(usize, usize); 9] = [
    (3, 1),
    (3, 2),
    (3, 3),
    (3, 4),
    (3, 5),
    (4, 1),
    (5, 1),
    (5, 2),
    (5, 3),
];

/// One row of the comparison.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PaperRow {
    /// The paper's label (`ω̄3/2`), or `other fractions of ω̄4, ω̄5`.
    pub paper: String,
    /// The linear frequency ω̄ₖ/n of this model (NaN for the "other fractions" row; `null` in
    /// JSON).
    #[cfg_attr(feature = "serde", serde(with = "nan_as_null"))]
    pub linear_omega_bar: f64,
    /// Reproduced by this model.
    pub reproduced: bool,
    /// Where (ω̄ of the peak) and by which label, when reproduced.
    pub found: Vec<(f64, String)>,
    /// How strong: the peak's prominence and p2p (m) in its coordinate, when reproduced.
    pub strength: Option<(f64, f64, usize)>,
    /// Why not, or a remark.
    pub reason: String,
}

/// A float that may be NaN as a JSON number or `null` (JSON has no NaN).
#[cfg(feature = "serde")]
mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        (!v.is_nan()).then_some(*v).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}

fn same_mode(modes: &[Mode], a: usize, b: usize) -> bool {
    let (Some(ma), Some(mb)) = (
        modes.iter().find(|m| m.index == a),
        modes.iter().find(|m| m.index == b),
    ) else {
        return a == b;
    };
    a == b
        || (ma.shape == mb.shape
            && (ma.omega_bar - mb.omega_bar).abs()
                <= 3.0 * ma.damping_ratio.max(mb.damping_ratio) * ma.omega_bar)
}

/// The comparison of `study` (of the sweep `points`, modes `modes`) with the paper's list.
pub fn compare(
    study: &ResonanceStudy,
    points: &[SweepPoint],
    modes: &[Mode],
    omega1: f64,
    opts: &ResonanceOptions,
) -> Vec<PaperRow> {
    let range = points
        .iter()
        .map(|p| p.result.omega_rad_s / omega1)
        .fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
    let mut rows: Vec<PaperRow> = PAPER_LIST
        .iter()
        .map(|&(k, n)| {
            let Some(mode) = modes.iter().find(|m| m.index == k) else {
                return PaperRow {
                    paper: paper_label(k, n),
                    linear_omega_bar: f64::NAN,
                    reproduced: false,
                    found: Vec::new(),
                    strength: None,
                    reason: format!("this model has no mode {k}"),
                };
            };
            let lin = mode.omega_bar / n as f64;
            reproduced(study, modes, k, n, lin).unwrap_or_else(|| {
                let reason = if lin < range.0 || lin > range.1 {
                    format!(
                        "ω̄{k}/{n} = {lin:.3} is outside the swept range {:.2}…{:.2}",
                        range.0, range.1
                    )
                } else {
                    why_not(study, points, lin, omega1, opts)
                };
                PaperRow {
                    paper: paper_label(k, n),
                    linear_omega_bar: lin,
                    reproduced: false,
                    found: Vec::new(),
                    strength: None,
                    reason,
                }
            })
        })
        .collect();
    rows.push(other_fractions(study));
    rows
}

/// The paper's label of `(mode k, n)`: `ω̄k`, or `ω̄k/n`.
fn paper_label(k: usize, n: usize) -> String {
    if n == 1 {
        format!("ω̄{k}")
    } else {
        format!("ω̄{k}/{n}")
    }
}

/// Where and by which label each of `found` is named.
fn where_found(found: &[&Found]) -> Vec<(f64, String)> {
    found
        .iter()
        .map(|f| {
            (
                f.resonance.omega_bar,
                f.resonance.label.map(|l| l.text()).unwrap_or_default(),
            )
        })
        .collect()
}

/// The row of the paper's `ω̄k/n` (linear frequency `lin`) when the study names it: a main or
/// super resonance of order n of mode k or of a mode of the same shape within the damping
/// width; the strength is that of the most prominent.
fn reproduced(
    study: &ResonanceStudy,
    modes: &[Mode],
    k: usize,
    n: usize,
    lin: f64,
) -> Option<PaperRow> {
    let hits: Vec<&Found> = study
        .resonances
        .iter()
        .filter(|f| {
            f.resonance.label.is_some_and(|l| {
                matches!(l.kind(), Kind::Main | Kind::Super)
                    && l.n == n
                    && same_mode(modes, l.mode, k)
            })
        })
        .collect();
    let best = hits
        .iter()
        .max_by(|a, b| a.resonance.prominence.total_cmp(&b.resonance.prominence))?;
    let r = &best.resonance;
    let other_mode = hits
        .iter()
        .filter_map(|f| f.resonance.label)
        .any(|l| l.mode != k);
    Some(PaperRow {
        paper: paper_label(k, n),
        linear_omega_bar: lin,
        reproduced: true,
        found: where_found(&hits),
        strength: Some((r.prominence, r.p2p_m, r.coordinate)),
        reason: if other_mode {
            format!(
                "named for the whirl partner of mode {k} (the same shape within the damping width: a planar support vibration drives both)"
            )
        } else {
            String::new()
        },
    })
}

/// The last row: small peaks named at other fractions of ω̄4, ω̄5 than the paper lists.
fn other_fractions(study: &ResonanceStudy) -> PaperRow {
    let others: Vec<&Found> = study
        .resonances
        .iter()
        .filter(|f| {
            f.resonance.label.is_some_and(|l| {
                (l.mode == 4 || l.mode == 5)
                    && l.n >= 2
                    && !PAPER_LIST.contains(&(l.mode, l.n))
                    && l.m == 0
            })
        })
        .collect();
    PaperRow {
        paper: "other fractions of ω̄4, ω̄5".into(),
        linear_omega_bar: f64::NAN,
        reproduced: !others.is_empty(),
        found: where_found(&others),
        strength: others
            .iter()
            .max_by(|a, b| a.resonance.prominence.total_cmp(&b.resonance.prominence))
            .map(|f| {
                (
                    f.resonance.prominence,
                    f.resonance.p2p_m,
                    f.resonance.coordinate,
                )
            }),
        reason: if others.is_empty() {
            "no super-resonance of modes 4 or 5 beyond ω̄5/2, ω̄5/3 is named".into()
        } else {
            String::new()
        },
    }
}

/// Why no resonance is named near `lin` (ω̄).
fn why_not(
    study: &ResonanceStudy,
    points: &[SweepPoint],
    lin: f64,
    omega1: f64,
    opts: &ResonanceOptions,
) -> String {
    let coords = &COORDINATE_NAMES;
    let near = |x: f64| (x - lin).abs() <= 0.05 * lin;
    if let Some(f) = study
        .resonances
        .iter()
        .find(|f| near(f.resonance.omega_bar))
    {
        return format!(
            "the peak at ω̄ = {:.3} is named {} instead: its growing tone is {}",
            f.resonance.omega_bar,
            f.resonance.label.map(|l| l.text()).unwrap_or_default(),
            f.resonance
                .resonant()
                .map_or(String::new(), |e| e.tone.text())
        );
    }
    if let Some(f) = study
        .unexplained
        .iter()
        .find(|f| near(f.resonance.omega_bar))
    {
        return format!(
            "a candidate at ω̄ = {:.3} ({:.0} % above its surroundings in {}) fits no mode: {}",
            f.resonance.omega_bar,
            100.0 * (f.resonance.prominence - 1.0),
            coords[f.resonance.coordinate],
            f.resonance.note.clone().unwrap_or_default()
        );
    }
    // the most prominent local maximum within 3 % of lin, below the candidate threshold
    let mut best: Option<(f64, f64, usize)> = None;
    for d in [Direction::Up, Direction::Down] {
        let s = ordered(points, d, omega1);
        for c in 0..5 {
            let v: Vec<f64> = s.iter().map(|&(_, i)| points[i].result.p2p_m[c]).collect();
            for (k, p) in local_peaks(&v, 1.0, 0.0) {
                if (s[k].0 - lin).abs() <= 0.03 * lin && best.is_none_or(|b| p > b.1) {
                    best = Some((s[k].0, p, c));
                }
            }
        }
    }
    match best {
        Some((x, p, c)) if p < opts.min_prominence => format!(
            "the largest local peak near ω̄ = {lin:.3} (at {x:.3}, in {}) is {:.1} % above its surroundings, below the {:.0} % candidate threshold",
            coords[c],
            100.0 * (p - 1.0),
            100.0 * (opts.min_prominence - 1.0)
        ),
        Some((x, p, c)) => format!(
            "a local peak at ω̄ = {x:.3} in {} ({:.1} % above its surroundings) is below the height threshold ({:.0} % of the coordinate's largest p2p)",
            coords[c],
            100.0 * (p - 1.0),
            100.0 * opts.min_relative_height
        ),
        None => format!("no coordinate has a local peak within 3 % of ω̄ = {lin:.3}"),
    }
}
