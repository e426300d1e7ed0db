//! Hertz theory of an elastic point contact: the load–deflection constant `K` in
//! `Q = K δ^{3/2}`, with the contact ellipse's ellipticity from the exact elliptic-integral
//! equation.
//!
//! Two bodies touching at a point have relative principal curvatures `κ₁ ≤ κ₂` (1/m; a concave
//! surface contributes negatively). With Johnson's notation `A = κ₁/2`, `B = κ₂/2` and the contact
//! ellipse of semi-axes `a ≥ b`, eccentricity `e² = 1 − b²/a²`, ellipticity `k = a/b`:
//!
//! - ellipticity equation (Johnson eq. 4.39): `B/A = (k² E(e) − K(e)) / (K(e) − E(e))`;
//! - curvature sum: `A + B = p₀ E(e) / (E* b)`, load `Q = (2/3) π a b p₀`, approach
//!   `δ = p₀ b K(e) / E*` (Johnson eqs. 4.39–4.40);
//! - eliminating `p₀` and `b`: `Q = K δ^{3/2}` with
//!   `K = (2π k E*/3) · √(E(e) / ((A + B) K(e)³))`.
//!
//! For a sphere on a flat (`k = 1`) this is `K = (4/3) E* √R`. `E*` is the contact modulus,
//! `1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂`.
//!
//! # References
//! - K. L. Johnson, *Contact Mechanics*, Cambridge University Press 1985, §3.5 and §4.2.
//! - T. A. Harris, M. N. Kotzalas, *Rolling Bearing Analysis*, 5th ed., CRC 2007, vol. 1, ch. 6
//!   (the same equation written as `F(ρ) = ((k²+1)E − 2K)/((k²−1)E)`).
//! - B. J. Hamrock, D. Brewe, *Simplified solution for stresses and deformations*, J. Lubr.
//!   Technol. 105 (1983) 171–177 (the approximation `k ≈ 1.0339 (B/A)^{0.636}`, used here only
//!   as a first guess).

use crate::numerics::elliptic::complete_elliptic_ke;
use std::f64::consts::PI;

/// The solved Hertz point contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzContact {
    /// Ellipticity `k = a/b ≥ 1` of the contact ellipse.
    pub ellipticity: f64,
    /// Complete elliptic integral `K(e)` at the solution.
    pub elliptic_k: f64,
    /// Complete elliptic integral `E(e)` at the solution.
    pub elliptic_e: f64,
    /// Load–deflection constant `K` in `Q = K δ^{3/2}` (N/m^1.5).
    pub stiffness_n_per_m1_5: f64,
}

/// Contact modulus `E*` of two bodies: `1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂` (Pa).
pub fn contact_modulus(e1: f64, nu1: f64, e2: f64, nu2: f64) -> f64 {
    1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2)
}

/// Ratio `B/A` as a function of the ellipticity `k` (Johnson eq. 4.39), and `(K, E)`.
fn curvature_ratio_of(k: f64) -> (f64, f64, f64) {
    let m = 1.0 - 1.0 / (k * k);
    let (kk, ee) = complete_elliptic_ke(m);
    ((k * k * ee - kk) / (kk - ee), kk, ee)
}

