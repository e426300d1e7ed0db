//! `rotordyn sweep`: the frequency response by time integration, up and/or down in ω̄, rows
//! written as they are computed.

use super::sweep_control::{check_outcomes, fingerprint, regime_warning, resume_precheck, Control};
use super::{setup, Context as RunContext};
use crate::cli::{Cli, SweepArgs};
use crate::config::{ConfigError, DirectionCfg, StartCfg};
use crate::output::{csv_row, csv_string, write_atomic, Format};
use crate::plot::{Chart, LineStyle, Marker, Series};
use crate::table::{Cell, Kind, Table};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use rotordyn::analysis::modes::modal_analysis;
use rotordyn::analysis::observe::{Flow, Progress, StopOn};
use rotordyn::analysis::steady::{Method, Outcome, RunState};
use rotordyn::analysis::sweep::{run_sweep, Direction, PointDone, Start, SweepOptions, SweepPoint};
use serde_json::json;
use std::io::Write;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Mutex;

/// Coordinate names in q order, as in the seed paper (x_A = x1/z0, …, z_A = z/z0).
pub const COORDS: [&str; 5] = ["xA", "yA", "xB", "yB", "zA"];

/// The CSV header of a sweep.
pub const HEADER: [&str; 25] = [
    "direction",
    "index",
    "omega_bar",
    "omega_rad_s",
    "p2p_xA",
    "p2p_yA",
    "p2p_xB",
    "p2p_yB",
    "p2p_zA",
    "steady",
    "outcome",
    "windows",
    "window_s",
    "simulated_s",
    "rhs_evaluations",
    "method",
    "error_estimate",
    "stable",
    "max_multiplier",
    "phases",
    "phase_spread",
    "phase_resolution_deg",
    "decay_rate_1_s",
    "min_time_s",
    "message",
];

/// The type of each column of [`HEADER`].
pub const KINDS: [Kind; 25] = [
    Kind::Text,
    Kind::Int,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Bool,
    Kind::Text,
    Kind::Int,
    Kind::Float,
    Kind::Float,
    Kind::Int,
    Kind::Text,
    Kind::Float,
    Kind::OptBool,
    Kind::Float,
    Kind::Int,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Float,
    Kind::Text,
];

fn cells(p: &SweepPoint, w1: f64, z0: f64) -> Vec<Cell> {
    let r = &p.result;
    let mut v = vec![
        Cell::text(p.direction.as_str()),
        Cell::count(p.index),
        Cell::num(r.omega_rad_s / w1),
        Cell::num(r.omega_rad_s),
    ];
    let failed = matches!(r.outcome, Outcome::Failed(_));
    v.extend(
        r.p2p_m
            .iter()
            .map(|x| Cell::Float((!failed).then_some(x / z0))),
    );
    v.push(Cell::flag(r.outcome == Outcome::Steady));
    v.push(Cell::text(r.outcome.as_str()));
    v.push(Cell::count(r.windows));
    v.push(Cell::num(r.window_s));
    v.push(Cell::num(r.simulated_s));
    v.push(Cell::count(r.rhs_evaluations));
    let d = &r.diagnostics;
    v.push(Cell::text(d.method.as_str()));
    v.push(Cell::Float((!failed).then_some(d.error_estimate)));
    v.push(Cell::Bool(d.stability.map(|s| s.stable)));
    v.push(Cell::Float(d.stability.map(|s| s.max_multiplier)));
    v.push(Cell::count(d.phases));
    v.push(Cell::Float(d.phase_spread));
    v.push(Cell::Float(d.phase_resolution_deg));
    v.push(Cell::num(d.decay_rate_1_s));
    v.push(Cell::num(d.min_time_s));
    v.push(Cell::text(match (&r.outcome, &d.note) {
        (Outcome::Failed(m), _) => m.to_string(),
        (_, Some(n)) => n.clone(),
        _ => String::new(),
    }));
    v
}

/// `sweep.csv` of `points` (in the order given) as a table: the columns of [`HEADER`].
pub fn table<'a>(points: impl IntoIterator<Item = &'a SweepPoint>, w1: f64, z0: f64) -> Table {
    let mut t = Table::new(&HEADER, &KINDS);
    for p in points {
        t.push(cells(p, w1, z0));
    }
    t
}

/// One row of `sweep.csv`, as streamed and checkpointed.
fn row(p: &SweepPoint, w1: f64, z0: f64) -> Vec<String> {
    table([p], w1, z0).row_text(0)
}

