use rotordyn::analysis::torus::*;
use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
use rotordyn::numerics::qphbm::Truncation;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let h1: usize = args.get(1).map_or(2, |s| s.parse().unwrap());
    let h2: usize = args.get(2).map_or(8, |s| s.parse().unwrap());
    let from: f64 = args.get(3).map_or(0.2, |s| s.parse().unwrap());
    let to: f64 = args.get(4).map_or(7.0, |s| s.parse().unwrap());
    let stab = args.get(5).map_or(false, |s| s == "1");
    let sys = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    let opts = TorusOptions { truncation: Truncation::Box { h1, h2 }, from_bar: from, to_bar: to, stability: stab, ..Default::default() };
    let z0 = sys.reference_length_m();
    let t = std::time::Instant::now();
    let curve = continue_torus(&sys, &opts, |p| {
        println!("{:4} seg{} w={:.4} yB={:.4} zA={:.4} res={:.1e} fine={:.1e} it={} share={:.1e} div={:.2e} piv={:.1e} {} err={:.1e} t={:.1}", p.index, p.segment, p.omega_rad_s / sys.omega1(), p.p2p_m[3] / z0, p.p2p_m[4] / z0, p.residual, p.fine_residual, p.iterations, p.harmonic_share, p.min_divisor_bar, p.pivot_ratio, p.quality.name(), p.envelope_error_m / z0, t.elapsed().as_secs_f64());
    }).unwrap();
    println!("points {} stop {:?} gaps {:?} coverage {} grid {:?} wall {:.1}", curve.points.len(), curve.stop, curve.gaps, curve.coverage, curve.grid, t.elapsed().as_secs_f64());
    for p in &curve.points { if p.stability_source == Some(StabilitySource::Lyapunov) { println!("w={:.4} stable={:?} lmax={:?} tc={:?}", p.omega_rad_s / sys.omega1(), p.stable, p.max_lyapunov, p.time_check); } }
    println!("changes {:?} wall {:.1}", curve.stability_changes, t.elapsed().as_secs_f64());
}
