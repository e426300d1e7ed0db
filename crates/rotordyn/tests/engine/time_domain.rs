//! Time integration on the rotor: energy, exact linear responses, sweeps.
#![allow(clippy::needless_range_loop)]

use rotordyn::analysis::observe::Quiet;
use rotordyn::analysis::steady::{Failure, Outcome, RunState, SteadyOptions, SteadyStateRunner};
use rotordyn::analysis::sweep::{run_sweep, Direction, Start, SweepOptions};
use rotordyn::model::drive::DrivenRotor;
use rotordyn::model::system::{BearingSpec, RotorBearingSystem, Support, SystemSpec};
use rotordyn::numerics::integrate::{Control, Dop853, Dop853Options, FirstOrderForm};
use rotordyn::numerics::linalg::{mat_vec, Mat5};
use std::f64::consts::PI;

fn kinetic(m: &Mat5, v: &[f64]) -> f64 {
    let v5: [f64; 5] = v.try_into().unwrap();
    0.5 * v5
        .iter()
        .zip(mat_vec(m, &v5))
        .map(|(a, b)| a * b)
        .sum::<f64>()
}

/// No damping, no forcing: kinetic energy plus the bearings' elastic potential is conserved,
/// with the rotor spinning (gyroscopic forces do no work) and balls losing contact.
#[test]
fn energy_is_conserved_without_damping_and_forcing() {
    let mut spec = SystemSpec::paper_default();
    spec.damping_n_s_m = 0.0;
    spec.unbalance_eccentricity_m = 0.0;
    spec.support_acceleration_m_s2 = [0.0; 5];
    let system = RotorBearingSystem::new(&spec).unwrap();
    let pair = match system.support() {
        Support::Ball(p) => p.clone(),
        Support::Linear(_) => unreachable!(),
    };
    let z0 = pair.preload().axial_approach_m;
    let m = *system.mass_matrix();
    let energy =
        |y: &[f64]| kinetic(&m, &y[5..]) + pair.potential(&y[..5].try_into().unwrap(), 0.0);
    let y_init = [
        0.9 * z0,
        0.3 * z0,
        -0.6 * z0,
        0.7 * z0,
        1.2 * z0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    // the preload's own elastic energy is a constant: measure the vibration energy above it
    let base = pair.potential(&[0.0; 5], 0.0);
    let e0 = energy(&y_init) - base;
    let mut drifts = Vec::new();
    for rtol in [1e-9, 1e-12] {
        let mut y = y_init;
        let mut form = FirstOrderForm::new(DrivenRotor::configured(&system));
        let mut integrator = Dop853::new(
            10,
            Dop853Options {
                rtol,
                atol: 1e-16,
                ..Default::default()
            },
        );
        let mut worst: f64 = 0.0;
        let mut unloaded = false;
        integrator
            .integrate(&mut form, 0.0, &mut y, 0.03, |step| {
                worst = worst.max((energy(step.y()) - base - e0).abs() / e0);
                let (ua, _) = pair.local_displacements(&step.y()[..5].try_into().unwrap());
                unloaded |= pair
                    .bearing()
                    .ball_states(&ua, 0.0)
                    .iter()
                    .any(|b| b.load_n == 0.0);
                Control::Continue
            })
            .unwrap();
        assert!(unloaded, "the test should exercise contact loss");
        drifts.push(worst);
    }
    // an integration error, not a model inconsistency: it shrinks with the tolerance (a force
    // that is not the gradient of the potential would leave a drift that does not)
    assert!(
        drifts[1] < 5e-8,
        "relative energy drift {:e} at rtol 1e-12",
        drifts[1]
    );
    assert!(
        drifts[0] > 20.0 * drifts[1],
        "drift does not shrink with the tolerance: {drifts:?}"
    );
}

fn linear_spec(damping: f64, eccentricity: f64) -> SystemSpec {
    let mut spec = SystemSpec::paper_default();
    spec.bearing = BearingSpec::Linear {
        radial_stiffness_n_m: 1.2e8,
        axial_stiffness_n_m: 4.0e7,
    };
    spec.damping_n_s_m = damping;
    spec.unbalance_eccentricity_m = eccentricity;
    spec
}

/// Complex amplitude X of `(K − ω²M + iωD) X = F`, by Gaussian elimination in complex numbers
/// (10×10 real form).
fn frf(
    system: &RotorBearingSystem,
    omega: f64,
    force: [f64; 5],
    phase_force: [f64; 5],
) -> [(f64, f64); 5] {
    let m = system.mass_matrix();
    let d = system.velocity_matrix_at(system.spin());
    let k = system.statics().stiffness_n_m;
    // [A −B; B A] [xr; xi] = [fr; fi] with A = K − ω²M, B = ωD
    let mut a = vec![vec![0.0; 11]; 10];
    for i in 0..5 {
        for j in 0..5 {
            let re = k[i][j] - omega * omega * m[i][j];
            let im = omega * d[i][j];
            a[i][j] = re;
            a[i][j + 5] = -im;
            a[i + 5][j] = im;
            a[i + 5][j + 5] = re;
        }
        a[i][10] = force[i];
        a[i + 5][10] = phase_force[i];
    }
    for c in 0..10 {
        let p = (c..10)
            .max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs()))
            .unwrap();
        a.swap(c, p);
        for r in 0..10 {
            if r != c {
                let f = a[r][c] / a[c][c];
                for k in c..11 {
                    a[r][k] -= f * a[c][k];
                }
            }
        }
    }
    std::array::from_fn(|i| (a[i][10] / a[i][i], a[i + 5][10] / a[i + 5][i + 5]))
}

