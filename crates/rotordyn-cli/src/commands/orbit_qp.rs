//! `rotordyn orbit --method qp --omega-bar X`: the torus at one ω̄ by quasi-periodic harmonic
//! balance, the physical trajectory on it (a line on the torus), its envelope, its spectral
//! lines `k₁Ω + k₂ω` (exact, from the coefficients) and its stability.

use crate::cli::run::{Format, Global};
use anyhow::{anyhow, Result};
use rotordyn::analysis::observe::Quiet;
use rotordyn::analysis::orbit::combination_label;
use rotordyn::analysis::torus::{torus_study, TorusOptions, TorusPoint, TorusSolver, TorusStudy};
use rotordyn::model::system::RotorBearingSystem;
use rotordyn::numerics::qphbm::lattice::{cos_index, sin_index};
use rotordyn::request::orbit::OrbitRequest;
use rotordyn_io::artefacts::orbit::{torus_orbit_info, write_torus_orbit, TorusOrbit};
use rotordyn_io::artefacts::COORDS;
use rotordyn_io::error::ConfigError;

/// The journal and the approach of the request, checked (`orbit.rs`'s `orbit_flags`).
pub type Flags = Result<(usize, Option<(f64, usize)>), ConfigError>;

/// The checked flags: the journal (0 = A, 1 = B) and the approach, the list of ω̄ solved in
/// turn (ending at `--omega-bar`).
fn parse(s: &RotorBearingSystem, args: &OrbitRequest, flags: Flags) -> Result<(usize, Vec<f64>)> {
    let (journal, approach) = flags?;
    if s.spin() == 0.0 {
        return Err(ConfigError(
            "--method qp: the spin is zero, the response is periodic: use the default method"
                .into(),
        )
        .into());
    }
    // the approach: points from --approach-from to ω̄, each started from the previous one
    let list: Vec<f64> = match approach {
        None => vec![args.omega_bar],
        Some((a, n)) => (0..=n)
            .map(|i| a + (args.omega_bar - a) * i as f64 / n as f64)
            .collect(),
    };
    Ok((journal, list))
}

/// The torus at the last ω̄ of `list` (each solved from the previous), its stability, time
/// check, trajectory and lines.
fn compute(s: &RotorBearingSystem, args: &OrbitRequest, list: &[f64]) -> Result<TorusOrbit> {
    let opts = TorusOptions {
        stability: false,
        ..Default::default()
    };
    let curve = torus_study(s, &TorusStudy::points(opts.clone(), list), &mut Quiet)
        .map_err(rotordyn_io::wording::torus_error)?;
    let mut p = curve.points.last().cloned().expect("one point at least");
    if p.x.is_empty() {
        return Err(anyhow!(
            "the torus at ω̄ = {} did not converge (try --approach-from)",
            args.omega_bar
        ));
    }
    let mut solver = TorusSolver::new(
        s,
        &TorusOptions {
            from_bar: args.omega_bar,
            to_bar: args.omega_bar * 1.001,
            ..opts
        },
    )
    .map_err(|e| anyhow!("{e}"))?;
    let spectrum = solver.lyapunov(&p);
    p.stable = spectrum.as_ref().map(|sp| sp.stable);
    p.max_lyapunov = spectrum.as_ref().map(|sp| sp.max);
    p.time_check = solver.time_check(&p);
    let (omega, spin) = (p.omega_rad_s, p.spin_rad_s);
    // record: the longer of the plot window and 20 periods of the slower excitation
    let plot_periods = args.plot_periods.max(1);
    let plot_t = plot_periods as f64 * 2.0 * std::f64::consts::PI / omega;
    let record_t = plot_t.max(20.0 * 2.0 * std::f64::consts::PI / spin.min(omega));
    let n = args.samples;
    let dt = record_t / n as f64;
    let times: Vec<f64> = (0..n).map(|j| j as f64 * dt).collect();
    let states = solver.trajectory(&p, &times);
    let set = solver.balance().set().clone();
    Ok(TorusOrbit {
        omega_bar: args.omega_bar,
        lines: lines(&set, &p),
        truncation: set.truncation().to_string(),
        harmonics: set.len(),
        times,
        states,
        plot_samples: ((plot_t / dt).ceil() as usize).clamp(2, n),
        plot_periods,
        point: p,
    })
}

