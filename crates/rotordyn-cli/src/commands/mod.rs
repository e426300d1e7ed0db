//! The subcommands.

mod campbell;
mod check;
mod frc;
pub(crate) mod frc_qp;
mod init;
mod orbit;
mod orbit_qp;
mod report;
mod resonances;
mod sweep;

use crate::cli::{Cli, Command};
use crate::config::{self, ConfigError};
use anyhow::Result;
use rotordyn::model::system::RotorBearingSystem;

/// What every analysis command starts from.
pub struct Context {
    pub system: RotorBearingSystem,
    pub loaded: config::Loaded,
}

/// Loads the configuration and assembles the system; every failure is the user's (exit 2).
pub fn setup(cli: &Cli) -> Result<Context> {
    let loaded = config::load(cli.config.as_deref(), &cli.set)?;
    let spec = loaded.config.to_spec()?;
    let system = RotorBearingSystem::new(&spec).map_err(|e| ConfigError(e.to_string()))?;
    Ok(Context { system, loaded })
}

/// Dispatches a parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    if let Some(n) = cli.threads {
        if n == 0 {
            return Err(ConfigError("--threads: must be at least 1".into()).into());
        }
    }
    match &cli.command {
        Some(Command::Init { file, force }) => init::run(file, *force, cli.quiet),
        Some(Command::Check) => check::run_check(&cli),
        Some(Command::Modes) => check::run_modes(&cli),
        Some(Command::Report) | None => report::run(&cli),
        Some(Command::Campbell {
            spin_bar_from,
            spin_bar_to,
            points,
        }) => campbell::run(&cli, *spin_bar_from, *spin_bar_to, *points),
        Some(Command::Sweep(args)) => sweep::run(&cli, args),
        Some(Command::Orbit(args)) => orbit::run(&cli, args),
        Some(Command::Resonances(args)) => resonances::run(&cli, args),
        Some(Command::Frc(args)) => frc::run(&cli, args),
    }
}
