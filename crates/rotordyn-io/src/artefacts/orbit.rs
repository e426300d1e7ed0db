//! The orbit's artefacts (a resonance's, a paper figure's, `rotordyn orbit`'s): the time
//! history `<stem>.csv`, the journal orbit `<stem>.svg/png`, the spectra
//! `<stem>_spectrum.csv/svg/png`, the labelled lines `<stem>_lines.csv`, and the summary JSON;
//! and the torus orbit of `orbit --method qp` (`<stem>_qp.*`).

use super::COORDS;
use crate::output::{csv_string, num, short, write_atomic};
use crate::plot::{Chart, LineStyle, Marker, Series};
use crate::table::{Cell, Kind, Table};
use anyhow::Result;
use rotordyn::analysis::orbit::{combination_label, orbit_spectra, OrbitData};
use rotordyn::analysis::steady::Outcome;
use rotordyn::analysis::torus::TorusPoint;
use rotordyn::model::system::RotorBearingSystem;
use serde_json::json;
use std::path::Path;

/// The columns of `orbit_X.csv`: time (s), τ = ω₁t, and the coordinates in z0 (µm for linear
/// bearings).
pub const HEADER: [&str; 7] = ["t_s", "tau", "xA", "yA", "xB", "yB", "zA"];

/// The type of each column of [`HEADER`].
pub const KINDS: [Kind; 7] = [
    Kind::Float,
    Kind::Float,
    Kind::Short,
    Kind::Short,
    Kind::Short,
    Kind::Short,
    Kind::Short,
];

/// `orbit_X.csv`, the recorded time history, as a table: the columns of [`HEADER`].
pub fn table(system: &RotorBearingSystem, d: &OrbitData) -> Table {
    let (w1, z0) = (system.omega1(), system.reference_length_m());
    let mut t = Table::new(&HEADER, &KINDS);
    for (time, q) in d.orbit.t.iter().zip(&d.orbit.q) {
        let mut r = vec![Cell::num(*time), Cell::num(time * w1)];
        r.extend(q.iter().map(|v| Cell::num(v / z0)));
        t.push(r);
    }
    t
}

/// Writes `<stem>.csv` (unless `light`: the time history is the largest file), `<stem>.svg/png`
/// (orbit of `journal`), `<stem>_spectrum.csv/svg/png` and `<stem>_lines.csv` into `out`;
/// returns the file names.
pub fn write_files(
    system: &RotorBearingSystem,
    d: &OrbitData,
    journal: usize,
    out: &Path,
    stem: &str,
    light: bool,
) -> Result<Vec<String>> {
    let mut files = Vec::new();
    if !light {
        write_history(system, d, out, stem)?;
        files.push(format!("{stem}.csv"));
    }
    write_orbit_plot(system, d, journal, out, stem)?;
    write_spectrum(system, d, out, stem)?;
    write_lines(system, d, out, stem)?;
    files.extend(
        [
            ".svg",
            ".png",
            "_spectrum.csv",
            "_spectrum.svg",
            "_spectrum.png",
            "_lines.csv",
        ]
        .iter()
        .map(|e| format!("{stem}{e}")),
    );
    Ok(files)
}

/// The unit of the plots: z0, or µm for linear bearings.
fn unit(system: &RotorBearingSystem) -> &'static str {
    if system.preload().is_some() {
        "z0"
    } else {
        "µm"
    }
}

/// `<stem>.csv`: t_s, tau and the five coordinates in units of z0.
fn write_history(system: &RotorBearingSystem, d: &OrbitData, out: &Path, stem: &str) -> Result<()> {
    write_atomic(
        &out.join(format!("{stem}.csv")),
        table(system, d).to_csv()?.as_bytes(),
    )
}

/// `<stem>.svg/png`: the orbit of `journal` over the plot periods.
fn write_orbit_plot(
    system: &RotorBearingSystem,
    d: &OrbitData,
    journal: usize,
    out: &Path,
    stem: &str,
) -> Result<()> {
    let z0 = system.reference_length_m();
    let unit = unit(system);
    let o = &d.orbit;
    let (ix, iy) = (2 * journal, 2 * journal + 1);
    let name = ["A", "B"][journal];
    let chart = Chart {
        title: format!(
            "Journal {name} at ω/ω₁ = {:.4}: {} periods 2π/ω, {} loop(s) per period",
            d.omega_bar, d.plot_periods, d.loops[journal]
        ),
        x_label: format!("x{name} / {unit}"),
        y_label: format!("y{name} / {unit}"),
        series: vec![Series {
            label: String::new(),
            points: o
                .q
                .iter()
                .take(d.plot_samples)
                .map(|q| (q[ix] / z0, q[iy] / z0))
                .collect(),
            style: LineStyle::Solid,
            color: 0,
        }],
        equal_axes: true,
        ..Default::default()
    };
    chart.save(&out.join(stem), (720, 720))?;
    Ok(())
}

