//! The engine's studies and their one observer shape: a stopped study resumed from what its
//! observer saw repeats the uninterrupted run bit for bit; parallel and serial directions give
//! the same points; a stopped Campbell diagram is the start of the full one; harmonic
//! convergence raises H only while the top harmonics are large; options name the bad field; an
//! orbit's approach sweep reports its points and stops when told.

use crate::support::{self, support_only};
use rotordyn::analysis::campbell::{campbell, campbell_observed, campbell_study, CampbellOptions};
use rotordyn::analysis::frc::{
    continue_frc_observed, converge, FrcOptions, FrcPoint, FrcStep, FrcSweep, HarmonicConvergence,
};
use rotordyn::analysis::modes::{ModalResult, ModesOptions};
use rotordyn::analysis::observe::{Flow, Progress, Quiet};
use rotordyn::analysis::sweep::{run_sweep, Direction, PointDone, Resume, SweepOptions};
use rotordyn::model::system::{RotorBearingSystem, SystemSpec};

/// Linear springs with both excitations: quick points (shooting at locked ratios, tori else).
fn linear() -> RotorBearingSystem {
    let mut spec = support::linear_spec();
    spec.unbalance_eccentricity_m = 0.0;
    RotorBearingSystem::new(&spec).unwrap()
}

fn sweep_opts(system: &RotorBearingSystem, parallel: bool) -> SweepOptions {
    let mut o = SweepOptions::from_omega_bars(system, &[0.6, 0.8, 1.0, 1.2, 1.4]);
    o.parallel = parallel;
    o
}

#[test]
fn a_stopped_sweep_resumed_from_its_observed_carries_repeats_the_whole_sweep() {
    let s = linear();
    let full = run_sweep(&s, &sweep_opts(&s, false), &mut Quiet).unwrap();
    assert_eq!(full.points.len(), 10);
    assert!(!full.stopped);
    // parallel directions: the same points (each direction is sequential)
    let par = run_sweep(&s, &sweep_opts(&s, true), &mut Quiet).unwrap();
    let strip = |p: &[rotordyn::analysis::sweep::SweepPoint]| {
        p.iter()
            .map(|p| (p.direction, p.index, p.result.clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(strip(&par.points), strip(&full.points));
    // stop after the 3rd point, keeping the last carry of each direction as a checkpoint would
    let mut seen: Vec<PointDone> = Vec::new();
    let mut stop_at_three = |p: &PointDone, progress: Progress<'_>| {
        assert!(progress.stage.starts_with("sweep"));
        assert_eq!(progress.total, Some(5));
        seen.push(p.clone());
        if seen.len() == 3 {
            Flow::Stop
        } else {
            Flow::Continue
        }
    };
    let first = run_sweep(&s, &sweep_opts(&s, false), &mut stop_at_three).unwrap();
    assert!(first.stopped);
    assert_eq!(first.points.len(), 3);
    let resume: Vec<Resume> = [Direction::Up, Direction::Down]
        .iter()
        .filter_map(|&d| {
            seen.iter()
                .filter(|p| p.point.direction == d)
                .max_by_key(|p| p.point.index)
                .map(|p| Resume {
                    direction: d,
                    next_index: p.point.index + 1,
                    state: p.carry,
                })
        })
        .collect();
    let mut rest = sweep_opts(&s, false);
    rest.resume = resume;
    let second = run_sweep(&s, &rest, &mut Quiet).unwrap();
    let mut joined = first.points.clone();
    joined.extend(second.points);
    joined.sort_by_key(|p| (p.direction, p.index));
    assert_eq!(strip(&joined), strip(&full.points));
}

#[test]
fn sweep_options_name_the_bad_field() {
    let s = linear();
    let mut o = sweep_opts(&s, false);
    o.omegas_rad_s.clear();
    assert_eq!(o.validate().unwrap_err().field, "omegas_rad_s");
    let mut o = sweep_opts(&s, false);
    o.omegas_rad_s.reverse();
    assert_eq!(o.validate().unwrap_err().field, "omegas_rad_s");
    let mut o = sweep_opts(&s, false);
    o.steady.tolerance = -1.0;
    let e = run_sweep(&s, &o, &mut Quiet).unwrap_err();
    assert_eq!(e.field, "steady.tolerance");
    assert!(e.to_string().starts_with("steady.tolerance: "), "{e}");
    let mut o = sweep_opts(&s, false);
    o.directions.clear();
    assert_eq!(o.validate().unwrap_err().field, "directions");
}

#[test]
fn a_stopped_campbell_diagram_is_the_start_of_the_full_one() {
    let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    let opts = CampbellOptions {
        spin_bar_from: 0.0,
        spin_bar_to: 3.0,
        points: 13,
    };
    let full = campbell_study(&s, &opts, &mut Quiet).unwrap();
    assert_eq!(full, campbell(&s, &opts.spins_rad_s(&s)).unwrap());
    let mut n = 0;
    let mut stop = |m: &ModalResult, p: Progress<'_>| {
        n += 1;
        assert_eq!(p.done, n);
        assert_eq!(m.spin_rad_s, full.spins_rad_s[n - 1]);
        if n == 4 {
            Flow::Stop
        } else {
            Flow::Continue
        }
    };
    let part = campbell_observed(&s, &full.spins_rad_s, &mut stop).unwrap();
    assert_eq!(part.spins_rad_s, full.spins_rad_s[..4]);
    for (a, b) in part.tracks.iter().zip(&full.tracks) {
        assert_eq!(a.modes[..], b.modes[..4]);
    }
    let bad = CampbellOptions { points: 1, ..opts };
    match campbell_study(&s, &bad, &mut Quiet) {
        Err(rotordyn::analysis::campbell::CampbellError::InvalidOption(e)) => {
            assert_eq!(e.field, "points")
        }
        other => panic!("expected an invalid option, got {other:?}"),
    }
    let bad = ModesOptions {
        spin_rad_s: Some(f64::NAN),
        ..Default::default()
    };
    assert!(rotordyn::analysis::modes::modes_study(&s, &bad).is_err());
}

#[test]
fn harmonic_convergence_raises_h_only_while_the_top_harmonics_are_large() {
    let s = support_only();
    let opts = FrcOptions {
        harmonics: 3,
        from_bar: 1.5,
        to_bar: 1.9,
        stability: false,
        ..Default::default()
    };
    let share = |f: &rotordyn::analysis::frc::Frc| {
        f.points
            .iter()
            .map(|p| p.harmonic_share)
            .fold(0.0, f64::max)
    };
    let h3 = continue_frc_observed(&s, FrcSweep::Frequency, &opts, &mut Quiet).unwrap();
    // a tolerance between the shares at H = 3 and at H = 7: exactly one raise, 3 → 7
    let h7 = continue_frc_observed(
        &s,
        FrcSweep::Frequency,
        &FrcOptions {
            harmonics: 7,
            ..opts.clone()
        },
        &mut Quiet,
    )
    .unwrap();
    let (s3, s7) = (share(&h3), share(&h7));
    assert!(s7 < s3, "the top share falls with H: {s3:e} → {s7:e}");
    let tol = (s3 * s7).sqrt();
    let conv = HarmonicConvergence {
        tolerance: tol,
        max_harmonics: 30,
        increment: 4,
    };
    let mut raises = Vec::new();
    let mut points = 0;
    let mut watch = |step: &FrcStep, _: Progress<'_>| {
        match step {
            FrcStep::Point(_) => points += 1,
            FrcStep::Raise { from, to, share } => raises.push((*from, *to, *share)),
            _ => {}
        }
        Flow::Continue
    };
    let done = converge(&s, FrcSweep::Frequency, &opts, &conv, &mut watch).unwrap();
    assert_eq!(raises, vec![(3, 7, s3)]);
    assert!(done.converged && done.harmonics == 7 && done.rounds == 2);
    assert_eq!(done.frc, h7, "the last round is the continuation at H = 7");
    assert_eq!(points, h3.points.len() + h7.points.len());
    // H capped: no convergence, stops at max_harmonics
    let capped = HarmonicConvergence {
        tolerance: tol,
        max_harmonics: 5,
        increment: 4,
    };
    let done = converge(&s, FrcSweep::Frequency, &opts, &capped, &mut Quiet).unwrap();
    assert_eq!(done.harmonics, 5);
    assert!(!done.converged || done.share <= tol);
    // a stop after the 5th point ends the continuation there
    let mut n = 0;
    let mut stop = |_: &FrcPoint, _: Progress<'_>| {
        n += 1;
        if n == 5 {
            Flow::Stop
        } else {
            Flow::Continue
        }
    };
    let part = continue_frc_observed(&s, FrcSweep::Frequency, &opts, &mut stop).unwrap();
    assert!(part.stopped);
    assert_eq!(part.points.len(), 5);
    assert_eq!(part.points[..], h3.points[..5]);
    let bad = HarmonicConvergence {
        increment: 0,
        ..conv
    };
    assert!(converge(&s, FrcSweep::Frequency, &opts, &bad, &mut Quiet).is_err());
}

