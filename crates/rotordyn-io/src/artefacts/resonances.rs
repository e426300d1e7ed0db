//! The resonance study's artefacts: `resonances.csv`, the labelled Fig. 2-like figures
//! `resonances_<coord>[_linear].svg/png`, the JSON of each resonance (`summary.json`,
//! `resonances --format json`), the text table, and the study's progress line.

use super::sweep::frc_chart;
use super::COORDS;
use crate::output::{csv_string, num, write_atomic};
use crate::plot::PointLabel;
use anyhow::Result;
use rotordyn::analysis::modes::Mode;
use rotordyn::analysis::resonance::{Found, Probe, ResonanceStudy};
use rotordyn::analysis::sweep::SweepPoint;
use rotordyn::model::system::RotorBearingSystem;
use serde_json::{json, Value};
use std::path::Path;

/// The study as `rotordyn resonances --format json` prints it: `resonances`, `unexplained`
/// (each as [`resonance_json`]) and the number of `candidates` examined.
pub fn study_json(st: &ResonanceStudy, z0: f64) -> Value {
    let list = |l: &[Found]| l.iter().map(|f| resonance_json(f, z0)).collect::<Vec<_>>();
    json!({
        "resonances": list(&st.resonances),
        "unexplained": list(&st.unexplained),
        "candidates": st.candidates,
    })
}

/// One resonance as JSON (the `resonances` and `unexplained` lists of `summary.json`).
pub fn resonance_json(f: &Found, z0: f64) -> Value {
    let r = &f.resonance;
    let l = r.label;
    let e = r.resonant().or(r.evidence.first());
    json!({
        "omega_bar": r.omega_bar,
        "omega_bar_up": r.omega_bar_up,
        "omega_bar_down": r.omega_bar_down,
        "label": l.map(|l| l.text()),
        "kind": l.map(|l| l.kind().as_str()),
        "mode": l.map(|l| l.mode),
        "n": l.map(|l| l.n),
        "m_spin": l.map(|l| l.m),
        "q_sub": l.map(|l| l.q),
        "linear_omega_bar": l.map(|l| l.omega_bar),
        "shape": l.map(|l| l.shape.as_str()),
        "whirl": l.map(|l| l.whirl.as_str()),
        "character": r.character.as_str(),
        "loops": r.loops,
        "coordinate": COORDS[r.coordinate],
        "coordinates": r.coordinates.iter().map(|c| COORDS[*c]).collect::<Vec<_>>(),
        "p2p": r.p2p_m / z0,
        "prominence": r.prominence,
        "hysteresis": r.hysteresis,
        "direction": r.direction.as_str(),
        "tone": e.map(|e| e.tone.text()),
        "tone_omega_bar": e.map(|e| e.tone_omega_bar),
        "tone_amplitude": e.map(|e| e.amplitude_m / z0),
        "tone_growth": e.map(|e| e.growth_m / z0),
        "tone_share": e.map(|e| e.share),
        "detuning": e.map(|e| e.detuning),
        "band": e.map(|e| e.band),
        "shape_correlation": e.map(|e| e.shape_correlation),
        "mode_correlation": e.map(|e| e.mode_correlation),
        "evidence": r.evidence.iter().map(|e| json!({
            "tone": e.tone.text(), "tone_omega_bar": e.tone_omega_bar,
            "amplitude": e.amplitude_m / z0, "growth": e.growth_m / z0, "share": e.share,
            "nearest_mode": e.mode, "detuning": e.detuning, "band": e.band,
            "shape_correlation": e.shape_correlation, "mode_correlation": e.mode_correlation,
        })).collect::<Vec<_>>(),
        "note": r.note,
    })
}

