//! The quasi-periodic torus of the default case: the joint excitation (Ω̄ = 0.5, unbalance
//! 5 µm, support vibration [0, 10, 0, 10, 5] m/s²) continued over ω̄ 0.2…7.0 with the default
//! harmonic set (box |k₁| ≤ 2, |k₂| ≤ 8), conditioning and envelope at every point, and
//! stability by Lyapunov exponents (strided, bisected where the verdict changes) with the time
//! checks; and the smooth part 0.2…0.9 alone; and the Lyapunov exponents alone at eight
//! points (`stability_8_points`, the part of the curve's time the variational integrations
//! take). Target: the default curve under 60 s on two cores.
//!
//! `cargo bench -p rotordyn --bench torus -- --sample-size 10` (the curve statistics are printed
//! once to standard error).

use criterion::{criterion_group, criterion_main, Criterion};
use rotordyn::analysis::observe::Quiet;
use rotordyn::analysis::torus::{
    torus_study, Quality, StabilitySource, TorusCurve, TorusOptions, TorusSolver, TorusStudy,
};
use rotordyn::model::system::{RotorBearingSystem, SystemSpec};

fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

static STATISTICS: std::sync::Once = std::sync::Once::new();

/// The default curve's statistics on standard error.
fn print_statistics(curve: &TorusCurve) {
    let pts = &curve.points;
    eprintln!(
        "default QP curve: {} points, {} harmonics ({}), grid {:?}, coverage {:.4}, gaps {:?}, \
         stop {:?}; Lyapunov evaluated at {} points, {} unstable; quality ok {}, truncated {}, \
         aliased {}; residual median {:.2e} max {:.2e}; fine-grid residual median {:.2e} max \
         {:.2e}; shell share median {:.2e} max {:.2e}; iterations median {}",
        pts.len(),
        pts[0].harmonics,
        curve.truncation,
        curve.grid,
        curve.coverage,
        curve.gaps,
        curve.stop,
        pts.iter()
            .filter(|p| p.stability_source == Some(StabilitySource::Lyapunov))
            .count(),
        pts.iter().filter(|p| p.stable == Some(false)).count(),
        pts.iter().filter(|p| p.quality == Quality::Ok).count(),
        pts.iter()
            .filter(|p| p.quality == Quality::Truncated)
            .count(),
        pts.iter().filter(|p| p.quality == Quality::Aliased).count(),
        median(pts.iter().map(|p| p.residual).collect()),
        pts.iter().map(|p| p.residual).fold(0.0, f64::max),
        median(pts.iter().map(|p| p.fine_residual).collect()),
        pts.iter().map(|p| p.fine_residual).fold(0.0, f64::max),
        median(pts.iter().map(|p| p.harmonic_share).collect()),
        pts.iter().map(|p| p.harmonic_share).fold(0.0, f64::max),
        median(pts.iter().map(|p| p.iterations as f64).collect()),
    );
}

fn torus(c: &mut Criterion) {
    let system = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    let opts = TorusOptions::default();
    let study = TorusStudy::continuation(opts.clone());
    let mut g = c.benchmark_group("torus");
    g.sample_size(10);
    // statistics of the default curve, once, and only when this bench is selected
    g.bench_function("default_qp_curve", |b| {
        STATISTICS
            .call_once(|| print_statistics(&torus_study(&system, &study, &mut Quiet).unwrap()));
        b.iter(|| torus_study(&system, &study, &mut Quiet).unwrap())
    });
    let smooth = TorusStudy::continuation(TorusOptions {
        to_bar: 0.9,
        ..opts.clone()
    });
    g.bench_function("qp_curve_0.2_to_0.9", |b| {
        b.iter(|| torus_study(&system, &smooth, &mut Quiet).unwrap())
    });
    g.finish();
}

/// Stability alone at a representative set of points of the default curve (below, at and
/// above the resonances, both sides of ω = 2Ω): the Lyapunov exponents of the torus with the
/// default settings, the part of the curve's time the variational integrations take.
fn stability(c: &mut Criterion) {
    let system = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    let opts = TorusOptions {
        stability: false,
        ..TorusOptions::default()
    };
    let bars = [0.3, 0.6, 0.9, 1.2, 2.0, 3.0, 4.5, 6.5];
    let curve = torus_study(
        &system,
        &TorusStudy::points(opts.clone(), &bars),
        &mut Quiet,
    )
    .unwrap();
    let mut solver = TorusSolver::new(&system, &opts).unwrap();
    let spectra: Vec<_> = curve.points.iter().map(|p| solver.lyapunov(p)).collect();
    eprintln!(
        "stability points (ω̄, largest exponent 1/s, strobes, rhs evaluations): {:?}",
        bars.iter()
            .zip(&spectra)
            .map(|(b, s)| (b, s.as_ref().map(|s| (s.max, s.strobes, s.rhs_evaluations))))
            .collect::<Vec<_>>()
    );
    let mut g = c.benchmark_group("torus");
    g.sample_size(10);
    g.bench_function("stability_8_points", |b| {
        b.iter(|| {
            curve
                .points
                .iter()
                .map(|p| solver.lyapunov(p))
                .collect::<Vec<_>>()
        })
    });
    g.finish();
}

criterion_group!(benches, torus, stability);
criterion_main!(benches);
