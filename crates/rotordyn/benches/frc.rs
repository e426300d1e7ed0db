//! Harmonic balance with continuation: the Duffing example's curve and the rotor's frequency
//! response, case (a) (support vibration only, swept in ω̄ over the default range 0.2…7.0,
//! H = 15; target under 2 s).
//!
//! `cargo bench -p rotordyn --bench frc`.

use criterion::{criterion_group, criterion_main, Criterion};
use rotordyn::analysis::frc::{continue_frc, FrcOptions, FrcSweep};
use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
use rotordyn::numerics::continuation::{trace, ContinuationOptions, ObserverControl};
use rotordyn::numerics::hbm::HarmonicBalance;
use rotordyn::numerics::reference::Duffing;
use rotordyn::numerics::stability::hill::{hill_stability, HillOptions};
use std::time::Duration;

fn duffing(c: &mut Criterion) {
    let mut g = c.benchmark_group("duffing");
    g.sample_size(20);
    g.bench_function("curve_H7_with_hill", |b| {
        b.iter(|| {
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
                let _ = hill_stability(hb, &p.x, p.lambda, &HillOptions::default());
                n += 1;
                ObserverControl::Continue
            })
            .unwrap();
            n
        })
    });
    g.finish();
}

fn rotor(c: &mut Criterion) {
    let mut spec = SystemSpec::paper_default();
    spec.unbalance_eccentricity_m = 0.0;
    // radial support vibration: the axial 5 m/s² of the default makes the balls impact at the
    // axial resonance, where the periodic branch closes on itself (see the issue note)
    spec.support_acceleration_m_s2 = [0.0, 10.0, 0.0, 10.0, 0.0];
    let system = RotorBearingSystem::new(&spec).unwrap();
    let mut g = c.benchmark_group("rotor_frc_a");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    let no_stab = FrcOptions {
        harmonics: 15,
        stability: false,
        ..Default::default()
    };
    g.bench_function("H15_0.2_to_7.0_continuation", |b| {
        b.iter(|| {
            continue_frc(&system, FrcSweep::Frequency, &no_stab, |_| {})
                .unwrap()
                .points
                .len()
        })
    });
    let stab = FrcOptions {
        harmonics: 15,
        stability: true,
        stability_stride: 1,
        ..Default::default()
    };
    let strided = FrcOptions {
        harmonics: 15,
        stability: true,
        stability_stride: 4,
        ..Default::default()
    };
    g.bench_function("H15_0.2_to_7.0_with_hill_stride_4", |b| {
        b.iter(|| {
            continue_frc(&system, FrcSweep::Frequency, &strided, |_| {})
                .unwrap()
                .points
                .len()
        })
    });
    g.sample_size(10).measurement_time(Duration::from_secs(120));
    g.bench_function("H15_0.2_to_7.0_with_hill_every_point", |b| {
        b.iter(|| {
            continue_frc(&system, FrcSweep::Frequency, &stab, |_| {})
                .unwrap()
                .points
                .len()
        })
    });
    g.finish();
}

criterion_group!(benches, duffing, rotor);
criterion_main!(benches);
