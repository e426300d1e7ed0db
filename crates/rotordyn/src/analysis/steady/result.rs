//! What a steady-state run returns: the result of a point, its diagnostics, outcome and end
//! state.

use crate::model::system::RotorBearingSystem;
use crate::numerics::integrate::IntegrateError;
use crate::numerics::linalg::Vec5;
use crate::numerics::shooting::ShootingError;
use thiserror::Error;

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
    /// A displacement left the bound [`SteadyOptions::displacement_bound_m`](super::SteadyOptions::displacement_bound_m).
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
