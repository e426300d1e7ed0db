//! The rotor's torus under the joint excitation against independent references: the periodic
//! HBM with one excitation switched off, a long DOP853 integration at an irrational ω/Ω, and
//! the continuation straight through rational ratios with stability.

use rotordyn::analysis::frc::{FrcSweep, RotorHbm};
use rotordyn::analysis::observe::Quiet;
use rotordyn::analysis::torus::{torus_study, Quality, RotorQp, TorusOptions, TorusStudy};
use rotordyn::model::drive::{Drive, DrivenRotor};
use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
use rotordyn::numerics::hbm::HarmonicBalance;
use rotordyn::numerics::integrate::{Control, Dop853, Dop853Options, FirstOrderForm};
use rotordyn::numerics::qphbm::envelope::{envelope, state_at};
use rotordyn::numerics::qphbm::{QuasiPeriodicBalance, Truncation};

/// The torus at ω̄ from the linearised guess; on the grid `grid`, or 3× oversampled.
fn torus(
    system: &RotorBearingSystem,
    t: Truncation,
    omega_bar: f64,
    grid: Option<(usize, usize)>,
) -> (QuasiPeriodicBalance<RotorQp>, Vec<f64>) {
    let w = omega_bar * system.omega1();
    let rotor = RotorQp::new(system).unwrap();
    let mut qb = match grid {
        Some((n1, n2)) => QuasiPeriodicBalance::with_grid(rotor, t, n1, n2, system.spin()),
        None => QuasiPeriodicBalance::new(rotor, t, 3, system.spin()),
    };
    qb.set_residual_scale(300.0);
    let mut x = qb.linearized_guess(w).unwrap();
    qb.solve(&mut x, w, 1e-11, 40).unwrap();
    (qb, x)
}

#[test]
fn one_excitation_switched_off_gives_the_periodic_hbm_result() {
    let t = Truncation::Box { h1: 2, h2: 10 };
    // support vibration only: harmonics (0, k₂) against the periodic HBM in ω
    let mut spec = SystemSpec::paper_default();
    spec.unbalance_eccentricity_m = 0.0;
    let s = RotorBearingSystem::new(&spec).unwrap();
    let z0 = s.reference_length_m();
    for wb in [0.6, 3.0] {
        let mut hb = HarmonicBalance::new(RotorHbm::new(&s, FrcSweep::Frequency).unwrap(), 10, 4);
        // the same samples along θ₂ as the periodic AFT: the same aliasing of the Hertz law
        let (qb, x) = torus(&s, t, wb, Some((8, hb.samples())));
        let p2p = envelope(qb.set(), 5, &x, 1e-6).peak_to_peak();
        hb.set_residual_scale(300.0);
        let w = wb * s.omega1();
        let mut xp = hb.linearized_guess(w).unwrap();
        hb.solve(&mut xp, w, 1e-11, 40).unwrap();
        let pp = hb.peak_to_peak(&xp);
        for i in 0..5 {
            assert!(
                (p2p[i] - pp[i]).abs() < 1e-6 * pp.iter().copied().fold(0.0, f64::max) + 1e-9 * z0,
                "ω̄ = {wb}, coordinate {i}: torus {} vs periodic {}",
                p2p[i] / z0,
                pp[i] / z0
            );
        }
    }
    // unbalance only: harmonics (k₁, 0) against the periodic HBM in Ω
    let mut spec = SystemSpec::paper_default();
    spec.support_acceleration_m_s2 = [0.0; 5];
    let s = RotorBearingSystem::new(&spec).unwrap();
    let mut hb = HarmonicBalance::new(RotorHbm::new(&s, FrcSweep::Spin).unwrap(), 2, 8);
    let (qb, x) = torus(&s, t, 1.3, Some((hb.samples(), 24)));
    let p2p = envelope(qb.set(), 5, &x, 1e-6).peak_to_peak();
    hb.set_residual_scale(300.0);
    let mut xp = hb.linearized_guess(s.spin()).unwrap();
    hb.solve(&mut xp, s.spin(), 1e-11, 40).unwrap();
    let pp = hb.peak_to_peak(&xp);
    for i in 0..4 {
        assert!(
            (p2p[i] - pp[i]).abs() < 1e-6 * pp[i],
            "unbalance only, coordinate {i}: torus {} vs periodic {}",
            p2p[i],
            pp[i]
        );
    }
}

