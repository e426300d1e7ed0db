//! Contact loss and re-contact of the balls over a steady motion: per bearing, the smallest and
//! largest ball load, the largest Hertz contact pressure, the share of time × balls without
//! contact, the contact openings per period and the approach speed at re-contact (the impact
//! severity).
//!
//! # Method
//! The motion is given as samples `(t, q, q̇)` of one or more trajectories, each covering a
//! whole number of periods. At every sample the contact of every ball (signed deflection `δ`,
//! its rate `δ̇`, contact angle α) is evaluated by the force law's own kinematics
//! ([`PreloadedPair::for_each_ball_contact`]; with a rotating cage the azimuths turn with it).
//! Between two samples `t₀ < t₁` each ball's `δ(t)` is the cubic Hermite interpolant of `δ` and
//! `δ̇` at both ends (error `O(h⁴)` in δ, `O(h³)` in δ̇ for a step `h`), and on it:
//! - the extremes of δ are those at the ends and at the cubic's critical points in `(t₀, t₁)`;
//!   the loads are `Q = Kn δ^{3/2}` of them (0 where `δ ≤ 0`);
//! - the instants where δ crosses 0 are found by bisection on the cubic's monotone pieces: a
//!   crossing downwards is an *opening*, upwards a *re-contact*, whose approach speed is the
//!   interpolant's slope there; the time with `δ ≤ 0` is summed between the crossings;
//! - the Hertz maximum pressure `p_max = 3Q / (2π a b)` (the larger of the inner and outer
//!   contacts, [`BallBearing::max_contact_pressure_pa`]) is evaluated at every maximum of a
//!   ball's deflection (interior maxima of the interpolants and the largest sample), at the
//!   contact angle interpolated linearly there. At a fixed contact angle the pressure grows
//!   with the load, so its maximum over time sits at a load maximum up to the drift of the
//!   pressure per unit load with α (about 0.1 % per degree for the paper's bearing), of second
//!   order in the contact angle's change over the maximum.
//!
//! # Periods
//! Openings are counted per period of the support vibration, `2π/ω`, for time-domain points,
//! orbits and periodic harmonic-balance solutions (per the series' fundamental period `2π/w`),
//! and per revolution `2π/Ω` for a quasi-periodic torus (whose samples are lines of the flow
//! over one revolution each, started at equally spaced phases of the support vibration: by the
//! uniform flow on the torus their average is the average over the torus).
//!
//! # Sampling and accuracy
//! With `N` samples per period the loads converge as `O(N⁻⁴)`, the crossing instants (so the
//! unloaded share) as `O(N⁻⁴)` and the re-contact speed as `O(N⁻³)`; the number of openings is
//! exact once every contact episode spans a few samples. [`ContactSampling::default`] takes 256
//! samples per period (and 64 torus lines); the engine's tests check, by halving the step, that
//! the loads and pressures then agree to 1e-6 relative and the share and re-contact speed to
//! 1e-3 relative on the paper's case in and out of contact loss.
//!
//! A motion where every ball stays loaded has `unloaded_share = 0`, `openings_per_period = 0`
//! and `max_recontact_speed_m_s = 0` exactly (no crossing is ever found).
//!
//! # References
//! - T. A. Harris, M. N. Kotzalas, *Rolling Bearing Analysis*, 5th ed., CRC 2007, ch. 6 (Hertz
//!   contact stresses of ball bearings).
//! - K. L. Johnson, *Contact Mechanics*, Cambridge University Press 1985, §4.2.

use crate::analysis::steady::{Failure, RunState, SteadyOptions, SteadyResult, SteadyStateRunner};
use crate::analysis::torus::TorusPoint;
use crate::model::bearing::BallBearing;
use crate::model::hertz::hertz_load;
use crate::model::pair::{BallContact, PreloadedPair};
use crate::model::system::{RotorBearingSystem, Support};
use crate::numerics::hbm::aft::{cos_index, sin_index};
use crate::numerics::linalg::Vec5;
use crate::numerics::qphbm::lattice::{cos_index as qp_cos, sin_index as qp_sin};
use crate::numerics::qphbm::{HarmonicSet, Truncation};
use std::f64::consts::PI;

