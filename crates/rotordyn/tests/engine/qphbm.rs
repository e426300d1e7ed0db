//! Quasi-periodic harmonic balance on reference problems: the 2-D transform against the
//! periodic HBM, linear superposition of exact FRFs, a two-tone Duffing against long time
//! integration, convergence with the harmonic set, the analytic Jacobian against finite
//! differences, and the torus stability (Lyapunov exponents, time check, folds).

use std::f64::consts::PI;

use rotordyn::numerics::continuation::{trace, ContinuationOptions, ObserverControl};
use rotordyn::numerics::hbm::HarmonicBalance;
use rotordyn::numerics::integrate::{Control, Dop853, Dop853Options, FirstOrderForm};
use rotordyn::numerics::qphbm::envelope::{envelope, state_at};
use rotordyn::numerics::qphbm::lattice::{cos_index, sin_index};
use rotordyn::numerics::qphbm::lyapunov::{torus_lyapunov, torus_time_check, LyapunovOptions};
use rotordyn::numerics::qphbm::reference::{QpDuffing, QpLinear};
use rotordyn::numerics::qphbm::{QuasiPeriodicBalance, QuasiPeriodicallyForced, Truncation};
use rotordyn::numerics::reference::Duffing;

const GOLDEN: f64 = 1.618_033_988_749_895;

/// The solution at `w2`: Newton from the linearised response, or else continued from
/// `w2 / 4` (where the response is nearly linear).
fn solve<S: QuasiPeriodicallyForced + Clone>(
    qb: &mut QuasiPeriodicBalance<S>,
    w2: f64,
) -> Vec<f64> {
    let mut x = qb.linearized_guess(w2).unwrap();
    if qb.solve(&mut x, w2, 1e-12, 40).is_ok() {
        return x;
    }
    let copts = ContinuationOptions {
        lambda_min: 0.25 * w2,
        lambda_max: w2,
        ds_max: 0.05,
        newton_tol: 1e-12,
        ..Default::default()
    };
    let x0 = qb.linearized_guess(0.25 * w2).unwrap();
    let branch = trace(qb, &x0, &copts, |_, _| ObserverControl::Continue).unwrap();
    let last = branch.points.last().unwrap();
    assert!(last.at_end && (last.lambda - w2).abs() < 1e-12);
    last.x.clone()
}

#[test]
fn one_excitation_switched_off_gives_the_periodic_hbm_result() {
    // Duffing forced at Ω₂ only: the (0, k₂) harmonics are the periodic HBM's, the rest vanish
    let (mu, d, k, g, p) = (1.0, 0.08, 1.0, 0.6, 0.25);
    let w2 = 1.2;
    let mut qb = QuasiPeriodicBalance::new(
        QpDuffing::new(mu, d, k, g, [0.0, p]),
        Truncation::Box { h1: 2, h2: 9 },
        3,
        0.77,
    );
    let x = solve(&mut qb, w2);
    let mut hb = HarmonicBalance::new(Duffing::new(mu, d, k, g, p), 9, 3);
    let mut xp = hb.linearized_guess(w2).unwrap();
    hb.solve(&mut xp, w2, 1e-12, 40).unwrap();
    let set = qb.set().clone();
    let mut compared = 0;
    for (j, kk) in set.harmonics().iter().enumerate() {
        let (c, s) = (x[cos_index(j)], x[sin_index(j)]);
        if kk[0] == 0 {
            let h = kk[1] as usize;
            let (pc, ps) = (xp[2 * h - 1], xp[2 * h]);
            assert!(
                (c - pc).abs() < 1e-10 && (s - ps).abs() < 1e-10,
                "harmonic {kk:?}: ({c}, {s}) vs periodic ({pc}, {ps})"
            );
            compared += 1;
        } else {
            assert!(
                c.abs() < 1e-12 && s.abs() < 1e-12,
                "harmonic {kk:?} should vanish"
            );
        }
    }
    assert_eq!(compared, 9);
    assert!((x[0] - xp[0]).abs() < 1e-12);
}

#[test]
fn a_linear_system_gives_the_superposition_of_the_two_exact_frfs() {
    let sys = QpLinear::example();
    let (w1, w2) = (0.9, 0.9 * GOLDEN);
    for t in [
        Truncation::Diamond { h: 3 },
        Truncation::Box { h1: 2, h2: 3 },
    ] {
        let mut qb = QuasiPeriodicBalance::new(sys.clone(), t, 3, w1);
        let x = solve(&mut qb, w2);
        let (c1, s1) = sys.exact_response(w1, false);
        let (c2, s2) = sys.exact_response(w2, true);
        let set = qb.set().clone();
        for (j, kk) in set.harmonics().iter().enumerate() {
            for i in 0..2 {
                let (c, s) = (x[cos_index(j) * 2 + i], x[sin_index(j) * 2 + i]);
                let (ec, es) = match kk {
                    [1, 0] => (c1[i], s1[i]),
                    [0, 1] => (c2[i], s2[i]),
                    _ => (0.0, 0.0),
                };
                assert!(
                    (c - ec).abs() < 1e-12 && (s - es).abs() < 1e-12,
                    "{t}: harmonic {kk:?} coordinate {i}: ({c}, {s}) vs exact ({ec}, {es})"
                );
            }
        }
    }
}

