//! Floquet multipliers from the Magnus monodromy along the harmonic-balance solution against
//! the DOP853 monodromy (an independent integration of the orbit and its variational
//! equations) and against Hill's method, on the reference problems and the rotor.

use crate::support;

use rotordyn::analysis::frc::{FrcSweep, RotorHbm};
use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
use rotordyn::numerics::continuation::{trace, ContinuationOptions, ObserverControl};
use rotordyn::numerics::hbm::harmonic_balance::HarmonicBalance;
use rotordyn::numerics::reference::TwoDofNonlinear;
use rotordyn::numerics::stability::floquet::multiplier_distance;
use rotordyn::numerics::stability::hbm_floquet::{hbm_floquet, HbmFloquetOptions};
use rotordyn::numerics::stability::hill::{hill_stability, HillOptions};
use rotordyn::numerics::stability::monodromy::{monodromy, MonodromyOptions};

/// Largest |Δμ| against DOP853 (Magnus, Hill) and the number of stable / unstable points
/// compared; verdicts must agree with both DOP853 and Hill away from the stability boundary.
fn compare<S>(hb: &mut HarmonicBalance<S>, points: &[(Vec<f64>, f64)]) -> (f64, f64, usize, usize)
where
    S: rotordyn::numerics::hbm::PeriodicallyForced + Clone,
{
    let (mut worst, mut worst_hill, mut ns, mut nu) = (0.0f64, 0.0f64, 0, 0);
    for (x, w) in points {
        let fast = hbm_floquet(hb, x, *w, &HbmFloquetOptions::default()).unwrap();
        let y0 = hb.initial_state(x, *w);
        let mut sys = hb.system().clone();
        let mono = monodromy(&mut sys, *w, 1, &y0, &MonodromyOptions::default()).unwrap();
        let hill = hill_stability(hb, x, *w, &HillOptions::default()).unwrap();
        let d = multiplier_distance(&fast.multipliers, &mono.spectrum.multipliers);
        worst = worst.max(d);
        worst_hill = worst_hill.max(multiplier_distance(
            &hill.multipliers,
            &mono.spectrum.multipliers,
        ));
        if std::env::var("DEBUG_FLOQUET").is_ok() {
            println!(
                "Ω {w:.3}: max Re λ Magnus {:.4} Hill {:.4} DOP853 {:.4}; |Δμ| {d:.2e}",
                fast.max_real, hill.max_real, mono.spectrum.max_real
            );
        }
        // away from the stability boundary (|μ| − 1 beyond the methods' spread)
        if mono.spectrum.max_real.abs() * hb.period(*w) > 5e-3 {
            assert_eq!(
                fast.stable, mono.spectrum.stable,
                "Ω = {w}: verdict vs DOP853"
            );
            assert_eq!(fast.stable, hill.stable, "Ω = {w}: verdict vs Hill");
        }
        if fast.stable {
            ns += 1;
        } else {
            nu += 1;
        }
    }
    (worst, worst_hill, ns, nu)
}

#[test]
fn magnus_monodromy_matches_dop853_and_hill_on_the_duffing_branch() {
    let (mut hb, branch) = support::duffing_branch(7);
    let pts: Vec<(Vec<f64>, f64)> = branch
        .points
        .iter()
        .step_by(4)
        .map(|p| (p.x.clone(), p.lambda))
        .collect();
    let (worst, hill, ns, nu) = compare(&mut hb, &pts);
    println!("Duffing H=7: {ns} stable, {nu} unstable, worst |Δμ| vs DOP853: Magnus {worst:e}, Hill {hill:e}");
    assert!(ns >= 10 && nu >= 3, "{ns} stable, {nu} unstable");
    assert!(worst < 1e-4, "worst |Δμ| = {worst:e}");
}

#[test]
fn magnus_monodromy_matches_dop853_on_the_parametric_two_dof_branch() {
    let mut hb = HarmonicBalance::new(TwoDofNonlinear::example(), 16, 2);
    let opts = ContinuationOptions {
        lambda_min: 0.3,
        lambda_max: 2.5,
        ds_max: 0.05,
        ..Default::default()
    };
    let x0 = hb.linearized_guess(opts.lambda_min).unwrap();
    let branch = trace(&mut hb, &x0, &opts, |_, _| ObserverControl::Continue).unwrap();
    let pts: Vec<(Vec<f64>, f64)> = branch
        .points
        .iter()
        .step_by(5)
        .map(|p| (p.x.clone(), p.lambda))
        .collect();
    let (worst, hill, ns, nu) = compare(&mut hb, &pts);
    println!("2-dof H=16: {ns} stable, {nu} unstable, worst |Δμ| vs DOP853: Magnus {worst:e}, Hill {hill:e}");
    assert!(ns >= 5 && nu >= 5, "{ns} stable, {nu} unstable");
    assert!(worst < 1e-4, "worst |Δμ| = {worst:e}");
}

#[test]
fn magnus_monodromy_matches_dop853_and_hill_on_the_rotor() {
    let mut spec = SystemSpec::paper_default();
    spec.unbalance_eccentricity_m = 0.0;
    spec.support_acceleration_m_s2 = [0.0, 10.0, 0.0, 10.0, 0.0];
    let s = RotorBearingSystem::new(&spec).unwrap();
    let w1 = s.omega1();
    let mut hb = HarmonicBalance::new(RotorHbm::new(&s, FrcSweep::Frequency).unwrap(), 15, 4);
    hb.set_residual_scale(300.0);
    let mut pts = Vec::new();
    for wb in [0.5, 1.5, 3.0, 5.6] {
        let w = wb * w1;
        let mut x = hb.linearized_guess(w).unwrap();
        if hb.solve(&mut x, w, 1e-11, 50).is_ok() {
            pts.push((x, w));
        }
    }
    assert_eq!(pts.len(), 4);
    // and the soft resonance of the cylindrical modes, through its folds (unstable middle)
    let z0 = s.reference_length_m();
    let opts = ContinuationOptions {
        lambda_min: 1.9 * w1,
        lambda_max: 2.2 * w1,
        ds_max: 0.08,
        newton_tol: 1e-9,
        x_scale: vec![z0; hb.unknowns()],
        lambda_scale: w1,
        scale_by_solution: true,
        ..Default::default()
    };
    let x0 = hb.linearized_guess(opts.lambda_min).unwrap();
    let branch = trace(&mut hb, &x0, &opts, |_, _| ObserverControl::Continue).unwrap();
    assert!(branch.folds().count() >= 2);
    pts.extend(
        branch
            .points
            .iter()
            .step_by(3)
            .map(|p| (p.x.clone(), p.lambda)),
    );
    let (worst, hill, ns, nu) = compare(&mut hb, &pts);
    println!("rotor H=15: {ns} stable, {nu} unstable, worst |Δμ| vs DOP853: Magnus {worst:e}, Hill {hill:e}");
    assert!(nu >= 5, "{nu} unstable points");
    // near the loss of ball contact the H = 15 solution is itself an approximation: both
    // HB-based methods differ from the integrated orbit by up to ~1e-2; Magnus no more
    // than Hill
    assert!(
        worst < 1e-2 && worst <= 1.5 * hill,
        "Magnus {worst:e}, Hill {hill:e}"
    );
}
