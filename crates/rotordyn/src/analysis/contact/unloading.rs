//! The contact-loss boundary at one frequency: the smallest scale of one excitation at which
//! the first ball unloads, on periodic harmonic-balance solutions.
//!
//! The scaled excitation drives the rotor alone (the other one switched off, so that the
//! steady state is periodic), with its amplitude — the support acceleration `A_Π`, or the
//! unbalance eccentricity — multiplied by `s`. From `s₀ = initial_scale` (Newton from the
//! linear response) the solution is continued in `s` by steps of `×step_ratio` (Newton from
//! the previous solution) until the smallest signed deflection of any ball over the period,
//! [`ContactMetrics::min_deflection_m`](super::ContactMetrics::min_deflection_m), which is
//! smooth in `s`, changes sign; the bracket is then closed by the Illinois method (regula falsi
//! with the stale end's value halved) on that deflection to `relative_tolerance`, every solve
//! starting from the solution at the loaded end. Never a blind grid of amplitudes.
//!
//! # References
//! - M. Dowell, P. Jarratt, *A modified regula falsi method for computing the root of an
//!   equation*, BIT 11 (1971) 168–174 (the Illinois method).

use super::{contact_metrics_of_harmonic_balance, ContactSampling, HarmonicSeries};
use crate::analysis::frc::{FrcError, FrcSweep, RotorHbm};
use crate::model::system::{RotorBearingSystem, Spin};
use crate::model::ModelError;
use crate::numerics::hbm::harmonic_balance::HbmError;
use crate::numerics::hbm::HarmonicBalance;
use thiserror::Error;

/// Which excitation [`unloading_scale`] scales.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ScaledExcitation {
    /// The support vibration `A_Π` at the support frequency ω (the unbalance switched off).
    SupportVibration,
    /// The unbalance at the spin Ω (the support vibration switched off).
    Unbalance,
}

/// Settings of [`unloading_scale`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct UnloadingOptions {
    /// Harmonics of the periodic solutions.
    pub harmonics: usize,
    /// AFT oversampling.
    pub oversampling: usize,
    /// Scale the continuation starts from.
    pub initial_scale: f64,
    /// Ratio of successive scales while no ball has unloaded (> 1).
    pub step_ratio: f64,
    /// Largest scale tried: beyond it the answer is "no unloading".
    pub max_scale: f64,
    /// Width of the final bracket relative to the scale.
    pub relative_tolerance: f64,
    /// Sampling of each solution's contact figures.
    pub sampling: ContactSampling,
}

impl Default for UnloadingOptions {
    /// 20 harmonics, oversampling 4, from 0.01 by ×1.5 up to 1000, to 1e-4.
    fn default() -> Self {
        UnloadingOptions {
            harmonics: 20,
            oversampling: 4,
            initial_scale: 0.01,
            step_ratio: 1.5,
            max_scale: 1e3,
            relative_tolerance: 1e-4,
            sampling: ContactSampling::default(),
        }
    }
}

