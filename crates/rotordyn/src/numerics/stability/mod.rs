//! Stability of periodic solutions: Hill's method on the harmonic-balance Jacobian, Floquet
//! multipliers from a monodromy matrix integrated over one period, and the classification of
//! bifurcations along a branch.

pub mod bifurcation;
pub mod floquet;
pub mod hill;
pub mod monodromy;
