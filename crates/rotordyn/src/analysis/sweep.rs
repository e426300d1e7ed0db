//! Frequency sweeps by time integration: at each support frequency ω of the grid the steady
//! response is computed ([`super::steady`]), starting from the state the previous frequency
//! ended in (continuation, the seed paper's procedure: up and down sweeps reveal jumps and
//! hysteresis) or from rest. Time runs on across the points and the support phase is adjusted
//! so that the excitation has no jump when ω changes.
//!
//! Up and down sweeps are independent and run on separate threads; each is sequential, so the
//! result does not depend on the number of threads.

use super::steady::{Outcome, RunState, SteadyOptions, SteadyResult, SteadyStateRunner};
use crate::model::system::RotorBearingSystem;

/// Direction of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Direction {
    /// Increasing ω.
    Up,
    /// Decreasing ω.
    Down,
}

impl Direction {
    /// `up` or `down`.
    pub fn as_str(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
        }
    }
}

/// Where each point starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// From the previous point's final state (continuation).
    Continue,
    /// From rest in the static equilibrium (independent points).
    Rest,
}

/// One computed point of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// Direction of the sweep it belongs to.
    pub direction: Direction,
    /// Position in the sweep's own order (0 = first computed).
    pub index: usize,
    /// The steady response.
    pub result: SteadyResult,
    /// Wall-clock time spent on the point (s): run information, not a result (it varies from
    /// run to run).
    pub wall_s: f64,
}

/// Runs one direction over `omegas` (rad/s, in computation order), calling `on_point` as each
/// point is done.
pub fn sweep_one(
    system: &RotorBearingSystem,
    omegas: &[f64],
    direction: Direction,
    start: Start,
    opts: SteadyOptions,
    mut on_point: impl FnMut(&SweepPoint),
) -> Vec<SweepPoint> {
    let mut runner = SteadyStateRunner::new(system, opts);
    let rest = RunState::rest(system);
    let mut state = rest;
    let mut points = Vec::with_capacity(omegas.len());
    for (index, &omega) in omegas.iter().enumerate() {
        let from = match start {
            Start::Continue => state,
            Start::Rest => rest,
        };
        let clock = std::time::Instant::now();
        let result = runner.run(omega, &from);
        let wall_s = clock.elapsed().as_secs_f64();
        if !matches!(result.outcome, Outcome::Failed(_)) {
            state = result.end;
        }
        let p = SweepPoint {
            direction,
            index,
            result,
            wall_s,
        };
        on_point(&p);
        points.push(p);
    }
    points
}

/// Runs the requested directions over the ascending grid `omegas` (rad/s): `Up` in the given
/// order, `Down` reversed; with `parallel` both run at once on two threads. `on_point` may be
/// called from either thread. The result lists the up sweep, then the down sweep.
pub fn sweep(
    system: &RotorBearingSystem,
    omegas: &[f64],
    directions: &[Direction],
    start: Start,
    opts: SteadyOptions,
    parallel: bool,
    on_point: &(dyn Fn(&SweepPoint) + Sync),
) -> Vec<SweepPoint> {
    let grid = |d: Direction| -> Vec<f64> {
        match d {
            Direction::Up => omegas.to_vec(),
            Direction::Down => omegas.iter().rev().copied().collect(),
        }
    };
    let mut dirs = directions.to_vec();
    dirs.sort();
    dirs.dedup();
    let mut all: Vec<SweepPoint> = if parallel && dirs.len() > 1 {
        std::thread::scope(|scope| {
            let handles: Vec<_> = dirs
                .iter()
                .map(|&d| {
                    let g = grid(d);
                    scope.spawn(move || sweep_one(system, &g, d, start, opts, on_point))
                })
                .collect();
            handles
                .into_iter()
                .flat_map(|h| h.join().expect("sweep thread panicked"))
                .collect()
        })
    } else {
        dirs.iter()
            .flat_map(|&d| sweep_one(system, &grid(d), d, start, opts, on_point))
            .collect()
    };
    all.sort_by_key(|p| (p.direction, p.index));
    all
}
