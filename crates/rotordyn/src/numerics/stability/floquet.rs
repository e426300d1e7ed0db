//! Floquet exponents and multipliers of a periodic solution and the stability verdict.
//!
//! A periodic solution of period `T` is asymptotically stable if all Floquet multipliers
//! `μ` (eigenvalues of the monodromy matrix) lie inside the unit circle, equivalently if all
//! Floquet exponents `λ` with `μ = exp(λT)` have negative real part. Exponents are defined
//! modulo `2πi/T`; [`multipliers_to_exponents`] returns the principal value
//! (`Im λ ∈ (−π/T, π/T]`).
//!
//! # References
//!
//! * M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019,
//!   ch. 3.5 (Floquet theory, Hill's method).
//! * R. Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer 2010,
//!   ch. 7 (monodromy matrix, multipliers).

use faer::c64;

/// Floquet multipliers `μ = exp(λT)` from exponents `λ` (1/time) and period `T`.
pub fn exponents_to_multipliers(exponents: &[c64], period: f64) -> Vec<c64> {
    exponents
        .iter()
        .map(|l| {
            let z = *l * period;
            let r = z.re.exp();
            c64::new(r * z.im.cos(), r * z.im.sin())
        })
        .collect()
}

/// Principal Floquet exponents `λ = ln(μ)/T` (1/time) from multipliers `μ`.
/// A zero multiplier gives an exponent with real part `−∞`.
pub fn multipliers_to_exponents(multipliers: &[c64], period: f64) -> Vec<c64> {
    multipliers
        .iter()
        .map(|m| c64::new(m.norm().ln() / period, m.im.atan2(m.re) / period))
        .collect()
}

/// The Floquet spectrum of one periodic solution and its stability verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct FloquetSpectrum {
    /// Floquet exponents (1/time), `2n` of them for `n` coordinates.
    pub exponents: Vec<c64>,
    /// Floquet multipliers `exp(λT)`, in the order of `exponents`.
    pub multipliers: Vec<c64>,
    /// Period `T` of the solution.
    pub period: f64,
    /// Largest real part of the exponents.
    pub max_real: f64,
    /// Number of exponents with `Re λ ≥ tolerance`.
    pub unstable_count: usize,
    /// `true` if no exponent has `Re λ ≥ tolerance`.
    pub stable: bool,
}

impl FloquetSpectrum {
    /// From exponents; an exponent counts as unstable if `Re λ ≥ tolerance` (1/time).
    pub fn from_exponents(exponents: Vec<c64>, period: f64, tolerance: f64) -> Self {
        let multipliers = exponents_to_multipliers(&exponents, period);
        Self::assemble(exponents, multipliers, period, tolerance)
    }

    /// From multipliers (e.g. of a monodromy matrix), with the same criterion on the
    /// principal exponents.
    pub fn from_multipliers(multipliers: Vec<c64>, period: f64, tolerance: f64) -> Self {
        let exponents = multipliers_to_exponents(&multipliers, period);
        Self::assemble(exponents, multipliers, period, tolerance)
    }

    fn assemble(exponents: Vec<c64>, multipliers: Vec<c64>, period: f64, tol: f64) -> Self {
        let max_real = exponents
            .iter()
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max);
        let unstable_count = exponents.iter().filter(|l| l.re >= tol).count();
        Self {
            exponents,
            multipliers,
            period,
            max_real,
            unstable_count,
            stable: unstable_count == 0,
        }
    }

    /// The multipliers sorted by decreasing modulus (ties by argument).
    pub fn sorted_multipliers(&self) -> Vec<c64> {
        let mut m = self.multipliers.clone();
        m.sort_by(|a, b| {
            b.norm()
                .total_cmp(&a.norm())
                .then(a.im.atan2(a.re).total_cmp(&b.im.atan2(b.re)))
        });
        m
    }
}

/// Largest distance between matched multipliers of two spectra of equal size, matching
/// greedily by nearest neighbour (for cross-checks such as Hill vs monodromy).
pub fn multiplier_distance(a: &[c64], b: &[c64]) -> f64 {
    assert_eq!(a.len(), b.len(), "spectra of different size");
    let mut free: Vec<c64> = b.to_vec();
    let mut worst: f64 = 0.0;
    for x in a {
        let (idx, d) = free
            .iter()
            .enumerate()
            .map(|(i, y)| (i, (*x - *y).norm()))
            .min_by(|p, q| p.1.total_cmp(&q.1))
            .expect("non-empty");
        worst = worst.max(d);
        free.swap_remove(idx);
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_are_inverse_on_the_principal_strip() {
        let t = 2.5;
        let l = vec![
            c64::new(-0.3, 0.7),
            c64::new(0.1, -1.2),
            c64::new(-1.0, 0.0),
        ];
        let back = multipliers_to_exponents(&exponents_to_multipliers(&l, t), t);
        for (a, b) in l.iter().zip(&back) {
            assert!((*a - *b).norm() < 1e-14);
        }
        let s = FloquetSpectrum::from_exponents(l, t, 1e-9);
        assert!(!s.stable);
        assert_eq!(s.unstable_count, 1);
        assert!((s.max_real - 0.1).abs() < 1e-15);
    }
}
