//! The steady response at one support-vibration frequency, by time integration (DOP853): the
//! seed paper's own method, made trustworthy.
//!
//! # What "steady" means
//! The excitation is the unbalance at Ω and the support vibration `sin(ωt + ψ)` at ω.
//! - **Periodic excitation** (one of the two alone, or `ω/Ω = p/q` exactly with
//!   `q ≤ lock_max_denominator`, common period `T = 2πq/Ω`): the
//!   steady state is a periodic orbit, found by *shooting* ([`crate::numerics::shooting`]):
//!   Newton on the period map from the state the sweep brings, the variational equations
//!   integrated by the same DOP853. Its monodromy matrix gives the Floquet multipliers
//!   (`stable`, `max_multiplier`). An unstable orbit is not what a sweep would settle on: the
//!   point then falls back to time marching, as it does when Newton fails.
//! - **Joint excitation at a rational ratio** (the case above with both excitations): the
//!   steady states form a family of periodic orbits parametrised by the relative phase ψ of the
//!   excitations, and which one a sweep lands on depends on its history. Shifting ψ by `2π/q`
//!   gives the same orbit shifted in time, so the family is sampled at
//!   `J = ⌈360°/(q·phase_resolution_deg)⌉` phases `ψ₀ + j·2π/(qJ)` (each solved by chord
//!   iterations from its neighbour); the reported p2p is the envelope over all of them, and
//!   `phase_spread` how much the p2p of one orbit depends on ψ.
//! - **Joint excitation at an irrational ratio** (or a rational one of higher order): the
//!   response fills a 2-torus, and its p2p is the envelope over the torus. A window of whole
//!   near-common periods (continued-fraction convergents of `ω/Ω`, [`common_window`]) is
//!   marched until the support phases seen at the revolutions of the rotor cover the circle
//!   with gaps at most `phase_resolution_deg` (or the best the window limit allows); the gap
//!   reached is reported.
//!
//! # The steady-state test of time marching
//! The test is first order in the residual transient `ε`: over successive windows of length
//! `T_w` it compares the extremes of every coordinate and, for a periodic excitation, the
//! states on the stroboscopic section (every period; velocities scaled by the excitation's
//! angular frequency). A transient decaying by `ρ` per window leaves in the last window an
//! error of `D ρ/(1 − ρ)` for a change `D` between the last two windows; `ρ` is the larger of
//! `exp(−σ T_w)`, with `σ` the slowest decay rate of the system linearised at the state the
//! point starts from, and the observed ratio of successive changes. A point is steady when the
//! estimated error of every coordinate's p2p is below `tolerance · max(p2p, error_floor ·
//! largest p2p)`, after at least `min_decay_times / σ` seconds. The relative figure is reported
//! as `error_estimate`. A shooting point's estimate is the next Newton correction (first order
//! in the distance from the orbit). The p2p values are the extremes of the last window (of the
//! accepted orbit for shooting), found exactly on DOP853's dense output: besides the step ends,
//! each sign change of a velocity inside a step is located by the Illinois method on the
//! interpolant and the position evaluated there.
//!
//! After `max_windows` windows a marching point is reported *not steady* with its last
//! window. NaN/Inf, a step-size underflow or a displacement beyond `displacement_bound_m` fail
//! the point (the sweep goes on from the last good state).

use super::observe::{Flow, Pulse, Quiet};
use super::options::{non_negative, positive, InvalidOption};
use crate::model::drive::{Drive, DrivenRotor};
use crate::model::system::RotorBearingSystem;
use crate::numerics::integrate::second_order::FixedFirstOrderForm;
use crate::numerics::integrate::{Control, DenseStep, Dop853, Dop853Options, IntegrateError};
use crate::numerics::linalg::Vec5;
use crate::numerics::shooting::{PeriodMap, PeriodicOrbit, ShootingError, ShootingOptions};
use std::f64::consts::PI;
use thiserror::Error;

/// Settings of the steady-state computation. With the `serde` feature, fields left out take
/// their [`Default`] values.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct SteadyOptions {
    /// Relative tolerance of DOP853.
    pub rtol: f64,
    /// Absolute tolerance of DOP853 (m and m/s).
    pub atol: f64,
    /// Minimum window length in periods of the slower excitation.
    pub window_periods: f64,
    /// Maximum window length in periods of the slower excitation; also the longest common
    /// period solved as a periodic orbit.
    pub max_window_periods: f64,
    /// Largest estimated error of a reported p2p, relative to
    /// `max(p2p, error_floor · largest p2p)`, for a point to count as steady. Marching accepts
    /// an estimate up to `tolerance` (a tenth of it when the observed decay between windows is
    /// not below 1, where the first-order estimate is not to be trusted); a shooting orbit is
    /// accepted at a tenth of it (the estimate is first order, the Newton iteration quadratic).
    /// A point not within it after `max_windows` windows is [`Outcome::NotSteady`].
    /// (serde and TOML: `steady_tolerance`)
    #[cfg_attr(feature = "serde", serde(rename = "steady_tolerance"))]
    pub tolerance: f64,
    /// Floor of the error reference, as a fraction of the largest coordinate's p2p (a
    /// coordinate that hardly moves is not held to a relative accuracy of its own).
    pub error_floor: f64,
    /// Shortest marching time before a verdict, in time constants `1/σ` of the slowest
    /// decaying mode of the system linearised at the start state.
    pub min_decay_times: f64,
    /// Largest gap (degrees) of the relative phase of the two excitations over which the
    /// envelope of a joint response is taken (torus windows, phases of a locked family).
    pub phase_resolution_deg: f64,
    /// Solve periodic points by shooting (otherwise every point is marched).
    pub shooting: bool,
    /// Largest denominator `q` of a ratio `ω/Ω = p/q` solved as a locked periodic family; a
    /// longer common period is marched as a torus. The default 23 locks every ratio whose
    /// torus window could not reach the default 15° resolution (`360°/q > 15°`).
    pub lock_max_denominator: u64,
    /// Windows after which a point is given up as not steady.
    pub max_windows: usize,
    /// A displacement beyond this (m) fails the point.
    pub displacement_bound_m: f64,
}

