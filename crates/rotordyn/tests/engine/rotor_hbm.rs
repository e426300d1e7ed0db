//! Harmonic balance on the rotor against time integration, and its periodic cases.
#![allow(clippy::needless_range_loop)]

use crate::support;
use rotordyn::analysis::frc::{continue_frc_observed, FrcError, FrcOptions, FrcSweep, RotorHbm};
use rotordyn::analysis::observe::Quiet;
use rotordyn::analysis::steady::{Outcome, RunState, SteadyOptions, SteadyStateRunner};
use rotordyn::model::pair::Cage;
use rotordyn::model::system::{BearingSpec, RotorBearingSystem, SystemSpec};
use rotordyn::numerics::hbm::HarmonicBalance;
use rotordyn::numerics::stability::hill::{hill_stability, HillOptions};
use rotordyn::numerics::stability::monodromy::{monodromy, MonodromyOptions};

fn support_only() -> RotorBearingSystem {
    let mut spec = support::support_only_spec();
    spec.support_acceleration_m_s2 = [0.0, 10.0, 0.0, 10.0, 0.0];
    RotorBearingSystem::new(&spec).unwrap()
}

/// p2p of the HBM solution at base frequency `base` (solved from the linear guess).
fn hbm_p2p(hb: &mut HarmonicBalance<RotorHbm>, base: f64) -> (Vec<f64>, Vec<f64>) {
    let mut x = hb.linearized_guess(base).unwrap();
    hb.solve(&mut x, base, 1e-11, 50).unwrap();
    (hb.peak_to_peak(&x), x)
}

fn time_p2p(system: &RotorBearingSystem, omega: f64, spin: Option<f64>) -> [f64; 5] {
    let s = system;
    // at a locked ratio: the one orbit of the family at the relative phase of the harmonic
    // balance (support phase 0 at t = 0), not the envelope over the phases
    let opts = SteadyOptions {
        rtol: 1e-10,
        atol: 1e-15,
        tolerance: 1e-6,
        max_windows: 600,
        phase_resolution_deg: 360.0,
        ..Default::default()
    };
    let mut runner = SteadyStateRunner::with_spin(s, spin.unwrap_or(s.spin()), opts);
    let r = runner.run(omega, &RunState::rest(s));
    assert_eq!(
        r.outcome,
        Outcome::Steady,
        "time domain not steady at ω = {omega}"
    );
    r.p2p_m
}

#[test]
fn stable_hbm_points_match_the_time_domain_steady_state() {
    let s = support_only();
    let w1 = s.omega1();
    let mut hb = HarmonicBalance::new(RotorHbm::new(&s, FrcSweep::Frequency).unwrap(), 15, 4);
    hb.set_residual_scale(300.0);
    for wb in [0.5, 1.5, 3.0, 5.6] {
        let (p2p, x) = hbm_p2p(&mut hb, wb * w1);
        let verdict = hill_stability(&mut hb, &x, wb * w1, &HillOptions::default()).unwrap();
        assert!(verdict.stable, "ω̄ = {wb} expected stable");
        let t = time_p2p(&s, wb * w1, None);
        for i in 0..5 {
            if t[i] < 1e-2 * t.iter().copied().fold(0.0, f64::max) {
                continue; // a second-order coordinate (here z, driven at 2ω by the radial motion)
            }
            let rel = (p2p[i] - t[i]).abs() / t[i];
            assert!(
                rel < 5e-3,
                "ω̄ = {wb}, coordinate {i}: HBM {:e} vs time {:e} ({rel:e})",
                p2p[i],
                t[i]
            );
        }
    }
}

#[test]
fn locked_ratio_joint_excitation_matches_the_time_domain() {
    // both excitations with ω = 2Ω: periodic with base frequency Ω
    let mut spec = SystemSpec::paper_default();
    spec.support_acceleration_m_s2 = [0.0, 10.0, 0.0, 10.0, 0.0];
    let s = RotorBearingSystem::new(&spec).unwrap();
    let w1 = s.omega1();
    let mut hb = HarmonicBalance::new(
        RotorHbm::new(&s, FrcSweep::Locked { p: 2, q: 1 }).unwrap(),
        15,
        4,
    );
    hb.set_residual_scale(300.0);
    let spin = 0.8 * w1;
    let (p2p, _) = hbm_p2p(&mut hb, spin);
    let t = time_p2p(&s, 2.0 * spin, Some(spin));
    for i in 0..4 {
        let rel = (p2p[i] - t[i]).abs() / t[i];
        assert!(
            rel < 5e-3,
            "coordinate {i}: HBM {:e} vs time {:e}",
            p2p[i],
            t[i]
        );
    }
}

