//! The `rotordyn` command-line tool: a thin layer over the `rotordyn` engine.

mod checkpoint;
mod cli;
mod commands;
mod config;
mod interrupt;
mod output;
mod plot;
mod summary;
mod validate;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    interrupt::install();
    let result = commands::run(cli);
    if let Err(e) = output::finish_run(result.is_ok()) {
        eprintln!("error: {e:#}");
    }
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // `{:#}` prints the chain without the backtrace that RUST_BACKTRACE=1 would add.
            eprintln!("error: {e:#}");
            if e.downcast_ref::<config::ConfigError>().is_some() {
                ExitCode::from(2)
            } else if e.downcast_ref::<interrupt::Interrupted>().is_some() {
                ExitCode::from(interrupt::EXIT_INTERRUPTED)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
