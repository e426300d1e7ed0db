//! `rotordyn study FILE --out DIR [--shard i/N] [--resume]`: one analysis (`sweep`, `frc`,
//! `orbit`, `modes`) over a grid of configurations given by a study file (see [`spec`]), each
//! point through the analysis's own command ([`point`]), written as it goes; or one shard of
//! the grid, merged later by `rotordyn merge DIR`.

pub mod driver;
pub mod files;
pub mod map;
pub mod merge;
pub mod point;
pub mod record;
pub mod spec;
pub mod summary;
pub mod trust;

use crate::cli::run::{App, Format, Global, Run};
use anyhow::{Context, Result};
use files::{finish, shard_name, shard_range, Plan, PlanKey, ShardFile, Stream, SHARD_KIND};
use indicatif::ProgressBar;
use point::{Invocation, PointOutcome, PointResult};
use rotordyn::analysis::observe::{Flow, Progress, StopOn};
use rotordyn_io::config;
use rotordyn_io::error::ConfigError;
use spec::Study;
use std::io::IsTerminal;
use std::path::Path;
use std::path::PathBuf;

/// Options of `rotordyn study`.
// the help text names the study file's tables, [study] …, not links
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    /// The study file (TOML: [study] analysis, [study.options], [study.vary]).
    pub file: PathBuf,
    /// Run only block i of N (1-based, N explicit) of the canonical order and write the shard
    /// file `shard-000i-of-000N.json` into --out, for `rotordyn merge`.
    #[arg(long, value_name = "i/N")]
    pub shard: Option<String>,
    /// Keep the points already finished in --out by a run of the same study (same hash), run
    /// the others.
    #[arg(long)]
    pub resume: bool,
    /// Check only the first point (of the shard's block) before running, not every point of
    /// the study: each other point is checked by its own command when it runs, and one it
    /// refuses stops the study then (exit 2).
    #[arg(long)]
    pub no_precheck: bool,
}

impl Run for StudyArgs {
    fn run(&self, g: &Global, app: &App) -> Result<()> {
        run(g, self, app)
    }
}

/// The most shards a study may be cut into.
pub const MAX_SHARDS: usize = 100_000;

/// Parses `i/N` (1 ≤ i ≤ N ≤ [`MAX_SHARDS`]).
pub fn parse_shard(s: &str) -> Result<(usize, usize), ConfigError> {
    let bad = |why: &str| {
        ConfigError(format!(
            "--shard {s}: {why}; give i/N with 1 ≤ i ≤ N, e.g. 2/8"
        ))
    };
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| bad("not of the form i/N"))?;
    let i: usize = i
        .trim()
        .parse()
        .map_err(|_| bad("i is not a whole number"))?;
    let n: usize = n
        .trim()
        .parse()
        .map_err(|_| bad("N is not a whole number"))?;
    if n == 0 || i == 0 || i > n {
        return Err(bad("out of range"));
    }
    if n > MAX_SHARDS {
        return Err(bad(&format!("N is above {MAX_SHARDS}")));
    }
    Ok((i, n))
}

/// The study's plan and hash: SHA-256 of the canonical JSON of the tool version, the study
/// (analysis, options, command line, varied keys and values) and the merged configuration.
pub fn plan(study: &Study, table: &toml::Table) -> Result<Plan> {
    let config = serde_json::to_value(table)?;
    let hash = trust::study_hash(env!("CARGO_PKG_VERSION"), &study.to_json(), &config);
    Ok(Plan {
        version: env!("CARGO_PKG_VERSION").to_string(),
        hash,
        analysis: study.analysis.as_str().to_string(),
        command: std::iter::once(study.analysis.as_str().to_string())
            .chain(study.option_args.iter().cloned())
            .collect(),
        options: study.to_json()["options"].clone(),
        vary: study
            .vary
            .iter()
            .map(|v| PlanKey {
                key: v.key.clone(),
                values: v.values.clone(),
                integer: v.integer,
            })
            .collect(),
        points: study.len(),
        config,
    })
}

/// `key = value, …` of point `index`, for messages.
fn describe(study: &Study, index: usize) -> String {
    let v: Vec<String> = study
        .vary
        .iter()
        .zip(study.values(index))
        .map(|(k, x)| format!("{} = {}", k.key, k.show(x)))
        .collect();
    if v.is_empty() {
        format!("study point {index}")
    } else {
        format!("study point {index} ({})", v.join(", "))
    }
}