/// Solves the Hertz point contact for relative principal curvatures `kappa_1`, `kappa_2`
/// (1/m, both of the sum must be positive: `κ₁ + κ₂ > 0`, `min(κ) > 0`) and contact modulus
/// `e_star` (Pa).
///
/// Panics if a curvature is not positive (a programmer error: the bearing checks conformity).
///
/// ```
/// use rotordyn::model::hertz::solve_point_contact;
/// // Sphere of radius 5 mm on a flat, E* = 100 GPa: K = (4/3) E* √R.
/// let c = solve_point_contact(200.0, 200.0, 1e11);
/// assert!((c.stiffness_n_per_m1_5 - 4.0 / 3.0 * 1e11 * 0.005f64.sqrt()).abs() < 1e-3);
/// ```
pub fn solve_point_contact(kappa_1: f64, kappa_2: f64, e_star: f64) -> HertzContact {
    let (small, large) = if kappa_1 <= kappa_2 {
        (kappa_1, kappa_2)
    } else {
        (kappa_2, kappa_1)
    };
    assert!(
        small > 0.0,
        "Hertz point contact needs positive relative curvatures"
    );
    let ratio = large / small;
    let sum_ab = 0.5 * (small + large);
    let k = if ratio - 1.0 < 1e-12 {
        1.0
    } else {
        solve_ellipticity(ratio)
    };
    let (kk, ee) = if k == 1.0 {
        (PI / 2.0, PI / 2.0)
    } else {
        let (_, kk, ee) = curvature_ratio_of(k);
        (kk, ee)
    };
    let stiffness = 2.0 * PI * k * e_star / 3.0 * (ee / (sum_ab * kk * kk * kk)).sqrt();
    HertzContact {
        ellipticity: k,
        elliptic_k: kk,
        elliptic_e: ee,
        stiffness_n_per_m1_5: stiffness,
    }
}

/// Newton on `ln k` from the Hamrock–Brewe guess, safeguarded by bisection; `B/A(k)` is
/// increasing in `k`.
fn solve_ellipticity(ratio: f64) -> f64 {
    let target = ratio.ln();
    let f = |t: f64| curvature_ratio_of(t.exp()).0.ln() - target;
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    while f(hi) < 0.0 {
        hi *= 2.0;
    }
    let mut t = (1.0339 * ratio.powf(0.636)).ln().clamp(lo, hi);
    for _ in 0..100 {
        let ft = f(t);
        if ft.abs() < 1e-15 {
            break;
        }
        if ft < 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        let h = 1e-6 * t.max(1e-3);
        let slope = (f(t + h) - f(t - h)) / (2.0 * h);
        let mut next = t - ft / slope;
        if !(next > lo && next < hi && next.is_finite()) {
            next = 0.5 * (lo + hi);
        }
        if (next - t).abs() < 1e-15 * t.max(1.0) {
            t = next;
            break;
        }
        t = next;
    }
    t.exp()
}

/// The contact ellipse of a solved point contact under a load: semi-axes and the maximum
/// (central) pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactEllipse {
    /// Semi-major axis `a` (m).
    pub semi_major_m: f64,
    /// Semi-minor axis `b` (m).
    pub semi_minor_m: f64,
    /// Maximum contact pressure `p₀ = 3Q / (2π a b)` (Pa).
    pub max_pressure_pa: f64,
    /// Elastic approach of the two bodies `δ = p₀ b K(e) / E*` (m).
    pub approach_m: f64,
}

/// The contact ellipse of `contact` (solved for the curvatures `kappa_1`, `kappa_2` and the
/// contact modulus `e_star`, as in [`solve_point_contact`]) under the normal load `load_n` (N).
///
/// From Johnson's eqs. 4.39–4.40 with `a = k b`: `Q = (2/3) π k (A + B) E* b³ / E(e)`, so
/// `b = (3 Q E(e) / (2π k (A + B) E*))^{1/3}`, `p₀ = 3Q / (2π a b)`, `δ = p₀ b K(e) / E*`.
///
/// ```
/// use rotordyn::model::hertz::{contact_ellipse, solve_point_contact};
/// // Sphere of radius 5 mm on a flat, E* = 100 GPa, 100 N: a = (3QR / (4E*))^{1/3}.
/// let c = solve_point_contact(200.0, 200.0, 1e11);
/// let e = contact_ellipse(&c, 200.0, 200.0, 1e11, 100.0);
/// let a = (3.0 * 100.0 * 0.005 / (4.0 * 1e11f64)).cbrt();
/// assert!((e.semi_major_m / a - 1.0).abs() < 1e-12);
/// ```
///
/// # References
/// - K. L. Johnson, *Contact Mechanics*, Cambridge University Press 1985, §4.2.
pub fn contact_ellipse(
    contact: &HertzContact,
    kappa_1: f64,
    kappa_2: f64,
    e_star: f64,
    load_n: f64,
) -> ContactEllipse {
    let sum_ab = 0.5 * (kappa_1 + kappa_2);
    let k = contact.ellipticity;
    let b = (3.0 * load_n * contact.elliptic_e / (2.0 * PI * k * sum_ab * e_star)).cbrt();
    let a = k * b;
    let p0 = if load_n > 0.0 {
        3.0 * load_n / (2.0 * PI * a * b)
    } else {
        0.0
    };
    ContactEllipse {
        semi_major_m: a,
        semi_minor_m: b,
        max_pressure_pa: p0,
        approach_m: p0 * b * contact.elliptic_k / e_star,
    }
}

