//! The window arithmetic of time marching: window lengths from the near-common periods of the
//! two excitations, the kind of a point (periodic, locked, torus), phase coverage, the decay
//! rate that sets the convergence test, and the error estimates between windows.

use super::options::SteadyOptions;
use crate::model::drive::DrivenRotor;
use crate::numerics::integrate::extremes::Extrema;
use crate::numerics::linalg::Vec5;
use std::f64::consts::PI;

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

/// What the excitation of one point is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Kind {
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
    pub(super) fn of(
        omega: f64,
        spin: f64,
        unbalance: bool,
        support: bool,
        opts: &SteadyOptions,
    ) -> Self {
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

/// The period (s) of the steady state the runner looks for at support frequency `omega` and
/// spin `spin` (rad/s), with the unbalance and the support vibration active or not: `2π/ω`
/// or `2π/Ω` with one excitation, the common period `2πq/Ω` of a locked ratio `ω/Ω = p/q`;
/// `None` for a torus (see [`super`]).
pub fn steady_period(
    omega: f64,
    spin: f64,
    unbalance: bool,
    support: bool,
    opts: &SteadyOptions,
) -> Option<f64> {
    match Kind::of(omega, spin, unbalance, support, opts) {
        Kind::Periodic { period, .. } => Some(period),
        Kind::Torus => None,
    }
}

/// The exact ratio `ω/Ω = p/q` (to 1e-9), if its common period is at most `max_len` (s).
pub(super) fn locked_ratio(omega: f64, spin: f64, max_len: f64) -> Option<(u64, u64)> {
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
pub(super) fn remaining_error(d_max: &Vec5, d_min: &Vec5, d_sec: &Vec5, rho: f64) -> Vec5 {
    let f = rho / (1.0 - rho);
    std::array::from_fn(|i| (d_max[i] + d_min[i]).max(2.0 * d_sec[i]) * f)
}

/// `max_i e_i / max(p2p_i, floor · max_j p2p_j)`.
pub(super) fn relative_error(e: &Vec5, p2p: &Vec5, floor: f64) -> f64 {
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
pub(super) fn window_change(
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
pub(super) fn state_error(dy: &[f64], w: f64) -> Vec5 {
    std::array::from_fn(|i| dy[i].abs() + dy[5 + i].abs() / w)
}