/// Checks point `index` as its command would before running: the command line, the
/// configuration with the point's values, the assembled system and the analysis's plan.
fn preflight(
    app: &App,
    study: &Study,
    table: &toml::Table,
    inv: &Invocation,
    out: &Path,
    index: usize,
) -> Result<()> {
    let wrap = |e: String| ConfigError(format!("{}: {e}", describe(study, index)));
    let mut argv = vec!["rotordyn".to_string()];
    argv.extend(inv.args(study, table, index, out));
    let (global, command) =
        (app.parse)(&argv).map_err(|e| wrap(spec::clap_message(&e.to_string())))?;
    let msg = |e: anyhow::Error| wrap(format!("{e:#}"));
    if let Some(c) = &command {
        c.check().map_err(|e| wrap(e.0))?;
    }
    let ctx = global.setup().map_err(msg)?;
    // each varied key must hold its value in the point's configuration: a later key of the
    // same exclusive group (preload.force_n after preload.contact_angle_deg) would replace it
    for (v, x) in study.vary.iter().zip(study.values(index)) {
        let got = spec::get(&ctx.loaded.table, &v.path).and_then(|val| match v.element {
            None => Some(val.clone()),
            Some(i) => val.as_array().and_then(|a| a.get(i)).cloned(),
        });
        let holds = match got {
            Some(toml::Value::Float(g)) => g == x,
            Some(toml::Value::Integer(g)) => g as f64 == x,
            _ => false,
        };
        if !holds {
            return Err(ConfigError(format!(
                "{}: another varied key replaces it (give exactly one key of a group such as \
                 preload.force_n / preload.axial_approach_m / preload.contact_angle_deg)",
                spec::vary_key(&v.key)
            ))
            .into());
        }
    }
    if let Some(c) = &command {
        c.preflight(&ctx).map_err(msg)?;
    }
    Ok(())
}

/// `rotordyn study`: load and check every point, prepare the folder, run the points (or the
/// shard's block), write the study's files (or the shard file), say how it ended.
fn run(cli: &Global, args: &StudyArgs, app: &App) -> Result<()> {
    let loaded = config::load(cli.config.as_deref(), &cli.set)?;
    let study = spec::load(&args.file, &loaded.table, app)?;
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    let table = &loaded.table;
    let inv = invocation(cli);
    let out = &cli.out;
    let total = study.len();
    let range = shard.map_or(0..total, |(i, n)| shard_range(i, n, total));
    let checks = if args.no_precheck {
        range.start..range.end.min(range.start + 1)
    } else {
        // every point of the whole study, so that every shard of a bad study fails alike
        0..total
    };
    precheck(cli, app, &study, table, &inv, checks)?;
    let plan = plan(&study, table)?;
    let kept = if args.resume {
        driver::kept_points(&study, out, range.clone(), &plan.hash)?
    } else {
        Default::default()
    };
    prepare_folder(cli, shard.is_none(), total)?;
    let job = driver::Job {
        study: &study,
        table,
        inv: &inv,
        out,
        hash: &plan.hash,
        kept: &kept,
    };
    let ran = run_range(cli, &job, &plan, range.clone(), shard.is_none())?;
    let interrupted = match ran.end {
        driver::End::Finished => false,
        driver::End::Stopped | driver::End::Interrupted => true,
        driver::End::Refused { index, message } => {
            return Err(ConfigError(format!("{}: {message}", describe(&study, index))).into());
        }
    };
    let written = write_results(cli, &plan, shard, &range, &ran.done, interrupted)?;
    let end = End {
        shard,
        range,
        total,
        reused: ran.reused,
        interrupted,
    };
    say_how_it_ended(cli, &plan, &end, &ran.done, &written)
}

/// How often (ms) the pre-check says how far it got, when it lasts; the environment variable
/// `ROTORDYN_PRECHECK_EVERY_MS` sets another interval (the tests' knob, for a line per point).
const PRECHECK_EVERY_MS: u64 = 2000;

