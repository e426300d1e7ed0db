//! Helpers shared by the integration tests.
#![allow(dead_code)]

use rotordyn::numerics::continuation::{trace, Branch, ContinuationOptions, ObserverControl};
use rotordyn::numerics::hbm::harmonic_balance::HarmonicBalance;
use rotordyn::numerics::integrate::{Control, Dop853, Dop853Options, OdeSystem};
use rotordyn::numerics::reference::Duffing;
use rotordyn::numerics::{hbm::PeriodicallyForced, SecondOrderSystem};

/// The primary-resonance Duffing oscillator of the brief.
pub fn duffing() -> Duffing {
    Duffing::new(1.0, 0.05, 1.0, 0.1, 0.18)
}

/// Continues the Duffing primary resonance over `[0.5, 1.6]` with `h` harmonics.
pub fn duffing_branch(h: usize) -> (HarmonicBalance<Duffing>, Branch) {
    let mut hb = HarmonicBalance::new(duffing(), h, 2);
    let opts = ContinuationOptions {
        lambda_min: 0.5,
        lambda_max: 1.6,
        ds_initial: 0.01,
        ds_max: 0.05,
        ..Default::default()
    };
    let x0 = hb.linearized_guess(0.5).unwrap();
    let branch = trace(&mut hb, &x0, &opts, |_, _| ObserverControl::Continue).unwrap();
    (hb, branch)
}

/// `y = [q, q̇]`, `ẏ = [q̇, M⁻¹(p − D q̇ − f)]` for systems with diagonal... general `M`
/// (inverted here by Gauss–Jordan, small `n`).
pub struct FirstOrder<S: SecondOrderSystem> {
    pub system: S,
    n: usize,
    minv: Vec<f64>,
    d: Vec<f64>,
}

impl<S: SecondOrderSystem> FirstOrder<S> {
    pub fn new(system: S) -> Self {
        let n = system.dim();
        let mut m = vec![0.0; n * n];
        let mut d = vec![0.0; n * n];
        system.mass(&mut m);
        system.velocity_matrix(&mut d);
        let mf = faer::Mat::<f64>::from_fn(n, n, |i, j| m[i * n + j]);
        use faer::linalg::solvers::DenseSolveCore;
        let inv = mf.partial_piv_lu().inverse();
        let minv = (0..n * n).map(|k| inv[(k / n, k % n)]).collect();
        Self { system, n, minv, d }
    }
}

impl<S: SecondOrderSystem> OdeSystem for FirstOrder<S> {
    fn dim(&self) -> usize {
        2 * self.n
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.n;
        let mut f = vec![0.0; n];
        let mut p = vec![0.0; n];
        self.system.restoring_force(t, &y[..n], &mut f);
        self.system.excitation(t, &mut p);
        for i in 0..n {
            p[i] -= f[i] + (0..n).map(|j| self.d[i * n + j] * y[n + j]).sum::<f64>();
        }
        dy[..n].copy_from_slice(&y[n..]);
        for i in 0..n {
            dy[n + i] = (0..n).map(|j| self.minv[i * n + j] * p[j]).sum();
        }
    }
}

/// Integrates `periods` periods of `2π/Ω` from `y0` at `t = 0`, then returns the
/// peak-to-peak value of each coordinate over one more period (dense output, 2000 samples).
pub fn steady_state_peak_to_peak<S: PeriodicallyForced>(
    mut system: S,
    omega: f64,
    y0: &[f64],
    periods: usize,
) -> Vec<f64> {
    system.set_frequency(omega);
    let n = system.dim();
    let mut ode = FirstOrder::new(system);
    let period = 2.0 * std::f64::consts::PI / omega;
    let mut solver = Dop853::new(
        2 * n,
        Dop853Options {
            rtol: 1e-11,
            atol: 1e-12,
            ..Default::default()
        },
    );
    let mut y = y0.to_vec();
    let t1 = periods as f64 * period;
    solver
        .integrate(&mut ode, 0.0, &mut y, t1, |_| Control::Continue)
        .unwrap();
    let samples = 2000;
    let mut lo = vec![f64::INFINITY; n];
    let mut hi = vec![f64::NEG_INFINITY; n];
    let mut next = 0usize;
    let mut buf = vec![0.0; 2 * n];
    solver
        .integrate(&mut ode, t1, &mut y, t1 + period, |step| {
            while next <= samples {
                let t = t1 + period * next as f64 / samples as f64;
                if t > step.t() {
                    break;
                }
                step.eval(t, &mut buf);
                for i in 0..n {
                    lo[i] = lo[i].min(buf[i]);
                    hi[i] = hi[i].max(buf[i]);
                }
                next += 1;
            }
            Control::Continue
        })
        .unwrap();
    assert!(next >= samples, "dense sampling incomplete: {next}");
    hi.iter().zip(&lo).map(|(h, l)| h - l).collect()
}
