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
//!   contacts, [`BallBearing::max_contact_pressure_pa`]) is the largest over the maxima of the
//!   balls' deflections (interior maxima of the interpolants and the largest sample), at the
//!   tangent of the contact angle interpolated linearly there (solved for the few maxima a bound cannot
//!   rule out by a bound of the pressure over the contact angles). At a fixed contact angle the pressure grows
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
//! samples per period (and 64 torus lines); the engine's tests check, by halving the step on
//! the paper's rotor losing contact at one bearing and not at the other, that the loads and
//! pressures then agree to 1e-6 relative, the unloaded share to 1e-4 relative, the re-contact
//! speed to 1e-3 relative and the openings exactly (observed: 1e-8, 1e-7 and 1e-5).
//!
//! A motion where every ball stays loaded has `unloaded_share = 0`, `openings_per_period = 0`
//! and `max_recontact_speed_m_s = 0` exactly (no crossing is ever found).
//!
//! # References
//! - T. A. Harris, M. N. Kotzalas, *Rolling Bearing Analysis*, 5th ed., CRC 2007, ch. 6 (Hertz
//!   contact stresses of ball bearings).
//! - K. L. Johnson, *Contact Mechanics*, Cambridge University Press 1985, §4.2.

use crate::analysis::steady::{
    steady_period, Failure, RunState, SteadyOptions, SteadyResult, SteadyStateRunner,
};
use crate::analysis::torus::TorusPoint;
use crate::model::bearing::BallBearing;
use crate::model::hertz::hertz_load;
use crate::model::pair::{BallKinematics, PreloadedPair};
use crate::model::system::{RotorBearingSystem, Support};
use crate::numerics::hbm::aft::{cos_index, sin_index};
use crate::numerics::linalg::Vec5;
use crate::numerics::qphbm::lattice::{cos_index as qp_cos, sin_index as qp_sin};
use crate::numerics::qphbm::{HarmonicSet, Truncation};
use std::f64::consts::PI;

mod unloading;
pub use unloading::{unloading_scale, ScaledExcitation, UnloadingError, UnloadingOptions};

/// The contact figures of one bearing over a steady motion (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ContactMetrics {
    /// Smallest normal load of any ball over the motion (N); 0 if a ball unloads.
    pub min_ball_load_n: f64,
    /// Smallest signed deflection `δ = A − A0` of any ball over the motion (m): the smallest
    /// elastic deformation if every ball stays loaded, minus the widest gap otherwise (smooth
    /// through the onset of contact loss, where the load is not).
    pub min_deflection_m: f64,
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
    /// `tan α = Aa / Ar` (the angle's `atan` is taken only at the load maxima).
    tan_alpha: f64,
}

/// The running figures of one bearing.
#[derive(Debug, Clone)]
struct BearingStats {
    min_delta: f64,
    max_delta: f64,
    tan_alpha_at_max: f64,
    open_time_s: f64,
    openings: usize,
    max_recontact_m_s: f64,
    /// The interior maxima of the deflection interpolants: `(load (N), contact angle (rad))`.
    maxima: Vec<(f64, f64)>,
}

impl BearingStats {
    fn new() -> Self {
        BearingStats {
            min_delta: f64::INFINITY,
            max_delta: f64::NEG_INFINITY,
            tan_alpha_at_max: 0.0,
            open_time_s: 0.0,
            openings: 0,
            max_recontact_m_s: 0.0,
            maxima: Vec::new(),
        }
    }

    fn extreme(&mut self, delta: f64, tan_alpha: f64) {
        self.min_delta = self.min_delta.min(delta);
        if delta > self.max_delta {
            self.max_delta = delta;
            self.tan_alpha_at_max = tan_alpha;
        }
    }
}

