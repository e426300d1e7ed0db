//! Steady time histories (orbits) at one support frequency, their spectra, the labelling
//! of spectral lines as combination frequencies `mΩ + nω`, and the loops of a journal orbit.
//!
//! [`compute`] is the study `rotordyn orbit` runs: the steady state at ω̄ (approached by a short
//! sweep, or started from a given state to stay on a branch), a record of it long enough for a
//! fine spectrum, the labelled lines and the loops of both journals.

use super::observe::{Observer, Progress, Pulse, Quiet};
use super::options::{positive_number, InvalidOption};
use super::steady::{
    window_length, Outcome, RunState, SteadyOptions, SteadyResult, SteadyStateRunner,
};
use super::sweep::{sweep_direction_pulsed, Direction, PointDone, Resume, Start, SweepPoint};
use crate::model::system::RotorBearingSystem;
use crate::numerics::linalg::Vec5;
use crate::numerics::spectrum::{amplitude_spectrum, peaks};

/// A recorded steady time history.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Orbit {
    /// The steady-state computation that preceded the recording.
    pub steady: SteadyResult,
    /// Sampling interval (s).
    pub dt: f64,
    /// Sample times (s), from the end of the steady-state computation.
    pub t: Vec<f64>,
    /// Displacements `q` at the samples (m).
    pub q: Vec<Vec5>,
}

/// Computes the steady state at `omega` (rad/s) from `start`, then records `duration` seconds
/// sampled at `samples` uniform instants (on the dense output). Fails if the steady-state
/// computation or the recording failed. `pulse` is called after every accepted step of both
/// (a stop fails the record at once, with [`super::steady::Failure::Stopped`]'s message); it does not change
/// a record it lets finish.
pub fn record_orbit(
    system: &RotorBearingSystem,
    omega: f64,
    start: &RunState,
    opts: SteadyOptions,
    duration: Option<f64>,
    samples: usize,
    pulse: &mut dyn Pulse,
) -> Result<Orbit, String> {
    assert!(samples >= 2, "an orbit needs at least two samples");
    let mut runner = SteadyStateRunner::new(system, opts);
    let steady = runner.run_pulsed(omega, start, pulse);
    if let Outcome::Failed(m) = &steady.outcome {
        return Err(m.to_string());
    }
    let duration = duration.unwrap_or(2.0 * steady.window_s);
    let dt = duration / samples as f64;
    let mut t = steady.end.t;
    let t0 = t;
    let mut y = steady.end.y;
    let mut times = Vec::with_capacity(samples);
    let mut q = Vec::with_capacity(samples);
    let mut next = 0usize;
    let mut buf = [0.0; 10];
    runner
        .integrate_observed(
            &mut t,
            &mut y,
            duration,
            |step| {
                while next < samples {
                    let ts = t0 + next as f64 * dt;
                    if ts > step.t() {
                        break;
                    }
                    step.eval(ts, &mut buf);
                    times.push(ts);
                    q.push(std::array::from_fn(|i| buf[i]));
                    next += 1;
                }
            },
            pulse,
        )
        .map_err(|e| e.to_string())?;
    Ok(Orbit {
        steady,
        dt,
        t: times,
        q,
    })
}

/// A spectral line with its best combination-frequency label.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Line {
    /// Coordinate index in q order.
    pub coordinate: usize,
    /// Frequency (rad/s).
    pub omega_rad_s: f64,
    /// Amplitude (m).
    pub amplitude_m: f64,
    /// `(m, n)` with `mΩ + nω` nearest to the line within the resolution, if any.
    pub combination: Option<(i32, i32)>,
}

/// The text of a combination `mΩ + nω` (e.g. `2ω`, `Ω − ω`, `3ω + 2Ω`).
pub fn combination_label(m: i32, n: i32) -> String {
    let term = |k: i32, sym: &str| match k {
        0 => String::new(),
        1 => sym.to_string(),
        -1 => format!("−{sym}"),
        k if k < 0 => format!("−{}{sym}", -k),
        k => format!("{k}{sym}"),
    };
    match (m, n) {
        (0, 0) => "0".into(),
        (m, 0) => term(m, "Ω"),
        (0, n) => term(n, "ω"),
        (m, n) => {
            let first = term(n, "ω");
            if m > 0 {
                format!("{first} + {}", term(m, "Ω"))
            } else {
                format!("{first} − {}", term(-m, "Ω"))
            }
        }
    }
}

