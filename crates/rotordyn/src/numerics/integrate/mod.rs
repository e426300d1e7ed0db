//! Time integration: the first-order ODE trait and the Dormand–Prince 8(5,3) integrator with
//! dense output, plus the adapter that turns a [`SecondOrderSystem`](super::SecondOrderSystem)
//! into a first-order one.

pub mod dop853;
pub mod ode;
pub mod second_order;

pub use dop853::{Control, DenseStep, Dop853, Dop853Options, IntegrateError, Stats};
pub use ode::OdeSystem;
pub use second_order::FirstOrderForm;
