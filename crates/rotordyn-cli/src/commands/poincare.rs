//! `rotordyn poincare --omega-bar X`: the steady motion strobed once per period of the support
//! vibration (or of the spin), from rest after the transient ([`rotordyn::analysis::poincare`]):
//! the points (`poincare_X.csv`), what they look like (`poincare_X.json`: a few points, a closed
//! curve or a cloud, with the correlation dimension, and the balls' contact over the points'
//! span) and a plot of two coordinates.

use crate::cli::run::{flag, App, Format, Global, Run};
use anyhow::Result;
use rotordyn::analysis::options::InvalidOption;
use rotordyn::analysis::poincare::{
    section, PoincareError, PoincareOptions, PoincareSection, Strobe,
};
use rotordyn::analysis::steady::RunState;
use rotordyn::model::system::RotorBearingSystem;
use rotordyn_io::error::ConfigError;
use rotordyn_io::output::write_atomic;
use rotordyn_io::plot::{Chart, LineStyle, Series};

/// The strobe of `rotordyn poincare`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum StrobeArg {
    /// Every period 2π/ω of the support vibration.
    Support,
    /// Every revolution 2π/Ω of the rotor.
    Spin,
}

/// Options of `rotordyn poincare`.
#[derive(Debug, clap::Args)]
pub struct PoincareArgs {
    /// Support frequency ω̄ = ω/ω₁.
    #[arg(long, allow_negative_numbers = true)]
    pub omega_bar: f64,
    /// The excitation whose period is strobed.
    #[arg(long, value_enum, default_value_t = StrobeArg::Support)]
    pub strobe: StrobeArg,
    /// Points of the section (16 to 100000).
    #[arg(long, default_value_t = 400, allow_negative_numbers = true)]
    pub points: usize,
    /// Strobe periods integrated and discarded after the steady-state computation.
    #[arg(long, default_value_t = 50, allow_negative_numbers = true)]
    pub discard: usize,
    /// The two coordinates plotted against each other: two of xA, yA, xB, yB, zA (z0) and
    /// vxA, vyA, vxB, vyB, vzA (m/s), comma-separated.
    #[arg(long, default_value = "xB,yB")]
    pub plot: String,
}

/// The coordinates of a state `[q, q̇]`, as the CSV names them.
const NAMES: [&str; 10] = [
    "xA", "yA", "xB", "yB", "zA", "vxA", "vyA", "vxB", "vyB", "vzA",
];

impl PoincareArgs {
    /// The engine's options with the configured steady-state options `steady`.
    fn options(&self, steady: rotordyn::analysis::steady::SteadyOptions) -> PoincareOptions {
        PoincareOptions {
            steady,
            strobe: match self.strobe {
                StrobeArg::Support => Strobe::Support,
                StrobeArg::Spin => Strobe::Spin,
            },
            points: self.points,
            discard: self.discard,
            ..PoincareOptions::default()
        }
    }

    /// The indices of the plotted pair.
    fn plotted(&self) -> Result<(usize, usize), ConfigError> {
        let bad = || {
            ConfigError(format!(
                "--plot: `{}` is not two of {} (comma-separated)",
                self.plot,
                NAMES.join(", ")
            ))
        };
        let ids: Vec<usize> = self
            .plot
            .split(',')
            .map(|n| NAMES.iter().position(|c| *c == n.trim()).ok_or_else(bad))
            .collect::<Result<_, _>>()?;
        match ids[..] {
            [a, b] if a != b => Ok((a, b)),
            _ => Err(bad()),
        }
    }
}

/// An option's error, named by its flag.
fn invalid(e: &InvalidOption) -> ConfigError {
    ConfigError(format!("{}: {}", flag::<PoincareArgs>(e.field), e.reason))
}

