//! `rotordyn merge DIR`: the shard files of one study (`shard-*-of-*.json`, written by
//! `rotordyn study --shard i/N`) into the `study.csv`, `study_points.csv`, `study.json` and map
//! an unsharded run writes — byte for byte, apart from the `wall_s` fields.
//!
//! Every shard of the study (the same configuration hash and N) must be there exactly once;
//! otherwise the missing and the duplicated ones are listed and nothing is written (exit 2),
//! and so is a shard of another study (another hash or N).

use super::files::{finish, grid_values, shard_name, shard_range, ShardFile, SHARD_KIND};
use super::point::PointOutcome;
use super::{trust, MAX_SHARDS};
use crate::cli::run::{App, Format, Global, Run};
use anyhow::Result;
use rotordyn_io::error::ConfigError;
use std::collections::BTreeMap;
use std::path::Path;
use std::path::PathBuf;

fn user(msg: String) -> anyhow::Error {
    ConfigError(msg).into()
}

/// Reads every shard file of `dir`, in name order, each checked whole ([`check_shard`]).
fn read_shards(dir: &Path) -> Result<Vec<(String, ShardFile)>> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| user(format!("{}: cannot read the folder: {e}", dir.display())))?;
    let mut names: Vec<String> = entries
        .filter_map(|e| e.ok())
        .filter(|e| e.file_type().map(|t| t.is_file()).unwrap_or(false))
        .filter_map(|e| e.file_name().to_str().map(str::to_string))
        .filter(|n| n.starts_with("shard-") && n.ends_with(".json"))
        .collect();
    names.sort();
    if names.is_empty() {
        return Err(user(format!(
            "{}: no shard files (shard-*-of-*.json, written by `rotordyn study --shard i/N`)",
            dir.display()
        )));
    }
    names
        .into_iter()
        .map(|n| {
            let path = dir.join(&n);
            let shown = path.display().to_string();
            let text = std::fs::read_to_string(&path)
                .map_err(|e| user(format!("{shown}: cannot read the shard file: {e}")))?;
            let mut de = serde_json::Deserializer::from_str(&text);
            let shard: ShardFile = serde_path_to_error::deserialize(&mut de).map_err(|e| {
                let field = e.path().to_string();
                user(format!("{shown}: not a shard file: {field}: {}", e.inner()))
            })?;
            de.end()
                .map_err(|e| user(format!("{shown}: not a shard file: text after it: {e}")))?;
            if shard.kind != SHARD_KIND {
                return Err(user(format!(
                    "{shown}: not a shard file (kind `{}`)",
                    shard.kind.escape_debug()
                )));
            }
            check_shard(&shown, &shard)?;
            Ok((n, shard))
        })
        .collect()
}

