//! The files the commands write, shared between them: one module per artefact family (the
//! sweep's table, JSON and charts; the harmonic-balance curve; the torus; the resonances; the
//! Campbell diagram; the orbits). A command parses its flags, calls the engine and writes its
//! results with these; no command imports another.

pub mod campbell;
pub mod frc;
pub mod orbit;
pub mod poincare;
pub mod resonances;
pub mod stream;
pub mod sweep;
pub mod torus;

/// Coordinate names in q order, as in the seed paper (x_A = x1/z0, …, z_A = z/z0).
pub use rotordyn::model::COORDINATE_NAMES as COORDS;
