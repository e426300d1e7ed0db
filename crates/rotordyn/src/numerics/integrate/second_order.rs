//! The first-order form of a second-order system, written once for every method that
//! integrates one (time marching, shooting, Floquet by monodromy, Lyapunov exponents):
//!
//! ```text
//! y = [q, q̇],   ẏ = [q̇, M⁻¹ (p(t) − f(q, t) − D q̇)],
//! ```
//!
//! with its variational part, the fundamental matrix `Φ` of the linearisation along a
//! trajectory,
//!
//! ```text
//! Φ̇ = A(t) Φ,   A = [[0, I], [−M⁻¹ K(q, t), −M⁻¹ D]],   K = ∂f/∂q.
//! ```
//!
//! [`LinearPart`] assembles the constant matrices `M⁻¹`, `D` (the whole velocity matrix:
//! damping plus gyroscopic terms) and `M⁻¹D` from a [`SecondOrderSystem`], and evaluates the
//! state acceleration, `M⁻¹K` and the tangent columns `A [u; v]`; a change of the damping
//! model is made in the system's `velocity_matrix` and reaches every method through it.
//! [`FirstOrderForm`] is the [`OdeSystem`] of any size on slices, with the variational part
//! switched on or off; [`FixedFirstOrderForm`] is its fixed-size fast path (the 5-coordinate
//! rotor in time marching: arrays only, no allocation and no bounds checks in the
//! right-hand side).
//!
//! # Operation orders
//! The methods summed the state acceleration in three algebraically equal orders before they
//! shared this module ([`Summation`]); each keeps its own so that results stay bit-identical
//! (the CLI prints shortest round-trip floats). The orders agree to rounding (tested).
//!
//! # References
//! * R. Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer 2010,
//!   ch. 7.1–7.3 (variational equations, monodromy matrix).

use super::ode::OdeSystem;
use crate::numerics::SecondOrderSystem;

/// The order in which the acceleration `M⁻¹ (p − f − D q̇)` is summed (see the
/// [module documentation](self#operation-orders)); all three are the same formula.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Summation {
    /// `M⁻¹ ((p − f) − D q̇)`: time marching, the fixed-size path and the default.
    #[default]
    LoadFirst,
    /// `M⁻¹ (p − (D q̇ + f))`: the torus time check and the tests' direct integrations.
    ForceLast,
    /// `M⁻¹ (p − f) − (M⁻¹D) q̇`, summed term by term per row: shooting and Floquet by
    /// monodromy.
    Premultiplied,
}

/// The constant matrices of the first-order form of `M q̈ + D q̇ + f(q, t) = p(t)` on `n`
/// coordinates: `M⁻¹`, `D` and `M⁻¹D` (row-major `n × n`).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearPart {
    n: usize,
    mass_inverse: Vec<f64>,
    velocity: Vec<f64>,
    minv_d: Vec<f64>,
}

impl LinearPart {
    /// From the mass matrix `M` and the velocity matrix `D` (row-major `n × n`); `None` if
    /// `M` is singular.
    ///
    /// ```
    /// use rotordyn::numerics::integrate::second_order::LinearPart;
    /// let lp = LinearPart::new(&[2.0, 0.0, 0.0, 4.0], &[1.0, 0.5, -0.5, 1.0], 2).unwrap();
    /// assert_eq!(lp.mass_inverse(), &[0.5, 0.0, 0.0, 0.25]);
    /// assert_eq!(lp.minv_d(), &[0.5, 0.25, -0.125, 0.25]);
    /// ```
    pub fn new(mass: &[f64], velocity: &[f64], n: usize) -> Option<Self> {
        assert_eq!(mass.len(), n * n, "M must be n × n");
        assert_eq!(velocity.len(), n * n, "D must be n × n");
        let mass_inverse = crate::numerics::linalg::inverse(mass, n)?;
        let minv_d = (0..n * n)
            .map(|ij| {
                let (i, j) = (ij / n, ij % n);
                (0..n)
                    .map(|l| mass_inverse[i * n + l] * velocity[l * n + j])
                    .sum()
            })
            .collect();
        Some(LinearPart {
            n,
            mass_inverse,
            velocity: velocity.to_vec(),
            minv_d,
        })
    }

    /// The matrices of `system` (its current `M` and `D`); `None` if `M` is singular.
    pub fn of<S: SecondOrderSystem + ?Sized>(system: &S) -> Option<Self> {
        let n = system.dim();
        let mut m = vec![0.0; n * n];
        let mut d = vec![0.0; n * n];
        system.mass(&mut m);
        system.velocity_matrix(&mut d);
        Self::new(&m, &d, n)
    }

