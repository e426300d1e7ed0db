//! The `rotordyn` command-line tool: a thin layer over the `rotordyn` engine.

mod cli;
mod commands;
mod config;
mod output;
mod plot;
mod summary;
mod validate;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // `{:#}` prints the chain without the backtrace that RUST_BACKTRACE=1 would add.
            eprintln!("error: {e:#}");
            if e.downcast_ref::<config::ConfigError>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
