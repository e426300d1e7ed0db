//! Harmonic balance with continuation: the Duffing example's curve (H = 7, 192 points) with
//! stability at every point; the unbalance response on linear bearings (a linear FRC); the
//! rotor's frequency response, case (a) (support vibration only, ω̄ 0.2…7.0, H = 15) with
//! and without stability at every point.
//!
//! `cargo bench -p rotordyn --bench frc` (targets: Duffing < 10 ms, linear < 100 ms,
//! rotor with stability < 2 s).

use criterion::{criterion_group, criterion_main, Criterion};
use rotordyn::analysis::frc::{continue_frc_observed, FrcOptions, FrcSweep, StabilityMethod};
use rotordyn::analysis::observe::Quiet;
use rotordyn::model::system::{BearingSpec, RotorBearingSystem, SystemSpec};
use rotordyn::numerics::continuation::{trace, ContinuationOptions, ObserverControl};
use rotordyn::numerics::hbm::HarmonicBalance;
use rotordyn::numerics::reference::Duffing;
use rotordyn::numerics::stability::hbm_floquet::{hbm_floquet, HbmFloquetOptions};
use rotordyn::numerics::stability::hill::{hill_stability, HillOptions};
use std::time::Duration;

/// The Duffing curve of `examples/duffing.rs`, with `stability` called on every point.
fn duffing_curve(stability: impl Fn(&mut HarmonicBalance<Duffing>, &[f64], f64) -> bool) -> usize {
    let mut hb = HarmonicBalance::new(Duffing::new(1.0, 0.05, 1.0, 0.1, 0.18), 7, 2);
    let opts = ContinuationOptions {
        lambda_min: 0.5,
        lambda_max: 1.6,
        ds_initial: 0.01,
        ds_max: 0.05,
        ..Default::default()
    };
    let x0 = hb.linearized_guess(0.5).unwrap();
    let mut n = 0;
    trace(&mut hb, &x0, &opts, |hb, p| {
        n += usize::from(stability(hb, &p.x, p.lambda));
        ObserverControl::Continue
    })
    .unwrap();
    n
}

fn duffing(c: &mut Criterion) {
    let mut g = c.benchmark_group("duffing");
    g.sample_size(20);
    g.bench_function("curve_H7_with_monodromy_stability", |b| {
        b.iter(|| {
            duffing_curve(|hb, x, w| {
                hbm_floquet(hb, x, w, &HbmFloquetOptions::default())
                    .map(|s| s.stable)
                    .unwrap_or(false)
            })
        })
    });
    g.bench_function("curve_H7_with_hill", |b| {
        b.iter(|| {
            duffing_curve(|hb, x, w| {
                hill_stability(hb, x, w, &HillOptions::default())
                    .map(|s| s.stable)
                    .unwrap_or(false)
            })
        })
    });
    g.finish();
}

/// The unbalance response on linear bearings of the issue: kr 3e7, ka 6e7, C 500,
/// a = 1e-5 m, no support vibration, Ω̄ 0.2…2.5, H = 15, stability at every point.
fn linear(c: &mut Criterion) {
    let mut spec = SystemSpec::paper_default();
    spec.bearing = BearingSpec::Linear {
        radial_stiffness_n_m: 3e7,
        axial_stiffness_n_m: 6e7,
    };
    spec.damping_n_s_m = 500.0;
    spec.unbalance_eccentricity_m = 1e-5;
    spec.support_acceleration_m_s2 = [0.0; 5];
    let system = RotorBearingSystem::new(&spec).unwrap();
    let opts = FrcOptions {
        from_bar: 0.2,
        to_bar: 2.5,
        ..Default::default()
    };
    let mut g = c.benchmark_group("linear_unbalance_frc");
    g.sample_size(20);
    g.bench_function("H15_spin_0.2_to_2.5_with_stability", |b| {
        b.iter(|| {
            continue_frc_observed(&system, FrcSweep::Spin, &opts, &mut Quiet)
                .unwrap()
                .points
                .len()
        })
    });
    g.finish();
}

fn rotor(c: &mut Criterion) {
    let mut spec = SystemSpec::paper_default();
    spec.unbalance_eccentricity_m = 0.0;
    // radial support vibration: the axial 5 m/s² of the default makes the balls impact at
    // the axial resonance
    spec.support_acceleration_m_s2 = [0.0, 10.0, 0.0, 10.0, 0.0];
    let system = RotorBearingSystem::new(&spec).unwrap();
    let mut g = c.benchmark_group("rotor_frc_a");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    let run = |opts: &FrcOptions| {
        continue_frc_observed(&system, FrcSweep::Frequency, opts, &mut Quiet)
            .unwrap()
            .points
            .len()
    };
    let no_stab = FrcOptions {
        harmonics: 15,
        stability: false,
        ..Default::default()
    };
    g.bench_function("H15_0.2_to_7.0_continuation", |b| b.iter(|| run(&no_stab)));
    let every = FrcOptions {
        harmonics: 15,
        stability: true,
        stability_method: StabilityMethod::Monodromy,
        stability_stride: 1,
        ..Default::default()
    };
    g.bench_function("H15_0.2_to_7.0_with_monodromy_every_point", |b| {
        b.iter(|| run(&every))
    });
    g.finish();
}

criterion_group!(benches, duffing, linear, rotor);
criterion_main!(benches);
