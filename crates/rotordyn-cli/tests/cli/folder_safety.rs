//! The output folder against a hostile or careless environment, end to end: links planted
//! where the tool writes, a second run into the same folder, kills (`kill -9`) of a study and
//! of writing runs, and closed standard streams.

use crate::support::{
    bin, lines, read_json as json, rotordyn, spawn, stderr as err, tempdir, wait_until, BIN,
};
use serde_json::Value;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn link(target: &Path, at: &Path) {
    std::os::unix::fs::symlink(target, at).unwrap();
}

/// A sweep of `points` × 2 points into `out`.
fn sweep(out: &str, points: &str) -> Vec<String> {
    [
        "--quiet", "sweep", "--from", "0.5", "--to", "3.0", "--points", points, "--out", out,
    ]
    .map(String::from)
    .to_vec()
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// Every file the manifest of `dir` lists is on disk.
fn assert_manifest_true(dir: &Path) {
    let Ok(text) = std::fs::read_to_string(dir.join("manifest.json")) else {
        return;
    };
    let m: Value = serde_json::from_str(&text).expect("the manifest is whole JSON");
    for r in m["runs"].as_array().unwrap() {
        for f in r["files"].as_array().unwrap() {
            let f = f.as_str().unwrap();
            assert!(dir.join(f).exists(), "{f} listed in {m}, not on disk");
        }
    }
}

#[test]
fn links_planted_where_the_tool_writes_are_refused_or_replaced_never_followed() {
    let dir = tempdir();
    let p = dir.path();
    let victim = p.join("victim.txt");
    std::fs::write(&victim, "keep me").unwrap();
    links_at_streamed_files_are_refused(p, &victim);
    links_at_whole_files_are_replaced(p, &victim);
    links_in_a_study_are_refused_and_never_tidied(p, &victim);
}

/// The link target `victim` still holds what the test wrote.
fn unchanged(victim: &Path) {
    assert_eq!(std::fs::read_to_string(victim).unwrap(), "keep me");
}

/// Links to `victim` at files a run streams into (partial tables, the checkpoint).
fn links_at_streamed_files_are_refused(p: &Path, victim: &Path) {
    // a streamed table's partial file: refused, exit 2, naming the link
    std::fs::create_dir(p.join("s")).unwrap();
    link(victim, &p.join("s/sweep.csv.partial"));
    let r = rotordyn(&strs(&sweep("s", "3")), p);
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
    assert!(err(&r).contains("sweep.csv.partial"), "{}", err(&r));
    assert!(err(&r).contains("symbolic link"), "{}", err(&r));
    unchanged(victim);

    // the checkpoint, which a sweep writes whole and then appends to: replaced, not followed
    std::fs::create_dir(p.join("k")).unwrap();
    link(victim, &p.join("k/sweep.state.jsonl"));
    let r = rotordyn(&strs(&sweep("k", "2")), p);
    assert!(r.status.success(), "{}", err(&r));
    unchanged(victim);

    // the report's streamed sweep table
    std::fs::create_dir(p.join("r")).unwrap();
    link(victim, &p.join("r/sweep.csv.partial"));
    let r = rotordyn(&["--quiet", "report", "--light", "--out", "r"], p);
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
    assert!(err(&r).contains("symbolic link"), "{}", err(&r));
    unchanged(victim);

    // the harmonic balance's partial file
    std::fs::create_dir(p.join("f")).unwrap();
    link(victim, &p.join("f/frc.csv.partial"));
    let r = rotordyn(
        &[
            "--quiet",
            "--set",
            "excitation.unbalance_eccentricity_m=0",
            "frc",
            "--from",
            "1.5",
            "--to",
            "1.7",
            "--harmonics",
            "3",
            "--no-stability",
            "--out",
            "f",
        ],
        p,
    );
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
    unchanged(victim);

    // the torus's partial file, the same way
    std::fs::create_dir(p.join("t")).unwrap();
    link(victim, &p.join("t/frc.csv.partial"));
    let r = rotordyn(
        &[
            "--quiet",
            "frc",
            "--method",
            "qp",
            "--from",
            "0.4",
            "--to",
            "0.5",
            "--no-stability",
            "--out",
            "t",
        ],
        p,
    );
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
    assert!(err(&r).contains("frc.csv.partial"), "{}", err(&r));
    unchanged(victim);
}

/// Links to `victim` at the temporary and final names of whole files, and as the manifest.
fn links_at_whole_files_are_replaced(p: &Path, victim: &Path) {
    // links at every old temporary name and at the final names of a command that writes
    // whole files: the final names are replaced by files, the targets untouched
    std::fs::create_dir(p.join("c")).unwrap();
    for n in [
        "campbell.csv.partial",
        "campbell.svg.partial",
        "campbell.partial.png",
        "manifest.json.partial",
        "campbell.csv",
        "campbell.png",
    ] {
        link(victim, &p.join("c").join(n));
    }
    let r = rotordyn(&["--quiet", "campbell", "--points", "3", "--out", "c"], p);
    assert!(r.status.success(), "{}", err(&r));
    unchanged(victim);
    for n in ["campbell.csv", "campbell.png"] {
        let m = std::fs::symlink_metadata(p.join("c").join(n)).unwrap();
        assert!(m.is_file(), "{n} is a file now");
    }
    // a link as the manifest: refused (it is not a manifest this tool wrote)
    std::fs::create_dir(p.join("m")).unwrap();
    link(victim, &p.join("m/manifest.json"));
    let r = rotordyn(&["--quiet", "campbell", "--points", "3", "--out", "m"], p);
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
    unchanged(victim);
}

/// A study's partial table, its points folder and the tidying of an earlier grid's points.
fn links_in_a_study_are_refused_and_never_tidied(p: &Path, victim: &Path) {
    // a study: its partial table, and a link planted as its points folder
    std::fs::write(
        p.join("s.toml"),
        "[study]\nanalysis = \"modes\"\n[study.vary]\n\"excitation.spin_bar\" = [0.1, 0.2]\n",
    )
    .unwrap();
    std::fs::create_dir(p.join("st")).unwrap();
    link(victim, &p.join("st/study.csv.partial"));
    let r = rotordyn(&["--quiet", "study", "s.toml", "--out", "st"], p);
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
    unchanged(victim);
    let elsewhere = p.join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    std::fs::create_dir(p.join("sp")).unwrap();
    link(&elsewhere, &p.join("sp/points"));
    let r = rotordyn(&["--quiet", "study", "s.toml", "--out", "sp"], p);
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
    assert!(err(&r).contains("points"), "{}", err(&r));
    assert_eq!(std::fs::read_dir(&elsewhere).unwrap().count(), 0);

    // the tidying of an earlier, larger grid's point folders removes the study's own only:
    // not a folder of the user's named like a point, nor a linked one
    let pts = p.join("sq/points");
    std::fs::create_dir_all(pts.join("000050")).unwrap();
    std::fs::write(pts.join("000050/notes.txt"), "mine").unwrap();
    std::fs::create_dir_all(elsewhere.join("000001")).unwrap();
    std::fs::write(elsewhere.join("000001/data.txt"), "mine").unwrap();
    link(&elsewhere, &pts.join("000051"));
    std::fs::create_dir_all(pts.join("000052")).unwrap();
    std::fs::write(pts.join("000052/point.json"), "{}").unwrap();
    let r = rotordyn(&["--quiet", "study", "s.toml", "--out", "sq"], p);
    assert!(r.status.success(), "{}", err(&r));
    assert!(pts.join("000050/notes.txt").exists());
    assert!(elsewhere.join("000001/data.txt").exists());
    assert!(
        !pts.join("000052").exists(),
        "the study's own stale point stays"
    );
}

#[test]
fn a_second_run_into_a_busy_folder_is_refused_and_wait_waits_for_the_first() {
    let dir = tempdir();
    let p = dir.path();
    let mut first = spawn(&strs(&sweep("o", "24")), p, Stdio::null());
    wait_until("the first sweep streams rows", || {
        lines(&p.join("o/sweep.csv.partial")) >= 2
    });
    let r = rotordyn(&["campbell", "--points", "3", "--out", "o"], p);
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
    assert!(err(&r).contains("another rotordyn run"), "{}", err(&r));
    assert!(err(&r).contains("--wait"), "{}", err(&r));
    assert!(!p.join("o/campbell.csv").exists());
    // with --wait the second run starts when the first ends, and neither loses its files
    let r = rotordyn(
        &[
            "--quiet", "--wait", "campbell", "--points", "3", "--out", "o",
        ],
        p,
    );
    assert!(r.status.success(), "{}", err(&r));
    assert!(first.wait().unwrap().success());
    let m = json(&p.join("o/manifest.json"));
    let runs = m["runs"].as_array().unwrap();
    let listed = |cmd: &str| -> Vec<String> {
        runs.iter()
            .find(|r| r["command"] == cmd)
            .unwrap_or_else(|| panic!("no {cmd} run in {m}"))["files"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f.as_str().unwrap().to_string())
            .collect()
    };
    assert!(listed("sweep").contains(&"sweep.csv".to_string()), "{m}");
    assert!(
        listed("campbell").contains(&"campbell.csv".to_string()),
        "{m}"
    );
    assert_eq!(lines(&p.join("o/sweep.csv")), 1 + 48);
    assert_manifest_true(&p.join("o"));
}

/// The children of process `pid` (from `/proc`), with their state letter.
fn children(pid: u32) -> Vec<(u32, char)> {
    let mut out = Vec::new();
    for e in std::fs::read_dir("/proc").unwrap().filter_map(|e| e.ok()) {
        let Ok(stat) = std::fs::read_to_string(e.path().join("stat")) else {
            continue;
        };
        // pid (comm) state ppid …: comm may hold spaces, so split after the last ')'
        let Some(rest) = stat.rfind(')').map(|i| &stat[i + 1..]) else {
            continue;
        };
        let mut f = rest.split_whitespace();
        let state = f.next().and_then(|s| s.chars().next()).unwrap_or('?');
        let ppid: u32 = f.next().and_then(|s| s.parse().ok()).unwrap_or(0);
        if ppid == pid {
            if let Ok(child) = e.file_name().to_string_lossy().parse() {
                out.push((child, state));
            }
        }
    }
    out
}

/// Whether process `pid` has ended (gone, or a zombie nobody reaped).
fn ended(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Err(_) => true,
        Ok(stat) => stat
            .rfind(')')
            .and_then(|i| stat[i + 1..].split_whitespace().next())
            .is_some_and(|s| s == "Z" || s == "X"),
    }
}

