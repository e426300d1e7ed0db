//! Command-line definition.

use crate::config::{DirectionCfg, StartCfg};
use crate::output::Format;
use crate::validate::{count, omega_bar, spin_bar, tolerance, ucount, MAX_HARMONICS};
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
        #[arg(long, allow_negative_numbers = true, value_parser = spin_bar)]
        spin_bar_from: Option<f64>,
        /// Last spin Ω̄ (default: campbell.spin_bar_to).
        #[arg(long, allow_negative_numbers = true, value_parser = spin_bar)]
        spin_bar_to: Option<f64>,
        /// Number of spins (default: campbell.points).
        #[arg(long, allow_negative_numbers = true, value_parser = count::<2, 10_000>)]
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
    Study(crate::commands::study::StudyArgs),
    /// Merge the shard files of a study in DIR into the files of an unsharded run.
    Merge(crate::commands::merge::MergeArgs),
}

/// Options of `rotordyn report`.
#[derive(Debug, Default, clap::Args)]
pub struct ReportArgs {
    /// Leave out the time-history CSVs of the orbits (the bulk of the folder); plots, spectra
    /// and lines are still written.
    #[arg(long)]
    pub light: bool,
}

/// Options of `rotordyn orbit`.
#[derive(Debug, clap::Args)]
pub struct OrbitArgs {
    /// Method: `time` (time integration) or `qp` (the torus by quasi-periodic harmonic balance).
    #[arg(long, default_value = "time")]
    pub method: String,
    /// Support frequency ω̄ = ω/ω₁.
    #[arg(long, allow_negative_numbers = true, value_parser = omega_bar)]
    pub omega_bar: f64,
    /// Journal whose orbit is plotted.
    #[arg(long, default_value = "B")]
    pub journal: String,
    /// Approach the point by a short up-sweep from this ω̄ (to pick a branch where the response
    /// has several); by default the rotor starts from rest.
    #[arg(long, allow_negative_numbers = true, value_parser = omega_bar)]
    pub approach_from: Option<f64>,
    /// Points of that approach sweep.
    #[arg(long, default_value_t = 10, allow_negative_numbers = true,
          value_parser = ucount::<1, 10_000>)]
    pub approach_steps: usize,
    /// Samples of the recorded time history (eight steady windows, for the spectra).
    #[arg(long, default_value_t = 65536, allow_negative_numbers = true,
          value_parser = ucount::<64, 4_000_000>)]
    pub samples: usize,
    /// Periods 2π/ω of the support vibration shown in the orbit plot.
    #[arg(long, default_value_t = 4, allow_negative_numbers = true,
          value_parser = ucount::<1, 1000>)]
    pub plot_periods: usize,
}

/// Options of `rotordyn sweep`.
#[derive(Debug, Default, clap::Args)]
pub struct SweepArgs {
    /// First ω̄ = ω/ω₁ (default: sweep.omega_bar_from).
    #[arg(long, allow_negative_numbers = true, value_parser = omega_bar)]
    pub from: Option<f64>,
    /// Last ω̄ (default: sweep.omega_bar_to).
    #[arg(long, allow_negative_numbers = true, value_parser = omega_bar)]
    pub to: Option<f64>,
    /// Grid points per direction (default: sweep.points).
    #[arg(long, allow_negative_numbers = true, value_parser = count::<1, 100_000>)]
    pub points: Option<i64>,
    /// An explicit list of ω̄ values (comma-separated) instead of the grid.
    #[arg(long, value_delimiter = ',', conflicts_with_all = ["from", "to", "points"],
          allow_negative_numbers = true, value_parser = omega_bar)]
    pub omega_bars: Option<Vec<f64>>,
    /// Sweep direction (default: sweep.direction).
    #[arg(long, value_enum)]
    pub direction: Option<DirectionCfg>,
    /// Start of each point: from the previous point's state, or from rest (default: sweep.start).
    #[arg(long, value_enum)]
    pub start: Option<StartCfg>,
    /// Coordinates to plot: comma-separated among xA, yA, xB, yB, zA, or `all`.
    #[arg(long, default_value = "yB")]
    pub plot: String,
    /// Linear instead of logarithmic peak-to-peak axis.
    #[arg(long)]
    pub linear_y: bool,
    /// Exit with status 1 when any point failed (by default only when every point failed).
    #[arg(long)]
    pub strict: bool,
    /// Continue an interrupted sweep in the same --out folder (same configuration and options):
    /// from the last finished point of each direction, with its saved state.
    #[arg(long)]
    pub resume: bool,
}

