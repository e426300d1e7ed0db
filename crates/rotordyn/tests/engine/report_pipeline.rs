//! The report's pipeline (`analysis::report::run`) against the engine calls it is made of, run
//! separately with the same options: the same sweep as `run_sweep`, the same resonances and
//! paper comparison as `resonance::study`/`compare` on those points, the same paper orbits,
//! harmonic balance (`frc::converge` of the periodic part) and torus (`torus_study`); the
//! observer sees the stages in order with their items, and a stop from it ends the report with
//! what was done. A coarse grid and low harmonics keep it to seconds.

use rotordyn::analysis::frc::converge;
use rotordyn::analysis::modes::modes_study;
use rotordyn::analysis::observe::{Flow, Progress, Quiet};
use rotordyn::analysis::report::{
    paper_orbits, periodic_part, run, ReportData, ReportEvent, ReportOptions, ReportStage, Skip,
    StageResult,
};
use rotordyn::analysis::resonance::{compare, study};
use rotordyn::analysis::sweep::{run_sweep, Direction, SweepOptions, SweepPoint};
use rotordyn::analysis::torus::{torus_study, TorusStudy};
use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
use rotordyn::numerics::qphbm::Truncation;

/// The paper's case on a coarse grid around the axial and the first cylindrical resonances,
/// harmonic balance at H = 3 and the torus at |k₁| ≤ 1, |k₂| ≤ 3 over a short range, no
/// stability: the whole pipeline in seconds.
fn case() -> (RotorBearingSystem, ReportOptions) {
    let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    let grid: Vec<f64> = (0..9).map(|i| 0.5 + 0.25 * i as f64).collect();
    let mut opts = ReportOptions::new(&s, SweepOptions::from_omega_bars(&s, &grid));
    opts.campbell.points = 5;
    opts.paper_orbits.samples = 2048;
    opts.resonances.orbit.samples = 2048;
    opts.resonances.threads = 2;
    let hb = opts.harmonic_balance.as_mut().unwrap();
    hb.frc.harmonics = 3;
    hb.convergence.max_harmonics = 3;
    hb.frc.to_bar = 0.9;
    hb.frc.stability = false;
    let torus = opts.torus.as_mut().unwrap();
    torus.truncation = Truncation::Box { h1: 1, h2: 3 };
    torus.to_bar = 0.6;
    torus.stability = false;
    (s, opts)
}

/// The points without their wall-clock times.
fn strip(points: &[SweepPoint]) -> Vec<(String, usize, String)> {
    points
        .iter()
        .map(|p| {
            (
                p.direction.as_str().to_string(),
                p.index,
                format!("{:?}", p.result),
            )
        })
        .collect()
}

#[test]
fn the_pipeline_equals_its_stages_run_one_by_one() {
    let (s, opts) = case();
    let (report, items) = run_watched(&s, &opts);
    the_first_stages_equal_their_calls(&s, &opts, &report, &items);
    the_last_stages_equal_their_calls(&s, &opts, &report, &items);
}