/// Checks the points `indices` before anything runs ([`preflight`]); unless `--quiet`, a line
/// on standard error every [`PRECHECK_EVERY_MS`] while it lasts (nothing when it is quick).
fn precheck(
    cli: &Global,
    app: &App,
    study: &Study,
    table: &toml::Table,
    inv: &Invocation,
    indices: std::ops::Range<usize>,
) -> Result<()> {
    let every = std::time::Duration::from_millis(
        std::env::var("ROTORDYN_PRECHECK_EVERY_MS")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(PRECHECK_EVERY_MS),
    );
    let t0 = std::time::Instant::now();
    let mut last = t0;
    let n = indices.len();
    for (k, index) in indices.enumerate() {
        preflight(app, study, table, inv, &cli.out, index)?;
        if !cli.quiet && last.elapsed() >= every {
            last = std::time::Instant::now();
            eprintln!(
                "study: checking the points before running: {} of {n} ({:.0} s; --no-precheck \
                 checks each as it runs instead)",
                k + 1,
                t0.elapsed().as_secs_f64()
            );
        }
    }
    Ok(())
}

/// The global options every point's command is given: `--config`, the `--set`s, `--threads`.
fn invocation(cli: &Global) -> Invocation {
    let mut global = Vec::new();
    if let Some(c) = &cli.config {
        global.extend(["--config".to_string(), c.display().to_string()]);
    }
    for s in &cli.set {
        global.extend(["--set".to_string(), s.clone()]);
    }
    if let Some(t) = cli.threads {
        global.extend(["--threads".to_string(), t.to_string()]);
    }
    Invocation { global }
}

/// Creates `--out`; an unsharded run also keeps the folder's manifest and removes the point
/// folders of an earlier, larger grid (a shard shares the folder with the other shards running
/// at the same time, so it touches neither).
fn prepare_folder(cli: &Global, unsharded: bool, total: usize) -> Result<()> {
    let out = &cli.out;
    if unsharded {
        rotordyn_io::output::start_run(out, "study", &[]);
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    if unsharded {
        rotordyn_io::folder::claim()?;
        let stale = point::prune_beyond(out, total)
            .with_context(|| format!("cannot tidy {}", out.join("points").display()))?;
        if !stale.is_empty() && !cli.quiet {
            eprintln!(
                "study: removed {} point folder(s) of an earlier, larger grid (points {}…{})",
                stale.len(),
                stale[0],
                stale[stale.len() - 1]
            );
        }
    }
    Ok(())
}

/// The study's progress bar (hidden with `--quiet` or off a terminal).
fn progress_bar(cli: &Global, len: usize) -> ProgressBar {
    rotordyn_io::progress::points_bar("study", len, cli.quiet || !std::io::stderr().is_terminal())
}

/// Runs the points of `range`, streaming their rows into `study.csv.partial` (unsharded), with
/// the bar on a terminal or a line per point off one; SIGINT ends it after the current point.
fn run_range(
    cli: &Global,
    job: &driver::Job<'_>,
    plan: &Plan,
    range: std::ops::Range<usize>,
    unsharded: bool,
) -> Result<driver::Points> {
    crate::interrupt::stoppable();
    let stop = crate::interrupt::flag();
    let terminal = std::io::stderr().is_terminal();
    let bar = progress_bar(cli, range.len());
    let mut stream = if unsharded {
        Some(Stream::create(job.out)?)
    } else {
        None
    };
    let study = job.study;
    let mut write_error: Option<anyhow::Error> = None;
    let on_point = |r: &PointResult, progress: Progress<'_>| {
        if let Some(s) = stream.as_mut() {
            if let Err(e) = s.push(plan, r) {
                write_error.get_or_insert(e);
                return Flow::Stop;
            }
        }
        bar.set_message(describe(study, r.study_index));
        bar.inc(1);
        if !cli.quiet && !terminal {
            eprintln!(
                "study: {} of {} done: {}: {}, {:.1} s",
                progress.done,
                progress.total.unwrap_or(0),
                describe(study, r.study_index),
                match r.outcome {
                    PointOutcome::Ok => "ok".to_string(),
                    PointOutcome::Failed => format!("failed ({})", r.message),
                },
                r.wall_s
            );
        }
        Flow::Continue
    };
    let ran = driver::run_points(
        job,
        range,
        &mut StopOn {
            flag: stop,
            inner: on_point,
        },
    );
    bar.finish_and_clear();
    let ran = ran?;
    if let Some(e) = write_error {
        return Err(e.context("writing study.csv.partial"));
    }
    Ok(ran)
}