#[test]
fn the_envelope_matches_a_long_time_integration_at_an_irrational_ratio() {
    // ω/Ω = √2 (ω̄ = 0.7071 at Ω̄ = 0.5), below the axial resonance, both excitations on
    let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    let z0 = s.reference_length_m();
    let wb = 0.5 * std::f64::consts::SQRT_2;
    let (qb, x) = torus(&s, Truncation::Box { h1: 3, h2: 10 }, wb, None);
    let env = envelope(qb.set(), 5, &x, 1e-5);
    let p2p = env.peak_to_peak();
    // the reference: DOP853 from rest; the slowest decay is ≈ 15 1/s, so 1.5 s of transient
    // leave e^-20 of it, then 1.5 s of record (≈ 235 revolutions, the line covers the torus)
    let sys = DrivenRotor::new(
        &s,
        Drive {
            support_frequency_rad_s: wb * s.omega1(),
            ..Drive::configured(&s)
        },
    );
    let mut form = FirstOrderForm::new(sys);
    let mut y = vec![0.0; 10];
    let mut solver = Dop853::new(
        10,
        Dop853Options {
            rtol: 1e-9,
            atol: 1e-13,
            ..Default::default()
        },
    );
    let (t_record, t_end) = (1.5, 3.0);
    let (mut lo, mut hi) = ([f64::INFINITY; 5], [f64::NEG_INFINITY; 5]);
    solver
        .integrate(&mut form, 0.0, &mut y, t_end, |step| {
            if step.t() > t_record {
                for j in 0..8 {
                    let t = step.t_old() + (step.t() - step.t_old()) * j as f64 / 8.0;
                    for i in 0..5 {
                        let q = step.eval_component(i, t);
                        lo[i] = lo[i].min(q);
                        hi[i] = hi[i].max(q);
                    }
                }
            }
            Control::Continue
        })
        .unwrap();
    let omega = [s.spin(), wb * s.omega1()];
    let on_torus = state_at(qb.set(), 5, &x, omega, 0.0, t_end);
    for i in 0..5 {
        let p2p_t = hi[i] - lo[i];
        let rel = (p2p[i] - p2p_t).abs() / p2p[i];
        println!(
            "coordinate {i}: torus {:.6} z0, time {:.6} z0, {:.3} %",
            p2p[i] / z0,
            p2p_t / z0,
            100.0 * rel
        );
        assert!(
            rel < 5e-3,
            "coordinate {i}: torus envelope {} z0, time domain {} z0 ({:.2} %)",
            p2p[i] / z0,
            p2p_t / z0,
            100.0 * rel
        );
        assert!(
            (y[i] - on_torus[i]).abs() < 2e-3 * p2p[i],
            "coordinate {i} at t = {t_end}: {} vs torus {}",
            y[i] / z0,
            on_torus[i] / z0
        );
    }
}

#[test]
fn the_continuation_runs_straight_through_rational_ratios_and_the_torus_is_stable() {
    let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    // ω/Ω = 1 at ω̄ = 0.5 and 3/2 at ω̄ = 0.75 lie inside the range
    let opts = TorusOptions {
        from_bar: 0.4,
        to_bar: 0.8,
        ds: (0.01, 1e-5, 0.02),
        stability_stride: 3,
        time_checks: 2,
        ..Default::default()
    };
    let curve = torus_study(&s, &TorusStudy::continuation(opts.clone()), &mut Quiet).unwrap();
    assert_eq!(curve.coverage, 1.0);
    assert!(curve.gaps.is_empty());
    let w1 = s.omega1();
    let bars: Vec<f64> = curve.points.iter().map(|p| p.omega_rad_s / w1).collect();
    assert!(
        bars.windows(2).all(|w| w[1] > w[0]),
        "monotone in ω̄ (no folds here)"
    );
    assert!(
        bars.iter().any(|b| (0.45..0.55).contains(b))
            && bars.iter().any(|b| (0.7..0.8).contains(b))
    );
    for p in &curve.points {
        assert_eq!(
            p.quality,
            Quality::Ok,
            "point at ω̄ = {}",
            p.omega_rad_s / w1
        );
        assert_eq!(p.stable, Some(true));
    }
    let checked: Vec<_> = curve
        .points
        .iter()
        .filter_map(|p| p.time_check.as_ref())
        .collect();
    assert!(!checked.is_empty() && checked.iter().all(|c| c.stable));
    // exactly at the rational ratio ω = Ω the divisor of (1, −1) vanishes, and the point is
    // still well conditioned (the stiffness carries that harmonic)
    let at = torus_study(
        &s,
        &TorusStudy::points(
            TorusOptions {
                stability: false,
                ..opts.clone()
            },
            &[0.5],
        ),
        &mut Quiet,
    )
    .unwrap();
    let p = &at.points[0];
    assert!(p.min_divisor_bar < 1e-12, "{}", p.min_divisor_bar);
    assert_eq!(p.quality, Quality::Ok);
    // and it lies on the continued curve: compare with the neighbours' interpolation
    let k = bars.iter().position(|b| *b > 0.5).unwrap();
    let (a, b) = (&curve.points[k - 1], &curve.points[k]);
    let f = (0.5 * w1 - a.omega_rad_s) / (b.omega_rad_s - a.omega_rad_s);
    for i in 0..5 {
        let interp = a.p2p_m[i] + f * (b.p2p_m[i] - a.p2p_m[i]);
        assert!(
            (p.p2p_m[i] - interp).abs() < 1e-2 * interp,
            "coordinate {i}"
        );
    }
}

