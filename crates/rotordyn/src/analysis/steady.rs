//! The steady response at one support-vibration frequency, by time integration (DOP853): the
//! seed paper's own method.
//!
//! # Steady-state test
//! The response to unbalance (Ω) and support vibration (ω) is in general quasi-periodic: its
//! spectrum holds the combination tones `mω + nΩ`, some of them slow. A window must therefore
//! span (nearly) whole cycles of both excitations, so that successive windows sample the same
//! part of the torus. Its length is taken from the continued-fraction convergents `p/q` of
//! `ω/Ω`: `L = p·2π/ω ≈ q·2π/Ω` holds `p` cycles of ω and `q` of Ω, and the residual tone
//! `δ = |qω − pΩ|` makes a tone `mω + nΩ` slip by `n·2π|q r − p|/r` per `L` (`r = ω/Ω`). `L`
//! is repeated to at least `window_periods · T` (`T = max(2π/ω, 2π/Ω)`), at most
//! `max_window_periods · T`, and the first convergent whose window slips by at most 0.02 rad
//! per unit of `n` is used (see [`common_window`]). Without unbalance the window is
//! `window_periods` periods of ω.
//!
//! In each window every coordinate's mean and RMS about the mean are integrated (two-point
//! Gauss on the cubic Hermite interpolant of each step), and its extremes are found exactly on
//! the dense output: besides the step ends, each sign change of a velocity inside a step is
//! located by the Illinois method on the interpolant and the position evaluated there. The
//! point is steady at window `k ≥ 2` when the means and RMS values of windows `k` and `k − 1`
//! agree: `max_i |rms_k,i − rms_{k−1},i| ≤ tol · max_i rms_k,i`, and likewise for the means.
//! (Averages, unlike extremes, settle to a steady value on a quasi-periodic response too: the
//! extreme over a finite window depends on how closely the peaks of the two tones happen to
//! align in it.) The reported peak-to-peak values are taken over the last two windows together.
//! After `max_windows` windows the point is reported *not steady*
//! with its last window. NaN/Inf, a step-size underflow or a displacement beyond
//! `displacement_bound_m` fail the point (the sweep goes on from the last good state).

use crate::model::system::RotorBearingSystem;
use crate::numerics::integrate::{
    Control, DenseStep, Dop853, Dop853Options, IntegrateError, OdeSystem,
};
use crate::numerics::small::{Mat5, Vec5};
use std::f64::consts::PI;

/// Settings of the steady-state computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyOptions {
    /// Relative tolerance of DOP853.
    pub rtol: f64,
    /// Absolute tolerance of DOP853 (m and m/s).
    pub atol: f64,
    /// Minimum window length in periods of the slower excitation.
    pub window_periods: f64,
    /// Maximum window length in periods of the slower excitation.
    pub max_window_periods: f64,
    /// Relative agreement of successive windows' peak-to-peak values.
    pub tolerance: f64,
    /// Windows after which a point is given up as not steady.
    pub max_windows: usize,
    /// A displacement beyond this (m) fails the point.
    pub displacement_bound_m: f64,
}

impl Default for SteadyOptions {
    fn default() -> Self {
        SteadyOptions {
            rtol: 1e-8,
            atol: 1e-12,
            window_periods: 4.0,
            max_window_periods: 64.0,
            tolerance: 1e-3,
            max_windows: 60,
            displacement_bound_m: 1e-3,
        }
    }
}

