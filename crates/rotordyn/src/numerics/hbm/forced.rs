//! Periodically forced systems: a [`SecondOrderSystem`] whose excitation frequency can be set.

use crate::numerics::problem::SecondOrderSystem;

/// A [`SecondOrderSystem`] driven at an adjustable excitation frequency `Ω` (rad per unit
/// time, the unit of `t` being the system's).
///
/// Contract used by the harmonic balance ([`crate::numerics::hbm::harmonic_balance`]) and the monodromy
/// computation ([`crate::numerics::stability::monodromy`]):
///
/// * after [`set_frequency`](PeriodicallyForced::set_frequency)`(Ω)` the excitation `p(t)`
///   and any explicit time dependence of `f(q, t)` are periodic with period `2π/Ω`, and they
///   depend on `t` only through the excitation phase `Ωt` (e.g. `p(t) = P cos Ωt`, or a
///   parametric stiffness `k(Ωt)`). Amplitudes may depend on `Ω` (unbalance `m e Ω²`);
/// * `M` and `D` may depend on `Ω` (gyroscopic terms proportional to the spin speed); solvers
///   re-query [`SecondOrderSystem::mass`] and [`SecondOrderSystem::velocity_matrix`] after
///   every frequency change.
pub trait PeriodicallyForced: SecondOrderSystem {
    /// Sets the excitation frequency `Ω` (rad per unit time).
    fn set_frequency(&mut self, omega: f64);
    /// The current excitation frequency `Ω` (rad per unit time).
    fn frequency(&self) -> f64;
}
