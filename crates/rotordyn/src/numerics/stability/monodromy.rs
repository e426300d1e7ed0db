//! Floquet multipliers from the monodromy matrix, by time integration of the variational
//! equations over one period with DOP853.
//!
//! The state is `y = [q, q̇]` (`2n`) and the fundamental matrix `Φ` (`2n × 2n`, row-major),
//! integrated together from `t = 0`, `Φ(0) = I`, over one period `T = 2πν/Ω`:
//!
//! ```text
//! ẏ = [q̇, M⁻¹ (p(t) − D q̇ − f(q, t))],
//! Φ̇ = A(t) Φ,   A = [[0, I], [−M⁻¹ K(q, t), −M⁻¹ D]],   K = ∂f/∂q.
//! ```
//!
//! The multipliers are the eigenvalues of `Φ(T)`. Started from the state of a harmonic
//! balance solution at `t = 0` ([`HarmonicBalance::initial_state`](crate::numerics::hbm::harmonic_balance::HarmonicBalance::initial_state)),
//! this is an independent check of Hill's method ([`crate::numerics::stability::hill`]). Exponents and
//! multipliers convert with [`multipliers_to_exponents`] / [`exponents_to_multipliers`].
//!
//! # References
//!
//! * R. Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer 2010,
//!   ch. 7.1–7.2 (monodromy matrix).
//! * M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019,
//!   ch. 3.5.
//! * E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//!   2nd ed., Springer 1993 (DOP853).

use std::f64::consts::PI;

use crate::numerics::integrate::Control;
use crate::numerics::shooting::{PeriodMap, ShootingOptions};
use faer::{c64, Mat};

use crate::numerics::hbm::forced::PeriodicallyForced;
use crate::numerics::stability::floquet::FloquetSpectrum;
pub use crate::numerics::stability::floquet::{exponents_to_multipliers, multipliers_to_exponents};
use crate::numerics::stability::hill::StabilityError;

/// Tolerances of the variational integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonodromyOptions {
    /// Relative tolerance of DOP853.
    pub rtol: f64,
    /// Absolute tolerance of DOP853 (units of the state and of `Φ`).
    pub atol: f64,
    /// Stability threshold on the exponents, relative to `ω = Ω/ν` (as in
    /// [`HillOptions::tolerance`](crate::numerics::stability::hill::HillOptions::tolerance)).
    pub tolerance: f64,
}

impl Default for MonodromyOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-11,
            atol: 1e-12,
            tolerance: 1e-6,
        }
    }
}

/// Result of [`monodromy`].
#[derive(Debug, Clone, PartialEq)]
pub struct Monodromy {
    /// `Φ(T)`, row-major `2n × 2n`.
    pub matrix: Vec<f64>,
    /// State `[q, q̇]` at `t = T`.
    pub final_state: Vec<f64>,
    /// Multipliers, exponents and verdict.
    pub spectrum: FloquetSpectrum,
}

/// Integrates the variational equations over one period `T = 2πν/Ω` from the state `y0`
/// (`[q(0), q̇(0)]`, length `2n`) at `t = 0` and returns the monodromy matrix, its
/// multipliers and the stability verdict.
///
/// # Errors
///
/// [`StabilityError::SingularMass`], [`StabilityError::Integration`],
/// [`StabilityError::Eigen`].
pub fn monodromy<S: PeriodicallyForced>(
    system: &mut S,
    omega: f64,
    subharmonic: usize,
    y0: &[f64],
    options: &MonodromyOptions,
) -> Result<Monodromy, StabilityError> {
    system.set_frequency(omega);
    let n = system.dim();
    let nn = 2 * n;
    assert_eq!(y0.len(), nn, "y0 must be [q, q̇] of length 2n");
    let mut mass = vec![0.0; n * n];
    system.mass(&mut mass);
    if crate::numerics::linalg::inverse(&mass, n).is_none() {
        return Err(StabilityError::SingularMass);
    }
    let period = 2.0 * PI * subharmonic.max(1) as f64 / omega;
    // the variational equations of the shooting module, at this module's tolerances
    let tolerances = ShootingOptions {
        rtol: options.rtol,
        atol: options.atol,
        rtol_tangent: options.rtol,
        atol_tangent: options.atol,
        ..Default::default()
    };
    let mut map = PeriodMap::new(&*system, &tolerances);
    let mut final_state = vec![0.0; nn];
    let mut matrix = vec![0.0; nn * nn];
    map.flow_with_tangent(0.0, period, y0, &mut final_state, &mut matrix, |_| {
        Control::Continue
    })
    .map_err(|e| StabilityError::Integration(e.to_string()))?;
    let multipliers: Vec<c64> = Mat::<f64>::from_fn(nn, nn, |i, j| matrix[i * nn + j])
        .eigenvalues()
        .map_err(|_| StabilityError::Eigen)?;
    let w = omega / subharmonic.max(1) as f64;
    Ok(Monodromy {
        matrix,
        final_state,
        spectrum: FloquetSpectrum::from_multipliers(multipliers, period, options.tolerance * w),
    })
}
