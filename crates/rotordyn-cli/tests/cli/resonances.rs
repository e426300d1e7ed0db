//! `rotordyn resonances` on the embedded default (the paper's case), run once for the whole
//! binary: its resonances pinned by their labels (mode, order, kind), not by their digits, and
//! the evidence each carries.

use crate::support::{bin, tempdir};
use serde_json::Value;
use std::path::PathBuf;
use std::sync::OnceLock;

struct Run {
    _dir: tempfile::TempDir,
    out: PathBuf,
    json: Value,
}

fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = tempdir();
        let out = bin()
            .args(["resonances", "--format", "json", "--quiet", "--out", "r"])
            .current_dir(dir.path())
            .output()
            .expect("run rotordyn");
        assert!(
            out.status.success(),
            "resonances failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let json = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
        Run {
            out: dir.path().join("r"),
            _dir: dir,
            json,
        }
    })
}

fn named() -> &'static [Value] {
    run().json["resonances"].as_array().unwrap()
}

/// The named resonance with `kind`, order `n`, spin multiple `m` and a mode among `modes`.
fn find(kind: &str, n: u64, m: i64, modes: &[u64]) -> Option<&'static Value> {
    named().iter().find(|r| {
        r["kind"] == kind
            && r["n"] == n
            && r["m_spin"] == m
            && modes.iter().any(|k| r["mode"] == *k)
    })
}

fn expect(kind: &str, n: u64, m: i64, modes: &[u64], what: &str) -> &'static Value {
    find(kind, n, m, modes).unwrap_or_else(|| {
        let labels: Vec<&str> = named().iter().filter_map(|r| r["label"].as_str()).collect();
        panic!("{what} not named; the resonances are {labels:?}")
    })
}

// modes 2 and 3 (backward and forward cylindrical) are 1 % apart, within their damping width:
// the planar support vibration drives both, and a label may name either
const CYL: [u64; 2] = [2, 3];

#[test]
fn the_main_resonances_are_named_with_their_character() {
    let axial = expect("main", 1, 0, &[1], "ω̄1");
    assert_eq!(axial["shape"], "axial");
    assert_eq!(axial["character"], "hard", "{axial}");
    let cyl = expect("main", 1, 0, &CYL, "ω̄3");
    assert_eq!(cyl["character"], "soft", "{cyl}");
    assert_eq!(cyl["shape"], "cylindrical");
    expect("main", 1, 0, &[4], "ω̄4");
    expect("main", 1, 0, &[5], "ω̄5");
}

#[test]
fn super_and_combination_resonances_are_named() {
    for n in [2, 3] {
        let r = expect("super", n, 0, &CYL, &format!("ω̄3/{n}"));
        assert_eq!(r["tone"], format!("{n}ω"), "{r}");
    }
    expect("super", 3, 0, &[5], "ω̄5/3");
    expect("super", 2, 0, &[1], "ω̄1/2");
    // tones ω + Ω meeting mode 3 and ω − Ω meeting mode 1
    let c = expect("combination", 1, 1, &CYL, "(ω̄3 − Ω̄)");
    assert_eq!(c["tone"], "ω + Ω", "{c}");
    let c = expect("combination", 1, -1, &[1], "(ω̄1 + Ω̄)");
    assert_eq!(c["tone"], "ω − Ω", "{c}");
    expect("combination", 2, 1, &CYL, "(ω̄3 − Ω̄)/2");
}

#[test]
fn every_named_resonance_carries_its_evidence() {
    for r in named() {
        let share = r["tone_share"].as_f64().unwrap();
        let corr = r["shape_correlation"].as_f64().unwrap();
        let detuning = r["detuning"].as_f64().unwrap();
        let band = r["band"].as_f64().unwrap();
        assert!(share >= 0.25, "{r}");
        assert!(corr >= 0.5, "{r}");
        assert!(detuning.abs() <= band, "{r}");
        assert!(r["prominence"].as_f64().unwrap() >= 1.03, "{r}");
        assert!(r["tone_amplitude"].as_f64().unwrap() > 0.0, "{r}");
        assert!(!r["loops"].is_null(), "{r}");
        // the label's linear frequency is within the band of the peak, by the tone's order
        let lin = r["linear_omega_bar"].as_f64().unwrap();
        let peak = r["omega_bar"].as_f64().unwrap();
        assert!((peak - lin).abs() / lin <= band + 0.02, "{r}");
    }
    for u in run().json["unexplained"].as_array().unwrap() {
        assert!(u["label"].is_null(), "{u}");
        assert!(u["note"].as_str().is_some_and(|n| !n.is_empty()), "{u}");
    }
}

#[test]
fn the_csv_and_the_labelled_figures_are_written() {
    let out = &run().out;
    let csv = std::fs::read_to_string(out.join("resonances.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for col in [
        "omega_bar",
        "label",
        "kind",
        "loops",
        "prominence",
        "tone",
        "tone_share",
        "shape_correlation",
        "note",
    ] {
        assert!(header.split(',').any(|h| h == col), "{col} not in {header}");
    }
    let rows = csv.lines().count() - 1;
    let listed = named().len() + run().json["unexplained"].as_array().unwrap().len();
    assert_eq!(rows, listed);
    for c in ["xA", "yA", "xB", "yB", "zA"] {
        for stem in [format!("resonances_{c}"), format!("resonances_{c}_linear")] {
            for ext in ["svg", "png"] {
                let f = out.join(format!("{stem}.{ext}"));
                assert!(f.exists(), "{} missing", f.display());
            }
        }
    }
    // every named resonance is labelled on the y_B figure
    let svg = std::fs::read_to_string(out.join("resonances_yB.svg")).unwrap();
    for r in named() {
        let label = r["label"].as_str().unwrap();
        assert!(svg.contains(label), "{label} not on resonances_yB.svg");
    }
}
