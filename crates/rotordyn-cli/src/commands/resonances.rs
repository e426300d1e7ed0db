//! `rotordyn resonances`: the sweep, then every peak of the response identified and named
//! (ω̄ₖ/n or a combination with Ω), its soft/hard character and the loops of its orbit.

use super::orbit::{compute_from, OrbitData};
use super::sweep::{execute, plan, SweepRun, COORDS};
use super::{setup, Context};
use crate::cli::{Cli, SweepArgs};
use crate::output::{csv_string, num, write_atomic, Format};
use anyhow::Result;
use rotordyn::analysis::resonance::{
    identify_resonances, merge_same_labels, refine_with_orbit, Resonance, ResonanceOptions,
};
use rotordyn::analysis::steady::{RunState, SteadyOptions};
use rotordyn::analysis::sweep::{Direction, SweepPoint};
use serde_json::{json, Value};
use std::path::Path;

/// A resonance with its orbit.
pub struct Found {
    pub resonance: Resonance,
    pub orbit: Option<OrbitData>,
}

/// The end state of the computed point of `direction` nearest to `omega_bar` (so that an orbit
/// started there stays on the sweep's branch).
pub fn state_near(
    points: &[SweepPoint],
    direction: Direction,
    omega_bar: f64,
    w1: f64,
) -> Option<RunState> {
    points
        .iter()
        .filter(|p| p.direction == direction)
        .min_by(|a, b| {
            let da = (a.result.omega_rad_s / w1 - omega_bar).abs();
            let db = (b.result.omega_rad_s / w1 - omega_bar).abs();
            da.total_cmp(&db)
        })
        .map(|p| p.result.end)
}

/// Identifies the resonances of `run` and computes an orbit at each (loops, mode class).
pub fn find(
    ctx: &Context,
    run: &SweepRun,
    opts: SteadyOptions,
    mut progress: impl FnMut(usize, usize),
) -> Vec<Found> {
    let s = &ctx.system;
    let w1 = s.omega1();
    let spin_bar = s.spin() / w1;
    let list = identify_resonances(
        &run.points,
        &run.modes.modes,
        w1,
        spin_bar,
        &ResonanceOptions::default(),
    );
    let total = list.len();
    let refined: Vec<Found> = list
        .into_iter()
        .enumerate()
        .map(|(i, mut r)| {
            progress(i, total);
            let start = state_near(&run.points, r.direction, r.omega_bar, w1)
                .unwrap_or_else(|| RunState::rest(s));
            let orbit = compute_from(s, opts, r.omega_bar, &start, 16384, 4).ok();
            if let Some(o) = &orbit {
                let j = o.dominant_journal();
                let omega = r.omega_bar * w1;
                refine_with_orbit(&mut r, &o.orbit, s.spin(), omega, o.loops[j]);
            }
            Found {
                resonance: r,
                orbit,
            }
        })
        .collect();
    // merge neighbours that ended with the same label, keeping the representative's orbit
    let merged = merge_same_labels(refined.iter().map(|f| f.resonance.clone()).collect());
    let mut orbits: Vec<Option<OrbitData>> = refined.into_iter().map(|f| f.orbit).collect();
    merged
        .into_iter()
        .map(|r| {
            let orbit = orbits
                .iter_mut()
                .find(|o| {
                    o.as_ref()
                        .is_some_and(|o| (o.omega_bar - r.omega_bar).abs() < 1e-12)
                })
                .and_then(Option::take);
            Found {
                resonance: r,
                orbit,
            }
        })
        .collect()
}

/// One resonance as JSON (the `resonances` list of `summary.json`).
pub fn resonance_json(f: &Found, z0: f64) -> Value {
    let r = &f.resonance;
    let l = r.label;
    json!({
        "omega_bar": r.omega_bar,
        "omega_bar_up": r.omega_bar_up,
        "omega_bar_down": r.omega_bar_down,
        "label": l.map(|l| l.text()),
        "kind": l.map(|l| l.kind()),
        "mode": l.map(|l| l.mode),
        "n": l.map(|l| l.n),
        "m_spin": l.map(|l| l.m),
        "linear_omega_bar": l.map(|l| l.omega_bar),
        "shape": l.map(|l| l.shape.as_str()),
        "whirl": l.map(|l| l.whirl.as_str()),
        "character": r.character.as_str(),
        "loops": r.loops,
        "coordinate": COORDS[r.coordinate],
        "p2p": r.p2p_m / z0,
        "prominence": r.prominence,
        "hysteresis": r.hysteresis,
        "direction": r.direction.as_str(),
    })
}

/// Writes `resonances.csv` and returns its text.
pub fn write_table(found: &[Found], z0: f64, out: &Path) -> Result<String> {
    let header = [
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
    ];
    let opt = |v: Option<f64>| v.map_or(String::new(), num);
    let rows: Vec<Vec<String>> = found
        .iter()
        .map(|f| {
            let r = &f.resonance;
            let l = r.label;
            vec![
                num(r.omega_bar),
                l.map_or(String::new(), |l| l.text()),
                l.map_or(String::new(), |l| l.kind().into()),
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
            ]
        })
        .collect();
    let csv = csv_string(&header, &rows)?;
    write_atomic(&out.join("resonances.csv"), csv.as_bytes())?;
    Ok(csv)
}

/// Display cells of a resonance, shared by the text table and the HTML report:
/// ω̄, label, kind, mode, shape, whirl, character, loops, coordinate, p2p/z0.
pub fn cells(f: &Found, z0: f64) -> [String; 10] {
    let r = &f.resonance;
    let l = r.label;
    [
        format!("{:.4}", r.omega_bar),
        l.map_or("?".into(), |l| l.text()),
        l.map_or(String::new(), |l| l.kind().into()),
        l.map_or(String::new(), |l| l.mode.to_string()),
        l.map_or(String::new(), |l| l.shape.as_str().into()),
        l.map_or(String::new(), |l| l.whirl.as_str().into()),
        r.character.as_str().into(),
        r.loops.map_or("-".into(), |x| x.to_string()),
        COORDS[r.coordinate].into(),
        format!("{:.4}", r.p2p_m / z0),
    ]
}

/// A text table of the resonances.
pub fn table(found: &[Found], z0: f64) -> String {
    let line = |c: &[String]| {
        format!(
            "{:>8}  {:<14} {:<11} {:>4} {:<12} {:<9} {:<7} {:>5}  {:<4} {:>9}\n",
            c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], c[9]
        )
    };
    let head = [
        "ω̄", "label", "kind", "mode", "shape", "whirl", "char.", "loops", "of", "p2p/z0",
    ]
    .map(String::from);
    let mut s = line(&head);
    for f in found {
        s.push_str(&line(&cells(f, z0)));
    }
    s
}

pub fn run(cli: &Cli, args: &SweepArgs) -> Result<()> {
    let ctx = setup(cli)?;
    let plan = plan(&ctx, args)?;
    let coords = super::sweep::plot_coordinates(&args.plot)?;
    let run = execute(&ctx, cli, &plan, &coords, args.linear_y, &cli.out)?;
    let found = find(&ctx, &run, plan.opts, |_, _| {});
    let z0 = ctx.system.reference_length_m();
    let csv = write_table(&found, z0, &cli.out)?;
    match cli.format {
        Format::Csv => print!("{csv}"),
        Format::Json => println!(
            "{}",
            serde_json::to_string_pretty(
                &found
                    .iter()
                    .map(|f| resonance_json(f, z0))
                    .collect::<Vec<_>>()
            )?
        ),
        Format::Table => {
            print!("{}", table(&found, z0));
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
