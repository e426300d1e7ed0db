//! `rotordyn campbell`: frequencies against spin, CSV plus SVG and PNG.

use crate::cli::run::{flag_error, App, Format, Global, Run};
use anyhow::Result;
use rotordyn::analysis::campbell::{campbell_study, CampbellOptions};
use rotordyn::analysis::observe::Quiet;
use rotordyn::request::campbell::CampbellRequest;
use rotordyn_io::artefacts::campbell::write_campbell;
use rotordyn_io::error::ConfigError;
use serde_json::json;

/// Options of `rotordyn campbell`.
#[derive(Debug, clap::Args)]
pub struct CampbellArgs {
    /// First spin Ω̄ = Ω/ω₁ (default: campbell.spin_bar_from).
    #[arg(long, allow_negative_numbers = true)]
    pub spin_bar_from: Option<f64>,
    /// Last spin Ω̄ (default: campbell.spin_bar_to).
    #[arg(long, allow_negative_numbers = true)]
    pub spin_bar_to: Option<f64>,
    /// Number of spins (default: campbell.points).
    #[arg(long, allow_negative_numbers = true)]
    pub points: Option<i64>,
}

impl CampbellArgs {
    /// The engine's request, field for field.
    pub fn request(&self) -> CampbellRequest {
        CampbellRequest {
            spin_bar_from: self.spin_bar_from,
            spin_bar_to: self.spin_bar_to,
            points: self.points,
        }
    }
}

impl Run for CampbellArgs {
    fn folder(&self) -> Option<&'static str> {
        Some("campbell")
    }

    fn check(&self) -> Result<(), ConfigError> {
        self.request()
            .validate()
            .map_err(|e| flag_error::<Self>(&e))
    }

    fn run(&self, g: &Global, _: &App) -> Result<()> {
        run(g, self.spin_bar_from, self.spin_bar_to, self.points)
    }
}

fn run(cli: &Global, from: Option<f64>, to: Option<f64>, points: Option<i64>) -> Result<()> {
    let ctx = cli.setup()?;
    let cfg = &ctx.loaded.config.campbell;
    // every value was range-checked where it came from (flag or key); the message names that
    let pick = |flag: Option<f64>, name: &'static str, cfg: f64, key: &'static str| match flag {
        Some(v) => (v, name),
        None => (cfg, key),
    };
    let (from, from_src) = pick(
        from,
        "--spin-bar-from",
        cfg.spin_bar_from,
        "campbell.spin_bar_from",
    );
    let (to, to_src) = pick(to, "--spin-bar-to", cfg.spin_bar_to, "campbell.spin_bar_to");
    let points = points.map_or(cfg.points, |p| p as usize);
    if to <= from {
        return Err(ConfigError(format!(
            "{to_src}: the spin range needs from < to, got {from_src} = {from}, {to_src} = {to}"
        ))
        .into());
    }
    let s = &ctx.system;
    let n = points;
    let study = CampbellOptions {
        spin_bar_from: from,
        spin_bar_to: to,
        points: n,
    };
    let diagram = campbell_study(s, &study, &mut Quiet)?;
    let csv = write_campbell(s, &diagram, &cli.out)?;
    print_campbell(cli, s, &diagram, &csv, (from, to, n), &cli.out)
}

fn print_campbell(
    cli: &Global,
    s: &rotordyn::model::system::RotorBearingSystem,
    diagram: &rotordyn::analysis::campbell::Campbell,
    csv: &str,
    (from, to, n): (f64, f64, usize),
    out: &std::path::Path,
) -> Result<()> {
    let w1 = s.omega1();
    match cli.format {
        Format::Csv => print!("{csv}"),
        Format::Json => {
            let v = json!({
                "omega1_rad_s": w1,
                "spin_bar": diagram.spins_rad_s.iter().map(|x| x / w1).collect::<Vec<_>>(),
                "tracks": diagram.tracks.iter().map(|t| json!({
                    "mode": t.id,
                    "shape": t.shape.as_str(),
                    "whirl": t.whirl.as_str(),
                    "omega_bar": t.modes.iter().map(|m| m.omega_bar).collect::<Vec<_>>(),
                    "damping_ratio": t.modes.iter().map(|m| m.damping_ratio).collect::<Vec<_>>(),
                })).collect::<Vec<_>>(),
                "critical_speeds": diagram.critical_speeds.iter().map(|c| json!({
                    "mode": c.track,
                    "spin_bar": c.spin_bar,
                    "spin_rad_s": c.spin_rad_s,
                    "rpm": c.spin_rad_s * 60.0 / (2.0 * std::f64::consts::PI),
                })).collect::<Vec<_>>(),
                "files": ["campbell.csv", "campbell.svg", "campbell.png"],
            });
            println!("{}", serde_json::to_string_pretty(&v)?);
        }
        Format::Table => {
            println!("Campbell diagram, Ω̄ from {from} to {to} ({n} spins), ω₁ = {w1:.3} rad/s");
            println!(
                "{:>4}  {:<12} {:<9} {:>12} {:>12}",
                "mode", "shape", "whirl", "ω̄ at first", "ω̄ at last"
            );
            for t in &diagram.tracks {
                println!(
                    "{:>4}  {:<12} {:<9} {:>12.4} {:>12.4}",
                    t.id,
                    t.shape.as_str(),
                    t.whirl.as_str(),
                    t.modes[0].omega_bar,
                    t.modes.last().map_or(f64::NAN, |m| m.omega_bar)
                );
            }
            if diagram.critical_speeds.is_empty() {
                println!("No synchronous critical speed (ω = Ω) in this range.");
            } else {
                println!("Synchronous critical speeds (ω = Ω):");
                for c in &diagram.critical_speeds {
                    let t = &diagram.tracks[c.track - 1];
                    println!(
                        "  mode {} ({} {}): Ω̄ = {:.4}, Ω = {:.2} rad/s = {:.0} rpm",
                        c.track,
                        t.shape.as_str(),
                        t.whirl.as_str(),
                        c.spin_bar,
                        c.spin_rad_s,
                        c.spin_rad_s * 60.0 / (2.0 * std::f64::consts::PI)
                    );
                }
            }
            if !cli.quiet {
                eprintln!(
                    "wrote {}/campbell.csv, campbell.svg, campbell.png",
                    out.display()
                );
            }
        }
    }
    Ok(())
}
