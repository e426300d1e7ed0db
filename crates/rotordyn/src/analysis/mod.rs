//! The user's questions, answered by combining the model with the numerics: modal analysis and
//! Campbell diagrams.

pub mod campbell;
pub mod frc;
pub mod modes;
pub mod observe;
pub mod orbit;
pub mod report;
pub mod resonance;
pub mod steady;
pub mod sweep;
pub mod torus;
