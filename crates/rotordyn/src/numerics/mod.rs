//! Numerical tools that know nothing of bearings: the second-order-system trait ([`problem`]),
//! time integration (DOP853), periodic and quasi-periodic harmonic balance, pseudo-arclength
//! continuation, shooting, stability (Hill, monodromy, Lyapunov), spectra, small dense linear
//! algebra ([`linalg`]), elliptic integrals; and the reference problems (Duffing, linear
//! oscillators) that tests, examples and benches share.

pub mod continuation;
pub mod elliptic;
pub mod hbm;
pub mod integrate;
pub mod linalg;
pub mod problem;
pub mod qphbm;
pub mod reference;
pub mod shooting;
pub mod spectrum;
pub mod stability;

pub use problem::SecondOrderSystem;