/// `<stem>_spectrum.csv/svg/png`: the amplitude spectra of all coordinates, the strongest
/// lines named.
fn write_spectrum(
    system: &RotorBearingSystem,
    d: &OrbitData,
    out: &Path,
    stem: &str,
) -> Result<()> {
    let (freqs, amps) = orbit_spectra(&d.orbit);
    write_spectrum_csv(system, d, &freqs, &amps, out, stem)?;
    spectrum_chart(system, d, &freqs, &amps)
        .save(&out.join(format!("{stem}_spectrum")), (1000, 600))?;
    Ok(())
}

/// `<stem>_spectrum.csv`: the spectra up to three times the highest natural frequency (above
/// is noise).
fn write_spectrum_csv(
    system: &RotorBearingSystem,
    d: &OrbitData,
    freqs: &[f64],
    amps: &[Vec<f64>],
    out: &Path,
    stem: &str,
) -> Result<()> {
    let (z0, w1) = (system.reference_length_m(), system.omega1());
    // the spectrum is kept up to three times the highest natural frequency (above is noise)
    let f_keep = 3.0
        * rotordyn::analysis::modes::modal_analysis(system, system.spin(), None)
            .ok()
            .and_then(|m| m.modes.last().map(|m| m.omega_rad_s))
            .unwrap_or(f64::INFINITY)
            .max(3.0 * d.omega_bar * w1);
    let spec_rows: Vec<Vec<String>> = freqs
        .iter()
        .enumerate()
        .take_while(|(_, f)| **f <= f_keep)
        .map(|(k, f)| {
            let mut r = vec![short(f / (2.0 * std::f64::consts::PI)), short(f / w1)];
            r.extend(amps.iter().map(|a| short(a[k] / z0)));
            r
        })
        .collect();
    write_atomic(
        &out.join(format!("{stem}_spectrum.csv")),
        csv_string(
            &[
                "freq_hz",
                "omega_over_omega1",
                "amp_xA",
                "amp_yA",
                "amp_xB",
                "amp_yB",
                "amp_zA",
            ],
            &spec_rows,
        )?
        .as_bytes(),
    )?;
    Ok(())
}

/// The spectra chart: every coordinate's amplitudes (at most ~1500 points per line) and the
/// ten strongest labelled lines.
fn spectrum_chart(
    system: &RotorBearingSystem,
    d: &OrbitData,
    freqs: &[f64],
    amps: &[Vec<f64>],
) -> Chart {
    let (z0, w1) = (system.reference_length_m(), system.omega1());
    let unit = unit(system);
    let top = amps.iter().flatten().copied().fold(0.0, f64::max);
    let fmax = d
        .lines
        .iter()
        .map(|l| l.omega_rad_s)
        .fold(0.0, f64::max)
        .max(system.spin())
        .max(d.omega_bar * w1)
        * 1.3;
    let mut spectrum = Chart {
        title: format!(
            "Spectra at ω/ω₁ = {:.4} (Ω/ω₁ = {:.4})",
            d.omega_bar,
            system.spin() / w1
        ),
        x_label: "frequency / ω₁".into(),
        y_label: format!("amplitude / {unit}"),
        log_y: true,
        x_range: Some((0.0, fmax / w1)),
        y_range: Some(((top / z0) * 1e-4, (top / z0) * 3.0)),
        ..Default::default()
    };
    for (c, a) in amps.iter().enumerate() {
        // at most ~1500 points per line: the largest bin of each group, so that peaks survive
        let pts: Vec<(f64, f64)> = freqs
            .iter()
            .zip(a)
            .filter(|(f, _)| **f <= fmax)
            .map(|(f, v)| (f / w1, (v / z0).max(top / z0 * 1e-5)))
            .collect();
        let group = pts.len().div_ceil(1500).max(1);
        let points = pts
            .chunks(group)
            .map(|g| {
                g.iter()
                    .copied()
                    .fold((g[0].0, f64::NEG_INFINITY), |acc, p| {
                        if p.1 > acc.1 {
                            p
                        } else {
                            acc
                        }
                    })
            })
            .collect();
        spectrum.series.push(Series {
            label: COORDS[c].to_string(),
            points,
            style: LineStyle::Solid,
            color: c,
        });
    }
    let mut labelled: Vec<(i32, i32)> = Vec::new();
    let mut strongest = d.lines.clone();
    strongest.sort_by(|a, b| b.amplitude_m.total_cmp(&a.amplitude_m));
    for l in &strongest {
        if let Some(mn) = l.combination {
            if labelled.len() < 10 && !labelled.contains(&mn) {
                labelled.push(mn);
                spectrum.markers.push(Marker {
                    x: l.omega_rad_s / w1,
                    label: combination_label(mn.0, mn.1),
                    major: true,
                });
            }
        }
    }
    spectrum
}

