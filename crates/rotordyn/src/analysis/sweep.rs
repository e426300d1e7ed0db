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
use std::sync::atomic::{AtomicBool, Ordering};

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
    let never = AtomicBool::new(false);
    let from = Resume {
        direction,
        next_index: 0,
        state: RunState::rest(system),
    };
    sweep_one_from(system, omegas, start, opts, &from, &never, |p, _| {
        on_point(p)
    })
}

/// Where a direction of a sweep (re)starts: the index of the first point to compute and the
/// state it starts from — the carry of the last finished point, as passed to the `on_point`
/// of [`sweep_one_from`] (with [`Start::Rest`] only the index matters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resume {
    /// The direction.
    pub direction: Direction,
    /// Index (in the direction's own order) of the first point to compute.
    pub next_index: usize,
    /// State the next point starts from.
    pub state: RunState,
}

/// Runs the points `from.next_index..` of one direction over `omegas` (rad/s, the whole
/// direction in computation order) from `from.state`, checking `stop` before each point (a
/// stopped direction returns the points done). `on_point` gets each point and the carry after
/// it: the state the next point starts from (the last good state when the point failed), which
/// restarts the sweep there bit for bit.
pub fn sweep_one_from(
    system: &RotorBearingSystem,
    omegas: &[f64],
    start: Start,
    opts: SteadyOptions,
    resume: &Resume,
    stop: &AtomicBool,
    mut on_point: impl FnMut(&SweepPoint, &RunState),
) -> Vec<SweepPoint> {
    let mut runner = SteadyStateRunner::new(system, opts);
    let rest = RunState::rest(system);
    let mut state = resume.state;
    let first = resume.next_index.min(omegas.len());
    let mut points = Vec::with_capacity(omegas.len() - first);
    for (index, &omega) in omegas.iter().enumerate().skip(first) {
        if stop.load(Ordering::Relaxed) {
            break;
        }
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
            direction: resume.direction,
            index,
            result,
            wall_s,
        };
        on_point(&p, &state);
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

/// [`sweep`] that can stop and resume: each direction starts where `resume` says (from index 0
/// at rest when it is not listed), every direction checks `stop` before each point, and
/// `on_point` gets each point with its carry (see [`sweep_one_from`]). The result lists the
/// points computed by this call, up sweep then down sweep.
#[allow(clippy::too_many_arguments)]
pub fn sweep_resumable(
    system: &RotorBearingSystem,
    omegas: &[f64],
    directions: &[Direction],
    start: Start,
    opts: SteadyOptions,
    parallel: bool,
    resume: &[Resume],
    stop: &AtomicBool,
    on_point: &(dyn Fn(&SweepPoint, &RunState) + Sync),
) -> Vec<SweepPoint> {
    let grid = |d: Direction| -> Vec<f64> {
        match d {
            Direction::Up => omegas.to_vec(),
            Direction::Down => omegas.iter().rev().copied().collect(),
        }
    };
    let from = |d: Direction| -> Resume {
        resume
            .iter()
            .find(|r| r.direction == d)
            .copied()
            .unwrap_or(Resume {
                direction: d,
                next_index: 0,
                state: RunState::rest(system),
            })
    };
    let mut dirs = directions.to_vec();
    dirs.sort();
    dirs.dedup();
    let run = |d: Direction| {
        sweep_one_from(system, &grid(d), start, opts, &from(d), stop, |p, c| {
            on_point(p, c)
        })
    };
    let mut all: Vec<SweepPoint> = if parallel && dirs.len() > 1 {
        std::thread::scope(|scope| {
            let handles: Vec<_> = dirs.iter().map(|&d| scope.spawn(move || run(d))).collect();
            handles
                .into_iter()
                .flat_map(|h| h.join().expect("sweep thread panicked"))
                .collect()
        })
    } else {
        dirs.iter().flat_map(|&d| run(d)).collect()
    };
    all.sort_by_key(|p| (p.direction, p.index));
    all
}

#[cfg(test)]
mod resume_tests {
    use super::*;
    use crate::model::system::SystemSpec;

    /// A sweep stopped after k points of each direction and resumed from the carries handed to
    /// `on_point` gives exactly the points of an uninterrupted sweep (timing aside).
    #[test]
    fn a_resumed_sweep_repeats_an_uninterrupted_one_bit_for_bit() {
        let system = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let w1 = system.omega1();
        let grid: Vec<f64> = (0..6).map(|i| (1.6 + 0.15 * i as f64) * w1).collect();
        let opts = SteadyOptions {
            max_windows: 12,
            ..Default::default()
        };
        let dirs = [Direction::Up, Direction::Down];
        let whole = sweep(&system, &grid, &dirs, Start::Continue, opts, true, &|_| {});
        // first part (both directions at once): stop after five points, wherever they are
        let stop = AtomicBool::new(false);
        let carries = std::sync::Mutex::new(Vec::<(Direction, usize, RunState)>::new());
        let part = sweep_resumable(
            &system,
            &grid,
            &dirs,
            Start::Continue,
            opts,
            true,
            &[],
            &stop,
            &|p, c| {
                let mut v = carries.lock().unwrap();
                v.push((p.direction, p.index, *c));
                if v.len() == 5 {
                    stop.store(true, Ordering::Relaxed);
                }
            },
        );
        stop.store(false, Ordering::Relaxed);
        let resume: Vec<Resume> = dirs
            .iter()
            .map(|&d| {
                let v = carries.lock().unwrap();
                let last = v.iter().rfind(|x| x.0 == d);
                match last {
                    Some(&(_, i, state)) => Resume {
                        direction: d,
                        next_index: i + 1,
                        state,
                    },
                    None => Resume {
                        direction: d,
                        next_index: 0,
                        state: RunState::rest(&system),
                    },
                }
            })
            .collect();
        let rest = sweep_resumable(
            &system,
            &grid,
            &dirs,
            Start::Continue,
            opts,
            true,
            &resume,
            &stop,
            &|_, _| {},
        );
        assert!(part.len() < whole.len() && !rest.is_empty());
        let mut joined: Vec<SweepPoint> = part.into_iter().chain(rest).collect();
        joined.sort_by_key(|p| (p.direction, p.index));
        assert_eq!(joined.len(), whole.len());
        for (a, b) in joined.iter().zip(&whole) {
            assert_eq!((a.direction, a.index), (b.direction, b.index));
            assert_eq!(a.result, b.result, "{:?} {}", a.direction, a.index);
        }
    }
}