/// The amplitude spectrum of each coordinate of `orbit`: `(frequencies in rad/s, amplitudes in
/// m for each coordinate)`.
pub fn orbit_spectra(orbit: &Orbit) -> (Vec<f64>, Vec<Vec<f64>>) {
    let mut freqs = Vec::new();
    let mut amps = Vec::new();
    for c in 0..5 {
        let x: Vec<f64> = orbit.q.iter().map(|q| q[c]).collect();
        let s = amplitude_spectrum(&x, orbit.dt);
        if c == 0 {
            freqs = s
                .iter()
                .map(|(f, _)| 2.0 * std::f64::consts::PI * f)
                .collect();
        }
        amps.push(s.iter().map(|(_, a)| *a).collect());
    }
    (freqs, amps)
}

/// The strongest lines of every coordinate (above `relative` of the largest line of any
/// coordinate), each labelled with the lowest-order combination `mΩ + nω` (`|m|, |n| ≤ order`)
/// within 1.5 frequency bins.
pub fn labelled_lines(
    orbit: &Orbit,
    spin: f64,
    omega: f64,
    relative: f64,
    order: i32,
) -> Vec<Line> {
    let (freqs, amps) = orbit_spectra(orbit);
    let bin = freqs.get(1).copied().unwrap_or(1.0);
    let top = amps.iter().flatten().copied().fold(0.0, f64::max);
    let mut lines = Vec::new();
    for (c, a) in amps.iter().enumerate() {
        let spectrum: Vec<(f64, f64)> = freqs.iter().copied().zip(a.iter().copied()).collect();
        for (f, amp) in peaks(&spectrum, relative * top).into_iter().take(12) {
            let mut best: Option<(i32, i32, i32)> = None; // (order, m, n)
            for m in -order..=order {
                for n in -order..=order {
                    let g = m as f64 * spin + n as f64 * omega;
                    if g <= 0.0 || (g - f).abs() > 1.5 * bin {
                        continue;
                    }
                    let o = m.abs() + n.abs();
                    if best.is_none_or(|(bo, _, _)| o < bo) {
                        best = Some((o, m, n));
                    }
                }
            }
            lines.push(Line {
                coordinate: c,
                omega_rad_s: f,
                amplitude_m: amp,
                combination: best.map(|(_, m, n)| (m, n)),
            });
        }
    }
    lines
}

/// Number of loops of a journal orbit over the samples given (one period 2π/ω): the rotation
/// index of its tangent, i.e. how many full turns the direction of motion makes. A circle-like
/// orbit has 1; an orbit `A e^{iωt} + B e^{inωt}` has n once `n|B| > |A|` (the loops of the seed
/// paper's super-resonance orbits at ω̄ₖ/n); a figure eight has 0.
pub fn loops(xy: &[(f64, f64)]) -> usize {
    if xy.len() < 4 {
        return 0;
    }
    (tangent_turns(xy) / (2.0 * std::f64::consts::PI)).round() as usize
}

/// How a journal orbit turns, over a record of several periods 2π/ω.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Winding {
    /// Turns of the orbit about its centre (the mean position over the record) per period
    /// 2π/ω, signed: positive with the spin (counter-clockwise in the x–y plane). Loops that do
    /// not enclose the centre do not count, so small wiggles and noise cannot add loops.
    pub per_period: f64,
    /// Turns of the direction of motion (the tangent) per period, unsigned: every loop counts,
    /// also a small inner one; 0 for a figure eight.
    pub tangent_per_period: f64,
    /// Smallest distance of the orbit from its centre relative to its RMS radius: near 0 the
    /// orbit passes through its centre and the winding about it is ill-defined.
    pub clearance: f64,
}

impl Winding {
    /// The winding about the centre is well defined: the orbit keeps clear of its centre (5 %
    /// of its RMS radius) and winds a whole number of times per period (within ¼).
    pub fn about_centre(&self) -> bool {
        let w = self.per_period.abs();
        self.clearance >= 0.05 && (w - w.round()).abs() <= 0.25
    }

