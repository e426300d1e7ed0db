//! The steady state of the time-domain sweep against independent references: long
//! integrations (20 time constants of the slowest mode, then the envelope over a long record,
//! sampled finely on the dense output), exact linear responses, harmonic balance.
#![allow(clippy::needless_range_loop)]

use rotordyn::analysis::observe::Quiet;
use rotordyn::analysis::steady::{
    slowest_decay_rate, Method, Outcome, RunState, SteadyOptions, SteadyResult, SteadyStateRunner,
};
use rotordyn::analysis::sweep::{run_sweep, Direction, Start, SweepOptions};
use rotordyn::model::drive::{Drive, DrivenRotor};
use rotordyn::model::pair::Preload;
use rotordyn::model::system::BearingSpec;
use rotordyn::model::system::{RotorBearingSystem, Spin, SystemSpec};
use rotordyn::numerics::integrate::{Control, Dop853, Dop853Options, FirstOrderForm};
use std::f64::consts::PI;

/// The issue's case: a force preload of 200 N, point bearings, a given Kn, C = 200 N·s/m,
/// support vibration only ([0, 20, 0, 20, 10] m/s²), Ω̄ = 0.4.
fn issue_case(damping: f64, eccentricity: f64, spin_bar: f64) -> SystemSpec {
    let mut spec = SystemSpec::paper_default();
    if let BearingSpec::Ball(pair) = &mut spec.bearing {
        pair.preload = Preload::ForceN(200.0);
        pair.tilt = false;
        pair.bearing.kn_override_n_per_m1_5 = Some(12_668_488_220.378922);
    }
    spec.damping_n_s_m = damping;
    spec.unbalance_eccentricity_m = eccentricity;
    spec.support_acceleration_m_s2 = [0.0, 20.0, 0.0, 20.0, 10.0];
    spec.spin = Spin::Bar(spin_bar);
    spec
}

/// Independent reference: from rest, `decay_times` time constants of the slowest mode at
/// rtol 1e-10 with the plain first-order form, then the extremes over `record` seconds
/// sampled `per_second` times a second (and at every step end).
fn long_integration(
    system: &RotorBearingSystem,
    omega: f64,
    phase: f64,
    decay_times: f64,
    record: f64,
    samples: usize,
) -> [f64; 5] {
    let sys = DrivenRotor::new(
        system,
        Drive {
            support_frequency_rad_s: omega,
            support_phase_rad: phase,
            ..Drive::configured(system)
        },
    );
    let sigma = slowest_decay_rate(&sys, 0.0, &[0.0; 5]);
    let t_settle = decay_times / sigma;
    let mut form = FirstOrderForm::new(sys);
    let mut y = [0.0; 10];
    let mut dop = Dop853::new(
        10,
        Dop853Options {
            rtol: 1e-10,
            atol: 1e-16,
            max_steps: 100_000_000,
            ..Default::default()
        },
    );
    dop.integrate(&mut form, 0.0, &mut y, t_settle, |_| Control::Continue)
        .unwrap();
    let (mut lo, mut hi) = ([f64::INFINITY; 5], [f64::NEG_INFINITY; 5]);
    let dt = record / samples as f64;
    let mut next = 0usize;
    let mut buf = [0.0; 10];
    dop.integrate(&mut form, t_settle, &mut y, t_settle + record, |s| {
        while next <= samples {
            let ts = t_settle + next as f64 * dt;
            if ts > s.t() {
                break;
            }
            s.eval(ts, &mut buf);
            for i in 0..5 {
                lo[i] = lo[i].min(buf[i]);
                hi[i] = hi[i].max(buf[i]);
            }
            next += 1;
        }
        Control::Continue
    })
    .unwrap();
    std::array::from_fn(|i| hi[i] - lo[i])
}

/// `max_i |a_i − b_i| / max(b_i, floor · max_j b_j)`.
fn relative(a: &[f64; 5], b: &[f64; 5], floor: f64) -> f64 {
    let top = b.iter().copied().fold(0.0, f64::max);
    (0..5)
        .map(|i| (a[i] - b[i]).abs() / b[i].max(floor * top))
        .fold(0.0, f64::max)
}

fn show(r: &SteadyResult) -> String {
    format!(
        "{:?} {} windows {} error {:.2e} sim {:.3} s",
        r.outcome,
        r.diagnostics.method.as_str(),
        r.windows,
        r.diagnostics.error_estimate,
        r.simulated_s
    )
}