impl Run for PoincareArgs {
    fn folder(&self) -> Option<&'static str> {
        Some("poincare")
    }

    fn check(&self) -> Result<(), ConfigError> {
        self.options(Default::default())
            .validate_at(self.omega_bar)
            .map_err(|e| invalid(&e))?;
        self.plotted().map(|_| ())
    }

    fn run(&self, g: &Global, _: &App) -> Result<()> {
        let ctx = g.setup()?;
        let s = &ctx.system;
        let opts = self.options(ctx.steady_options()?);
        let sec = section(s, self.omega_bar, &RunState::rest(s), &opts).map_err(|e| match e {
            PoincareError::Invalid(e) => invalid(&e).into(),
            PoincareError::NoSpin => anyhow::Error::from(ConfigError(
                "--strobe spin: the spin is zero (excitation.spin_bar)".into(),
            )),
            other => anyhow::anyhow!("{other}"),
        })?;
        let stem = format!("poincare_{:.4}", self.omega_bar);
        let csv = rotordyn_io::artefacts::poincare::table(s, &sec).to_csv()?;
        write_atomic(&g.out.join(format!("{stem}.csv")), csv.as_bytes())?;
        write_plot(s, &sec, self.plotted()?, &g.out, &stem)?;
        let files: Vec<String> = [".csv", ".json", ".svg", ".png"]
            .iter()
            .map(|e| format!("{stem}{e}"))
            .collect();
        let summary = rotordyn_io::artefacts::poincare::meta(s, &sec, &files);
        write_atomic(
            &g.out.join(format!("{stem}.json")),
            serde_json::to_string_pretty(&summary)?.as_bytes(),
        )?;
        match g.format {
            Format::Csv => print!("{csv}"),
            Format::Json => println!("{}", serde_json::to_string_pretty(&summary)?),
            Format::Table => {
                print_table(s, &sec);
                if !g.quiet {
                    eprintln!("wrote {}/{stem}.csv, .json, .svg, .png", g.out.display());
                }
            }
        }
        Ok(())
    }
}

/// A scatter plot of the pair `(a, b)` of coordinates.
fn write_plot(
    s: &RotorBearingSystem,
    sec: &PoincareSection,
    (a, b): (usize, usize),
    out: &std::path::Path,
    stem: &str,
) -> Result<()> {
    let z0 = s.reference_length_m();
    let value = |y: &[f64; 10], i: usize| if i < 5 { y[i] / z0 } else { y[i] };
    let unit = |i: usize| if i < 5 { "z0" } else { "m/s" };
    let shape = &sec.shape;
    let dimension = shape
        .dimension
        .map_or(String::new(), |d| format!(", D₂ = {d:.2}"));
    let chart = Chart {
        title: format!(
            "Poincaré section at ω̄ = {} (strobe {}): {}{dimension}",
            sec.omega_bar,
            if sec.strobe == Strobe::Support {
                "2π/ω"
            } else {
                "2π/Ω"
            },
            shape.kind.as_str()
        ),
        x_label: format!("{} ({})", NAMES[a], unit(a)),
        y_label: format!("{} ({})", NAMES[b], unit(b)),
        series: vec![Series {
            label: format!("{} points", sec.t.len()),
            points: sec
                .states
                .iter()
                .map(|y| (value(y, a), value(y, b)))
                .collect(),
            style: LineStyle::Points,
            color: 0,
        }],
        equal_axes: a < 5 && b < 5,
        ..Chart::default()
    };
    chart.save(&out.join(stem), (800, 720))
}

/// The summary as text.
fn print_table(s: &RotorBearingSystem, sec: &PoincareSection) {
    let shape = &sec.shape;
    println!(
        "Poincaré section at ω̄ = {}, Ω̄ = {:.4}: {} points strobed every {} ({:.4e} s), after a \
         transient that ended {}",
        sec.omega_bar,
        s.spin() / s.omega1(),
        sec.t.len(),
        if sec.strobe == Strobe::Support {
            "2π/ω"
        } else {
            "2π/Ω"
        },
        sec.period_s,
        sec.steady.outcome.as_str()
    );
    let dimension = shape
        .dimension
        .map_or("-".to_string(), |d| format!("{d:.3}"));
    println!(
        "  shape: {} ({} distinct point(s){}; correlation dimension {dimension})",
        shape.kind.as_str(),
        shape.distinct,
        if shape.distinct > rotordyn::analysis::poincare::MAX_PERIODIC_POINTS {
            " or more"
        } else {
            ""
        }
    );
    for (name, c) in ["A", "B"].iter().zip(sec.contact.iter().flatten()) {
        println!(
            "  bearing {name}: ball loads {:.1}–{:.1} N, max pressure {:.3} GPa, unloaded {:.1} % \
             of ball-time, {:.2} openings per period, re-contact up to {:.3} m/s",
            c.min_ball_load_n,
            c.max_ball_load_n,
            c.max_contact_pressure_pa / 1e9,
            100.0 * c.unloaded_share,
            c.openings_per_period,
            c.max_recontact_speed_m_s
        );
    }
}