/// Support vibration only on linear springs: the steady peak-to-peak equals twice the modulus
/// of the exact frequency response, at every point of a continued sweep.
#[test]
fn linear_steady_state_equals_the_exact_frf() {
    let system = RotorBearingSystem::new(&linear_spec(3000.0, 0.0)).unwrap();
    let w1 = system.omega1();
    let opts = SteadyOptions {
        rtol: 1e-10,
        atol: 1e-15,
        tolerance: 1e-7,
        max_windows: 400,
        ..Default::default()
    };
    let omegas: Vec<f64> = [0.4, 0.9, 1.0, 1.7, 2.9].iter().map(|x| x * w1).collect();
    let points = run_sweep(
        &system,
        &SweepOptions {
            omegas_rad_s: omegas.to_vec(),
            directions: [Direction::Up].to_vec(),
            start: Start::Continue,
            steady: opts,
            parallel: false,
            resume: Vec::new(),
        },
        &mut Quiet,
    )
    .expect("a valid sweep")
    .points;
    let f = mat_vec(
        system.mass_matrix(),
        &system.spec().support_acceleration_m_s2,
    );
    for p in &points {
        assert_eq!(
            p.result.outcome,
            Outcome::Steady,
            "ω = {}",
            p.result.omega_rad_s
        );
        // Q = F sin ωt = Im(F e^{iωt}): X solves with right-hand side F (imaginary part carried
        // by the phase; the modulus is what p2p sees)
        let x = frf(&system, p.result.omega_rad_s, f, [0.0; 5]);
        for i in 0..5 {
            let exact = 2.0 * (x[i].0.hypot(x[i].1));
            let got = p.result.p2p_m[i];
            assert!(
                (got - exact).abs() <= 1e-5 * exact.max(1e-12),
                "coord {i} at ω/ω₁ = {}: {got:e} vs {exact:e}",
                p.result.omega_rad_s / w1
            );
        }
    }
}

/// Both excitations on linear springs with ω = 2Ω (periodic): the peak-to-peak of one orbit
/// (a single relative phase) equals that of the exact superposition of the two harmonic
/// responses, sampled finely; and the envelope over the family of relative phases equals the
/// envelope of the exact superpositions over the same phases.
#[test]
fn linear_joint_response_is_the_superposition_of_both_frfs() {
    let system = RotorBearingSystem::new(&linear_spec(3000.0, 2e-5)).unwrap();
    let spin = system.spin();
    let omega = 2.0 * spin;
    let g = system.rotor().geometry().clone();
    let s = g.disk_position_m / g.shaft_length_m;
    let me = g.disk_mass_kg * 2e-5 * spin * spin;
    // unbalance: Q = me [(1−s) cos Ωt, (1−s) sin Ωt, s cos, s sin, 0] = Re(U e^{iΩt}), U = me[(1−s), −i(1−s), s, −is, 0]
    let xu = frf(
        &system,
        spin,
        [me * (1.0 - s), 0.0, me * s, 0.0, 0.0],
        [0.0, -me * (1.0 - s), 0.0, -me * s, 0.0],
    );
    // support: M A sin(ωt + ψ) = Re(−i e^{iψ} M A e^{iωt})
    let fa = mat_vec(
        system.mass_matrix(),
        &system.spec().support_acceleration_m_s2,
    );
    let xs = frf(&system, omega, [0.0; 5], fa.map(|v| -v));
    // extremes of the exact superposition with the support phase ψ
    let exact = |psi: f64| -> ([f64; 5], [f64; 5]) {
        let (c, sn) = (psi.cos(), psi.sin());
        let (mut lo, mut hi) = ([f64::INFINITY; 5], [f64::NEG_INFINITY; 5]);
        for i in 0..5 {
            let (re, im) = (xs[i].0 * c - xs[i].1 * sn, xs[i].0 * sn + xs[i].1 * c);
            for k in 0..100_000 {
                let t = k as f64 / 100_000.0 * 2.0 * PI / spin;
                let v = xu[i].0 * (spin * t).cos() - xu[i].1 * (spin * t).sin()
                    + re * (omega * t).cos()
                    - im * (omega * t).sin();
                lo[i] = lo[i].min(v);
                hi[i] = hi[i].max(v);
            }
        }
        (lo, hi)
    };
    for (resolution, phases) in [(360.0, 1), (15.0, 24)] {
        let opts = SteadyOptions {
            rtol: 1e-10,
            atol: 1e-15,
            tolerance: 1e-7,
            max_windows: 400,
            phase_resolution_deg: resolution,
            ..Default::default()
        };
        let mut runner = SteadyStateRunner::new(&system, opts);
        let r = runner.run(omega, &RunState::rest(&system));
        assert_eq!(r.outcome, Outcome::Steady);
        assert_eq!(r.diagnostics.phases, phases);
        let (mut lo, mut hi) = ([f64::INFINITY; 5], [f64::NEG_INFINITY; 5]);
        for j in 0..phases {
            let (l, h) = exact(j as f64 * 2.0 * PI / phases as f64);
            for i in 0..5 {
                lo[i] = lo[i].min(l[i]);
                hi[i] = hi[i].max(h[i]);
            }
        }
        for i in 0..5 {
            let want = hi[i] - lo[i];
            assert!(
                (r.p2p_m[i] - want).abs() <= 1e-5 * want,
                "{phases} phases, coord {i}: {:e} vs {want:e}",
                r.p2p_m[i]
            );
        }
    }
}

