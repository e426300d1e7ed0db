//! Frequency sweeps by time integration: at each support frequency ω of the grid the steady
//! response is computed ([`super::steady`]), starting from the state the previous frequency
//! ended in (continuation, the seed paper's procedure: up and down sweeps reveal jumps and
//! hysteresis) or from rest. Time runs on across the points and the support phase is adjusted
//! so that the excitation has no jump when ω changes.
//!
//! Up and down sweeps are independent and run on separate threads; each is sequential, so the
//! result does not depend on the number of threads. Every finished point goes to an
//! [`Observer`] with its carry ([`PointDone`]), which can stop the sweep and checkpoint it.

use super::observe::{Flow, Observer, Progress, Pulse, Quiet};
use super::options::InvalidOption;
use super::steady::{Failure, Outcome, RunState, SteadyOptions, SteadyResult, SteadyStateRunner};
use crate::model::system::RotorBearingSystem;
use std::sync::atomic::{AtomicBool, Ordering};

/// Direction of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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

    /// The stage name of its loop in [`Progress`]: `sweep up`, `sweep down`.
    pub fn stage(self) -> &'static str {
        match self {
            Direction::Up => "sweep up",
            Direction::Down => "sweep down",
        }
    }
}

/// Where each point starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Start {
    /// From the previous point's final state (continuation).
    Continue,
    /// From rest in the static equilibrium (independent points).
    Rest,
}

impl Start {
    /// `continue` or `rest`.
    pub fn as_str(self) -> &'static str {
        match self {
            Start::Continue => "continue",
            Start::Rest => "rest",
        }
    }
}

/// One computed point of a sweep.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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

/// A finished sweep point with its carry: the state the next point of its direction starts
/// from (the last good state when the point failed). An observer that saves it restarts the
/// sweep there bit for bit (the checkpoints of `sweep --resume`).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PointDone {
    /// The point.
    pub point: SweepPoint,
    /// The state the next point starts from.
    pub carry: RunState,
}

/// Where a direction of a sweep (re)starts: the index of the first point to compute and the
/// state it starts from — the carry of the last finished point ([`PointDone::carry`]); with
/// [`Start::Rest`] only the index matters.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Resume {
    /// The direction.
    pub direction: Direction,
    /// Index (in the direction's own order) of the first point to compute.
    pub next_index: usize,
    /// State the next point starts from.
    pub state: RunState,
}

impl Resume {
    /// The start of `direction` from rest: index 0.
    pub fn rest(system: &RotorBearingSystem, direction: Direction) -> Self {
        Resume {
            direction,
            next_index: 0,
            state: RunState::rest(system),
        }
    }
}

/// The building block of [`run_sweep`]: runs the points `resume.next_index..` of one direction
/// over `omegas` (rad/s, the whole direction in computation order, any order: an orbit's
/// approach runs towards its ω̄ from either side) from `resume.state`. Each finished point goes
/// to `observer` with its carry; [`Flow::Stop`] ends the direction after that point. Returns the
/// points computed. Unlike [`run_sweep`] it validates nothing.
pub fn sweep_direction(
    system: &RotorBearingSystem,
    omegas: &[f64],
    start: Start,
    opts: SteadyOptions,
    resume: &Resume,
    observer: &mut (impl Observer<PointDone> + ?Sized),
) -> Vec<SweepPoint> {
    sweep_direction_pulsed(system, omegas, start, opts, resume, observer, &mut Quiet)
}

/// [`sweep_direction`], with `pulse` called after every accepted integration step of every
/// point: when it stops, the point in progress is abandoned (neither returned nor reported)
/// and the direction ends there, so that a caller can stop within a step what is otherwise a
/// long point. The pulse does not change a point it lets finish.
pub fn sweep_direction_pulsed(
    system: &RotorBearingSystem,
    omegas: &[f64],
    start: Start,
    opts: SteadyOptions,
    resume: &Resume,
    observer: &mut (impl Observer<PointDone> + ?Sized),
    pulse: &mut dyn Pulse,
) -> Vec<SweepPoint> {
    let mut runner = SteadyStateRunner::new(system, opts);
    let rest = RunState::rest(system);
    let mut state = resume.state;
    let first = resume.next_index.min(omegas.len());
    let mut points = Vec::with_capacity(omegas.len() - first);
    for (index, &omega) in omegas.iter().enumerate().skip(first) {
        let from = match start {
            Start::Continue => state,
            Start::Rest => rest,
        };
        let clock = std::time::Instant::now();
        let result = runner.run_pulsed(omega, &from, pulse);
        if matches!(result.outcome, Outcome::Failed(Failure::Stopped)) {
            break;
        }
        let wall_s = clock.elapsed().as_secs_f64();
        if !matches!(result.outcome, Outcome::Failed(_)) {
            state = result.end;
        }
        let done = PointDone {
            point: SweepPoint {
                direction: resume.direction,
                index,
                result,
                wall_s,
            },
            carry: state,
        };
        let progress = Progress {
            stage: resume.direction.stage(),
            done: index + 1,
            total: Some(omegas.len()),
        };
        let flow = observer.item(&done, progress);
        points.push(done.point);
        if flow == Flow::Stop {
            break;
        }
    }
    points
}