/// The contact figures of one bearing over a steady motion (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ContactMetrics {
    /// Smallest normal load of any ball over the motion (N); 0 if a ball unloads.
    pub min_ball_load_n: f64,
    /// Largest normal load of any ball over the motion (N).
    pub max_ball_load_n: f64,
    /// Largest Hertz maximum contact pressure, inner or outer race (Pa).
    pub max_contact_pressure_pa: f64,
    /// Share of (time × balls) without contact, in `[0, 1]`.
    pub unloaded_share: f64,
    /// Ball contact openings per period (see the module documentation for which period).
    pub openings_per_period: f64,
    /// Largest approach speed `dδ/dt` of a contact at the instant it closes again (m/s); 0
    /// when no contact closes.
    pub max_recontact_speed_m_s: f64,
}

/// How finely a steady motion is sampled for its contact figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ContactSampling {
    /// Samples per period (of the support vibration, of a harmonic-balance series, or per
    /// revolution along a torus line).
    pub samples_per_period: usize,
    /// Lines of the flow on a torus, at equally spaced phases of the support vibration.
    pub torus_lines: usize,
}

impl Default for ContactSampling {
    /// 256 samples per period, 64 torus lines (see the module documentation).
    fn default() -> Self {
        ContactSampling {
            samples_per_period: 256,
            torus_lines: 64,
        }
    }
}

impl ContactSampling {
    /// The same sampling with half the step (twice the samples and lines).
    pub fn refined(self) -> Self {
        ContactSampling {
            samples_per_period: 2 * self.samples_per_period,
            torus_lines: 2 * self.torus_lines,
        }
    }
}

/// One ball at the previous sample.
#[derive(Debug, Clone, Copy, Default)]
struct BallSample {
    delta: f64,
    rate: f64,
    alpha: f64,
}

/// The running figures of one bearing.
#[derive(Debug, Clone, Copy)]
struct BearingStats {
    min_delta: f64,
    max_delta: f64,
    alpha_at_max: f64,
    max_pressure_pa: f64,
    open_time_s: f64,
    openings: usize,
    max_recontact_m_s: f64,
}

impl BearingStats {
    fn new() -> Self {
        BearingStats {
            min_delta: f64::INFINITY,
            max_delta: f64::NEG_INFINITY,
            alpha_at_max: 0.0,
            max_pressure_pa: 0.0,
            open_time_s: 0.0,
            openings: 0,
            max_recontact_m_s: 0.0,
        }
    }

    fn extreme(&mut self, delta: f64, alpha: f64) {
        self.min_delta = self.min_delta.min(delta);
        if delta > self.max_delta {
            self.max_delta = delta;
            self.alpha_at_max = alpha;
        }
    }
}

/// Collects the contact figures of a sampled steady motion, one sample at a time.
///
/// Feed the samples of each trajectory in increasing time with [`ContactAccumulator::sample`],
/// separate trajectories with [`ContactAccumulator::break_trajectory`], and read the figures
/// with [`ContactAccumulator::finish`]. Allocates only when built.
#[derive(Debug, Clone)]
pub struct ContactAccumulator<'a> {
    pair: &'a PreloadedPair,
    spin: f64,
    cage_rate: f64,
    prev: Vec<BallSample>,
    cur: Vec<BallSample>,
    t_prev: Option<f64>,
    time_s: f64,
    stats: [BearingStats; 2],
}