/// Writes the study's files (unsharded) or the shard file (a shard not interrupted); returns
/// what was written, for the console.
fn write_results(
    cli: &Global,
    plan: &Plan,
    shard: Option<(usize, usize)>,
    range: &std::ops::Range<usize>,
    done: &[PointResult],
    interrupted: bool,
) -> Result<Vec<String>> {
    let out = &cli.out;
    let mut written = Vec::new();
    match shard {
        None => {
            let meta = finish(out, plan, done)?;
            written.push("study.csv, study_points.csv, study.json".to_string());
            if !meta["map"].is_null() {
                written.push("study_map.svg/png".into());
            }
            match cli.format {
                Format::Json => println!("{}", serde_json::to_string_pretty(&meta)?),
                Format::Csv => print!("{}", std::fs::read_to_string(out.join("study.csv"))?),
                Format::Table => {}
            }
        }
        Some((i, n)) if !interrupted => {
            let file = ShardFile {
                kind: SHARD_KIND.into(),
                shard: i,
                shards: n,
                hash: plan.hash.clone(),
                first: range.start,
                end: range.end,
                plan: plan.clone(),
                points: done.to_vec(),
                points_sha256: trust::content_sha(done),
            };
            let path = out.join(shard_name(i, n));
            rotordyn_io::output::write_atomic(&path, serde_json::to_string(&file)?.as_bytes())?;
            written.push(shard_name(i, n));
        }
        Some(_) => {}
    }
    Ok(written)
}

/// How a run ended, for [`say_how_it_ended`].
struct End {
    shard: Option<(usize, usize)>,
    range: std::ops::Range<usize>,
    total: usize,
    reused: usize,
    interrupted: bool,
}

/// The closing line (table format), and the error of an interrupted run (exit 130) or of one
/// with failed points (exit 1).
fn say_how_it_ended(
    cli: &Global,
    plan: &Plan,
    end: &End,
    done: &[PointResult],
    written: &[String],
) -> Result<()> {
    let out = &cli.out;
    let failed: Vec<usize> = done
        .iter()
        .filter(|p| p.outcome == PointOutcome::Failed)
        .map(|p| p.study_index)
        .collect();
    if cli.format == Format::Table {
        let which = match end.shard {
            Some((i, n)) => format!(
                "shard {i}/{n} (study points {}…{} of {})",
                end.range.start,
                end.range.end.saturating_sub(1),
                end.total
            ),
            None => format!("{} points", end.total),
        };
        println!(
            "Study `{}` over {} key(s), {which}: {} done ({} kept from an earlier run), {} failed; hash {}",
            plan.analysis,
            plan.vary.len(),
            done.len(),
            end.reused,
            failed.len(),
            &plan.hash[..12]
        );
        if !cli.quiet && !written.is_empty() {
            eprintln!("wrote {}/{}", out.display(), written.join(", "));
        }
    }
    if end.interrupted {
        return Err(crate::interrupt::Interrupted(format!(
            "interrupted: {} of {} points done and kept in {}/points; continue with the same \
             command and --resume",
            done.len(),
            end.range.len(),
            out.display()
        ))
        .into());
    }
    if !failed.is_empty() {
        anyhow::bail!(
            "{} of {} study points failed: {} (see {}/points/<index>/stderr.txt)",
            failed.len(),
            done.len(),
            failed
                .iter()
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            out.display()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_tile_the_order_contiguously() {
        for total in 0..20 {
            for n in 1..8 {
                let mut next = 0;
                for i in 1..=n {
                    let r = shard_range(i, n, total);
                    assert_eq!(r.start, next);
                    assert!(r.len() <= total.div_ceil(n));
                    next = r.end;
                }
                assert_eq!(next, total);
            }
        }
    }

    #[test]
    fn shard_syntax() {
        assert_eq!(parse_shard("2/3").unwrap(), (2, 3));
        for bad in ["0/3", "4/3", "3", "a/3", "1/0", "-1/3"] {
            assert!(parse_shard(bad).unwrap_err().0.contains("--shard"), "{bad}");
        }
    }
}