/// Parses `--plot` names (`yB`, `all`, …) into coordinate indices.
pub fn plot_coordinates(list: &str) -> Result<Vec<usize>, ConfigError> {
    if list.trim() == "all" {
        return Ok((0..5).collect());
    }
    list.split(',')
        .map(|name| {
            let n = name.trim();
            COORDS
                .iter()
                .position(|c| c.eq_ignore_ascii_case(n))
                .ok_or_else(|| {
                    ConfigError(format!(
                        "--plot: unknown coordinate `{n}`; use {} or all",
                        COORDS.join(", ")
                    ))
                })
        })
        .collect()
}

/// What a sweep computes: grid (rad/s, ascending), directions, start, steady-state options.
pub struct SweepPlan {
    pub grid: Vec<f64>,
    pub dirs: Vec<Direction>,
    pub start: Start,
    pub opts: rotordyn::analysis::steady::SteadyOptions,
}

/// A finished sweep.
pub struct SweepRun {
    pub points: Vec<SweepPoint>,
    pub modes: rotordyn::analysis::modes::ModalResult,
    pub meta: serde_json::Value,
    pub wall_s: f64,
    /// Stopped before every point was done (`points` are those done).
    pub interrupted: bool,
}

pub fn run(cli: &Cli, args: &SweepArgs) -> Result<()> {
    let ctx = setup(cli)?;
    let plan = plan(&ctx, args)?;
    let coords = plot_coordinates(&args.plot)?;
    if args.resume {
        resume_precheck(&cli.out)?;
    }
    crate::interrupt::stoppable();
    let control = Control {
        resume: args.resume,
        stop: Some(crate::interrupt::flag()),
    };
    let run = execute_with(&ctx, cli, &plan, &coords, args.linear_y, &cli.out, &control)?;
    report_run(cli, &ctx, &plan, &run)?;
    if !cli.quiet {
        if let Some(w) = regime_warning(&ctx, &run.points) {
            eprintln!("warning: {w}");
        }
    }
    let total = plan.grid.len() * plan.dirs.len();
    if run.interrupted {
        return Err(crate::interrupt::Interrupted(format!(
            "interrupted: {} of {total} points done and kept in {}; continue with the same \
             command and --resume",
            run.points.len(),
            cli.out.display()
        ))
        .into());
    }
    check_outcomes(&run.points, args.strict)
}

/// The plan from the flags, falling back on the `[sweep]` configuration.
pub fn plan(ctx: &RunContext, args: &SweepArgs) -> Result<SweepPlan> {
    let cfg = &ctx.loaded.config.sweep;
    let s = &ctx.system;
    let z0 = s.reference_length_m();
    let opts = cfg.steady_options(z0)?;
    // each value was range-checked where it came from; the relation names the flag or key given
    let (from, from_src) = args
        .from
        .map_or((cfg.omega_bar_from, "sweep.omega_bar_from"), |v| {
            (v, "--from")
        });
    let (to, to_src) = args
        .to
        .map_or((cfg.omega_bar_to, "sweep.omega_bar_to"), |v| (v, "--to"));
    let (points, points_src) = args
        .points
        .map_or((cfg.points, "sweep.points"), |v| (v, "--points"));
    crate::validate::grid_check((from_src, from), (to_src, to), (points_src, points))?;
    let direction = args.direction.unwrap_or(cfg.direction);
    let start = match args.start.unwrap_or(cfg.start) {
        StartCfg::Continue => Start::Continue,
        StartCfg::Rest => Start::Rest,
    };
    let dirs: Vec<Direction> = match direction {
        DirectionCfg::Up => vec![Direction::Up],
        DirectionCfg::Down => vec![Direction::Down],
        DirectionCfg::Both => vec![Direction::Up, Direction::Down],
    };
    let w1 = s.omega1();
    let grid: Vec<f64> = match &args.omega_bars {
        Some(list) => {
            if list.is_empty() || list.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
                return Err(ConfigError(format!(
                    "--omega-bars: need positive finite values, got {list:?}"
                ))
                .into());
            }
            let mut l: Vec<f64> = list.iter().map(|w| w * w1).collect();
            l.sort_by(f64::total_cmp);
            l
        }
        None => {
            let n = points as usize;
            (0..n)
                .map(|i| if n == 1 { from } else { from + (to - from) * i as f64 / (n - 1) as f64 } * w1)
                .collect()
        }
    };
    Ok(SweepPlan {
        grid,
        dirs,
        start,
        opts,
    })
}

