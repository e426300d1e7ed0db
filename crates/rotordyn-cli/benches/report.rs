//! The whole default report, as a user runs it (`rotordyn report` on the embedded default):
//! target under 90 s on the 2-core machine.
//!
//! `cargo bench -p rotordyn-cli --bench report` — ten runs, about four minutes.

use criterion::{criterion_group, criterion_main, Criterion};
use std::process::Command;
use std::time::Duration;

fn report(c: &mut Criterion) {
    let out = std::env::temp_dir().join("rotordyn-bench-report");
    let mut g = c.benchmark_group("report");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(240))
        .warm_up_time(Duration::from_secs(1));
    g.bench_function("default_report", |b| {
        b.iter(|| {
            let status = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
                .args(["report", "--quiet", "--out"])
                .arg(&out)
                .stdout(std::process::Stdio::null())
                .status()
                .expect("run rotordyn");
            assert!(status.success());
        })
    });
    g.finish();
}

criterion_group!(benches, report);
criterion_main!(benches);
