//! `rotordyn sweep` and `rotordyn orbit` end to end.

use crate::support::{lines, ok, rotordyn, spawn, tempdir, wait_until};
use std::process::Stdio;

const HEADER: &str = "direction,index,omega_bar,omega_rad_s,p2p_xA,p2p_yA,p2p_xB,p2p_yB,p2p_zA,steady,outcome,windows,window_s,simulated_s,rhs_evaluations,method,error_estimate,stable,max_multiplier,phases,phase_spread,phase_resolution_deg,decay_rate_1_s,min_time_s,message";

#[test]
fn sweep_writes_csv_json_and_plots_and_does_not_depend_on_threads() {
    let dir = tempdir();
    let p = dir.path();
    let args = |out: &str, threads: &str| {
        vec![
            "sweep".to_string(),
            "--from".into(),
            "1.5".into(),
            "--to".into(),
            "3.0".into(),
            "--points".into(),
            "6".into(),
            "--out".into(),
            out.to_string(),
            "--threads".into(),
            threads.to_string(),
            "--plot".into(),
            "yB,zA".into(),
        ]
    };
    let a1: Vec<String> = args("one", "1");
    let a2: Vec<String> = args("two", "2");
    ok(&a1.iter().map(String::as_str).collect::<Vec<_>>(), p);
    ok(&a2.iter().map(String::as_str).collect::<Vec<_>>(), p);
    let one = std::fs::read_to_string(p.join("one/sweep.csv")).unwrap();
    let two = std::fs::read_to_string(p.join("two/sweep.csv")).unwrap();
    assert_eq!(one, two, "the output depends on the thread count");
    let mut lines = one.lines();
    assert_eq!(lines.next().unwrap(), HEADER);
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 12);
    // up rows ascend, down rows descend, and both end on the same grid
    let up: Vec<f64> = rows
        .iter()
        .filter(|r| r[0] == "up")
        .map(|r| r[2].parse().unwrap())
        .collect();
    let down: Vec<f64> = rows
        .iter()
        .filter(|r| r[0] == "down")
        .map(|r| r[2].parse().unwrap())
        .collect();
    assert!(up.windows(2).all(|w| w[0] < w[1]) && down.windows(2).all(|w| w[0] > w[1]));
    assert!((up[0] - 1.5).abs() < 1e-12 && (down[0] - 3.0).abs() < 1e-12);
    for r in &rows {
        assert_eq!(r[10], "steady", "{r:?}");
        for v in &r[4..9] {
            assert!(v.parse::<f64>().unwrap() > 0.0);
        }
    }
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p.join("one/sweep.json")).unwrap()).unwrap();
    assert_eq!(meta["points_per_direction"], 6);
    assert!(meta["reference_length_m"].as_f64().unwrap() > 1e-5);
    for f in [
        "sweep_yB.svg",
        "sweep_yB.png",
        "sweep_zA.svg",
        "sweep_zA.png",
    ] {
        let bytes = std::fs::read(p.join("one").join(f)).unwrap();
        assert!(bytes.len() > 5000, "{f} is too small");
    }
    let svg = std::fs::read_to_string(p.join("one/sweep_yB.svg")).unwrap();
    assert!(
        svg.contains("sweep up") && svg.contains("sweep down") && svg.contains("ω̄3"),
        "legend or natural-frequency marks missing"
    );
}

#[test]
fn an_interrupted_sweep_leaves_a_valid_csv_of_the_points_done() {
    let dir = tempdir();
    let p = dir.path();
    let mut child = spawn(
        &[
            "sweep",
            "--from",
            "0.3",
            "--to",
            "6.0",
            "--points",
            "400",
            "--direction",
            "up",
            "--out",
            "run",
            "--quiet",
        ],
        p,
        Stdio::null(),
    );
    // rows stream into sweep.csv.partial, renamed sweep.csv when the run ends
    let csv = p.join("run/sweep.csv.partial");
    wait_until("no rows written in time", || lines(&csv) >= 4);
    child.kill().unwrap();
    child.wait().unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), HEADER);
    let mut rows = 0;
    for l in lines {
        let fields: Vec<&str> = l.split(',').collect();
        assert_eq!(fields.len(), HEADER.split(',').count(), "a broken row: {l}");
        assert!(fields[2].parse::<f64>().is_ok());
        rows += 1;
    }
    assert!((3..400).contains(&rows), "{rows} rows");
    assert!(text.ends_with('\n'));
}

#[test]
fn sweep_and_orbit_reject_bad_input() {
    let dir = tempdir();
    let p = dir.path();
    for (args, key) in [
        (vec!["sweep", "--from", "2", "--to", "1"], "--from"),
        (vec!["sweep", "--points", "0"], "--points"),
        (vec!["sweep", "--plot", "qq"], "--plot"),
        (vec!["sweep", "--set", "sweep.rtol=0"], "sweep.rtol"),
        (
            vec!["sweep", "--set", "sweep.max_windows=1"],
            "sweep.max_windows",
        ),
        (
            vec!["sweep", "--set", "sweep.direction=\"sideways\""],
            "sweep.direction",
        ),
        (vec!["orbit", "--omega-bar", "-1"], "--omega-bar"),
        (
            vec!["orbit", "--omega-bar", "1", "--journal", "C"],
            "--journal",
        ),
    ] {
        let out = rotordyn(&args, p);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(key), "{args:?}: {err}");
    }
}

#[test]
fn orbit_at_a_super_resonance_makes_two_loops_per_period() {
    let dir = tempdir();
    let p = dir.path();
    // ω̄₃/2 of the default case (mode 3, cylindrical forward, at ω̄₃ ≈ 2.26)
    let v: serde_json::Value = serde_json::from_str(&ok(
        &[
            "orbit",
            "--omega-bar",
            "1.13",
            "--format",
            "json",
            "--out",
            "o",
        ],
        p,
    ))
    .unwrap();
    assert_eq!(v["steady"], true);
    assert_eq!(v["loops"]["B"], 2);
    let labels: Vec<&str> = v["lines"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|l| l["label"].as_str())
        .collect();
    for expect in ["ω", "2ω", "Ω"] {
        assert!(
            labels.contains(&expect),
            "{expect} not among the labelled lines {labels:?}"
        );
    }
    for f in [
        "orbit_1.1300.csv",
        "orbit_1.1300.svg",
        "orbit_1.1300.png",
        "orbit_1.1300_spectrum.csv",
        "orbit_1.1300_spectrum.png",
        "orbit_1.1300_lines.csv",
    ] {
        assert!(p.join("o").join(f).exists(), "{f} missing");
    }
    let csv = std::fs::read_to_string(p.join("o/orbit_1.1300.csv")).unwrap();
    assert!(csv.starts_with("t_s,tau,xA,yA,xB,yB,zA\n"));
}