impl<'a> ContactAccumulator<'a> {
    /// An accumulator for `system` at spin `spin_rad_s` (rad/s, which turns a rotating cage);
    /// `None` for linear supports (no balls).
    pub fn new(system: &'a RotorBearingSystem, spin_rad_s: f64) -> Option<Self> {
        let Support::Ball(pair) = system.support() else {
            return None;
        };
        let n = 2 * pair.bearing().ball_count();
        Some(ContactAccumulator {
            pair,
            spin: spin_rad_s,
            cage_rate: pair.cage_rate(spin_rad_s),
            prev: vec![BallSample::default(); n],
            cur: vec![BallSample::default(); n],
            t_prev: None,
            time_s: 0.0,
            stats: [BearingStats::new(); 2],
        })
    }

    /// The next sample `(t, q, q̇)` (s, m, m/s) of the current trajectory (`t` increasing).
    pub fn sample(&mut self, t: f64, q: &Vec5, v: &Vec5) {
        let n = self.pair.bearing().ball_count();
        let cage = self.pair.cage_angle(self.spin, t);
        let cur = &mut self.cur;
        let stats = &mut self.stats;
        self.pair
            .for_each_ball_contact(q, v, cage, self.cage_rate, |side, j, c: &BallContact| {
                cur[side * n + j] = BallSample {
                    delta: c.deflection_m,
                    rate: c.deflection_rate_m_s,
                    alpha: c.contact_angle_rad,
                };
                stats[side].extreme(c.deflection_m, c.contact_angle_rad);
            });
        if let Some(t0) = self.t_prev {
            let h = t - t0;
            assert!(
                h > 0.0,
                "contact samples must increase in time ({t0} then {t})"
            );
            self.time_s += h;
            let bearing = self.pair.bearing();
            for (k, (p0, p1)) in self.prev.iter().zip(self.cur.iter()).enumerate() {
                interval(bearing, h, p0, p1, &mut self.stats[k / n]);
            }
        }
        std::mem::swap(&mut self.prev, &mut self.cur);
        self.t_prev = Some(t);
    }

    /// Ends the current trajectory: the next sample starts a new one (no interval between).
    pub fn break_trajectory(&mut self) {
        self.t_prev = None;
    }

    /// The figures of bearings A and B, with openings counted per `period_s` (s) of the
    /// sampled time. Panics if no interval was sampled.
    pub fn finish(&self, period_s: f64) -> [ContactMetrics; 2] {
        assert!(self.time_s > 0.0, "no sampled interval");
        let bearing = self.pair.bearing();
        let kn = bearing.kn();
        let balls = bearing.ball_count() as f64;
        let periods = self.time_s / period_s;
        self.stats.map(|s| {
            let max_load = hertz_load(kn, s.max_delta);
            ContactMetrics {
                min_ball_load_n: hertz_load(kn, s.min_delta),
                max_ball_load_n: max_load,
                max_contact_pressure_pa: s
                    .max_pressure_pa
                    .max(bearing.max_contact_pressure_pa(s.alpha_at_max, max_load)),
                unloaded_share: s.open_time_s / (balls * self.time_s),
                openings_per_period: s.openings as f64 / periods,
                max_recontact_speed_m_s: s.max_recontact_m_s,
            }
        })
    }
}

/// The cubic Hermite interpolant `p(s) = c0 + c1 s + c2 s² + c3 s³`, `s ∈ [0, 1]`, of the
/// values `d0`, `d1` and the slopes `m0`, `m1` (per unit `s`) at its ends.
#[derive(Debug, Clone, Copy)]
struct Hermite([f64; 4]);

