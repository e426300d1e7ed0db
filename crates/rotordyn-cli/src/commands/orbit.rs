//! `rotordyn orbit --omega-bar X`: a steady time history, the journal orbit and the spectra
//! with their lines labelled as combinations `mΩ + nω`.

use super::setup;
use super::sweep::COORDS;
use crate::cli::{Cli, OrbitArgs};
use crate::config::ConfigError;
use crate::output::{csv_string, num, short, write_atomic, Format};
use crate::plot::{Chart, LineStyle, Marker, Series};
use crate::table::{Cell, Kind, Table};
use anyhow::Result;
use rotordyn::analysis::observe::Quiet;
use rotordyn::analysis::orbit::{
    combination_label, compute, orbit_spectra, OrbitData, OrbitError, OrbitOptions,
};
use rotordyn::analysis::steady::Outcome;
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
    let (z0, w1) = (system.reference_length_m(), system.omega1());
    let unit = unit(system);
    let o = &d.orbit;
    let (freqs, amps) = orbit_spectra(o);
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
    spectrum.save(&out.join(format!("{stem}_spectrum")), (1000, 600))?;
    Ok(())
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

pub fn run(cli: &Cli, args: &OrbitArgs) -> Result<()> {
    match args.method.as_str() {
        "qp" => return super::orbit_qp::run(cli, args),
        "time" => {}
        other => {
            return Err(ConfigError(format!("--method: `{other}` is not one of time, qp")).into())
        }
    }
    let ctx = setup(cli)?;
    let s = &ctx.system;
    let opts = ctx
        .loaded
        .config
        .sweep
        .steady_options(s.reference_length_m())?;
    if !(args.omega_bar.is_finite() && args.omega_bar > 0.0) {
        return Err(ConfigError(format!(
            "--omega-bar: must be a positive number, got {}",
            args.omega_bar
        ))
        .into());
    }
    if !(64..=4_000_000).contains(&args.samples) {
        return Err(ConfigError(format!(
            "--samples: must be between 64 and 4000000, got {}",
            args.samples
        ))
        .into());
    }
    let approach = match args.approach_from {
        None => None,
        Some(a) if a.is_finite() && a > 0.0 => Some((a, args.approach_steps.max(1))),
        Some(a) => {
            return Err(ConfigError(format!(
                "--approach-from: must be a positive number, got {a}"
            ))
            .into())
        }
    };
    let journal = match args.journal.to_ascii_uppercase().as_str() {
        "A" => 0,
        "B" => 1,
        other => return Err(ConfigError(format!("--journal: must be A or B, got {other}")).into()),
    };
    let orbit_opts = OrbitOptions {
        steady: opts,
        samples: args.samples,
        plot_periods: args.plot_periods.max(1),
        ..OrbitOptions::default()
    };
    let d = compute(s, args.omega_bar, approach, &orbit_opts, &mut Quiet).map_err(|e| match e {
        OrbitError::Invalid { field, reason } => anyhow::Error::from(ConfigError(format!(
            "--{}: {reason}",
            field.replace('_', "-")
        ))),
        other => anyhow::Error::from(other),
    })?;
    let stem = format!("orbit_{:.4}", args.omega_bar);
    let files = write_files(s, &d, journal, &cli.out, &stem, false)?;
    let info = info(s, &d, &files);
    let z0 = s.reference_length_m();
    let st = &d.orbit.steady;
    match cli.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&info)?),
        Format::Csv => print!(
            "{}",
            std::fs::read_to_string(cli.out.join(format!("{stem}_lines.csv")))?
        ),
        Format::Table => {
            let dg = &st.diagnostics;
            let how = match (dg.method, dg.stability) {
                (rotordyn::analysis::steady::Method::Shooting, Some(stab)) => format!(
                    "periodic orbit by shooting ({} iterations, {}, largest Floquet multiplier {:.4})",
                    st.windows,
                    if stab.stable { "stable" } else { "unstable" },
                    stab.max_multiplier
                ),
                (m, _) => format!("{} marching, {} windows", m.as_str(), st.windows),
            };
            println!(
                "Orbit at ω̄ = {} (Ω̄ = {:.4}): {}, {how}, estimated p2p error {:.1e}; journal A {} loop(s), B {} loop(s) per period",
                args.omega_bar,
                s.spin() / s.omega1(),
                st.outcome.as_str(),
                dg.error_estimate,
                d.loops[0],
                d.loops[1]
            );
            if let (Some(spread), Some(res)) = (dg.phase_spread, dg.phase_resolution_deg) {
                println!(
                    "  locked ratio: envelope over {} relative phases ({res:.1}° apart), phase spread {spread:.3}; the orbit shown is at the run's own phase",
                    dg.phases
                );
            } else if let Some(res) = dg.phase_resolution_deg {
                println!("  torus envelope, relative-phase resolution {res:.1}°");
            }
            if let Some(n) = &dg.note {
                println!("  note: {n}");
            }
            println!(
                "  p2p / z0: {}",
                COORDS
                    .iter()
                    .zip(st.p2p_m)
                    .map(|(c, v)| format!("{c} {:.4}", v / z0))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            println!("  strongest lines:");
            let mut lines = d.lines.clone();
            lines.sort_by(|a, b| b.amplitude_m.total_cmp(&a.amplitude_m));
            for l in lines.iter().take(10) {
                println!(
                    "    {:<3} ω/ω₁ = {:>8.4}  amplitude {:.4e}  {}",
                    COORDS[l.coordinate],
                    l.omega_rad_s / s.omega1(),
                    l.amplitude_m / z0,
                    l.combination
                        .map_or("(unlabelled)".to_string(), |(m, n)| combination_label(m, n))
                );
            }
            if !cli.quiet {
                eprintln!("wrote {} in {}", files.join(", "), cli.out.display());
            }
        }
    }
    Ok(())
}