    /// Number of coordinates `n`.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// `M⁻¹` (row-major).
    pub fn mass_inverse(&self) -> &[f64] {
        &self.mass_inverse
    }

    /// The velocity matrix `D` (damping plus gyroscopic terms, row-major).
    pub fn velocity_matrix(&self) -> &[f64] {
        &self.velocity
    }

    /// `M⁻¹D` (row-major).
    pub fn minv_d(&self) -> &[f64] {
        &self.minv_d
    }

    /// The acceleration `q̈ = M⁻¹ (p − f − D q̇)` into `out`, summed in `order`; `load` holds
    /// `p` on entry and is used as scratch.
    #[inline(always)]
    pub fn acceleration(
        &self,
        order: Summation,
        load: &mut [f64],
        force: &[f64],
        v: &[f64],
        out: &mut [f64],
    ) {
        let n = self.n;
        let (minv, d, minv_d) = (&self.mass_inverse, &self.velocity, &self.minv_d);
        match order {
            Summation::LoadFirst => {
                for i in 0..n {
                    let dv: f64 = (0..n).map(|j| d[i * n + j] * v[j]).sum();
                    load[i] = load[i] - force[i] - dv;
                }
                for i in 0..n {
                    out[i] = (0..n).map(|j| minv[i * n + j] * load[j]).sum();
                }
            }
            Summation::ForceLast => {
                for i in 0..n {
                    let dv: f64 = (0..n).map(|j| d[i * n + j] * v[j]).sum();
                    load[i] -= dv + force[i];
                }
                for i in 0..n {
                    out[i] = (0..n).map(|j| minv[i * n + j] * load[j]).sum();
                }
            }
            Summation::Premultiplied => {
                for i in 0..n {
                    load[i] -= force[i];
                }
                for i in 0..n {
                    let mut a = 0.0;
                    for j in 0..n {
                        a += minv[i * n + j] * load[j] - minv_d[i * n + j] * v[j];
                    }
                    out[i] = a;
                }
            }
        }
    }

    /// Entry `(i, j)` of `M⁻¹K` for the tangent stiffness `k = ∂f/∂q` (row-major).
    #[inline(always)]
    pub fn minv_k_entry(&self, k: &[f64], i: usize, j: usize) -> f64 {
        let n = self.n;
        (0..n)
            .map(|l| self.mass_inverse[i * n + l] * k[l * n + j])
            .sum()
    }

    /// `M⁻¹K` (row-major) into `out` for the tangent stiffness `k = ∂f/∂q` (row-major).
    #[inline(always)]
    pub fn minv_times(&self, k: &[f64], out: &mut [f64]) {
        let n = self.n;
        for i in 0..n {
            for j in 0..n {
                out[i * n + j] = self.minv_k_entry(k, i, j);
            }
        }
    }

    /// Entry `i` of the lower half of `A [u; v]`, `−(M⁻¹K u + M⁻¹D v)_i`, for one tangent
    /// vector whose displacement and velocity entries are `u(l) = w[u0 + l·stride]` and
    /// `v(l) = w[v0 + l·stride]`; `minv_k` from [`LinearPart::minv_times`]. (The upper half
    /// of `A [u; v]` is `v` itself.)
    #[inline(always)]
    pub fn tangent_entry(
        &self,
        minv_k: &[f64],
        i: usize,
        w: &[f64],
        u0: usize,
        v0: usize,
        stride: usize,
    ) -> f64 {
        let n = self.n;
        let mk = &minv_k[i * n..i * n + n];
        let md = &self.minv_d[i * n..i * n + n];
        let mut a = -(mk[0] * w[u0] + md[0] * w[v0]);
        for l in 1..n {
            a -= mk[l] * w[u0 + l * stride] + md[l] * w[v0 + l * stride];
        }
        a
    }
}

/// A [`SecondOrderSystem`] as an [`OdeSystem`]: the state `[q, q̇]` (`2n`) and, when the
/// variational part is on, the fundamental matrix `Φ` after it (row-major `2n × 2n`, so
/// `2n + 4n²` unknowns). `M⁻¹`, `D` and `M⁻¹D` are precomputed ([`LinearPart`]) and scratch
/// space is held, so that `rhs` allocates nothing.
#[derive(Debug, Clone)]
pub struct FirstOrderForm<S: SecondOrderSystem> {
    system: S,
    n: usize,
    linear: LinearPart,
    summation: Summation,
    variational: bool,
    force: Vec<f64>,
    load: Vec<f64>,
    stiffness: Vec<f64>,
    minv_k: Vec<f64>,
    /// Number of right-hand-side (restoring-force) evaluations so far.
    pub force_evaluations: usize,
}

