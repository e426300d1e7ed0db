//! The plan and control of a sweep run (`rotordyn sweep`, `resonances`, `report`, the study's
//! check): what it computes from the flags and the configuration, where it may stop and
//! resume, what a resumed run must match, its exit status and its regime warning.

use crate::cli::run::{flag, Global};
use anyhow::Result;
use rotordyn::analysis::modes::modal_analysis;
use rotordyn::analysis::observe::{Flow, Progress, StopOn};
use rotordyn::analysis::steady::{Outcome, RunState};
use rotordyn::analysis::sweep::{run_sweep, PointDone, SweepOptions, SweepPoint};
use rotordyn::request::sweep::SweepRequest;
use rotordyn_io::artefacts::sweep::{write_run, RunInfo, SweepRun, SweepWriter, HEADER};
use rotordyn_io::context::Context as RunContext;
use rotordyn_io::error::ConfigError;
use serde_json::json;
use std::path::Path;
use std::sync::atomic::AtomicBool;

/// Files of an interrupted sweep that `--resume` reads: kept when the folder is reused.
pub const RESUME_KEEP: &[&str] = &[rotordyn_io::checkpoint::STATE_FILE];

/// `--resume` needs an interrupted sweep in `out`.
pub fn resume_precheck(out: &Path) -> Result<()> {
    match rotordyn_io::output::previous_run(out, "sweep") {
        Some(false) => {}
        Some(true) => {
            return Err(ConfigError(format!(
                "--resume: the sweep in {} is complete; nothing to resume",
                out.display()
            ))
            .into())
        }
        _ => {
            return Err(ConfigError(format!(
                "--resume: {} holds no interrupted sweep",
                out.display()
            ))
            .into())
        }
    }
    Ok(())
}

/// The exit status of a finished sweep: an error (exit 1) when every point failed or, with
/// `strict`, when any did. Outcomes are compared by kind.
pub fn check_outcomes(points: &[SweepPoint], strict: bool) -> Result<()> {
    let total = points.len();
    let failed = points
        .iter()
        .filter(|p| matches!(p.result.outcome, Outcome::Failed(_)))
        .count();
    if failed == total {
        anyhow::bail!(
            "every point of the sweep failed ({failed} of {total}); see the message column of sweep.csv"
        );
    }
    if strict && failed > 0 {
        anyhow::bail!(
            "--strict: {failed} of {total} points failed; see the message column of sweep.csv"
        );
    }
    Ok(())
}

/// Peak-to-peak response (units of z0) above which the balls are out of contact for most of
/// each period: an amplitude of 5 z0 unloads a ball for far more than half the period.
pub const OUT_OF_REGIME_P2P_Z0: f64 = 10.0;

/// A warning when points of the sweep respond beyond [`OUT_OF_REGIME_P2P_Z0`] (ball bearings).
pub fn regime_warning(ctx: &RunContext, points: &[SweepPoint]) -> Option<String> {
    let s = &ctx.system;
    s.preload()?;
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let far: Vec<f64> = points
        .iter()
        .filter(|p| !matches!(p.result.outcome, Outcome::Failed(_)))
        .filter(|p| p.result.p2p_m.iter().any(|x| x / z0 > OUT_OF_REGIME_P2P_Z0))
        .map(|p| p.result.omega_rad_s / w1)
        .collect();
    if far.is_empty() {
        return None;
    }
    let (lo, hi) = far
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        });
    Some(format!(
        "{} point(s) between ω̄ = {lo:.4} and {hi:.4} respond with more than \
         {OUT_OF_REGIME_P2P_Z0} z0 peak to peak: the balls are out of contact for most of each \
         period there, at the edge of the quasi-static contact model",
        far.len()
    ))
}

/// How a sweep run may stop and where it starts.
#[derive(Default)]
pub struct Control {
    /// Continue from the checkpoint in the output folder.
    pub resume: bool,
    /// Stop between points when set.
    pub stop: Option<&'static AtomicBool>,
}

/// What a resumed run must match: the merged configuration, the grid, directions, start and
/// the steady-state options.
pub fn fingerprint(ctx: &RunContext, plan: &SweepOptions) -> serde_json::Value {
    json!({
        "config": ctx.loaded.table.to_string(),
        "grid_rad_s": plan.omegas_rad_s.iter().map(|w| format!("{:016x}", w.to_bits())).collect::<Vec<_>>(),
        "directions": plan.directions.iter().map(|d| d.as_str()).collect::<Vec<_>>(),
        "start": plan.start.as_str(),
        "steady": format!("{:?}", plan.steady),
        "header": HEADER,
    })
}

/// The sweep of a request ([`rotordyn_io::plan::sweep`]) for a command with options `A`: fields
/// by their flags.
pub fn plan_for<A: clap::Args>(ctx: &RunContext, req: &SweepRequest) -> Result<SweepOptions> {
    rotordyn_io::plan::sweep(ctx, req, &|f| flag::<A>(f))
}

/// Runs the plan, streaming `sweep.csv` into `out` and writing `sweep.json` and the plots of
/// `coords`; a progress bar shows on a terminal unless `--quiet`.
pub fn execute(
    ctx: &RunContext,
    cli: &Global,
    plan: &SweepOptions,
    coords: &[usize],
    linear_y: bool,
    out: &Path,
) -> Result<SweepRun> {
    execute_with(ctx, cli, plan, coords, linear_y, out, &Control::default())
}

/// [`execute`] that can stop between points and resume: rows stream into `sweep.csv.partial`
/// and each finished point into the checkpoint `sweep.state.jsonl`; at the end `sweep.csv` is
/// written in canonical order (also when stopped: the points done), `sweep.json` says whether
/// the run is `complete` and how many `rows` it has, and a complete run drops its checkpoint.
pub fn execute_with(
    ctx: &RunContext,
    cli: &Global,
    plan: &SweepOptions,
    coords: &[usize],
    linear_y: bool,
    out: &Path,
    control: &Control,
) -> Result<SweepRun> {
    let s = &ctx.system;
    let total = plan.total_points();
    let threads = cli.threads();
    let fp = fingerprint(ctx, plan);
    let (restored, resume) = if control.resume {
        rotordyn_io::checkpoint::read(out, &fp, RunState::rest(s))?
    } else {
        (Vec::new(), Vec::new())
    };
    let writer = SweepWriter::create(s, out, total, &restored, Some(&fp), cli.quiet)?;
    let on_point = |done: &PointDone, _: Progress<'_>| {
        writer.point(done);
        Flow::Continue
    };
    let never = AtomicBool::new(false);
    let stop = control.stop.unwrap_or(&never);
    let study = SweepOptions {
        parallel: threads >= 2,
        resume,
        ..plan.clone()
    };
    let t0 = std::time::Instant::now();
    // a direction already stopped by a signal computes nothing more
    let computed = if stop.load(std::sync::atomic::Ordering::Relaxed) {
        Vec::new()
    } else {
        let mut observer = StopOn {
            flag: stop,
            inner: on_point,
        };
        run_sweep(s, &study, &mut observer)
            .map_err(|e| ConfigError(e.to_string()))?
            .points
    };
    let wall = t0.elapsed().as_secs_f64();
    let (result, complete) = writer.finish(restored, computed, total)?;
    let modes = modal_analysis(s, s.spin(), None)?;
    let info = RunInfo {
        wall_s: wall,
        threads,
        complete,
        resumed: control.resume,
    };
    write_run(s, plan, result, modes, &info, coords, linear_y, out)
}
