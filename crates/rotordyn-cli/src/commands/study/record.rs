//! What a study's files record: how each point ended and its result, and the plan every
//! shard carries (the study file and the merged configuration, with their hash).

use serde::{Deserialize, Serialize};

/// How a point ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PointOutcome {
    /// The command exited with 0.
    Ok,
    /// The command exited with another status (its rows, if it wrote any, are kept).
    Failed,
}

/// A finished point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointResult {
    /// Position in the canonical order (0-based).
    pub study_index: usize,
    /// The varied values, in key order.
    pub values: Vec<f64>,
    /// How the command ended.
    pub outcome: PointOutcome,
    /// The command's exit status (`None`: killed by a signal).
    pub exit_code: Option<i32>,
    /// The command's error message (its last `error:` line) when it failed.
    pub message: String,
    /// The analysis's CSV header.
    pub header: Vec<String>,
    /// The analysis's CSV rows.
    pub rows: Vec<Vec<String>>,
    /// The command's JSON summary where the rows do not carry the p2p (`orbit`).
    pub info: Option<serde_json::Value>,
    /// Wall-clock time of the point (s): a timing field, not part of any comparison.
    pub wall_s: f64,
    /// The configuration hash of the study the point belongs to.
    pub hash: String,
}

/// One varied key of a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanKey {
    /// The key as written.
    pub key: String,
    /// Its values in order.
    pub values: Vec<f64>,
    /// An integer key.
    pub integer: bool,
}

impl PlanKey {
    /// The value as a cell: an integer key without a fraction, else the shortest text that
    /// reads back to the same number.
    pub fn show(&self, v: f64) -> String {
        if self.integer {
            format!("{}", v as i64)
        } else {
            // the shortest text that reads back to the same number
            format!("{v}")
        }
    }
}

/// Everything the files of a study depend on besides its points: the study file and the merged
/// configuration, and their hash. Every shard carries it; the merge checks they agree.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// `rotordyn` version that ran it.
    pub version: String,
    /// SHA-256 (hex) of the canonical JSON of the version, study and merged configuration.
    pub hash: String,
    /// The analysis.
    pub analysis: String,
    /// The analysis's command line (its name and options) of every point.
    pub command: Vec<String>,
    /// `[study.options]` as written (pairs, in order).
    pub options: serde_json::Value,
    /// `[study.vary]`, expanded.
    pub vary: Vec<PlanKey>,
    /// Number of study points.
    pub points: usize,
    /// The merged configuration (default, `--config`, `--set`) the points vary.
    pub config: serde_json::Value,
}