#[test]
fn the_analytic_jacobian_matches_finite_differences() {
    let mut qb = QuasiPeriodicBalance::new(
        QpDuffing::new(1.0, 0.1, 1.0, 0.8, [0.3, 0.2]),
        Truncation::Diamond { h: 4 },
        3,
        0.7,
    );
    let w2 = 1.3;
    let x = solve(&mut qb, w2);
    // a point off the solution, so that every harmonic is excited
    let x: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.05 * ((i as f64 * 1.7).sin()))
        .collect();
    let m = x.len();
    let (mut r, mut jx, mut jw) = (vec![0.0; m], vec![0.0; m * m], vec![0.0; m]);
    qb.residual_and_jacobian(&x, w2, &mut r, &mut jx, &mut jw);
    let h = 1e-6;
    let (mut rp, mut rm) = (vec![0.0; m], vec![0.0; m]);
    for c in 0..m {
        let mut xp = x.clone();
        xp[c] += h;
        let mut xm = x.clone();
        xm[c] -= h;
        qb.residual(&xp, w2, &mut rp);
        qb.residual(&xm, w2, &mut rm);
        for rr in 0..m {
            let fd = (rp[rr] - rm[rr]) / (2.0 * h);
            assert!(
                (fd - jx[rr * m + c]).abs() < 1e-7,
                "J[{rr}][{c}] = {} vs {fd}",
                jx[rr * m + c]
            );
        }
    }
    qb.residual(&x, w2 + h, &mut rp);
    qb.residual(&x, w2 - h, &mut rm);
    for rr in 0..m {
        let fd = (rp[rr] - rm[rr]) / (2.0 * h);
        assert!(
            (fd - jw[rr]).abs() < 1e-7,
            "dR/dΩ₂[{rr}] = {} vs {fd}",
            jw[rr]
        );
    }
}

/// Long DOP853 integration of the two-tone Duffing from rest: the state at `t_end` and the
/// extremes of q over `[t_record, t_end]`.
fn duffing_time_domain(
    sys: QpDuffing,
    w: [f64; 2],
    t_record: f64,
    t_end: f64,
) -> (Vec<f64>, f64, f64) {
    let mut s = sys;
    s.set_frequencies(w);
    let mut form = FirstOrderForm::new(s);
    let mut y = vec![0.0, 0.0];
    let mut solver = Dop853::new(
        2,
        Dop853Options {
            rtol: 1e-11,
            atol: 1e-13,
            ..Default::default()
        },
    );
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    solver
        .integrate(&mut form, 0.0, &mut y, t_end, |step| {
            if step.t() > t_record {
                // dense output at 16 points per step
                for j in 0..16 {
                    let t = step.t_old() + (step.t() - step.t_old()) * j as f64 / 16.0;
                    if t >= t_record {
                        let q = step.eval_component(0, t);
                        lo = lo.min(q);
                        hi = hi.max(q);
                    }
                }
            }
            Control::Continue
        })
        .unwrap();
    (y, lo, hi)
}

#[test]
fn two_tone_duffing_matches_long_time_integration() {
    // moderately nonlinear, irrational ratio; decay rate d/2μ = 0.05: transient 600 ≈ 30 τ
    let sys = QpDuffing::new(1.0, 0.1, 1.0, 0.5, [0.3, 0.25]);
    let w = [0.45, 0.45 * GOLDEN];
    let mut qb = QuasiPeriodicBalance::new(sys, Truncation::Diamond { h: 15 }, 3, w[0]);
    let x = solve(&mut qb, w[1]);
    let t_end = 3000.0;
    let (y, lo, hi) = duffing_time_domain(sys, w, 600.0, t_end);
    // pointwise: the trajectory is the line θ = (Ω₁t, Ω₂t) on the torus
    let torus = state_at(qb.set(), 1, &x, w, 0.0, t_end);
    assert!(
        (y[0] - torus[0]).abs() < 1e-6,
        "q: {} vs torus {}",
        y[0],
        torus[0]
    );
    assert!(
        (y[1] - torus[1]).abs() < 2e-6,
        "q̇: {} vs torus {}",
        y[1],
        torus[1]
    );
    // envelope: the record approaches the torus extremes from inside
    let env = envelope(qb.set(), 1, &x, 1e-4);
    let p2p = env.peak_to_peak()[0];
    let p2p_t = hi - lo;
    assert!(
        p2p_t <= p2p + 1e-6,
        "record p2p {p2p_t} exceeds the torus envelope {p2p}"
    );
    assert!(
        (p2p - p2p_t).abs() < 5e-3 * p2p,
        "envelope {p2p} vs record {p2p_t}"
    );
    assert!(env.error_bound[0] < 1e-4 * p2p);
}