/// Support vibration only: every point of a continued sweep, solved by shooting, agrees with
/// a 20-time-constant integration from rest within 3e-3 of max(p2p, 5 % of the largest), and
/// its stated error bounds the actual one. C = 200 N·s/m (the issue's case) and 50 (light).
#[test]
fn periodic_points_match_a_long_integration() {
    for (damping, bars) in [
        (200.0, &[0.6, 0.8, 1.2, 1.8, 2.3, 2.5][..]),
        (50.0, &[0.8, 2.3][..]),
    ] {
        let system = RotorBearingSystem::new(&issue_case(damping, 0.0, 0.4)).unwrap();
        let w1 = system.omega1();
        let omegas: Vec<f64> = bars.iter().map(|b| b * w1).collect();
        let points = run_sweep(
            &system,
            &SweepOptions {
                omegas_rad_s: omegas.to_vec(),
                directions: [Direction::Up].to_vec(),
                start: Start::Continue,
                steady: SteadyOptions::default(),
                parallel: false,
                resume: Vec::new(),
            },
            &mut Quiet,
        )
        .expect("a valid sweep")
        .points;
        for (p, b) in points.iter().zip(bars) {
            let r = &p.result;
            let reference = long_integration(
                &system,
                r.omega_rad_s,
                r.end.support_phase,
                20.0,
                8.0 * 2.0 * PI / r.omega_rad_s,
                16_000,
            );
            let e = relative(&r.p2p_m, &reference, 0.05);
            eprintln!("C {damping} ω̄ {b}: {} | deviation {e:.2e}", show(r));
            assert_eq!(r.outcome, Outcome::Steady, "C {damping} ω̄ {b}");
            assert_eq!(r.diagnostics.method, Method::Shooting, "C {damping} ω̄ {b}");
            assert!(r.diagnostics.stability.unwrap().stable);
            assert!(
                e <= 3e-3,
                "C {damping} ω̄ {b}: {e:e}; {:?} vs {reference:?}",
                r.p2p_m
            );
            // the stated error bounds the actual one (with room for the reference's own)
            assert!(
                e <= 2.0 * r.diagnostics.error_estimate + 1e-4,
                "C {damping} ω̄ {b}: estimate {:e} vs actual {e:e}",
                r.diagnostics.error_estimate
            );
        }
    }
}

/// Both excitations at an irrational ratio (Ω̄ = 0.382): the torus envelope of the sweep
/// against the envelope of a long record (400 revolutions after 20 time constants); the
/// marched points obey the test and report the phase resolution they reached.
#[test]
fn torus_points_match_a_long_integration() {
    let system = RotorBearingSystem::new(&issue_case(200.0, 5e-6, 0.382)).unwrap();
    let w1 = system.omega1();
    let bars = [0.8, 2.5];
    let omegas: Vec<f64> = bars.iter().map(|b| b * w1).collect();
    let opts = SteadyOptions {
        phase_resolution_deg: 4.0,
        ..Default::default()
    };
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
    for (p, b) in points.iter().zip(bars) {
        let r = &p.result;
        let revolution = 2.0 * PI / system.spin();
        let reference = long_integration(
            &system,
            r.omega_rad_s,
            r.end.support_phase,
            20.0,
            400.0 * revolution,
            400 * 400,
        );
        let e = relative(&r.p2p_m, &reference, 0.05);
        eprintln!(
            "torus ω̄ {b}: {} resolution {:?} | deviation {e:.2e}",
            show(r),
            r.diagnostics.phase_resolution_deg
        );
        assert_eq!(r.outcome, Outcome::Steady, "ω̄ {b}");
        assert_eq!(r.diagnostics.method, Method::Torus);
        assert!(r.diagnostics.phase_resolution_deg.unwrap() <= 4.0);
        assert!(r.simulated_s >= r.diagnostics.min_time_s);
        assert!(e <= 3e-3, "ω̄ {b}: {e:e}; {:?} vs {reference:?}", r.p2p_m);
    }
}

/// Both excitations locked at ω = 2Ω: one orbit of the family (a single phase) against long
/// integrations at the same relative phase, for two phases; the envelope over the family
/// contains both and the spread says how much the phase matters.
#[test]
fn locked_family_matches_long_integrations_phase_by_phase() {
    let system = RotorBearingSystem::new(&issue_case(200.0, 5e-6, 0.4)).unwrap();
    let omega = 0.8 * system.omega1();
    let single = SteadyOptions {
        phase_resolution_deg: 360.0,
        ..Default::default()
    };
    let mut one = Vec::new();
    for psi in [0.0, 0.5 * PI] {
        let mut runner = SteadyStateRunner::new(&system, single);
        let start = RunState {
            support_phase: psi,
            ..RunState::rest(&system)
        };
        let r = runner.run(omega, &start);
        let reference = long_integration(
            &system,
            omega,
            psi,
            20.0,
            8.0 * 2.0 * PI / system.spin(),
            16_000,
        );
        let e = relative(&r.p2p_m, &reference, 0.05);
        eprintln!("locked ψ {psi:.3}: {} | deviation {e:.2e}", show(&r));
        assert_eq!(r.diagnostics.method, Method::Shooting);
        assert_eq!(r.diagnostics.phases, 1);
        assert!(e <= 3e-3, "ψ {psi}: {e:e}; {:?} vs {reference:?}", r.p2p_m);
        one.push(r.p2p_m);
    }
    let mut runner = SteadyStateRunner::new(&system, SteadyOptions::default());
    let family = runner.run(omega, &RunState::rest(&system));
    assert_eq!(family.diagnostics.method, Method::Shooting);
    assert_eq!(family.diagnostics.phases, 24);
    assert!((family.diagnostics.phase_resolution_deg.unwrap() - 15.0).abs() < 1e-9);
    for p in &one {
        for i in 0..5 {
            assert!(
                family.p2p_m[i] >= p[i] * (1.0 - 1e-3),
                "coord {i}: {:?} vs {p:?}",
                family.p2p_m
            );
        }
    }
    let spread = family.diagnostics.phase_spread.unwrap();
    let direct = relative(&one[0], &one[1], 0.05);
    eprintln!("family: spread {spread:.3e}, two phases differ by {direct:.3e}");
    assert!(
        spread >= 0.9 * direct && spread > 0.0,
        "{spread} vs {direct}"
    );
}