/// `<stem>_lines.csv`: the labelled lines.
fn write_lines(system: &RotorBearingSystem, d: &OrbitData, out: &Path, stem: &str) -> Result<()> {
    let (z0, w1) = (system.reference_length_m(), system.omega1());
    let line_rows: Vec<Vec<String>> = d
        .lines
        .iter()
        .map(|l| {
            vec![
                COORDS[l.coordinate].to_string(),
                num(l.omega_rad_s),
                num(l.omega_rad_s / w1),
                num(l.amplitude_m / z0),
                l.combination.map_or(String::new(), |(m, _)| m.to_string()),
                l.combination.map_or(String::new(), |(_, n)| n.to_string()),
                l.combination
                    .map_or(String::new(), |(m, n)| combination_label(m, n)),
            ]
        })
        .collect();
    write_atomic(
        &out.join(format!("{stem}_lines.csv")),
        csv_string(
            &[
                "coordinate",
                "omega_rad_s",
                "omega_over_omega1",
                "amplitude",
                "m_spin",
                "n_support",
                "label",
            ],
            &line_rows,
        )?
        .as_bytes(),
    )?;
    Ok(())
}

/// The orbit's summary (`orbit --format json`): outcome and method, stability, phases, p2p,
/// loops per period, the labelled spectral lines and the `files` written.
pub fn info(s: &RotorBearingSystem, d: &OrbitData, files: &[String]) -> serde_json::Value {
    let z0 = s.reference_length_m();
    let st = &d.orbit.steady;
    json!({
        "omega_bar": d.omega_bar,
        "spin_bar": s.spin() / s.omega1(),
        "steady": st.outcome == Outcome::Steady,
        "outcome": st.outcome.as_str(),
        "method": st.diagnostics.method.as_str(),
        "error_estimate": st.diagnostics.error_estimate,
        "stable": st.diagnostics.stability.map(|x| x.stable),
        "max_multiplier": st.diagnostics.stability.map(|x| x.max_multiplier),
        "phases": st.diagnostics.phases,
        "phase_spread": st.diagnostics.phase_spread,
        "phase_resolution_deg": st.diagnostics.phase_resolution_deg,
        "note": st.diagnostics.note,
        "p2p": COORDS.iter().zip(st.p2p_m).map(|(c, v)| (c.to_string(), json!(v / z0))).collect::<serde_json::Map<_, _>>(),
        "loops": {"A": d.loops[0], "B": d.loops[1]},
        "winding_per_period": {"A": d.winding[0].per_period, "B": d.winding[1].per_period},
        "tangent_turns_per_period": {"A": d.winding[0].tangent_per_period, "B": d.winding[1].tangent_per_period},
        "lines": d.lines.iter().map(|l| json!({
            "coordinate": COORDS[l.coordinate], "omega_over_omega1": l.omega_rad_s / s.omega1(), "amplitude": l.amplitude_m / z0,
            "label": l.combination.map(|(m, n)| combination_label(m, n)),
        })).collect::<Vec<_>>(),
        "files": files,
    })
}

/// A torus orbit of `orbit --method qp`: the point, the physical trajectory on it and its
/// exact spectral lines.
pub struct TorusOrbit {
    /// ω̄ asked for.
    pub omega_bar: f64,
    /// The converged point (stability and time check filled in).
    pub point: TorusPoint,
    /// The truncation, in words.
    pub truncation: String,
    /// Harmonics of the set.
    pub harmonics: usize,
    /// Sample times of the trajectory (s).
    pub times: Vec<f64>,
    /// `[q, q̇]` at each time.
    pub states: Vec<Vec<f64>>,
    /// Samples of the plot window.
    pub plot_samples: usize,
    /// Periods 2π/ω of the plot window.
    pub plot_periods: usize,
    /// Lines `(k₁, k₂, |k₁Ω + k₂ω| (rad/s), amplitude of each coordinate (m))`, ascending.
    pub lines: Vec<(i32, i32, f64, [f64; 5])>,
}