impl<S: SecondOrderSystem> FirstOrderForm<S> {
    /// Wraps `system` (state only, [`Summation::LoadFirst`]); panics if its mass matrix is
    /// singular (a programmer error: the model validates masses).
    ///
    /// ```
    /// use rotordyn::numerics::integrate::{FirstOrderForm, OdeSystem};
    /// use rotordyn::numerics::reference::Duffing;
    /// // q̈ + 0.1 q̇ + q + q³ = 0.2 cos t at rest at t = 0: ẏ = [0, 0.2]
    /// let mut form = FirstOrderForm::new(Duffing::new(1.0, 0.1, 1.0, 1.0, 0.2));
    /// let mut dy = [0.0; 2];
    /// form.rhs(0.0, &[0.0, 0.0], &mut dy);
    /// assert_eq!(dy, [0.0, 0.2]);
    /// ```
    pub fn new(system: S) -> Self {
        Self::with_summation(system, Summation::LoadFirst)
    }

    /// [`FirstOrderForm::new`] summing the acceleration in `summation`.
    pub fn with_summation(system: S, summation: Summation) -> Self {
        let n = system.dim();
        let linear = LinearPart::of(&system).expect("singular mass matrix");
        FirstOrderForm {
            system,
            n,
            linear,
            summation,
            variational: false,
            force: vec![0.0; n],
            load: vec![0.0; n],
            stiffness: vec![0.0; n * n],
            minv_k: vec![0.0; n * n],
            force_evaluations: 0,
        }
    }

    /// Recomputes `M⁻¹`, `D` and `M⁻¹D` after the system's parameters changed.
    pub fn refresh(&mut self) {
        self.linear = LinearPart::of(&self.system).expect("singular mass matrix");
    }

    /// Switches the variational part on or off (it changes [`OdeSystem::dim`]).
    pub fn set_variational(&mut self, on: bool) {
        self.variational = on;
    }

    /// Whether the variational part is integrated.
    pub fn variational(&self) -> bool {
        self.variational
    }

    /// The constant matrices.
    pub fn linear_part(&self) -> &LinearPart {
        &self.linear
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
        if self.variational {
            2 * self.n + 4 * self.n * self.n
        } else {
            2 * self.n
        }
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.force_evaluations += 1;
        let n = self.n;
        let nn = 2 * n;
        let (q, v) = (&y[..n], &y[n..nn]);
        if self.variational {
            self.system
                .restoring_force_and_stiffness(t, q, &mut self.force, &mut self.stiffness);
        } else {
            self.system.restoring_force(t, q, &mut self.force);
        }
        self.system.excitation(t, &mut self.load);
        dydt[..n].copy_from_slice(v);
        self.linear.acceleration(
            self.summation,
            &mut self.load,
            &self.force,
            v,
            &mut dydt[n..nn],
        );
        if !self.variational {
            return;
        }
        self.linear.minv_times(&self.stiffness, &mut self.minv_k);
        let phi = &y[nn..];
        let dphi = &mut dydt[nn..];
        // top rows: Φ̇_top = Φ_bottom; bottom rows: −M⁻¹K Φ_top − M⁻¹D Φ_bottom, column by column
        dphi[..n * nn].copy_from_slice(&phi[n * nn..]);
        for i in 0..n {
            for c in 0..nn {
                dphi[(n + i) * nn + c] =
                    self.linear
                        .tangent_entry(&self.minv_k, i, phi, c, n * nn + c, nn);
            }
        }
    }
}

/// A system that also evaluates on fixed-size arrays (`N` coordinates), for the fast path
/// [`FixedFirstOrderForm`].
pub trait FixedSizeSystem<const N: usize>: SecondOrderSystem {
    /// The restoring force `f(q, t)`, as [`SecondOrderSystem::restoring_force`].
    fn restoring_force_fixed(&self, t: f64, q: &[f64; N]) -> [f64; N];
    /// The excitation `p(t)`, as [`SecondOrderSystem::excitation`].
    fn excitation_fixed(&self, t: f64) -> [f64; N];
}