/// How a point ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Successive windows agreed.
    Steady,
    /// `max_windows` reached without agreement; the last window is reported.
    NotSteady,
    /// The integration failed; the message says why and where.
    Failed(String),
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
pub struct SteadyResult {
    /// Support frequency ω (rad/s).
    pub omega_rad_s: f64,
    /// Peak-to-peak of every coordinate over the last two windows (m).
    pub p2p_m: Vec5,
    /// Minimum of every coordinate over the last two windows (m).
    pub min_m: Vec5,
    /// Maximum of every coordinate over the last two windows (m).
    pub max_m: Vec5,
    /// Mean of every coordinate in the last window (m).
    pub mean_m: Vec5,
    /// RMS about the mean of every coordinate in the last window (m).
    pub rms_m: Vec5,
    /// How the point ended.
    pub outcome: Outcome,
    /// Windows integrated.
    pub windows: usize,
    /// Window length (s).
    pub window_s: f64,
    /// Simulated time spent on this point (s).
    pub simulated_s: f64,
    /// Right-hand-side evaluations spent on this point.
    pub rhs_evaluations: usize,
    /// State at the end (the start of the next point of a sweep).
    pub end: RunState,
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

/// The rotor in first-order form `y = [q, q̇]`, `ẏ = [q̇, M⁻¹(Q(t) − D q̇ − K(q, t))]`, on
/// fixed-size arrays (the generic [`crate::numerics::integrate::FirstOrderForm`] does the same
/// on slices for any [`crate::numerics::SecondOrderSystem`]).
#[derive(Debug, Clone)]
struct RotorOde {
    system: RotorBearingSystem,
    mass_inverse: Mat5,
    velocity: Mat5,
    evaluations: usize,
}

impl RotorOde {
    fn new(system: RotorBearingSystem) -> Self {
        let mut ode = RotorOde {
            system,
            mass_inverse: [[0.0; 5]; 5],
            velocity: [[0.0; 5]; 5],
            evaluations: 0,
        };
        ode.refresh();
        ode
    }

    fn refresh(&mut self) {
        let mut m = [0.0; 25];
        crate::numerics::small::flatten_into(self.system.mass_matrix(), &mut m);
        let inv =
            crate::numerics::linalg::inverse(&m, 5).expect("the mass matrix is positive definite");
        for (i, row) in self.mass_inverse.iter_mut().enumerate() {
            row.copy_from_slice(&inv[5 * i..5 * i + 5]);
        }
        self.velocity = self.system.velocity_matrix_at(self.system.spin());
    }
}

impl OdeSystem for RotorOde {
    fn dim(&self) -> usize {
        10
    }

    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.evaluations += 1;
        let q: &Vec5 = y[..5].try_into().expect("state of 10");
        let v: &Vec5 = y[5..10].try_into().expect("state of 10");
        let f = self.system.force5(t, q);
        let p = self.system.excitation5(t);
        let mut load = [0.0; 5];
        for i in 0..5 {
            let d = &self.velocity[i];
            load[i] =
                p[i] - f[i] - (d[0] * v[0] + d[1] * v[1] + d[2] * v[2] + d[3] * v[3] + d[4] * v[4]);
        }
        dydt[..5].copy_from_slice(v);
        for i in 0..5 {
            let m = &self.mass_inverse[i];
            dydt[5 + i] =
                m[0] * load[0] + m[1] * load[1] + m[2] * load[2] + m[3] * load[3] + m[4] * load[4];
        }
    }
}

/// Integrates one rotor at a sequence of frequencies: owns the integrator and the first-order
/// form, so a sweep allocates once.
pub struct SteadyStateRunner {
    form: RotorOde,
    integrator: Dop853,
    opts: SteadyOptions,
    last_h: Option<f64>,
}

impl SteadyStateRunner {
    /// A runner for `system` (cloned) with `opts`.
    pub fn new(system: &RotorBearingSystem, opts: SteadyOptions) -> Self {
        let integrator = Dop853::new(
            10,
            Dop853Options {
                rtol: opts.rtol,
                atol: opts.atol,
                ..Default::default()
            },
        );
        SteadyStateRunner {
            form: RotorOde::new(system.clone()),
            integrator,
            opts,
            last_h: None,
        }
    }

    /// The system being integrated.
    pub fn system(&self) -> &RotorBearingSystem {
        &self.form.system
    }