#[test]
fn the_torus_study_names_a_bad_option_and_a_stop_keeps_the_points_done() {
    let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    let quick = TorusOptions {
        stability: false,
        ..TorusOptions::default()
    };
    let field = |study: TorusStudy| match torus_study(&s, &study, &mut Quiet) {
        Err(rotordyn::analysis::torus::TorusError::InvalidOption(e)) => e.field,
        other => panic!("expected an invalid option, got {other:?}"),
    };
    assert_eq!(field(TorusStudy::points(quick.clone(), &[])), "omega_bars");
    assert_eq!(
        field(TorusStudy::points(quick.clone(), &[0.4, -1.0])),
        "omega_bars"
    );
    let coarse = TorusOptions {
        oversampling: 2,
        ..quick.clone()
    };
    assert_eq!(
        field(TorusStudy::points(coarse.clone(), &[0.4])),
        "oversampling"
    );
    assert_eq!(field(TorusStudy::continuation(coarse)), "oversampling");
    let backwards = TorusOptions {
        from_bar: 0.8,
        to_bar: 0.4,
        ..quick.clone()
    };
    assert_eq!(field(TorusStudy::continuation(backwards)), "from_bar");
    // a stop after the second of four points: those two, in order, and the stop said
    let mut seen = 0;
    let mut stop_at_two = |_: &rotordyn::analysis::torus::TorusPoint,
                           p: rotordyn::analysis::observe::Progress<'_>| {
        seen += 1;
        assert_eq!(p.total, Some(4));
        if p.done == 2 {
            rotordyn::analysis::observe::Flow::Stop
        } else {
            rotordyn::analysis::observe::Flow::Continue
        }
    };
    let list = [0.3, 0.35, 0.4, 0.45];
    let curve = torus_study(
        &s,
        &TorusStudy::points(quick.clone(), &list),
        &mut stop_at_two,
    )
    .unwrap();
    assert_eq!(seen, 2);
    assert_eq!(curve.points.len(), 2);
    assert_eq!(
        curve.stop,
        rotordyn::numerics::continuation::StopReason::ObserverStopped
    );
    let full = torus_study(&s, &TorusStudy::points(quick, &list), &mut Quiet).unwrap();
    assert_eq!(full.points[..2], curve.points[..]);
}