/// The fixed-size fast path of [`FirstOrderForm`] (state only, [`Summation::LoadFirst`]):
/// the same matrices from the same [`LinearPart`], held in arrays, and the same operation
/// order, so the two give bit-identical right-hand sides.
#[derive(Debug, Clone)]
pub struct FixedFirstOrderForm<S: FixedSizeSystem<N>, const N: usize> {
    system: S,
    mass_inverse: [[f64; N]; N],
    velocity: [[f64; N]; N],
    /// Number of right-hand-side evaluations so far.
    pub force_evaluations: usize,
}

impl<S: FixedSizeSystem<N>, const N: usize> FixedFirstOrderForm<S, N> {
    /// Wraps `system`; panics if its dimension is not `N` or its mass matrix is singular.
    pub fn new(system: S) -> Self {
        assert_eq!(system.dim(), N, "the system must have N coordinates");
        let mut form = FixedFirstOrderForm {
            system,
            mass_inverse: [[0.0; N]; N],
            velocity: [[0.0; N]; N],
            force_evaluations: 0,
        };
        form.refresh();
        form
    }

    /// Recomputes `M⁻¹` and `D` after the system's parameters changed.
    pub fn refresh(&mut self) {
        let linear = LinearPart::of(&self.system).expect("singular mass matrix");
        for i in 0..N {
            self.mass_inverse[i].copy_from_slice(&linear.mass_inverse()[N * i..N * i + N]);
            self.velocity[i].copy_from_slice(&linear.velocity_matrix()[N * i..N * i + N]);
        }
    }

    /// The wrapped system.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// The wrapped system, mutably; call [`FixedFirstOrderForm::refresh`] after changing `M`
    /// or `D`.
    pub fn system_mut(&mut self) -> &mut S {
        &mut self.system
    }
}