/// Spectral lines: harmonic (k₁, k₂) at |k₁Ω + k₂ω| (merged with the opposite sign), ascending.
fn lines(
    set: &rotordyn::numerics::qphbm::lattice::HarmonicSet,
    p: &TorusPoint,
) -> Vec<(i32, i32, f64, [f64; 5])> {
    let mut lines: Vec<(i32, i32, f64, [f64; 5])> = Vec::new();
    for (j, k) in set.harmonics().iter().enumerate() {
        let w = k[0] as f64 * p.spin_rad_s + k[1] as f64 * p.omega_rad_s;
        let (k1, k2, w) = if w < 0.0 {
            (-k[0], -k[1], -w)
        } else {
            (k[0], k[1], w)
        };
        let amp: [f64; 5] =
            std::array::from_fn(|i| p.x[cos_index(j) * 5 + i].hypot(p.x[sin_index(j) * 5 + i]));
        lines.push((k1, k2, w, amp));
    }
    lines.sort_by(|a, b| a.2.total_cmp(&b.2));
    lines
}

/// `rotordyn orbit --method qp` of the request `args`, with its checked `flags`.
pub fn run(cli: &Global, args: &OrbitRequest, flags: Flags) -> Result<()> {
    let ctx = cli.setup()?;
    let s = &ctx.system;
    let (journal, list) = parse(s, args, flags)?;
    let o = compute(s, args, &list)?;
    let stem = format!("orbit_{:.4}_qp", args.omega_bar);
    let out = &cli.out;
    let files = write_torus_orbit(s, &o, journal, out, &stem)?;
    match cli.format {
        Format::Json => println!(
            "{}",
            serde_json::to_string_pretty(&torus_orbit_info(s, &o, &files))?
        ),
        Format::Csv => print!(
            "{}",
            std::fs::read_to_string(out.join(format!("{stem}_lines.csv")))?
        ),
        Format::Table => {
            print_table(s, &o, journal);
            if !cli.quiet {
                eprintln!("wrote {} in {}", files.join(", "), out.display());
            }
        }
    }
    Ok(())
}

/// The table on standard output: quality, stability, envelope and the strongest lines of the
/// journal's y.
fn print_table(s: &RotorBearingSystem, o: &TorusOrbit, journal: usize) {
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let p = &o.point;
    let iy = 2 * journal + 1;
    println!(
        "Torus at ω̄ = {} (Ω̄ = {:.4}), {}: quality {}, stable {}, largest Lyapunov exponent {} 1/s",
        o.omega_bar,
        p.spin_rad_s / w1,
        o.truncation,
        p.quality.name(),
        p.stable.map_or("?".into(), |v| v.to_string()),
        p.max_lyapunov.map_or("?".into(), |v| format!("{v:.3}"))
    );
    println!(
        "  envelope p2p / z0 (± {:.1e}): {}",
        p.envelope_error_m / z0,
        COORDS
            .iter()
            .zip(p.p2p_m)
            .map(|(c, v)| format!("{c} {:.4}", v / z0))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!("  strongest lines (y{}):", ["A", "B"][journal]);
    let mut l = o.lines.clone();
    l.sort_by(|a, b| b.3[iy].total_cmp(&a.3[iy]));
    for (k1, k2, w, a) in l.iter().take(8) {
        println!(
            "    {:<10} ω/ω₁ = {:>8.4}  amplitude {:.4e}",
            combination_label(*k1, *k2),
            w / w1,
            a[iy] / z0
        );
    }
}