/// What `rotordyn frc` sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FrcSweepArg {
    /// The support frequency ω at the configured spin (support vibration only).
    Frequency,
    /// The spin Ω (unbalance only: the classic unbalance response).
    Spin,
}

/// Options of `rotordyn frc`.
#[derive(Debug, clap::Args)]
pub struct FrcArgs {
    /// Method: `hbm` (periodic harmonic balance) or `qp` (quasi-periodic harmonic balance of
    /// the joint excitation, the response as a 2-torus).
    #[arg(long, default_value = "hbm")]
    pub method: String,
    /// What is swept (ignored with --lock-ratio).
    #[arg(long, value_enum, default_value_t = FrcSweepArg::Frequency)]
    pub sweep: FrcSweepArg,
    /// Both excitations with ω = r·Ω (r = p/q or a decimal), swept together in ω̄. A value
    /// with a leading `-` is taken as the value (`--lock-ratio -1` is refused by the ratio's
    /// own check, naming the flag, not by the parser as an unknown argument).
    #[arg(long, allow_hyphen_values = true)]
    pub lock_ratio: Option<String>,
    /// First value of the swept variable (ω̄, or Ω̄ for --sweep spin; default sweep.omega_bar_from).
    #[arg(long, allow_negative_numbers = true, value_parser = omega_bar)]
    pub from: Option<f64>,
    /// Last value (default sweep.omega_bar_to).
    #[arg(long, allow_negative_numbers = true, value_parser = omega_bar)]
    pub to: Option<f64>,
    /// Harmonics H.
    #[arg(long, default_value_t = 15, allow_negative_numbers = true,
          value_parser = ucount::<1, MAX_HARMONICS>)]
    pub harmonics: usize,
    /// AFT samples per period as a multiple of 2H + 1 (the Hertz law is not smooth).
    #[arg(long, default_value_t = 4, allow_negative_numbers = true,
          value_parser = ucount::<2, 64>)]
    pub oversampling: usize,
    /// Skip the stability computation.
    #[arg(long)]
    pub no_stability: bool,
    /// Stability on every N-th point, at folds and wherever the verdict changes (then on
    /// every point between); the others take their agreeing neighbours' verdict. 1: every point.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true,
          value_parser = ucount::<1, 1_000_000>)]
    pub stability_stride: usize,
    /// Raise H (by 4, up to --max-harmonics) until the share of the highest harmonics is below this.
    #[arg(long, allow_negative_numbers = true, value_parser = tolerance)]
    pub harmonic_tolerance: Option<f64>,
    /// Upper limit for --harmonic-tolerance.
    #[arg(long, default_value_t = 31, allow_negative_numbers = true,
          value_parser = ucount::<1, MAX_HARMONICS>)]
    pub max_harmonics: usize,
    /// Stability by `monodromy` (Floquet multipliers along the HB solution, fast) or `hill`.
    #[arg(long, default_value = "monodromy")]
    pub stability_method: String,
    /// Largest number of points over all branches.
    #[arg(long, default_value_t = 20_000, allow_negative_numbers = true,
          value_parser = ucount::<2, 10_000_000>)]
    pub max_points: usize,
    /// Largest number of branches traced to cover the range.
    #[arg(long, default_value_t = 8, allow_negative_numbers = true,
          value_parser = ucount::<1, 1000>)]
    pub max_branches: usize,
    /// Exit 0 even if part of the range is left uncovered (it is still reported on stderr).
    #[arg(long)]
    pub allow_partial: bool,
    /// Options of `--method qp`.
    #[command(flatten)]
    pub qp: crate::commands::frc_qp::QpArgs,
}
