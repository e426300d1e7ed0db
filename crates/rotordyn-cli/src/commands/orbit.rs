//! `rotordyn orbit --omega-bar X`: a steady time history, the journal orbit and the spectra
//! with their lines labelled as combinations `mΩ + nω`.

use crate::cli::run::{flag_error, App, Format, Global, Run};
use anyhow::Result;
use rotordyn::analysis::observe::Quiet;
use rotordyn::analysis::orbit::{combination_label, compute, OrbitData, OrbitError, OrbitOptions};
use rotordyn::model::system::RotorBearingSystem;
use rotordyn::request::orbit::OrbitRequest;
use rotordyn_io::artefacts::orbit::{info, write_files};
use rotordyn_io::artefacts::COORDS;
use rotordyn_io::error::ConfigError;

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

impl Run for OrbitArgs {
    fn folder(&self) -> Option<&'static str> {
        Some("orbit")
    }

    fn check(&self) -> Result<(), ConfigError> {
        self.request()
            .validate()
            .map_err(|e| flag_error::<Self>(&e))
    }

    fn run(&self, g: &Global, _: &App) -> Result<()> {
        if self.method == "qp" {
            crate::commands::orbit_qp::run(g, &self.request(), orbit_flags(self))
        } else {
            run(g, self)
        }
    }
}

fn run(cli: &Global, args: &OrbitArgs) -> Result<()> {
    let ctx = cli.setup()?;
    let s = &ctx.system;
    let opts = ctx.steady_options()?;
    let (journal, approach) = orbit_flags(args)?;
    let orbit_opts = OrbitOptions {
        steady: opts,
        samples: args.samples,
        plot_periods: args.plot_periods.max(1),
        ..OrbitOptions::default()
    };
    let d = compute(s, args.omega_bar, approach, &orbit_opts, &mut Quiet).map_err(|e| match e {
        OrbitError::Invalid(e) => anyhow::Error::from(ConfigError(format!(
            "--{}: {}",
            e.field.replace('_', "-"),
            e.reason
        ))),
        other => anyhow::Error::from(other),
    })?;
    let stem = format!("orbit_{:.4}", args.omega_bar);
    let files = write_files(s, &d, journal, &cli.out, &stem, false)?;
    let info = info(s, &d, &files);
    match cli.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&info)?),
        Format::Csv => print!(
            "{}",
            std::fs::read_to_string(cli.out.join(format!("{stem}_lines.csv")))?
        ),
        Format::Table => {
            print_table(s, args.omega_bar, &d);
            if !cli.quiet {
                eprintln!("wrote {} in {}", files.join(", "), cli.out.display());
            }
        }
    }
    Ok(())
}

/// The table on standard output: how the orbit was obtained, loops, p2p and the strongest
/// lines.
fn print_table(s: &RotorBearingSystem, omega_bar: f64, d: &OrbitData) {
    let z0 = s.reference_length_m();
    let st = &d.orbit.steady;
    let dg = &st.diagnostics;
    let how = match (dg.method, dg.stability) {
        (rotordyn::analysis::steady::Method::Shooting, Some(stab)) => format!(
            "periodic orbit by shooting ({} iterations, {}, largest Floquet multiplier {:.4})",
            st.windows,
            if stab.stable { "stable" } else { "unstable" },
            stab.max_multiplier
        ),
        (m, _) => format!("{} marching, {} windows", m.as_str(), st.windows),
    };
    println!(
        "Orbit at ω̄ = {} (Ω̄ = {:.4}): {}, {how}, estimated p2p error {:.1e}; journal A {} loop(s), B {} loop(s) per period",
        omega_bar,
        s.spin() / s.omega1(),
        st.outcome.as_str(),
        dg.error_estimate,
        d.loops[0],
        d.loops[1]
    );
    if let (Some(spread), Some(res)) = (dg.phase_spread, dg.phase_resolution_deg) {
        println!(
            "  locked ratio: envelope over {} relative phases ({res:.1}° apart), phase spread {spread:.3}; the orbit shown is at the run's own phase",
            dg.phases
        );
    } else if let Some(res) = dg.phase_resolution_deg {
        println!("  torus envelope, relative-phase resolution {res:.1}°");
    }
    if let Some(n) = &dg.note {
        println!("  note: {n}");
    }
    println!(
        "  p2p / z0: {}",
        COORDS
            .iter()
            .zip(st.p2p_m)
            .map(|(c, v)| format!("{c} {:.4}", v / z0))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!("  strongest lines:");
    let mut lines = d.lines.clone();
    lines.sort_by(|a, b| b.amplitude_m.total_cmp(&a.amplitude_m));
    for l in lines.iter().take(10) {
        println!(
            "    {:<3} ω/ω₁ = {:>8.4}  amplitude {:.4e}  {}",
            COORDS[l.coordinate],
            l.omega_rad_s / s.omega1(),
            l.amplitude_m / z0,
            l.combination
                .map_or("(unlabelled)".to_string(), |(m, n)| combination_label(m, n))
        );
    }
}

/// The journal (0 = A, 1 = B) and the approach of `rotordyn orbit`'s request, checked by the
/// engine ([`OrbitRequest::validate`](rotordyn::request::orbit::OrbitRequest::validate)).
///
/// # Errors
///
/// The request's error, naming the flag.
pub fn orbit_flags(args: &OrbitArgs) -> Result<(usize, Option<(f64, usize)>), ConfigError> {
    // the request was validated before the command ran ([`Run::check`])
    let req = args.request();
    let journal = req
        .journal_index()
        .map_err(|e| flag_error::<OrbitArgs>(&e))?;
    Ok((journal, req.approach()))
}
