//! Output folders that tell the truth, interrupted runs and resumed sweeps, exit statuses that
//! mean something: end to end, with real signals.

use crate::support::{files, lines, read_json as json, rotordyn, spawn, tempdir, wait_until};
use serde_json::Value;
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::sync::OnceLock;

/// Waits until `file` has at least `n` lines.
fn wait_for_lines(file: &Path, n: usize) {
    wait_until(&format!("{} did not grow in time", file.display()), || {
        lines(file) >= n
    });
}

/// The entry of `command` in the manifest at `path`.
fn run_entry(path: &Path, command: &str) -> Value {
    let m = json(path);
    m["runs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["command"] == command)
        .cloned()
        .unwrap_or_else(|| panic!("no {command} run in {m}"))
}

fn signal(child: &Child, sig: &str) {
    // the shell's own `kill`: no procps needed
    let ok = Command::new("sh")
        .args(["-c", &format!("kill {sig} {}", child.id())])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill {sig}");
}

/// A sweep of 2 × 16 points that takes a second or two.
const SWEEP: &[&str] = &[
    "--quiet", "sweep", "--from", "0.5", "--to", "3.0", "--points", "16", "--out",
];

fn sweep_args(out: &str, extra: &[&str]) -> Vec<String> {
    SWEEP
        .iter()
        .map(|s| s.to_string())
        .chain(std::iter::once(out.to_string()))
        .chain(extra.iter().map(|s| s.to_string()))
        .collect()
}

fn run_sweep(dir: &Path, out: &str, extra: &[&str]) -> Output {
    let a = sweep_args(out, extra);
    rotordyn(&a.iter().map(String::as_str).collect::<Vec<_>>(), dir)
}

/// `sweep.csv` of the uninterrupted [`SWEEP`], run once for the tests that compare with it.
fn reference() -> &'static str {
    static CSV: OnceLock<String> = OnceLock::new();
    CSV.get_or_init(|| {
        let dir = tempdir();
        let whole = run_sweep(dir.path(), "whole", &[]);
        assert!(
            whole.status.success(),
            "{}",
            String::from_utf8_lossy(&whole.stderr)
        );
        std::fs::read_to_string(dir.path().join("whole/sweep.csv")).unwrap()
    })
}

