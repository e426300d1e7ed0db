//! The command line: the global options and the commands ([`crate::commands::Command`], each
//! command's options beside its run); what they stand on is in `run.rs`.

#[cfg(test)]
mod checks;
pub mod run;

use crate::commands::Command;
use clap::{CommandFactory, Parser};
use run::{App, Global, Parsed, Run};

/// rotordyn — nonlinear dynamics of a rigid rotor on preloaded angular-contact ball bearings.
///
/// Without a command, runs `report` on the configured case (by default the seed paper's).
#[derive(Debug, Parser)]
#[command(name = "rotordyn", version, about, long_about = None)]
pub struct Cli {
    #[command(flatten)]
    pub global: Global,
    #[command(subcommand)]
    pub command: Option<Command>,
}

impl std::ops::Deref for Cli {
    type Target = Global;

    fn deref(&self) -> &Global {
        &self.global
    }
}

impl Cli {
    /// The command line as a whole, for the commands that check others.
    pub fn app() -> App {
        App {
            definition: Cli::command,
            parse,
        }
    }
}

/// [`App::parse`]: a whole command line parsed.
fn parse(argv: &[String]) -> Result<Parsed, clap::Error> {
    let cli = Cli::try_parse_from(argv)?;
    Ok((cli.global, cli.command.map(|c| Box::new(c) as Box<dyn Run>)))
}
