//! Candidate peaks of a sweep: local maxima of any coordinate's p2p on either direction, with
//! their prominence, grouped by sweep point; the hysteresis near a peak; the nonlinear shift of
//! each mode's main resonance seen on the sweep.

use super::options::ResonanceOptions;
use crate::analysis::modes::Mode;
use crate::analysis::steady::Outcome;
use crate::analysis::sweep::{Direction, SweepPoint};

/// A candidate peak at one sweep point.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Candidate {
    /// Direction of the sweep point.
    pub direction: Direction,
    /// Index of the peak's point in the sweep's point list.
    pub point: usize,
    /// Indices of the neighbouring points of the same direction (lower and higher ω̄).
    pub neighbours: [Option<usize>; 2],
    /// ω̄ of the point.
    pub omega_bar: f64,
    /// The most prominent coordinate (q index).
    pub coordinate: usize,
    /// Its p2p (m).
    pub p2p_m: f64,
    /// Its prominence.
    pub prominence: f64,
    /// Every coordinate that peaks at the point, with its prominence.
    pub coordinates: Vec<(usize, f64)>,
    /// Both directions are on the same branch here and peak together.
    pub both_directions: bool,
}

/// The non-failed points of direction `d` in ascending ω̄: `(ω̄, index into points)`.
pub fn ordered(points: &[SweepPoint], d: Direction, omega1: f64) -> Vec<(f64, usize)> {
    let mut s: Vec<(f64, usize)> = points
        .iter()
        .enumerate()
        .filter(|(_, p)| p.direction == d && !matches!(p.result.outcome, Outcome::Failed(_)))
        .map(|(i, p)| (p.result.omega_rad_s / omega1, i))
        .collect();
    s.sort_by(|a, b| a.0.total_cmp(&b.0));
    s
}

/// Local maxima of `v` with their prominence (≥ `min_prominence`, height ≥ `min_relative_height`
/// of the largest value): `(position, prominence)`.
pub fn local_peaks(v: &[f64], min_prominence: f64, min_relative_height: f64) -> Vec<(usize, f64)> {
    let top = v.iter().copied().fold(0.0, f64::max);
    let mut out = Vec::new();
    for i in 1..v.len().saturating_sub(1) {
        let x = v[i];
        if !(x >= v[i - 1] && x > v[i + 1]) || x < min_relative_height * top {
            continue;
        }
        let mut left = x;
        let mut j = i;
        while j > 0 && v[j - 1] <= x {
            j -= 1;
            left = left.min(v[j]);
        }
        let mut right = x;
        let mut j = i;
        while j + 1 < v.len() && v[j + 1] <= x {
            j += 1;
            right = right.min(v[j]);
        }
        let prominence = x / left.max(right).max(1e-300);
        if prominence >= min_prominence {
            out.push((i, prominence));
        }
    }
    out
}

