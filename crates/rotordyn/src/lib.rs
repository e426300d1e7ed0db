//! # rotordyn — nonlinear dynamics of a rigid rotor on preloaded ball bearings
//!
//! The engine of the `rotordyn` tool: the physics of a rigid shaft with one eccentric disk on
//! two axially preloaded angular-contact ball bearings, and the numerical methods that answer
//! a rotordynamicist's questions about it. It has no I/O dependencies; the command-line tool
//! (crate `rotordyn-cli`) is a thin layer over it.
//!
//! Four layers, each ignorant of the ones above it, in their real order:
//! - [`numerics`] — generic numerical tools over the [`numerics::SecondOrderSystem`] trait
//!   (`M q̈ + D q̇ + f(q, t) = p(t)`): DOP853 and the one first-order form of the equations
//!   ([`numerics::integrate::second_order`]), shooting, periodic and quasi-periodic harmonic
//!   balance, pseudo-arclength continuation, stability, small dense linear algebra
//!   ([`numerics::linalg`]), elliptic integrals.
//! - [`model`] — the physics, immutable once built, on the numerics' linear algebra: rotor
//!   inertia ([`model::rotor`]), the Hertz contact law, written once ([`model::hertz`]), one
//!   ball bearing ([`model::bearing`]), the preloaded back-to-back pair ([`model::pair`]),
//!   excitation ([`model::excitation`]) and the assembled system ([`model::system`]); the run
//!   state — spin, support frequency and phase — is a [`model::drive::Drive`] held by the
//!   runners.
//! - [`analysis`] — the user's questions as studies, each one call with an options struct that
//!   validates itself and a typed result: modes ([`analysis::modes::modes_study`]), Campbell
//!   diagrams ([`analysis::campbell::campbell_study`]), time-domain sweeps
//!   ([`analysis::sweep::run_sweep`]), harmonic-balance response curves with harmonic
//!   convergence ([`analysis::frc::converge`]) and quasi-periodic tori ([`analysis::torus`]),
//!   both covered by one range-covering driver ([`analysis::curve`]), resonances and orbits.
//!   Every long loop reports to one observer shape ([`analysis::observe`]), which shows
//!   progress, checkpoints and stops it.
//! - [`request`] — what a user asks of each analysis, with one table of bounds and one
//!   `validate()` naming the field: the layer the command line and the Python bindings
//!   translate into.
//!
//! Units are SI throughout (m, kg, s, N, rad). Generalised coordinates are
//! `q = [x1, y1, x2, y2, z]`: the journal centres at bearing A (ζ = 0) and bearing B (ζ = l)
//! relative to the outer rings, and the axial shaft displacement; spin Ω is about +z.
//!
//! ```
//! use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
//! use rotordyn::analysis::modes::modal_analysis;
//!
//! let spec = SystemSpec::paper_default();
//! let system = RotorBearingSystem::new(&spec).unwrap();
//! let modes = modal_analysis(&system, system.spin(), None).unwrap();
//! assert_eq!(modes.modes.len(), 5);
//! // the lowest mode of the preloaded rotor at rest is the axial one
//! assert!(modes.modes.iter().any(|m| m.shape == rotordyn::analysis::modes::ModeShape::Axial));
//! ```
//!
//! # References
//!
//! The seed paper, cited elsewhere in this crate as "the seed paper": *Resonant oscillations
//! of a rotor on axially preloaded ball bearings under the joint action of unbalance and
//! vibration of supports* (Russian title: «Резонансные колебания ротора на шарикоподшипниках с
//! осевым натягом при совместном действии дисбаланса и вибрации опор»; Ukrainian title:
//! «Резонансні коливання ротора на шарикопідшипниках з осьовим натягом при спільній дії
//! дисбалансу і вібрації опор»). The text available to this project names no authors, journal
//! or year; its equations (numbered 1–6 as in the paper), data and figures are what the model
//! follows and what `examples/paper_sweep.rs` computes.
#![warn(missing_docs)]
// Index loops mirror the equations (sums over i, j of small matrices) and read better here.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod model;
pub mod numerics;
pub mod request;
