//! Cost of the bearing reactions of the preloaded pair (issue: < 150 ns for K(q), < 400 ns for
//! K(q) with its tangent stiffness, both bearings, on the 2-core CI machine).
//!
//! Run: `cargo bench -p rotordyn --bench bearing`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rotordyn::model::pair::{PairSpec, PreloadedPair};

fn bench(c: &mut Criterion) {
    let pair = PreloadedPair::new(&PairSpec::paper(), 0.5).expect("paper pair");
    let z0 = pair.preload().axial_approach_m;
    // A displaced state with some balls unloaded, as met in a resonance.
    let q = [0.6 * z0, -0.3 * z0, 0.2 * z0, 0.5 * z0, 0.1 * z0];
    let mut g = c.benchmark_group("preloaded_pair_paper");
    g.bench_function("force", |b| {
        b.iter(|| pair.force(black_box(&q), black_box(0.0)))
    });
    g.bench_function("force_and_stiffness", |b| {
        b.iter(|| pair.force_and_stiffness(black_box(&q), black_box(0.0)))
    });
    g.bench_function("force_rotating_cage", |b| {
        b.iter(|| pair.force(black_box(&q), black_box(0.37)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