/// Runs the plan, streaming `sweep.csv` into `out` and writing `sweep.json` and the plots of
/// `coords`; a progress bar shows on a terminal unless `--quiet`.
pub fn execute(
    ctx: &RunContext,
    cli: &Cli,
    plan: &SweepPlan,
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
    cli: &Cli,
    plan: &SweepPlan,
    coords: &[usize],
    linear_y: bool,
    out: &Path,
    control: &Control,
) -> Result<SweepRun> {
    let s = &ctx.system;
    let z0 = s.reference_length_m();
    let w1 = s.omega1();
    let (grid, dirs, start, opts) = (&plan.grid, &plan.dirs, plan.start, plan.opts);
    let n = grid.len();
    let threads = cli
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |x| x.get()));

    let fp = fingerprint(ctx, plan);
    let (restored, resume) = if control.resume {
        crate::checkpoint::read(out, &fp, RunState::rest(s))?
    } else {
        (Vec::new(), Vec::new())
    };
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let csv_path = out.join("sweep.csv");
    let partial_path = crate::output::temp_path(&csv_path);
    crate::output::will_write(&partial_path)?;
    let mut file = std::fs::File::create(&partial_path)
        .with_context(|| format!("cannot write {}", partial_path.display()))?;
    let restored_rows: Vec<Vec<String>> = restored.iter().map(|r| r.row.clone()).collect();
    file.write_all(csv_string(&HEADER, &restored_rows)?.as_bytes())?;
    let file = Mutex::new(file);
    let checkpoint = crate::checkpoint::Checkpoint::create(out, &fp, &restored)?;

    let bar = if cli.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new((n * dirs.len()) as u64)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} sweep [{bar:30}] {pos}/{len} points, {elapsed} elapsed, eta {eta} {msg}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    bar.set_position(restored.len() as u64);
    let write_error: Mutex<Option<std::io::Error>> = Mutex::new(None);
    let on_point = |done: &PointDone, _: Progress<'_>| {
        let (p, carry) = (&done.point, &done.carry);
        let r = row(p, w1, z0);
        let mut f = file.lock().expect("csv lock");
        let written = csv_row(&r)
            .map_err(std::io::Error::other)
            .and_then(|line| f.write_all(line.as_bytes()))
            .and_then(|_| f.flush())
            .and_then(|_| checkpoint.append(p, carry, &r));
        if let Err(e) = written {
            write_error.lock().expect("lock").get_or_insert(e);
        }
        bar.set_message(format!(
            "{} ω̄ = {:.4}",
            p.direction.as_str(),
            p.result.omega_rad_s / w1
        ));
        bar.inc(1);
        Flow::Continue
    };
    let never = AtomicBool::new(false);
    let stop = control.stop.unwrap_or(&never);
    let study = SweepOptions {
        omegas_rad_s: grid.clone(),
        directions: dirs.clone(),
        start,
        steady: opts,
        parallel: threads >= 2,
        resume,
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
    bar.finish_and_clear();
    drop(file);
    if let Some(e) = write_error.into_inner().expect("lock") {
        return Err(e).with_context(|| format!("writing {}", partial_path.display()));
    }
    // the rows of restored points as they were written, the others from their results
    let mut rows_of: Vec<(SweepPoint, Vec<String>)> = restored
        .into_iter()
        .map(|r| (r.point, r.row))
        .chain(computed.into_iter().map(|p| {
            let r = row(&p, w1, z0);
            (p, r)
        }))
        .collect();
    rows_of.sort_by_key(|(p, _)| (p.direction, p.index));
    let complete = rows_of.len() == n * dirs.len();
    let (result, rows): (Vec<SweepPoint>, Vec<Vec<String>>) = rows_of.into_iter().unzip();
    // canonical order (up, then down), replacing the streamed file atomically
    let csv = csv_string(&HEADER, &rows)?;
    write_atomic(&csv_path, csv.as_bytes())?;
    crate::output::remove_output(&partial_path)?;
    if complete {
        crate::output::remove_output(&out.join(crate::checkpoint::STATE_FILE))?;
    }

    let modes = modal_analysis(s, s.spin(), None)?;
    for &c in coords {
        frc_chart(
            &result,
            &modes.modes,
            c,
            w1,
            z0,
            s.preload().is_some(),
            linear_y,
        )
        .save(&out.join(format!("sweep_{}", COORDS[c])), (1100, 650))?;
    }
    let info = RunInfo {
        wall_s: wall,
        threads,
        complete,
        resumed: control.resume,
    };
    let meta = meta(s, plan, &result, &modes, &info, coords);
    write_atomic(
        &out.join("sweep.json"),
        serde_json::to_string_pretty(&meta)?.as_bytes(),
    )?;
    Ok(SweepRun {
        points: result,
        modes,
        meta,
        wall_s: wall,
        interrupted: !complete,
    })
}

