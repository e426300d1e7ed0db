//! The `rotordyn` command-line tool as a library: the command line (clap), the commands, and
//! what a process owns (signals, a closed pipe, the parent's death). The binary
//! (`src/main.rs`) is [`main_entry`]. The configuration, the tables, summaries and files are
//! `rotordyn-io`'s, shared with the Python bindings; the analyses are the engine's
//! (`rotordyn`).

pub mod cli;
pub mod commands;
pub mod interrupt;
pub mod parent_watch;
pub mod pipe;
pub mod sweep_control;

use clap::Parser;
use std::process::ExitCode;

/// Runs a parsed command line: the command's result, its output folder's manifest closed.
///
/// # Errors
///
/// The command's error; a [`rotordyn_io::error::ConfigError`] in its chain is the user's (exit code 2).
pub fn run(cli: cli::Cli) -> anyhow::Result<()> {
    interrupt::install();
    let result = commands::run(&cli.global, cli.command.as_ref(), &cli::Cli::app());
    if let Err(e) = rotordyn_io::output::finish_run(result.is_ok()) {
        eprintln!("error: {e:#}");
    }
    result
}

/// The binary: parses the process's arguments, runs the command and maps its error to the exit
/// status (0 success, 2 bad input, 130 interrupted, 141 standard output or error a closed
/// pipe, 1 any other failure).
pub fn main_entry() -> ExitCode {
    pipe::install();
    parent_watch::install();
    let cli = cli::Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // `{:#}` prints the chain without the backtrace that RUST_BACKTRACE=1 would add.
            eprintln!("error: {e:#}");
            if e.downcast_ref::<rotordyn_io::error::ConfigError>()
                .is_some()
            {
                ExitCode::from(2)
            } else if e.downcast_ref::<interrupt::Interrupted>().is_some() {
                ExitCode::from(interrupt::EXIT_INTERRUPTED)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
