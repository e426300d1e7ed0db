//! The Campbell diagram's artefacts: `campbell.csv` and the chart `campbell.svg/png`.

use crate::output::{csv_string, num, write_atomic};
use crate::plot::{Chart, LineStyle, Marker, Series};
use anyhow::Result;
use rotordyn::analysis::campbell::Campbell;
use rotordyn::model::system::RotorBearingSystem;
use std::path::Path;

/// Writes `campbell.csv` and `campbell.svg/png` of `diagram` into `out`; returns the CSV text.
pub fn write_campbell(s: &RotorBearingSystem, diagram: &Campbell, out: &Path) -> Result<String> {
    let csv = csv_text(s, diagram)?;
    write_atomic(&out.join("campbell.csv"), csv.as_bytes())?;
    chart(s, diagram).save(&out.join("campbell"), (1000, 640))?;
    Ok(csv)
}

/// `campbell.csv`: a row per spin and track.
fn csv_text(s: &RotorBearingSystem, diagram: &Campbell) -> Result<String> {
    let w1 = s.omega1();
    let spins = &diagram.spins_rad_s;
    let header = [
        "spin_bar",
        "spin_rad_s",
        "mode",
        "shape",
        "whirl",
        "omega_rad_s",
        "freq_hz",
        "omega_bar",
        "damping_ratio",
    ];
    let mut rows = Vec::new();
    for (i, spin) in spins.iter().enumerate() {
        for t in &diagram.tracks {
            let m = &t.modes[i];
            rows.push(vec![
                num(spin / w1),
                num(*spin),
                t.id.to_string(),
                t.shape.as_str().into(),
                t.whirl.as_str().into(),
                num(m.omega_rad_s),
                num(m.freq_hz),
                num(m.omega_bar),
                num(m.damping_ratio),
            ]);
        }
    }
    csv_string(&header, &rows)
}

/// The diagram: the tracks, the line ω = Ω, the critical speeds and the configured spin.
fn chart(s: &RotorBearingSystem, diagram: &Campbell) -> Chart {
    let w1 = s.omega1();
    let spins = &diagram.spins_rad_s;
    let (from, to) = (spins[0] / w1, spins[spins.len() - 1] / w1);
    let mut chart = Chart {
        title: "Campbell diagram".into(),
        x_label: "spin Ω/ω₁".into(),
        y_label: "natural frequency ω/ω₁".into(),
        ..Default::default()
    };
    for (k, t) in diagram.tracks.iter().enumerate() {
        chart.series.push(Series {
            label: format!("{}: {} {}", t.id, t.shape.as_str(), t.whirl.as_str()),
            points: spins
                .iter()
                .zip(&t.modes)
                .map(|(sp, m)| (sp / w1, m.omega_bar))
                .collect(),
            style: LineStyle::Solid,
            color: k,
        });
    }
    chart.series.push(Series {
        label: "ω = Ω (unbalance)".into(),
        points: vec![(from, from), (to, to)],
        style: LineStyle::Dashed,
        color: 7,
    });
    if !diagram.critical_speeds.is_empty() {
        chart.series.push(Series {
            label: "critical speeds".into(),
            points: diagram
                .critical_speeds
                .iter()
                .map(|c| (c.spin_bar, c.spin_bar))
                .collect(),
            style: LineStyle::Points,
            color: 1,
        });
    }
    let configured = s.spin() / w1;
    if configured >= from && configured <= to {
        chart.markers.push(Marker {
            x: configured,
            label: format!("Ω/ω₁ = {configured:.3}"),
            major: true,
        });
    }
    chart
}