/// How a sweep ran, for `sweep.json`.
pub struct RunInfo {
    /// Wall-clock time of the computed points (s).
    pub wall_s: f64,
    /// Worker threads available.
    pub threads: usize,
    /// Every point of the plan is done.
    pub complete: bool,
    /// Continued from a checkpoint.
    pub resumed: bool,
}

/// `sweep.json`: the run's summary (counts by outcome and method, the steady-state test,
/// timings, natural frequencies, the files with the plots of `coords`).
pub fn meta(
    s: &rotordyn::model::system::RotorBearingSystem,
    plan: &SweepPlan,
    result: &[SweepPoint],
    modes: &rotordyn::analysis::modes::ModalResult,
    info: &RunInfo,
    coords: &[usize],
) -> serde_json::Value {
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let (dirs, start, n, opts) = (&plan.dirs, plan.start, plan.grid.len(), plan.opts);
    let counts = |o: &str| {
        result
            .iter()
            .filter(|p| p.result.outcome.as_str() == o)
            .count()
    };
    json!({
        "omega1_rad_s": w1,
        "spin_rad_s": s.spin(),
        "spin_bar": s.spin() / w1,
        "reference_length_m": z0,
        "p2p_unit": if s.preload().is_some() { "z0 (preload axial approach)" } else { "1 µm (linear bearings)" },
        "directions": dirs.iter().map(|d| d.as_str()).collect::<Vec<_>>(),
        "start": match start { Start::Continue => "continue", Start::Rest => "rest" },
        "points_per_direction": n,
        "steady": counts("steady"),
        "not_steady": counts("not_steady"),
        "failed": counts("failed"),
        "methods": {
            "shooting": result.iter().filter(|p| p.result.diagnostics.method == Method::Shooting).count(),
            "torus": result.iter().filter(|p| p.result.diagnostics.method == Method::Torus).count(),
            "transient": result.iter().filter(|p| p.result.diagnostics.method == Method::Transient).count(),
        },
        "largest_error_estimate_steady": result
            .iter()
            .filter(|p| p.result.outcome == Outcome::Steady)
            .map(|p| p.result.diagnostics.error_estimate)
            .fold(0.0, f64::max),
        "unstable_orbits": result.iter().filter(|p| p.result.diagnostics.stability.is_some_and(|s| !s.stable)).count(),
        "largest_phase_spread": result
            .iter()
            .filter_map(|p| p.result.diagnostics.phase_spread.map(|s| json!({"direction": p.direction.as_str(), "omega_bar": p.result.omega_rad_s / w1, "phase_spread": s})))
            .max_by(|a, b| a["phase_spread"].as_f64().unwrap_or(0.0).total_cmp(&b["phase_spread"].as_f64().unwrap_or(0.0))),
        "coarsest_torus_phase_resolution_deg": result
            .iter()
            .filter(|p| p.result.diagnostics.method == Method::Torus)
            .filter_map(|p| p.result.diagnostics.phase_resolution_deg)
            .fold(0.0, f64::max),
        "steady_test": {
            "tolerance": opts.tolerance,
            "error_floor": opts.error_floor,
            "min_decay_times": opts.min_decay_times,
            "phase_resolution_deg": opts.phase_resolution_deg,
            "lock_max_denominator": opts.lock_max_denominator,
            "shooting": opts.shooting,
        },
        "wall_s": info.wall_s,
        "threads": info.threads,
        "point_wall_s": result.iter().map(|p| json!({"direction": p.direction.as_str(), "omega_bar": p.result.omega_rad_s / w1, "wall_s": p.wall_s})).collect::<Vec<_>>(),
        "natural_frequencies_omega_bar": modes.modes.iter().map(|m| json!({"mode": m.index, "omega_bar": m.omega_bar, "shape": m.shape.as_str(), "whirl": m.whirl.as_str()})).collect::<Vec<_>>(),
        "complete": info.complete,
        "rows": result.len(),
        "resumed": info.resumed,
        "files": std::iter::once("sweep.csv".to_string()).chain(coords.iter().flat_map(|&c| [format!("sweep_{}.svg", COORDS[c]), format!("sweep_{}.png", COORDS[c])])).collect::<Vec<_>>(),
    })
}

