//! # rotordyn — nonlinear dynamics of a rigid rotor on preloaded ball bearings
//!
//! The engine of the `rotordyn` tool: the physics of a rigid shaft with one eccentric disk on
//! two axially preloaded angular-contact ball bearings, and the numerical methods that answer
//! a rotordynamicist's questions about it. It has no I/O dependencies; the command-line tool
//! (crate `rotordyn-cli`) is a thin layer over it.
//!
//! Three layers, each ignorant of the one above it:
//! - [`model`] — the physics: rotor inertia ([`model::rotor`]), Hertz point contact
//!   ([`model::hertz`]), one ball bearing ([`model::bearing`]), the preloaded back-to-back pair
//!   ([`model::pair`]), excitation and the assembled system ([`model::system`]).
//! - [`numerics`] — generic numerical tools over the [`numerics::SecondOrderSystem`] trait
//!   (`M q̈ + D q̇ + f(q, t) = p(t)`), small dense linear algebra, elliptic integrals.
//! - [`analysis`] — the user's questions: preload state, static equilibrium, modes, Campbell
//!   diagrams.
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
#![warn(missing_docs)]
// Index loops mirror the equations (sums over i, j of small matrices) and read better here.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod model;
pub mod numerics;
