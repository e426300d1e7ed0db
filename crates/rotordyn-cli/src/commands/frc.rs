//! `rotordyn frc --method hbm`: frequency-response curves by harmonic balance and
//! pseudo-arclength continuation, with stability (Hill) and bifurcations.

use crate::cli::run::{flag, flag_error, App, Format, Global, Run};
use anyhow::Result;
use rotordyn::analysis::frc::{
    bifurcation_name, continue_frc_observed, converge, Frc, FrcOptions, FrcPoint, FrcStep,
    FrcSweep, HarmonicConvergence,
};
use rotordyn::analysis::observe::{Flow, Progress};
use rotordyn::request::frc::FrcRequest;
use rotordyn_io::artefacts::frc::{coverage_lines, variable, FrcWriter};
use rotordyn_io::context::Context;
use rotordyn_io::error::ConfigError;
use rotordyn_io::wording::frc_error;
use std::path::Path;

use rotordyn_io::artefacts::frc::uncovered;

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

impl Run for FrcArgs {
    fn folder(&self) -> Option<&'static str> {
        Some("frc")
    }

    fn check(&self) -> Result<(), ConfigError> {
        self.request()
            .validate()
            .map_err(|e| flag_error::<Self>(&e))
    }

    fn run(&self, g: &Global, _: &App) -> Result<()> {
        if self.method == "qp" {
            crate::commands::frc_qp::run(g, &self.request(), &|f| flag::<Self>(f))
        } else {
            run(g, self)
        }
    }
}

/// Runs a continuation, with optional harmonic convergence ([`converge`]), and writes
/// `<stem>.csv` (rows as they are found; each round of convergence streams its rows afresh),
/// `<stem>.json` and the plots of the last round. Returns the curve and its H.
pub fn execute_converging(
    ctx: &Context,
    cli: &Global,
    sweep: FrcSweep,
    opts: &FrcOptions,
    convergence: Option<&HarmonicConvergence>,
    out: &Path,
    stem: &str,
) -> Result<(Frc, usize)> {
    let s = &ctx.system;
    let mut writer = FrcWriter::new(s, sweep, opts, out, stem, cli.quiet);
    let (frc, harmonics) = match convergence {
        None => {
            let mut watch = |p: &FrcPoint, _: Progress<'_>| {
                writer.point(p, false);
                Flow::Continue
            };
            let frc = continue_frc_observed(s, sweep, opts, &mut watch)
                .map_err(|e| frc_error(e, &|f| flag::<FrcArgs>(f)))?;
            (frc, opts.harmonics)
        }
        Some(c) => {
            let mut watch = |step: &FrcStep, _: Progress<'_>| {
                writer.step(step, c.tolerance);
                Flow::Continue
            };
            let done = converge(s, sweep, opts, c, &mut watch)
                .map_err(|e| frc_error(e, &|f| flag::<FrcArgs>(f)))?;
            (done.frc, done.harmonics)
        }
    };
    writer.finish(s, &frc, opts, harmonics, stem)?;
    Ok((frc, harmonics))
}

/// The periodic method's options from the request of `rotordyn frc`, the range's defaults from
/// `[sweep]` ([`rotordyn_io::plan::frc`]).
///
/// # Errors
///
/// A [`ConfigError`] naming the flag, or the configuration key
/// of a default.
pub fn options(ctx: &Context, req: &FrcRequest) -> Result<(FrcSweep, FrcOptions)> {
    rotordyn_io::plan::frc(ctx, req, &|f| flag::<FrcArgs>(f))
}

fn run(cli: &Global, args: &FrcArgs) -> Result<()> {
    let ctx = cli.setup()?;
    let (sweep, mut opts) = options(&ctx, &args.request())?;
    let (from, to) = (opts.from_bar, opts.to_bar);
    // optional harmonic convergence: raise H until the share of the top harmonics is small
    let convergence = args.harmonic_tolerance.map(|tol| HarmonicConvergence {
        tolerance: tol,
        max_harmonics: args.max_harmonics,
        increment: 4,
    });
    let (frc, harmonics) = execute_converging(
        &ctx,
        cli,
        sweep,
        &opts,
        convergence.as_ref(),
        &cli.out,
        "frc",
    )?;
    opts.harmonics = harmonics;
    let w1 = ctx.system.omega1();
    let z0 = ctx.system.reference_length_m();
    let var = variable(sweep);
    match cli.format {
        Format::Csv => print!("{}", std::fs::read_to_string(cli.out.join("frc.csv"))?),
        Format::Json => print!("{}", std::fs::read_to_string(cli.out.join("frc.json"))?),
        Format::Table => {
            println!(
                "Harmonic balance H = {} ({} samples/period): {} points on {} branch(es), {:.1} % of {var} {}–{} covered; {} stable, {} unstable",
                opts.harmonics,
                frc.samples,
                frc.points.len(),
                frc.branches.len(),
                100.0 * frc.coverage.fraction(),
                from,
                to,
                frc.points.iter().filter(|p| p.stable == Some(true)).count(),
                frc.points.iter().filter(|p| p.stable == Some(false)).count()
            );
            for line in coverage_lines(&frc, (from, to), var) {
                println!("  {line}");
            }
            for p in frc.points.iter().filter(|p| p.bifurcation.is_some()) {
                println!(
                    "  {:<16} branch {} at ω̄ = {:.5}, Ω̄ = {:.5}, p2p y_B = {:.4}",
                    bifurcation_name(p.bifurcation.expect("filtered")),
                    p.branch,
                    p.omega_rad_s / w1,
                    p.spin_rad_s / w1,
                    p.p2p_m[3] / z0
                );
            }
            if !cli.quiet {
                eprintln!(
                    "wrote {}/frc.csv, frc.json, frc_<coord>.svg/png",
                    cli.out.display()
                );
            }
        }
    }
    if let Some(message) = uncovered(&frc, (from, to), var) {
        if args.allow_partial {
            if !cli.quiet {
                eprintln!("warning: {message}");
            }
        } else {
            anyhow::bail!("{message} (the results are written; --allow-partial accepts them with exit code 0)");
        }
    }
    Ok(())
}
