//! Poincaré sections of the steady motion: the state `[q, q̇]` strobed once per period of one
//! excitation (`2π/ω` of the support vibration, or `2π/Ω` of the spin), after the transient,
//! and what the set of strobed points looks like.
//!
//! A periodic motion whose period is `n` strobe periods leaves `n` points; a motion on a 2-torus
//! (two incommensurate frequencies, such as the joint excitation at an irrational `ω/Ω`) a
//! closed curve; a chaotic motion a cloud with a fractal structure. The shape is read from the
//! points alone ([`SectionShape`]): the number of distinct points at a tolerance, then the
//! correlation dimension `D₂` of Grassberger & Procaccia (Physica D 9, 1983, 189–208), the slope
//! of `log C(r)` against `log r` where `C(r)` is the share of pairs of points closer than `r`:
//! about 1 on a smooth curve, non-integer above 1 on a strange attractor (1.21 for the Hénon
//! map). The dimension of a few hundred points is an estimate (±0.1 on a curve); a cloud is
//! *consistent with* chaos, which the sign of the largest Lyapunov exponent decides.
//!
//! Over the span of the points, every ball's contact is followed as well
//! ([`super::contact::ContactAccumulator`], at [`ContactSampling`]'s samples per strobe
//! period): the smallest and largest ball loads, the unloaded share, the openings per strobe
//! period and the re-contact speeds of the motion the section samples, whatever its kind.
//!
//! Distances are measured on the state scaled to lengths: displacements in m, velocities
//! divided by the strobe's angular frequency, all divided by the largest peak-to-peak
//! displacement of the motion.

use super::contact::{split_state, ContactAccumulator, ContactMetrics, ContactSampling};
use super::observe::{Pulse, Quiet};
use super::options::{positive_number, InvalidOption};
use super::steady::{Failure, Outcome, RunState, SteadyOptions, SteadyResult, SteadyStateRunner};
use crate::model::system::RotorBearingSystem;
use std::f64::consts::PI;

/// Which excitation's period the section is strobed at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Strobe {
    /// Every period `2π/ω` of the support vibration.
    Support,
    /// Every revolution `2π/Ω` of the rotor (the unbalance's period).
    Spin,
}

impl Strobe {
    /// The name used in the files (`support`, `spin`).
    pub fn as_str(self) -> &'static str {
        match self {
            Strobe::Support => "support",
            Strobe::Spin => "spin",
        }
    }
}

/// Settings of [`section`]; [`PoincareOptions::validate`] checks them.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PoincareOptions {
    /// The steady-state computation that ends the transient (its outcome is reported; a point
    /// that is not steady is strobed all the same).
    pub steady: SteadyOptions,
    /// The excitation whose period is strobed.
    pub strobe: Strobe,
    /// Points of the section (16 ≤ points ≤ 100 000).
    pub points: usize,
    /// Strobe periods integrated and discarded after the steady-state computation, before the
    /// first point (≤ 100 000).
    pub discard: usize,
    /// Two points closer than this share of the motion's size are the same point (in (0, 0.1)).
    pub tolerance: f64,
}

impl Default for PoincareOptions {
    fn default() -> Self {
        PoincareOptions {
            steady: SteadyOptions::default(),
            strobe: Strobe::Support,
            points: 400,
            discard: 50,
            tolerance: 1e-3,
        }
    }
}

impl PoincareOptions {
    /// Checks the ranges of the options (the field named as in this struct).
    pub fn validate(&self) -> Result<(), InvalidOption> {
        self.steady.validate()?;
        if !(16..=100_000).contains(&self.points) {
            return Err(InvalidOption::new(
                "points",
                format!("must be between 16 and 100000, got {}", self.points),
            ));
        }
        if self.discard > 100_000 {
            return Err(InvalidOption::new(
                "discard",
                format!("must be at most 100000, got {}", self.discard),
            ));
        }
        if !(self.tolerance > 0.0 && self.tolerance < 0.1) {
            return Err(InvalidOption::new(
                "tolerance",
                format!("must be in (0, 0.1), got {}", self.tolerance),
            ));
        }
        Ok(())
    }

    /// [`PoincareOptions::validate`], and `omega_bar` (ω/ω₁ of the section) a positive number.
    pub fn validate_at(&self, omega_bar: f64) -> Result<(), InvalidOption> {
        self.validate()?;
        positive_number("omega_bar", omega_bar)
    }
}

/// What the set of section points looks like.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum SectionKind {
    /// A few distinct points (at most [`MAX_PERIODIC_POINTS`]): a periodic motion of that many
    /// strobe periods.
    Periodic,
    /// A closed curve (`D₂` within 0.25 of 1): a motion on a 2-torus.
    Curve,
    /// A cloud (`D₂` above 1.25): a strange attractor or a torus of three frequencies; the
    /// Lyapunov exponents decide.
    Cloud,
    /// Neither clearly (too few distinct points for a dimension, or `D₂` below 0.75).
    Unresolved,
}

