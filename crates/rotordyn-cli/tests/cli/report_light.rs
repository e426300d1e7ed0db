//! `rotordyn report --light` on a short grid: no time-history CSVs, a rerun in the same folder
//! leaves none of the earlier full run's behind, the manifest lists exactly the files there, and
//! the report carries the paper's list and the resonance figures.

use crate::support::{bin, files, tempdir};
use std::path::Path;

fn report(dir: &Path, light: bool) {
    let mut args = vec!["report"];
    if light {
        args.push("--light");
    }
    args.extend([
        "--out",
        "rep",
        "--quiet",
        "--set",
        "sweep.omega_bar_from=0.4",
        "--set",
        "sweep.omega_bar_to=0.8",
        "--set",
        "sweep.points=9",
        "--set",
        "campbell.points=3",
    ]);
    let out = bin()
        .args(&args)
        .current_dir(dir)
        .output()
        .expect("run rotordyn");
    assert!(
        out.status.success(),
        "report failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A time history: `orbit_X.csv` or `resonance_X.csv` with X a number.
fn is_history(name: &str) -> bool {
    let stem = name
        .strip_suffix(".csv")
        .and_then(|s| s.strip_prefix("orbit_").or(s.strip_prefix("resonance_")));
    stem.is_some_and(|x| x.parse::<f64>().is_ok())
}

#[test]
fn a_light_rerun_leaves_no_time_history_and_a_true_manifest() {
    let dir = tempdir();
    report(dir.path(), false);
    let rep = dir.path().join("rep");
    assert!(
        files(&rep).iter().any(|n| is_history(n)),
        "the full report writes time histories"
    );
    report(dir.path(), true);
    let files = files(&rep);
    let histories: Vec<&String> = files.iter().filter(|n| is_history(n)).collect();
    assert!(histories.is_empty(), "left behind: {histories:?}");
    for f in [
        "orbit_0.5619_lines.csv",
        "orbit_0.5619_spectrum.csv",
        "orbit_0.5619.svg",
    ] {
        assert!(files.iter().any(|n| n == f), "{f} missing");
    }
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(rep.join("manifest.json")).unwrap()).unwrap();
    let runs = manifest["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 1);
    assert_eq!(runs[0]["complete"], true);
    let listed: Vec<&str> = runs[0]["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    for f in &listed {
        assert!(files.iter().any(|n| n == f), "{f} listed but absent");
    }
    for f in files.iter().filter(|n| n.as_str() != "manifest.json") {
        assert!(listed.contains(&f.as_str()), "{f} present but not listed");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(rep.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["light"], true);
    let paper = summary["paper_comparison"].as_array().unwrap();
    assert_eq!(paper.len(), 10, "{paper:?}");
    for row in paper {
        // every entry says where it was found or why not
        let found = !row["found"].as_array().unwrap().is_empty();
        assert_eq!(row["reproduced"].as_bool().unwrap(), found, "{row}");
        if !found {
            assert!(!row["reason"].as_str().unwrap().is_empty(), "{row}");
        }
    }
    assert!(summary["unexplained"].is_array());
    let html = std::fs::read_to_string(rep.join("index.html")).unwrap();
    assert!(html.contains("The paper's resonances beside this model's"));
    assert!(html.contains("resonances_yB.svg"));
}

#[test]
fn a_report_killed_midway_keeps_the_files_of_every_stage_it_finished() {
    use std::io::{BufRead, BufReader};
    let dir = tempdir();
    let mut child = bin()
        .args([
            "report",
            "--out",
            "rep",
            "--set",
            "sweep.omega_bar_from=0.4",
            "--set",
            "sweep.omega_bar_to=0.8",
            "--set",
            "sweep.points=9",
            "--set",
            "campbell.points=3",
        ])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run rotordyn");
    // the paper's orbits begin once the resonances have ended: kill it there, without warning
    let stderr = BufReader::new(child.stderr.take().unwrap());
    let mut seen = Vec::new();
    for line in stderr.lines() {
        let line = line.unwrap();
        let at_paper_orbits = line.starts_with("[5/");
        seen.push(line);
        if at_paper_orbits {
            break;
        }
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let rep = dir.path().join("rep");
    for file in [
        "modes.txt",
        "modes.csv",
        "campbell.csv",
        "campbell.svg",
        "sweep.csv",
        "sweep.json",
        "resonances.csv",
    ] {
        assert!(
            rep.join(file).exists(),
            "{file} missing after the kill; stderr:\n{}",
            seen.join("\n")
        );
    }
    // the page and the summary come last
    assert!(!rep.join("index.html").exists());
    assert!(!rep.join("summary.json").exists());
}
