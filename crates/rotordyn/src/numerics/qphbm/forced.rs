//! Systems driven at two frequencies: a [`SecondOrderSystem`] whose excitation is a function
//! of the two phases `θ₁ = Ω₁t`, `θ₂ = Ω₂t`.

use crate::numerics::problem::SecondOrderSystem;

/// A [`SecondOrderSystem`] excited quasi-periodically at the frequencies `Ω₁`, `Ω₂` (rad per
/// unit time).
///
/// Contract used by the quasi-periodic harmonic balance ([`super::balance`]) and the torus
/// stability ([`super::lyapunov`]):
///
/// * the restoring force is autonomous: `f(q, t)` does not depend on `t` (it is evaluated
///   with `t = 0`); all time dependence is in the excitation;
/// * after [`set_frequencies`](QuasiPeriodicallyForced::set_frequencies)`([Ω₁, Ω₂])`,
///   `p(t) = torus_excitation([Ω₁t, Ω₂t])` and `torus_excitation` is 2π-periodic in each
///   phase. Its amplitudes may depend on `Ω₁` (unbalance `∝ Ω₁²`), not on `Ω₂`, the
///   continued frequency;
/// * `M` and `D` may depend on `Ω₁` (gyroscopic terms of the spin), not on `Ω₂`; they are
///   re-queried after every change of the frequencies.
pub trait QuasiPeriodicallyForced: SecondOrderSystem {
    /// Sets the two excitation frequencies `[Ω₁, Ω₂]` (rad per unit time).
    fn set_frequencies(&mut self, omega: [f64; 2]);
    /// The current excitation frequencies.
    fn frequencies(&self) -> [f64; 2];
    /// The excitation `p` at the phases `θ = [θ₁, θ₂]` (rad).
    fn torus_excitation(&self, theta: [f64; 2], p: &mut [f64]);
}
