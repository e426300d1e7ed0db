//! Stable HB solutions against the steady state of a time integration.

use crate::support;

use rotordyn::numerics::reference::Duffing;
use rotordyn::numerics::stability::hill::{hill_stability, HillOptions};

#[test]
fn stable_points_match_time_integration() {
    let (mut hb, branch) = support::duffing_branch(7);
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    let mut hysteresis_pairs = 0;
    for p in branch.points.iter().step_by(12) {
        let s = hill_stability(&mut hb, &p.x, p.lambda, &HillOptions::default()).unwrap();
        if !s.stable {
            continue;
        }
        let hb_ptp = hb.peak_to_peak(&p.x)[0];
        // Start 2 % off the periodic orbit; the attractor pulls it back.
        let y0: Vec<f64> = hb
            .initial_state(&p.x, p.lambda)
            .iter()
            .map(|v| 1.02 * v)
            .collect();
        let sys: Duffing = *hb.system();
        let td = support::steady_state_peak_to_peak(sys, p.lambda, &y0, 120)[0];
        let rel = (td - hb_ptp).abs() / td;
        worst = worst.max(rel);
        checked += 1;
        if (1.12..1.26).contains(&p.lambda) {
            hysteresis_pairs += 1;
        }
        assert!(
            rel < 5e-3,
            "Ω = {}: HB {hb_ptp} vs time domain {td}",
            p.lambda
        );
    }
    assert!(checked >= 8, "{checked}");
    assert!(hysteresis_pairs >= 2, "no coexisting stable points checked");
    println!(
        "time domain: {checked} stable points, worst relative peak-to-peak difference {worst:e}"
    );
}