#[test]
fn sigint_stops_keeps_the_rows_and_resume_repeats_the_uninterrupted_sweep() {
    let dir = tempdir();
    let p = dir.path();
    let reference = reference();
    assert_eq!(reference.lines().count(), 1 + 32);

    let a = sweep_args("cut", &[]);
    let child = spawn(
        &a.iter().map(String::as_str).collect::<Vec<_>>(),
        p,
        Stdio::piped(),
    );
    wait_for_lines(&p.join("cut/sweep.csv.partial"), 6);
    signal(&child, "-INT");
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(err.contains("--resume"), "{err}");
    // the finished rows are kept, in a complete CSV, and the JSON says how far the run got
    let meta = json(&p.join("cut/sweep.json"));
    assert_eq!(meta["complete"], false);
    let csv = std::fs::read_to_string(p.join("cut/sweep.csv")).unwrap();
    let rows = csv.lines().count() - 1;
    assert_eq!(meta["rows"].as_u64(), Some(rows as u64));
    assert!((5..32).contains(&rows), "{rows} rows");
    assert!(!p.join("cut/sweep.csv.partial").exists());
    assert!(p.join("cut/sweep.state.jsonl").exists());
    assert_eq!(
        run_entry(&p.join("cut/manifest.json"), "sweep")["complete"],
        false
    );
    // every kept row is a row of the uninterrupted run
    for l in csv.lines() {
        assert!(reference.lines().any(|r| r == l), "{l}");
    }

    let resumed = run_sweep(p, "cut", &["--resume"]);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    // bit for bit: the CSV has no timing columns
    assert_eq!(
        std::fs::read_to_string(p.join("cut/sweep.csv")).unwrap(),
        reference
    );
    let meta = json(&p.join("cut/sweep.json"));
    assert_eq!(meta["complete"], true);
    assert_eq!(meta["rows"], 32);
    assert!(!p.join("cut/sweep.state.jsonl").exists());
    let manifest = run_entry(&p.join("cut/manifest.json"), "sweep");
    assert_eq!(manifest["complete"], true);
    let listed: Vec<String> = manifest["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    let mut present = files(&p.join("cut"));
    present.retain(|f| f != "manifest.json");
    assert_eq!(listed, present);
    // nothing left to resume
    let again = run_sweep(p, "cut", &["--resume"]);
    assert_eq!(again.status.code(), Some(2));
}

#[test]
fn a_killed_sweep_resumes_from_its_checkpoint_and_a_rerun_leaves_no_old_summary() {
    let dir = tempdir();
    let p = dir.path();
    let reference = reference();
    // a complete run first, so that the killed rerun has old files to lie with
    assert!(run_sweep(p, "k", &["--plot", "all"]).status.success());
    assert!(p.join("k/sweep_zA.png").exists());

    let a = sweep_args("k", &[]);
    let mut child = spawn(
        &a.iter().map(String::as_str).collect::<Vec<_>>(),
        p,
        Stdio::piped(),
    );
    wait_for_lines(&p.join("k/sweep.state.jsonl"), 6);
    child.kill().unwrap();
    child.wait().unwrap();
    // no summary of the earlier run beside the new rows, none of its plots, and the manifest
    // says the run did not complete
    let left = files(&p.join("k"));
    assert!(
        !left.iter().any(|f| f == "sweep.json" || f == "sweep.csv"),
        "{left:?}"
    );
    assert!(!left.iter().any(|f| f.starts_with("sweep_")), "{left:?}");
    assert!(left.iter().any(|f| f == "sweep.csv.partial"), "{left:?}");
    assert_eq!(
        run_entry(&p.join("k/manifest.json"), "sweep")["complete"],
        false
    );

    // other settings do not resume
    let other = run_sweep(
        p,
        "k",
        &["--resume", "--set", "damping.coefficient_n_s_m=400"],
    );
    assert_eq!(other.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&other.stderr).contains("config"));

    let resumed = run_sweep(p, "k", &["--resume"]);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(p.join("k/sweep.csv")).unwrap(),
        reference
    );
}

#[test]
fn a_run_removes_the_files_of_the_earlier_run_and_only_those() {
    let dir = tempdir();
    let p = dir.path();
    let out = p.join("o");
    std::fs::create_dir(&out).unwrap();
    without_a_manifest_nothing_is_removed(p, &out);
    a_rerun_removes_its_earlier_files_while_unchanged(p, &out);
    runs_of_two_commands_share_the_folder(p, &out);
    a_hostile_or_foreign_manifest_removes_nothing(p, &out);
    // a configuration error writes and removes nothing
    let before = files(&out);
    let bad = rotordyn(
        &[
            "--quiet",
            "--set",
            "sweep.atol=1e300",
            "sweep",
            "--out",
            "o",
        ],
        p,
    );
    assert_eq!(bad.status.code(), Some(2));
    assert_eq!(files(&out), before);
}

/// The SHA-256 of `text` in hex, by `sha256sum` (independent of the tool's own).
fn sha(text: &str) -> String {
    let out = Command::new("sha256sum")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .and_then(|mut c| {
            use std::io::Write;
            c.stdin.take().unwrap().write_all(text.as_bytes())?;
            c.wait_with_output()
        })
        .unwrap();
    String::from_utf8_lossy(&out.stdout)[..64].to_string()
}

