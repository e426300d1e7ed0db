//! Duffing's 1/3 super-harmonic resonance: visible with H ≥ 3, absent with H = 1.
//!
//! `q̈ + 0.05 q̇ + q + 0.1 q³ = cos Ωt`: the cubic term turns the first harmonic into a
//! third-harmonic load that resonates when 3Ω is near the (hardened) natural frequency,
//! i.e. slightly above Ω = 1/3.

use rotordyn::numerics::continuation::{trace, ContinuationOptions, ObserverControl};
use rotordyn::numerics::hbm::harmonic_balance::HarmonicBalance;
use rotordyn::numerics::reference::Duffing;

struct Curve {
    omega: Vec<f64>,
    max_q: Vec<f64>,
    a3: Vec<f64>,
}

fn sweep(h: usize) -> Curve {
    let mut hb = HarmonicBalance::new(Duffing::new(1.0, 0.05, 1.0, 0.1, 1.0), h, 2);
    let opts = ContinuationOptions {
        lambda_min: 0.28,
        lambda_max: 0.46,
        ds_initial: 0.002,
        ds_max: 0.005,
        ..Default::default()
    };
    let x0 = hb.linearized_guess(opts.lambda_min).unwrap();
    let mut c = Curve {
        omega: vec![],
        max_q: vec![],
        a3: vec![],
    };
    let branch = trace(&mut hb, &x0, &opts, |hb, p| {
        c.omega.push(p.lambda);
        c.max_q.push(hb.max_abs(&p.x)[0]);
        c.a3.push(if h >= 3 {
            hb.harmonic_amplitude(&p.x, 3, 0)
        } else {
            0.0
        });
        ObserverControl::Continue
    })
    .unwrap();
    assert_eq!(
        branch.stop,
        rotordyn::numerics::continuation::StopReason::ReachedEnd
    );
    c
}

/// Index of the largest value and whether it is an interior maximum standing out of both
/// ends by the factor `ratio`.
fn interior_peak(v: &[f64], ratio: f64) -> Option<usize> {
    let (i, max) =
        v.iter().enumerate().fold(
            (0, f64::NEG_INFINITY),
            |a, (i, x)| if *x > a.1 { (i, *x) } else { a },
        );
    (i > 0 && i + 1 < v.len() && max > ratio * v[0] && max > ratio * v[v.len() - 1]).then_some(i)
}

#[test]
fn super_harmonic_resonance_needs_the_third_harmonic() {
    // H = 1: max|q| grows monotonically towards the primary resonance; no peak.
    let c1 = sweep(1);
    assert!(c1.omega.windows(2).all(|w| w[1] > w[0]));
    assert!(
        c1.max_q.windows(2).all(|w| w[1] > w[0]),
        "H = 1 shows a peak"
    );
    let mut peaks = vec![];
    for h in [3, 5, 7] {
        let c = sweep(h);
        let i3 = interior_peak(&c.a3, 3.0).unwrap_or_else(|| panic!("H = {h}: no a3 peak"));
        let w3 = c.omega[i3];
        assert!(w3 > 1.0 / 3.0 && w3 < 0.4, "H = {h}: a3 peak at Ω = {w3}");
        // max|q| has a local maximum near the a3 peak, higher than at a later frequency.
        let later_min = c.max_q[i3..].iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(c.max_q[i3] > 1.1 * later_min, "H = {h}: max|q| not peaked");
        // The H = 1 curve at the same Ω is well below.
        let j = c1.omega.iter().position(|w| *w >= w3).unwrap();
        assert!(c.max_q[i3] > 1.1 * c1.max_q[j]);
        peaks.push((h, w3, c.a3[i3], c.max_q[i3], c1.max_q[j]));
    }
    for (h, w, a3, mq, mq1) in &peaks {
        println!("H = {h}: 1/3 super-harmonic peak at Ω = {w:.4}, a3 = {a3:.4}, max|q| = {mq:.4} (H = 1: {mq1:.4})");
    }
    // The peak location has converged in H.
    assert!((peaks[1].1 - peaks[2].1).abs() < 2e-3);
}
