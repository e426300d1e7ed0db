//! Cost of the time-domain frequency response (issue: whole default up+down sweep under 30 s
//! wall on the 2-core machine).
//!
//! `cargo bench -p rotordyn --bench sweep` — `point*` groups take seconds; `default_sweep`
//! runs the embedded default sweep (ω̄ 0.2…7.0, 341 points, up and down in parallel) ten
//! times, about two to three minutes. Select with `-- point` or `-- default_sweep`.
//! `steady_point` is the steady-state issue's case (support vibration only, C = 200 N·s/m):
//! one point from rest, solved by shooting, to compare with
//! `python3 bench/python/long_run.py` (scipy integrating 20 time constants).

use criterion::{criterion_group, criterion_main, Criterion};
use rotordyn::analysis::observe::Quiet;
use rotordyn::analysis::steady::{RunState, SteadyOptions, SteadyStateRunner};
use rotordyn::analysis::sweep::{run_sweep, Direction, Start, SweepOptions};
use rotordyn::model::pair::Preload;
use rotordyn::model::system::{BearingSpec, RotorBearingSystem, Spin, SystemSpec};
use std::time::Duration;

fn points(c: &mut Criterion) {
    let system = RotorBearingSystem::new(&SystemSpec::paper_default()).expect("paper case");
    let w1 = system.omega1();
    let opts = SteadyOptions::default();
    let mut g = c.benchmark_group("point");
    g.sample_size(20).measurement_time(Duration::from_secs(8));
    // a typical continuation step of the default grid (Δω̄ = 0.02) off resonance
    let mut runner = SteadyStateRunner::new(&system, opts);
    let settled = runner.run(3.0 * w1, &RunState::rest(&system)).end;
    g.bench_function("continuation_step_3.00_to_3.02", |b| {
        b.iter(|| runner.run(3.02 * w1, &settled))
    });
    // near the main (soft) resonance of mode 3
    let settled = runner.run(2.2 * w1, &RunState::rest(&system)).end;
    g.bench_function("continuation_step_2.20_to_2.22", |b| {
        b.iter(|| runner.run(2.22 * w1, &settled))
    });
    // the scipy comparison's procedure: from rest
    let rest = RunState::rest(&system);
    g.bench_function("from_rest_0.5", |b| b.iter(|| runner.run(0.5 * w1, &rest)));
    g.bench_function("from_rest_3.0", |b| b.iter(|| runner.run(3.0 * w1, &rest)));
    g.finish();
}

/// The steady-state issue's case: 200 N preload, point bearings, given Kn, C = 200 N·s/m,
/// support vibration [0, 20, 0, 20, 10] m/s² only, Ω̄ = 0.4.
fn issue_case() -> SystemSpec {
    let mut spec = SystemSpec::paper_default();
    if let BearingSpec::Ball(pair) = &mut spec.bearing {
        pair.preload = Preload::ForceN(200.0);
        pair.tilt = false;
        pair.bearing.kn_override_n_per_m1_5 = Some(12_668_488_220.378922);
    }
    spec.damping_n_s_m = 200.0;
    spec.unbalance_eccentricity_m = 0.0;
    spec.support_acceleration_m_s2 = [0.0, 20.0, 0.0, 20.0, 10.0];
    spec.spin = Spin::Bar(0.4);
    spec
}

fn steady_point(c: &mut Criterion) {
    let system = RotorBearingSystem::new(&issue_case()).expect("issue case");
    let w1 = system.omega1();
    let rest = RunState::rest(&system);
    let mut runner = SteadyStateRunner::new(&system, SteadyOptions::default());
    let mut g = c.benchmark_group("steady_point");
    g.sample_size(30).measurement_time(Duration::from_secs(5));
    for bar in [0.8, 1.8, 2.5] {
        g.bench_function(format!("from_rest_{bar}"), |b| {
            b.iter(|| runner.run(bar * w1, &rest))
        });
    }
    g.finish();
}

fn default_sweep(c: &mut Criterion) {
    let system = RotorBearingSystem::new(&SystemSpec::paper_default()).expect("paper case");
    let w1 = system.omega1();
    let grid: Vec<f64> = (0..341)
        .map(|i| (0.2 + 6.8 * i as f64 / 340.0) * w1)
        .collect();
    let opts = SweepOptions {
        omegas_rad_s: grid,
        directions: vec![Direction::Up, Direction::Down],
        start: Start::Continue,
        steady: SteadyOptions::default(),
        parallel: true,
        resume: Vec::new(),
    };
    let mut g = c.benchmark_group("default_sweep");
    g.sample_size(10).measurement_time(Duration::from_secs(60));
    g.bench_function("up_and_down_341_points_parallel", |b| {
        b.iter(|| {
            run_sweep(&system, &opts, &mut Quiet)
                .expect("a valid sweep")
                .points
        })
    });
    g.finish();
}

criterion_group!(benches, points, steady_point, default_sweep);
criterion_main!(benches);