/// The report of `s` with `opts`, watched: the stages begin in order, each after the one
/// before ended with its result; the items seen per stage (by stage number).
fn run_watched(s: &RotorBearingSystem, opts: &ReportOptions) -> (ReportData, [usize; 7]) {
    let mut stages = Vec::new();
    let mut finished = Vec::new();
    let mut items = [0usize; 7];
    let mut watch = |e: &ReportEvent<'_>, p: Progress<'_>| {
        match e {
            ReportEvent::Stage(st) => {
                assert_eq!(p.done, st.number() + 1);
                assert_eq!(p.total, Some(7));
                // the stage before has ended, and said so with its result
                assert_eq!(
                    finished.len(),
                    stages.len(),
                    "{st:?} began before the last ended"
                );
                stages.push(*st);
            }
            ReportEvent::Finished(st, data) => {
                assert_eq!(stages.last(), Some(st), "{st:?} ended without beginning");
                let has = match st {
                    ReportStage::Modes => data.modes.is_some(),
                    ReportStage::Campbell => data.campbell.is_some(),
                    ReportStage::Sweep => data.sweep.is_some(),
                    ReportStage::Resonances => {
                        data.resonances.is_some() && data.paper_comparison.is_some()
                    }
                    ReportStage::PaperOrbits => data.paper_orbits.is_some(),
                    ReportStage::HarmonicBalance => {
                        matches!(data.harmonic_balance, StageResult::Done(_))
                    }
                    ReportStage::Torus => matches!(data.torus, StageResult::Done(_)),
                };
                assert!(has, "{st:?} ended without its result");
                finished.push(*st);
            }
            ReportEvent::CampbellSpin(_) => items[1] += 1,
            ReportEvent::SweepPoint(_) => items[2] += 1,
            ReportEvent::Probe(_) => items[3] += 1,
            ReportEvent::PaperOrbit(_) => items[4] += 1,
            ReportEvent::Frc(_) => items[5] += 1,
            ReportEvent::Torus(_) => items[6] += 1,
            _ => {}
        }
        Flow::Continue
    };
    let report = run(s, opts, &mut watch).unwrap();
    assert_eq!(stages, ReportStage::ALL.to_vec());
    assert_eq!(finished, ReportStage::ALL.to_vec());
    assert_eq!(report.stopped, None);

    (report, items)
}

/// Modes, Campbell, the sweep and the resonances of `report` against their engine calls.
fn the_first_stages_equal_their_calls(
    s: &RotorBearingSystem,
    opts: &ReportOptions,
    report: &ReportData,
    items: &[usize; 7],
) {
    // modes and Campbell
    let modes = modes_study(s, &opts.modes).unwrap();
    assert_eq!(report.modes.as_ref().unwrap(), &modes);
    let campbell = report.campbell.as_ref().unwrap();
    assert_eq!(campbell.spins_rad_s, opts.campbell.spins_rad_s(s));
    assert_eq!(items[1], opts.campbell.points);

    // the sweep: the same points as run_sweep, every one seen
    let swept = report.sweep.as_ref().unwrap();
    let alone = run_sweep(s, &opts.sweep, &mut Quiet).unwrap();
    assert!(!swept.stopped);
    assert_eq!(swept.points.len(), 18);
    assert_eq!(items[2], 18);
    assert_eq!(strip(&swept.points), strip(&alone.points));

    // the resonances: resonance::study on those points, and the paper's list beside them
    let found = study(s, &swept.points, &modes.modes, &opts.resonances, &mut Quiet).unwrap();
    let r = report.resonances.as_ref().unwrap();
    assert_eq!(r, &found);
    assert!(r.candidates > 0, "the coarse sweep has peaks");
    assert_eq!(items[3], r.probes);
    let rows = compare(
        &found,
        &swept.points,
        &modes.modes,
        s.omega1(),
        &opts.resonances.resonance,
    );
    // (Debug: a row may carry a NaN linear ω̄)
    assert_eq!(
        format!("{:?}", report.paper_comparison.as_ref().unwrap()),
        format!("{rows:?}")
    );
}

/// The paper's orbits, the harmonic balance and the torus of `report` against their calls,
/// from the same sweep states.
fn the_last_stages_equal_their_calls(
    s: &RotorBearingSystem,
    opts: &ReportOptions,
    report: &ReportData,
    items: &[usize; 7],
) {
    let swept = report.sweep.as_ref().unwrap();
    // the paper's orbits from the same sweep states
    let paper = paper_orbits(s, &swept.points, &opts.paper_orbits, &mut Quiet);
    assert_eq!(report.paper_orbits.as_ref().unwrap(), &paper);
    assert_eq!(items[4], 4);

    // harmonic balance of the support vibration alone
    let hb = opts.harmonic_balance.as_ref().unwrap();
    let periodic = periodic_part(s).unwrap();
    let curve = converge(
        &periodic,
        rotordyn::analysis::frc::FrcSweep::Frequency,
        &hb.frc,
        &hb.convergence,
        &mut Quiet,
    )
    .unwrap();
    let done = report
        .harmonic_balance
        .done()
        .expect("harmonic balance ran");
    assert_eq!(done, &curve);
    assert_eq!(done.harmonics, 3);
    assert_eq!(items[5], curve.frc.points.len());

    // the torus of the joint excitation
    let torus = torus_study(
        s,
        &TorusStudy::continuation(opts.torus.clone().unwrap()),
        &mut Quiet,
    )
    .unwrap();
    let t = report.torus.done().expect("torus ran");
    assert_eq!(t, &torus);
    assert_eq!(items[6], torus.points.len());
}

