//! A short up sweep of the seed paper's case (the rotor on its preloaded ball bearings under
//! unbalance and support vibration, [`SystemSpec::paper_default`]) through the engine's sweep
//! study, printing a small table: ω̄, the peak-to-peak of the journals' radial motion and the
//! axial motion in units of the preload approach z0, the method and the outcome.
//!
//! ```text
//! cargo run --release --example paper_sweep -- [--from 0.5] [--to 1.1] [--points 7]
//! ```
//!
//! The observer prints each point as it finishes (on standard error) and would be where a
//! program checkpoints or stops the sweep.

use rotordyn::analysis::observe::{Flow, Progress};
use rotordyn::analysis::sweep::{run_sweep, Direction, PointDone, SweepOptions};
use rotordyn::model::system::{RotorBearingSystem, SystemSpec};

fn parse_args() -> Result<(f64, f64, usize), String> {
    let (mut from, mut to, mut points) = (0.5, 1.1, 7usize);
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let value = args.next().ok_or(format!("{arg} needs a value"))?;
        let bad = |e: &dyn std::fmt::Display| format!("{arg}: {e}");
        match arg.as_str() {
            "--from" => from = value.parse().map_err(|e| bad(&e))?,
            "--to" => to = value.parse().map_err(|e| bad(&e))?,
            "--points" => points = value.parse().map_err(|e| bad(&e))?,
            other => return Err(format!("unknown argument {other}")),
        }
    }
    if !(from > 0.0 && to > from && points >= 2) {
        return Err(format!(
            "need 0 < --from < --to and --points ≥ 2, got {from}, {to}, {points}"
        ));
    }
    Ok((from, to, points))
}

fn main() {
    let (from, to, points) = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("paper_sweep: {e}");
            std::process::exit(2);
        }
    };
    let system = RotorBearingSystem::new(&SystemSpec::paper_default()).expect("the paper's case");
    let bars: Vec<f64> = (0..points)
        .map(|i| from + (to - from) * i as f64 / (points - 1) as f64)
        .collect();
    let mut opts = SweepOptions::from_omega_bars(&system, &bars);
    opts.directions = vec![Direction::Up];
    let w1 = system.omega1();
    let z0 = system.reference_length_m();
    let mut progress = |p: &PointDone, at: Progress<'_>| {
        eprintln!(
            "{} {}/{}: ω̄ = {:.4} in {:.2} s",
            at.stage,
            at.done,
            at.total.unwrap_or(0),
            p.point.result.omega_rad_s / w1,
            p.point.wall_s
        );
        Flow::Continue
    };
    let swept = run_sweep(&system, &opts, &mut progress).expect("valid options");
    println!(
        "ω₁ = {w1:.1} rad/s, Ω̄ = {:.3}, z0 = {:.3e} m",
        system.spin() / w1,
        z0
    );
    println!(
        "{:>8} {:>10} {:>10} {:>10} {:>10} {:>10}  {:<10} outcome",
        "ω̄", "xA/z0", "yA/z0", "xB/z0", "yB/z0", "z/z0", "method"
    );
    for p in &swept.points {
        let r = &p.result;
        println!(
            "{:>8.4} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>10.4}  {:<10} {}",
            r.omega_rad_s / w1,
            r.p2p_m[0] / z0,
            r.p2p_m[1] / z0,
            r.p2p_m[2] / z0,
            r.p2p_m[3] / z0,
            r.p2p_m[4] / z0,
            r.diagnostics.method.as_str(),
            r.outcome.as_str()
        );
    }
}