impl SectionKind {
    /// The name used in the files.
    pub fn as_str(self) -> &'static str {
        match self {
            SectionKind::Periodic => "periodic",
            SectionKind::Curve => "curve",
            SectionKind::Cloud => "cloud",
            SectionKind::Unresolved => "unresolved",
        }
    }
}

/// Most distinct points of a section read as a periodic motion.
pub const MAX_PERIODIC_POINTS: usize = 12;

/// The shape of a set of section points.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SectionShape {
    /// What it looks like.
    pub kind: SectionKind,
    /// Distinct points at the tolerance (counted up to `MAX_PERIODIC_POINTS + 1`).
    pub distinct: usize,
    /// The correlation dimension `D₂` (none for a periodic section or too few points).
    pub dimension: Option<f64>,
}

/// A Poincaré section.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PoincareSection {
    /// ω/ω₁ of the support vibration.
    pub omega_bar: f64,
    /// The excitation strobed.
    pub strobe: Strobe,
    /// The strobe period (s).
    pub period_s: f64,
    /// The steady-state computation that ended the transient.
    pub steady: SteadyResult,
    /// Times of the points (s).
    pub t: Vec<f64>,
    /// The states `[q, q̇]` at those times (m, m/s).
    pub states: Vec<[f64; 10]>,
    /// The length the points are measured in: the size of the motion, its largest
    /// peak-to-peak displacement (m).
    pub scale_m: f64,
    /// What the set looks like.
    pub shape: SectionShape,
    /// The balls' contact over the span of the points, bearings A and B, openings counted per
    /// strobe period (`None` for linear supports).
    pub contact: Option<[ContactMetrics; 2]>,
}

/// Why a section could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PoincareError {
    /// An option out of its range, or `omega_bar`.
    #[error(transparent)]
    Invalid(#[from] InvalidOption),
    /// The strobed excitation is off (a spin strobe at zero spin).
    #[error("a section strobed at the spin needs a nonzero spin")]
    NoSpin,
    /// The integration failed (the message says how).
    #[error("section at ω̄ = {omega_bar}: {message}")]
    Failed {
        /// ω/ω₁.
        omega_bar: f64,
        /// The runner's message.
        message: String,
    },
}

/// The section at `omega_bar` from `start` (see [`section_pulsed`]).
///
/// # Errors
///
/// As [`section_pulsed`].
pub fn section(
    system: &RotorBearingSystem,
    omega_bar: f64,
    start: &RunState,
    opts: &PoincareOptions,
) -> Result<PoincareSection, PoincareError> {
    section_pulsed(system, omega_bar, start, opts, &mut Quiet)
}

/// The section at `omega_bar` from `start`: the steady-state computation (the transient), then
/// `opts.discard` strobe periods, then `opts.points` points one strobe period apart, each on
/// DOP853's dense output at `t = k·T` (a constant phase of the strobed excitation). `pulse` is
/// called after every accepted step (a stop fails the section).
///
/// # Errors
///
/// [`PoincareError::Invalid`] for an option out of range, [`PoincareError::NoSpin`],
/// [`PoincareError::Failed`] when the integration fails (a displacement beyond the bound, a
/// non-finite state, a stop).
pub fn section_pulsed(
    system: &RotorBearingSystem,
    omega_bar: f64,
    start: &RunState,
    opts: &PoincareOptions,
    pulse: &mut dyn Pulse,
) -> Result<PoincareSection, PoincareError> {
    opts.validate_at(omega_bar)?;
    let omega = omega_bar * system.omega1();
    let strobe_w = match opts.strobe {
        Strobe::Support => omega,
        Strobe::Spin if system.spin() > 0.0 => system.spin(),
        Strobe::Spin => return Err(PoincareError::NoSpin),
    };
    let period = 2.0 * PI / strobe_w;
    let fail = |message: String| PoincareError::Failed { omega_bar, message };
    let mut runner = SteadyStateRunner::new(system, opts.steady);
    let steady = runner.run_pulsed(omega, start, pulse);
    if let Outcome::Failed(m) = &steady.outcome {
        return Err(fail(m.to_string()));
    }
    let mut contact = ContactAccumulator::new(system, system.spin());
    let (t, states) = strobe(&mut runner, &steady, period, opts, contact.as_mut(), pulse)
        .map_err(|e| fail(e.to_string()))?;
    let scale = motion_scale(&steady, &states);
    let shape = shape_of(&states, strobe_w, scale, opts.tolerance);
    Ok(PoincareSection {
        omega_bar,
        strobe: opts.strobe,
        period_s: period,
        steady,
        t,
        states,
        scale_m: scale,
        shape,
        contact: contact.map(|c| c.finish(period)),
    })
}

