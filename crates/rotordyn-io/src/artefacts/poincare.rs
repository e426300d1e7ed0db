//! The Poincaré section's artefacts (`rotordyn poincare`, `System.poincare`): the points
//! `poincare_X.csv` as a table, and the summary `poincare_X.json`.

use crate::table::{Cell, Kind, Table};
use rotordyn::analysis::poincare::PoincareSection;
use rotordyn::model::system::RotorBearingSystem;
use serde_json::json;

/// The columns of `poincare_X.csv`: the point's index and time (s), the displacements in z0,
/// the velocities in m/s.
pub const HEADER: [&str; 12] = [
    "index", "t_s", "xA", "yA", "xB", "yB", "zA", "vxA_m_s", "vyA_m_s", "vxB_m_s", "vyB_m_s",
    "vzA_m_s",
];

/// The type of each column of [`HEADER`].
pub const KINDS: [Kind; 12] = [
    Kind::Int,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
];

/// The section's points as a table: the columns of [`HEADER`].
pub fn table(system: &RotorBearingSystem, sec: &PoincareSection) -> Table {
    let z0 = system.reference_length_m();
    let mut t = Table::new(&HEADER, &KINDS);
    for (k, (time, y)) in sec.t.iter().zip(&sec.states).enumerate() {
        let mut r = vec![Cell::count(k), Cell::num(*time)];
        r.extend((0..5).map(|i| Cell::num(y[i] / z0)));
        r.extend((5..10).map(|i| Cell::num(y[i])));
        t.push(r);
    }
    t
}

/// The summary (`poincare_X.json`): the section's settings, how the transient ended, the shape
/// of the set, the motion's size and the balls' contact over the points' span; `files` are the
/// files written.
pub fn meta(
    system: &RotorBearingSystem,
    sec: &PoincareSection,
    files: &[String],
) -> serde_json::Value {
    let z0 = system.reference_length_m();
    json!({
        "omega_bar": sec.omega_bar,
        "spin_bar": system.spin() / system.omega1(),
        "strobe": sec.strobe.as_str(),
        "period_s": sec.period_s,
        "points": sec.t.len(),
        "transient": {
            "outcome": sec.steady.outcome.as_str(),
            "simulated_s": sec.steady.simulated_s,
        },
        "shape": {
            "kind": sec.shape.kind.as_str(),
            "distinct_points": sec.shape.distinct,
            "correlation_dimension": sec.shape.dimension,
        },
        "scale_z0": sec.scale_m / z0,
        "z0_m": z0,
        // the balls' contact over the points' span, per bearing (openings per strobe period)
        "contact": sec.contact.as_ref().map(|c| json!({
            "A": serde_json::to_value(c[0]).unwrap_or_default(),
            "B": serde_json::to_value(c[1]).unwrap_or_default(),
        })),
        "files": files,
    })
}
