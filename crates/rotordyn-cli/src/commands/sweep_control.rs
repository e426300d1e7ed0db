//! The control of a sweep run around [`super::sweep`]: where it may stop and resume, what a
//! resumed run must match, its exit status and its regime warning.

use super::sweep::{SweepPlan, HEADER};
use super::Context as RunContext;
use crate::config::ConfigError;
use anyhow::Result;
use rotordyn::analysis::steady::Outcome;
use rotordyn::analysis::sweep::{Start, SweepPoint};
use serde_json::json;
use std::path::Path;
use std::sync::atomic::AtomicBool;

/// Files of an interrupted sweep that `--resume` reads: kept when the folder is reused.
pub const RESUME_KEEP: &[&str] = &[crate::checkpoint::STATE_FILE];

/// `--resume` needs an interrupted sweep in `out`.
pub fn resume_precheck(out: &Path) -> Result<()> {
    match crate::output::previous_run(out, "sweep") {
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
const OUT_OF_REGIME_P2P_Z0: f64 = 10.0;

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
pub fn fingerprint(ctx: &RunContext, plan: &SweepPlan) -> serde_json::Value {
    json!({
        "config": ctx.loaded.table.to_string(),
        "grid_rad_s": plan.grid.iter().map(|w| format!("{:016x}", w.to_bits())).collect::<Vec<_>>(),
        "directions": plan.dirs.iter().map(|d| d.as_str()).collect::<Vec<_>>(),
        "start": match plan.start { Start::Continue => "continue", Start::Rest => "rest" },
        "steady": format!("{:?}", plan.opts),
        "header": HEADER,
    })
}