#[test]
fn the_envelope_converges_with_the_harmonic_set() {
    // two-tone Duffing (p2p ≈ 1.4, with near-resonant combination tones such as −Ω₁ + 2Ω₂):
    // successive differences of p2p fall geometrically
    let sys = QpDuffing::new(1.0, 0.1, 1.0, 0.5, [0.3, 0.25]);
    let w = [0.45, 0.45 * GOLDEN];
    let p2p: Vec<f64> = [5usize, 7, 9, 11, 13, 15]
        .iter()
        .map(|&h| {
            let mut qb = QuasiPeriodicBalance::new(sys, Truncation::Diamond { h }, 3, w[0]);
            let x = solve(&mut qb, w[1]);
            envelope(qb.set(), 1, &x, 1e-6).peak_to_peak()[0]
        })
        .collect();
    let diffs: Vec<f64> = p2p.windows(2).map(|v| (v[1] - v[0]).abs()).collect();
    for d in diffs.windows(2) {
        assert!(
            d[1] < 0.5 * d[0],
            "no convergence: p2p {p2p:?}, differences {diffs:?}"
        );
    }
    assert!(diffs[diffs.len() - 1] < 2e-6 * p2p[5], "{p2p:?}");
}

#[test]
fn lyapunov_exponents_of_a_linear_oscillator_are_the_damping_rate() {
    // μ q̈ + d q̇ + κ q: both exponents are −d/(2μ) (underdamped)
    let (mu, d) = (2.0, 0.3);
    let mut qb = QuasiPeriodicBalance::new(
        QpDuffing::new(mu, d, 3.0, 0.0, [0.2, 0.1]),
        Truncation::Diamond { h: 2 },
        3,
        1.1,
    );
    let x = solve(&mut qb, 1.1 * GOLDEN);
    let opts = LyapunovOptions {
        strobes: 60,
        confidence: f64::INFINITY,
        ..Default::default()
    };
    let sp = torus_lyapunov(&mut qb, &x, 1.1 * GOLDEN, &opts).unwrap();
    let want = -d / (2.0 * mu);
    // the sum of the exponents is the trace −d/μ exactly (Liouville)
    let sum: f64 = sp.exponents.iter().sum();
    assert!((sum + d / mu).abs() < 1e-6, "sum {sum}");
    for e in &sp.exponents {
        assert!(
            (e - want).abs() < 0.03 * want.abs() + 2.0 / (60.0 * 2.0 * PI / 1.1),
            "{e} vs {want}"
        );
    }
    assert!(sp.stable);
}

#[test]
fn the_middle_branch_of_a_hardening_resonance_is_unstable_and_time_integration_agrees() {
    // Duffing near its primary resonance at Ω₂ with a weak second tone: the classic S-curve;
    // continued through both folds, the branch between them is unstable
    let sys = QpDuffing::new(1.0, 0.05, 1.0, 1.0, [0.02, 0.1]);
    let w1 = 0.5 * GOLDEN;
    let mut qb = QuasiPeriodicBalance::new(sys, Truncation::Diamond { h: 5 }, 3, w1);
    let copts = ContinuationOptions {
        lambda_min: 0.8,
        lambda_max: 1.8,
        ds_initial: 0.01,
        ds_max: 0.05,
        max_points: 2000,
        ..Default::default()
    };
    let x0 = qb.linearized_guess(0.8).unwrap();
    let branch = trace(&mut qb, &x0, &copts, |_, _| ObserverControl::Continue).unwrap();
    let folds: Vec<usize> = branch
        .points
        .iter()
        .enumerate()
        .filter(|(_, p)| p.fold.is_some())
        .map(|(i, _)| i)
        .collect();
    assert_eq!(folds.len(), 2, "expected two folds");
    let opts = LyapunovOptions {
        strobes: 40,
        ..Default::default()
    };
    let pick = [
        folds[0] / 2,
        (folds[0] + folds[1]) / 2,
        (folds[1] + branch.points.len()) / 2,
    ];
    let mut verdicts = Vec::new();
    for &i in &pick {
        let p = &branch.points[i];
        let sp = torus_lyapunov(&mut qb, &p.x, p.lambda, &opts).unwrap();
        let tc = torus_time_check(&mut qb, &p.x, p.lambda, &opts).unwrap();
        assert_eq!(
            sp.stable, tc.stable,
            "point {i} at Ω₂ = {}: Lyapunov {} vs time {}",
            p.lambda, sp.max, tc.rate
        );
        verdicts.push(sp.stable);
    }
    assert_eq!(verdicts, vec![true, false, true]);
}
