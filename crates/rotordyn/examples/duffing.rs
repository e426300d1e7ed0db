//! Frequency response of the Duffing oscillator `q̈ + 0.05 q̇ + q + 0.1 q³ = 0.18 cos Ωt`
//! for `Ω ∈ [0.5, 1.6]` by harmonic balance, pseudo-arclength continuation and stability at
//! every point from the Floquet multipliers of the monodromy along the HB solution (or by
//! Hill's method with `--hill`).
//!
//! ```text
//! cargo run --release --example duffing -- [--harmonics H] [--samples N] [--hill]
//! ```
//!
//! Prints CSV to stdout: `omega, a1, max_abs_q, stable` (`a1 = sqrt(Qc1² + Qs1²)`), and a
//! summary with timing and the located folds to stderr.

use std::io::Write;
use std::time::Instant;

use rotordyn::numerics::continuation::{trace, ContinuationOptions, ObserverControl};
use rotordyn::numerics::hbm::harmonic_balance::HarmonicBalance;
use rotordyn::numerics::reference::Duffing;
use rotordyn::numerics::stability::hbm_floquet::{hbm_floquet, HbmFloquetOptions};
use rotordyn::numerics::stability::hill::{hill_stability, HillOptions};

fn parse_args() -> Result<(usize, Option<usize>, bool), String> {
    let mut harmonics = 7;
    let mut samples = None;
    let mut hill = false;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = |name: &str| -> Result<usize, String> {
            args.next()
                .ok_or(format!("{name} needs a value"))?
                .parse()
                .map_err(|e| format!("{name}: {e}"))
        };
        match arg.as_str() {
            "--harmonics" => harmonics = value("--harmonics")?,
            "--samples" => samples = Some(value("--samples")?),
            "--hill" => hill = true,
            "-h" | "--help" => {
                return Err("usage: duffing [--harmonics H] [--samples N] [--hill]".to_string())
            }
            other => return Err(format!("unknown argument {other}")),
        }
    }
    if harmonics == 0 {
        return Err("--harmonics must be at least 1".to_string());
    }
    if let Some(n) = samples {
        if n < 2 * harmonics + 1 {
            return Err(format!(
                "--samples must be at least 2H+1 = {}",
                2 * harmonics + 1
            ));
        }
    }
    Ok((harmonics, samples, hill))
}

fn main() {
    let (harmonics, samples, use_hill) = match parse_args() {
        Ok(a) => a,
        Err(msg) => {
            eprintln!("{msg}");
            std::process::exit(2);
        }
    };
    let duffing = Duffing::new(1.0, 0.05, 1.0, 0.1, 0.18);
    let mut hb = match samples {
        Some(n) => HarmonicBalance::with_samples(duffing, harmonics, n),
        None => HarmonicBalance::new(duffing, harmonics, 2),
    };
    let options = ContinuationOptions {
        lambda_min: 0.5,
        lambda_max: 1.6,
        ds_initial: 0.01,
        ds_min: 1e-6,
        ds_max: 0.05,
        newton_tol: 1e-10,
        ..Default::default()
    };
    let start = Instant::now();
    let x0 = hb
        .linearized_guess(options.lambda_min)
        .expect("linearised start");
    let mut out = std::io::stdout().lock();
    if writeln!(out, "omega,a1,max_abs_q,stable").is_err() {
        return;
    }
    let hill = HillOptions::default();
    let floquet = HbmFloquetOptions::default();
    let mut failures = 0usize;
    let mut stability_seconds = 0.0;
    let branch = trace(&mut hb, &x0, &options, |hb, point| {
        let stability_start = Instant::now();
        let verdict = if use_hill {
            hill_stability(hb, &point.x, point.lambda, &hill)
        } else {
            hbm_floquet(hb, &point.x, point.lambda, &floquet)
        };
        stability_seconds += stability_start.elapsed().as_secs_f64();
        let stable = match verdict {
            Ok(s) => s.stable.to_string(),
            Err(_) => {
                failures += 1;
                "unknown".to_string()
            }
        };
        let line = writeln!(
            out,
            "{:.10},{:.10},{:.10},{}",
            point.lambda,
            hb.first_harmonic_amplitude(&point.x, 0),
            hb.max_abs(&point.x)[0],
            stable
        );
        // Stop quietly if stdout is closed (e.g. piped into `head`).
        if line.is_ok() {
            ObserverControl::Continue
        } else {
            ObserverControl::Stop
        }
    })
    .expect("continuation start");
    let elapsed = start.elapsed().as_secs_f64();
    let n = branch.points.len();
    eprintln!(
        "# H = {harmonics}, N = {} samples: {n} points in {elapsed:.3} s ({:.0} points/s; \
         of which stability ({}) {stability_seconds:.3} s), stop: {:?}",
        hb.samples(),
        n as f64 / elapsed,
        if use_hill { "Hill" } else { "monodromy" },
        branch.stop
    );
    for fold in branch.folds() {
        eprintln!(
            "# fold at omega = {:.8}, a1 = {:.6} (located: {})",
            fold.lambda,
            hb.first_harmonic_amplitude(&fold.x, 0),
            fold.located
        );
    }
    if failures > 0 {
        eprintln!("# {failures} stability evaluations failed");
    }
}