/// The candidates of a sweep, in ascending ω̄ (see the module documentation of
/// [`super`]).
pub fn find_candidates(
    points: &[SweepPoint],
    omega1: f64,
    opts: &ResonanceOptions,
) -> Vec<Candidate> {
    let mut out: Vec<Candidate> = Vec::new();
    for d in [Direction::Up, Direction::Down] {
        let s = ordered(points, d, omega1);
        for c in 0..5 {
            let v: Vec<f64> = s.iter().map(|&(_, i)| points[i].result.p2p_m[c]).collect();
            for (k, prominence) in local_peaks(&v, opts.min_prominence, opts.min_relative_height) {
                let point = s[k].1;
                match out.iter_mut().find(|x| x.point == point) {
                    Some(x) => {
                        x.coordinates.push((c, prominence));
                        if prominence > x.prominence {
                            x.coordinate = c;
                            x.prominence = prominence;
                            x.p2p_m = v[k];
                        }
                    }
                    None => out.push(Candidate {
                        direction: d,
                        point,
                        neighbours: [k.checked_sub(1).map(|j| s[j].1), s.get(k + 1).map(|x| x.1)],
                        omega_bar: s[k].0,
                        coordinate: c,
                        p2p_m: v[k],
                        prominence,
                        coordinates: vec![(c, prominence)],
                        both_directions: false,
                    }),
                }
            }
        }
    }
    // the down sweep's candidate at an ω̄ where the up sweep has one on the same branch (the
    // three points agree within 2 % in every coordinate) is the same candidate
    let same = |a: usize, b: usize| {
        let (pa, pb) = (&points[a].result.p2p_m, &points[b].result.p2p_m);
        let top = pa.iter().chain(pb).copied().fold(0.0, f64::max);
        pa.iter()
            .zip(pb)
            .all(|(x, y)| (x - y).abs() <= 0.02 * x.max(*y).max(0.05 * top))
    };
    let mut merged: Vec<Candidate> = Vec::new();
    for c in out {
        let twin = merged.iter_mut().find(|m| {
            m.direction != c.direction
                && (m.omega_bar - c.omega_bar).abs() <= 1e-9 * c.omega_bar
                && same(m.point, c.point)
                && match (m.neighbours, c.neighbours) {
                    ([Some(a), Some(b)], [Some(x), Some(y)]) => {
                        (same(a, x) && same(b, y)) || (same(a, y) && same(b, x))
                    }
                    _ => false,
                }
        });
        match twin {
            Some(m) => {
                m.both_directions = true;
                for (k, p) in c.coordinates {
                    if !m.coordinates.iter().any(|(j, _)| *j == k) {
                        m.coordinates.push((k, p));
                    }
                }
            }
            None => merged.push(c),
        }
    }
    merged.sort_by(|a, b| a.omega_bar.total_cmp(&b.omega_bar));
    merged
}

/// `(largest relative up/down difference, Σ(down − up) where they differ by more than 5 %)` of
/// coordinate `c` within 8 % of `omega_bar`.
pub fn hysteresis(points: &[SweepPoint], c: usize, omega_bar: f64, omega1: f64) -> (f64, f64) {
    let su = ordered(points, Direction::Up, omega1);
    let sd = ordered(points, Direction::Down, omega1);
    let mut hysteresis: f64 = 0.0;
    let mut lean = 0.0;
    for &(x, iu) in &su {
        if (x - omega_bar).abs() > 0.08 * omega_bar {
            continue;
        }
        if let Some(&(_, id)) = sd
            .iter()
            .find(|(xd, _)| (xd - x).abs() < 1e-9 * x.abs().max(1.0))
        {
            let (vu, vd) = (points[iu].result.p2p_m[c], points[id].result.p2p_m[c]);
            let rel = (vu - vd).abs() / vu.max(vd).max(1e-300);
            hysteresis = hysteresis.max(rel);
            if rel > 0.05 {
                lean += vd - vu;
            }
        }
    }
    (hysteresis, lean)
}

/// Where coordinate `c` of direction `d` peaks within `[lo, hi]` (ω̄).
pub fn peak_in(
    points: &[SweepPoint],
    d: Direction,
    c: usize,
    lo: f64,
    hi: f64,
    omega1: f64,
) -> Option<f64> {
    ordered(points, d, omega1)
        .into_iter()
        .filter(|(x, _)| *x >= lo && *x <= hi)
        .max_by(|a, b| points[a.1].result.p2p_m[c].total_cmp(&points[b.1].result.p2p_m[c]))
        .map(|(x, _)| x)
}

