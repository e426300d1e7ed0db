//! `rotordyn orbit --omega-bar X`: a steady time history, the journal orbit and the spectra
//! with their lines labelled as combinations `mΩ + nω`.

use crate::artefacts::orbit::{info, write_files};
use crate::artefacts::COORDS;
use crate::cli::{flag_error, Cli, OrbitArgs};
use crate::context::setup;
use crate::error::ConfigError;
use crate::output::Format;
use anyhow::Result;
use rotordyn::analysis::observe::Quiet;
use rotordyn::analysis::orbit::{combination_label, compute, OrbitData, OrbitError, OrbitOptions};
use rotordyn::model::system::RotorBearingSystem;

pub fn run(cli: &Cli, args: &OrbitArgs) -> Result<()> {
    let ctx = setup(cli)?;
    let s = &ctx.system;
    let opts = ctx
        .loaded
        .config
        .sweep
        .steady_options(s.reference_length_m())?;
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
    // the request was validated before the command ran (`cli::check_options`)
    let req = args.request();
    let journal = req.journal_index().map_err(|e| flag_error("orbit", &e))?;
    Ok((journal, req.approach()))
}
