//! What one study point amounts to, read from the analysis's own rows: the largest
//! peak-to-peak response and where, the stability changes along the curve, the events the
//! analysis marks (folds, bifurcations) and, for `modes`, the natural frequencies.

use super::record::PointResult;
use serde::Serialize;

/// A stability change between two neighbouring rows of one curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Change {
    /// `loss` (stable → unstable) or `gain`.
    pub kind: &'static str,
    /// ω̄ (or the swept variable) of the row after the change.
    pub omega_bar: f64,
    /// The curve (`direction`, `branch` or `segment` value).
    pub curve: String,
}

/// An event marked by the analysis (`bifurcation` / `event` column).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Event {
    /// The analysis's name for it (`fold`, `period_doubling`, …).
    pub kind: String,
    /// Where.
    pub omega_bar: f64,
}

/// The summary of one point.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct PointSummary {
    /// The largest p2p over every `p2p_*` column and row (z0, or µm for linear bearings).
    pub max_p2p: Option<f64>,
    /// Its coordinate (`yB`, …).
    pub max_p2p_coordinate: Option<String>,
    /// Its ω̄.
    pub max_p2p_omega_bar: Option<f64>,
    /// Its curve (`up`/`down`, branch or segment number).
    pub max_p2p_curve: Option<String>,
    /// Rows with a stability verdict.
    pub stability_rows: usize,
    /// Rows found unstable.
    pub unstable_rows: usize,
    /// Changes of stability along each curve.
    pub stability_changes: Vec<Change>,
    /// Events the analysis marks.
    pub events: Vec<Event>,
    /// Natural frequencies ω̄ (`modes`).
    pub natural_omega_bars: Vec<f64>,
}

impl PointSummary {
    /// Whether the point has a stability verdict, and if so whether every row is stable.
    pub fn all_stable(&self) -> Option<bool> {
        (self.stability_rows > 0).then_some(self.unstable_rows == 0)
    }
}

fn col(header: &[String], names: &[&str]) -> Option<usize> {
    names
        .iter()
        .find_map(|n| header.iter().position(|h| h == n))
}

/// Summarises a point from its rows (and, for `orbit`, its JSON summary).
pub fn summarize(p: &PointResult) -> PointSummary {
    let h = &p.header;
    let mut s = PointSummary::default();
    let omega = col(h, &["omega_bar"]);
    let curve = col(h, &["direction", "branch", "segment"]);
    let stable = col(h, &["stable"]);
    let event = col(h, &["bifurcation", "event"]);
    let p2p: Vec<(usize, &str)> = h
        .iter()
        .enumerate()
        .filter_map(|(i, n)| n.strip_prefix("p2p_").map(|c| (i, c)))
        .collect();
    let num = |r: &[String], i: Option<usize>| -> Option<f64> {
        i.and_then(|i| r.get(i)).and_then(|v| v.parse::<f64>().ok())
    };
    let text = |r: &[String], i: Option<usize>| -> String {
        i.and_then(|i| r.get(i)).cloned().unwrap_or_default()
    };
    let mut prev: Option<(String, bool)> = None;
    for r in &p.rows {
        for &(i, c) in &p2p {
            if let Some(v) = r.get(i).and_then(|v| v.parse::<f64>().ok()) {
                if v.is_finite() && s.max_p2p.is_none_or(|m| v > m) {
                    s.max_p2p = Some(v);
                    s.max_p2p_coordinate = Some(c.to_string());
                    s.max_p2p_omega_bar = num(r, omega);
                    s.max_p2p_curve = curve.map(|_| text(r, curve));
                }
            }
        }
        let verdict = match text(r, stable).as_str() {
            "true" => Some(true),
            "false" => Some(false),
            _ => None,
        };
        let this_curve = text(r, curve);
        if let Some(v) = verdict {
            s.stability_rows += 1;
            if !v {
                s.unstable_rows += 1;
            }
            if let Some((c, pv)) = &prev {
                if *c == this_curve && *pv != v {
                    s.stability_changes.push(Change {
                        kind: if v { "gain" } else { "loss" },
                        omega_bar: num(r, omega).unwrap_or(f64::NAN),
                        curve: this_curve.clone(),
                    });
                }
            }
            prev = Some((this_curve, v));
        }
        let e = text(r, event);
        if !e.is_empty() {
            s.events.push(Event {
                kind: e,
                omega_bar: num(r, omega).unwrap_or(f64::NAN),
            });
        }
    }
    if h.first().is_some_and(|c| c == "index") && h.iter().any(|c| c == "damping_ratio") {
        s.natural_omega_bars = p.rows.iter().filter_map(|r| num(r, omega)).collect();
    }
    // the orbit's rows are its spectral lines: the p2p and the verdict are in its summary
    if let Some(info) = &p.info {
        if let Some(map) = info.get("p2p").and_then(|v| v.as_object()) {
            for (c, v) in map {
                if let Some(v) = v.as_f64() {
                    if s.max_p2p.is_none_or(|m| v > m) {
                        s.max_p2p = Some(v);
                        s.max_p2p_coordinate = Some(c.clone());
                        s.max_p2p_omega_bar = info.get("omega_bar").and_then(|w| w.as_f64());
                    }
                }
            }
        }
        if let Some(v) = info.get("stable").and_then(|v| v.as_bool()) {
            s.stability_rows += 1;
            s.unstable_rows += usize::from(!v);
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::study::point::PointOutcome;

    fn point(header: &[&str], rows: &[&[&str]]) -> PointResult {
        PointResult {
            study_index: 0,
            values: vec![],
            outcome: PointOutcome::Ok,
            exit_code: Some(0),
            message: String::new(),
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: rows
                .iter()
                .map(|r| r.iter().map(|s| s.to_string()).collect())
                .collect(),
            info: None,
            wall_s: 0.0,
            hash: String::new(),
        }
    }

    #[test]
    fn stability_changes_are_counted_along_each_curve_only() {
        let h = [
            "branch",
            "omega_bar",
            "p2p_xA",
            "p2p_yB",
            "stable",
            "bifurcation",
        ];
        let p = point(
            &h,
            &[
                &["1", "1.0", "0.1", "0.2", "true", ""],
                &["1", "1.1", "0.3", "0.9", "false", "fold"],
                &["1", "1.2", "0.2", "0.4", "", ""],
                &["1", "1.3", "0.2", "0.3", "true", ""],
                // a new curve that starts unstable is no change
                &["2", "1.3", "0.1", "0.1", "false", ""],
                &["2", "1.4", "", "", "false", ""],
            ],
        );
        let s = summarize(&p);
        assert_eq!(s.max_p2p, Some(0.9));
        assert_eq!(s.max_p2p_coordinate.as_deref(), Some("yB"));
        assert_eq!(s.max_p2p_omega_bar, Some(1.1));
        assert_eq!(s.max_p2p_curve.as_deref(), Some("1"));
        assert_eq!((s.stability_rows, s.unstable_rows), (5, 3));
        let kinds: Vec<(&str, f64)> = s
            .stability_changes
            .iter()
            .map(|c| (c.kind, c.omega_bar))
            .collect();
        assert_eq!(kinds, [("loss", 1.1), ("gain", 1.3)]);
        assert_eq!(
            s.events,
            [Event {
                kind: "fold".into(),
                omega_bar: 1.1
            }]
        );
        assert_eq!(s.all_stable(), Some(false));
        assert_eq!(summarize(&point(&h[..4], &[])).all_stable(), None);
    }
}