    /// Loops per period: the winding about the centre, rounded, where it is well defined
    /// ([`Winding::about_centre`]); otherwise (an orbit through its centre, such as a flat orbit
    /// with small loops along it) the turns of the tangent, rounded.
    pub fn loops(&self) -> usize {
        if self.about_centre() {
            self.per_period.abs().round() as usize
        } else {
            self.tangent_per_period.round() as usize
        }
    }
}

/// The winding of the orbit `xy` (samples uniformly spaced in time over `periods` periods of
/// the swept excitation) about its mean position, and the rotation of its tangent; see
/// [`Winding`]. The angle increments between samples are taken in (−π, π], so the samples must
/// resolve the motion (several per turn).
pub fn winding(xy: &[(f64, f64)], periods: f64) -> Winding {
    let n = xy.len().max(1) as f64;
    let (cx, cy) = xy
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let rms = (xy
        .iter()
        .map(|p| (p.0 - cx).powi(2) + (p.1 - cy).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    let closest = xy
        .iter()
        .map(|p| (p.0 - cx).hypot(p.1 - cy))
        .fold(f64::INFINITY, f64::min);
    let wrap = |mut d: f64| {
        while d > std::f64::consts::PI {
            d -= 2.0 * std::f64::consts::PI;
        }
        while d < -std::f64::consts::PI {
            d += 2.0 * std::f64::consts::PI;
        }
        d
    };
    let mut about = 0.0;
    for w in xy.windows(2) {
        let a0 = (w[0].1 - cy).atan2(w[0].0 - cx);
        let a1 = (w[1].1 - cy).atan2(w[1].0 - cx);
        about += wrap(a1 - a0);
    }
    let turns = 2.0 * std::f64::consts::PI * periods.max(1e-300);
    Winding {
        per_period: about / turns,
        tangent_per_period: tangent_turns(xy) / turns,
        clearance: if rms > 0.0 { closest / rms } else { 0.0 },
    }
}

/// `x` minus its tones at the frequencies `freqs` (rad/s; Hann-windowed projections), leaving
/// out those within two resolution widths of a multiple of `omega` (they belong to the ω motion).
fn without_tones(t: &[f64], x: &[f64], freqs: &[f64], omega: f64) -> Vec<f64> {
    let n = t.len();
    if n < 4 || freqs.is_empty() {
        return x.to_vec();
    }
    let span = (t[n - 1] - t[0]) * n as f64 / (n - 1) as f64;
    let res = 2.0 * std::f64::consts::PI / span;
    let mut out = x.to_vec();
    for &f in freqs {
        let k = (f / omega).round();
        if k >= 1.0 && (f - k * omega).abs() < 2.0 * res {
            continue;
        }
        let (mut c, mut s, mut wsum) = (0.0, 0.0, 0.0);
        for (j, (tj, xj)) in t.iter().zip(x).enumerate() {
            let w = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * j as f64 / n as f64).cos();
            let (sn, cs) = (f * tj).sin_cos();
            c += w * xj * cs;
            s += w * xj * sn;
            wsum += w;
        }
        let (a, b) = (2.0 * c / wsum, 2.0 * s / wsum);
        for (o, tj) in out.iter_mut().zip(t) {
            let (sn, cs) = (f * tj).sin_cos();
            *o -= a * cs + b * sn;
        }
    }
    out
}

/// Total rotation (rad, unsigned) of the tangent of `xy`.
fn tangent_turns(xy: &[(f64, f64)]) -> f64 {
    let mut turn = 0.0;
    let mut prev: Option<f64> = None;
    for w in xy.windows(2) {
        let (dx, dy) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
        if dx == 0.0 && dy == 0.0 {
            continue;
        }
        let a = dy.atan2(dx);
        if let Some(p) = prev {
            let mut d = a - p;
            while d > std::f64::consts::PI {
                d -= 2.0 * std::f64::consts::PI;
            }
            while d < -std::f64::consts::PI {
                d += 2.0 * std::f64::consts::PI;
            }
            turn += d;
        }
        prev = Some(a);
    }
    turn.abs()
}

/// Settings of [`compute`]; [`OrbitOptions::validate`] checks them.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OrbitOptions {
    /// The steady-state computation.
    pub steady: SteadyOptions,
    /// Samples of the record (64 ≤ samples ≤ 4 000 000).
    pub samples: usize,
    /// Record length in steady-state windows (≥ 1): the spectrum's resolution is
    /// 2π/(windows · window length).
    pub windows: f64,
    /// Periods 2π/ω shown in an orbit plot (≥ 1).
    pub plot_periods: usize,
    /// Lines below this fraction of the strongest line are not labelled.
    pub line_threshold: f64,
    /// Largest |m|, |n| of a label `mΩ + nω`.
    pub line_order: i32,
}

