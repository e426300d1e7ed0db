//! Classification of the bifurcations of periodic solutions along a continued branch.
//!
//! Between two consecutive points of a branch:
//!
//! * **Fold** (limit point, saddle-node): the `λ`-component of the tangent changes sign
//!   ([`Point::fold`]); a real multiplier crosses `+1`.
//! * **Branch point**: the sign of the determinant of the augmented Jacobian
//!   ([`Point::det_sign`]) changes without a fold; also reported when a real positive
//!   multiplier crosses the unit circle without either flag.
//! * **Period doubling** (flip): a real multiplier crosses `−1` — an exponent with
//!   `Im Λ = ω/2` (mod `ω`) crosses `Re Λ = 0`.
//! * **Neimark–Sacker** (secondary Hopf, torus): a complex pair crosses the unit circle with
//!   another argument.
//!
//! The crossing multiplier is taken as the one of smallest modulus outside the unit circle
//! on the more unstable side of the interval; its argument decides between the cases.
//!
//! # References
//!
//! * R. Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer 2010,
//!   ch. 7.4 (bifurcations of periodic orbits).
//! * M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019,
//!   ch. 3.5 and 4.5.

use crate::numerics::continuation::Point;
use crate::numerics::stability::floquet::FloquetSpectrum;

/// Bifurcation types of periodic solutions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Bifurcation {
    /// Turning point in the parameter (multiplier `+1`, tangent `λ`-component `0`).
    Fold,
    /// Multiplier crossing `−1`.
    PeriodDoubling,
    /// Complex pair crossing the unit circle.
    NeimarkSacker,
    /// Crossing of branches (multiplier `+1` without a fold).
    BranchPoint,
}

/// Angle tolerance (rad) for a multiplier to count as real.
const REAL_ANGLE: f64 = 1e-4;

/// Classifies the change between two consecutive points with spectra `before` and `after`;
/// `fold` and `det_sign_changed` come from the continuation. `None` if nothing happened.
pub fn classify(
    before: &FloquetSpectrum,
    after: &FloquetSpectrum,
    fold: bool,
    det_sign_changed: bool,
) -> Option<Bifurcation> {
    if fold {
        return Some(Bifurcation::Fold);
    }
    if det_sign_changed {
        return Some(Bifurcation::BranchPoint);
    }
    if before.unstable_count == after.unstable_count {
        return None;
    }
    let side = if after.unstable_count > before.unstable_count {
        after
    } else {
        before
    };
    let crossing = side
        .multipliers
        .iter()
        .zip(&side.exponents)
        .filter(|(_, l)| l.re >= 0.0)
        .map(|(m, _)| *m)
        .min_by(|a, b| a.norm().total_cmp(&b.norm()))?;
    let arg = crossing.im.atan2(crossing.re).abs();
    Some(if arg < REAL_ANGLE {
        Bifurcation::BranchPoint
    } else if arg > std::f64::consts::PI - REAL_ANGLE {
        Bifurcation::PeriodDoubling
    } else {
        Bifurcation::NeimarkSacker
    })
}

/// Bifurcations along a branch: `(i, kind)` for an event between `points[i − 1]` and
/// `points[i]`. `spectra[i]` is the Floquet spectrum of `points[i]`.
pub fn detect(points: &[Point], spectra: &[FloquetSpectrum]) -> Vec<(usize, Bifurcation)> {
    assert_eq!(points.len(), spectra.len(), "one spectrum per point");
    (1..points.len())
        .filter_map(|i| {
            let fold = points[i].fold.is_some();
            let det = points[i].det_sign * points[i - 1].det_sign < 0.0;
            classify(&spectra[i - 1], &spectra[i], fold, det).map(|b| (i, b))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::c64;

    fn spectrum(mults: &[c64]) -> FloquetSpectrum {
        FloquetSpectrum::from_multipliers(mults.to_vec(), 1.0, 1e-9)
    }

    #[test]
    fn classification_by_crossing_multiplier() {
        let stable = spectrum(&[c64::new(0.5, 0.2), c64::new(0.5, -0.2)]);
        let pd = spectrum(&[c64::new(-1.1, 0.0), c64::new(-0.3, 0.0)]);
        let ns = spectrum(&[c64::new(0.6, 0.9), c64::new(0.6, -0.9)]);
        let bp = spectrum(&[c64::new(1.2, 0.0), c64::new(0.3, 0.0)]);
        assert_eq!(
            classify(&stable, &pd, false, false),
            Some(Bifurcation::PeriodDoubling)
        );
        assert_eq!(
            classify(&ns, &stable, false, false),
            Some(Bifurcation::NeimarkSacker)
        );
        assert_eq!(
            classify(&stable, &bp, false, false),
            Some(Bifurcation::BranchPoint)
        );
        assert_eq!(classify(&stable, &bp, true, false), Some(Bifurcation::Fold));
        assert_eq!(
            classify(&stable, &stable, false, true),
            Some(Bifurcation::BranchPoint)
        );
        assert_eq!(classify(&stable, &stable, false, false), None);
    }
}
