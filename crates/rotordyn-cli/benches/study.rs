//! What a study adds to its analyses: a 25-point `modes` study (validation of every point, one
//! child process per point, the files), against 25 runs of `rotordyn modes` by hand; and the
//! merge of the same study in 5 shards.
//!
//! `cargo bench -p rotordyn-cli --bench study -- --warm-up-time 1 --measurement-time 5`

use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;
use std::process::{Command, Stdio};

const STUDY: &str = "[study]\nanalysis = \"modes\"\n[study.vary]\n\
                     \"rotor.disk_mass_kg\" = { from = 8.0, to = 12.0, points = 5 }\n\
                     \"excitation.spin_bar\" = { from = 0.0, to = 1.0, points = 5 }\n";

fn rotordyn(args: &[&str], dir: &Path) {
    let status = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("run rotordyn");
    assert!(status.success(), "rotordyn {args:?}");
}

fn study(c: &mut Criterion) {
    let dir = std::env::temp_dir().join("rotordyn-bench-study");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("s.toml"), STUDY).unwrap();
    let mut g = c.benchmark_group("study");
    g.sample_size(10);
    g.bench_function("modes_25_points", |b| {
        b.iter(|| rotordyn(&["study", "s.toml", "--out", "one", "--quiet"], &dir))
    });
    g.bench_function("modes_25_by_hand", |b| {
        b.iter(|| {
            for k in 0..25 {
                let m = format!("rotor.disk_mass_kg={}", 8.0 + (k / 5) as f64);
                let s = format!("excitation.spin_bar={}", 0.25 * (k % 5) as f64);
                rotordyn(
                    &["modes", "--format", "csv", "--set", &m, "--set", &s],
                    &dir,
                );
            }
        })
    });
    for i in 1..=5 {
        let shard = format!("{i}/5");
        rotordyn(
            &["study", "s.toml", "--out", "sharded", "--shard", &shard],
            &dir,
        );
    }
    g.bench_function("merge_5_shards", |b| {
        b.iter(|| rotordyn(&["merge", "sharded"], &dir))
    });
    g.finish();
}

criterion_group!(benches, study);
criterion_main!(benches);