impl Default for OrbitOptions {
    fn default() -> Self {
        OrbitOptions {
            steady: SteadyOptions::default(),
            samples: 16384,
            windows: 8.0,
            plot_periods: 4,
            line_threshold: 1e-3,
            line_order: 6,
        }
    }
}

/// Why an orbit could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OrbitError {
    /// An option out of its range (the field named as in [`OrbitOptions`], or `omega_bar`,
    /// `approach_from`).
    #[error(transparent)]
    Invalid(#[from] InvalidOption),
    /// The steady-state computation or the recording failed.
    #[error("orbit at ω̄ = {omega_bar}: {message}")]
    Steady {
        /// ω/ω₁ of the orbit.
        omega_bar: f64,
        /// The runner's message.
        message: String,
    },
}

impl OrbitOptions {
    /// Checks the ranges of the options.
    pub fn validate(&self) -> Result<(), InvalidOption> {
        let bad = |field, reason: String| Err(InvalidOption::new(field, reason));
        if !(64..=4_000_000).contains(&self.samples) {
            return bad(
                "samples",
                format!("must be between 64 and 4000000, got {}", self.samples),
            );
        }
        if !(self.windows.is_finite() && self.windows >= 1.0) {
            return bad(
                "windows",
                format!("must be at least 1, got {}", self.windows),
            );
        }
        if self.plot_periods == 0 {
            return bad("plot_periods", "must be at least 1".into());
        }
        if !(self.line_threshold > 0.0 && self.line_threshold < 1.0) {
            return bad(
                "line_threshold",
                format!("must be in (0, 1), got {}", self.line_threshold),
            );
        }
        if !(1..=20).contains(&self.line_order) {
            return bad(
                "line_order",
                format!("must be between 1 and 20, got {}", self.line_order),
            );
        }
        Ok(())
    }
}

/// An orbit with what is read from it: the study result of [`compute`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OrbitData {
    /// ω/ω₁.
    pub omega_bar: f64,
    /// Periods 2π/ω shown in the orbit plot.
    pub plot_periods: usize,
    /// Samples spanning those periods.
    pub plot_samples: usize,
    /// The steady state and its record.
    pub orbit: Orbit,
    /// Loops per period 2π/ω of journals A and B: the winding about the centre, rounded
    /// ([`Winding::loops`]).
    pub loops: [usize; 2],
    /// The winding of each journal's orbit over the whole record.
    pub winding: [Winding; 2],
    /// The labelled spectral lines.
    pub lines: Vec<Line>,
}

impl OrbitData {
    /// The journal (0 = A, 1 = B) with the larger radial peak-to-peak motion.
    pub fn dominant_journal(&self) -> usize {
        let p = &self.orbit.steady.p2p_m;
        if p[0].hypot(p[1]) >= p[2].hypot(p[3]) {
            0
        } else {
            1
        }
    }
}

/// The end state of the computed point of `direction` nearest to `omega_bar` (so that an orbit
/// started there stays on the sweep's branch).
pub fn state_near(
    points: &[SweepPoint],
    direction: Direction,
    omega_bar: f64,
    omega1: f64,
) -> Option<RunState> {
    points
        .iter()
        .filter(|p| p.direction == direction && !matches!(p.result.outcome, Outcome::Failed(_)))
        .min_by(|a, b| {
            let da = (a.result.omega_rad_s / omega1 - omega_bar).abs();
            let db = (b.result.omega_rad_s / omega1 - omega_bar).abs();
            da.total_cmp(&db)
        })
        .map(|p| p.result.end)
}

