//! Hill's method against Floquet multipliers of the monodromy matrix.

use crate::support;

use faer::c64;
use rotordyn::numerics::continuation::{trace, ContinuationOptions, ObserverControl};
use rotordyn::numerics::hbm::harmonic_balance::HarmonicBalance;
use rotordyn::numerics::reference::{Duffing, TwoDofNonlinear};
use rotordyn::numerics::stability::floquet::multiplier_distance;
use rotordyn::numerics::stability::hill::{hill_stability, HillOptions, SelectionRule};
use rotordyn::numerics::stability::monodromy::{monodromy, MonodromyOptions};

#[test]
fn linear_oscillator_exponents_are_exact() {
    // γ = 0: exponents −ζω0 ± iω_d (mod iΩ) for any forcing frequency.
    let (m, d, k): (f64, f64, f64) = (2.0, 0.3, 5.0);
    let w0 = (k / m).sqrt();
    let zeta = d / (2.0 * (k * m).sqrt());
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let exact = [c64::new(-zeta * w0, wd), c64::new(-zeta * w0, -wd)];
    for rule in [
        SelectionRule::CentralHarmonics,
        SelectionRule::SmallestImaginary,
    ] {
        for omega in [0.3, 1.0, 2.9] {
            let mut hb = HarmonicBalance::new(Duffing::new(m, d, k, 0.0, 1.0), 5, 2);
            let mut x = vec![0.0; hb.unknowns()];
            hb.solve(&mut x, omega, 1e-12, 5).unwrap();
            let opts = HillOptions {
                rule,
                ..Default::default()
            };
            let s = hill_stability(&mut hb, &x, omega, &opts).unwrap();
            assert!(s.stable);
            let t = hb.period(omega);
            let mu_exact =
                rotordyn::numerics::stability::floquet::exponents_to_multipliers(&exact, t);
            let dist = multiplier_distance(&s.multipliers, &mu_exact);
            assert!(dist < 1e-10, "{rule:?} Ω={omega}: {dist:e}");
            if rule == SelectionRule::CentralHarmonics {
                // The centroid rule picks the unshifted representatives ±iω_d.
                for e in &s.exponents {
                    assert!((e.re + zeta * w0).abs() < 1e-10 && (e.im.abs() - wd).abs() < 1e-10);
                }
            }
        }
    }
}

#[test]
fn hill_agrees_with_monodromy_on_the_duffing_branch() {
    let (mut hb, branch) = support::duffing_branch(7);
    let folds: Vec<f64> = branch.folds().map(|f| f.lambda).collect();
    let mut worst: [f64; 2] = [0.0; 2];
    let (mut n_stable, mut n_unstable) = (0, 0);
    for p in branch.points.iter().step_by(6) {
        if folds.iter().any(|f| (f - p.lambda).abs() < 5e-3) {
            continue;
        }
        let y0 = hb.initial_state(&p.x, p.lambda);
        let mut sys: Duffing = *hb.system();
        let mono = monodromy(&mut sys, p.lambda, 1, &y0, &MonodromyOptions::default()).unwrap();
        for (r, rule) in [
            SelectionRule::CentralHarmonics,
            SelectionRule::SmallestImaginary,
        ]
        .into_iter()
        .enumerate()
        {
            let opts = HillOptions {
                rule,
                ..Default::default()
            };
            let hill = hill_stability(&mut hb, &p.x, p.lambda, &opts).unwrap();
            assert_eq!(
                hill.stable, mono.spectrum.stable,
                "verdict differs at Ω = {}",
                p.lambda
            );
            let dist = multiplier_distance(&hill.multipliers, &mono.spectrum.multipliers);
            assert!(
                dist < 1e-3,
                "{rule:?} Ω = {}: |μ_hill − μ_mono| = {dist:e}",
                p.lambda
            );
            worst[r] = worst[r].max(dist);
        }
        // Liouville: the product of the multipliers is exp(−(d/μ) T).
        let prod = mono
            .spectrum
            .multipliers
            .iter()
            .fold(c64::new(1.0, 0.0), |a, b| a * b);
        let t = hb.period(p.lambda);
        assert!((prod.re - (-0.05 * t).exp()).abs() < 1e-8 && prod.im.abs() < 1e-8);
        if mono.spectrum.stable {
            n_stable += 1;
        } else {
            n_unstable += 1;
        }
    }
    assert!(
        n_stable >= 10 && n_unstable >= 3,
        "{n_stable} stable, {n_unstable} unstable"
    );
    println!(
        "Hill vs monodromy (Duffing, H=7): {n_stable} stable + {n_unstable} unstable points, worst |Δμ| central-harmonics {:e}, smallest-|Im| {:e}",
        worst[0], worst[1]
    );
}

#[test]
fn hill_agrees_with_monodromy_for_a_parametric_two_dof_system() {
    let mut hb = HarmonicBalance::new(TwoDofNonlinear::example(), 16, 2);
    let opts = ContinuationOptions {
        lambda_min: 0.3,
        lambda_max: 2.5,
        ds_max: 0.05,
        ..Default::default()
    };
    let x0 = hb.linearized_guess(opts.lambda_min).unwrap();
    let branch = trace(&mut hb, &x0, &opts, |_, _| ObserverControl::Continue).unwrap();
    assert_eq!(
        branch.stop,
        rotordyn::numerics::continuation::StopReason::ReachedEnd
    );
    let (mut worst, mut worst_im): (f64, f64) = (0.0, 0.0);
    let (mut n_stable, mut n_unstable) = (0, 0);
    for p in branch.points.iter().step_by(5) {
        let hill = hill_stability(&mut hb, &p.x, p.lambda, &HillOptions::default()).unwrap();
        // Skip points within 1e-3 of a stability boundary, where the verdict is ill-posed.
        if hill.max_real.abs() < 1e-3 {
            continue;
        }
        let y0 = hb.initial_state(&p.x, p.lambda);
        let mut sys = *hb.system();
        let mono = monodromy(&mut sys, p.lambda, 1, &y0, &MonodromyOptions::default()).unwrap();
        assert_eq!(hill.stable, mono.spectrum.stable, "Ω = {}", p.lambda);
        assert_eq!(hill.multipliers.len(), 4);
        let dist = multiplier_distance(&hill.multipliers, &mono.spectrum.multipliers);
        assert!(dist < 1e-3, "Ω = {}: {dist:e}", p.lambda);
        worst = worst.max(dist);
        let opts = HillOptions {
            rule: SelectionRule::SmallestImaginary,
            ..Default::default()
        };
        let hill_im = hill_stability(&mut hb, &p.x, p.lambda, &opts).unwrap();
        assert_eq!(hill_im.stable, mono.spectrum.stable, "Ω = {}", p.lambda);
        worst_im = worst_im.max(multiplier_distance(
            &hill_im.multipliers,
            &mono.spectrum.multipliers,
        ));
        if hill.stable {
            n_stable += 1;
        } else {
            n_unstable += 1;
        }
    }
    assert!(
        n_stable >= 5 && n_unstable >= 5,
        "{n_stable} stable, {n_unstable} unstable"
    );
    println!(
        "Hill vs monodromy (2-dof parametric, H=16): {n_stable} stable + {n_unstable} unstable points, worst |Δμ| {worst:e}, smallest-|Im| rule {worst_im:e}"
    );
}
