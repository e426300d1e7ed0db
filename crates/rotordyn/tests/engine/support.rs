//! What the engine's integration tests share: the reference Duffing oscillator and its traced
//! primary resonance, the steady state of a second-order system by time integration (through
//! the engine's one first-order form, [`FirstOrderForm`]), and the variants of the paper's case
//! the tests run on.

use rotordyn::model::system::{BearingSpec, RotorBearingSystem, SystemSpec};
use rotordyn::numerics::continuation::{trace, Branch, ContinuationOptions, ObserverControl};
use rotordyn::numerics::hbm::harmonic_balance::HarmonicBalance;
use rotordyn::numerics::hbm::PeriodicallyForced;
use rotordyn::numerics::integrate::second_order::Summation;
use rotordyn::numerics::integrate::{Control, Dop853, Dop853Options, FirstOrderForm};
use rotordyn::numerics::reference::Duffing;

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
    // the engine's first-order form, summed as this helper always did
    let mut ode = FirstOrderForm::with_summation(system, Summation::ForceLast);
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

/// The paper's case without its unbalance: the support vibration alone drives it, so the
/// response is periodic at the support frequency.
pub fn support_only_spec() -> SystemSpec {
    let mut spec = SystemSpec::paper_default();
    spec.unbalance_eccentricity_m = 0.0;
    spec
}

/// [`support_only_spec`], assembled.
pub fn support_only() -> RotorBearingSystem {
    RotorBearingSystem::new(&support_only_spec()).unwrap()
}

/// The paper's rotor on linear bearings (radial 1.2e8 N/m, axial 4.0e7 N/m) with a support
/// damping of 3000 N s/m: a linear system with a closed-form response.
pub fn linear_spec() -> SystemSpec {
    let mut spec = SystemSpec::paper_default();
    spec.bearing = BearingSpec::Linear {
        radial_stiffness_n_m: 1.2e8,
        axial_stiffness_n_m: 4.0e7,
    };
    spec.damping_n_s_m = 3000.0;
    spec
}
