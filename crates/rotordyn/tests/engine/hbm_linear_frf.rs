//! A linear system must reproduce its exact frequency response.

use rotordyn::numerics::hbm::aft::{cos_index, sin_index};
use rotordyn::numerics::hbm::harmonic_balance::HarmonicBalance;
use rotordyn::numerics::reference::LinearTwoDof;

/// Largest deviation of the HB coefficients from the exact FRF, for response harmonics
/// `k` that correspond to excitation harmonic `k / nu`.
fn frf_error(hb: &mut HarmonicBalance<LinearTwoDof>, omega: f64) -> f64 {
    let m = hb.unknowns();
    let (n, h, nu) = (hb.coordinates(), hb.harmonics(), hb.subharmonic());
    let mut x = vec![0.0; m];
    let it = hb.solve(&mut x, omega, 1e-13, 5).unwrap();
    assert!(
        it <= 2,
        "a linear problem converges in one Newton step, took {it}"
    );
    let exact = hb.system().clone();
    // No static load: the mean must vanish.
    let mut err: f64 = x[..n].iter().fold(0.0, |a, v| a.max(v.abs()));
    for k in 1..=h {
        let (qc, qs) = if k % nu == 0 {
            exact.exact_harmonic(omega, k / nu)
        } else {
            ([0.0; 2], [0.0; 2])
        };
        for i in 0..n {
            err = err.max((x[cos_index(k) * n + i] - qc[i]).abs());
            err = err.max((x[sin_index(k) * n + i] - qs[i]).abs());
        }
    }
    err
}

#[test]
fn linear_two_dof_matches_exact_frf() {
    let mut hb = HarmonicBalance::new(LinearTwoDof::example(), 4, 2);
    let mut worst: f64 = 0.0;
    for omega in [0.2, 0.55, 0.8, 1.0, 1.37, 1.9, 3.0] {
        let e = frf_error(&mut hb, omega);
        worst = worst.max(e);
        assert!(e < 1e-10, "Ω = {omega}: error {e:e}");
    }
    // The response is not trivially small: the resonances are crossed.
    let mut x = vec![0.0; hb.unknowns()];
    hb.solve(&mut x, 0.8, 1e-13, 5).unwrap();
    assert!(hb.first_harmonic_amplitude(&x, 0) > 0.5);
    println!("linear FRF: worst coefficient error {worst:e}");
}

#[test]
fn subharmonic_factor_places_the_forcing_at_harmonic_nu() {
    // ν = 2: excitation harmonics 1 and 3 appear as response harmonics 2 and 6.
    let mut hb = HarmonicBalance::new(LinearTwoDof::example(), 6, 2).with_subharmonic(2);
    for omega in [0.5, 1.1, 2.2] {
        let e = frf_error(&mut hb, omega);
        assert!(e < 1e-10, "ν = 2, Ω = {omega}: error {e:e}");
    }
}