impl<S: FixedSizeSystem<N>, const N: usize> OdeSystem for FixedFirstOrderForm<S, N> {
    fn dim(&self) -> usize {
        2 * N
    }

    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.force_evaluations += 1;
        let q: &[f64; N] = y[..N].try_into().expect("state of 2N");
        let v: &[f64; N] = y[N..2 * N].try_into().expect("state of 2N");
        let f = self.system.restoring_force_fixed(t, q);
        let p = self.system.excitation_fixed(t);
        let mut load = [0.0; N];
        // sums from their first term (no `0.0 +`, which the compiler must keep for −0.0)
        for i in 0..N {
            let d = &self.velocity[i];
            let mut dv = d[0] * v[0];
            for j in 1..N {
                dv += d[j] * v[j];
            }
            load[i] = p[i] - f[i] - dv;
        }
        dydt[..N].copy_from_slice(v);
        for i in 0..N {
            let m = &self.mass_inverse[i];
            let mut a = m[0] * load[0];
            for j in 1..N {
                a += m[j] * load[j];
            }
            dydt[N + i] = a;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::reference::Duffing;

    /// A coupled two-coordinate system with a full mass and velocity matrix and a cubic
    /// spring, forced at `t`.
    #[derive(Clone)]
    struct Coupled;

    impl SecondOrderSystem for Coupled {
        fn dim(&self) -> usize {
            2
        }
        fn mass(&self, out: &mut [f64]) {
            out.copy_from_slice(&[2.0, 0.3, 0.3, 1.5]);
        }
        fn velocity_matrix(&self, out: &mut [f64]) {
            out.copy_from_slice(&[0.2, 0.7, -0.7, 0.1]);
        }
        fn restoring_force(&self, t: f64, q: &[f64], f: &mut [f64]) {
            let mut k = [0.0; 4];
            self.restoring_force_and_stiffness(t, q, f, &mut k);
        }
        fn restoring_force_and_stiffness(&self, _t: f64, q: &[f64], f: &mut [f64], k: &mut [f64]) {
            f[0] = 3.0 * q[0] - q[1] + q[0].powi(3);
            f[1] = -q[0] + 2.0 * q[1] + 0.5 * q[1].powi(3);
            k.copy_from_slice(&[3.0 + 3.0 * q[0] * q[0], -1.0, -1.0, 2.0 + 1.5 * q[1] * q[1]]);
        }
        fn excitation(&self, t: f64, p: &mut [f64]) {
            p[0] = 0.4 * t.cos();
            p[1] = 0.1 * t.sin();
        }
    }

    impl FixedSizeSystem<2> for Coupled {
        fn restoring_force_fixed(&self, t: f64, q: &[f64; 2]) -> [f64; 2] {
            let mut f = [0.0; 2];
            self.restoring_force(t, q, &mut f);
            f
        }
        fn excitation_fixed(&self, t: f64) -> [f64; 2] {
            let mut p = [0.0; 2];
            self.excitation(t, &mut p);
            p
        }
    }

    const Y: [f64; 4] = [0.31, -0.17, 0.9, 0.45];

    /// The three summation orders and the fixed-size path are one formula: M ẏ₂ + D q̇ + f = p
    /// to rounding; the fixed path equals `LoadFirst` bit for bit.
    #[test]
    fn summations_agree_and_reconstruct_the_equation() {
        let t = 0.7;
        let mut results = Vec::new();
        for order in [
            Summation::LoadFirst,
            Summation::ForceLast,
            Summation::Premultiplied,
        ] {
            let mut form = FirstOrderForm::with_summation(Coupled, order);
            let mut dy = [0.0; 4];
            form.rhs(t, &Y, &mut dy);
            assert_eq!(dy[..2], Y[2..]);
            // reconstruct: M a + D v + f − p = 0
            let (mut m, mut d, mut f, mut p) = ([0.0; 4], [0.0; 4], [0.0; 2], [0.0; 2]);
            Coupled.mass(&mut m);
            Coupled.velocity_matrix(&mut d);
            Coupled.restoring_force(t, &Y[..2], &mut f);
            Coupled.excitation(t, &mut p);
            for i in 0..2 {
                let r = (0..2)
                    .map(|j| m[2 * i + j] * dy[2 + j] + d[2 * i + j] * Y[2 + j])
                    .sum::<f64>()
                    + f[i]
                    - p[i];
                assert!(r.abs() < 1e-14, "order {order:?}: residual {r:e}");
            }
            results.push(dy);
        }
        for r in &results[1..] {
            for (a, b) in r.iter().zip(&results[0]) {
                assert!((a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1.0));
            }
        }
        let mut fixed = FixedFirstOrderForm::<Coupled, 2>::new(Coupled);
        let mut dy = [0.0; 4];
        fixed.rhs(t, &Y, &mut dy);
        assert_eq!(dy, results[0]);
    }

    /// The variational part is the Jacobian of the state part: each column of `Φ̇` at `Φ = I`
    /// equals the central finite difference of `ẏ` in that state direction.
    #[test]
    fn variational_part_is_the_finite_difference_jacobian() {
        let t = 1.3;
        let mut form = FirstOrderForm::with_summation(Coupled, Summation::Premultiplied);
        form.set_variational(true);
        assert_eq!(form.dim(), 4 + 16);
        let mut y = vec![0.0; 20];
        y[..4].copy_from_slice(&Y);
        for i in 0..4 {
            y[4 + 4 * i + i] = 1.0;
        }
        let mut dy = vec![0.0; 20];
        form.rhs(t, &y, &mut dy);
        let mut plain = FirstOrderForm::with_summation(Coupled, Summation::Premultiplied);
        let state = dy[..4].to_vec();
        let mut s = [0.0; 4];
        plain.rhs(t, &Y, &mut s);
        assert_eq!(
            state, s,
            "the state part does not depend on the variational switch"
        );
        let h = 1e-6;
        for c in 0..4 {
            let (mut yp, mut ym) = (Y, Y);
            yp[c] += h;
            ym[c] -= h;
            let (mut fp, mut fm) = ([0.0; 4], [0.0; 4]);
            plain.rhs(t, &yp, &mut fp);
            plain.rhs(t, &ym, &mut fm);
            for r in 0..4 {
                let fd = (fp[r] - fm[r]) / (2.0 * h);
                let a = dy[4 + 4 * r + c];
                assert!((fd - a).abs() < 1e-8, "A[{r}][{c}] = {a} vs {fd}");
            }
        }
    }

    /// A reference problem through the default form: the Duffing oscillator's `ẏ` by hand.
    #[test]
    fn duffing_by_hand() {
        let mut form = FirstOrderForm::new(Duffing::new(1.0, 0.1, 1.0, 1.0, 0.2));
        let mut dy = [0.0; 2];
        form.rhs(0.0, &[0.5, -0.2], &mut dy);
        assert!((dy[1] - (0.2 - 0.5 - 0.125 + 0.1 * 0.2)).abs() < 1e-15);
        assert_eq!(form.force_evaluations, 1);
    }
}