#[test]
fn a_stop_from_the_observer_ends_the_report_with_what_was_done() {
    let (s, opts) = case();
    // stop after the fifth sweep point: the sweep keeps its points, nothing after it runs
    let mut points = 0;
    let mut stages = Vec::new();
    let mut stop = |e: &ReportEvent<'_>, _: Progress<'_>| match e {
        ReportEvent::Stage(st) => {
            stages.push(*st);
            Flow::Continue
        }
        ReportEvent::SweepPoint(_) => {
            points += 1;
            if points == 5 {
                Flow::Stop
            } else {
                Flow::Continue
            }
        }
        _ => Flow::Continue,
    };
    let report = run(&s, &opts, &mut stop).unwrap();
    assert_eq!(report.stopped, Some(ReportStage::Sweep));
    assert_eq!(
        stages,
        vec![
            ReportStage::Modes,
            ReportStage::Campbell,
            ReportStage::Sweep
        ]
    );
    let swept = report.sweep.as_ref().unwrap();
    assert!(swept.stopped);
    // the points in progress when the stop came still finish (at most one per direction)
    assert!(
        (5..=7).contains(&swept.points.len()),
        "{} points",
        swept.points.len()
    );
    assert!(report.modes.is_some() && report.campbell.is_some());
    assert!(report.resonances.is_none() && report.paper_orbits.is_none());
    assert!(matches!(
        report.harmonic_balance,
        StageResult::Skipped(Skip::Stopped)
    ));
    assert!(matches!(report.torus, StageResult::Skipped(Skip::Stopped)));
    // the points done are the first of each direction, in order
    for d in [Direction::Up, Direction::Down] {
        let idx: Vec<usize> = swept
            .points
            .iter()
            .filter(|p| p.direction == d)
            .map(|p| p.index)
            .collect();
        assert_eq!(idx, (0..idx.len()).collect::<Vec<_>>());
    }

    // a stop at a stage's start: that stage does not run
    let mut at_campbell = |e: &ReportEvent<'_>, _: Progress<'_>| match e {
        ReportEvent::Stage(ReportStage::Campbell) => Flow::Stop,
        _ => Flow::Continue,
    };
    let report = run(&s, &opts, &mut at_campbell).unwrap();
    assert_eq!(report.stopped, Some(ReportStage::Campbell));
    assert!(report.modes.is_some());
    assert!(report.campbell.is_none() && report.sweep.is_none());
}

#[test]
fn bad_options_name_the_stage_and_the_field() {
    let (s, mut opts) = case();
    opts.campbell.points = 1;
    let e = run(&s, &opts, &mut Quiet).unwrap_err().to_string();
    assert!(e.starts_with("campbell: points:"), "{e}");
    let (_, mut opts) = case();
    opts.sweep.omegas_rad_s.clear();
    let e = run(&s, &opts, &mut Quiet).unwrap_err().to_string();
    assert!(e.starts_with("sweep: omegas_rad_s:"), "{e}");
    let (_, mut opts) = case();
    opts.resonances.threads = 0;
    let e = run(&s, &opts, &mut Quiet).unwrap_err().to_string();
    assert!(e.starts_with("resonances: threads:"), "{e}");
}
