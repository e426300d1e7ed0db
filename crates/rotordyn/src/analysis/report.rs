//! The report's pipeline decisions, as data: which orbits of the seed paper are set beside its
//! figures, and which part of the configured excitation harmonic balance can continue. The CLI's
//! `report` writes the files and the page; what is computed, and from which state, is decided
//! here.
//!
//! The stages of the report, each one engine call: modes ([`super::modes`]), Campbell diagram
//! ([`super::campbell`]), the sweep ([`super::sweep`]), the resonances with their orbits
//! ([`super::resonance::study()`]) and the paper's list beside them
//! ([`super::resonance::compare`]), the paper's orbits ([`paper_orbits`]), the periodic
//! response of [`periodic_part`] by harmonic balance ([`super::frc`]) and the torus of the
//! joint excitation ([`super::torus`]).

use super::observe::{Flow, Observer, Progress};
use super::orbit::{compute_from, state_near, OrbitData, OrbitError, OrbitOptions};
use super::steady::RunState;
use super::sweep::{Direction, SweepPoint};
use crate::model::system::RotorBearingSystem;

/// The seed paper's orbit figures: `(ω̄, journal (0 = A, 1 = B), figure)` — Fig. 3 (ω̄ = 0.9858,
/// journal B), Fig. 4 (0.5619, B), Fig. 5 (0.3746, B), Fig. 6 (0.5098, A).
pub const PAPER_ORBITS: [(f64, usize, &str); 4] = [
    (0.9858, 1, "Fig. 3"),
    (0.5619, 1, "Fig. 4"),
    (0.3746, 1, "Fig. 5"),
    (0.5098, 0, "Fig. 6"),
];

/// One of the paper's orbits computed with this model.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperOrbit {
    /// ω̄ of the figure.
    pub omega_bar: f64,
    /// The journal the figure shows (0 = A, 1 = B).
    pub journal: usize,
    /// The figure (`Fig. 3`, …).
    pub figure: &'static str,
    /// The orbit, or why it could not be computed.
    pub orbit: Result<OrbitData, OrbitError>,
}

/// The orbits at the paper's ω̄ ([`PAPER_ORBITS`]), each started from the up sweep's state
/// nearest to it (its branch), or from rest without a sweep. The observer sees each orbit.
pub fn paper_orbits(
    system: &RotorBearingSystem,
    points: &[SweepPoint],
    opts: &OrbitOptions,
    observer: &mut impl Observer<PaperOrbit>,
) -> Vec<PaperOrbit> {
    let w1 = system.omega1();
    let mut out = Vec::new();
    for (i, (wb, journal, figure)) in PAPER_ORBITS.into_iter().enumerate() {
        let start =
            state_near(points, Direction::Up, wb, w1).unwrap_or_else(|| RunState::rest(system));
        let p = PaperOrbit {
            omega_bar: wb,
            journal,
            figure,
            orbit: compute_from(system, wb, &start, opts),
        };
        let progress = Progress {
            stage: "paper orbits",
            done: i + 1,
            total: Some(PAPER_ORBITS.len()),
        };
        let flow = observer.item(&p, progress);
        out.push(p);
        if flow == Flow::Stop {
            break;
        }
    }
    out
}

/// The periodic part of the configured excitation that harmonic balance continues: the joint
/// excitation is quasi-periodic, so the support vibration alone (unbalance switched off); `None`
/// without support vibration (or when the system without unbalance cannot be assembled).
pub fn periodic_part(system: &RotorBearingSystem) -> Option<RotorBearingSystem> {
    let mut spec = system.spec().clone();
    spec.unbalance_eccentricity_m = 0.0;
    let periodic = RotorBearingSystem::new(&spec).ok()?;
    periodic
        .spec()
        .support_acceleration_m_s2
        .iter()
        .any(|a| *a != 0.0)
        .then_some(periodic)
}