/// A shard file read back, before anything of it is used: its index and count, its plan (see
/// [`trust::check_plan`]), its block of the canonical order, its points against their content
/// hash and each point against the plan (see [`trust::check_point`]), and one header.
fn check_shard(file: &str, s: &ShardFile) -> Result<(), ConfigError> {
    let bad = |field: &str, why: String| ConfigError(format!("{file}: {field}: {why}"));
    if !trust::is_sha(&s.hash) {
        return Err(bad("hash", "not a SHA-256 (64 hex digits)".into()));
    }
    if s.shards == 0 || s.shards > MAX_SHARDS {
        return Err(bad(
            "shards",
            format!("{}, need 1 to {MAX_SHARDS}", s.shards),
        ));
    }
    if s.shard == 0 || s.shard > s.shards {
        return Err(bad("shard", format!("{}, need 1 to {}", s.shard, s.shards)));
    }
    trust::check_plan(file, "plan", &s.plan)?;
    if s.plan.hash != s.hash {
        return Err(bad("hash", "not the hash of its plan".into()));
    }
    let want = shard_range(s.shard, s.shards, s.plan.points);
    if (s.first, s.end) != (want.start, want.end) {
        return Err(bad(
            "first",
            format!(
                "block {}…{}, shard {}/{} of {} points is {}…{}",
                s.first, s.end, s.shard, s.shards, s.plan.points, want.start, want.end
            ),
        ));
    }
    if s.points.len() != want.len() {
        return Err(bad(
            "points",
            format!("{} points, its block has {}", s.points.len(), want.len()),
        ));
    }
    if !trust::is_sha(&s.points_sha256) || trust::content_sha(&s.points) != s.points_sha256 {
        return Err(bad(
            "points_sha256",
            "the points do not match their content hash (the file was edited or damaged)".into(),
        ));
    }
    let mut header: Option<&Vec<String>> = None;
    for (k, (p, index)) in s.points.iter().zip(want).enumerate() {
        let values = grid_values(&s.plan, index);
        let expect = trust::Expect {
            index,
            values: &values,
            hash: &s.hash,
            orbit: s.plan.analysis == "orbit",
        };
        trust::check_point(file, &format!("points[{k}]"), p, &expect)?;
        match header {
            Some(h) if !p.header.is_empty() && h != &p.header => {
                return Err(bad(
                    &format!("points[{k}].header"),
                    "other columns than the points before".into(),
                ))
            }
            None if !p.header.is_empty() => header = Some(&p.header),
            _ => {}
        }
    }
    Ok(())
}

/// The analysis's columns of every shard (of its points that have rows) are the same.
fn same_columns(shards: &[(String, ShardFile)]) -> Result<(), ConfigError> {
    let first_header = |s: &ShardFile| {
        s.points
            .iter()
            .find(|p| !p.header.is_empty())
            .map(|p| p.header.clone())
    };
    let mut seen: Option<(&str, Vec<String>)> = None;
    for (name, s) in shards {
        let Some(h) = first_header(s) else { continue };
        match &seen {
            Some((other, h0)) if *h0 != h => {
                return Err(ConfigError(format!(
                    "{name}: points: the analysis's columns differ from those of {other}"
                )))
            }
            Some(_) => {}
            None => seen = Some((name, h)),
        }
    }
    Ok(())
}

/// The most missing shards a message lists by name.
const LISTED: usize = 20;

/// Every shard `1…n` of the study is there exactly once (`by_index`: the files of each index);
/// otherwise the missing, duplicated and out-of-range ones, and what to do.
fn check_complete(
    dir: &Path,
    n: usize,
    by_index: &BTreeMap<usize, Vec<&str>>,
) -> Result<(), ConfigError> {
    let missing: Vec<usize> = (1..=n).filter(|i| !by_index.contains_key(i)).collect();
    // a long list is cut: N may be 100,000
    let mut shown: Vec<String> = missing
        .iter()
        .take(LISTED)
        .map(|&i| format!("{i} ({})", shard_name(i, n)))
        .collect();
    if missing.len() > LISTED {
        shown.push(format!("… ({} more)", missing.len() - LISTED));
    }
    let duplicates: Vec<String> = by_index
        .iter()
        .filter(|(_, f)| f.len() > 1)
        .map(|(i, f)| format!("{i} ({})", f.join(", ")))
        .collect();
    let out_of_range: Vec<String> = by_index
        .iter()
        .filter(|(i, _)| **i == 0 || **i > n)
        .map(|(i, f)| format!("{i} ({})", f.join(", ")))
        .collect();
    if !missing.is_empty() || !duplicates.is_empty() || !out_of_range.is_empty() {
        let mut parts = Vec::new();
        if !missing.is_empty() {
            parts.push(format!("missing shard(s) of {n}: {}", shown.join(", ")));
        }
        if !duplicates.is_empty() {
            parts.push(format!("duplicate shard(s): {}", duplicates.join("; ")));
        }
        if !out_of_range.is_empty() {
            parts.push(format!(
                "shard(s) outside 1…{n}: {}",
                out_of_range.join("; ")
            ));
        }
        if !missing.is_empty() {
            parts.push(format!(
                "run each with `rotordyn study FILE --out {} --shard i/{n}`",
                dir.display()
            ));
        }
        if !duplicates.is_empty() || !out_of_range.is_empty() {
            parts.push("remove the extra files".to_string());
        }
        return Err(ConfigError(format!(
            "{}: cannot merge: {}",
            dir.display(),
            parts.join("; ")
        )));
    }
    Ok(())
}

