use rotordyn::analysis::steady::{RunState, SteadyOptions, SteadyStateRunner};
use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
fn main() {
    let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    let z0 = s.reference_length_m();
    let mut opts = SteadyOptions::default();
    opts.max_windows = 60;
    let mut r = SteadyStateRunner::new(&s, opts);
    let mut st = RunState::rest(&s);
    for wb in [0.2, 0.2571, 0.3142, 0.5, 0.5571] {
        let t = std::time::Instant::now();
        let res = r.run(wb * s.omega1(), &st);
        st = res.end;
        let p: Vec<String> = res.p2p_m.iter().map(|v| format!("{:.4}", v / z0)).collect();
        let rm: Vec<String> = res.rms_m.iter().map(|v| format!("{:.4}", v / z0)).collect();
        println!(
            "{wb}: {:?} windows {} tw {:.4} sim {:.3}s rhs {} wall {:.3}s p2p/z0 {} rms {}",
            res.outcome,
            res.windows,
            res.window_s,
            res.simulated_s,
            res.rhs_evaluations,
            t.elapsed().as_secs_f64(),
            p.join(" "),
            rm.join(" ")
        );
    }
}