/// The orbit at `omega_bar`, from rest or approached by a short up sweep of `steps` points from
/// `approach_from` (ω̄) when given; the sweep's points go to `observer` (stage `orbit
/// approach`), whose [`Flow::Stop`](super::observe::Flow::Stop) ends the approach there: the
/// orbit then starts from the last state reached.
pub fn compute(
    system: &RotorBearingSystem,
    omega_bar: f64,
    approach: Option<(f64, usize)>,
    opts: &OrbitOptions,
    observer: &mut impl Observer<SweepPoint>,
) -> Result<OrbitData, OrbitError> {
    compute_pulsed(system, omega_bar, approach, opts, observer, &mut Quiet)
}

/// [`compute`], with `pulse` called after every accepted step of the approach's points, the
/// orbit's steady state and its record (the approach's points go to `observer`): a stop fails
/// the orbit at once
/// ([`OrbitError::Steady`] with [`super::steady::Failure::Stopped`]'s message), so that a caller can stop
/// within a step what is otherwise one long item. The pulse does not change the orbit of a
/// run it lets finish.
///
/// # Errors
///
/// As [`compute`].
pub fn compute_pulsed(
    system: &RotorBearingSystem,
    omega_bar: f64,
    approach: Option<(f64, usize)>,
    opts: &OrbitOptions,
    observer: &mut impl Observer<SweepPoint>,
    pulse: &mut dyn Pulse,
) -> Result<OrbitData, OrbitError> {
    opts.validate()?;
    let w1 = system.omega1();
    let start = match approach {
        None => RunState::rest(system),
        Some((from, steps)) => {
            positive_number("approach_from", from)?;
            let steps = steps.max(1);
            let grid: Vec<f64> = (0..steps)
                .map(|i| (from + (omega_bar - from) * i as f64 / steps as f64) * w1)
                .collect();
            let mut relay = |p: &PointDone, progress: Progress<'_>| {
                let progress = Progress {
                    stage: "orbit approach",
                    ..progress
                };
                observer.item(&p.point, progress)
            };
            let pts = sweep_direction_pulsed(
                system,
                &grid,
                Start::Continue,
                opts.steady,
                &Resume::rest(system, Direction::Up),
                &mut relay,
                pulse,
            );
            pts.iter()
                .rev()
                .find(|p| !matches!(p.result.outcome, Outcome::Failed(_)))
                .map_or(RunState::rest(system), |p| p.result.end)
        }
    };
    compute_from_pulsed(system, omega_bar, &start, opts, pulse)
}

/// The orbit at `omega_bar` starting from `start` (e.g. a sweep point's end state, to stay on
/// its branch): the steady state, a record of `opts.windows` steady windows, its lines and the
/// loops of both journals per period 2π/ω (the seed paper's count: n loops at ω̄ₖ/n).
pub fn compute_from(
    system: &RotorBearingSystem,
    omega_bar: f64,
    start: &RunState,
    opts: &OrbitOptions,
) -> Result<OrbitData, OrbitError> {
    compute_from_pulsed(system, omega_bar, start, opts, &mut Quiet)
}