impl SteadyOptions {
    /// Checks every field's range; the error names the field.
    pub fn validate(&self) -> Result<(), InvalidOption> {
        positive("rtol", self.rtol)?;
        positive("atol", self.atol)?;
        positive("window_periods", self.window_periods)?;
        positive("max_window_periods", self.max_window_periods)?;
        positive("tolerance", self.tolerance)?;
        non_negative("error_floor", self.error_floor)?;
        non_negative("min_decay_times", self.min_decay_times)?;
        positive("phase_resolution_deg", self.phase_resolution_deg)?;
        if self.max_windows == 0 {
            return Err(InvalidOption::new(
                "max_windows",
                "must be at least 1, got 0",
            ));
        }
        positive("displacement_bound_m", self.displacement_bound_m)?;
        Ok(())
    }
}

impl Default for SteadyOptions {
    fn default() -> Self {
        SteadyOptions {
            rtol: 1e-8,
            atol: 1e-12,
            window_periods: 4.0,
            max_window_periods: 64.0,
            tolerance: 1e-3,
            error_floor: 0.05,
            min_decay_times: 1.0,
            phase_resolution_deg: 15.0,
            shooting: true,
            lock_max_denominator: 23,
            max_windows: 60,
            displacement_bound_m: 1e-3,
        }
    }
}

/// How the steady state of a point was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Method {
    /// A periodic orbit by Newton on the period map (several for a locked joint excitation).
    Shooting,
    /// Time marching of a periodic excitation until the transient is gone.
    Transient,
    /// Time marching of a quasi-periodic (joint) excitation: the envelope over the torus.
    Torus,
}

impl Method {
    /// `shooting`, `transient` or `torus`.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Shooting => "shooting",
            Method::Transient => "transient",
            Method::Torus => "torus",
        }
    }
}

/// Floquet stability of a periodic point.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OrbitStability {
    /// All multipliers inside the unit circle.
    pub stable: bool,
    /// The largest multiplier modulus.
    pub max_multiplier: f64,
}

/// How far a point's numbers can be trusted, and how they were obtained.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Diagnostics {
    /// The method that produced the point.
    pub method: Method,
    /// Estimated error of every coordinate's p2p (m).
    pub error_m: Vec5,
    /// `max_i error_i / max(p2p_i, error_floor · max_j p2p_j)`: compare with the tolerance.
    pub error_estimate: f64,
    /// Floquet stability (shooting points).
    pub stability: Option<OrbitStability>,
    /// Relative phases computed (locked joint excitation), 1 otherwise.
    pub phases: usize,
    /// `max_i (max_ψ p2p_i − min_ψ p2p_i) / max(…)` over the phases of a locked joint point,
    /// with the reference of [`Diagnostics::error_estimate`].
    pub phase_spread: Option<f64>,
    /// Largest gap (degrees) of the support phase over which a joint envelope is taken.
    pub phase_resolution_deg: Option<f64>,
    /// Slowest decay rate σ (1/s) of the system linearised at the start state.
    pub decay_rate_1_s: f64,
    /// Shortest marching time before a verdict (s): `min_decay_times / σ`.
    pub min_time_s: f64,
    /// Why a periodic point was marched instead of shot, if it was.
    pub note: Option<String>,
}

impl Default for Diagnostics {
    fn default() -> Self {
        Diagnostics {
            method: Method::Transient,
            error_m: [f64::NAN; 5],
            error_estimate: f64::NAN,
            stability: None,
            phases: 1,
            phase_spread: None,
            phase_resolution_deg: None,
            decay_rate_1_s: f64::NAN,
            min_time_s: 0.0,
            note: None,
        }
    }
}

/// How a point ended.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Outcome {
    /// The estimated error of every p2p is within the tolerance.
    Steady,
    /// `max_windows` reached without agreement; the last window is reported.
    NotSteady,
    /// The integration failed; the [`Failure`] says why and where.
    Failed(Failure),
}

/// Why a steady-state run failed, with the numbers of where. `Display` gives the message of the
/// outputs' `message` columns.
#[derive(Debug, Clone, PartialEq, Error)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Failure {
    /// A displacement left the bound [`SteadyOptions::displacement_bound_m`].
    #[error(
        "displacement q[{coordinate}] = {value_m:.3e} m beyond the bound {bound_m:.3e} m at t = {t_s:.6} s"
    )]
    BeyondBound {
        /// Index of the coordinate in `q = [x1, y1, x2, y2, z]`.
        coordinate: usize,
        /// Its value (m).
        value_m: f64,
        /// The bound (m).
        bound_m: f64,
        /// Time of the step end where it was seen (s).
        t_s: f64,
    },
    /// The time integration failed.
    #[error("integration failed: {0}")]
    Integration(#[from] IntegrateError),
    /// The shooting iteration failed.
    #[error("shooting failed: {0}")]
    Shooting(#[from] ShootingError),
    /// The periodic orbit found by shooting is unstable (the run then marches instead).
    #[error(
        "the periodic orbit found by shooting is unstable (largest multiplier {max_multiplier:.4}); marched instead"
    )]
    UnstableOrbit {
        /// The largest Floquet multiplier modulus.
        max_multiplier: f64,
    },
    /// A failure at one relative phase of a family of locked orbits.
    #[error("relative phase {phase} of {phases}: {source}")]
    RelativePhase {
        /// The relative phase index (0-based; 0 is the sweep's own phase).
        phase: usize,
        /// The number of relative phases.
        phases: usize,
        /// What failed there.
        source: Box<Failure>,
    },
    /// The caller's pulse stopped the run ([`crate::analysis::observe::Pulse`]).
    #[error("stopped by the caller")]
    Stopped,
    /// A failure read back from a record (a checkpoint), known by its message only.
    #[error("{0}")]
    Recorded(String),
}

