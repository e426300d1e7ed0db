//! The hysteretic Duffing branch is traced through both folds without jumping.

use crate::support;

use rotordyn::numerics::stability::bifurcation::{detect, Bifurcation};
use rotordyn::numerics::stability::hill::{hill_stability, HillOptions};

#[test]
fn two_folds_traced_and_located_at_the_analytic_frequencies() {
    let (mut hb, branch) = support::duffing_branch(1);
    assert_eq!(
        branch.stop,
        rotordyn::numerics::continuation::StopReason::ReachedEnd
    );
    let lambdas: Vec<f64> = branch.points.iter().map(|p| p.lambda).collect();
    assert_eq!(lambdas[0], 0.5);
    assert_eq!(*lambdas.last().unwrap(), 1.6);
    // λ goes up, turns back, turns forward again: exactly two reversals.
    let signs: Vec<f64> = lambdas.windows(2).map(|w| (w[1] - w[0]).signum()).collect();
    let reversals = signs.windows(2).filter(|s| s[0] != s[1]).count();
    assert_eq!(reversals, 2, "λ direction changes: {reversals}");
    // Analytic folds of the single-term FRC (exact for H = 1).
    let analytic = support::duffing().single_term_folds(0.5, 1.6, 1100);
    assert_eq!(analytic.len(), 2);
    let located: Vec<f64> = branch.folds().map(|f| f.lambda).collect();
    assert_eq!(located.len(), 2);
    assert!(branch.folds().all(|f| f.located));
    // Upper fold first (reached going up), then the lower one.
    let (upper, lower) = (analytic[1], analytic[0]);
    let e1 = (located[0] - upper).abs();
    let e2 = (located[1] - lower).abs();
    assert!(
        e1 < 1e-7 && e2 < 1e-7,
        "folds {located:?} vs analytic {analytic:?}"
    );
    println!(
        "folds: upper {:.10} (analytic {upper:.10}, Δ {e1:.1e}), lower {:.10} (analytic {lower:.10}, Δ {e2:.1e})",
        located[0], located[1]
    );
    // No jumping: consecutive points are close in the scaled variables, and within the
    // hysteresis interval the branch visits upper → middle → lower, never back.
    let duff = support::duffing();
    let mut last_branch = 2usize;
    for p in &branch.points {
        let a = hb.first_harmonic_amplitude(&p.x, 0);
        let roots = duff.single_term_amplitudes(p.lambda);
        if roots.len() == 3 {
            let idx = (0..3)
                .min_by(|&i, &j| (roots[i] - a).abs().total_cmp(&(roots[j] - a).abs()))
                .unwrap();
            assert!(
                idx <= last_branch,
                "jumped back from branch {last_branch} to {idx}"
            );
            last_branch = idx;
        }
        assert!(p.step <= 0.05 + 1e-12);
    }
    assert_eq!(last_branch, 0);
    // Stability changes exactly at the folds, classified as folds.
    let spectra: Vec<_> = branch
        .points
        .iter()
        .map(|p| hill_stability(&mut hb, &p.x, p.lambda, &HillOptions::default()).unwrap())
        .collect();
    let events = detect(&branch.points, &spectra);
    assert_eq!(events.len(), 2, "{events:?}");
    assert!(events.iter().all(|(_, b)| *b == Bifurcation::Fold));
    for (i, _) in &events {
        assert_ne!(spectra[*i - 1].stable, spectra[*i].stable);
    }
}
