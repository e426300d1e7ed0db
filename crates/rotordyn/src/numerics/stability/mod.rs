//! Stability of periodic solutions: Hill's method on the harmonic-balance Jacobian, Floquet
//! multipliers from a monodromy matrix integrated over one period (by DOP853 along the
//! orbit, or by a Magnus integrator along the known harmonic-balance solution), and the
//! classification of bifurcations along a branch.

pub mod bifurcation;
pub mod floquet;
pub mod hbm_floquet;
pub mod hill;
pub mod monodromy;
