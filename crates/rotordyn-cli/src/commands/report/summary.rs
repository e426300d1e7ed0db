//! `summary.json` of the report: inputs, derived quantities, the sweep's summary, critical
//! speeds, the resonances (named and unexplained), the paper's list beside them, and what the
//! harmonic balance, the torus and the paper's orbits gave.

use super::stage_files::Written;
use rotordyn::analysis::frc::Frc;
use rotordyn::analysis::report::PaperOrbit;
use rotordyn::analysis::resonance::PaperRow;
use rotordyn::analysis::torus::{Quality, TorusCurve};
use rotordyn_io::artefacts::frc::coverage_json;
use rotordyn_io::artefacts::resonances::resonance_json;
use rotordyn_io::artefacts::COORDS;
use rotordyn_io::context::Context;
use serde_json::{json, Value};

/// The whole `summary.json`.
pub fn summary_json(ctx: &Context, w: &Written, light: bool) -> Value {
    let s = &ctx.system;
    let z0 = s.reference_length_m();
    let derived =
        rotordyn_io::summary::summary_json(s, &w.modes, &ctx.loaded.source, &ctx.loaded.table);
    let list = |l: &[rotordyn::analysis::resonance::Found]| -> Vec<Value> {
        l.iter().map(|f| resonance_json(f, z0)).collect()
    };
    json!({
        "tool": format!("rotordyn {}", env!("CARGO_PKG_VERSION")),
        "config": ctx.loaded.source,
        "inputs": derived["inputs"],
        "derived": derived,
        "sweep": w.sweep.meta,
        "critical_speeds": w.campbell.critical_speeds.iter().map(|c| json!({"mode": c.track, "spin_bar": c.spin_bar, "spin_rad_s": c.spin_rad_s})).collect::<Vec<_>>(),
        "resonances": list(&w.found.resonances),
        "unexplained": list(&w.found.unexplained),
        "paper_comparison": w.paper_rows.iter().map(|p| paper_json(p, z0)).collect::<Vec<_>>(),
        "light": light,
        "harmonic_balance": w.hbm.as_ref().map(|f| hbm_json(f, s.omega1())),
        "quasi_periodic": w.qp.as_ref().map(qp_json),
        "paper_orbits": w.paper.iter().map(paper_orbit_json).collect::<Vec<_>>(),
    })
}

/// The harmonic balance's entry.
fn hbm_json(f: &Frc, w1: f64) -> Value {
    json!({
        "case": "support vibration only (unbalance off), swept in ω̄ at the configured spin",
        "harmonics": f.points.first().map(|p| p.harmonics),
        "points": f.points.len(),
        "stop": format!("{:?}", f.stop),
        "reached_omega_bar": f.points.iter().map(|p| p.omega_rad_s / w1).fold(0.0, f64::max),
        "unstable_points": f.points.iter().filter(|p| p.stable == Some(false)).count(),
        "bifurcations": f.points.iter().filter(|p| p.bifurcation.is_some()).count(),
        "coverage": coverage_json(f, f.coverage.requested, "ω̄"),
        "files": ["frc.csv", "frc.json", "frc_yB.svg", "frc_yB.png"],
    })
}

/// The torus's entry.
fn qp_json(c: &TorusCurve) -> Value {
    json!({
        "case": "unbalance and support vibration together: the torus continued in ω̄ at the configured spin",
        "truncation": c.truncation.to_string(),
        "points": c.points.len(),
        "coverage": c.coverage,
        "gaps_omega_bar": c.gaps,
        "unstable_points": c.points.iter().filter(|p| p.stable == Some(false)).count(),
        "flagged_points": c.points.iter().filter(|p| p.quality != Quality::Ok).count(),
        "files": ["frc_qp.csv", "frc_qp.json", "frc_qp_yB.svg", "frc_qp_sweep_yB.svg"],
    })
}

/// One of the paper's orbits.
fn paper_orbit_json(p: &PaperOrbit) -> Value {
    json!({
        "omega_bar": p.omega_bar, "figure": p.figure, "journal": if p.journal == 0 { "A" } else { "B" },
        "loops": p.orbit.as_ref().ok().map(|o| o.loops[p.journal]),
        "steady": p.orbit.as_ref().ok().map(|o| o.orbit.steady.outcome.as_str()),
        "files": [format!("orbit_{:.4}.svg", p.omega_bar), format!("orbit_{:.4}_spectrum.svg", p.omega_bar)],
    })
}

/// The paper's list beside this model's, as JSON.
fn paper_json(p: &PaperRow, z0: f64) -> Value {
    json!({
        "paper": p.paper,
        "linear_omega_bar": if p.linear_omega_bar.is_finite() { Some(p.linear_omega_bar) } else { None },
        "reproduced": p.reproduced,
        "found": p.found.iter().map(|(w, l)| json!({"omega_bar": w, "label": l})).collect::<Vec<_>>(),
        "prominence": p.strength.map(|s| s.0),
        "p2p": p.strength.map(|s| s.1 / z0),
        "coordinate": p.strength.map(|s| COORDS[s.2]),
        "reason": p.reason,
    })
}