/// The points of several directions, and whether the observer stopped them.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Swept {
    /// The points computed, up sweep then down sweep, each in its own order.
    pub points: Vec<SweepPoint>,
    /// The observer answered [`Flow::Stop`]: some directions may not have reached their end.
    pub stopped: bool,
}

/// Runs `opts.directions` over the ascending grid `opts.omegas_rad_s`: `Up` in the given order,
/// `Down` reversed, each from where `opts.resume` says (index 0 at rest when not listed). With
/// `opts.parallel`
/// the directions run at once on their own threads; `observer` is called on the caller's
/// thread in the order the points finish, and a [`Flow::Stop`] stops every direction after the
/// point it is computing (those points still reach the observer, whose answer is then ignored).
/// Each direction is sequential, so the points do not depend on `parallel`.
fn sweep_observed(
    system: &RotorBearingSystem,
    opts: &SweepOptions,
    observer: &mut (impl Observer<PointDone> + ?Sized),
    pulse: &mut dyn Pulse,
) -> Swept {
    let omegas = &opts.omegas_rad_s;
    let mut dirs = opts.directions.clone();
    dirs.sort();
    dirs.dedup();
    let legs: Vec<Leg> = dirs
        .iter()
        .map(|&d| Leg {
            grid: match d {
                Direction::Up => omegas.to_vec(),
                Direction::Down => omegas.iter().rev().copied().collect(),
            },
            resume: opts
                .resume
                .iter()
                .find(|r| r.direction == d)
                .copied()
                .unwrap_or(Resume::rest(system, d)),
        })
        .collect();
    let (mut all, stopped) = if opts.parallel && legs.len() > 1 {
        sweep_parallel(system, opts, &legs, observer, pulse)
    } else {
        sweep_sequential(system, opts, &legs, observer, pulse)
    };
    all.sort_by_key(|p| (p.direction, p.index));
    Swept {
        points: all,
        stopped,
    }
}

/// One direction of a sweep: its grid in computation order and where it starts.
struct Leg {
    grid: Vec<f64>,
    resume: Resume,
}

/// The directions one after another on the caller's thread; whether a stop came.
fn sweep_sequential(
    system: &RotorBearingSystem,
    opts: &SweepOptions,
    legs: &[Leg],
    observer: &mut (impl Observer<PointDone> + ?Sized),
    pulse: &mut dyn Pulse,
) -> (Vec<SweepPoint>, bool) {
    let mut all = Vec::new();
    let mut stopped = false;
    for leg in legs {
        let mut watch = |p: &PointDone, progress: Progress<'_>| {
            let flow = observer.item(p, progress);
            stopped |= flow == Flow::Stop;
            flow
        };
        let mut pulsed = false;
        let mut beat = || {
            let flow = pulse.beat();
            pulsed |= flow == Flow::Stop;
            flow
        };
        all.extend(sweep_direction_pulsed(
            system,
            &leg.grid,
            opts.start,
            opts.steady,
            &leg.resume,
            &mut watch,
            &mut beat,
        ));
        stopped |= pulsed;
        if stopped {
            break;
        }
    }
    (all, stopped)
}