#[test]
fn hill_and_monodromy_agree_on_the_rotor() {
    let s = support_only();
    let w1 = s.omega1();
    let mut hb = HarmonicBalance::new(RotorHbm::new(&s, FrcSweep::Frequency).unwrap(), 15, 4);
    hb.set_residual_scale(300.0);
    for wb in [1.5, 3.0] {
        let base = wb * w1;
        let (_, x) = hbm_p2p(&mut hb, base);
        let hill = hill_stability(&mut hb, &x, base, &HillOptions::default()).unwrap();
        let y0 = hb.initial_state(&x, base);
        let mut sys = hb.system().clone();
        let mono = monodromy(&mut sys, base, 1, &y0, &MonodromyOptions::default()).unwrap();
        assert_eq!(hill.stable, mono.spectrum.stable, "ω̄ = {wb}");
        // the largest multiplier moduli agree
        let top = |m: &[rotordyn::numerics::stability::floquet::FloquetSpectrum]| {
            m[0].multipliers
                .iter()
                .map(|z| z.norm())
                .fold(0.0, f64::max)
        };
        let (a, b) = (
            top(std::slice::from_ref(&hill)),
            top(std::slice::from_ref(&mono.spectrum)),
        );
        assert!(
            (a - b).abs() < 1e-3,
            "ω̄ = {wb}: |μ| Hill {a} vs monodromy {b}"
        );
    }
}

#[test]
fn linear_bearings_give_the_exact_linear_frf_by_continuation() {
    let mut spec = SystemSpec::paper_default();
    spec.bearing = BearingSpec::Linear {
        radial_stiffness_n_m: 1.2e8,
        axial_stiffness_n_m: 4.0e7,
    };
    spec.unbalance_eccentricity_m = 0.0;
    let s = RotorBearingSystem::new(&spec).unwrap();
    let opts = FrcOptions {
        harmonics: 3,
        from_bar: 0.5,
        to_bar: 3.0,
        stability: false,
        ..Default::default()
    };
    let frc = continue_frc_observed(&s, FrcSweep::Frequency, &opts, &mut Quiet).unwrap();
    assert!(frc.points.len() > 10);
    // a linear system has no folds, and its response is the time-domain steady state
    assert!(frc.points.iter().all(|p| !p.fold));
    let p = &frc.points[frc.points.len() / 2];
    let t = time_p2p(&s, p.omega_rad_s, None);
    for i in 0..5 {
        assert!(
            (p.p2p_m[i] - t[i]).abs() <= 1e-5 * t[i],
            "coordinate {i}: {:e} vs {:e}",
            p.p2p_m[i],
            t[i]
        );
    }
}

#[test]
fn non_periodic_cases_are_refused_with_a_pointer_to_the_locked_sweep() {
    let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    match RotorHbm::new(&s, FrcSweep::Frequency) {
        Err(e @ FrcError::JointExcitationNotLocked) => {
            // the engine names its own types and fields, no command-line flag
            let m = e.to_string();
            assert!(m.contains("FrcSweep::Locked") && !m.contains("--"), "{e}")
        }
        other => panic!("expected JointExcitationNotLocked, got {other:?}"),
    }
    match RotorHbm::new(&s, FrcSweep::Spin) {
        Err(e @ FrcError::SpinSweepWithSupport) => {
            let m = e.to_string();
            assert!(m.contains("FrcSweep::Locked") && !m.contains("--"), "{e}")
        }
        other => panic!("expected SpinSweepWithSupport, got {other:?}"),
    }
    let mut spec = SystemSpec::paper_default();
    spec.unbalance_eccentricity_m = 0.0;
    if let BearingSpec::Ball(p) = &mut spec.bearing {
        p.cage = Cage::Rotating;
    }
    let s = RotorBearingSystem::new(&spec).unwrap();
    assert!(matches!(
        RotorHbm::new(&s, FrcSweep::Frequency),
        Err(FrcError::RotatingCage)
    ));
}

#[test]
fn strided_stability_finds_the_same_verdicts_and_bifurcations_as_every_point() {
    let s = support_only();
    let base = FrcOptions {
        harmonics: 7,
        from_bar: 1.8,
        to_bar: 2.4,
        ..Default::default()
    };
    let every = continue_frc_observed(
        &s,
        FrcSweep::Frequency,
        &FrcOptions {
            stability_stride: 1,
            ..base.clone()
        },
        &mut Quiet,
    )
    .unwrap();
    let strided = continue_frc_observed(
        &s,
        FrcSweep::Frequency,
        &FrcOptions {
            stability_stride: 5,
            ..base
        },
        &mut Quiet,
    )
    .unwrap();
    assert_eq!(every.points.len(), strided.points.len());
    assert!(
        every.points.iter().any(|p| p.stable == Some(false)),
        "the range should hold an unstable branch"
    );
    assert!(strided.points.iter().any(|p| p.stability_inferred));
    for (a, b) in every.points.iter().zip(&strided.points) {
        assert_eq!(a.stable, b.stable, "point {}", a.index);
        assert_eq!(a.bifurcation, b.bifurcation, "point {}", a.index);
    }
}