impl Hermite {
    fn new(d0: f64, m0: f64, d1: f64, m1: f64) -> Self {
        Hermite([
            d0,
            m0,
            3.0 * (d1 - d0) - 2.0 * m0 - m1,
            2.0 * (d0 - d1) + m0 + m1,
        ])
    }
    fn value(&self, s: f64) -> f64 {
        let c = &self.0;
        c[0] + s * (c[1] + s * (c[2] + s * c[3]))
    }
    fn slope(&self, s: f64) -> f64 {
        let c = &self.0;
        c[1] + s * (2.0 * c[2] + s * 3.0 * c[3])
    }
    fn curvature(&self, s: f64) -> f64 {
        2.0 * self.0[2] + 6.0 * s * self.0[3]
    }
    /// The critical points in `(0, 1)`, sorted (at most two; NaN-padded), and their count.
    fn critical_points(&self) -> ([f64; 2], usize) {
        let (a, b, c) = (3.0 * self.0[3], 2.0 * self.0[2], self.0[1]);
        let mut roots = [f64::NAN; 2];
        let mut n = 0;
        let scale = a.abs().max(b.abs()).max(c.abs());
        if scale == 0.0 {
            return (roots, 0);
        }
        let mut push = |s: f64| {
            if s > 0.0 && s < 1.0 {
                roots[n] = s;
                n += 1;
            }
        };
        if a.abs() <= 1e-12 * scale {
            if b != 0.0 {
                push(-c / b);
            }
        } else {
            let disc = b * b - 4.0 * a * c;
            if disc >= 0.0 {
                // the stable form of the two roots
                let q = -0.5 * (b + b.signum() * disc.sqrt());
                let (r1, r2) = if q != 0.0 { (q / a, c / q) } else { (0.0, 0.0) };
                let (lo, hi) = if r1 <= r2 { (r1, r2) } else { (r2, r1) };
                push(lo);
                if hi != lo {
                    push(hi);
                }
            }
        }
        (roots, n)
    }
    /// The root of `p` in `[lo, hi]`, where `p` is monotone and changes sign (bisection to
    /// round-off).
    fn root(&self, mut lo: f64, mut hi: f64) -> f64 {
        let open_lo = self.value(lo) <= 0.0;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if (self.value(mid) <= 0.0) == open_lo {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

/// One ball over one sample interval of length `h` (s): extremes, maxima's pressures,
/// crossings and the time without contact.
fn interval(
    bearing: &BallBearing,
    h: f64,
    p0: &BallSample,
    p1: &BallSample,
    st: &mut BearingStats,
) {
    let cubic = Hermite::new(p0.delta, h * p0.rate, p1.delta, h * p1.rate);
    let (crit, nc) = cubic.critical_points();
    let mut knots = [0.0, 1.0, 1.0, 1.0];
    knots[1..=nc].copy_from_slice(&crit[..nc]);
    knots[nc + 1] = 1.0;
    let knots = &knots[..nc + 2];
    let (mut any_open, mut all_open) = (false, true);
    for &s in &knots[1..knots.len() - 1] {
        let v = cubic.value(s);
        let alpha = p0.alpha + s * (p1.alpha - p0.alpha);
        st.extreme(v, alpha);
        if v > 0.0 && cubic.curvature(s) < 0.0 {
            let q = hertz_load(bearing.kn(), v);
            st.max_pressure_pa = st
                .max_pressure_pa
                .max(bearing.max_contact_pressure_pa(alpha, q));
        }
    }
    for &s in knots {
        let open = cubic.value(s) <= 0.0;
        any_open |= open;
        all_open &= open;
    }
    if !any_open {
        return;
    }
    if all_open {
        st.open_time_s += h;
        return;
    }
    for w in knots.windows(2) {
        let (sa, sb) = (w[0], w[1]);
        let (open_a, open_b) = (cubic.value(sa) <= 0.0, cubic.value(sb) <= 0.0);
        if open_a == open_b {
            if open_a {
                st.open_time_s += (sb - sa) * h;
            }
            continue;
        }
        let s = cubic.root(sa, sb);
        if open_a {
            st.open_time_s += (s - sa) * h;
            st.max_recontact_m_s = st.max_recontact_m_s.max(cubic.slope(s) / h);
        } else {
            st.open_time_s += (sb - s) * h;
            st.openings += 1;
        }
    }
}

/// The contact figures of the samples `(t, q, q̇)` (s, m, m/s) of one trajectory over a whole
/// number of periods `period_s` (s) (the last sample closing the last period), for `system`
/// at spin `spin_rad_s` (rad/s); `None` for linear supports.
pub fn contact_metrics(
    system: &RotorBearingSystem,
    spin_rad_s: f64,
    period_s: f64,
    samples: impl IntoIterator<Item = (f64, Vec5, Vec5)>,
) -> Option<[ContactMetrics; 2]> {
    let mut acc = ContactAccumulator::new(system, spin_rad_s)?;
    for (t, q, v) in samples {
        acc.sample(t, &q, &v);
    }
    Some(acc.finish(period_s))
}

/// The contact figures of a time-domain steady point (a sweep point, or the steady part of an
/// orbit, [`crate::analysis::orbit::Orbit::steady`]) of `system` at spin `spin_rad_s` (rad/s):
/// the steady window `result.window_s` integrated again from the point's end state
/// `result.end` with the options `opts` the point was solved with, sampled on DOP853's dense
/// output at `sampling.samples_per_period` per period `2π/ω`. The window is a whole number of
/// periods for a periodic point and of near-common periods for a torus point; openings are
/// counted per `2π/ω`. For a locked joint point, the orbit of the sweep's own phase.
///
/// `Ok(None)` for linear supports; the integration's [`Failure`] if it fails.
pub fn contact_metrics_of_steady(
    system: &RotorBearingSystem,
    spin_rad_s: f64,
    result: &SteadyResult,
    opts: SteadyOptions,
    sampling: ContactSampling,
) -> Result<Option<[ContactMetrics; 2]>, Failure> {
    let Some(mut acc) = ContactAccumulator::new(system, spin_rad_s) else {
        return Ok(None);
    };
    let period = 2.0 * PI / result.omega_rad_s;
    let duration = result.window_s;
    let count = ((sampling.samples_per_period as f64 * duration / period).ceil() as usize).max(2);
    let mut runner = SteadyStateRunner::with_spin(system, spin_rad_s, opts);
    let start: RunState = result.end;
    runner.resume_at(&start);
    let (t0, mut t, mut y) = (start.t, start.t, start.y);
    let split = |y: &[f64]| -> (Vec5, Vec5) {
        (
            std::array::from_fn(|i| y[i]),
            std::array::from_fn(|i| y[5 + i]),
        )
    };
    let (q, v) = split(&y);
    acc.sample(t0, &q, &v);
    let mut next = 1usize;
    let mut buf = [0.0; 10];
    runner.integrate_observed(
        &mut t,
        &mut y,
        duration,
        |step| {
            while next < count {
                let ts = t0 + duration * next as f64 / count as f64;
                if ts > step.t() {
                    break;
                }
                step.eval(ts, &mut buf);
                let (q, v) = split(&buf);
                acc.sample(ts, &q, &v);
                next += 1;
            }
        },
        &mut crate::analysis::observe::Quiet,
    )?;
    let (q, v) = split(&y);
    acc.sample(t0 + duration, &q, &v);
    Ok(Some(acc.finish(period)))
}

/// A periodic harmonic-balance solution: the coefficients `X` in the layout of
/// [`crate::numerics::hbm::aft`] (5 coordinates), in the phase `τ = w t`.
#[derive(Debug, Clone, Copy)]
pub struct HarmonicSeries<'a> {
    /// The coefficients `[Q0, Qc1, Qs1, …]`, 5 per block (m).
    pub coefficients: &'a [f64],
    /// Harmonics `H`.
    pub harmonics: usize,
    /// Fundamental frequency `w` of the series (rad/s): `2π/w` is the period of the solution
    /// (ω for the frequency sweep's solutions, `ω/ν` for a sub-harmonic one).
    pub frequency_rad_s: f64,
}

impl HarmonicSeries<'_> {
    /// `(q, q̇)` (m, m/s) at phase `tau` (rad).
    pub fn state(&self, tau: f64) -> (Vec5, Vec5) {
        let x = self.coefficients;
        assert_eq!(x.len(), 5 * (2 * self.harmonics + 1), "coefficient layout");
        let mut q: Vec5 = std::array::from_fn(|i| x[i]);
        let mut v = [0.0; 5];
        let (s1, c1) = tau.sin_cos();
        let (mut s, mut c) = (s1, c1);
        for k in 1..=self.harmonics {
            let kw = k as f64 * self.frequency_rad_s;
            for i in 0..5 {
                let (a, b) = (x[cos_index(k) * 5 + i], x[sin_index(k) * 5 + i]);
                q[i] += a * c + b * s;
                v[i] += kw * (b * c - a * s);
            }
            (c, s) = (c * c1 - s * s1, s * c1 + c * s1);
        }
        (q, v)
    }
}

/// The contact figures of a periodic harmonic-balance solution of `system` at spin
/// `spin_rad_s` (rad/s): the series and its derivative sampled at
/// `sampling.samples_per_period` uniform phases over one period `2π/w` (and the first phase
/// again, closing it); openings per `2π/w`. `None` for linear supports.
pub fn contact_metrics_of_harmonic_balance(
    system: &RotorBearingSystem,
    spin_rad_s: f64,
    series: &HarmonicSeries<'_>,
    sampling: ContactSampling,
) -> Option<[ContactMetrics; 2]> {
    let n = sampling.samples_per_period.max(2);
    let w = series.frequency_rad_s;
    contact_metrics(
        system,
        spin_rad_s,
        2.0 * PI / w,
        (0..=n).map(|k| {
            let tau = 2.0 * PI * k as f64 / n as f64;
            let (q, v) = series.state(tau);
            (tau / w, q, v)
        }),
    )
}

/// The contact figures of a torus point of `system` (`point.x` in the layout of
/// [`crate::numerics::qphbm::lattice`] for `truncation`, `θ₁ = Ωt`, `θ₂ = ωt`): along
/// `sampling.torus_lines` lines of the flow `θ = (Ωt, ωt + 2πm/M)`, each over one revolution
/// `2π/Ω` sampled at `sampling.samples_per_period`; openings per revolution `2π/Ω`. `None`
/// for linear supports or a point without coefficients (not converged).
pub fn contact_metrics_of_torus(
    system: &RotorBearingSystem,
    truncation: Truncation,
    point: &TorusPoint,
    sampling: ContactSampling,
) -> Option<[ContactMetrics; 2]> {
    if point.x.is_empty() {
        return None;
    }
    let set = HarmonicSet::new(truncation);
    let x = &point.x;
    assert_eq!(x.len(), 5 * set.coefficients(), "coefficient layout");
    let omega = [point.spin_rad_s, point.omega_rad_s];
    let mut acc = ContactAccumulator::new(system, point.spin_rad_s)?;
    let (lines, n) = (
        sampling.torus_lines.max(1),
        sampling.samples_per_period.max(2),
    );
    let revolution = 2.0 * PI / omega[0];
    for m in 0..lines {
        let phase2 = 2.0 * PI * m as f64 / lines as f64;
        for k in 0..=n {
            let t = revolution * k as f64 / n as f64;
            let theta = [omega[0] * t, omega[1] * t + phase2];
            let mut q: Vec5 = std::array::from_fn(|i| x[i]);
            let mut v = [0.0; 5];
            for (j, kk) in set.harmonics().iter().enumerate() {
                let rate = kk[0] as f64 * omega[0] + kk[1] as f64 * omega[1];
                let (s, c) = (kk[0] as f64 * theta[0] + kk[1] as f64 * theta[1]).sin_cos();
                for i in 0..5 {
                    let (a, b) = (x[qp_cos(j) * 5 + i], x[qp_sin(j) * 5 + i]);
                    q[i] += a * c + b * s;
                    v[i] += rate * (b * c - a * s);
                }
            }
            acc.sample(t, &q, &v);
        }
        acc.break_trajectory();
    }
    Some(acc.finish(revolution))
}