/// The directions at once, each on its own thread; the observer and the pulse on the
/// caller's thread (the pulse every [`PULSE_WAIT`] of waiting for a point); whether a stop
/// came.
fn sweep_parallel(
    system: &RotorBearingSystem,
    opts: &SweepOptions,
    legs: &[Leg],
    observer: &mut (impl Observer<PointDone> + ?Sized),
    pulse: &mut dyn Pulse,
) -> (Vec<SweepPoint>, bool) {
    let (start, steady) = (opts.start, opts.steady);
    let mut stopped = false;
    let stop = AtomicBool::new(false);
    let (tx, rx) = std::sync::mpsc::channel::<(PointDone, usize)>();
    let all = std::thread::scope(|scope| {
        let handles: Vec<_> = legs
            .iter()
            .map(|leg| {
                let (tx, stop) = (tx.clone(), &stop);
                scope.spawn(move || {
                    let flow = || {
                        if stop.load(Ordering::Relaxed) {
                            Flow::Stop
                        } else {
                            Flow::Continue
                        }
                    };
                    let mut relay = |p: &PointDone, progress: Progress<'_>| {
                        // the receiver lives until every worker is joined
                        let _ = tx.send((p.clone(), progress.total.unwrap_or(0)));
                        flow()
                    };
                    let mut beat = flow;
                    let (g, r) = (&leg.grid, &leg.resume);
                    sweep_direction_pulsed(system, g, start, steady, r, &mut relay, &mut beat)
                })
            })
            .collect();
        drop(tx);
        loop {
            let (p, total) = match rx.recv_timeout(PULSE_WAIT) {
                Ok(item) => item,
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                    if !stopped && pulse.beat() == Flow::Stop {
                        stopped = true;
                        stop.store(true, Ordering::Relaxed);
                    }
                    continue;
                }
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
            };
            let progress = Progress {
                stage: p.point.direction.stage(),
                done: p.point.index + 1,
                total: Some(total),
            };
            if observer.item(&p, progress) == Flow::Stop && !stopped {
                stopped = true;
                stop.store(true, Ordering::Relaxed);
            }
        }
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("sweep thread panicked"))
            .collect()
    });
    (all, stopped)
}

/// The sweep as a study: the grid, the directions, where points start, the steady-state
/// settings, whether directions run in parallel, and where each direction resumes.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SweepOptions {
    /// Support frequencies ω (rad/s), ascending: the up sweep's order.
    pub omegas_rad_s: Vec<f64>,
    /// Directions to run (each at most once).
    pub directions: Vec<Direction>,
    /// Where each point starts.
    pub start: Start,
    /// The steady-state computation at each point.
    pub steady: SteadyOptions,
    /// Run the directions at once on their own threads (the points do not change).
    pub parallel: bool,
    /// Where directions resume (a direction not listed starts at index 0 from rest).
    pub resume: Vec<Resume>,
}

impl SweepOptions {
    /// Both directions over `omega_bars` (ω̄ = ω/ω₁, sorted ascending here) with continuation
    /// and the default steady-state settings, in parallel, from rest.
    pub fn from_omega_bars(system: &RotorBearingSystem, omega_bars: &[f64]) -> Self {
        let w1 = system.omega1();
        let mut omegas: Vec<f64> = omega_bars.iter().map(|w| w * w1).collect();
        omegas.sort_by(f64::total_cmp);
        SweepOptions {
            omegas_rad_s: omegas,
            directions: vec![Direction::Up, Direction::Down],
            start: Start::Continue,
            steady: SteadyOptions::default(),
            parallel: true,
            resume: Vec::new(),
        }
    }

    /// Checks the grid (non-empty, positive, finite, ascending), the directions (at least
    /// one), the resume points (within the grid) and the steady options (`steady.…`).
    pub fn validate(&self) -> Result<(), InvalidOption> {
        if self.omegas_rad_s.is_empty() {
            return Err(InvalidOption::new("omegas_rad_s", "the grid is empty"));
        }
        if let Some(w) = self
            .omegas_rad_s
            .iter()
            .find(|w| !(w.is_finite() && **w > 0.0))
        {
            return Err(InvalidOption::new(
                "omegas_rad_s",
                format!("need positive finite frequencies, got {w}"),
            ));
        }
        if self.omegas_rad_s.windows(2).any(|p| p[1] < p[0]) {
            return Err(InvalidOption::new(
                "omegas_rad_s",
                "the grid must be ascending",
            ));
        }
        if self.directions.is_empty() {
            return Err(InvalidOption::new("directions", "no direction to run"));
        }
        if let Some(r) = self
            .resume
            .iter()
            .find(|r| r.next_index > self.omegas_rad_s.len())
        {
            return Err(InvalidOption::new(
                "resume",
                format!(
                    "{} resumes at point {} of a grid of {}",
                    r.direction.as_str(),
                    r.next_index,
                    self.omegas_rad_s.len()
                ),
            ));
        }
        self.steady.validate().map_err(|e| InvalidOption {
            field: steady_field(e.field),
            reason: e.reason,
        })
    }

    /// Points of a complete run: grid size × directions.
    pub fn total_points(&self) -> usize {
        let mut d = self.directions.clone();
        d.sort();
        d.dedup();
        self.omegas_rad_s.len() * d.len()
    }
}