/// Why [`unloading_scale`] found no boundary.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum UnloadingError {
    /// The scaled system is invalid.
    #[error("the scaled system: {0}")]
    Model(#[from] ModelError),
    /// The case is not a periodic harmonic-balance case (rotating cage, linear supports, …).
    #[error("{0}")]
    Setup(#[from] FrcError),
    /// The support is linear: no balls to unload.
    #[error("linear supports have no balls to unload")]
    LinearSupport,
    /// Newton failed at a scale, even from a solution a step closer.
    #[error("no periodic solution at scale {scale:e}: {source}")]
    NoSolution {
        /// The scale (1 = the configured amplitude).
        scale: f64,
        /// The Newton failure.
        source: HbmError,
    },
}

/// The scaled system: the other excitation off, the scaled one multiplied by `scale`.
fn scaled_system(
    base: &RotorBearingSystem,
    which: ScaledExcitation,
    frequency: f64,
    scale: f64,
) -> Result<RotorBearingSystem, ModelError> {
    let mut spec = base.spec().clone();
    match which {
        ScaledExcitation::SupportVibration => {
            spec.unbalance_eccentricity_m = 0.0;
            spec.support_acceleration_m_s2 = spec.support_acceleration_m_s2.map(|a| a * scale);
        }
        ScaledExcitation::Unbalance => {
            spec.support_acceleration_m_s2 = [0.0; 5];
            spec.unbalance_eccentricity_m *= scale;
            spec.spin = Spin::RadPerS(frequency);
        }
    }
    RotorBearingSystem::new(&spec)
}

/// Solves the periodic solution at `scale` from the guess `x` (overwritten) and returns its
/// smallest signed ball deflection (m).
fn min_deflection(
    base: &RotorBearingSystem,
    which: ScaledExcitation,
    frequency: f64,
    scale: f64,
    x: &mut Option<Vec<f64>>,
    opts: &UnloadingOptions,
) -> Result<f64, UnloadingError> {
    let system = scaled_system(base, which, frequency, scale)?;
    let sweep = match which {
        ScaledExcitation::SupportVibration => FrcSweep::Frequency,
        ScaledExcitation::Unbalance => FrcSweep::Spin,
    };
    let mut hb = HarmonicBalance::new(
        RotorHbm::new(&system, sweep)?,
        opts.harmonics,
        opts.oversampling,
    );
    let force = system
        .preload()
        .ok_or(UnloadingError::LinearSupport)?
        .force_n;
    hb.set_residual_scale(force);
    let fail = |source| UnloadingError::NoSolution { scale, source };
    let mut guess = match x.take() {
        Some(g) => g,
        None => hb.linearized_guess(frequency).map_err(fail)?,
    };
    hb.solve(&mut guess, frequency, 1e-10, 50).map_err(fail)?;
    let series = HarmonicSeries {
        coefficients: &guess,
        harmonics: opts.harmonics,
        frequency_rad_s: frequency,
    };
    let spin = match which {
        ScaledExcitation::SupportVibration => system.spin(),
        ScaledExcitation::Unbalance => frequency,
    };
    let m = contact_metrics_of_harmonic_balance(&system, spin, &series, opts.sampling)
        .ok_or(UnloadingError::LinearSupport)?;
    *x = Some(guess);
    Ok(m[0].min_deflection_m.min(m[1].min_deflection_m))
}

/// The smallest scale `s` (1 = the configured amplitude) of the excitation `which` alone at
/// frequency `frequency_rad_s` (ω for the support vibration, Ω for the unbalance) at which a
/// ball of either bearing unloads on the periodic harmonic-balance solution (see the module
/// documentation); `Ok(None)` if none unloads up to `opts.max_scale`.
///
/// Follows one branch of solutions from the small-amplitude one: past a fold of the response
/// curve in the amplitude the branch it follows is the one continued from below.
pub fn unloading_scale(
    system: &RotorBearingSystem,
    frequency_rad_s: f64,
    which: ScaledExcitation,
    opts: &UnloadingOptions,
) -> Result<Option<f64>, UnloadingError> {
    let w = frequency_rad_s;
    let mut x = None;
    let mut lo = (
        opts.initial_scale,
        min_deflection(system, which, w, opts.initial_scale, &mut x, opts)?,
    );
    if lo.1 <= 0.0 {
        return Ok(Some(opts.initial_scale));
    }
    let mut x_lo = x.clone();
    let hi = loop {
        let s = lo.0 * opts.step_ratio;
        if s > opts.max_scale * opts.step_ratio {
            return Ok(None);
        }
        let d = min_deflection(system, which, w, s, &mut x, opts)?;
        if d <= 0.0 {
            break (s, d);
        }
        lo = (s, d);
        x_lo = x.clone();
    };
    Ok(Some(illinois(lo, hi, opts.relative_tolerance, |s| {
        let mut x = x_lo.clone();
        min_deflection(system, which, w, s, &mut x, opts)
    })?))
}

/// The Illinois method on `f` over the bracket `lo = (s, f > 0)`, `hi = (s, f ≤ 0)`, to a
/// bracket width of `tol · s_hi`; returns the last estimate.
fn illinois(
    mut lo: (f64, f64),
    mut hi: (f64, f64),
    tol: f64,
    mut f: impl FnMut(f64) -> Result<f64, UnloadingError>,
) -> Result<f64, UnloadingError> {
    let mut side = 0i8;
    let mut s = hi.0;
    for _ in 0..100 {
        if (hi.0 - lo.0).abs() <= tol * hi.0.abs() {
            break;
        }
        s = (lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1);
        if !(s > lo.0.min(hi.0) && s < lo.0.max(hi.0)) {
            s = 0.5 * (lo.0 + hi.0);
        }
        let v = f(s)?;
        if v > 0.0 {
            lo = (s, v);
            if side == -1 {
                hi.1 *= 0.5;
            }
            side = -1;
        } else {
            hi = (s, v);
            if side == 1 {
                lo.1 *= 0.5;
            }
            side = 1;
        }
    }
    Ok(s)
}