/// The columns of `resonances.csv`.
pub const HEADER: [&str; 28] = [
    "omega_bar",
    "label",
    "kind",
    "mode",
    "n",
    "m_spin",
    "linear_omega_bar",
    "shape",
    "whirl",
    "character",
    "loops",
    "coordinate",
    "p2p",
    "prominence",
    "hysteresis",
    "omega_bar_up",
    "omega_bar_down",
    "q_sub",
    "tone",
    "tone_omega_bar",
    "tone_amplitude",
    "tone_growth",
    "tone_share",
    "detuning",
    "band",
    "shape_correlation",
    "mode_correlation",
    "note",
];

fn row(f: &Found, z0: f64) -> Vec<String> {
    let r = &f.resonance;
    let l = r.label;
    let e = r.resonant().or(r.evidence.first());
    let opt = |v: Option<f64>| v.map_or(String::new(), num);
    vec![
        num(r.omega_bar),
        l.map_or(String::new(), |l| l.text()),
        l.map_or("unexplained".into(), |l| l.kind().as_str().into()),
        l.map_or(String::new(), |l| l.mode.to_string()),
        l.map_or(String::new(), |l| l.n.to_string()),
        l.map_or(String::new(), |l| l.m.to_string()),
        opt(l.map(|l| l.omega_bar)),
        l.map_or(String::new(), |l| l.shape.as_str().into()),
        l.map_or(String::new(), |l| l.whirl.as_str().into()),
        r.character.as_str().into(),
        r.loops.map_or(String::new(), |x| x.to_string()),
        COORDS[r.coordinate].into(),
        num(r.p2p_m / z0),
        num(r.prominence),
        num(r.hysteresis),
        opt(r.omega_bar_up),
        opt(r.omega_bar_down),
        l.map_or(String::new(), |l| l.q.to_string()),
        e.map_or(String::new(), |e| e.tone.text()),
        opt(e.map(|e| e.tone_omega_bar)),
        opt(e.map(|e| e.amplitude_m / z0)),
        opt(e.map(|e| e.growth_m / z0)),
        opt(e.map(|e| e.share)),
        opt(e.map(|e| e.detuning)),
        opt(e.map(|e| e.band)),
        opt(e.map(|e| e.shape_correlation)),
        opt(e.map(|e| e.mode_correlation)),
        r.note.clone().unwrap_or_default(),
    ]
}

/// Writes `resonances.csv` (the named resonances, then the unexplained candidates with kind
/// `unexplained`) and returns its text.
pub fn write_table(st: &ResonanceStudy, z0: f64, out: &Path) -> Result<String> {
    let rows: Vec<Vec<String>> = st
        .resonances
        .iter()
        .chain(&st.unexplained)
        .map(|f| row(f, z0))
        .collect();
    let csv = csv_string(&HEADER, &rows)?;
    write_atomic(&out.join("resonances.csv"), csv.as_bytes())?;
    Ok(csv)
}

/// Display cells of a resonance, shared by the text table and the HTML report:
/// ω̄, label, kind, mode, shape, whirl, character, loops, coordinate, p2p/z0, tone, share,
/// shape correlation, prominence.
pub fn cells(f: &Found, z0: f64) -> [String; 14] {
    let r = &f.resonance;
    let l = r.label;
    let e = r.resonant().or(r.evidence.first());
    [
        format!("{:.4}", r.omega_bar),
        l.map_or("?".into(), |l| l.text()),
        l.map_or("unexplained".into(), |l| l.kind().as_str().into()),
        l.map_or(String::new(), |l| l.mode.to_string()),
        l.map_or(String::new(), |l| l.shape.as_str().into()),
        l.map_or(String::new(), |l| l.whirl.as_str().into()),
        r.character.as_str().into(),
        r.loops.map_or("-".into(), |x| x.to_string()),
        COORDS[r.coordinate].into(),
        format!("{:.4}", r.p2p_m / z0),
        e.map_or(String::new(), |e| e.tone.text()),
        e.map_or(String::new(), |e| format!("{:.2}", e.share)),
        e.map_or(String::new(), |e| format!("{:.2}", e.shape_correlation)),
        format!("{:.3}", r.prominence),
    ]
}

