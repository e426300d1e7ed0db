//! Analytic Jacobians against central finite differences.

use rotordyn::numerics::hbm::harmonic_balance::{FrequencyDerivative, HarmonicBalance};
use rotordyn::numerics::hbm::PeriodicallyForced;
use rotordyn::numerics::reference::{Duffing, TwoDofNonlinear};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// Returns (relative error of ∂R/∂X, relative error of ∂R/∂Ω), each as
/// max|analytic − FD| / max|analytic|.
fn jacobian_errors<S: PeriodicallyForced>(
    hb: &mut HarmonicBalance<S>,
    x: &[f64],
    omega: f64,
) -> (f64, f64) {
    let m = hb.unknowns();
    let mut r = vec![0.0; m];
    let mut jx = vec![0.0; m * m];
    let mut jw = vec![0.0; m];
    hb.residual_and_jacobian(x, omega, &mut r, &mut jx, &mut jw);
    let mut r_check = vec![0.0; m];
    hb.residual(x, omega, &mut r_check);
    assert_eq!(r, r_check, "residual of both entry points must agree");
    let (mut rp, mut rm) = (vec![0.0; m], vec![0.0; m]);
    let mut err_x: f64 = 0.0;
    let scale_x = jx.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    for c in 0..m {
        let h = 1e-6 * x[c].abs().max(1.0);
        let mut xp = x.to_vec();
        xp[c] += h;
        hb.residual(&xp, omega, &mut rp);
        xp[c] -= 2.0 * h;
        hb.residual(&xp, omega, &mut rm);
        for row in 0..m {
            let fd = (rp[row] - rm[row]) / (2.0 * h);
            err_x = err_x.max((jx[row * m + c] - fd).abs());
        }
    }
    let h = 1e-6 * omega;
    hb.residual(x, omega + h, &mut rp);
    hb.residual(x, omega - h, &mut rm);
    let scale_w = jw.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let err_w = (0..m)
        .map(|i| (jw[i] - (rp[i] - rm[i]) / (2.0 * h)).abs())
        .fold(0.0, f64::max);
    (err_x / scale_x, err_w / scale_w)
}

#[test]
fn duffing_jacobian_matches_finite_differences() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut worst = (0.0_f64, 0.0_f64);
    for (h, oversampling) in [(1, 2), (3, 1), (5, 2), (8, 3)] {
        let mut hb = HarmonicBalance::new(Duffing::new(1.0, 0.05, 1.0, 0.1, 0.18), h, oversampling);
        for omega in [0.4, 1.1, 1.7] {
            let x: Vec<f64> = (0..hb.unknowns()).map(|_| 1.5 * rng.next()).collect();
            let (ex, ew) = jacobian_errors(&mut hb, &x, omega);
            assert!(ex < 1e-6 && ew < 1e-6, "H={h} Ω={omega}: {ex:e} {ew:e}");
            worst = (worst.0.max(ex), worst.1.max(ew));
        }
    }
    println!(
        "Duffing Jacobian: worst relative error dR/dX {:e}, dR/dΩ {:e}",
        worst.0, worst.1
    );
}

#[test]
fn two_dof_jacobian_matches_finite_differences() {
    let mut rng = Rng(12345);
    let mut worst = (0.0_f64, 0.0_f64);
    for (h, samples, nu) in [(2, 5, 1), (4, 16, 1), (6, 30, 2), (5, 64, 1)] {
        let mut hb = HarmonicBalance::with_samples(TwoDofNonlinear::example(), h, samples)
            .with_subharmonic(nu);
        hb.set_residual_scale(0.4);
        for omega in [0.6, 1.3] {
            let x: Vec<f64> = (0..hb.unknowns()).map(|_| rng.next()).collect();
            let (ex, ew) = jacobian_errors(&mut hb, &x, omega);
            assert!(
                ex < 1e-6 && ew < 1e-6,
                "H={h} N={samples} ν={nu} Ω={omega}: {ex:e} {ew:e}"
            );
            worst = (worst.0.max(ex), worst.1.max(ew));
        }
    }
    println!(
        "2-dof Jacobian: worst relative error dR/dX {:e}, dR/dΩ {:e}",
        worst.0, worst.1
    );
}

#[test]
fn frequency_dependent_system_needs_the_difference_mode() {
    let mut sys = TwoDofNonlinear::example();
    sys.gyroscopic = 0.3;
    sys.unbalance = 0.2;
    let mut hb = HarmonicBalance::new(sys, 5, 2);
    let mut rng = Rng(777);
    let x: Vec<f64> = (0..hb.unknowns()).map(|_| rng.next()).collect();
    // The phase-only assumption is violated: its ∂R/∂Ω is wrong (the check can fail) …
    let (_, ew_phase) = jacobian_errors(&mut hb, &x, 1.2);
    assert!(
        ew_phase > 1e-2,
        "phase-only derivative unexpectedly right: {ew_phase:e}"
    );
    // … while the central difference in Ω is right.
    hb.set_frequency_derivative(FrequencyDerivative::CentralDifference {
        relative_step: 1e-5,
    });
    let (ex, ew) = jacobian_errors(&mut hb, &x, 1.2);
    assert!(ex < 1e-6 && ew < 1e-6, "{ex:e} {ew:e}");
    println!("Ω-dependent system: phase-only dR/dΩ error {ew_phase:e}, difference mode {ew:e}");
}
