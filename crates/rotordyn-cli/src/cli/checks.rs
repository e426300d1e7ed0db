//! Relations between the options of one command that clap cannot express.

use super::{Cli, Command};
use crate::error::ConfigError;

/// Relations between options of one command that clap cannot express.
pub fn check_options(cli: &Cli) -> Result<(), ConfigError> {
    if let Some(Command::Resonances(a)) = &cli.command {
        if a.resume {
            return Err(ConfigError(
                "--resume: only `rotordyn sweep` resumes; rerun `rotordyn resonances` whole".into(),
            ));
        }
    }
    if let Some(Command::Frc(a)) = &cli.command {
        if let Some(r) = &a.lock_ratio {
            crate::validate::parse_ratio(r)?;
        }
        if a.harmonic_tolerance.is_some() && a.max_harmonics < a.harmonics {
            return Err(ConfigError(format!(
                "--max-harmonics: must be ≥ --harmonics = {}, got {}",
                a.harmonics, a.max_harmonics
            )));
        }
        if let (Some(from), Some(to)) = (a.from, a.to) {
            if to <= from {
                return Err(ConfigError(format!(
                    "--to: must exceed --from = {from}, got {to}"
                )));
            }
        }
    }
    if let Some(Command::Campbell {
        spin_bar_from: Some(from),
        spin_bar_to: Some(to),
        ..
    }) = &cli.command
    {
        if to <= from {
            return Err(ConfigError(format!(
                "--spin-bar-to: must exceed --spin-bar-from = {from}, got {to}"
            )));
        }
    }
    Ok(())
}