    /// Steady response at `omega` (rad/s) from `start`. The support phase is chosen so that
    /// `sin(ωt + ψ)` continues `start`'s excitation without a jump.
    pub fn run(&mut self, omega: f64, start: &RunState) -> SteadyResult {
        let phase = if start.omega.is_finite() {
            start.support_phase + (start.omega - omega) * start.t
        } else {
            start.support_phase
        };
        self.last_h = start.step_hint_s;
        let sys = &mut self.form.system;
        sys.set_support_frequency(omega);
        sys.set_support_phase(phase);
        let unbalance = sys.unbalance_active();
        let tw = window_length(sys.spin(), omega, unbalance, &self.opts);
        let evals0 = self.form.evaluations;
        let mut t = start.t;
        let mut y = start.y;
        let mut previous: Option<Extrema> = None;
        let mut last = Extrema::new(&y[..5]);
        let mut outcome = Outcome::NotSteady;
        let mut windows = 0;
        let mut good = (t, y);
        while windows < self.opts.max_windows {
            windows += 1;
            match self.window(&mut t, &mut y, tw) {
                Ok(ext) => {
                    good = (t, y);
                    last = match &previous {
                        Some(prev) => ext.union(prev),
                        None => ext,
                    };
                    let mut steady = false;
                    if let Some(prev) = previous {
                        let (rms, prev_rms) = (ext.rms(), prev.rms());
                        let (mean, prev_mean) = (ext.mean(), prev.mean());
                        let scale = rms.iter().copied().fold(0.0, f64::max);
                        let change = (0..5)
                            .map(|i| {
                                (rms[i] - prev_rms[i])
                                    .abs()
                                    .max((mean[i] - prev_mean[i]).abs())
                            })
                            .fold(0.0, f64::max);
                        steady = change <= self.opts.tolerance * scale;
                    }
                    previous = Some(ext);
                    if steady {
                        outcome = Outcome::Steady;
                        break;
                    }
                }
                Err(msg) => {
                    outcome = Outcome::Failed(msg);
                    self.last_h = None;
                    break;
                }
            }
        }
        let (t_end, y_end) = good;
        let last_window = previous.unwrap_or(last);
        SteadyResult {
            omega_rad_s: omega,
            p2p_m: last.p2p(),
            min_m: last.min,
            max_m: last.max,
            mean_m: last_window.mean(),
            rms_m: last_window.rms(),
            outcome,
            windows,
            window_s: tw,
            simulated_s: t_end - start.t,
            rhs_evaluations: self.form.evaluations - evals0,
            end: RunState {
                t: t_end,
                y: y_end,
                support_phase: phase,
                omega,
                step_hint_s: self.last_h,
            },
        }
    }

    /// Integrates `duration` seconds from `(t, y)` (updated in place), calling `f` on every
    /// accepted step; the run's settings and failure checks apply.
    pub fn integrate_observed(
        &mut self,
        t: &mut f64,
        y: &mut [f64; 10],
        duration: f64,
        mut f: impl FnMut(&DenseStep<'_>),
    ) -> Result<(), String> {
        self.integrate_span(t, y, duration, |s| f(s)).map(|_| ())
    }

    fn window(&mut self, t: &mut f64, y: &mut [f64; 10], tw: f64) -> Result<Extrema, String> {
        let mut ext = Extrema::new(&y[..5]);
        self.integrate_span(t, y, tw, |step| ext.add_step(step))?;
        Ok(ext)
    }

    fn integrate_span(
        &mut self,
        t: &mut f64,
        y: &mut [f64; 10],
        duration: f64,
        mut on_step: impl FnMut(&DenseStep<'_>),
    ) -> Result<(), String> {
        let bound = self.opts.displacement_bound_m;
        let mut beyond: Option<(f64, usize, f64)> = None;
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
                Control::Continue
            });
        match result {
            Ok(stats) => {
                if let Some((tb, i, v)) = beyond {
                    return Err(format!(
                        "displacement q[{i}] = {v:.3e} m beyond the bound {bound:.3e} m at t = {tb:.6} s"
                    ));
                }
                if stats.last_h > 0.0 {
                    self.last_h = Some(stats.last_h);
                }
                *t = t0 + duration;
                Ok(())
            }
            Err(e) => Err(describe(&e)),
        }
    }
}

fn describe(e: &IntegrateError) -> String {
    format!("integration failed: {e}")
}