/// `steady.<field>` for the fields of [`SteadyOptions`].
fn steady_field(field: &'static str) -> &'static str {
    match field {
        "rtol" => "steady.rtol",
        "atol" => "steady.atol",
        "window_periods" => "steady.window_periods",
        "max_window_periods" => "steady.max_window_periods",
        "tolerance" => "steady.tolerance",
        "error_floor" => "steady.error_floor",
        "min_decay_times" => "steady.min_decay_times",
        "phase_resolution_deg" => "steady.phase_resolution_deg",
        "max_windows" => "steady.max_windows",
        "displacement_bound_m" => "steady.displacement_bound_m",
        other => other,
    }
}

/// The sweep study: validates `opts`, then runs its directions, each on its own thread when
/// `opts.parallel` (each direction is sequential: the points do not depend on it); every
/// finished point goes to `observer` with its carry (progress, checkpoints, stop), on the
/// caller's thread in the order the points finish. A [`Flow::Stop`] stops every direction after
/// the point it is computing (those points still reach the observer, whose answer is then
/// ignored), and [`Swept::stopped`] says so.
///
/// # Errors
///
/// [`InvalidOption`] naming the field of [`SweepOptions`] that is out of range.
///
/// ```
/// use rotordyn::analysis::observe::Quiet;
/// use rotordyn::analysis::sweep::{run_sweep, Direction, SweepOptions};
/// use rotordyn::model::system::{BearingSpec, RotorBearingSystem, SystemSpec};
///
/// // linear springs, support vibration only: a quick periodic case
/// let mut spec = SystemSpec::paper_default();
/// spec.bearing = BearingSpec::Linear { radial_stiffness_n_m: 1e8, axial_stiffness_n_m: 1e7 };
/// spec.unbalance_eccentricity_m = 0.0;
/// let system = RotorBearingSystem::new(&spec).unwrap();
/// let mut opts = SweepOptions::from_omega_bars(&system, &[0.5, 0.8]);
/// opts.directions = vec![Direction::Up];
/// let swept = run_sweep(&system, &opts, &mut Quiet).unwrap();
/// assert_eq!(swept.points.len(), 2);
/// assert!(!swept.stopped);
/// ```
pub fn run_sweep(
    system: &RotorBearingSystem,
    opts: &SweepOptions,
    observer: &mut (impl Observer<PointDone> + ?Sized),
) -> Result<Swept, InvalidOption> {
    run_sweep_pulsed(system, opts, observer, &mut Quiet)
}

/// How long the caller's thread waits for a finished point before it calls the pulse of
/// [`run_sweep_pulsed`].
const PULSE_WAIT: std::time::Duration = std::time::Duration::from_millis(20);

/// [`run_sweep`], with `pulse` called on the caller's thread while points compute: after every
/// accepted integration step of a sequential sweep, every 20 ms of waiting for a point of a
/// parallel one. When it stops, the points in progress are abandoned (not returned or
/// reported), and [`Swept::stopped`] says so: a caller (an interactive front end) can stop
/// within a step what is otherwise a long point. The pulse does not change the points of a
/// sweep it lets finish.
///
/// # Errors
///
/// As [`run_sweep`].
pub fn run_sweep_pulsed(
    system: &RotorBearingSystem,
    opts: &SweepOptions,
    observer: &mut (impl Observer<PointDone> + ?Sized),
    pulse: &mut dyn Pulse,
) -> Result<Swept, InvalidOption> {
    opts.validate()?;
    Ok(sweep_observed(system, opts, observer, pulse))
}

#[cfg(test)]
mod resume_tests {
    use super::*;
    use crate::analysis::observe::Quiet;
    use crate::model::system::SystemSpec;

    /// A parallel sweep stopped after five points (wherever the two directions are) and resumed
    /// from the carries its observer saw gives exactly the points of an uninterrupted sweep
    /// (timing aside).
    #[test]
    fn a_resumed_sweep_repeats_an_uninterrupted_one_bit_for_bit() {
        let system = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let w1 = system.omega1();
        let opts = SweepOptions {
            omegas_rad_s: (0..6).map(|i| (1.6 + 0.15 * i as f64) * w1).collect(),
            directions: vec![Direction::Up, Direction::Down],
            start: Start::Continue,
            steady: SteadyOptions {
                max_windows: 12,
                ..Default::default()
            },
            parallel: true,
            resume: Vec::new(),
        };
        let whole = run_sweep(&system, &opts, &mut Quiet).unwrap();
        assert!(!whole.stopped);
        // first part (both directions at once): stop after five points
        let mut carries = Vec::<(Direction, usize, RunState)>::new();
        let mut stop_at_five = |p: &PointDone, _: Progress<'_>| {
            carries.push((p.point.direction, p.point.index, p.carry));
            if carries.len() == 5 {
                Flow::Stop
            } else {
                Flow::Continue
            }
        };
        let part = run_sweep(&system, &opts, &mut stop_at_five).unwrap();
        assert!(part.stopped);
        let resume: Vec<Resume> = opts
            .directions
            .iter()
            .map(|&d| match carries.iter().rfind(|x| x.0 == d) {
                Some(&(_, i, state)) => Resume {
                    direction: d,
                    next_index: i + 1,
                    state,
                },
                None => Resume::rest(&system, d),
            })
            .collect();
        let rest = run_sweep(
            &system,
            &SweepOptions {
                resume,
                ..opts.clone()
            },
            &mut Quiet,
        )
        .unwrap();
        assert!(part.points.len() < whole.points.len() && !rest.points.is_empty());
        let mut joined: Vec<SweepPoint> = part.points.into_iter().chain(rest.points).collect();
        joined.sort_by_key(|p| (p.direction, p.index));
        assert_eq!(joined.len(), whole.points.len());
        for (a, b) in joined.iter().zip(&whole.points) {
            assert_eq!((a.direction, a.index), (b.direction, b.index));
            assert_eq!(a.result, b.result, "{:?} {}", a.direction, a.index);
        }
    }
}

