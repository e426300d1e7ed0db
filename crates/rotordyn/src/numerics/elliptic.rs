//! Complete elliptic integrals of the first and second kind by the arithmetic–geometric mean.
//!
//! Parameter convention: `m = k²` (the "parameter", as in Abramowitz & Stegun §17.3), so
//! `K(m) = ∫₀^{π/2} (1 − m sin²θ)^{-1/2} dθ` and `E(m) = ∫₀^{π/2} (1 − m sin²θ)^{1/2} dθ`.
//!
//! # References
//! - M. Abramowitz, I. A. Stegun, *Handbook of Mathematical Functions*, §17.6 (AGM).

use std::f64::consts::FRAC_PI_2;

/// `(K(m), E(m))` for `0 ≤ m < 1`, to machine precision, by the AGM (A&S 17.6.1–17.6.4).
///
/// Accepts `m = 1 − ε` down to `ε ≈ 1e-300`; panics in debug builds for `m` outside `[0, 1)`.
pub fn complete_elliptic_ke(m: f64) -> (f64, f64) {
    debug_assert!(
        (0.0..1.0).contains(&m),
        "elliptic parameter m = {m} outside [0, 1)"
    );
    let mut a = 1.0_f64;
    let mut b = (1.0 - m).sqrt();
    // Σ 2^{n-1} c_n², with c_0² = m.
    let mut sum = 0.5 * m;
    let mut pow2 = 0.5;
    for _ in 0..64 {
        let c = 0.5 * (a - b);
        pow2 *= 2.0;
        sum += pow2 * c * c;
        let a_next = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = a_next;
        if c.abs() <= 1e-17 * a {
            break;
        }
    }
    let k = FRAC_PI_2 / a;
    (k, k * (1.0 - sum))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Simpson quadrature of the defining integrals: an independent check of the AGM.
    fn quadrature(m: f64) -> (f64, f64) {
        let n = 20_000;
        let h = FRAC_PI_2 / n as f64;
        let (mut k, mut e) = (0.0, 0.0);
        for i in 0..=n {
            let s = (i as f64 * h).sin();
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let r = (1.0 - m * s * s).sqrt();
            k += w / r;
            e += w * r;
        }
        (k * h / 3.0, e * h / 3.0)
    }

    #[test]
    fn agm_matches_quadrature() {
        for &m in &[0.0, 0.1, 0.5, 0.9, 0.99] {
            let (k, e) = complete_elliptic_ke(m);
            let (kq, eq) = quadrature(m);
            assert!((k - kq).abs() < 1e-10 * kq, "K({m}): {k} vs {kq}");
            assert!((e - eq).abs() < 1e-10 * eq, "E({m}): {e} vs {eq}");
        }
    }

    #[test]
    fn legendre_relation_holds() {
        // E K' + E' K − K K' = π/2 (A&S 17.3.13), with K' = K(1 − m).
        for &m in &[0.01, 0.3, 0.7, 0.999] {
            let (k, e) = complete_elliptic_ke(m);
            let (kp, ep) = complete_elliptic_ke(1.0 - m);
            let lhs = e * kp + ep * k - k * kp;
            assert!((lhs - FRAC_PI_2).abs() < 1e-13, "m = {m}: {lhs}");
        }
    }

    #[test]
    fn near_one_follows_logarithmic_asymptote() {
        // K(m) → ln(4/√(1−m)) as m → 1 (A&S 17.3.26); E → 1.
        let eps = 2f64.powi(-40); // exactly representable: 1 − m = eps
        let (k, e) = complete_elliptic_ke(1.0 - eps);
        assert!((k - (4.0 / eps.sqrt()).ln()).abs() < 1e-9, "{k}");
        assert!((e - 1.0).abs() < 1e-9);
    }
}