#[test]
fn a_continuation_reports_every_point_as_found_and_stops_within_a_step() {
    use rotordyn::analysis::observe::{Flow, Progress};
    use rotordyn::analysis::torus::{StabilitySource, TorusPoint, STABILITY_STAGE};
    use rotordyn::numerics::continuation::StopReason;
    let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    // stability at every point: seven evaluations, on two threads or more
    let opts = TorusOptions {
        from_bar: 0.3,
        to_bar: 0.6,
        stability_stride: 1,
        threads: TorusOptions::default().threads.max(2),
        ..TorusOptions::default()
    };
    // the whole range: every point once at stage `torus`, then every evaluated one again
    let mut found = Vec::new();
    let mut evaluated = 0;
    let mut watch = |p: &TorusPoint, pr: Progress<'_>| {
        if pr.stage == STABILITY_STAGE {
            assert!(p.stable.is_some() || p.time_check.is_some(), "{p:?}");
            evaluated += 1;
        } else {
            assert_eq!(pr.stage, "torus");
            assert_eq!(p.index, found.len());
            found.push(p.omega_rad_s);
        }
        Flow::Continue
    };
    let full = torus_study(&s, &TorusStudy::continuation(opts.clone()), &mut watch).unwrap();
    assert_eq!(full.stop, StopReason::ReachedEnd);
    assert!(full.points.len() > 4, "{} points", full.points.len());
    let lyapunov = full
        .points
        .iter()
        .filter(|p| p.stability_source == Some(StabilitySource::Lyapunov))
        .count();
    let checked = full
        .points
        .iter()
        .filter(|p| p.time_check.is_some())
        .count();
    assert_eq!(found.len(), full.points.len());
    assert_eq!(evaluated, lyapunov + checked);
    // a stop at the third point ends the continuation there (not at the end of its segment);
    // those three points are the full run's, stability included
    let mut seen = 0;
    let mut three = |_: &TorusPoint, pr: Progress<'_>| {
        seen += 1;
        if pr.stage == "torus" && pr.done == 3 {
            Flow::Stop
        } else {
            Flow::Continue
        }
    };
    let part = torus_study(&s, &TorusStudy::continuation(opts.clone()), &mut three).unwrap();
    assert_eq!(part.stop, StopReason::ObserverStopped);
    assert_eq!(part.points.len(), 3);
    assert_eq!(part.points[..2], full.points[..2]);
    assert_eq!(part.points[2].omega_rad_s, full.points[2].omega_rad_s);
    assert_eq!(part.points[2].p2p_m, full.points[2].p2p_m);
    // a stop at the first stability evaluation: no further point is evaluated
    let mut first = |_: &TorusPoint, pr: Progress<'_>| {
        if pr.stage == STABILITY_STAGE {
            Flow::Stop
        } else {
            Flow::Continue
        }
    };
    let cut = torus_study(&s, &TorusStudy::continuation(opts), &mut first).unwrap();
    assert_eq!(cut.stop, StopReason::ObserverStopped);
    assert_eq!(cut.points.len(), full.points.len());
    let evaluated = |c: &rotordyn::analysis::torus::TorusCurve| {
        c.points
            .iter()
            .filter(|p| p.stability_source == Some(StabilitySource::Lyapunov))
            .count()
    };
    // the workers finish the points they are on, and start no other
    assert!(
        evaluated(&cut) >= 1 && evaluated(&cut) < evaluated(&full),
        "{} of {} evaluated",
        evaluated(&cut),
        evaluated(&full)
    );
    assert!(cut.points.iter().all(|p| p.time_check.is_none()));
}

#[test]
fn the_exponents_at_the_default_tolerance_agree_with_a_far_tighter_integration() {
    use rotordyn::analysis::torus::TorusSolver;
    use rotordyn::numerics::qphbm::lyapunov::LyapunovOptions;
    // a smooth point, and the point of 2.0 … 2.1 with the most content in the outer harmonics
    // (contact loss: the stiffness along the torus has kinks, the hardest integration)
    let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    let quick = TorusOptions {
        stability: false,
        ..TorusOptions::default()
    };
    let smooth = torus_study(&s, &TorusStudy::points(quick.clone(), &[0.9]), &mut Quiet).unwrap();
    let band = TorusOptions {
        from_bar: 2.0,
        to_bar: 2.1,
        ..quick.clone()
    };
    let rough = torus_study(&s, &TorusStudy::continuation(band), &mut Quiet).unwrap();
    let hardest = rough
        .points
        .iter()
        .max_by(|a, b| a.harmonic_share.total_cmp(&b.harmonic_share))
        .unwrap();
    let tight = TorusOptions {
        lyapunov: LyapunovOptions {
            rtol: 1e-9,
            atol: 1e-11,
            ..LyapunovOptions::default()
        },
        ..quick.clone()
    };
    let mut default = TorusSolver::new(&s, &quick).unwrap();
    let mut reference = TorusSolver::new(&s, &tight).unwrap();
    for p in [&smooth.points[0], hardest] {
        let (a, b) = (default.lyapunov(p).unwrap(), reference.lyapunov(p).unwrap());
        assert_eq!(a.strobes, b.strobes);
        assert!(
            (a.max - b.max).abs() < 0.1 + 1e-3 * b.max.abs(),
            "ω̄ = {}: {} vs {} (1/s)",
            p.omega_rad_s / s.omega1(),
            a.max,
            b.max
        );
        assert_eq!(a.stable, b.stable);
        assert!(a.rhs_evaluations < b.rhs_evaluations);
    }
}