#[test]
fn a_killed_study_takes_its_running_point_with_it() {
    if !Path::new("/proc/self/stat").exists() {
        eprintln!("skipped: no /proc to see processes");
        return;
    }
    let dir = tempdir();
    let p = dir.path();
    // one point that runs for a minute: a long sweep
    std::fs::write(
        p.join("s.toml"),
        "[study]\nanalysis = \"sweep\"\n[study.options]\nfrom = 0.5\nto = 3.0\n\
         points = 400\ndirection = \"up\"\n[study.vary]\n\"excitation.spin_bar\" = [0.5]\n",
    )
    .unwrap();
    let mut study = spawn(
        &["--quiet", "study", "s.toml", "--out", "o"],
        p,
        Stdio::null(),
    );
    let mut point = None;
    wait_until("the study starts its point", || {
        point = children(study.id()).first().map(|c| c.0);
        point.is_some()
    });
    let point = point.unwrap();
    assert!(!ended(point));
    study.kill().unwrap();
    study.wait().unwrap();
    let start = Instant::now();
    while !ended(point) {
        assert!(
            start.elapsed() < Duration::from_secs(5),
            "the point's process {point} outlived the killed study"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Runs `args` with `--out out`, kills it (`kill -9`) `delay_ms` after its manifest appears
/// and checks that the manifest lists only files on disk; whether it was still running.
fn kill_while_writing(p: &Path, args: &[&str], out: &str, delay_ms: u64) -> bool {
    let mut all = args.to_vec();
    all.extend(["--out", out]);
    let mut child = spawn(&all, p, Stdio::null());
    let started = Instant::now();
    while !p.join(out).join("manifest.json").exists()
        && started.elapsed() < Duration::from_secs(60)
        && child.try_wait().unwrap().is_none()
    {
        std::thread::sleep(Duration::from_millis(1));
    }
    std::thread::sleep(Duration::from_millis(delay_ms));
    let running = child.try_wait().unwrap().is_none();
    let _ = child.kill();
    child.wait().unwrap();
    assert_manifest_true(&p.join(out));
    running
}

#[test]
fn a_run_killed_at_any_moment_leaves_a_manifest_that_lists_only_files_on_disk() {
    let dir = tempdir();
    let p = dir.path();
    // campbell writes its files in a burst (three per figure, the CSV, the manifest): kills at
    // moments spread over that burst; a sweep with plots of every coordinate; a report while
    // its first stages write their files
    let mut kills = 0;
    for (i, delay_ms) in [0u64, 5, 10, 20, 40, 80, 160].iter().enumerate() {
        let campbell = ["--quiet", "campbell", "--points", "9"];
        kills += kill_while_writing(p, &campbell, &format!("c{i}"), *delay_ms) as usize;
    }
    let sweep = [
        "--quiet", "sweep", "--from", "0.5", "--to", "0.8", "--points", "4", "--plot", "all",
    ];
    for (i, delay_ms) in [100u64, 1000].iter().enumerate() {
        kills += kill_while_writing(p, &sweep, &format!("s{i}"), *delay_ms) as usize;
    }
    for (i, delay_ms) in [0u64, 30, 300].iter().enumerate() {
        let report = ["--quiet", "report", "--light"];
        kills += kill_while_writing(p, &report, &format!("r{i}"), *delay_ms) as usize;
    }
    assert!(kills > 0, "no run was killed while writing");
}

#[test]
fn closed_standard_error_ends_quietly_and_never_lands_in_a_file() {
    let dir = tempdir();
    let p = dir.path();
    // `2>&-`: the stream is not open at all; its messages must not go into an output file
    let closed = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "'{}' sweep --from 0.5 --to 0.6 --points 2 --out o 2>&- >/dev/null",
            BIN
        ))
        .current_dir(p)
        .status()
        .unwrap();
    assert_eq!(closed.code(), Some(0));
    for e in std::fs::read_dir(p.join("o")).unwrap() {
        let text = String::from_utf8_lossy(&std::fs::read(e.unwrap().path()).unwrap()).to_string();
        assert!(!text.contains("wrote o/"), "a message in a file: {text}");
    }
    // a pipe whose reader has gone: status 141, as for standard output, and no panic
    let mut child = bin()
        .args([
            "sweep", "--from", "0.5", "--to", "0.6", "--points", "2", "--out", "q",
        ])
        .current_dir(p)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(141));
    assert_manifest_true(&p.join("q"));
}
