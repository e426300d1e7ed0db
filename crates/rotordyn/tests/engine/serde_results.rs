//! With the `serde` feature, the studies' results survive a JSON round trip bit for bit: the
//! modal result, the Campbell diagram, the FRC with its branches, events and coverage (and the
//! harmonic convergence around it), the orbit, the resonance study, the torus. Each is computed
//! on a small case, written to JSON, read back and compared with `==` (the engine's dev
//! dependency on serde_json has `float_roundtrip`, so every float is read back exactly; NaN and
//! infinities would not survive, and the test would fail on them — the one documented NaN, the
//! paper list's row without a linear frequency, is `null` in JSON). The variants a small case
//! does not reach (branch ends, start methods, bifurcations, stop reasons, torus events) are
//! round-tripped one by one.
//!
//! Run by `cargo test --release` of the workspace: the CLI depends on the engine with the
//! feature, so the workspace build has it (alone: `cargo test -p rotordyn --features serde`).
#![cfg(feature = "serde")]

use crate::support::{self, support_only};
use rotordyn::analysis::campbell::{campbell_study, CampbellOptions};
use rotordyn::analysis::frc::{
    converge, BranchEnd, FrcOptions, FrcStep, FrcSweep, HarmonicConvergence, StartMethod,
};
use rotordyn::analysis::modes::{modes_study, ModesOptions};
use rotordyn::analysis::observe::Quiet;
use rotordyn::analysis::orbit::{compute, OrbitOptions};
use rotordyn::analysis::resonance::{compare, find_candidates, study, PaperRow, StudyOptions};
use rotordyn::analysis::sweep::{run_sweep, SweepOptions};
use rotordyn::analysis::torus::{
    torus_study, Quality, StabilitySource, TorusEvent, TorusOptions, TorusStudy,
};
use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
use rotordyn::numerics::continuation::StopReason;
use rotordyn::numerics::qphbm::Truncation;
use rotordyn::numerics::stability::bifurcation::Bifurcation;
use serde::{de::DeserializeOwned, Serialize};
use std::fmt::Debug;

/// `v` → JSON → a value equal to `v`; returns the JSON.
fn round_trip<T: Serialize + DeserializeOwned + PartialEq + Debug>(v: &T) -> String {
    let text = serde_json::to_string(v).expect("serialises");
    let back: T = serde_json::from_str(&text).expect("deserialises");
    assert!(
        back == *v,
        "{} differs after a round trip",
        std::any::type_name::<T>()
    );
    text
}

fn linear() -> RotorBearingSystem {
    RotorBearingSystem::new(&support::linear_spec()).unwrap()
}

#[test]
fn modes_and_the_campbell_diagram_round_trip() {
    let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    let modes = modes_study(&s, &ModesOptions::default()).unwrap();
    assert_eq!(modes.modes.len(), 5);
    let text = round_trip(&modes);
    // the complex shape vectors are [re, im] pairs
    assert!(text.contains("\"shape_vector\":[["), "{text}");
    let opts = CampbellOptions {
        spin_bar_from: 0.0,
        spin_bar_to: 3.0,
        points: 7,
    };
    let diagram = campbell_study(&s, &opts, &mut Quiet).unwrap();
    assert!(!diagram.critical_speeds.is_empty());
    round_trip(&diagram);
}

#[test]
fn the_frc_with_its_branches_events_and_convergence_round_trips() {
    // the soft main resonance of the cylindrical modes: folds and unstable points
    let s = support_only();
    let opts = FrcOptions {
        harmonics: 3,
        from_bar: 1.9,
        to_bar: 2.3,
        ..Default::default()
    };
    let conv = HarmonicConvergence {
        tolerance: 1e-12,
        max_harmonics: 3,
        increment: 1,
    };
    let done = converge(&s, FrcSweep::Frequency, &opts, &conv, &mut Quiet).unwrap();
    let frc = &done.frc;
    assert!(frc.points.iter().any(|p| p.bifurcation.is_some()));
    assert!(frc.points.iter().any(|p| p.stable == Some(false)));
    round_trip(&done);
    round_trip(&FrcStep::Point(frc.points[0].clone()));
    round_trip(&FrcStep::Raise {
        from: 3,
        to: 7,
        share: 0.1,
    });
    round_trip(&opts);
    round_trip(&conv);
    for sweep in [
        FrcSweep::Frequency,
        FrcSweep::Spin,
        FrcSweep::Locked { p: 2, q: 3 },
    ] {
        round_trip(&sweep);
    }
    for end in [
        BranchEnd::ReachedEnd { at_bar: 2.3 },
        BranchEnd::Closed,
        BranchEnd::StepTooSmall { at_bar: 1.25 },
        BranchEnd::MaxPoints { at_bar: 0.7 },
        BranchEnd::Joined {
            branch: 2,
            at_bar: 1.1,
        },
    ] {
        round_trip(&end);
    }
    round_trip(&StartMethod::Newton);
    round_trip(&StartMethod::AmplitudeHomotopy { points: 17 });
    for b in [
        Bifurcation::Fold,
        Bifurcation::PeriodDoubling,
        Bifurcation::NeimarkSacker,
        Bifurcation::BranchPoint,
    ] {
        round_trip(&b);
    }
    for r in [
        StopReason::ReachedEnd,
        StopReason::MaxPoints,
        StopReason::StepTooSmall { at: 1234.5 },
        StopReason::ObserverStopped,
        StopReason::Closed,
    ] {
        round_trip(&r);
    }
}

