//! The requests: what a user asks of each analysis, the layer every front end translates
//! into. One type per analysis ([`sweep::SweepRequest`], [`frc::FrcRequest`],
//! [`orbit::OrbitRequest`], [`campbell::CampbellRequest`]) with one table of bounds (`BOUNDS`
//! in each module) and one `validate()` whose [`FieldError`](limits::FieldError) names the
//! field. The field names are the Python keywords; the command line's flags are their
//! kebab-case forms (`--omega-bars`), except where its help says otherwise (`--from`/`--to`
//! for `omega_from`/`omega_to`), and the command line finds them in its own definition. A
//! request then resolves, with the configuration's defaults, into the analysis's options.
//!
//! ```
//! use rotordyn::request::frc::FrcRequest;
//!
//! let bad = FrcRequest { harmonics: 0, ..FrcRequest::default() };
//! let e = bad.validate().unwrap_err();
//! assert_eq!(e.field, "harmonics");
//! assert_eq!(e.render(|f| format!("--{}", f.replace('_', "-"))),
//!            "--harmonics: must be an integer in [1, 60], got 0");
//! ```
//!
//! A sweep from a request (the README's *Library* example; compiled, not run here):
//!
//! ```no_run
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! use rotordyn::analysis::observe::Quiet;
//! use rotordyn::analysis::sweep::{run_sweep, Start, SweepOptions};
//! use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
//! use rotordyn::request::sweep::{Directions, SweepDefaults, SweepRequest};
//! let system = RotorBearingSystem::new(&SystemSpec::paper_default())?;
//! let req = SweepRequest { omega_from: Some(0.5), omega_to: Some(0.9), points: Some(5), ..Default::default() };
//! let d = SweepDefaults { omega_from: 0.2, omega_to: 7.0, points: 301, direction: Directions::Up, start: Start::Continue };
//! let grid = req.grid(&d, system.omega1())?; // the request's bounds and relations, by field
//! let opts = SweepOptions { omegas_rad_s: grid.omegas_rad_s, directions: grid.directions, ..SweepOptions::from_omega_bars(&system, &[1.0]) };
//! let points = run_sweep(&system, &opts, &mut Quiet)?.points;
//! # let _ = points; Ok(()) }
//! ```

pub mod campbell;
pub mod frc;
pub mod limits;
pub mod orbit;
pub mod sweep;

#[cfg(test)]
mod tests;