/// The Hertz load–deflection law of one contact: `Q = K δ^{3/2}` for `δ > 0`, `Q = 0` otherwise
/// (no tension), with `K` in N/m^1.5, `δ` in m and `Q` in N. A NaN deflection gives NaN.
///
/// Evaluated as `K δ √δ` (one square root, no `powf`) by [`hertz_load_in_contact`]; every
/// contact of the bearing models goes through these functions.
///
/// ```
/// use rotordyn::model::hertz::hertz_load;
/// assert_eq!(hertz_load(1e10, 1e-6), 1e10 * 1e-9);
/// assert_eq!(hertz_load(1e10, -1e-6), 0.0);
/// ```
///
/// # References
/// - K. L. Johnson, *Contact Mechanics*, Cambridge University Press 1985, eq. 4.40.
#[inline(always)]
pub fn hertz_load(k: f64, delta: f64) -> f64 {
    if delta <= 0.0 {
        0.0
    } else {
        hertz_load_in_contact(k, delta)
    }
}

/// [`hertz_load`] for a contact known to be closed (`δ > 0`, established by the caller, as the
/// force kernels do before they evaluate the ball): `Q = K δ √δ`, without the branch.
#[inline(always)]
pub fn hertz_load_in_contact(k: f64, delta: f64) -> f64 {
    debug_assert!(
        delta > 0.0 || delta.is_nan(),
        "an open contact: δ = {delta}"
    );
    k * delta * delta.sqrt()
}

/// [`hertz_load_in_contact`] and its derivative: `(Q, dQ/dδ) = (K δ^{3/2}, (3/2) K δ^{1/2})`
/// (N and N/m) for a closed contact `δ > 0`, sharing the square root.
///
/// ```
/// use rotordyn::model::hertz::{hertz_load, hertz_load_and_stiffness_in_contact};
/// let (q, dq) = hertz_load_and_stiffness_in_contact(1e10, 4e-6);
/// assert_eq!(q, hertz_load(1e10, 4e-6));
/// assert!((dq - 1.5 * 1e10 * 2e-3).abs() < 1e-6);
/// ```
#[inline(always)]
pub fn hertz_load_and_stiffness_in_contact(k: f64, delta: f64) -> (f64, f64) {
    debug_assert!(
        delta > 0.0 || delta.is_nan(),
        "an open contact: δ = {delta}"
    );
    let root = delta.sqrt();
    (k * delta * root, 1.5 * k * root)
}

/// The elastic energy stored by [`hertz_load`]: `U = ∫₀^δ Q dδ = (2/5) K δ^{5/2}` for `δ > 0`,
/// 0 otherwise (J).
#[inline]
pub fn hertz_energy(k: f64, delta: f64) -> f64 {
    if delta <= 0.0 {
        0.0
    } else {
        0.4 * k * delta.powf(2.5)
    }
}

