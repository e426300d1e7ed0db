//! Numerical tools that know nothing of bearings: the second-order-system trait, small dense
//! linear algebra, elliptic integrals.

pub mod elliptic;
pub mod integrate;
pub mod small;
pub mod spectrum;
pub mod system;

pub use system::SecondOrderSystem;