/// `rotordyn merge DIR`.
/// Options of `rotordyn merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The folder the shards wrote into (their --out); the merged files are written there too.
    pub dir: PathBuf,
}

impl Run for MergeArgs {
    fn run(&self, g: &Global, _: &App) -> Result<()> {
        run(g, self)
    }
}

fn run(cli: &Global, args: &MergeArgs) -> Result<()> {
    let dir = &args.dir;
    let shards = read_shards(dir)?;
    // one study: the same hash and N in every shard
    let mut studies: BTreeMap<(String, usize), Vec<&str>> = BTreeMap::new();
    for (name, s) in &shards {
        studies
            .entry((s.hash.clone(), s.shards))
            .or_default()
            .push(name);
    }
    if studies.len() > 1 {
        let list: Vec<String> = studies
            .iter()
            .map(|((h, n), files)| {
                format!(
                    "hash {} with N = {n}: {}",
                    &h[..h.len().min(12)],
                    files.join(", ")
                )
            })
            .collect();
        return Err(user(format!(
            "{}: the shards belong to different studies (another configuration, study file, \
             version or shard count); refusing to merge them: {}",
            dir.display(),
            list.join("; ")
        )));
    }
    let n = shards[0].1.shards;
    let plan = shards[0].1.plan.clone();
    let mut by_index: BTreeMap<usize, Vec<&str>> = BTreeMap::new();
    for (name, s) in &shards {
        if s.plan != plan || s.plan.hash != s.hash {
            return Err(user(format!(
                "{name}: its study differs from {}'s although the hash is the same",
                shards[0].0
            )));
        }
        by_index.entry(s.shard).or_default().push(name);
    }
    check_complete(dir, n, &by_index)?;
    // each shard whole: its block of the canonical order, every point once
    let mut points = Vec::new();
    for (name, s) in &shards {
        let want = shard_range(s.shard, n, plan.points);
        let got: Vec<usize> = s.points.iter().map(|p| p.study_index).collect();
        if s.first != want.start || s.end != want.end || got != want.clone().collect::<Vec<_>>() {
            return Err(user(format!(
                "{name}: holds study points {:?}, shard {}/{n} is points {}…{}",
                got,
                s.shard,
                want.start,
                want.end.saturating_sub(1)
            )));
        }
        points.extend(s.points.iter().cloned());
    }
    same_columns(&shards)?;
    rotordyn_io::output::start_run(dir, "study", &[]);
    let meta = finish(dir, &plan, &points)?;
    let failed: Vec<String> = points
        .iter()
        .filter(|p| p.outcome == PointOutcome::Failed)
        .map(|p| p.study_index.to_string())
        .collect();
    match cli.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&meta)?),
        Format::Csv => print!("{}", std::fs::read_to_string(dir.join("study.csv"))?),
        Format::Table => {
            println!(
                "Merged {n} shard(s) of study `{}` (hash {}): {} points, {} rows, {} failed",
                plan.analysis,
                &plan.hash[..12],
                points.len(),
                meta["rows"],
                failed.len()
            );
            if !cli.quiet {
                eprintln!(
                    "wrote {}/study.csv, study_points.csv, study.json{}",
                    dir.display(),
                    if meta["map"].is_null() {
                        ""
                    } else {
                        ", study_map.svg/png"
                    }
                );
            }
        }
    }
    if !failed.is_empty() {
        anyhow::bail!(
            "{} study point(s) failed: {}",
            failed.len(),
            failed.join(", ")
        );
    }
    Ok(())
}