/// The nonlinear shift of mode `m`'s main resonance seen on the sweep: the relative distance
/// from ω̄ₖ of the largest p2p of the mode's dominant coordinate within `max_shift` of ω̄ₖ (when
/// it is an interior local maximum); where the up and down sweeps differ there (a fold), the
/// largest distance of the contiguous points above half of that peak (a soft resonance's upper
/// branch reaches down to its fold); capped at `max_shift`, 0 when the mode shows no peak.
/// The window ends at the midpoint to any other mode that is distinguishable by frequency
/// (farther than three damping ratios), so that a neighbour's peak is not taken for this
/// mode's. Returns `(shift, p2p at the main peak (m))`.
pub fn mode_shift(
    points: &[SweepPoint],
    m: &Mode,
    modes: &[Mode],
    omega1: f64,
    max_shift: f64,
) -> (f64, f64) {
    let c = m.dominant_coordinate();
    let (mut lo, mut hi) = (
        m.omega_bar * (1.0 - max_shift),
        m.omega_bar * (1.0 + max_shift),
    );
    for o in modes {
        let gap = o.omega_bar - m.omega_bar;
        if gap.abs() <= 3.0 * m.damping_ratio.max(o.damping_ratio) * m.omega_bar {
            continue;
        }
        let mid = 0.5 * (o.omega_bar + m.omega_bar);
        if gap > 0.0 {
            hi = hi.min(mid);
        } else {
            lo = lo.max(mid);
        }
    }
    let mut shift: f64 = 0.0;
    let mut peak: f64 = 0.0;
    for d in [Direction::Up, Direction::Down] {
        let s: Vec<(f64, f64)> = ordered(points, d, omega1)
            .into_iter()
            .map(|(x, i)| (x, points[i].result.p2p_m[c]))
            .collect();
        let inside: Vec<usize> = (0..s.len())
            .filter(|&i| s[i].0 >= lo && s[i].0 <= hi)
            .collect();
        let Some(&best) = inside.iter().max_by(|&&a, &&b| s[a].1.total_cmp(&s[b].1)) else {
            continue;
        };
        let edge = Some(&best) == inside.first() || Some(&best) == inside.last();
        if edge || best == 0 || best + 1 >= s.len() {
            continue;
        }
        let half = 0.5 * s[best].1;
        peak = peak.max(s[best].1);
        // without hysteresis the peak's own place is the shift; with it (a fold), the branch
        // above half the peak reaches farther from ω̄ₖ
        if hysteresis(points, c, s[best].0, omega1).0 <= 0.05 {
            shift = shift.max((s[best].0 - m.omega_bar).abs() / m.omega_bar);
            continue;
        }
        let (mut a, mut b) = (best, best);
        while a > 0 && s[a - 1].1 >= half && s[a - 1].0 >= lo {
            a -= 1;
        }
        while b + 1 < s.len() && s[b + 1].1 >= half && s[b + 1].0 <= hi {
            b += 1;
        }
        for x in [s[a].0, s[b].0, s[best].0] {
            shift = shift.max((x - m.omega_bar).abs() / m.omega_bar);
        }
    }
    (shift.min(max_shift), peak)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lorentzian peaks of known height on a flat floor: each is found, with the prominence
    /// height over the higher separating valley; a 2 % ripple stays under a 3 % threshold.
    #[test]
    fn local_peaks_report_their_prominence_over_the_higher_valley() {
        let x: Vec<f64> = (0..400).map(|i| i as f64 * 0.01).collect();
        let lor = |x: f64, x0: f64, h: f64| h / (1.0 + ((x - x0) / 0.03).powi(2));
        let v: Vec<f64> = x
            .iter()
            .map(|&x| 1.0 + lor(x, 1.0, 4.0) + lor(x, 2.5, 0.5) + lor(x, 3.5, 0.02))
            .collect();
        let p = local_peaks(&v, 1.03, 0.0);
        assert_eq!(p.len(), 2, "{p:?}");
        assert!((x[p[0].0] - 1.0).abs() < 1e-9 && (x[p[1].0] - 2.5).abs() < 1e-9);
        assert!((p[0].1 - 5.0 / v[170]).abs() < 0.05, "{p:?}");
        assert!((p[1].1 - 1.5).abs() < 0.01, "{p:?}");
        assert_eq!(local_peaks(&v, 1.01, 0.0).len(), 3);
    }
}