#[test]
fn an_orbit_approach_reports_its_points_and_stops_when_told() {
    use rotordyn::analysis::orbit::{compute, compute_from, OrbitOptions};
    use rotordyn::analysis::sweep::SweepPoint;
    let s = linear();
    let opts = OrbitOptions {
        samples: 512,
        ..Default::default()
    };
    // the whole approach: four points, reported in order, the orbit from the last one's state
    let mut seen = Vec::new();
    let mut all = |p: &SweepPoint, progress: Progress<'_>| {
        seen.push((progress.stage.to_string(), progress.done, progress.total));
        assert_eq!(p.index + 1, progress.done);
        Flow::Continue
    };
    let full = compute(&s, 0.9, Some((0.5, 4)), &opts, &mut all).unwrap();
    let expected: Vec<_> = (1..=4)
        .map(|d| ("orbit approach".to_string(), d, Some(4)))
        .collect();
    assert_eq!(seen, expected);
    // stopped after two points: the orbit starts from the second point's end state
    let mut ends = Vec::new();
    let mut two = |p: &SweepPoint, _: Progress<'_>| {
        ends.push(p.result.end);
        if ends.len() == 2 {
            Flow::Stop
        } else {
            Flow::Continue
        }
    };
    let part = compute(&s, 0.9, Some((0.5, 4)), &opts, &mut two).unwrap();
    assert_eq!(ends.len(), 2);
    assert_eq!(part, compute_from(&s, 0.9, &ends[1], &opts).unwrap());
    assert_ne!(part.orbit.steady, full.orbit.steady);
}