/// A campbell run into `out` (in `p`), a folder without a manifest holding files named like
/// this tool's outputs and one of the user's: it removes nothing, says so, and records what
/// it wrote.
fn without_a_manifest_nothing_is_removed(p: &Path, out: &Path) {
    // a folder without a manifest (an older version's, or the user's): files with the names
    // this tool gives its outputs, and a file of the user's
    let old = [
        "summary.json",
        "resonance_2.2500.csv",
        "resonance_2.2500.svg",
        "orbit_0.9858_spectrum.png",
        "sweep.json",
        "sweep_notes.csv",
        "index.html",
        "frc.csv",
    ];
    for f in old {
        std::fs::write(out.join(f), "old").unwrap();
    }
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let r = rotordyn(&["campbell", "--points", "5", "--out", "o"], p);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{err}");
    // nothing is removed, and the run says what it left
    assert!(err.contains("has no rotordyn manifest"), "{err}");
    let mut expected: Vec<String> = old.iter().map(|s| s.to_string()).collect();
    expected.extend(
        [
            "campbell.csv",
            "campbell.png",
            "campbell.svg",
            "manifest.json",
            "notes.txt",
        ]
        .map(String::from),
    );
    expected.sort();
    assert_eq!(files(out), expected);
    for f in old {
        assert_eq!(std::fs::read_to_string(out.join(f)).unwrap(), "old", "{f}");
    }
    let m = run_entry(&out.join("manifest.json"), "campbell");
    assert_eq!(m["complete"], true);
    // each file is recorded with its size and SHA-256
    let csv = std::fs::read(out.join("campbell.csv")).unwrap();
    assert_eq!(m["written"]["campbell.csv"]["bytes"], csv.len() as u64);
    assert_eq!(
        m["written"]["campbell.csv"]["sha256"]
            .as_str()
            .unwrap()
            .len(),
        64
    );
}

/// A rerun of campbell into `out` after `without_a_manifest_nothing_is_removed`.
fn a_rerun_removes_its_earlier_files_while_unchanged(p: &Path, out: &Path) {
    // with a manifest: a rerun removes the files listed for its earlier run that it does not
    // write again, only while they are as that run wrote them
    let listed_as_written = "written by an earlier run";
    std::fs::write(out.join("resonance_1.0000.csv"), listed_as_written).unwrap();
    std::fs::write(out.join("resonance_1.5000.csv"), "edited since").unwrap();
    std::fs::write(out.join("resonance_2.0000.csv"), "listed, no record").unwrap();
    std::fs::write(out.join("resonance_3.0000.csv"), "not listed: not ours").unwrap();
    let mut manifest = json(&out.join("manifest.json"));
    for r in manifest["runs"].as_array_mut().unwrap() {
        for f in [
            "resonance_1.0000.csv",
            "resonance_1.5000.csv",
            "resonance_2.0000.csv",
        ] {
            r["files"].as_array_mut().unwrap().push(f.into());
        }
        r["written"]["resonance_1.0000.csv"] = serde_json::json!({
            "bytes": listed_as_written.len(), "sha256": sha(listed_as_written) });
        r["written"]["resonance_1.5000.csv"] = serde_json::json!({
            "bytes": 12, "sha256": sha("as written!!") });
    }
    std::fs::write(out.join("manifest.json"), manifest.to_string()).unwrap();
    let r = rotordyn(&["campbell", "--points", "5", "--out", "o"], p);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{err}");
    let left = files(out);
    assert!(
        !left.contains(&"resonance_1.0000.csv".to_string()),
        "{left:?}"
    );
    for kept in [
        "resonance_1.5000.csv",
        "resonance_2.0000.csv",
        "resonance_3.0000.csv",
        "notes.txt",
    ] {
        assert!(left.contains(&kept.to_string()), "{kept}: {left:?}");
    }
    assert!(err.contains("changed since it wrote them"), "{err}");
    assert!(err.contains("resonance_1.5000.csv"), "{err}");
}

