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

mod options;
mod result;
mod runner;
mod window;

pub use options::SteadyOptions;
pub use result::{Diagnostics, Failure, Method, OrbitStability, Outcome, RunState, SteadyResult};
pub use runner::SteadyStateRunner;
pub use window::{common_window, phase_gap_deg, slowest_decay_rate, steady_period, window_length};