#[test]
fn sweeps_do_not_depend_on_threads_and_go_on_after_a_failure() {
    let system = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    let w1 = system.omega1();
    let omegas: Vec<f64> = [0.6, 0.8, 1.3].iter().map(|x| x * w1).collect();
    let opts = SteadyOptions::default();
    let dirs = [Direction::Up, Direction::Down];
    let a = run_sweep(
        &system,
        &SweepOptions {
            omegas_rad_s: omegas.to_vec(),
            directions: dirs.to_vec(),
            start: Start::Continue,
            steady: opts,
            parallel: true,
            resume: Vec::new(),
        },
        &mut Quiet,
    )
    .expect("a valid sweep")
    .points;
    let b = run_sweep(
        &system,
        &SweepOptions {
            omegas_rad_s: omegas.to_vec(),
            directions: dirs.to_vec(),
            start: Start::Continue,
            steady: opts,
            parallel: false,
            resume: Vec::new(),
        },
        &mut Quiet,
    )
    .expect("a valid sweep")
    .points;
    assert_eq!(a.len(), 6);
    for (x, y) in a.iter().zip(&b) {
        assert_eq!((x.direction, x.index), (y.direction, y.index));
        assert_eq!(x.result, y.result);
    }
    // a bound far below the response fails every point, and the sweep still covers the grid
    let tight = SteadyOptions {
        displacement_bound_m: 1e-9,
        ..opts
    };
    let c = run_sweep(
        &system,
        &SweepOptions {
            omegas_rad_s: omegas.to_vec(),
            directions: [Direction::Up].to_vec(),
            start: Start::Continue,
            steady: tight,
            parallel: false,
            resume: Vec::new(),
        },
        &mut Quiet,
    )
    .expect("a valid sweep")
    .points;
    assert_eq!(c.len(), 3);
    for p in &c {
        match &p.result.outcome {
            Outcome::Failed(
                f @ Failure::BeyondBound {
                    value_m, bound_m, ..
                },
            ) => {
                assert!(value_m.abs() > *bound_m, "{f}");
                assert!(f.to_string().contains("beyond the bound"), "{f}");
            }
            o => panic!("expected a failure, got {o:?}"),
        }
    }
}

/// Ball bearings at a support acceleration small enough for the linearisation to hold: the
/// steady p2p of a continued sweep, with the default steady-state settings (tighter atol for
/// the nanometre amplitudes), equals twice the modulus of the linearised FRF to 1e-4.
#[test]
fn small_amplitude_response_equals_the_linearised_frf() {
    let mut spec = SystemSpec::paper_default();
    spec.unbalance_eccentricity_m = 0.0;
    spec.support_acceleration_m_s2 = [0.0, 2e-3, 0.0, 1e-3, 1e-3];
    let system = RotorBearingSystem::new(&spec).unwrap();
    let w1 = system.omega1();
    let opts = SteadyOptions {
        atol: 1e-20,
        ..Default::default()
    };
    let bars = [0.5, 1.0, 2.2, 3.0, 5.6];
    let omegas: Vec<f64> = bars.iter().map(|x| x * w1).collect();
    let points = run_sweep(
        &system,
        &SweepOptions {
            omegas_rad_s: omegas.to_vec(),
            directions: [Direction::Up].to_vec(),
            start: Start::Continue,
            steady: opts,
            parallel: false,
            resume: Vec::new(),
        },
        &mut Quiet,
    )
    .expect("a valid sweep")
    .points;
    let f = mat_vec(system.mass_matrix(), &spec.support_acceleration_m_s2);
    for p in &points {
        assert_eq!(p.result.outcome, Outcome::Steady);
        let x = frf(&system, p.result.omega_rad_s, f, [0.0; 5]);
        let exact: [f64; 5] = std::array::from_fn(|i| 2.0 * x[i].0.hypot(x[i].1));
        let top = exact.iter().copied().fold(0.0, f64::max);
        for i in 0..5 {
            let got = p.result.p2p_m[i];
            assert!(
                (got - exact[i]).abs() <= 1e-4 * exact[i].max(0.05 * top),
                "coord {i} at ω̄ = {}: {got:e} vs {:e}",
                p.result.omega_rad_s / w1,
                exact[i]
            );
        }
    }
}
