//! `rotordyn resonances`: the sweep, then the engine's resonance study
//! ([`rotordyn::analysis::resonance::study`]): every candidate peak named by the tone that grows
//! there (ω̄ₖ, ω̄ₖ/n, n·ω̄ₖ or a combination with Ω) with its evidence, its soft/hard character
//! and the loops of its orbit; the candidates nothing explains listed apart.

use super::sweep::{execute, plan, SweepRun, COORDS};
use super::{setup, Context};
use crate::cli::{Cli, SweepArgs};
use crate::output::{csv_string, num, write_atomic, Format};
use crate::plot::PointLabel;
use anyhow::Result;
use rotordyn::analysis::observe::Quiet;
use rotordyn::analysis::orbit::OrbitOptions;
use rotordyn::analysis::resonance::{study, Found, ResonanceStudy, StudyOptions};
use rotordyn::analysis::steady::SteadyOptions;
use serde_json::{json, Value};
use std::path::Path;

/// The study options of the CLI: the configured steady-state options, the orbit records of the
/// report (16384 samples over eight windows) and `--threads`.
pub fn study_options(cli: &Cli, steady: SteadyOptions) -> StudyOptions {
    StudyOptions {
        orbit: OrbitOptions {
            steady,
            ..OrbitOptions::default()
        },
        threads: cli
            .threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |x| x.get()))
            .clamp(1, 1024),
        ..StudyOptions::default()
    }
}

/// Runs the resonance study on a finished sweep.
pub fn find(ctx: &Context, run: &SweepRun, opts: &StudyOptions) -> Result<ResonanceStudy> {
    Ok(study(
        &ctx.system,
        &run.points,
        &run.modes.modes,
        opts,
        &mut Quiet,
    )?)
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

pub fn run(cli: &Cli, args: &SweepArgs) -> Result<()> {
    let ctx = setup(cli)?;
    let plan = plan(&ctx, args)?;
    let coords = super::sweep::plot_coordinates(&args.plot)?;
    let run = execute(&ctx, cli, &plan, &coords, args.linear_y, &cli.out)?;
    let st = find(&ctx, &run, &study_options(cli, plan.opts))?;
    let z0 = ctx.system.reference_length_m();
    let csv = write_table(&st, z0, &cli.out)?;
    write_figures(&ctx, &run, &st, &cli.out)?;
    match cli.format {
        Format::Csv => print!("{csv}"),
        Format::Json => println!(
            "{}",
            serde_json::to_string_pretty(&json!({
                "resonances": st.resonances.iter().map(|f| resonance_json(f, z0)).collect::<Vec<_>>(),
                "unexplained": st.unexplained.iter().map(|f| resonance_json(f, z0)).collect::<Vec<_>>(),
                "candidates": st.candidates,
            }))?
        ),
        Format::Table => {
            print!("{}", table(&st, z0));
            if !cli.quiet {
                eprintln!(
                    "wrote {}/resonances.csv and the sweep files",
                    cli.out.display()
                );
            }
        }
    }
    super::sweep_control::check_outcomes(&run.points, args.strict)
}

/// The Fig. 2-like figures: for every coordinate the sweep (up solid, down dashed) with each
/// named resonance labelled at its peak — on y_B every resonance, on the other coordinates
/// those that peak in them — with a logarithmic (`resonances_<c>.svg/png`) and a linear
/// (`resonances_<c>_linear.svg/png`) y axis. Returns the file names.
pub fn write_figures(
    ctx: &Context,
    run: &SweepRun,
    st: &ResonanceStudy,
    out: &Path,
) -> Result<Vec<String>> {
    let s = &ctx.system;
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
                let y = run
                    .points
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
            let mut chart = super::sweep::frc_chart(
                &run.points,
                &run.modes.modes,
                c,
                w1,
                z0,
                s.preload().is_some(),
                linear,
            );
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
