//! The loop over a study's points (or a shard's block of them), in the shared observer shape:
//! each finished point goes to the observer (progress, the streamed `study.csv.partial`), which
//! may stop the loop (a signal); the loop returns the points done and why it ended.

use super::point::{self, Invocation, PointResult, Ran};
use super::spec::Study;
use anyhow::Result;
use rotordyn::analysis::observe::{Flow, Observer, Progress};
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;

/// What the points run on.
pub struct Job<'a> {
    /// The study.
    pub study: &'a Study,
    /// The merged configuration the points vary.
    pub table: &'a toml::Table,
    /// The child processes' common arguments.
    pub inv: &'a Invocation,
    /// The study's `--out`.
    pub out: &'a Path,
    /// The configuration hash.
    pub hash: &'a str,
    /// The points finished by an earlier run of the same hash that `--resume` keeps, read and
    /// checked before anything ran ([`kept_points`]).
    pub kept: &'a BTreeMap<usize, PointResult>,
}

/// Why the loop ended.
#[derive(Debug, Clone, PartialEq)]
pub enum End {
    /// Every point of the range is done.
    Finished,
    /// The observer stopped it (after the last point done).
    Stopped,
    /// A point's command was interrupted by a signal (that point is not done).
    Interrupted,
    /// A point's command refused its input (exit 2).
    Refused {
        /// The point.
        index: usize,
        /// The command's message.
        message: String,
    },
}

/// The points done, in order, and how the loop ended.
pub struct Points {
    /// Finished points.
    pub done: Vec<PointResult>,
    /// Of which kept from an earlier run.
    pub reused: usize,
    /// Why the loop ended.
    pub end: End,
}

/// Runs the points of `range` in order, reporting each to `obs`.
pub fn run_points(
    job: &Job,
    range: Range<usize>,
    obs: &mut impl Observer<PointResult>,
) -> Result<Points> {
    let total = range.len();
    let mut p = Points {
        done: Vec::with_capacity(total),
        reused: 0,
        end: End::Finished,
    };
    for index in range {
        let result = match job.kept.get(&index).cloned() {
            Some(r) => {
                p.reused += 1;
                r
            }
            None => match point::run(job.study, job.table, job.inv, job.out, index, job.hash)? {
                Ran::Done(r) => *r,
                Ran::Interrupted => {
                    p.end = End::Interrupted;
                    return Ok(p);
                }
                Ran::Refused(message) => {
                    p.end = End::Refused { index, message };
                    return Ok(p);
                }
            },
        };
        let progress = Progress {
            stage: "study",
            done: p.done.len() + 1,
            total: Some(total),
        };
        let flow = obs.item(&result, progress);
        p.done.push(result);
        if flow == Flow::Stop && p.done.len() < total {
            p.end = End::Stopped;
            return Ok(p);
        }
    }
    Ok(p)
}

/// The points of `range` that `--resume` keeps: every `point.json` of the range read and
/// checked ([`point::recorded`]) before anything runs or is written, so that a bad record stops
/// the study (exit 2) with the folder as it was.
pub fn kept_points(
    study: &Study,
    out: &Path,
    range: Range<usize>,
    hash: &str,
) -> Result<BTreeMap<usize, PointResult>, rotordyn_io::error::ConfigError> {
    let mut kept = BTreeMap::new();
    for index in range {
        if let Some(r) = point::recorded(study, out, index, hash)? {
            kept.insert(index, r);
        }
    }
    Ok(kept)
}
