//! The generic second-order system that every solver of rotordyn works on.
//!
//! `M q̈ + D q̇ + f(q, t) = p(t)`, with constant mass `M` and velocity matrix `D` (damping plus
//! gyroscopic terms), a nonlinear restoring force `f` with its tangent stiffness `∂f/∂q`, and an
//! external excitation `p(t)`. Matrices are passed row-major in slices of length `n²`. The
//! rotor–bearing model implements it; so do the reference problems (linear oscillator,
//! Duffing) that the solvers are tested on.

/// `M q̈ + D q̇ + f(q, t) = p(t)` on `n` coordinates.
pub trait SecondOrderSystem {
    /// Number of coordinates `n`.
    fn dim(&self) -> usize;
    /// The mass matrix `M` (row-major, `n²` entries).
    fn mass(&self, out: &mut [f64]);
    /// The velocity matrix `D` (damping + gyroscopic, row-major, `n²` entries).
    fn velocity_matrix(&self, out: &mut [f64]);
    /// The restoring force `f(q, t)`.
    fn restoring_force(&self, t: f64, q: &[f64], f: &mut [f64]);
    /// The restoring force and its tangent stiffness `∂f/∂q` (row-major), in one pass.
    fn restoring_force_and_stiffness(&self, t: f64, q: &[f64], f: &mut [f64], k: &mut [f64]);
    /// The external excitation `p(t)`.
    fn excitation(&self, t: f64, p: &mut [f64]);
}

/// A borrowed system is a system: solvers that own their problem (for example
/// [`crate::numerics::shooting::PeriodMap`]) can work on one held elsewhere.
impl<T: SecondOrderSystem + ?Sized> SecondOrderSystem for &T {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn mass(&self, out: &mut [f64]) {
        (**self).mass(out)
    }
    fn velocity_matrix(&self, out: &mut [f64]) {
        (**self).velocity_matrix(out)
    }
    fn restoring_force(&self, t: f64, q: &[f64], f: &mut [f64]) {
        (**self).restoring_force(t, q, f)
    }
    fn restoring_force_and_stiffness(&self, t: f64, q: &[f64], f: &mut [f64], k: &mut [f64]) {
        (**self).restoring_force_and_stiffness(t, q, f, k)
    }
    fn excitation(&self, t: f64, p: &mut [f64]) {
        (**self).excitation(t, p)
    }
}
