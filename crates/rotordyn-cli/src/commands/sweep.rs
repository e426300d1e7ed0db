//! `rotordyn sweep`: the frequency response by time integration, up and/or down in ω̄, rows
//! written as they are computed.

use crate::cli::run::{flag_error, App, Format, Global, Run};
use crate::sweep_control::{check_outcomes, regime_warning, resume_precheck, Control};
use anyhow::Result;
use rotordyn::analysis::steady::Outcome;
use rotordyn::request::sweep::SweepRequest;
use rotordyn_io::config::{DirectionCfg, StartCfg};
use rotordyn_io::context::Context as RunContext;
use rotordyn_io::error::ConfigError;

use crate::sweep_control::{execute_with, plan_for};
use rotordyn_io::artefacts::sweep::{plot_coordinates, table, SweepRun};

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

impl Run for SweepArgs {
    fn folder(&self) -> Option<&'static str> {
        Some("sweep")
    }

    fn keep(&self) -> &'static [&'static str] {
        if self.resume {
            crate::sweep_control::RESUME_KEEP
        } else {
            &[]
        }
    }

    fn check(&self) -> Result<(), ConfigError> {
        self.request()
            .validate()
            .map_err(|e| flag_error::<Self>(&e))
    }

    fn preflight(&self, ctx: &RunContext) -> Result<()> {
        plan_for::<Self>(ctx, &self.request())?;
        plot_coordinates(&self.plot)?;
        Ok(())
    }

    fn run(&self, g: &Global, _: &App) -> Result<()> {
        run(g, self)
    }
}

pub fn run(cli: &Global, args: &SweepArgs) -> Result<()> {
    let ctx = cli.setup()?;
    let plan = plan_for::<SweepArgs>(&ctx, &args.request())?;
    let coords = plot_coordinates(&args.plot)?;
    if args.resume {
        resume_precheck(&cli.out)?;
    }
    crate::interrupt::stoppable();
    let control = Control {
        resume: args.resume,
        stop: Some(crate::interrupt::flag()),
    };
    let run = execute_with(&ctx, cli, &plan, &coords, args.linear_y, &cli.out, &control)?;
    report_run(cli, &ctx, &plan, &run)?;
    if !cli.quiet {
        if let Some(w) = regime_warning(&ctx, &run.points) {
            eprintln!("warning: {w}");
        }
    }
    let total = plan.total_points();
    if run.interrupted {
        return Err(crate::interrupt::Interrupted(format!(
            "interrupted: {} of {total} points done and kept in {}; continue with the same \
             command and --resume",
            run.points.len(),
            cli.out.display()
        ))
        .into());
    }
    check_outcomes(&run.points, args.strict)
}

fn report_run(
    cli: &Global,
    ctx: &RunContext,
    plan: &rotordyn::analysis::sweep::SweepOptions,
    run: &SweepRun,
) -> Result<()> {
    let s = &ctx.system;
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let (result, meta, wall) = (&run.points, &run.meta, run.wall_s);
    let dirs = &plan.directions;
    let n = plan.omegas_rad_s.len();
    let (from, to) = (plan.omegas_rad_s[0] / w1, plan.omegas_rad_s[n - 1] / w1);
    let counts = |o: &str| {
        result
            .iter()
            .filter(|p| p.result.outcome.as_str() == o)
            .count()
    };
    let csv = table(result, w1, z0).to_csv()?;
    match cli.format {
        Format::Csv => print!("{csv}"),
        Format::Json => println!("{}", serde_json::to_string_pretty(meta)?),
        Format::Table => {
            println!(
                "Sweep ω̄ {from:.4}…{to:.4}, {n} points × {} direction(s), Ω̄ = {:.4}: {} steady, {} not steady, {} failed; {:.1} s wall",
                dirs.len(),
                s.spin() / w1,
                counts("steady"),
                counts("not_steady"),
                counts("failed"),
                wall
            );
            for d in dirs {
                let peak = result
                    .iter()
                    .filter(|p| {
                        p.direction == *d && !matches!(p.result.outcome, Outcome::Failed(_))
                    })
                    .max_by(|a, b| a.result.p2p_m[3].total_cmp(&b.result.p2p_m[3]));
                if let Some(p) = peak {
                    println!(
                        "  {}: largest p2p y_B = {:.4} z0 at ω̄ = {:.4}",
                        d.as_str(),
                        p.result.p2p_m[3] / z0,
                        p.result.omega_rad_s / w1
                    );
                }
            }
            if !cli.quiet {
                eprintln!(
                    "wrote {}/sweep.csv, sweep.json and plots",
                    cli.out.display()
                );
            }
        }
    }
    Ok(())
}
