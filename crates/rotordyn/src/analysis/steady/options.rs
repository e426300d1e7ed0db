//! The settings of a steady-state computation and their bounds.

use crate::analysis::options::{non_negative, positive, InvalidOption};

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
    /// A point not within it after `max_windows` windows is [`Outcome::NotSteady`](super::Outcome::NotSteady).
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