/// Collects the contact figures of a sampled steady motion, one sample at a time.
///
/// Feed the samples of each trajectory in increasing time with [`ContactAccumulator::sample`],
/// separate trajectories with [`ContactAccumulator::break_trajectory`], and read the figures
/// with [`ContactAccumulator::finish`]. Allocates when built and to keep the load maxima (a few
/// per ball and period).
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
            stats: [BearingStats::new(), BearingStats::new()],
        })
    }

    /// The next sample `(t, q, q̇)` (s, m, m/s) of the current trajectory (`t` increasing).
    pub fn sample(&mut self, t: f64, q: &Vec5, v: &Vec5) {
        let n = self.pair.bearing().ball_count();
        let cage = self.pair.cage_angle(self.spin, t);
        let cur = &mut self.cur;
        let stats = &mut self.stats;
        self.pair
            .contact_kinematics(q, v, cage, self.cage_rate, |side, j, c: &BallKinematics| {
                let tan_alpha = c.axial_m / c.radial_m;
                cur[side * n + j] = BallSample {
                    delta: c.deflection_m,
                    rate: c.deflection_rate_m_s,
                    tan_alpha,
                };
                stats[side].extreme(c.deflection_m, tan_alpha);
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
        // whole periods, up to the round-off of the summed steps
        let periods = self.time_s / period_s;
        let periods = if (periods - periods.round()).abs() <= 1e-9 * periods {
            periods.round()
        } else {
            periods
        };
        let stats = [&self.stats[0], &self.stats[1]];
        stats.map(|s| {
            let max_load = hertz_load(kn, s.max_delta);
            ContactMetrics {
                min_ball_load_n: hertz_load(kn, s.min_delta),
                min_deflection_m: s.min_delta,
                max_ball_load_n: max_load,
                max_contact_pressure_pa: largest_pressure(
                    bearing,
                    &s.maxima,
                    (max_load, s.tan_alpha_at_max.atan()),
                ),
                unloaded_share: s.open_time_s / (balls * self.time_s),
                openings_per_period: s.openings as f64 / periods,
                max_recontact_speed_m_s: s.max_recontact_m_s,
            }
        })
    }
}

/// The largest Hertz pressure (Pa) over the load maxima `maxima` and `extra`, each
/// `(load (N), contact angle (rad))`, with as few contact-ellipse solves as the bound allows.
///
/// At a fixed contact angle the pressure is `p = C(α) Q^{1/3}` (the ellipse scales as
/// `Q^{1/3}`). `C` of the inner contact decreases with α and that of the outer contact
/// increases (their rolling curvatures `(2/dB)/(1 ∓ γ)`, `γ = dB cos α / dm`, do), so over the
/// candidates' range `[α_lo, α_hi]`, `C ≤ max(C_in(α_lo), C_out(α_hi))`, checked on the
/// bearing's own ellipses ([`BallBearing::contact_ellipses_at`]). The candidates are taken by
/// decreasing load until that bound cannot beat the best pressure found.
fn largest_pressure(bearing: &BallBearing, maxima: &[(f64, f64)], extra: (f64, f64)) -> f64 {
    let mut all: Vec<(f64, f64)> = maxima.iter().copied().filter(|m| m.0 > 0.0).collect();
    if extra.0 > 0.0 {
        all.push(extra);
    }
    if all.is_empty() {
        return 0.0;
    }
    let (lo, hi) = all
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), m| {
            (lo.min(m.1), hi.max(m.1))
        });
    let (inner_lo, _) = bearing.contact_ellipses_at(lo, 1.0);
    let (_, outer_hi) = bearing.contact_ellipses_at(hi, 1.0);
    let bound = inner_lo.max_pressure_pa.max(outer_hi.max_pressure_pa);
    all.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut best: f64 = 0.0;
    for (load, alpha) in all {
        if bound * load.cbrt() <= best {
            break;
        }
        best = best.max(bearing.max_contact_pressure_pa(alpha, load));
    }
    best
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
        let tan_alpha = p0.tan_alpha + s * (p1.tan_alpha - p0.tan_alpha);
        st.extreme(v, tan_alpha);
        if v > 0.0 && cubic.curvature(s) < 0.0 {
            st.maxima
                .push((hertz_load(bearing.kn(), v), tan_alpha.atan()));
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

/// A state `[q, q̇]` (m, m/s) as its displacements and velocities.
pub(crate) fn split_state(y: &[f64]) -> (Vec5, Vec5) {
    (
        std::array::from_fn(|i| y[i]),
        std::array::from_fn(|i| y[5 + i]),
    )
}

/// The contact figures of a time-domain steady point (a sweep point, or the steady part of an
/// orbit, [`crate::analysis::orbit::Orbit::steady`]) of `system` at spin `spin_rad_s` (rad/s):
/// one period of a periodic point ([`steady_period`]), or the steady window `result.window_s`
/// of a torus point (whole near-common periods), integrated again from the point's end state
/// `result.end` with the options `opts` the point was solved with, sampled on DOP853's dense
/// output at `sampling.samples_per_period` per period `2π/ω`; openings are counted per `2π/ω`.
/// For a locked joint point, the orbit of the sweep's own phase.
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
    let unbalance = system.unbalance_active_at(spin_rad_s);
    let support = system.support_vibration_active();
    let duration = steady_period(result.omega_rad_s, spin_rad_s, unbalance, support, &opts)
        .unwrap_or(result.window_s);
    let count = ((sampling.samples_per_period as f64 * duration / period).ceil() as usize).max(2);
    let mut runner = SteadyStateRunner::with_spin(system, spin_rad_s, opts);
    let start: RunState = result.end;
    runner.resume_at(&start);
    let (t0, mut t, mut y) = (start.t, start.t, start.y);
    let (q, v) = split_state(&y);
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
                let (q, v) = split_state(&buf);
                acc.sample(ts, &q, &v);
                next += 1;
            }
        },
        &mut crate::analysis::observe::Quiet,
    )?;
    let (q, v) = split_state(&y);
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

