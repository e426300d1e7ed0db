//! The commands: each one a module with its options (a `clap::Args` struct holding the
//! engine's request) and its [`Run`]; the list below is the command line's.
//!
//! **A new command** is a module here with its options struct implementing [`Run`], and one
//! line in [`Command`] (plus the `mod` line): nothing else of the CLI changes.

mod campbell;
pub mod check;
pub mod frc;
pub mod frc_qp;
mod init;
pub mod orbit;
mod orbit_qp;
mod poincare;
mod report;
mod resonances;
pub(crate) mod study;
pub mod sweep;

use crate::cli::run::{App, Global, Run};
use anyhow::Result;
use rotordyn_io::context::Context;
use rotordyn_io::error::ConfigError;

/// The commands of the command line.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Write the commented default configuration (the seed paper's case) to FILE.
    Init(init::InitArgs),
    /// Derived geometry, Hertz constants, preload state, M, G₁ and the linearised stiffness.
    Check(check::CheckArgs),
    /// Natural frequencies, damping ratios, mode shapes and whirl at the configured spin.
    Modes(check::ModesArgs),
    /// Natural frequencies against spin (modes tracked by shape): CSV, SVG and PNG.
    Campbell(campbell::CampbellArgs),
    /// Frequency response by time integration (the seed paper's method): sweep.csv and plots.
    Sweep(sweep::SweepArgs),
    /// A steady time history at one ω̄: the journal orbit and the spectra of all coordinates.
    Orbit(orbit::OrbitArgs),
    /// A Poincaré section at one ω̄: the motion strobed once per period, and its shape (a few
    /// points, a closed curve, a cloud) with the correlation dimension; CSV, JSON and a plot.
    Poincare(poincare::PoincareArgs),
    /// Frequency-response curves by harmonic balance and continuation, with stability.
    Frc(frc::FrcArgs),
    /// Everything in one folder (--out): modes, Campbell, frequency responses, resonances,
    /// orbits, spectra, summary.json and a self-contained index.html. The default command.
    Report(report::ReportArgs),
    /// The sweep, then every resonance identified: ω̄ₖ/n or a combination with Ω, soft/hard,
    /// orbit loops; writes resonances.csv beside the sweep files.
    Resonances(resonances::ResonancesArgs),
    /// A parameter study: one analysis over a grid of configurations (a study file), each point
    /// through the analysis's own command; study.csv, study.json, summaries and a map; or one
    /// shard of it (--shard i/N).
    Study(study::StudyArgs),
    /// Merge the shard files of a study in DIR into the files of an unsharded run.
    Merge(study::merge::MergeArgs),
}

impl Command {
    /// The command's options, as what runs.
    fn get(&self) -> &dyn Run {
        match self {
            Command::Init(a) => a,
            Command::Check(a) => a,
            Command::Modes(a) => a,
            Command::Campbell(a) => a,
            Command::Sweep(a) => a,
            Command::Orbit(a) => a,
            Command::Poincare(a) => a,
            Command::Frc(a) => a,
            Command::Report(a) => a,
            Command::Resonances(a) => a,
            Command::Study(a) => a,
            Command::Merge(a) => a,
        }
    }
}

impl Run for Command {
    fn folder(&self) -> Option<&'static str> {
        self.get().folder()
    }

    fn keep(&self) -> &'static [&'static str] {
        self.get().keep()
    }

    fn check(&self) -> Result<(), ConfigError> {
        self.get().check()
    }

    fn preflight(&self, ctx: &Context) -> Result<()> {
        self.get().preflight(ctx)
    }

    fn run(&self, g: &Global, app: &App) -> Result<()> {
        self.get().run(g, app)
    }
}

/// Runs a parsed command line (no command: `report`): its options checked before anything
/// runs, then its output folder claimed and its manifest started, then the command.
pub fn run(g: &Global, command: Option<&Command>, app: &App) -> Result<()> {
    let default = report::ReportArgs::default();
    let command: &dyn Run = command.map_or(&default, Command::get);
    command.check()?;
    if let Some(name) = command.folder() {
        rotordyn_io::output::start_run(&g.out, name, command.keep());
    }
    rotordyn_io::folder::set_quiet(g.quiet);
    rotordyn_io::folder::lock::set_wait(g.wait);
    rotordyn_io::folder::claim()?;
    command.run(g, app)
}
