//! Quasi-periodic harmonic balance: the steady response to two incommensurate excitation
//! frequencies `Ω₁`, `Ω₂` as a function on the 2-torus of their phases `(θ₁, θ₂) = (Ω₁t, Ω₂t)`.
//!
//! * [`lattice`] — the truncation set of harmonics `(k₁, k₂)` (diamond or box, one
//!   half-plane) and the coefficient layout;
//! * [`aft2`] — the 2-D alternating frequency–time transform on an `N₁ × N₂` grid (real FFT
//!   along `θ₂`, complex FFT along `θ₁`) and the Galerkin product matrices of the analytic
//!   Jacobian;
//! * [`forced`] — the [`QuasiPeriodicallyForced`] system trait;
//! * [`balance`] — the residual `R(X, Ω₂)`, its analytic Jacobian, Newton, continuation in
//!   `Ω₂` at fixed `Ω₁` and the conditioning indicators;
//! * [`envelope`] — reconstruction: the torus function, its envelope (peak-to-peak over the
//!   torus with a rigorous bound on the sampling error) and the physical trajectory;
//! * [`lyapunov`] — stability of the torus: Lyapunov exponents of the variational equations
//!   along the torus, strobed at `2π/Ω₁` with QR re-orthogonalisation, and the check by a
//!   direct time integration started on the torus;
//! * [`reference`](mod@reference) — reference problems (a linear 2-dof system, a Duffing oscillator under two
//!   harmonic loads).
//!
//! # References
//!
//! * L. Guillot, B. Cochelin, C. Vergez, *A generic and efficient Taylor series based
//!   continuation method using a quadratic recast of smooth nonlinear systems*, and
//!   L. Guillot, A. Lazarus, O. Thomas, C. Vergez, B. Cochelin, *A purely frequency based
//!   Floquet–Hill formulation for the efficient stability computation of periodic
//!   solutions of ODE systems*, J. Comput. Phys. 416 (2020) — quasi-periodic HB in MANLAB.
//! * M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019,
//!   ch. 2.7 (quasi-periodic oscillations, multi-dimensional AFT).
//! * S. Schilder, H. Osinga, W. Vogt, *Continuation of quasi-periodic invariant tori*, SIAM J.
//!   Appl. Dyn. Syst. 4 (2005) 459–488.
//! * G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn, *Lyapunov characteristic
//!   exponents for smooth dynamical systems*, Meccanica 15 (1980) 9–30 (QR method).

pub mod aft2;
pub mod balance;
pub mod envelope;
pub mod forced;
pub mod lattice;
pub mod lyapunov;
pub mod reference;

pub use balance::{Conditioning, QpError, QuasiPeriodicBalance};
pub use forced::QuasiPeriodicallyForced;
pub use lattice::{HarmonicSet, Truncation};