#[test]
fn the_orbit_and_the_resonance_study_round_trip() {
    let s = linear();
    let opts = OrbitOptions {
        samples: 512,
        ..Default::default()
    };
    let orbit = compute(&s, 0.8, Some((0.6, 2)), &opts, &mut Quiet).unwrap();
    assert!(!orbit.lines.is_empty());
    round_trip(&orbit);
    round_trip(&opts);
    // a coarse sweep over the first resonances, and the study of its peaks
    let bars: Vec<f64> = (0..24).map(|i| 0.3 + 0.1 * i as f64).collect();
    let swept = run_sweep(&s, &SweepOptions::from_omega_bars(&s, &bars), &mut Quiet).unwrap();
    let modes = modes_study(&s, &ModesOptions::default()).unwrap();
    let study_opts = StudyOptions {
        orbit: OrbitOptions {
            samples: 512,
            ..Default::default()
        },
        ..Default::default()
    };
    let found = study(&s, &swept.points, &modes.modes, &study_opts, &mut Quiet).unwrap();
    assert!(found.candidates > 0 && !found.resonances.is_empty());
    round_trip(&found);
    round_trip(&study_opts);
    let ro = &study_opts.resonance;
    let candidates = find_candidates(&swept.points, s.omega1(), ro);
    assert!(!candidates.is_empty());
    round_trip(&candidates);
    // the paper's list: its "other fractions" row has no linear frequency (NaN, `null` in JSON,
    // and NaN ≠ NaN): compared by the JSON text of the value read back, which prints every
    // finite float exactly (shortest round-trip digits) and NaN as `null`
    let rows = compare(&found, &swept.points, &modes.modes, s.omega1(), ro);
    assert!(rows.iter().any(|r| r.linear_omega_bar.is_nan()));
    let text = serde_json::to_string(&rows).unwrap();
    let back: Vec<PaperRow> = serde_json::from_str(&text).unwrap();
    assert_eq!(serde_json::to_string(&back).unwrap(), text);
    for (a, b) in back.iter().zip(&rows) {
        assert_eq!(a.linear_omega_bar.is_nan(), b.linear_omega_bar.is_nan());
        if !b.linear_omega_bar.is_nan() {
            assert_eq!(a, b);
        }
    }
}

#[test]
fn the_torus_round_trips() {
    let s = linear();
    let opts = TorusOptions {
        truncation: Truncation::Box { h1: 1, h2: 3 },
        stability_stride: 1,
        threads: 1,
        time_checks: 1,
        ..Default::default()
    };
    let curve = torus_study(&s, &TorusStudy::points(opts, &[0.7, 0.8]), &mut Quiet).unwrap();
    assert_eq!(curve.points.len(), 2);
    round_trip(&curve);
    round_trip(&Truncation::Diamond { h: 4 });
    for q in [
        Quality::Ok,
        Quality::Truncated,
        Quality::Aliased,
        Quality::IllConditioned,
        Quality::NotConverged,
    ] {
        round_trip(&q);
    }
    for e in [
        TorusEvent::Fold,
        TorusEvent::StabilityLoss,
        TorusEvent::StabilityGain,
        TorusEvent::Restart,
        TorusEvent::SegmentEnd,
    ] {
        round_trip(&e);
    }
    round_trip(&StabilitySource::Lyapunov);
    round_trip(&StabilitySource::Inferred);
}