/// Integrates on from the end of `steady`: `opts.discard` periods, then `opts.points` states at
/// the multiples of `period`; between the first and the last point, `contact` takes the state
/// at [`ContactSampling`]'s default samples per period.
fn strobe(
    runner: &mut SteadyStateRunner,
    steady: &SteadyResult,
    period: f64,
    opts: &PoincareOptions,
    mut contact: Option<&mut ContactAccumulator<'_>>,
    pulse: &mut dyn Pulse,
) -> Result<(Vec<f64>, Vec<[f64; 10]>), Failure> {
    let mut t = steady.end.t;
    let mut y = steady.end.y;
    let first = ((t / period).floor() + 1.0 + opts.discard as f64) * period;
    let n = opts.points;
    let last = first + (n - 1) as f64 * period;
    let mut times = Vec::with_capacity(n);
    let mut states = Vec::with_capacity(n);
    let mut buf = [0.0; 10];
    let per = ContactSampling::default().samples_per_period;
    let dt = period / per as f64;
    let contact_samples = (n - 1) * per + 1;
    let mut next_contact = 0usize;
    let mut cbuf = [0.0; 10];
    // a whisker past the last point, so that it falls inside the last step
    let duration = last - t + 1e-9 * period;
    runner.integrate_observed(
        &mut t,
        &mut y,
        duration,
        |step| {
            if let Some(acc) = contact.as_deref_mut() {
                while next_contact < contact_samples {
                    let ts = first + next_contact as f64 * dt;
                    if ts > step.t() {
                        break;
                    }
                    step.eval(ts, &mut cbuf);
                    let (q, v) = split_state(&cbuf);
                    acc.sample(ts, &q, &v);
                    next_contact += 1;
                }
            }
            while times.len() < n {
                let ts = first + times.len() as f64 * period;
                if ts > step.t() {
                    break;
                }
                step.eval(ts, &mut buf);
                times.push(ts);
                states.push(buf);
            }
        },
        pulse,
    )?;
    Ok((times, states))
}

/// The size of the motion (m): the largest peak-to-peak displacement of the steady-state
/// computation's last window, or of the points if larger (a section's own spread is no
/// measure: the points of a periodic motion coincide); 1 m for a motion at rest.
fn motion_scale(steady: &SteadyResult, states: &[[f64; 10]]) -> f64 {
    let mut lo = [f64::INFINITY; 5];
    let mut hi = [f64::NEG_INFINITY; 5];
    for s in states {
        for i in 0..5 {
            lo[i] = lo[i].min(s[i]);
            hi[i] = hi[i].max(s[i]);
        }
    }
    let spread = (0..5).map(|i| hi[i] - lo[i]).fold(0.0, f64::max);
    let window = steady.p2p_m.iter().copied().fold(0.0, f64::max);
    let p2p = spread.max(window);
    if p2p > 0.0 {
        p2p
    } else {
        1.0
    }
}

/// The points as lengths in units of `scale`: displacements, velocities over `strobe_w`.
fn scaled(states: &[[f64; 10]], strobe_w: f64, scale: f64) -> Vec<[f64; 10]> {
    states
        .iter()
        .map(|s| std::array::from_fn(|i| if i < 5 { s[i] } else { s[i] / strobe_w } / scale))
        .collect()
}

/// The shape of the section `states` strobed at angular frequency `strobe_w`, lengths in
/// units of `scale`, two points closer than `tolerance` the same.
pub fn shape_of(states: &[[f64; 10]], strobe_w: f64, scale: f64, tolerance: f64) -> SectionShape {
    let points = scaled(states, strobe_w, scale);
    let distinct = distinct_points(&points, tolerance, MAX_PERIODIC_POINTS + 1);
    if distinct <= MAX_PERIODIC_POINTS {
        return SectionShape {
            kind: SectionKind::Periodic,
            distinct,
            dimension: None,
        };
    }
    let dimension = correlation_dimension(&points);
    let kind = match dimension {
        Some(d) if (d - 1.0).abs() <= 0.25 => SectionKind::Curve,
        Some(d) if d > 1.25 => SectionKind::Cloud,
        _ => SectionKind::Unresolved,
    };
    SectionShape {
        kind,
        distinct,
        dimension,
    }
}