fn report_run(cli: &Cli, ctx: &RunContext, plan: &SweepPlan, run: &SweepRun) -> Result<()> {
    let s = &ctx.system;
    let (w1, z0) = (s.omega1(), s.reference_length_m());
    let (result, meta, wall) = (&run.points, &run.meta, run.wall_s);
    let dirs = &plan.dirs;
    let n = plan.grid.len();
    let (from, to) = (plan.grid[0] / w1, plan.grid[n - 1] / w1);
    let counts = |o: &str| {
        result
            .iter()
            .filter(|p| p.result.outcome.as_str() == o)
            .count()
    };
    let csv = table(result, w1, z0).to_csv()?;
    match cli.format {
        Format::Csv => print!("{csv}"),
        Format::Json => println!("{}", serde_json::to_string_pretty(meta)?),
        Format::Table => {
            println!(
                "Sweep ω̄ {from:.4}…{to:.4}, {n} points × {} direction(s), Ω̄ = {:.4}: {} steady, {} not steady, {} failed; {:.1} s wall",
                dirs.len(),
                s.spin() / w1,
                counts("steady"),
                counts("not_steady"),
                counts("failed"),
                wall
            );
            for d in dirs {
                let peak = result
                    .iter()
                    .filter(|p| {
                        p.direction == *d && !matches!(p.result.outcome, Outcome::Failed(_))
                    })
                    .max_by(|a, b| a.result.p2p_m[3].total_cmp(&b.result.p2p_m[3]));
                if let Some(p) = peak {
                    println!(
                        "  {}: largest p2p y_B = {:.4} z0 at ω̄ = {:.4}",
                        d.as_str(),
                        p.result.p2p_m[3] / z0,
                        p.result.omega_rad_s / w1
                    );
                }
            }
            if !cli.quiet {
                eprintln!(
                    "wrote {}/sweep.csv, sweep.json and plots",
                    cli.out.display()
                );
            }
        }
    }
    Ok(())
}

/// The frequency-response chart of coordinate `c`: up and down sweeps, natural frequencies and
/// their fractions 1/2…1/5 marked.
pub fn frc_chart(
    points: &[SweepPoint],
    modes: &[rotordyn::analysis::modes::Mode],
    c: usize,
    w1: f64,
    z0: f64,
    ball: bool,
    linear_y: bool,
) -> Chart {
    let unit = if ball { "z0" } else { "µm" };
    let mut chart = Chart {
        title: format!("Frequency response of {} (time integration)", COORDS[c]),
        x_label: "support frequency ω/ω₁".into(),
        y_label: format!("peak-to-peak {} / {unit}", COORDS[c]),
        log_y: !linear_y,
        ..Default::default()
    };
    for (k, d) in [Direction::Up, Direction::Down].iter().enumerate() {
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.direction == *d)
            .map(|p| {
                let y = if matches!(p.result.outcome, Outcome::Failed(_)) {
                    f64::NAN
                } else {
                    p.result.p2p_m[c] / z0
                };
                (p.result.omega_rad_s / w1, y)
            })
            .collect();
        if pts.is_empty() {
            continue;
        }
        let mut pts = pts;
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart.series.push(Series {
            label: format!("sweep {}", d.as_str()),
            points: pts,
            style: if k == 0 {
                LineStyle::Solid
            } else {
                LineStyle::Dashed
            },
            color: k,
        });
    }
    let unsteady: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.result.outcome == Outcome::NotSteady)
        .map(|p| (p.result.omega_rad_s / w1, p.result.p2p_m[c] / z0))
        .collect();
    if !unsteady.is_empty() {
        chart.series.push(Series {
            label: "not steady".into(),
            points: unsteady,
            style: LineStyle::Points,
            color: 7,
        });
    }
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            let x = p.result.omega_rad_s / w1;
            (a.min(x), b.max(x))
        });
    for m in modes {
        for n in 1..=5 {
            let x = m.omega_bar / n as f64;
            if x >= lo && x <= hi {
                chart.markers.push(Marker {
                    x,
                    label: if n == 1 {
                        format!("ω̄{}", m.index)
                    } else {
                        format!("{}/{n}", m.index)
                    },
                    major: n == 1,
                });
            }
        }
    }
    chart
}