/// [`compute_from`] with a pulse (see [`compute_pulsed`]).
fn compute_from_pulsed(
    system: &RotorBearingSystem,
    omega_bar: f64,
    start: &RunState,
    opts: &OrbitOptions,
    pulse: &mut dyn Pulse,
) -> Result<OrbitData, OrbitError> {
    opts.validate()?;
    positive_number("omega_bar", omega_bar)?;
    let w1 = system.omega1();
    let omega = omega_bar * w1;
    let tw = window_length(
        system.spin(),
        omega,
        system.unbalance_active(),
        &opts.steady,
    );
    let orbit = record_orbit(
        system,
        omega,
        start,
        opts.steady,
        Some(opts.windows * tw),
        opts.samples,
        pulse,
    )
    .map_err(|message| OrbitError::Steady { omega_bar, message })?;
    let period = 2.0 * std::f64::consts::PI / omega;
    let periods = orbit.q.len() as f64 * orbit.dt / period;
    // the unbalance's own tones Ω, 2Ω, 3Ω carry the orbit's centre around at the spin; the loops
    // per period 2π/ω are counted about the centre without them
    let spin_tones: Vec<f64> = if system.unbalance_active() && system.spin() > 0.0 {
        (1..=3).map(|m| m as f64 * system.spin()).collect()
    } else {
        Vec::new()
    };
    let journal = |j: usize| {
        let x: Vec<f64> = orbit.q.iter().map(|q| q[2 * j]).collect();
        let y: Vec<f64> = orbit.q.iter().map(|q| q[2 * j + 1]).collect();
        let (x, y) = (
            without_tones(&orbit.t, &x, &spin_tones, omega),
            without_tones(&orbit.t, &y, &spin_tones, omega),
        );
        winding(&x.into_iter().zip(y).collect::<Vec<_>>(), periods)
    };
    let winding = [journal(0), journal(1)];
    let lines = labelled_lines(
        &orbit,
        system.spin(),
        omega,
        opts.line_threshold,
        opts.line_order,
    );
    let plot_samples = ((opts.plot_periods as f64 * period / orbit.dt).round() as usize + 1)
        .clamp(3, orbit.q.len());
    Ok(OrbitData {
        omega_bar,
        plot_periods: opts.plot_periods,
        plot_samples,
        loops: [winding[0].loops(), winding[1].loops()],
        winding,
        lines,
        orbit,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_read_naturally() {
        assert_eq!(combination_label(0, 1), "ω");
        assert_eq!(combination_label(1, 0), "Ω");
        assert_eq!(combination_label(0, 2), "2ω");
        assert_eq!(combination_label(-1, 1), "ω − Ω");
        assert_eq!(combination_label(2, 3), "3ω + 2Ω");
        assert_eq!(combination_label(1, -1), "−ω + Ω");
    }

    #[test]
    fn loop_count_of_epicycles() {
        // r(t) = e^{it} + 0.4 e^{i3t} over one period winds... a circle winds once
        let circle: Vec<(f64, f64)> = (0..=400)
            .map(|i| {
                let t = i as f64 / 400.0 * 2.0 * std::f64::consts::PI;
                (t.cos(), t.sin())
            })
            .collect();
        assert_eq!(loops(&circle), 1);
        let three: Vec<(f64, f64)> = (0..=1200)
            .map(|i| {
                let t = i as f64 / 1200.0 * 2.0 * std::f64::consts::PI;
                (3.0 * t).sin_cos()
            })
            .map(|(s, c)| (c, s))
            .collect();
        assert_eq!(loops(&three), 3);
    }

    /// Epicycles `e^{iωt} + b·e^{i2ωt}` over 10 periods: with |b| > 1 the orbit winds twice
    /// about its centre; with ½ < |b| < 1 it winds once but its tangent turns twice (an inner
    /// loop that does not enclose the centre); a figure eight winds 0 times, passing through its
    /// centre, and is counted by the tangent (0 turns).
    #[test]
    fn winding_about_the_centre_counts_only_loops_around_it() {
        let curve = |b: f64| -> Vec<(f64, f64)> {
            (0..20000)
                .map(|i| {
                    let t = i as f64 / 2000.0 * 2.0 * std::f64::consts::PI;
                    (t.cos() + b * (2.0 * t).cos(), t.sin() + b * (2.0 * t).sin())
                })
                .collect()
        };
        let w = winding(&curve(1.6), 10.0);
        assert!((w.per_period - 2.0).abs() < 1e-3, "{w:?}");
        assert!(w.about_centre() && w.loops() == 2);
        let w = winding(&curve(0.7), 10.0);
        assert!((w.per_period - 1.0).abs() < 1e-3, "{w:?}");
        assert!((w.tangent_per_period - 2.0).abs() < 1e-3, "{w:?}");
        assert_eq!(w.loops(), 1);
        let eight: Vec<(f64, f64)> = (0..20000)
            .map(|i| {
                let t = i as f64 / 2000.0 * 2.0 * std::f64::consts::PI;
                (t.sin(), (2.0 * t).sin())
            })
            .collect();
        let w = winding(&eight, 10.0);
        assert!(w.clearance < 0.01 && !w.about_centre(), "{w:?}");
        assert_eq!(w.loops(), 0);
        // backward whirl winds negatively
        let back: Vec<(f64, f64)> = curve(0.0).into_iter().map(|(x, y)| (x, -y)).collect();
        assert!((winding(&back, 10.0).per_period + 1.0).abs() < 1e-3);
    }
}