/// A text table of the resonances (and the unexplained candidates after them).
pub fn table(st: &ResonanceStudy, z0: f64) -> String {
    let line = |c: &[String]| {
        format!(
            "{:>8}  {:<14} {:<11} {:>4} {:<12} {:<9} {:<7} {:>5}  {:<4} {:>9}  {:<10} {:>5} {:>5} {:>6}\n",
            c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], c[9], c[10], c[11], c[12], c[13]
        )
    };
    let head = [
        "ω̄", "label", "kind", "mode", "shape", "whirl", "char.", "loops", "of", "p2p/z0", "tone",
        "share", "corr.", "prom.",
    ]
    .map(String::from);
    let mut s = line(&head);
    for f in st.resonances.iter().chain(&st.unexplained) {
        s.push_str(&line(&cells(f, z0)));
    }
    s
}

/// The Fig. 2-like figures: for every coordinate the sweep (up solid, down dashed) with each
/// named resonance labelled at its peak — on y_B every resonance, on the other coordinates
/// those that peak in them — with a logarithmic (`resonances_<c>.svg/png`) and a linear
/// (`resonances_<c>_linear.svg/png`) y axis. Returns the file names.
pub fn write_figures(
    s: &RotorBearingSystem,
    points: &[SweepPoint],
    modes: &[Mode],
    st: &ResonanceStudy,
    out: &Path,
) -> Result<Vec<String>> {
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let mut files = Vec::new();
    for (c, name) in COORDS.iter().enumerate() {
        let labels: Vec<PointLabel> = st
            .resonances
            .iter()
            .filter(|f| c == 3 || f.resonance.coordinates.contains(&c))
            .filter_map(|f| {
                let r = &f.resonance;
                let l = r.label?;
                // the coordinate's largest p2p at the peak's ω̄ (either direction)
                let y = points
                    .iter()
                    .filter(|p| (p.result.omega_rad_s / w1 - r.omega_bar).abs() < 1e-9)
                    .map(|p| p.result.p2p_m[c] / z0)
                    .fold(f64::NAN, f64::max);
                Some(PointLabel {
                    x: r.omega_bar,
                    y,
                    text: l.text(),
                })
            })
            .collect();
        for linear in [false, true] {
            let mut chart = frc_chart(points, modes, c, w1, z0, s.preload().is_some(), linear);
            chart.title = format!(
                "Resonances of {} named at their peaks (time integration, Ω̄ = {:.3})",
                name,
                s.spin() / w1
            );
            // the natural frequencies stay as lines; their fractions give way to the labels
            chart.markers.retain(|m| m.major);
            let stem = if linear {
                format!("resonances_{name}_linear")
            } else {
                format!("resonances_{name}")
            };
            chart.save_labelled(&labels, &out.join(&stem), (1200, 700))?;
            files.push(format!("{stem}.svg"));
            files.push(format!("{stem}.png"));
        }
    }
    Ok(files)
}

/// The progress of the resonance study: a spinner on a terminal, a line every few seconds off
/// one, nothing when quiet.
pub struct ProbeProgress {
    spinner: crate::progress::Spinner,
}

impl ProbeProgress {
    /// Starts the display.
    pub fn new(quiet: bool) -> Self {
        ProbeProgress {
            spinner: crate::progress::Spinner::new(quiet),
        }
    }

    /// One recomputed steady state (`done` so far, of `total` when known).
    pub fn probe(&mut self, p: &Probe, done: usize, total: Option<usize>) {
        let message = format!(
            "resonances: {done}{} steady states recomputed at the candidates, ω̄ = {:.4} ({}){}",
            total.map_or(String::new(), |t| format!(" of {t}")),
            p.omega_bar,
            p.direction.as_str(),
            if p.ok { "" } else { ", failed" }
        );
        self.spinner.say(message);
    }

    /// Clears the spinner.
    pub fn finish(&self) {
        self.spinner.finish();
    }
}
