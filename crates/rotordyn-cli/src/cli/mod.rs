//! Command-line definition: the global flags and the commands; each command's options are in
//! `args.rs` (re-exported here).

mod args;
mod checks;
pub use args::*;
pub use checks::{check_options, field_error, flag, flag_error};

use crate::output::Format;
use crate::validate::ucount;
use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// rotordyn — nonlinear dynamics of a rigid rotor on preloaded angular-contact ball bearings.
///
/// Without a command, runs `report` on the configured case (by default the seed paper's).
#[derive(Debug, Parser)]
#[command(name = "rotordyn", version, about, long_about = None)]
pub struct Cli {
    /// Configuration file (TOML), laid over the embedded default.
    #[arg(long, global = true, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Override one configuration value: `key.path=value` (TOML value syntax). Repeatable.
    #[arg(long = "set", global = true, value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output folder for files (CSV, plots).
    #[arg(
        long,
        global = true,
        value_name = "DIR",
        default_value = "rotordyn-out"
    )]
    pub out: PathBuf,
    /// Format of what is printed on standard output.
    #[arg(long, global = true, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// No progress display or notes on standard error.
    #[arg(long, global = true)]
    pub quiet: bool,
    /// When another run is writing into --out: wait for it to end instead of refusing.
    #[arg(long, global = true)]
    pub wait: bool,
    /// Worker threads for parallel work (default: all cores).
    #[arg(long, global = true, value_name = "N", allow_negative_numbers = true,
          value_parser = ucount::<1, 1024>)]
    pub threads: Option<usize>,
    #[command(subcommand)]
    pub command: Option<Command>,
}

impl Cli {
    /// `--threads`, or all cores.
    pub fn threads(&self) -> usize {
        threads_or_all(self.threads)
    }
}

/// `threads`, or all cores when `None` (the default of `--threads`).
pub fn threads_or_all(threads: Option<usize>) -> usize {
    threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |x| x.get()))
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Write the commented default configuration (the seed paper's case) to FILE.
    Init {
        /// Destination (default: rotordyn.toml); an existing file is kept unless --force.
        #[arg(default_value = "rotordyn.toml")]
        file: PathBuf,
        /// Overwrite an existing file.
        #[arg(long)]
        force: bool,
    },
    /// Derived geometry, Hertz constants, preload state, M, G₁ and the linearised stiffness.
    Check,
    /// Natural frequencies, damping ratios, mode shapes and whirl at the configured spin.
    Modes,
    /// Natural frequencies against spin (modes tracked by shape): CSV, SVG and PNG.
    Campbell {
        /// First spin Ω̄ = Ω/ω₁ (default: campbell.spin_bar_from).
        #[arg(long, allow_negative_numbers = true)]
        spin_bar_from: Option<f64>,
        /// Last spin Ω̄ (default: campbell.spin_bar_to).
        #[arg(long, allow_negative_numbers = true)]
        spin_bar_to: Option<f64>,
        /// Number of spins (default: campbell.points).
        #[arg(long, allow_negative_numbers = true)]
        points: Option<i64>,
    },
    /// Frequency response by time integration (the seed paper's method): sweep.csv and plots.
    Sweep(SweepArgs),
    /// A steady time history at one ω̄: the journal orbit and the spectra of all coordinates.
    Orbit(OrbitArgs),
    /// Frequency-response curves by harmonic balance and continuation, with stability.
    Frc(FrcArgs),
    /// Everything in one folder (--out): modes, Campbell, frequency responses, resonances,
    /// orbits, spectra, summary.json and a self-contained index.html. The default command.
    Report(ReportArgs),
    /// The sweep, then every resonance identified: ω̄ₖ/n or a combination with Ω, soft/hard,
    /// orbit loops; writes resonances.csv beside the sweep files.
    Resonances(SweepArgs),
    /// A parameter study: one analysis over a grid of configurations (a study file), each point
    /// through the analysis's own command; study.csv, study.json, summaries and a map; or one
    /// shard of it (--shard i/N).
    Study(StudyArgs),
    /// Merge the shard files of a study in DIR into the files of an unsharded run.
    Merge(MergeArgs),
}
