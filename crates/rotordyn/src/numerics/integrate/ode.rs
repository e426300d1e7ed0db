//! The first-order ODE system abstraction used by the integrators.

/// A first-order system of ordinary differential equations `y' = f(t, y)`.
///
/// `t` is the independent variable (in rotor dynamics usually time in seconds) and
/// `y` the state vector of length [`dim`](OdeSystem::dim). Higher-order equations are
/// written in first-order form, e.g. `q'' = g(t, q, q')` becomes `y = [q, q']`.
///
/// [`rhs`](OdeSystem::rhs) takes `&mut self` so that implementors can keep scratch
/// space (assembled matrices, work vectors, counters) without interior mutability.
pub trait OdeSystem {
    /// Number of state variables `n`; `y` and `dydt` passed to [`rhs`](OdeSystem::rhs)
    /// always have this length.
    fn dim(&self) -> usize;

    /// Evaluates the right-hand side: writes `f(t, y)` into `dydt`.
    ///
    /// Every element of `dydt` must be written; its previous content is unspecified.
    /// Returning NaN or infinite values is reported by the integrators as an error
    /// rather than a panic.
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]);
}

impl<T: OdeSystem + ?Sized> OdeSystem for &mut T {
    fn dim(&self) -> usize {
        (**self).dim()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        (**self).rhs(t, y, dydt);
    }
}

impl<T: OdeSystem + ?Sized> OdeSystem for Box<T> {
    fn dim(&self) -> usize {
        (**self).dim()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        (**self).rhs(t, y, dydt);
    }
}