/// `out[k] = (cos kθ, sin kθ)` for `k = 0, 1, …` by the angle-addition recurrence.
fn powers(theta: f64, out: &mut [(f64, f64)]) {
    let (s1, c1) = theta.sin_cos();
    out[0] = (1.0, 0.0);
    for k in 1..out.len() {
        let (c, s) = out[k - 1];
        out[k] = (c * c1 - s * s1, s * c1 + c * s1);
    }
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
    let [h1, h2] = truncation.extent();
    // cos, sin of k₁θ₁ (k₁ = 0..h1) and of k₂θ₂ (k₂ = −h2..h2), by the angle-addition
    // recurrence from one sin_cos each: a harmonic then costs a complex product
    let mut t1 = vec![(1.0, 0.0); h1 + 1];
    let mut t2 = vec![(1.0, 0.0); 2 * h2 + 1];
    for m in 0..lines {
        let phase2 = 2.0 * PI * m as f64 / lines as f64;
        for k in 0..=n {
            let t = revolution * k as f64 / n as f64;
            powers(omega[0] * t, &mut t1);
            let (s2, c2) = (omega[1] * t + phase2).sin_cos();
            t2[h2] = (1.0, 0.0);
            for j in 1..=h2 {
                let (c, s) = t2[h2 + j - 1];
                t2[h2 + j] = (c * c2 - s * s2, s * c2 + c * s2);
                t2[h2 - j] = (t2[h2 + j].0, -t2[h2 + j].1);
            }
            let mut q: Vec5 = std::array::from_fn(|i| x[i]);
            let mut v = [0.0; 5];
            for (j, kk) in set.harmonics().iter().enumerate() {
                let rate = kk[0] as f64 * omega[0] + kk[1] as f64 * omega[1];
                let (ca, sa) = t1[kk[0] as usize];
                let (cb, sb) = t2[(h2 as i32 + kk[1]) as usize];
                let (c, s) = (ca * cb - sa * sb, sa * cb + ca * sb);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::bearing::BallBearingSpec;

    /// The bound of [`largest_pressure`]: the pressure per `Q^{1/3}` of the inner contact falls
    /// and that of the outer contact rises with the contact angle, for the paper's bearing and
    /// for a looser and a tighter groove; and it scales as `Q^{1/3}` at a fixed angle.
    #[test]
    fn pressure_per_cube_root_load_is_monotone_in_the_contact_angle() {
        for conformity in [0.515, 0.5152, 0.54, 0.57] {
            let mut spec = BallBearingSpec::paper();
            spec.groove_radius_m = conformity * spec.ball_diameter_m;
            let b = BallBearing::new(spec).unwrap();
            let mut prev: Option<(f64, f64)> = None;
            for k in 0..60 {
                let alpha = b.free_contact_angle_rad() + k as f64 * 0.02;
                let (i, o) = b.contact_ellipses_at(alpha, 1.0);
                if let Some((pi, po)) = prev {
                    assert!(i.max_pressure_pa < pi, "inner at {alpha}");
                    assert!(o.max_pressure_pa > po, "outer at {alpha}");
                }
                prev = Some((i.max_pressure_pa, o.max_pressure_pa));
                let (i8, _) = b.contact_ellipses_at(alpha, 8.0);
                assert!((i8.max_pressure_pa / (2.0 * i.max_pressure_pa) - 1.0).abs() < 1e-12);
            }
        }
    }

    /// The bounded search finds the pressure of a plain maximum over all candidates.
    #[test]
    fn the_bounded_pressure_search_equals_the_plain_maximum() {
        let b = BallBearing::new(BallBearingSpec::paper()).unwrap();
        let cands: Vec<(f64, f64)> = (0..40)
            .map(|k| {
                let x = k as f64;
                (100.0 + 50.0 * (0.7 * x).sin(), 0.2 + 0.1 * (1.3 * x).cos())
            })
            .collect();
        let plain = cands
            .iter()
            .map(|&(q, a)| b.max_contact_pressure_pa(a, q))
            .fold(0.0, f64::max);
        assert_eq!(largest_pressure(&b, &cands[1..], cands[0]), plain);
        assert_eq!(largest_pressure(&b, &[], (0.0, 0.3)), 0.0);
    }

    /// The Hermite interpolant reproduces a cubic, and its crossings and open time are exact
    /// for it.
    #[test]
    fn hermite_crossings_of_a_cubic_are_exact() {
        // δ(s) = (s − 0.2)(s − 0.7)(s + 1) · 1e-6: open on (0.2, 0.7)
        let f = |s: f64| (s - 0.2) * (s - 0.7) * (s + 1.0) * 1e-6;
        let df =
            |s: f64| ((s - 0.7) * (s + 1.0) + (s - 0.2) * (s + 1.0) + (s - 0.2) * (s - 0.7)) * 1e-6;
        let b = BallBearing::new(BallBearingSpec::paper()).unwrap();
        let h = 1e-3;
        let p0 = BallSample {
            delta: f(0.0),
            rate: df(0.0) / h,
            tan_alpha: 0.26,
        };
        let p1 = BallSample {
            delta: f(1.0),
            rate: df(1.0) / h,
            tan_alpha: 0.26,
        };
        let mut st = BearingStats::new();
        interval(&b, h, &p0, &p1, &mut st);
        assert_eq!(st.openings, 1);
        assert!(
            (st.open_time_s - 0.5 * h).abs() < 1e-14 * h,
            "{}",
            st.open_time_s
        );
        assert!((st.max_recontact_m_s - df(0.7) / h).abs() < 1e-9 * df(0.7) / h);
        // the interior minimum of δ
        let (crit, n) =
            Hermite::new(p0.delta, h * p0.rate, p1.delta, h * p1.rate).critical_points();
        // the other critical point lies below s = 0
        assert_eq!(n, 1);
        let smin = crit[0];
        assert!((st.min_delta - f(smin)).abs() < 1e-18);
    }
}