impl From<Failure> for String {
    fn from(f: Failure) -> String {
        f.to_string()
    }
}

impl Outcome {
    /// Short name used in outputs: `steady`, `not_steady`, `failed`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Outcome::Steady => "steady",
            Outcome::NotSteady => "not_steady",
            Outcome::Failed(_) => "failed",
        }
    }
}

/// The state of a run: time and first-order state `[q, q̇]`, with the support phase that keeps
/// the excitation continuous across frequency changes.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RunState {
    /// Time (s).
    pub t: f64,
    /// `[q, q̇]` (m, m/s).
    pub y: [f64; 10],
    /// Phase ψ of `sin(ωt + ψ)` (rad).
    pub support_phase: f64,
    /// Support frequency ω the state was computed at (rad/s).
    pub omega: f64,
    /// The integrator's last step size (s), the first step of what follows: part of the state
    /// so that a run resumed from a saved state repeats an uninterrupted one bit for bit.
    pub step_hint_s: Option<f64>,
}

impl RunState {
    /// At rest in the static equilibrium of `system`, t = 0.
    pub fn rest(system: &RotorBearingSystem) -> Self {
        let mut y = [0.0; 10];
        y[..5].copy_from_slice(&system.statics().displacement_m);
        RunState {
            t: 0.0,
            y,
            support_phase: 0.0,
            omega: f64::NAN,
            step_hint_s: None,
        }
    }
}

/// The result at one frequency.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SteadyResult {
    /// Support frequency ω (rad/s).
    pub omega_rad_s: f64,
    /// Peak-to-peak of every coordinate (m): over the last window, the periodic orbit, or the
    /// envelope over the phases of a locked joint excitation.
    pub p2p_m: Vec5,
    /// Minimum of every coordinate (m), as for `p2p_m`.
    pub min_m: Vec5,
    /// Maximum of every coordinate (m), as for `p2p_m`.
    pub max_m: Vec5,
    /// Mean of every coordinate in the last window (m).
    pub mean_m: Vec5,
    /// RMS about the mean of every coordinate in the last window (m).
    pub rms_m: Vec5,
    /// How the point ended.
    pub outcome: Outcome,
    /// Windows integrated (marching), or shooting iterations over all phases (shooting).
    pub windows: usize,
    /// Window length (s).
    pub window_s: f64,
    /// Simulated time spent on this point (s).
    pub simulated_s: f64,
    /// Right-hand-side evaluations spent on this point.
    pub rhs_evaluations: usize,
    /// State at the end (the start of the next point of a sweep).
    pub end: RunState,
    /// Method, error estimate, stability and phase information.
    pub diagnostics: Diagnostics,
}

/// The window length `T_w` (s) for spin `spin`, support frequency `omega` (rad/s); see the
/// module documentation.
pub fn window_length(spin: f64, omega: f64, unbalance: bool, opts: &SteadyOptions) -> f64 {
    let tw = 2.0 * PI / omega;
    if !(unbalance && spin > 0.0) {
        return opts.window_periods * tw;
    }
    let slow = tw.max(2.0 * PI / spin);
    common_window(
        omega,
        spin,
        opts.window_periods * slow,
        opts.max_window_periods * slow,
    )
}

/// A window of length in `[min_len, max_len]` (s) made of whole near-common periods
/// `L = p·2π/ω ≈ q·2π/Ω`, from the continued-fraction convergents `p/q` of `r = ω/Ω`.
///
/// Over one `L` a combination tone `mω + nΩ` advances by a whole number of cycles plus
/// `n·ε`, `ε = 2π |q r − p| / r`; the window repeats `L` `R = ⌈min_len/L⌉` times, so the
/// phase slip between successive windows is `R·ε` per unit of `n`. The first convergent with
/// `R·ε ≤ 0.02` rad is taken (tones up to `n = 5` then slip by at most 0.1 rad), else the one
/// with the least slip within `max_len`.
pub fn common_window(omega: f64, spin: f64, min_len: f64, max_len: f64) -> f64 {
    let r = omega / spin;
    let (mut h0, mut h1) = (0.0_f64, 1.0_f64);
    let (mut k0, mut k1) = (1.0_f64, 0.0_f64);
    let mut x = r;
    let mut best: Option<(f64, f64)> = None; // (slip, window)
    for _ in 0..40 {
        let a = x.floor();
        let (h, k) = (a * h1 + h0, a * k1 + k0);
        (h0, h1, k0, k1) = (h1, h, k1, k);
        if h >= 1.0 {
            let len = h * 2.0 * PI / omega;
            if len > max_len {
                break;
            }
            let window = len * (min_len / len).ceil().max(1.0);
            if window <= max_len {
                let slip = (window / len) * 2.0 * PI * (k * r - h).abs() / r;
                if slip <= 0.02 {
                    return window;
                }
                if best.is_none_or(|(s, _)| slip < s) {
                    best = Some((slip, window));
                }
            }
        }
        let frac = x - a;
        if frac < 1e-12 {
            break;
        }
        x = 1.0 / frac;
    }
    best.map_or(max_len, |(_, w)| w)
}

/// Statistics of one window: extremes (exact on the dense output), and the integrals of q and
/// q² for the mean and RMS.
#[derive(Debug, Clone, Copy)]
struct Extrema {
    min: Vec5,
    max: Vec5,
    sum: Vec5,
    sum_sq: Vec5,
    duration: f64,
}

