//! The subcommands.

mod campbell;
pub mod check;
pub mod frc;
pub mod frc_qp;
mod init;
pub(crate) use study::merge;
pub mod orbit;
mod orbit_qp;
mod report;
mod resonances;
pub(crate) mod study;
pub mod sweep;

use crate::cli::{Cli, Command};
use anyhow::Result;

/// The resonance study's options and JSON as `rotordyn resonances` has them (for the bindings).
pub use resonances::study_options;

/// Dispatches a parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    crate::cli::check_options(&cli)?;
    let command = match &cli.command {
        None | Some(Command::Report(_)) => Some("report"),
        Some(Command::Campbell { .. }) => Some("campbell"),
        Some(Command::Sweep(_)) => Some("sweep"),
        Some(Command::Orbit(_)) => Some("orbit"),
        Some(Command::Frc(_)) => Some("frc"),
        Some(Command::Resonances(_)) => Some("resonances"),
        Some(Command::Init { .. } | Command::Check | Command::Modes) => None,
        // the study keeps its folder's manifest itself (not a shard's: shards share a folder)
        Some(Command::Study(_) | Command::Merge(_)) => None,
    };
    if let Some(name) = command {
        let keep: &[&str] = match &cli.command {
            Some(Command::Sweep(a)) if a.resume => crate::sweep_control::RESUME_KEEP,
            _ => &[],
        };
        crate::output::start_run(&cli.out, name, keep);
    }
    crate::folder::set_quiet(cli.quiet);
    crate::folder::lock::set_wait(cli.wait);
    crate::folder::claim()?;
    match &cli.command {
        Some(Command::Init { file, force }) => init::run(file, *force, cli.quiet),
        Some(Command::Check) => check::run_check(&cli),
        Some(Command::Modes) => check::run_modes(&cli),
        Some(Command::Report(args)) => report::run(&cli, args),
        None => report::run(&cli, &crate::cli::ReportArgs::default()),
        Some(Command::Campbell {
            spin_bar_from,
            spin_bar_to,
            points,
        }) => campbell::run(&cli, *spin_bar_from, *spin_bar_to, *points),
        Some(Command::Sweep(args)) => sweep::run(&cli, args),
        Some(Command::Orbit(args)) if args.method == "qp" => orbit_qp::run(&cli, args),
        Some(Command::Orbit(args)) => orbit::run(&cli, args),
        Some(Command::Resonances(args)) => resonances::run(&cli, args),
        Some(Command::Frc(args)) if args.method == "qp" => frc_qp::run(&cli, args),
        Some(Command::Frc(args)) => frc::run(&cli, args),
        Some(Command::Study(args)) => study::run(&cli, args),
        Some(Command::Merge(args)) => merge::run(&cli, args),
    }
}
