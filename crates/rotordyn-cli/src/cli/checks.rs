//! Tests of the command line against the engine's requests: every field of a request is a flag
//! of its command (so a message names the flag), and a value out of bounds is refused naming it.

use super::run::{flag, Run};
use super::Cli;
use crate::commands::frc::FrcArgs;
use crate::commands::sweep::SweepArgs;
use clap::{CommandFactory, Parser};
use rotordyn::request::{campbell, frc, orbit, sweep};

/// The check of the command that `argv` parses to.
fn check(argv: &[&str]) -> Result<(), String> {
    let cli = Cli::try_parse_from(argv).unwrap();
    cli.command.expect("a command").check().map_err(|e| e.0)
}

/// Keyword names and flag names are the same field names: every field of a request's table of
/// bounds is an argument of its subcommand, so a message names the flag.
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
    assert_eq!(flag::<SweepArgs>("omega_from"), "--from");
    assert_eq!(flag::<FrcArgs>("max_harmonics"), "--max-harmonics");
}

#[test]
fn a_value_out_of_bounds_is_refused_naming_the_flag() {
    assert_eq!(
        check(&["rotordyn", "frc", "--harmonics", "0"]).unwrap_err(),
        "--harmonics: must be an integer in [1, 60], got 0"
    );
    assert!(
        check(&["rotordyn", "sweep", "--from", "2", "--to", "1"]).is_ok(),
        "a relation with defaults is the plan's"
    );
    assert_eq!(
        check(&["rotordyn", "frc", "--from", "2", "--to", "1"]).unwrap_err(),
        "--to: must exceed --from = 2, got 1"
    );
    assert_eq!(
        check(&["rotordyn", "resonances", "--resume"]).unwrap_err(),
        "--resume: only `rotordyn sweep` resumes; rerun `rotordyn resonances` whole"
    );
}