/// Euclidean distance of two points.
fn distance<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Distinct points of `points` at `tolerance` (greedy: a point joins the first
/// representative within `tolerance`), counted up to `cap`.
pub fn distinct_points<const N: usize>(points: &[[f64; N]], tolerance: f64, cap: usize) -> usize {
    let mut reps: Vec<&[f64; N]> = Vec::new();
    for p in points {
        if !reps.iter().any(|r| distance(r, p) <= tolerance) {
            reps.push(p);
            if reps.len() >= cap {
                break;
            }
        }
    }
    reps.len()
}

/// The correlation dimension `D₂` of `points` (Grassberger & Procaccia 1983): the least-squares
/// slope of `log C(r)` against `log r` over the radii where the share of close pairs `C(r)`
/// lies between `max(20/pairs, 8/n)` and 0.2, on 12 log-spaced radii: above the statistical
/// floor, and above the radius of a few nearest neighbours, below which the points of a
/// quasi-periodic section (an irrational rotation, whose gaps take two or three lengths only)
/// give a staircase, not a power law. `None` with fewer than 64 points or fewer than 4 radii in
/// that band.
pub fn correlation_dimension<const N: usize>(points: &[[f64; N]]) -> Option<f64> {
    let n = points.len();
    if n < 64 {
        return None;
    }
    let mut d: Vec<f64> = Vec::with_capacity(n * (n - 1) / 2);
    for i in 0..n {
        for j in i + 1..n {
            d.push(distance(&points[i], &points[j]));
        }
    }
    d.sort_by(f64::total_cmp);
    let pairs = d.len() as f64;
    let share = |r: f64| d.partition_point(|x| *x < r) as f64 / pairs;
    let lo_share = (20.0 / pairs).max(8.0 / n as f64);
    let hi_share = 0.2;
    // the radii at the ends of the band, from the sorted distances
    let r_lo = d[((lo_share * pairs) as usize).min(d.len() - 1)];
    let r_hi = d[((hi_share * pairs) as usize).min(d.len() - 1)];
    if !(r_lo > 0.0 && r_hi > r_lo) {
        return None;
    }
    let (mut sx, mut sy, mut sxx, mut sxy, mut m) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..12 {
        let r = r_lo * (r_hi / r_lo).powf(k as f64 / 11.0);
        let c = share(r);
        if c <= 0.0 {
            continue;
        }
        let (x, y) = (r.ln(), c.ln());
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        m += 1.0;
    }
    if m < 4.0 {
        return None;
    }
    Some((m * sxy - sx * sy) / (m * sxx - sx * sx))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points of the Hénon map x' = 1 − a x² + y, y' = b x (a = 1.4, b = 0.3) after a transient.
    fn henon(n: usize) -> Vec<[f64; 2]> {
        let (mut x, mut y) = (0.1, 0.1);
        let mut out = Vec::with_capacity(n);
        for k in 0..n + 100 {
            let xn = 1.0 - 1.4 * x * x + y;
            y = 0.3 * x;
            x = xn;
            if k >= 100 {
                out.push([x, y]);
            }
        }
        out
    }

    #[test]
    fn a_circle_has_dimension_one_and_the_henon_attractor_about_1_2() {
        // an irrational rotation fills the circle as a torus's section does
        let circle: Vec<[f64; 2]> = (0..800)
            .map(|k| {
                let a = 2.0 * PI * (k as f64 * (5f64.sqrt() - 1.0) / 2.0).fract();
                [a.cos(), a.sin()]
            })
            .collect();
        let d = correlation_dimension(&circle).unwrap();
        assert!((d - 1.0).abs() < 0.1, "circle: D₂ = {d}");
        // Grassberger & Procaccia (1983): D₂ = 1.21 ± 0.01 for the Hénon attractor
        let d = correlation_dimension(&henon(2000)).unwrap();
        assert!((d - 1.21).abs() < 0.1, "Hénon: D₂ = {d}");
        // a filled square: 2
        let square: Vec<[f64; 2]> = (0..1500)
            .map(|k| {
                let k = k as f64;
                [(k * 0.754_877_666).fract(), (k * 0.569_840_29).fract()]
            })
            .collect();
        let d2 = correlation_dimension(&square).unwrap();
        assert!((d2 - 2.0).abs() < 0.2, "square: D₂ = {d2}");
        println!("D₂: Hénon {d:.3}, square {d2:.3}");
    }

    #[test]
    fn repeated_points_are_counted_once_within_the_tolerance() {
        let pts: Vec<[f64; 2]> = (0..300)
            .map(|k| {
                let j = (k % 3) as f64;
                [j + 1e-9 * k as f64, -j]
            })
            .collect();
        assert_eq!(distinct_points(&pts, 1e-3, 13), 3);
        assert_eq!(
            distinct_points(&pts, 1e-12, 13),
            13,
            "the cap bounds the count"
        );
    }
}
