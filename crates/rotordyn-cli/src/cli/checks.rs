//! Every command's options checked before anything runs: each command's request validated by
//! the engine ([`rotordyn::request`]), its errors shown with the flags of this command line;
//! and the one relation that is the command line's own (`resonances --resume`).

use super::{Cli, Command};
use crate::error::ConfigError;
use clap::CommandFactory;
use rotordyn::request::limits::FieldError;

/// The flag of a request's `field` in subcommand `sub`, from the command line's own
/// definition (`omega_from` is `--from`); a field without a flag by its kebab-case form.
pub fn flag(sub: &str, field: &str) -> String {
    let cmd = Cli::command();
    let long = cmd
        .find_subcommand(sub)
        .and_then(|c| c.get_arguments().find(|a| a.get_id() == field))
        .and_then(|a| a.get_long().map(str::to_string));
    format!("--{}", long.unwrap_or_else(|| field.replace('_', "-")))
}

/// A request's error as the user's error, each field shown as `name` shows it.
pub fn field_error(e: &FieldError, name: impl Fn(&str) -> String) -> ConfigError {
    ConfigError(e.render(name))
}

/// A request's error in subcommand `sub`, each field shown by its flag.
pub fn flag_error(sub: &'static str, e: &FieldError) -> ConfigError {
    field_error(e, |f| flag(sub, f))
}

/// Validates the request of the command (the engine's bounds and relations) and the
/// relations of the command line's own.
pub fn check_options(cli: &Cli) -> Result<(), ConfigError> {
    match &cli.command {
        Some(Command::Resonances(a)) if a.resume => Err(ConfigError(
            "--resume: only `rotordyn sweep` resumes; rerun `rotordyn resonances` whole".into(),
        )),
        Some(Command::Resonances(a)) => a
            .request()
            .validate()
            .map_err(|e| flag_error("resonances", &e)),
        Some(Command::Sweep(a)) => a.request().validate().map_err(|e| flag_error("sweep", &e)),
        Some(Command::Frc(a)) => a.request().validate().map_err(|e| flag_error("frc", &e)),
        Some(Command::Orbit(a)) => a.request().validate().map_err(|e| flag_error("orbit", &e)),
        Some(Command::Campbell {
            spin_bar_from,
            spin_bar_to,
            points,
        }) => super::campbell_request(*spin_bar_from, *spin_bar_to, *points)
            .validate()
            .map_err(|e| flag_error("campbell", &e)),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotordyn::request::{campbell, frc, orbit, sweep};

    /// Keyword names and flag names are the same field names: every field of a request's
    /// table of bounds is an argument of its subcommand, so a message names the flag.
    #[test]
    fn every_field_of_a_request_is_a_flag_of_its_command() {
        let cmd = Cli::command();
        for (sub, table) in [
            ("sweep", sweep::BOUNDS),
            ("resonances", sweep::BOUNDS),
            ("frc", frc::BOUNDS),
            ("orbit", orbit::BOUNDS),
            ("campbell", campbell::BOUNDS),
        ] {
            let c = cmd.find_subcommand(sub).unwrap();
            for b in table {
                assert!(
                    c.get_arguments().any(|a| a.get_id() == b.field),
                    "`{sub}` has no argument for the field `{}`",
                    b.field
                );
            }
        }
        assert_eq!(flag("sweep", "omega_from"), "--from");
        assert_eq!(flag("frc", "max_harmonics"), "--max-harmonics");
    }

    #[test]
    fn a_value_out_of_bounds_is_refused_naming_the_flag() {
        use clap::Parser;
        let cli = Cli::try_parse_from(["rotordyn", "frc", "--harmonics", "0"]).unwrap();
        assert_eq!(
            check_options(&cli).unwrap_err().0,
            "--harmonics: must be an integer in [1, 60], got 0"
        );
        let cli = Cli::try_parse_from(["rotordyn", "sweep", "--from", "2", "--to", "1"]).unwrap();
        assert!(
            check_options(&cli).is_ok(),
            "a relation with defaults is the plan's"
        );
        let cli = Cli::try_parse_from(["rotordyn", "frc", "--from", "2", "--to", "1"]).unwrap();
        assert_eq!(
            check_options(&cli).unwrap_err().0,
            "--to: must exceed --from = 2, got 1"
        );
    }
}
