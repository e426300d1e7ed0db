//! Time integration: the first-order ODE trait and the Dormand–Prince 8(5,3) integrator with
//! dense output, plus the one first-order form of a
//! [`SecondOrderSystem`](super::SecondOrderSystem) ([`second_order`]: state and variational
//! part, with a fixed-size fast path) that marching, shooting, Floquet and Lyapunov share.

pub mod dop853;
pub(crate) mod extremes;
pub mod ode;
pub mod second_order;

pub use dop853::{Control, DenseStep, Dop853, Dop853Options, IntegrateError, Stats};
pub use ode::OdeSystem;
pub use second_order::{FirstOrderForm, FixedFirstOrderForm, LinearPart, Summation};
