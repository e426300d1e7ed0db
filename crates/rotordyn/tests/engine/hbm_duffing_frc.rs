//! Duffing primary resonance: single-term analytic FRC at H = 1, convergence in H.

use crate::support;

use rotordyn::numerics::hbm::aft::{cos_index, sin_index};
use rotordyn::numerics::hbm::harmonic_balance::HarmonicBalance;

#[test]
fn h1_branch_solves_the_single_term_frc() {
    let (hb, branch) = support::duffing_branch(1);
    let duff = support::duffing();
    let mut worst: f64 = 0.0;
    let mut middle = 0;
    for p in &branch.points {
        let a = hb.first_harmonic_amplitude(&p.x, 0);
        let roots = duff.single_term_amplitudes(p.lambda);
        let nearest = roots
            .iter()
            .map(|r| (r - a).abs() / r)
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(nearest);
        if roots.len() == 3 && (a - roots[1]).abs() < 1e-6 * roots[1] {
            middle += 1;
        }
    }
    assert!(
        worst < 1e-9,
        "relative deviation from the analytic FRC: {worst:e}"
    );
    assert!(
        middle >= 5,
        "too few points on the unstable middle branch: {middle}"
    );
    println!(
        "H=1 branch: {} points, {middle} on the middle branch, worst relative a1 error {worst:e}",
        branch.points.len()
    );
}

#[test]
fn h1_fixed_frequency_solutions_on_all_three_branches() {
    let duff = support::duffing();
    let mut hb = HarmonicBalance::new(duff, 1, 2);
    let mut checked = 0;
    // Ω = 1.265 is within 0.005 of the upper fold, 1.117 near the lower fold.
    for omega in [0.7, 1.117, 1.15, 1.2, 1.265, 1.5] {
        for a in duff.single_term_amplitudes(omega) {
            // Guess: the analytic amplitude with the phase of the linear response, off by 2 %.
            let phase = (0.05 * omega).atan2(1.0 - omega * omega + 0.075 * a * a);
            let mut x = vec![0.0, 1.02 * a * phase.cos(), 1.02 * a * phase.sin()];
            hb.solve(&mut x, omega, 1e-12, 30).unwrap();
            let got = hb.first_harmonic_amplitude(&x, 0);
            assert!(
                (got - a).abs() < 1e-9 * a,
                "Ω={omega}: a = {got} vs analytic {a}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 12, "{checked}");
}

#[test]
fn first_harmonic_converges_with_h() {
    let (hb5, branch) = support::duffing_branch(5);
    let mut hb9 = HarmonicBalance::new(support::duffing(), 9, 2);
    let folds: Vec<f64> = branch.folds().map(|f| f.lambda).collect();
    assert_eq!(folds.len(), 2);
    let mut worst: f64 = 0.0;
    let mut compared = 0;
    for p in branch.points.iter().step_by(7) {
        if folds.iter().any(|f| (f - p.lambda).abs() < 2e-3) {
            continue;
        }
        // Pad the H = 5 solution with zeros for harmonics 6..9 and re-solve at fixed Ω.
        let mut x = vec![0.0; hb9.unknowns()];
        x[..p.x.len()].copy_from_slice(&p.x);
        hb9.solve(&mut x, p.lambda, 1e-11, 20).unwrap();
        let (a5, a9) = (
            hb5.first_harmonic_amplitude(&p.x, 0),
            hb9.first_harmonic_amplitude(&x, 0),
        );
        worst = worst.max((a5 - a9).abs() / a9);
        compared += 1;
        // Higher harmonics decay: the 9th is negligible, the share of the top ones small.
        assert!(hb9.harmonic_share(&x, 4) < 1e-2);
        assert!(x[cos_index(9)].hypot(x[sin_index(9)]) < 1e-6);
    }
    assert!(compared > 10);
    assert!(
        worst < 1e-3,
        "a1 changes by {worst:e} between H = 5 and H = 9"
    );
    println!("H=5 vs H=9: {compared} points, worst relative a1 change {worst:e}");
}
