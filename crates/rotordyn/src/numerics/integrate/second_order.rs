//! First-order form of a second-order system: `y = [q, q̇]`,
//! `ẏ = [q̇, M⁻¹ (p(t) − D q̇ − f(q, t))]`.

use super::ode::OdeSystem;
use crate::numerics::SecondOrderSystem;

/// A [`SecondOrderSystem`] as an [`OdeSystem`] of twice its dimension, with `M⁻¹` and `D`
/// precomputed and scratch space held, so that `rhs` allocates nothing.
#[derive(Debug, Clone)]
pub struct FirstOrderForm<S: SecondOrderSystem> {
    system: S,
    n: usize,
    mass_inverse: Vec<f64>,
    velocity: Vec<f64>,
    force: Vec<f64>,
    load: Vec<f64>,
    /// Number of restoring-force evaluations so far.
    pub force_evaluations: usize,
}

impl<S: SecondOrderSystem> FirstOrderForm<S> {
    /// Wraps `system`; panics if its mass matrix is singular (a programmer error: the model
    /// validates masses).
    pub fn new(system: S) -> Self {
        let n = system.dim();
        let mut form = FirstOrderForm {
            system,
            n,
            mass_inverse: vec![0.0; n * n],
            velocity: vec![0.0; n * n],
            force: vec![0.0; n],
            load: vec![0.0; n],
            force_evaluations: 0,
        };
        form.refresh();
        form
    }

    /// Recomputes `M⁻¹` and `D` after the system's parameters changed.
    pub fn refresh(&mut self) {
        let n = self.n;
        let mut m = vec![0.0; n * n];
        self.system.mass(&mut m);
        self.system.velocity_matrix(&mut self.velocity);
        self.mass_inverse = crate::numerics::linalg::inverse(&m, n).expect("singular mass matrix");
    }

    /// The wrapped system.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// The wrapped system, mutably; call [`FirstOrderForm::refresh`] after changing `M` or `D`.
    pub fn system_mut(&mut self) -> &mut S {
        &mut self.system
    }

    /// Unwraps the system.
    pub fn into_inner(self) -> S {
        self.system
    }
}

impl<S: SecondOrderSystem> OdeSystem for FirstOrderForm<S> {
    fn dim(&self) -> usize {
        2 * self.n
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let n = self.n;
        let (q, v) = y.split_at(n);
        self.system.restoring_force(t, q, &mut self.force);
        self.system.excitation(t, &mut self.load);
        self.force_evaluations += 1;
        for i in 0..n {
            let dv: f64 = (0..n).map(|j| self.velocity[i * n + j] * v[j]).sum();
            self.load[i] -= dv + self.force[i];
        }
        dydt[..n].copy_from_slice(v);
        for i in 0..n {
            dydt[n + i] = (0..n)
                .map(|j| self.mass_inverse[i * n + j] * self.load[j])
                .sum();
        }
    }
}
