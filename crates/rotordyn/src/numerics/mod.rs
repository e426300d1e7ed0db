//! Numerical tools that know nothing of bearings: the second-order-system trait, time
//! integration (DOP853), periodic harmonic balance, pseudo-arclength continuation, stability
//! (Hill, monodromy), spectra, small dense linear algebra, elliptic integrals; and the reference
//! problems (Duffing, linear oscillators) that tests, examples and benches share.

pub mod continuation;
pub mod elliptic;
pub mod hbm;
pub mod integrate;
pub mod linalg;
pub mod qphbm;
pub mod reference;
pub mod shooting;
pub mod small;
pub mod spectrum;
pub mod stability;
pub mod system;

pub use system::SecondOrderSystem;