/// Two-point Gauss nodes on [0, 1] and the cubic Hermite basis there.
const GAUSS: [f64; 2] = [0.5 - 0.288_675_134_594_812_9, 0.5 + 0.288_675_134_594_812_9];

impl Extrema {
    fn new(q: &[f64]) -> Self {
        let mut e = Extrema {
            min: [f64::INFINITY; 5],
            max: [f64::NEG_INFINITY; 5],
            sum: [0.0; 5],
            sum_sq: [0.0; 5],
            duration: 0.0,
        };
        e.add(q);
        e
    }
    /// Mean of every coordinate over the window.
    fn mean(&self) -> Vec5 {
        std::array::from_fn(|i| self.sum[i] / self.duration)
    }
    /// RMS about the mean of every coordinate over the window.
    fn rms(&self) -> Vec5 {
        std::array::from_fn(|i| {
            let m = self.sum[i] / self.duration;
            (self.sum_sq[i] / self.duration - m * m).max(0.0).sqrt()
        })
    }
    /// The extremes of two windows together.
    fn union(&self, other: &Extrema) -> Extrema {
        let mut u = *self;
        for i in 0..5 {
            u.min[i] = u.min[i].min(other.min[i]);
            u.max[i] = u.max[i].max(other.max[i]);
        }
        u
    }
    #[inline]
    fn add(&mut self, q: &[f64]) {
        for i in 0..5 {
            self.min[i] = self.min[i].min(q[i]);
            self.max[i] = self.max[i].max(q[i]);
        }
    }
    fn p2p(&self) -> Vec5 {
        std::array::from_fn(|i| self.max[i] - self.min[i])
    }
    /// Adds the step's end and every interior velocity zero.
    #[inline]
    fn add_step(&mut self, step: &DenseStep<'_>) {
        let (y0, y1) = (step.y_old(), step.y());
        let h = step.h();
        self.duration += h;
        for g in GAUSS {
            let (h00, h10) = (
                (1.0 + 2.0 * g) * (1.0 - g) * (1.0 - g),
                g * (1.0 - g) * (1.0 - g),
            );
            let (h01, h11) = (g * g * (3.0 - 2.0 * g), g * g * (g - 1.0));
            for i in 0..5 {
                let p = h00 * y0[i] + h10 * h * y0[5 + i] + h01 * y1[i] + h11 * h * y1[5 + i];
                self.sum[i] += 0.5 * h * p;
                self.sum_sq[i] += 0.5 * h * p * p;
            }
        }
        for i in 0..5 {
            let q1 = y1[i];
            self.min[i] = self.min[i].min(q1);
            self.max[i] = self.max[i].max(q1);
            let (v0, v1) = (y0[5 + i], y1[5 + i]);
            if v0 * v1 < 0.0 {
                let tz = velocity_zero(step, 5 + i, step.t_old(), v0, step.t(), v1);
                let q = step.eval_component(i, tz);
                self.min[i] = self.min[i].min(q);
                self.max[i] = self.max[i].max(q);
            }
        }
    }
}

