//! Steady time histories (orbits) at one support frequency, their spectra, and the labelling
//! of spectral lines as combination frequencies `mΩ + nω`.

use super::steady::{Outcome, RunState, SteadyOptions, SteadyResult, SteadyStateRunner};
use crate::model::system::RotorBearingSystem;
use crate::numerics::small::Vec5;
use crate::numerics::spectrum::{amplitude_spectrum, peaks};

/// A recorded steady time history.
#[derive(Debug, Clone, PartialEq)]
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
/// computation or the recording failed.
pub fn record_orbit(
    system: &RotorBearingSystem,
    omega: f64,
    start: &RunState,
    opts: SteadyOptions,
    duration: Option<f64>,
    samples: usize,
) -> Result<Orbit, String> {
    assert!(samples >= 2, "an orbit needs at least two samples");
    let mut runner = SteadyStateRunner::new(system, opts);
    let steady = runner.run(omega, start);
    if let Outcome::Failed(m) = &steady.outcome {
        return Err(format!("{m}"));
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
    runner.integrate_observed(&mut t, &mut y, duration, |step| {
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
    })?;
    Ok(Orbit {
        steady,
        dt,
        t: times,
        q,
    })
}

/// A spectral line with its best combination-frequency label.
#[derive(Debug, Clone, PartialEq)]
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
    (turn.abs() / (2.0 * std::f64::consts::PI)).round() as usize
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
}