#[cfg(test)]
mod pulse_tests {
    use super::*;
    use crate::analysis::observe::Quiet;
    use crate::model::system::SystemSpec;
    use std::time::{Duration, Instant};

    /// The paper's case with little damping: a point from rest takes seconds (its transient
    /// decays over about 2m/C).
    fn slow_system() -> RotorBearingSystem {
        let mut spec = SystemSpec::paper_default();
        spec.damping_n_s_m = 2.0;
        RotorBearingSystem::new(&spec).unwrap()
    }

    /// A pulse that stops once `after` has passed, counting its calls.
    fn stop_after(after: Duration) -> impl FnMut() -> Flow {
        let start = Instant::now();
        move || {
            if start.elapsed() >= after {
                Flow::Stop
            } else {
                Flow::Continue
            }
        }
    }

    #[test]
    fn a_pulse_stops_a_long_point_within_steps_sequential_or_parallel() {
        let system = slow_system();
        for parallel in [false, true] {
            let mut opts = SweepOptions::from_omega_bars(&system, &[0.5, 0.6]);
            opts.parallel = parallel;
            let mut reported = 0;
            let mut observer = |_: &PointDone, _: Progress<'_>| {
                reported += 1;
                Flow::Continue
            };
            let clock = Instant::now();
            let swept = run_sweep_pulsed(
                &system,
                &opts,
                &mut observer,
                &mut stop_after(Duration::from_millis(100)),
            )
            .unwrap();
            let wall = clock.elapsed();
            assert!(swept.stopped, "parallel {parallel}");
            // the points in progress are abandoned: nothing half-computed is reported
            assert_eq!(swept.points.len(), reported, "parallel {parallel}");
            assert!(swept.points.len() < 4, "parallel {parallel}");
            assert!(
                wall < Duration::from_millis(800),
                "parallel {parallel}: stopped after {wall:?}"
            );
        }
    }

    #[test]
    fn a_pulse_that_lets_the_sweep_finish_changes_no_point() {
        // support vibration only, a damping that makes each point take tens of milliseconds
        // or more, so that a parallel sweep's caller waits (and beats) between points
        let mut spec = SystemSpec::paper_default();
        spec.unbalance_eccentricity_m = 0.0;
        spec.damping_n_s_m = 20.0;
        let system = RotorBearingSystem::new(&spec).unwrap();
        for parallel in [false, true] {
            let mut opts = SweepOptions::from_omega_bars(&system, &[0.5, 0.7]);
            opts.parallel = parallel;
            let plain = run_sweep(&system, &opts, &mut Quiet).unwrap();
            let mut beats = 0usize;
            let mut counting = || {
                beats += 1;
                Flow::Continue
            };
            let pulsed = run_sweep_pulsed(&system, &opts, &mut Quiet, &mut counting).unwrap();
            assert!(beats > 0, "parallel {parallel}: the pulse never beat");
            assert_eq!(plain.points.len(), pulsed.points.len());
            for (a, b) in plain.points.iter().zip(&pulsed.points) {
                assert_eq!(a.result.p2p_m, b.result.p2p_m, "parallel {parallel}");
                assert_eq!(a.result.end, b.result.end, "parallel {parallel}");
            }
        }
    }
}
