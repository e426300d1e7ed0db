//! The options of each command, as clap parses them: types only; the ranges and relations are
//! checked where the values are used, once.

use crate::config::{DirectionCfg, StartCfg};
use rotordyn::request::campbell::CampbellRequest;
use rotordyn::request::frc::FrcRequest;
use rotordyn::request::orbit::OrbitRequest;
use rotordyn::request::sweep::SweepRequest;
use std::path::PathBuf;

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
    #[arg(long, allow_negative_numbers = true)]
    pub omega_bar: f64,
    /// Journal whose orbit is plotted.
    #[arg(long, default_value = "B")]
    pub journal: String,
    /// Approach the point by a short up-sweep from this ω̄ (to pick a branch where the response
    /// has several); by default the rotor starts from rest.
    #[arg(long, allow_negative_numbers = true)]
    pub approach_from: Option<f64>,
    /// Points of that approach sweep.
    #[arg(long, default_value_t = 10, allow_negative_numbers = true)]
    pub approach_steps: usize,
    /// Samples of the recorded time history (eight steady windows, for the spectra).
    #[arg(long, default_value_t = 65536, allow_negative_numbers = true)]
    pub samples: usize,
    /// Periods 2π/ω of the support vibration shown in the orbit plot.
    #[arg(long, default_value_t = 4, allow_negative_numbers = true)]
    pub plot_periods: usize,
}

/// Options of `rotordyn sweep`.
#[derive(Debug, Default, clap::Args)]
pub struct SweepArgs {
    /// First ω̄ = ω/ω₁ (default: sweep.omega_bar_from).
    #[arg(long = "from", value_name = "FROM", allow_negative_numbers = true)]
    pub omega_from: Option<f64>,
    /// Last ω̄ (default: sweep.omega_bar_to).
    #[arg(long = "to", value_name = "TO", allow_negative_numbers = true)]
    pub omega_to: Option<f64>,
    /// Grid points per direction (default: sweep.points).
    #[arg(long, allow_negative_numbers = true)]
    pub points: Option<i64>,
    /// An explicit list of ω̄ values (comma-separated) instead of the grid.
    #[arg(long, value_delimiter = ',', conflicts_with_all = ["omega_from", "omega_to", "points"],
          allow_negative_numbers = true)]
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
    #[arg(long = "from", value_name = "FROM", allow_negative_numbers = true)]
    pub omega_from: Option<f64>,
    /// Last value (default sweep.omega_bar_to).
    #[arg(long = "to", value_name = "TO", allow_negative_numbers = true)]
    pub omega_to: Option<f64>,
    /// Harmonics H.
    #[arg(long, default_value_t = 15, allow_negative_numbers = true)]
    pub harmonics: usize,
    /// AFT samples per period as a multiple of 2H + 1 (the Hertz law is not smooth).
    #[arg(long, default_value_t = 4, allow_negative_numbers = true)]
    pub oversampling: usize,
    /// Skip the stability computation.
    #[arg(long)]
    pub no_stability: bool,
    /// Stability on every N-th point, at folds and wherever the verdict changes (then on
    /// every point between); the others take their agreeing neighbours' verdict. 1: every point.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub stability_stride: usize,
    /// Raise H (by 4, up to --max-harmonics) until the share of the highest harmonics is below this.
    #[arg(long, allow_negative_numbers = true)]
    pub harmonic_tolerance: Option<f64>,
    /// Upper limit for --harmonic-tolerance.
    #[arg(long, default_value_t = 31, allow_negative_numbers = true)]
    pub max_harmonics: usize,
    /// Stability by `monodromy` (Floquet multipliers along the HB solution, fast) or `hill`.
    #[arg(long, default_value = "monodromy")]
    pub stability_method: String,
    /// Largest number of points over all branches.
    #[arg(long, default_value_t = 20_000, allow_negative_numbers = true)]
    pub max_points: usize,
    /// Largest number of branches traced to cover the range.
    #[arg(long, default_value_t = 8, allow_negative_numbers = true)]
    pub max_branches: usize,
    /// Exit 0 even if part of the range is left uncovered (it is still reported on stderr).
    #[arg(long)]
    pub allow_partial: bool,
    /// Options of `--method qp`.
    #[command(flatten)]
    pub qp: QpArgs,
}