/// Writes `<stem>.csv` (t_s, tau, coordinates), the journal orbit `<stem>.svg/png` and
/// `<stem>_lines.csv` (k_spin, k_support, ω/ω₁, label, amplitudes); returns the file names.
pub fn write_torus_orbit(
    s: &RotorBearingSystem,
    o: &TorusOrbit,
    journal: usize,
    out: &Path,
    stem: &str,
) -> Result<Vec<String>> {
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    std::fs::create_dir_all(out)?;
    let rows: Vec<Vec<String>> = o
        .times
        .iter()
        .zip(&o.states)
        .map(|(t, y)| {
            let mut r = vec![num(*t), num(t * w1)];
            r.extend(y[..5].iter().map(|v| short(v / z0)));
            r
        })
        .collect();
    write_atomic(
        &out.join(format!("{stem}.csv")),
        csv_string(&HEADER, &rows)?.as_bytes(),
    )?;
    torus_orbit_chart(s, o, journal).save(&out.join(stem), (720, 720))?;
    let line_rows: Vec<Vec<String>> = o
        .lines
        .iter()
        .map(|(k1, k2, w, a)| {
            let mut r = vec![
                k1.to_string(),
                k2.to_string(),
                short(w / w1),
                combination_label(*k1, *k2),
            ];
            r.extend(a.iter().map(|v| short(v / z0)));
            r
        })
        .collect();
    write_atomic(
        &out.join(format!("{stem}_lines.csv")),
        csv_string(
            &[
                "k_spin",
                "k_support",
                "omega_over_omega1",
                "label",
                "amp_xA",
                "amp_yA",
                "amp_xB",
                "amp_yB",
                "amp_zA",
            ],
            &line_rows,
        )?
        .as_bytes(),
    )?;
    Ok(vec![
        format!("{stem}.csv"),
        format!("{stem}.svg"),
        format!("{stem}.png"),
        format!("{stem}_lines.csv"),
    ])
}

/// The journal's trajectory on the torus over the plot window.
fn torus_orbit_chart(s: &RotorBearingSystem, o: &TorusOrbit, journal: usize) -> Chart {
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let unit = unit(s);
    let (ix, iy) = (2 * journal, 2 * journal + 1);
    let name = ["A", "B"][journal];
    Chart {
        title: format!(
            "Journal {name} on the torus at ω/ω₁ = {:.4}, Ω/ω₁ = {:.4}: {} periods 2π/ω",
            o.omega_bar,
            o.point.spin_rad_s / w1,
            o.plot_periods
        ),
        x_label: format!("x{name} / {unit}"),
        y_label: format!("y{name} / {unit}"),
        series: vec![Series {
            label: String::new(),
            points: o.states[..o.plot_samples]
                .iter()
                .map(|y| (y[ix] / z0, y[iy] / z0))
                .collect(),
            style: LineStyle::Solid,
            color: 0,
        }],
        equal_axes: true,
        ..Default::default()
    }
}

/// The torus orbit's summary (`orbit --method qp --format json`).
pub fn torus_orbit_info(
    s: &RotorBearingSystem,
    o: &TorusOrbit,
    files: &[String],
) -> serde_json::Value {
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let p = &o.point;
    json!({
        "method": "qp",
        "omega_bar": o.omega_bar,
        "spin_bar": p.spin_rad_s / w1,
        "truncation": o.truncation,
        "harmonics": o.harmonics,
        "p2p": COORDS.iter().zip(p.p2p_m).map(|(c, v)| (c.to_string(), json!(v / z0))).collect::<serde_json::Map<_, _>>(),
        "envelope_error_z0": p.envelope_error_m / z0,
        "residual": p.residual,
        "fine_residual": p.fine_residual,
        "harmonic_share": p.harmonic_share,
        "quality": p.quality.name(),
        "stable": p.stable,
        "max_lyapunov_per_s": p.max_lyapunov,
        "time_check": p.time_check.as_ref().map(|c| json!({"stable": c.stable, "rate_per_s": c.rate})),
        "files": files,
    })
}