/// A sweep into the campbell run's `out`.
fn runs_of_two_commands_share_the_folder(p: &Path, out: &Path) {
    // another command keeps the campbell run's files; the manifest lists both runs
    assert!(run_sweep(p, "o", &["--direction", "up"]).status.success());
    let left = files(out);
    assert!(left.contains(&"campbell.csv".to_string()), "{left:?}");
    assert!(left.contains(&"sweep.csv".to_string()), "{left:?}");
    let m = json(&out.join("manifest.json"));
    assert_eq!(m["latest"], "sweep");
    assert_eq!(m["runs"].as_array().unwrap().len(), 2);
    // every file a run listed is on disk, listed by exactly one run
    let mut listed: Vec<String> = m["runs"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|r| r["files"].as_array().unwrap().clone())
        .map(|f| f.as_str().unwrap().to_string())
        .collect();
    listed.sort();
    let before = listed.len();
    listed.dedup();
    assert_eq!(listed.len(), before, "{listed:?}");
    for f in &listed {
        assert!(left.contains(f), "{f} listed, not on disk");
    }
    assert!(listed.contains(&"sweep.csv".to_string()));
}

/// Manifests edited into `out`: one listing files outside the folder, one not this tool's.
fn a_hostile_or_foreign_manifest_removes_nothing(p: &Path, out: &Path) {
    // a manifest names files of its own folder only: a hostile one cannot delete elsewhere
    std::fs::write(p.join("victim.txt"), "keep me").unwrap();
    let hostile = serde_json::json!({"tool": "rotordyn", "runs": [{"command": "campbell",
        "complete": true, "files": ["../victim.txt", "/etc/passwd", "..", ".", "notes.txt"],
        "written": {"../victim.txt": {"bytes": 7, "sha256": sha("keep me")}}}]});
    std::fs::write(out.join("manifest.json"), hostile.to_string()).unwrap();
    let r = rotordyn(&["--quiet", "campbell", "--points", "5", "--out", "o"], p);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(p.join("victim.txt").exists());
    // nor a file inside it that it has no record of
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );

    // a `manifest.json` that is not this tool's is refused, not replaced
    std::fs::write(out.join("manifest.json"), "{\"my\": \"own notes\"}").unwrap();
    let before = files(out);
    let r = rotordyn(&["--quiet", "campbell", "--points", "5", "--out", "o"], p);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("manifest.json"));
    assert_eq!(
        std::fs::read_to_string(out.join("manifest.json")).unwrap(),
        "{\"my\": \"own notes\"}"
    );
    assert_eq!(files(out), before);
    std::fs::remove_file(out.join("manifest.json")).unwrap();
}

#[test]
fn a_sweep_whose_every_point_failed_exits_1_and_strict_fails_on_any() {
    let dir = tempdir();
    let p = dir.path();
    // a displacement bound of 1 z0 under a strong support vibration fails points
    let all_fail = [
        "--set",
        "sweep.displacement_bound_z0=1",
        "--set",
        "excitation.support_acceleration_m_s2=[0, 5000, 0, 5000, 0]",
    ];
    let out = run_sweep(p, "f", &all_fail);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("every point"), "{err}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        !stdout.contains("largest p2p"),
        "a failed point reported: {stdout}"
    );

    let some_fail = [
        "--set",
        "sweep.displacement_bound_z0=1",
        "--set",
        "excitation.support_acceleration_m_s2=[0, 100, 0, 100, 0]",
    ];
    let out = run_sweep(p, "s", &some_fail);
    assert!(out.status.success());
    let csv = std::fs::read_to_string(p.join("s/sweep.csv")).unwrap();
    let failed = csv.lines().filter(|l| l.contains(",failed,")).count();
    assert!(failed > 0 && failed < 32, "{failed} failed");
    // the largest p2p of the summary is a point that did not fail
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    for line in stdout.lines().filter(|l| l.contains("largest p2p")) {
        let at = line.split("ω̄ = ").nth(1).unwrap().trim();
        let at: f64 = at.parse().unwrap();
        let dir = line.trim().split(':').next().unwrap();
        let ok = csv.lines().skip(1).any(|l| {
            let f: Vec<&str> = l.split(',').collect();
            f[0] == dir && (f[2].parse::<f64>().unwrap() - at).abs() < 1e-4 && f[10] != "failed"
        });
        assert!(ok, "{line}");
    }
    let strict = run_sweep(p, "s", &[&some_fail[..], &["--strict"]].concat());
    assert_eq!(strict.status.code(), Some(1));
}