/// Options of `rotordyn frc` that only `--method qp` uses.
#[derive(Debug, Clone, clap::Args)]
pub struct QpArgs {
    /// (qp) Solve at exactly these ω̄ (comma-separated), each started from the previous one,
    /// instead of continuing over --from/--to.
    #[arg(long, value_delimiter = ',')]
    pub omega_bars: Option<Vec<f64>>,
    /// (qp) Truncation set of the harmonics (k₁, k₂) of (Ω, ω): `box` (|k₁| ≤ --spin-harmonics,
    /// |k₂| ≤ --support-harmonics) or `diamond` (|k₁| + |k₂| ≤ --diamond-order).
    #[arg(long, default_value = "box")]
    pub truncation: String,
    /// (qp) Largest harmonic of the spin Ω in the box.
    #[arg(long, default_value_t = 2)]
    pub spin_harmonics: usize,
    /// (qp) Largest harmonic of the support frequency ω in the box.
    #[arg(long, default_value_t = 8)]
    pub support_harmonics: usize,
    /// (qp) Largest order |k₁| + |k₂| of the diamond.
    #[arg(long, default_value_t = 8)]
    pub diamond_order: usize,
    /// (qp) Points confirmed by a direct time integration started on the torus (the first
    /// and both sides of the stability changes).
    #[arg(long, default_value_t = 4)]
    pub time_checks: usize,
}

/// Options of `rotordyn study`.
// the help text names the study file's tables, [study] …, not links
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    /// The study file (TOML: [study] analysis, [study.options], [study.vary]).
    pub file: PathBuf,
    /// Run only block i of N (1-based, N explicit) of the canonical order and write the shard
    /// file `shard-000i-of-000N.json` into --out, for `rotordyn merge`.
    #[arg(long, value_name = "i/N")]
    pub shard: Option<String>,
    /// Keep the points already finished in --out by a run of the same study (same hash), run
    /// the others.
    #[arg(long)]
    pub resume: bool,
    /// Check only the first point (of the shard's block) before running, not every point of
    /// the study: each other point is checked by its own command when it runs, and one it
    /// refuses stops the study then (exit 2).
    #[arg(long)]
    pub no_precheck: bool,
}

/// Options of `rotordyn merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The folder the shards wrote into (their --out); the merged files are written there too.
    pub dir: PathBuf,
}

impl SweepArgs {
    /// The engine's request: the grid's flags, field for field.
    pub fn request(&self) -> SweepRequest {
        SweepRequest {
            omega_from: self.omega_from,
            omega_to: self.omega_to,
            points: self.points,
            omega_bars: self.omega_bars.clone(),
            direction: self.direction.map(DirectionCfg::directions),
            start: self.start.map(StartCfg::start),
        }
    }
}

impl FrcArgs {
    /// The engine's request: every flag, field for field (`--no-stability` negated).
    pub fn request(&self) -> FrcRequest {
        let q = &self.qp;
        FrcRequest {
            method: self.method.clone(),
            sweep: match self.sweep {
                FrcSweepArg::Frequency => "frequency".into(),
                FrcSweepArg::Spin => "spin".into(),
            },
            lock_ratio: self.lock_ratio.clone(),
            omega_from: self.omega_from,
            omega_to: self.omega_to,
            harmonics: self.harmonics,
            oversampling: self.oversampling,
            stability: !self.no_stability,
            stability_method: self.stability_method.clone(),
            stability_stride: self.stability_stride,
            harmonic_tolerance: self.harmonic_tolerance,
            max_harmonics: self.max_harmonics,
            max_points: self.max_points,
            max_branches: self.max_branches,
            allow_partial: self.allow_partial,
            omega_bars: q.omega_bars.clone(),
            truncation: q.truncation.clone(),
            spin_harmonics: q.spin_harmonics,
            support_harmonics: q.support_harmonics,
            diamond_order: q.diamond_order,
            time_checks: q.time_checks,
        }
    }
}

impl OrbitArgs {
    /// The engine's request, field for field.
    pub fn request(&self) -> OrbitRequest {
        OrbitRequest {
            method: self.method.clone(),
            omega_bar: self.omega_bar,
            journal: self.journal.clone(),
            approach_from: self.approach_from,
            approach_steps: self.approach_steps,
            samples: self.samples,
            plot_periods: self.plot_periods,
        }
    }
}

/// The engine's request of `rotordyn campbell`.
pub fn campbell_request(
    spin_bar_from: Option<f64>,
    spin_bar_to: Option<f64>,
    points: Option<i64>,
) -> CampbellRequest {
    CampbellRequest {
        spin_bar_from,
        spin_bar_to,
        points,
    }
}
