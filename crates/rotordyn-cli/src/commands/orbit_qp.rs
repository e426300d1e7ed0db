//! `rotordyn orbit --method qp --omega-bar X`: the torus at one ω̄ by quasi-periodic harmonic
//! balance, the physical trajectory on it (a line on the torus), its envelope, its spectral
//! lines `k₁Ω + k₂ω` (exact, from the coefficients) and its stability.

use super::setup;
use super::sweep::COORDS;
use crate::cli::{Cli, OrbitArgs};
use crate::config::ConfigError;
use crate::output::{csv_string, num, short, write_atomic, Format};
use crate::plot::{Chart, LineStyle, Series};
use anyhow::{anyhow, Result};
use rotordyn::analysis::orbit::combination_label;
use rotordyn::analysis::torus::{solve_torus_points, TorusOptions, TorusSolver};
use rotordyn::numerics::qphbm::lattice::{cos_index, sin_index};
use serde_json::json;

/// `rotordyn orbit --method qp`.
pub fn run(cli: &Cli, args: &OrbitArgs) -> Result<()> {
    let ctx = setup(cli)?;
    let s = &ctx.system;
    if !(args.omega_bar.is_finite() && args.omega_bar > 0.0) {
        return Err(ConfigError(format!(
            "--omega-bar: must be a positive number, got {}",
            args.omega_bar
        ))
        .into());
    }
    if !(64..=4_000_000).contains(&args.samples) {
        return Err(ConfigError(format!(
            "--samples: must be between 64 and 4000000, got {}",
            args.samples
        ))
        .into());
    }
    let journal = match args.journal.to_ascii_uppercase().as_str() {
        "A" => 0,
        "B" => 1,
        other => return Err(ConfigError(format!("--journal: must be A or B, got {other}")).into()),
    };
    if s.spin() == 0.0 {
        return Err(ConfigError(
            "--method qp: the spin is zero, the response is periodic: use the default method"
                .into(),
        )
        .into());
    }
    // the approach: points from --approach-from to ω̄, each started from the previous one
    let list: Vec<f64> = match args.approach_from {
        None => vec![args.omega_bar],
        Some(a) if a.is_finite() && a > 0.0 => {
            let n = args.approach_steps.max(1);
            (0..=n)
                .map(|i| a + (args.omega_bar - a) * i as f64 / n as f64)
                .collect()
        }
        Some(a) => {
            return Err(ConfigError(format!(
                "--approach-from: must be a positive number, got {a}"
            ))
            .into())
        }
    };
    let opts = TorusOptions {
        stability: false,
        ..Default::default()
    };
    let curve = solve_torus_points(s, &list, &opts, |_| {}).map_err(|e| anyhow!("{e}"))?;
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
            ..opts.clone()
        },
    )
    .map_err(|e| anyhow!("{e}"))?;
    let spectrum = solver.lyapunov(&p);
    p.stable = spectrum.as_ref().map(|sp| sp.stable);
    p.max_lyapunov = spectrum.as_ref().map(|sp| sp.max);
    p.time_check = solver.time_check(&p);
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let omega = p.omega_rad_s;
    let spin = p.spin_rad_s;
    // record: the longer of the plot window and 20 periods of the slower excitation
    let slow = spin.min(omega);
    let plot_t = args.plot_periods.max(1) as f64 * 2.0 * std::f64::consts::PI / omega;
    let record_t = plot_t.max(20.0 * 2.0 * std::f64::consts::PI / slow);
    let n = args.samples;
    let dt = record_t / n as f64;
    let times: Vec<f64> = (0..n).map(|j| j as f64 * dt).collect();
    let states = solver.trajectory(&p, &times);
    let stem = format!("orbit_{:.4}_qp", args.omega_bar);
    let out = &cli.out;
    std::fs::create_dir_all(out)?;
    let rows: Vec<Vec<String>> = times
        .iter()
        .zip(&states)
        .map(|(t, y)| {
            let mut r = vec![num(*t), num(t * w1)];
            r.extend(y[..5].iter().map(|v| short(v / z0)));
            r
        })
        .collect();
    write_atomic(
        &out.join(format!("{stem}.csv")),
        csv_string(&["t_s", "tau", "xA", "yA", "xB", "yB", "zA"], &rows)?.as_bytes(),
    )?;
    let unit = if s.preload().is_some() { "z0" } else { "µm" };
    let (ix, iy) = (2 * journal, 2 * journal + 1);
    let name = ["A", "B"][journal];
    let plot_n = ((plot_t / dt).ceil() as usize).clamp(2, n);
    Chart {
        title: format!(
            "Journal {name} on the torus at ω/ω₁ = {:.4}, Ω/ω₁ = {:.4}: {} periods 2π/ω",
            args.omega_bar,
            spin / w1,
            args.plot_periods.max(1)
        ),
        x_label: format!("x{name} / {unit}"),
        y_label: format!("y{name} / {unit}"),
        series: vec![Series {
            label: String::new(),
            points: states[..plot_n]
                .iter()
                .map(|y| (y[ix] / z0, y[iy] / z0))
                .collect(),
            style: LineStyle::Solid,
            color: 0,
        }],
        equal_axes: true,
        ..Default::default()
    }
    .save(&out.join(&stem), (720, 720))?;
    // spectral lines: harmonic (k₁, k₂) at |k₁Ω + k₂ω| (merged with the opposite sign)
    let set = solver.balance().set().clone();
    let mut lines: Vec<(i32, i32, f64, [f64; 5])> = Vec::new();
    for (j, k) in set.harmonics().iter().enumerate() {
        let w = k[0] as f64 * spin + k[1] as f64 * omega;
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
    let line_rows: Vec<Vec<String>> = lines
        .iter()
        .map(|(k1, k2, w, a)| {
            let mut r = vec![
                k1.to_string(),
                k2.to_string(),
                short(w / w1),
                combination_label(*k1, *k2),
            ];
            r.extend(a.iter().map(|v| short(v / z0)));
            r
        })
        .collect();
    write_atomic(
        &out.join(format!("{stem}_lines.csv")),
        csv_string(
            &[
                "k_spin",
                "k_support",
                "omega_over_omega1",
                "label",
                "amp_xA",
                "amp_yA",
                "amp_xB",
                "amp_yB",
                "amp_zA",
            ],
            &line_rows,
        )?
        .as_bytes(),
    )?;
    let files = vec![
        format!("{stem}.csv"),
        format!("{stem}.svg"),
        format!("{stem}.png"),
        format!("{stem}_lines.csv"),
    ];
    let info = json!({
        "method": "qp",
        "omega_bar": args.omega_bar,
        "spin_bar": spin / w1,
        "truncation": set.truncation().to_string(),
        "harmonics": set.len(),
        "p2p": COORDS.iter().zip(p.p2p_m).map(|(c, v)| (c.to_string(), json!(v / z0))).collect::<serde_json::Map<_, _>>(),
        "envelope_error_z0": p.envelope_error_m / z0,
        "residual": p.residual,
        "fine_residual": p.fine_residual,
        "harmonic_share": p.harmonic_share,
        "quality": p.quality.name(),
        "stable": p.stable,
        "max_lyapunov_per_s": p.max_lyapunov,
        "time_check": p.time_check.as_ref().map(|c| json!({"stable": c.stable, "rate_per_s": c.rate})),
        "files": files,
    });
    match cli.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&info)?),
        Format::Csv => print!(
            "{}",
            std::fs::read_to_string(out.join(format!("{stem}_lines.csv")))?
        ),
        Format::Table => {
            println!(
                "Torus at ω̄ = {} (Ω̄ = {:.4}), {}: quality {}, stable {}, largest Lyapunov exponent {} 1/s",
                args.omega_bar,
                spin / w1,
                set.truncation(),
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
            println!("  strongest lines (y{name}):");
            let mut l = lines.clone();
            l.sort_by(|a, b| b.3[iy].total_cmp(&a.3[iy]));
            for (k1, k2, w, a) in l.iter().take(8) {
                println!(
                    "    {:<10} ω/ω₁ = {:>8.4}  amplitude {:.4e}",
                    combination_label(*k1, *k2),
                    w / w1,
                    a[iy] / z0
                );
            }
            if !cli.quiet {
                eprintln!("wrote {} in {}", files.join(", "), out.display());
            }
        }
    }
    Ok(())
}
