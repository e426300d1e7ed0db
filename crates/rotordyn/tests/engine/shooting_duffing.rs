//! Shooting on the Duffing oscillator against harmonic balance (an independent method):
//! the periodic orbits of the three branches of the primary resonance, their peak-to-peak
//! values, and their Floquet stability (upper and lower stable, middle unstable).

use crate::support::duffing;
use rotordyn::numerics::hbm::harmonic_balance::HarmonicBalance;
use rotordyn::numerics::hbm::PeriodicallyForced;
use rotordyn::numerics::integrate::Control;
use rotordyn::numerics::shooting::{PeriodMap, ShootingOptions};
use std::f64::consts::PI;

#[test]
fn shooting_reproduces_the_harmonic_balance_orbits_and_their_stability() {
    let omega = 1.2;
    let single = duffing().single_term_amplitudes(omega);
    assert_eq!(single.len(), 3, "Ω = {omega} lies in the bistable band");
    let mut sys = duffing();
    sys.set_frequency(omega);
    let period = 2.0 * PI / omega;
    let opts = ShootingOptions {
        rtol: 1e-12,
        atol: 1e-14,
        ..Default::default()
    };
    for (branch, a) in single.iter().enumerate() {
        // harmonic balance with 15 harmonics from the single-term solution
        // a_c = P k/(k² + d²Ω²), a_s = dΩ a_c / k with k = κ − μΩ² + ¾γa²
        let d = duffing();
        let k = d.stiffness - d.mass * omega * omega + 0.75 * d.cubic * a * a;
        let dw = d.damping * omega;
        let mut hb = HarmonicBalance::new(sys, 15, 4);
        let mut x = vec![0.0; hb.unknowns()];
        x[1] = d.force * k / (k * k + dw * dw);
        x[2] = dw * x[1] / k;
        hb.solve(&mut x, omega, 1e-13, 50).unwrap();
        let hbm_p2p = hb.peak_to_peak(&x)[0];
        let y_hbm = hb.initial_state(&x, omega);
        // shooting from a guess 5 % off the harmonic-balance state
        let guess: Vec<f64> = y_hbm.iter().map(|v| 1.05 * v).collect();
        let mut map = PeriodMap::new(sys, &opts);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let cell = std::cell::Cell::new((lo, hi));
        let orbit = map
            .solve(
                0.0,
                period,
                &guess,
                None,
                &opts,
                |y| cell.set((y[0], y[0])),
                |step| {
                    // extremes at the step end and at velocity zeros (bisection on the
                    // interpolant)
                    let (mut l, mut h) = cell.get();
                    let q1 = step.y()[0];
                    l = l.min(q1);
                    h = h.max(q1);
                    let (mut a, mut b) = (step.t_old(), step.t());
                    let va = step.eval_component(1, a);
                    if va * step.eval_component(1, b) < 0.0 {
                        for _ in 0..60 {
                            let m = 0.5 * (a + b);
                            if step.eval_component(1, m) * va > 0.0 {
                                a = m;
                            } else {
                                b = m;
                            }
                        }
                        let q = step.eval_component(0, 0.5 * (a + b));
                        l = l.min(q);
                        h = h.max(q);
                    }
                    cell.set((l, h));
                    Control::Continue
                },
                |_, delta| delta.iter().all(|d| d.abs() < 1e-10),
            )
            .unwrap();
        (lo, hi) = cell.get();
        let p2p = hi - lo;
        let state_gap = (0..2)
            .map(|i| (orbit.y0[i] - y_hbm[i]).abs())
            .fold(0.0, f64::max);
        let rel = (p2p - hbm_p2p).abs() / hbm_p2p;
        eprintln!(
            "branch {branch}: p2p {p2p:.9} vs HBM {hbm_p2p:.9} ({rel:.1e}), state gap {state_gap:.1e}, |μ|max {:.4}",
            orbit.max_multiplier()
        );
        assert!(rel < 1e-6, "branch {branch}: {p2p} vs {hbm_p2p}");
        assert!(state_gap < 1e-6 * a, "branch {branch}: {state_gap}");
        let stable = orbit.max_multiplier() < 1.0;
        assert_eq!(
            stable,
            branch != 1,
            "branch {branch}: multipliers {:?}",
            orbit.multipliers
        );
    }
}
