//! The user's questions, answered by combining the model with the numerics, each a study: one
//! call with an options struct that validates itself ([`options::InvalidOption`] names the
//! field) and a typed result.
//!
//! - [`modes`] — linear modes at a spin; [`campbell`] — natural frequencies against spin;
//! - [`steady`] — the steady response at one support frequency by time integration (shooting
//!   or marching), [`sweep`] — up and down frequency sweeps of it (parallel directions,
//!   resume, stop);
//! - [`frc`] — periodic response curves by harmonic balance and continuation, with stability
//!   and harmonic convergence; [`torus`] — the quasi-periodic joint response;
//! - [`resonance`], [`orbit`] — resonances found in a sweep and their orbits; [`poincare`] —
//!   the steady motion strobed once per period, and the shape of that set; [`report`] — the
//!   report's whole pipeline as one call;
//! - [`curve`] — the one driver that covers a range with response-curve segments, whatever
//!   balance method solves the points ([`frc`] or [`torus`]);
//! - [`contact`] — contact loss of the balls over any steady motion (loads, Hertz pressure,
//!   unloaded share, openings, re-contact speed);
//! - [`observe`] — the observer every long loop reports to (progress, stop, checkpoints).

pub mod campbell;
pub mod contact;
pub mod curve;
pub mod frc;
pub mod modes;
pub mod observe;
pub mod options;
pub mod orbit;
pub mod poincare;
pub mod report;
pub mod resonance;
pub mod steady;
pub mod sweep;
pub mod torus;