#[test]
fn frc_streams_into_a_partial_file_and_a_rejected_case_writes_nothing() {
    let dir = tempdir();
    let p = dir.path();
    // both excitations without a lock are quasi-periodic: rejected before any file
    let r = rotordyn(&["--quiet", "frc", "--harmonics", "5", "--out", "q"], p);
    assert_eq!(r.status.code(), Some(2));
    assert!(!p.join("q").exists());
    let r = rotordyn(
        &[
            "--quiet",
            "--set",
            "excitation.unbalance_eccentricity_m=0",
            "frc",
            "--from",
            "1.5",
            "--to",
            "2.5",
            "--harmonics",
            "5",
            "--no-stability",
            "--out",
            "q",
        ],
        p,
    );
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let meta = json(&p.join("q/frc.json"));
    assert_eq!(meta["complete"], true);
    let rows = std::fs::read_to_string(p.join("q/frc.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!(meta["rows"].as_u64(), Some(rows as u64));
    assert!(!p.join("q/frc.csv.partial").exists());
    assert_eq!(
        run_entry(&p.join("q/manifest.json"), "frc")["complete"],
        true
    );
}

#[test]
fn a_sweep_beyond_the_contact_regime_warns() {
    let dir = tempdir();
    let r = rotordyn(
        &[
            "--set",
            "excitation.support_acceleration_m_s2=[0, 3000, 0, 3000, 0]",
            "sweep",
            "--from",
            "2.5",
            "--to",
            "3",
            "--points",
            "2",
            "--direction",
            "up",
            "--out",
            "w",
        ],
        dir.path(),
    );
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{err}");
    assert!(
        err.contains("out of contact for most of each period"),
        "{err}"
    );
}

#[test]
fn frc_qp_streams_into_a_partial_file_as_hbm_does_and_a_rejected_case_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    // a case the torus rejects (a rotating cage) writes no file, not even the table's header
    let r = rotordyn(
        &[
            "--quiet",
            "--set",
            "bearing.cage=\"rotating\"",
            "frc",
            "--method",
            "qp",
            "--from",
            "0.4",
            "--to",
            "0.7",
            "--out",
            "x",
        ],
        p,
    );
    assert_eq!(
        r.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    assert!(!p.join("x/frc.csv").exists() && !p.join("x/frc.csv.partial").exists());
    // while the continuation runs, its rows are in frc.csv.partial and frc.csv is not there
    let child = spawn(
        &[
            "--quiet", "frc", "--method", "qp", "--from", "0.9", "--to", "1.2", "--out", "r",
        ],
        p,
        Stdio::null(),
    );
    wait_for_lines(&p.join("r/frc.csv.partial"), 4);
    assert!(!p.join("r/frc.csv").exists());
    signal(&child, "-KILL");
    let _ = child.wait_with_output().unwrap();
    // a finished run renames it: the table in frc.csv, its rows those of frc.json
    let r = rotordyn(
        &[
            "--quiet",
            "frc",
            "--method",
            "qp",
            "--from",
            "0.4",
            "--to",
            "0.7",
            "--no-stability",
            "--out",
            "r",
        ],
        p,
    );
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let rows = std::fs::read_to_string(p.join("r/frc.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!(
        json(&p.join("r/frc.json"))["points"].as_u64(),
        Some(rows as u64)
    );
    assert!(!p.join("r/frc.csv.partial").exists());
    assert_eq!(
        run_entry(&p.join("r/manifest.json"), "frc")["complete"],
        true
    );
}