/// Illinois (modified regula falsi) root of component `c` of the dense output on `[a, b]`.
fn velocity_zero(
    step: &DenseStep<'_>,
    c: usize,
    mut a: f64,
    mut fa: f64,
    mut b: f64,
    mut fb: f64,
) -> f64 {
    let mut side = 0;
    let tol = 1e-13 * (b - a).abs().max(1e-300);
    for _ in 0..40 {
        let x = (a * fb - b * fa) / (fb - fa);
        let fx = step.eval_component(c, x);
        if fx == 0.0 || (b - a).abs() < tol {
            return x;
        }
        if fx * fb < 0.0 {
            a = b;
            fa = fb;
            b = x;
            fb = fx;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            b = x;
            fb = fx;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (a + b)
}

/// The rotor in first-order form `y = [q, q̇]`, `ẏ = [q̇, M⁻¹(Q(t) − K(q, t) − D q̇)]`: the
/// shared form's fixed-size fast path.
type RotorOde = FixedFirstOrderForm<DrivenRotor, 5>;

/// What the excitation of one point is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// Periodic with period `period` (s); `lock` = `Some(q)` for both excitations at
    /// `ω/Ω = p/q`.
    Periodic { period: f64, lock: Option<u64> },
    /// Both excitations, quasi-periodic (or of a period beyond the window limit).
    Torus,
}

impl Kind {
    /// The kind of a point at support frequency `omega` and spin `spin` (rad/s), with the
    /// unbalance and the support vibration active or not: periodic with one excitation, locked
    /// when the ratio is `p/q` with `q ≤ lock_max_denominator` and a common period within
    /// `max_window_periods` periods of the slower excitation, a torus otherwise.
    fn of(omega: f64, spin: f64, unbalance: bool, support: bool, opts: &SteadyOptions) -> Self {
        if !unbalance {
            return Kind::Periodic {
                period: 2.0 * PI / omega,
                lock: None,
            };
        }
        if !support {
            return Kind::Periodic {
                period: 2.0 * PI / spin,
                lock: None,
            };
        }
        let slow = (2.0 * PI / omega).max(2.0 * PI / spin);
        match locked_ratio(omega, spin, opts.max_window_periods * slow) {
            Some((_, q)) if q <= opts.lock_max_denominator => Kind::Periodic {
                period: q as f64 * 2.0 * PI / spin,
                lock: Some(q),
            },
            _ => Kind::Torus,
        }
    }
}

/// The exact ratio `ω/Ω = p/q` (to 1e-9), if its common period is at most `max_len` (s).
fn locked_ratio(omega: f64, spin: f64, max_len: f64) -> Option<(u64, u64)> {
    let r = omega / spin;
    let (mut h0, mut h1) = (0.0_f64, 1.0_f64);
    let (mut k0, mut k1) = (1.0_f64, 0.0_f64);
    let mut x = r;
    for _ in 0..40 {
        let a = x.floor();
        let (h, k) = (a * h1 + h0, a * k1 + k0);
        (h0, h1, k0, k1) = (h1, h, k1, k);
        if k * 2.0 * PI / spin > max_len {
            return None;
        }
        if h >= 1.0 && (k * r - h).abs() <= 1e-9 * h {
            return Some((h as u64, k as u64));
        }
        let frac = x - a;
        if frac < 1e-12 {
            return None;
        }
        x = 1.0 / frac;
    }
    None
}

/// Largest gap (degrees) of the support phases `ω t_k` at the `n` revolutions `t_k = 2πk/Ω`.
pub fn phase_gap_deg(omega: f64, spin: f64, n: usize) -> f64 {
    let r = omega / spin;
    let mut ph: Vec<f64> = (0..n.max(1))
        .map(|k| (k as f64 * r).rem_euclid(1.0))
        .collect();
    ph.sort_by(f64::total_cmp);
    let mut gap = 1.0 - ph[ph.len() - 1] + ph[0];
    for w in ph.windows(2) {
        gap = gap.max(w[1] - w[0]);
    }
    360.0 * gap
}

/// The slowest decay rate σ (1/s) of `system` linearised at `q` (tangent stiffness there) at
/// its drive's spin: `min −Re s` over the roots of `M s² + D s + K = 0`.
pub fn slowest_decay_rate(rotor: &DrivenRotor, t: f64, q: &Vec5) -> f64 {
    let (_, k) = rotor.force_and_stiffness5(t, q);
    let system = rotor.system();
    let modes = crate::analysis::modes::modes_of_matrices(
        system.mass_matrix(),
        &rotor.velocity_matrix5(),
        &k,
        system.omega1(),
    );
    let slowest = modes.map_or(f64::INFINITY, |m| {
        m.modes
            .iter()
            .map(|m| -m.eigenvalue.0)
            .fold(f64::INFINITY, f64::min)
    });
    if slowest.is_finite() {
        slowest.max(0.0)
    } else {
        // no oscillatory mode: the viscous rate of the rigid body
        system.damping() / (2.0 * system.rotor().total_mass_kg())
    }
}

/// Estimated p2p error of every coordinate from the changes `d_max`, `d_min` of the extremes
/// and `d_sec` of the section state between two windows, for a decay ratio `rho` per window.
fn remaining_error(d_max: &Vec5, d_min: &Vec5, d_sec: &Vec5, rho: f64) -> Vec5 {
    let f = rho / (1.0 - rho);
    std::array::from_fn(|i| (d_max[i] + d_min[i]).max(2.0 * d_sec[i]) * f)
}

/// `max_i e_i / max(p2p_i, floor · max_j p2p_j)`.
fn relative_error(e: &Vec5, p2p: &Vec5, floor: f64) -> f64 {
    let top = p2p.iter().copied().fold(0.0, f64::max);
    (0..5)
        .map(|i| {
            let r = p2p[i].max(floor * top);
            if r > 0.0 {
                e[i] / r
            } else if e[i] == 0.0 {
                0.0
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max)
}

/// How a window differs from the one before: the changes of its maxima and minima and, with a
/// stroboscopic `section`, the position-equivalent change of the state at its end (m; zero
/// without); `w_ref` (rad/s) weighs the velocities.
fn window_change(
    ext: &Extrema,
    prev: &Extrema,
    y: &[f64; 10],
    y_prev: &[f64; 10],
    section: bool,
    w_ref: f64,
) -> (Vec5, Vec5, Vec5) {
    let d_max: Vec5 = std::array::from_fn(|i| (ext.max[i] - prev.max[i]).abs());
    let d_min: Vec5 = std::array::from_fn(|i| (ext.min[i] - prev.min[i]).abs());
    let d_sec: Vec5 = if section {
        let dy: [f64; 10] = std::array::from_fn(|i| y[i] - y_prev[i]);
        state_error(&dy, w_ref)
    } else {
        [0.0; 5]
    };
    (d_max, d_min, d_sec)
}

/// A point's position-equivalent size of a state difference: `|Δq_i| + |Δv_i| / w`.
fn state_error(dy: &[f64], w: f64) -> Vec5 {
    std::array::from_fn(|i| dy[i].abs() + dy[5 + i].abs() / w)
}

/// Integrates one rotor at a sequence of frequencies: owns the integrators and the first-order
/// forms, so a sweep allocates once.
pub struct SteadyStateRunner {
    form: RotorOde,
    integrator: Dop853,
    map: PeriodMap<DrivenRotor>,
    opts: SteadyOptions,
    last_h: Option<f64>,
}

/// A periodic point solved by shooting, one relative phase.
struct Shot {
    orbit: PeriodicOrbit,
    ext: Extrema,
    error: Vec5,
}

impl SteadyStateRunner {
    /// A runner for `system` (cloned) at its configured spin, with `opts`.
    pub fn new(system: &RotorBearingSystem, opts: SteadyOptions) -> Self {
        Self::with_spin(system, system.spin(), opts)
    }

    /// A runner for `system` (cloned) at spin `spin_rad_s` (rad/s), with `opts`.
    pub fn with_spin(system: &RotorBearingSystem, spin_rad_s: f64, opts: SteadyOptions) -> Self {
        let drive = Drive {
            spin_rad_s,
            ..Drive::configured(system)
        };
        let integrator = Dop853::new(
            10,
            Dop853Options {
                rtol: opts.rtol,
                atol: opts.atol,
                ..Default::default()
            },
        );
        let shooting = ShootingOptions {
            rtol: opts.rtol,
            atol: opts.atol,
            ..Default::default()
        };
        SteadyStateRunner {
            form: RotorOde::new(DrivenRotor::new(system, drive)),
            integrator,
            map: PeriodMap::new(DrivenRotor::new(system, drive), &shooting),
            opts,
            last_h: None,
        }
    }

    /// The system being integrated.
    pub fn system(&self) -> &RotorBearingSystem {
        self.form.system().system()
    }

    fn set_support(&mut self, omega: f64, phase: f64) {
        for sys in [self.form.system_mut(), self.map.system_mut()] {
            let drive = Drive {
                support_frequency_rad_s: omega,
                support_phase_rad: phase,
                ..*sys.drive()
            };
            sys.set_drive(drive);
        }
    }

    /// Steady response at `omega` (rad/s) from `start`. The support phase is chosen so that
    /// `sin(ωt + ψ)` continues `start`'s excitation without a jump.
    pub fn run(&mut self, omega: f64, start: &RunState) -> SteadyResult {
        self.run_pulsed(omega, start, &mut Quiet)
    }

    /// [`SteadyStateRunner::run`], with `pulse` called after every accepted step of every
    /// integration; when it stops, the run ends at once with [`Failure::Stopped`]. The pulse
    /// does not change the result of a run it lets finish.
    pub fn run_pulsed(
        &mut self,
        omega: f64,
        start: &RunState,
        pulse: &mut dyn Pulse,
    ) -> SteadyResult {
        let phase = if start.omega.is_finite() {
            start.support_phase + (start.omega - omega) * start.t
        } else {
            start.support_phase
        };
        self.set_support(omega, phase);
        self.last_h = start.step_hint_s;
        let sys = self.form.system();
        let spin = sys.spin();
        let unbalance = sys.unbalance_active();
        let support = sys.system().support_vibration_active();
        let tw = window_length(spin, omega, unbalance, &self.opts);
        let kind = Kind::of(omega, spin, unbalance, support, &self.opts);
        let q_start: Vec5 = std::array::from_fn(|i| start.y[i]);
        let sigma = slowest_decay_rate(sys, start.t, &q_start);
        let min_time = if sigma > 0.0 && sigma.is_finite() {
            self.opts.min_decay_times / sigma
        } else {
            f64::INFINITY
        };
        let evals0 = self.form.force_evaluations + self.map.evaluations();
        let mut note = None;
        let mut from = *start;
        if let (Kind::Periodic { period, lock }, true) = (kind, self.opts.shooting) {
            // Newton from the state the sweep brings; where it fails (a guess outside its
            // basin), march a time constant closer and try again.
            for attempt in 0..3 {
                let shot = self.shoot_family(
                    omega, phase, period, lock, &from, tw, sigma, min_time, pulse,
                );
                match shot {
                    Ok(mut r) => {
                        r.simulated_s += from.t - start.t;
                        r.rhs_evaluations =
                            self.form.force_evaluations + self.map.evaluations() - evals0;
                        if attempt > 0 {
                            r.diagnostics.note = Some(format!(
                                "shooting converged after {:.4} s of marching",
                                from.t - start.t
                            ));
                        }
                        return r;
                    }
                    Err(why) => note = Some(why.to_string()),
                }
                self.set_support(omega, phase);
                let advance = (min_time.min(1e3 * period) / period).ceil().max(1.0) * period;
                let (mut t, mut y) = (from.t, from.y);
                if self
                    .integrate_span(&mut t, &mut y, advance, |_| {}, pulse)
                    .is_err()
                {
                    from = *start;
                    break;
                }
                from = RunState {
                    t,
                    y,
                    step_hint_s: self.last_h,
                    ..from
                };
            }
        }
        let (section, tw) = match kind {
            Kind::Periodic { period, .. } => {
                (Some(period), (tw / period).round().max(1.0) * period)
            }
            Kind::Torus => (None, self.torus_window(spin, omega)),
        };
        // windows of at least an eighth of the minimum time: max_windows then spans several
        // time constants however light the damping
        let tw = match section {
            Some(p) if min_time.is_finite() => tw.max((min_time / 8.0 / p).ceil() * p),
            _ => tw,
        };
        let mut r = self.march(omega, phase, &from, tw, section, sigma, min_time, pulse);
        r.simulated_s += from.t - start.t;
        if let Kind::Torus = kind {
            r.diagnostics.method = Method::Torus;
            let n = (r.window_s * spin / (2.0 * PI)).round() as usize;
            r.diagnostics.phase_resolution_deg = Some(phase_gap_deg(omega, spin, n));
        }
        r.diagnostics.note = note;
        r.rhs_evaluations = self.form.force_evaluations + self.map.evaluations() - evals0;
        r
    }

    /// The torus window: whole near-common periods, at least `window_periods` periods of the
    /// slower excitation and enough revolutions that the support phases at the revolutions
    /// leave no gap above the phase resolution (lengthened until they do, within
    /// `max_window_periods` periods or twice the shortest such window; a rational ratio of
    /// order `q` cannot do better than `360°/q`).
    fn torus_window(&self, spin: f64, omega: f64) -> f64 {
        let o = &self.opts;
        let slow = (2.0 * PI / omega).max(2.0 * PI / spin);
        let revolution = 2.0 * PI / spin;
        let revolutions = (360.0 / o.phase_resolution_deg).ceil();
        let mut min_len = (o.window_periods * slow).max(revolutions * revolution);
        let max_len = (o.max_window_periods * slow).max(2.0 * min_len);
        let mut best: Option<(f64, f64)> = None;
        loop {
            let w = common_window(omega, spin, min_len, max_len);
            let gap = phase_gap_deg(omega, spin, (w / revolution).round() as usize);
            if gap <= o.phase_resolution_deg {
                return w;
            }
            if best.is_none_or(|(g, _)| gap < g - 1e-9) {
                best = Some((gap, w));
            }
            if min_len >= max_len {
                return best.map_or(w, |(_, w)| w);
            }
            min_len = (min_len * 1.25).min(max_len);
        }
    }

    /// Shooting at every relative phase of the family (one without a lock); `Err` with the
    /// reason to march instead.
    #[allow(clippy::too_many_arguments)]
    fn shoot_family(
        &mut self,
        omega: f64,
        phase: f64,
        period: f64,
        lock: Option<u64>,
        start: &RunState,
        tw: f64,
        sigma: f64,
        min_time: f64,
        pulse: &mut dyn Pulse,
    ) -> Result<SteadyResult, Failure> {
        let phases = lock.map_or(1, |q| {
            (360.0 / (q as f64 * self.opts.phase_resolution_deg))
                .ceil()
                .max(1.0) as usize
        });
        let w_ref = 2.0 * PI / period;
        self.map.set_step_hint(self.last_h);
        let first = self.shoot(start.t, period, &start.y, None, w_ref, pulse)?;
        let stability = OrbitStability {
            stable: first.orbit.max_multiplier() < 1.0,
            max_multiplier: first.orbit.max_multiplier(),
        };
        if !stability.stable {
            return Err(Failure::UnstableOrbit {
                max_multiplier: stability.max_multiplier,
            });
        }
        let end_y: [f64; 10] = first.orbit.y0.as_slice().try_into().expect("state of 10");
        let end_h = self.map.step_hint();
        let mut iterations = first.orbit.iterations;
        let mut ext = first.ext;
        let mut error = first.error;
        let mut p2p_min = first.ext.p2p();
        let mut p2p_max = p2p_min;
        let mut chord = first.orbit.monodromy.clone();
        let mut guess = first.orbit.y0.clone();
        let dpsi = lock.map_or(0.0, |q| 2.0 * PI / (q as f64 * phases as f64));
        for j in 1..phases {
            self.set_support(omega, phase + j as f64 * dpsi);
            let shot = self
                .shoot(start.t, period, &guess, Some(&chord), w_ref, pulse)
                .map_err(|e| Failure::RelativePhase {
                    phase: j,
                    phases,
                    source: Box::new(e),
                })?;
            iterations += shot.orbit.iterations;
            ext = ext.union(&shot.ext);
            let p = shot.ext.p2p();
            for i in 0..5 {
                error[i] = error[i].max(shot.error[i]);
                p2p_min[i] = p2p_min[i].min(p[i]);
                p2p_max[i] = p2p_max[i].max(p[i]);
            }
            if shot.orbit.tangent_iterations > 0 {
                chord = shot.orbit.monodromy.clone();
            }
            guess = shot.orbit.y0;
        }
        self.set_support(omega, phase);
        self.last_h = end_h;
        let p2p = ext.p2p();
        let spread: Vec5 = std::array::from_fn(|i| p2p_max[i] - p2p_min[i]);
        Ok(SteadyResult {
            omega_rad_s: omega,
            p2p_m: p2p,
            min_m: ext.min,
            max_m: ext.max,
            mean_m: first.ext.mean(),
            rms_m: first.ext.rms(),
            outcome: Outcome::Steady,
            windows: iterations,
            window_s: tw,
            simulated_s: iterations as f64 * period,
            rhs_evaluations: 0,
            end: RunState {
                t: start.t + period,
                y: end_y,
                support_phase: phase,
                omega,
                step_hint_s: end_h,
            },
            diagnostics: Diagnostics {
                method: Method::Shooting,
                error_estimate: relative_error(&error, &p2p, self.opts.error_floor),
                error_m: error,
                stability: Some(stability),
                phases,
                phase_spread: lock.map(|_| relative_error(&spread, &p2p, self.opts.error_floor)),
                phase_resolution_deg: lock.map(|_| dpsi.to_degrees()),
                decay_rate_1_s: sigma,
                min_time_s: min_time,
                note: None,
            },
        })
    }

    /// One periodic orbit by shooting, accepted when its estimated p2p error is a tenth of
    /// the tolerance (the estimate is first order, the iteration quadratic).
    fn shoot(
        &mut self,
        t0: f64,
        period: f64,
        guess: &[f64],
        chord: Option<&[f64]>,
        w_ref: f64,
        pulse: &mut dyn Pulse,
    ) -> Result<Shot, Failure> {
        let bound = self.opts.displacement_bound_m;
        let (tol, floor) = (self.opts.tolerance, self.opts.error_floor);
        let shooting = ShootingOptions {
            rtol: self.opts.rtol,
            atol: self.opts.atol,
            ..Default::default()
        };
        let ext = std::cell::RefCell::new(Extrema::new(&guess[..5]));
        let mut accepted: Option<(Extrema, Vec5)> = None;
        let mut stopped = false;
        let orbit = self.map.solve(
            t0,
            period,
            guess,
            chord,
            &shooting,
            |y| *ext.borrow_mut() = Extrema::new(&y[..5]),
            |step| {
                if step.y()[..5].iter().any(|q| q.abs() > bound) {
                    return Control::Stop;
                }
                if pulse.beat() == Flow::Stop {
                    stopped = true;
                    return Control::Stop;
                }
                ext.borrow_mut().add_step(step);
                Control::Continue
            },
            |_, delta| {
                let e = ext.borrow();
                let err: Vec5 = state_error(delta, w_ref).map(|d| 2.0 * d);
                let ok = relative_error(&err, &e.p2p(), floor) <= 0.1 * tol;
                if ok {
                    accepted = Some((*e, err));
                }
                ok
            },
        );
        let orbit = match orbit {
            Err(_) if stopped => return Err(Failure::Stopped),
            other => other?,
        };
        let (ext, error) = accepted.expect("an accepted orbit has its extremes");
        Ok(Shot { orbit, ext, error })
    }

    /// Time marching with the first-order steady-state test (see the module documentation);
    /// `section` is the excitation period for periodic points (stroboscopic differences).
    #[allow(clippy::too_many_arguments)]
    fn march(
        &mut self,
        omega: f64,
        phase: f64,
        start: &RunState,
        tw: f64,
        section: Option<f64>,
        sigma: f64,
        min_time: f64,
        pulse: &mut dyn Pulse,
    ) -> SteadyResult {
        let (tol, floor) = (self.opts.tolerance, self.opts.error_floor);
        let rho_model = (-sigma * tw).exp();
        let w_ref = section.map_or(omega, |p| 2.0 * PI / p);
        let mut t = start.t;
        let mut y = start.y;
        let mut previous: Option<(Extrema, [f64; 10])> = None;
        let mut last_change: Option<f64> = None;
        let mut last = Extrema::new(&y[..5]);
        let mut outcome = Outcome::NotSteady;
        let mut windows = 0;
        let mut error = [f64::INFINITY; 5];
        let mut good = (t, y);
        while windows < self.opts.max_windows {
            windows += 1;
            match self.window(&mut t, &mut y, tw, pulse) {
                Ok(ext) => {
                    good = (t, y);
                    last = ext;
                    if let Some((prev, y_prev)) = &previous {
                        let (d_max, d_min, d_sec) =
                            window_change(&ext, prev, &y, y_prev, section.is_some(), w_ref);
                        let change = (0..5)
                            .map(|i| d_max[i] + d_min[i] + d_sec[i])
                            .fold(0.0, f64::max);
                        let rho_obs = last_change.map(|c| if c > 0.0 { change / c } else { 0.0 });
                        last_change = Some(change);
                        let p2p = ext.p2p();
                        let (rho, strict) = match rho_obs {
                            Some(r) if r >= 1.0 => (rho_model, 0.1),
                            Some(r) => (rho_model.max(r), 1.0),
                            None => (rho_model, 1.0),
                        };
                        if rho < 1.0 {
                            error = remaining_error(&d_max, &d_min, &d_sec, rho);
                            if t - start.t >= min_time
                                && relative_error(&error, &p2p, floor) <= strict * tol
                            {
                                outcome = Outcome::Steady;
                                break;
                            }
                        } else {
                            error = [f64::INFINITY; 5];
                        }
                    }
                    previous = Some((ext, y));
                }
                Err(msg) => {
                    outcome = Outcome::Failed(msg);
                    self.last_h = None;
                    break;
                }
            }
        }
        let (t_end, y_end) = good;
        let p2p = last.p2p();
        SteadyResult {
            omega_rad_s: omega,
            p2p_m: p2p,
            min_m: last.min,
            max_m: last.max,
            mean_m: last.mean(),
            rms_m: last.rms(),
            outcome,
            windows,
            window_s: tw,
            simulated_s: t_end - start.t,
            rhs_evaluations: 0,
            end: RunState {
                t: t_end,
                y: y_end,
                support_phase: phase,
                omega,
                step_hint_s: self.last_h,
            },
            diagnostics: Diagnostics {
                method: Method::Transient,
                error_estimate: relative_error(&error, &p2p, floor),
                error_m: error,
                decay_rate_1_s: sigma,
                min_time_s: min_time,
                ..Default::default()
            },
        }
    }

    /// Integrates `duration` seconds from `(t, y)` (updated in place), calling `f` on every
    /// accepted step, then `pulse` (a stop ends the integration with [`Failure::Stopped`]);
    /// the run's settings and failure checks apply.
    pub fn integrate_observed(
        &mut self,
        t: &mut f64,
        y: &mut [f64; 10],
        duration: f64,
        mut f: impl FnMut(&DenseStep<'_>),
        pulse: &mut dyn Pulse,
    ) -> Result<(), Failure> {
        self.integrate_span(t, y, duration, |s| f(s), pulse)
            .map(|_| ())
    }

    fn window(
        &mut self,
        t: &mut f64,
        y: &mut [f64; 10],
        tw: f64,
        pulse: &mut dyn Pulse,
    ) -> Result<Extrema, Failure> {
        let mut ext = Extrema::new(&y[..5]);
        self.integrate_span(t, y, tw, |step| ext.add_step(step), pulse)?;
        Ok(ext)
    }

    /// Integrates `duration` s from `(t, y)`, `on_step` then `pulse` after every accepted
    /// step; a displacement beyond the bound or a stopping pulse ends it with its failure.
    fn integrate_span(
        &mut self,
        t: &mut f64,
        y: &mut [f64; 10],
        duration: f64,
        mut on_step: impl FnMut(&DenseStep<'_>),
        pulse: &mut dyn Pulse,
    ) -> Result<(), Failure> {
        let bound = self.opts.displacement_bound_m;
        let mut beyond: Option<(f64, usize, f64)> = None;
        let mut stopped = false;
        self.integrator.options_mut().h_initial = self.last_h;
        let t0 = *t;
        let result = self
            .integrator
            .integrate(&mut self.form, t0, y, t0 + duration, |step| {
                let q = &step.y()[..5];
                if let Some(i) = (0..5).find(|&i| q[i].abs() > bound) {
                    beyond = Some((step.t(), i, q[i]));
                    return Control::Stop;
                }
                on_step(step);
                if pulse.beat() == Flow::Stop {
                    stopped = true;
                    return Control::Stop;
                }
                Control::Continue
            });
        if stopped {
            return Err(Failure::Stopped);
        }
        match result {
            Ok(stats) => {
                if let Some((tb, i, v)) = beyond {
                    return Err(Failure::BeyondBound {
                        coordinate: i,
                        value_m: v,
                        bound_m: bound,
                        t_s: tb,
                    });
                }
                if stats.last_h > 0.0 {
                    self.last_h = Some(stats.last_h);
                }
                *t = t0 + duration;
                Ok(())
            }
            Err(e) => Err(Failure::Integration(e)),
        }
    }
}
