//! Bifurcations of a parametrically and directly forced 2-dof system: folds, period
//! doubling and Neimark–Sacker, classified from Hill's multipliers and confirmed with the
//! monodromy matrix.

use rotordyn::numerics::continuation::{trace, ContinuationOptions, ObserverControl};
use rotordyn::numerics::hbm::harmonic_balance::HarmonicBalance;
use rotordyn::numerics::reference::TwoDofNonlinear;
use rotordyn::numerics::stability::bifurcation::{detect, Bifurcation};
use rotordyn::numerics::stability::hill::{hill_stability, HillOptions};
use rotordyn::numerics::stability::monodromy::{monodromy, MonodromyOptions};

#[test]
fn bifurcations_along_the_two_dof_branch() {
    let mut hb = HarmonicBalance::new(TwoDofNonlinear::example(), 12, 2);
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
    let spectra: Vec<_> = branch
        .points
        .iter()
        .map(|p| hill_stability(&mut hb, &p.x, p.lambda, &HillOptions::default()).unwrap())
        .collect();
    let events = detect(&branch.points, &spectra);
    let count = |b: Bifurcation| events.iter().filter(|(_, e)| *e == b).count();
    assert_eq!(count(Bifurcation::Fold), branch.folds().count());
    assert!(count(Bifurcation::Fold) >= 2);
    assert!(count(Bifurcation::PeriodDoubling) >= 1, "{events:?}");
    assert!(count(Bifurcation::NeimarkSacker) >= 1, "{events:?}");
    for &(i, kind) in &events {
        let (a, b) = (&branch.points[i - 1], &branch.points[i]);
        println!("{kind:?} between Ω = {:.5} and {:.5}", a.lambda, b.lambda);
        if kind == Bifurcation::Fold {
            continue;
        }
        // On the unstable side, the monodromy matrix has the crossing multiplier of the
        // announced type outside the unit circle.
        let p = if spectra[i].unstable_count > spectra[i - 1].unstable_count {
            b
        } else {
            a
        };
        let y0 = hb.initial_state(&p.x, p.lambda);
        let mut sys = *hb.system();
        let mono = monodromy(&mut sys, p.lambda, 1, &y0, &MonodromyOptions::default()).unwrap();
        let outside: Vec<_> = mono
            .spectrum
            .multipliers
            .iter()
            .filter(|m| m.norm() > 1.0)
            .collect();
        let ok = match kind {
            Bifurcation::PeriodDoubling => outside.iter().any(|m| m.re < 0.0 && m.im.abs() < 1e-6),
            Bifurcation::NeimarkSacker => outside.iter().any(|m| m.im.abs() > 1e-3),
            _ => outside.iter().any(|m| m.re > 0.0 && m.im.abs() < 1e-6),
        };
        assert!(
            ok,
            "{kind:?} at Ω = {}: monodromy multipliers {:?}",
            p.lambda, mono.spectrum.multipliers
        );
    }
}