/// Two contacts carrying the same load in series: `δ = (Q/K₁)^{2/3} + (Q/K₂)^{2/3}`, so
/// `K = (K₁^{-2/3} + K₂^{-2/3})^{-3/2}`.
pub fn series(k1: f64, k2: f64) -> f64 {
    (k1.powf(-2.0 / 3.0) + k2.powf(-2.0 / 3.0)).powf(-1.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The law's derivative and energy by central finite differences, and no tension.
    #[test]
    fn hertz_law_derivative_and_energy_by_finite_differences() {
        let k = 1.2e10;
        for delta in [1e-7, 3e-6, 2e-5] {
            let h = 1e-4 * delta;
            let (q, dq) = hertz_load_and_stiffness_in_contact(k, delta);
            assert_eq!(q, hertz_load(k, delta));
            assert_eq!(q, hertz_load_in_contact(k, delta));
            let fd = (hertz_load(k, delta + h) - hertz_load(k, delta - h)) / (2.0 * h);
            assert!((fd / dq - 1.0).abs() < 1e-7, "dQ/dδ {dq} vs {fd}");
            let fd = (hertz_energy(k, delta + h) - hertz_energy(k, delta - h)) / (2.0 * h);
            assert!((fd / q - 1.0).abs() < 1e-7, "dU/dδ {fd} vs Q {q}");
            assert!((q / (k * delta.powf(1.5)) - 1.0).abs() < 1e-15);
        }
        for delta in [0.0, -1e-9, -1.0] {
            assert_eq!(hertz_load(k, delta), 0.0);
            assert_eq!(hertz_energy(k, delta), 0.0);
        }
        assert!(
            hertz_load(k, f64::NAN).is_nan(),
            "a NaN state is not hidden"
        );
    }

    /// Harris's form of the ellipticity equation, `F(ρ) = ((k²+1)E − 2K)/((k²−1)E)`, solved by
    /// plain bisection with elliptic integrals by Gauss–Legendre quadrature: independent of
    /// both the form and the AGM used above.
    fn harris_ellipticity(ratio: f64) -> (f64, f64, f64) {
        let f_rho = (ratio - 1.0) / (ratio + 1.0);
        let ke = |k: f64| {
            let m = 1.0 - 1.0 / (k * k);
            // composite 8-point Gauss–Legendre on 400 panels of [0, π/2]
            let xg = [
                0.183_434_642_495_649_8,
                0.525_532_409_916_329,
                0.796_666_477_413_626_7,
                0.960_289_856_497_536_3,
            ];
            let wg = [
                0.362_683_783_378_362,
                0.313_706_645_877_887_3,
                0.222_381_034_453_374_5,
                0.101_228_536_290_376_3,
            ];
            let panels = 400;
            let h = PI / 2.0 / panels as f64;
            let (mut kk, mut ee) = (0.0, 0.0);
            for p in 0..panels {
                let mid = (p as f64 + 0.5) * h;
                for (x, w) in xg.iter().zip(&wg) {
                    for sgn in [-1.0, 1.0] {
                        let th = mid + sgn * x * h / 2.0;
                        let s = th.sin();
                        let r = (1.0 - m * s * s).sqrt();
                        kk += w * h / 2.0 / r;
                        ee += w * h / 2.0 * r;
                    }
                }
            }
            (kk, ee)
        };
        let g = |k: f64| {
            let (kk, ee) = ke(k);
            ((k * k + 1.0) * ee - 2.0 * kk) / ((k * k - 1.0) * ee) - f_rho
        };
        let (mut lo, mut hi) = (1.000001, 200.0);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if g(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let k = 0.5 * (lo + hi);
        let (kk, ee) = ke(k);
        (k, kk, ee)
    }

    #[test]
    fn sphere_on_flat_closed_form() {
        let r = 0.004;
        let e_star = contact_modulus(2.1e11, 0.3, 2.1e11, 0.3);
        let c = solve_point_contact(1.0 / r, 1.0 / r, e_star);
        assert_eq!(c.ellipticity, 1.0);
        let exact = 4.0 / 3.0 * e_star * r.sqrt();
        assert!((c.stiffness_n_per_m1_5 - exact).abs() < 1e-12 * exact);
        // Nearly circular: continuous with the closed form.
        let c2 = solve_point_contact(1.0 / r, 1.0001 / r, e_star);
        assert!((c2.stiffness_n_per_m1_5 / exact - 1.0).abs() < 1e-4);
    }

    #[test]
    fn ellipticity_agrees_with_harris_form_by_quadrature() {
        for &ratio in &[1.5, 5.0, 20.0, 46.0, 120.0] {
            let c = solve_point_contact(1.0, ratio, 1e11);
            let (k, kk, ee) = harris_ellipticity(ratio);
            assert!(
                (c.ellipticity - k).abs() < 1e-7 * k,
                "B/A = {ratio}: {} vs {k}",
                c.ellipticity
            );
            assert!((c.elliptic_k - kk).abs() < 1e-7 * kk);
            assert!((c.elliptic_e - ee).abs() < 1e-7 * ee);
        }
    }

    #[test]
    fn hamrock_brewe_fit_is_within_its_stated_accuracy() {
        // Hamrock & Brewe (1983): k ≈ 1.0339 (B/A)^0.636, E ≈ 1.0003 + 0.5968 A/B, K ≈ 1.5277 +
        // 0.6023 ln(B/A); a few per cent.
        for &ratio in &[2.0, 10.0, 46.0] {
            let c = solve_point_contact(1.0, ratio, 1e11);
            let k_hb = 1.0339 * ratio.powf(0.636);
            let e_hb = 1.0003 + 0.5968 / ratio;
            let kk_hb = 1.5277 + 0.6023 * ratio.ln();
            assert!((c.ellipticity / k_hb - 1.0).abs() < 0.03, "{ratio}");
            assert!((c.elliptic_e / e_hb - 1.0).abs() < 0.03);
            assert!((c.elliptic_k / kk_hb - 1.0).abs() < 0.03);
        }
    }

    #[test]
    fn contact_ellipse_is_consistent_with_the_load_deflection_law() {
        // The approach from the ellipse (δ = p₀ b K / E*) must equal (Q / K_H)^{2/3} from the
        // stiffness, and Q = (2/3) π a b p₀, for round and elongated contacts.
        for &(k1, k2) in &[(200.0, 200.0), (1.0, 5.0), (1.0, 46.0), (173.0, 8.0)] {
            let e_star = 1.15e11;
            let c = solve_point_contact(k1, k2, e_star);
            for &q in &[1.0, 156.0, 5000.0] {
                let e = contact_ellipse(&c, k1, k2, e_star, q);
                let delta = (q / c.stiffness_n_per_m1_5).powf(2.0 / 3.0);
                assert!((e.approach_m / delta - 1.0).abs() < 1e-10, "{k1} {k2} {q}");
                let load = 2.0 / 3.0 * PI * e.semi_major_m * e.semi_minor_m * e.max_pressure_pa;
                assert!((load / q - 1.0).abs() < 1e-12);
                assert!(e.semi_major_m >= e.semi_minor_m);
            }
        }
        // sphere on flat: p₀ = (6 Q E*² / (π³ R²))^{1/3} (Johnson eq. 4.24)
        let (r, q, e_star) = (0.004, 300.0, 1.15e11);
        let c = solve_point_contact(1.0 / r, 1.0 / r, e_star);
        let e = contact_ellipse(&c, 1.0 / r, 1.0 / r, e_star, q);
        let p0 = (6.0 * q * e_star * e_star / (PI.powi(3) * r * r)).cbrt();
        assert!((e.max_pressure_pa / p0 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn series_of_equal_springs() {
        // Two equal Hertz springs in series: δ doubles at equal load → K / 2^{3/2}.
        assert!((series(8.0, 8.0) - 8.0 / 2f64.powf(1.5)).abs() < 1e-12);
    }
}
