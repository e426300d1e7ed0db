//! `rotordyn study` and `rotordyn merge` end to end, on small studies (cheap `modes`, a sweep
//! of two ω̄ up).

use crate::support::{bin, fails, ok, read_json as json, tempdir};
use std::process::Command;

const SWEEP_STUDY: &str = r#"
[study]
analysis = "sweep"
[study.options]
omega_bars = [2.0, 2.9]
direction = "up"
[study.vary]
"excitation.spin_bar" = [0.3, 0.5]
"preload.force_n" = { from = 200.0, to = 300.0, points = 2 }
"#;

const MODES_STUDY: &str = r#"
[study]
analysis = "modes"
[study.vary]
"rotor.disk_mass_kg" = [8, 12]
"excitation.spin_bar" = { from = 0.0, to = 1.0, points = 3 }
"#;

/// JSON without the timing fields (every key containing `wall_s`).
fn without_timing(v: &serde_json::Value) -> serde_json::Value {
    match v {
        serde_json::Value::Object(m) => serde_json::Value::Object(
            m.iter()
                .filter(|(k, _)| !k.contains("wall_s"))
                .map(|(k, v)| (k.clone(), without_timing(v)))
                .collect(),
        ),
        serde_json::Value::Array(a) => {
            serde_json::Value::Array(a.iter().map(without_timing).collect())
        }
        other => other.clone(),
    }
}

#[test]
fn shards_merged_equal_the_unsharded_run_and_rows_are_the_commands_rows() {
    let dir = tempdir();
    let p = dir.path();
    std::fs::write(p.join("s.toml"), SWEEP_STUDY).unwrap();
    ok(&["study", "s.toml", "--out", "full", "--quiet"], p);
    for i in 1..=3 {
        let shard = format!("{i}/3");
        ok(
            &[
                "study", "s.toml", "--out", "sh", "--shard", &shard, "--quiet",
            ],
            p,
        );
    }
    // a shard writes its shard file only, not the study's files
    assert!(p.join("sh/shard-0002-of-0003.json").is_file());
    assert!(!p.join("sh/study.csv").exists());
    ok(&["merge", "sh", "--quiet"], p);
    for f in ["study.csv", "study_points.csv"] {
        let a = std::fs::read(p.join("full").join(f)).unwrap();
        let b = std::fs::read(p.join("sh").join(f)).unwrap();
        assert!(a == b, "{f} of the merge differs from the unsharded run's");
    }
    let (a, b) = (
        json(&p.join("full/study.json")),
        json(&p.join("sh/study.json")),
    );
    assert_eq!(without_timing(&a), without_timing(&b));
    assert_ne!(
        a,
        without_timing(&a),
        "study.json has timing fields to leave out"
    );
    assert_eq!(a["complete"], true);
    assert_eq!(a["points_total"], 4);
    for f in ["study_map.svg", "study_map.png"] {
        assert!(
            p.join("full").join(f).is_file() && p.join("sh").join(f).is_file(),
            "{f}"
        );
    }

    // the rows of a point are those of its own command on its configuration
    let csv = std::fs::read_to_string(p.join("full/study.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(header
        .starts_with("study_index,excitation.spin_bar,preload.force_n,direction,index,omega_bar,"));
    let point2: Vec<&str> = lines
        .filter(|l| l.starts_with("2,"))
        .map(|l| l.splitn(4, ',').nth(3).unwrap())
        .collect();
    assert!(
        csv.contains("\n2,0.5,200,up,"),
        "point 2 is spin 0.5, force 200"
    );
    let own = ok(
        &[
            "sweep",
            "--omega-bars",
            "2.0,2.9",
            "--direction",
            "up",
            "--set",
            "excitation.spin_bar=0.5",
            "--set",
            "preload.force_n=200.0",
            "--out",
            "own",
            "--quiet",
        ],
        p,
    );
    let _ = own;
    let own = std::fs::read_to_string(p.join("own/sweep.csv")).unwrap();
    let own_rows: Vec<&str> = own.lines().skip(1).collect();
    assert_eq!(point2, own_rows);
    assert_eq!(own_rows.len(), 2);
}

#[test]
fn the_grid_is_the_product_in_file_order_last_key_fastest() {
    let dir = tempdir();
    let p = dir.path();
    std::fs::write(p.join("m.toml"), MODES_STUDY).unwrap();
    ok(&["study", "m.toml", "--out", "o", "--quiet"], p);
    let pts = std::fs::read_to_string(p.join("o/study_points.csv")).unwrap();
    let lead: Vec<String> = pts
        .lines()
        .skip(1)
        .map(|l| l.split(',').take(3).collect::<Vec<_>>().join(","))
        .collect();
    assert_eq!(
        lead,
        ["0,8,0", "1,8,0.5", "2,8,1", "3,12,0", "4,12,0.5", "5,12,1"]
    );
    // and each point really ran on its values: point 4 is `modes` at disk mass 12, spin 0.5
    let own = ok(
        &[
            "modes",
            "--format",
            "csv",
            "--set",
            "rotor.disk_mass_kg=12",
            "--set",
            "excitation.spin_bar=0.5",
        ],
        p,
    );
    let csv = std::fs::read_to_string(p.join("o/study.csv")).unwrap();
    let rows4: Vec<&str> = csv
        .lines()
        .filter(|l| l.starts_with("4,"))
        .map(|l| l.splitn(4, ',').nth(3).unwrap())
        .collect();
    assert_eq!(rows4, own.lines().skip(1).collect::<Vec<_>>());
    let meta = json(&p.join("o/study.json"));
    assert_eq!(meta["points"][4]["values"]["rotor.disk_mass_kg"], 12.0);
    assert_eq!(meta["points"][4]["values"]["excitation.spin_bar"], 0.5);
    assert!(meta["order"].as_str().unwrap().contains("last key fastest"));
    let grid = meta["grid"].as_array().unwrap();
    assert_eq!(grid.len(), 6);
    assert_eq!(grid[4], serde_json::json!([12.0, 0.5]));
    assert_eq!(grid[2], serde_json::json!([8.0, 1.0]));
    assert_eq!(meta["hash"].as_str().unwrap().len(), 64);
}

#[test]
fn missing_and_duplicate_shards_are_listed_and_nothing_is_merged() {
    let dir = tempdir();
    let p = dir.path();
    std::fs::write(p.join("m.toml"), MODES_STUDY).unwrap();
    for i in [1, 3] {
        let shard = format!("{i}/3");
        ok(
            &[
                "study", "m.toml", "--out", "sh", "--shard", &shard, "--quiet",
            ],
            p,
        );
    }
    let (code, err) = fails(&["merge", "sh"], p);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("missing") && err.contains("shard-0002-of-0003.json"),
        "{err}"
    );
    assert!(!p.join("sh/study.csv").exists());
    ok(
        &[
            "study", "m.toml", "--out", "sh", "--shard", "2/3", "--quiet",
        ],
        p,
    );
    std::fs::copy(
        p.join("sh/shard-0001-of-0003.json"),
        p.join("sh/shard-0001-copy.json"),
    )
    .unwrap();
    let (code, err) = fails(&["merge", "sh"], p);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("duplicate")
            && err.contains("shard-0001-copy.json")
            && err.contains("shard-0001-of-0003.json"),
        "{err}"
    );
    assert!(!err.contains("missing"), "{err}");
    std::fs::remove_file(p.join("sh/shard-0001-copy.json")).unwrap();
    ok(&["merge", "sh", "--quiet"], p);
    assert!(p.join("sh/study.csv").is_file());
}

#[test]
fn a_shard_of_another_study_is_refused() {
    let dir = tempdir();
    let p = dir.path();
    std::fs::write(p.join("m.toml"), MODES_STUDY).unwrap();
    ok(
        &[
            "study", "m.toml", "--out", "sh", "--shard", "1/2", "--quiet",
        ],
        p,
    );
    // the same study file on another fixed configuration: another hash
    ok(
        &[
            "study",
            "m.toml",
            "--out",
            "sh",
            "--shard",
            "2/2",
            "--quiet",
            "--set",
            "damping.coefficient_n_s_m=400",
        ],
        p,
    );
    let (code, err) = fails(&["merge", "sh"], p);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("different studies"), "{err}");
    assert!(
        err.contains("shard-0001-of-0002.json") && err.contains("shard-0002-of-0002.json"),
        "{err}"
    );
    let (a, b) = (
        json(&p.join("sh/shard-0001-of-0002.json")),
        json(&p.join("sh/shard-0002-of-0002.json")),
    );
    assert_ne!(a["hash"], b["hash"]);
    assert!(!p.join("sh/study.csv").exists());
    // and the same study cut into another number of shards
    ok(
        &["study", "m.toml", "--out", "n", "--shard", "1/2", "--quiet"],
        p,
    );
    ok(
        &["study", "m.toml", "--out", "n", "--shard", "2/3", "--quiet"],
        p,
    );
    ok(
        &["study", "m.toml", "--out", "n", "--shard", "3/3", "--quiet"],
        p,
    );
    let (code, err) = fails(&["merge", "n"], p);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("N = 2") && err.contains("N = 3"), "{err}");
    assert!(!p.join("n/study.csv").exists());
}

#[test]
fn a_resumed_study_keeps_the_finished_points() {
    let dir = tempdir();
    let p = dir.path();
    std::fs::write(p.join("m.toml"), MODES_STUDY).unwrap();
    ok(&["study", "m.toml", "--out", "o", "--quiet"], p);
    let first = std::fs::read(p.join("o/study.csv")).unwrap();
    // a lost point is run again, the others are kept
    std::fs::remove_file(p.join("o/points/000003/point.json")).unwrap();
    let out = ok(&["study", "m.toml", "--out", "o", "--quiet", "--resume"], p);
    assert!(out.contains("6 done (5 kept"), "{out}");
    assert_eq!(first, std::fs::read(p.join("o/study.csv")).unwrap());
}

#[test]
fn a_smaller_study_in_the_same_folder_leaves_no_point_of_the_larger_one() {
    let dir = tempdir();
    let p = dir.path();
    std::fs::write(p.join("m.toml"), MODES_STUDY).unwrap();
    ok(&["study", "m.toml", "--out", "o", "--quiet"], p);
    let small = MODES_STUDY.replace("to = 1.0, points = 3", "to = 0.0, points = 1");
    std::fs::write(p.join("s.toml"), small).unwrap();
    // a folder that is not a point is not the study's to remove
    std::fs::create_dir_all(p.join("o/points/notes")).unwrap();
    ok(&["study", "s.toml", "--out", "o", "--quiet"], p);
    let mut left: Vec<String> = std::fs::read_dir(p.join("o/points"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    left.sort();
    assert_eq!(left, ["000000", "000001", "notes"]);
    let rows = std::fs::read_to_string(p.join("o/study.csv")).unwrap();
    let indices: std::collections::BTreeSet<&str> = rows
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(indices.into_iter().collect::<Vec<_>>(), ["0", "1"]);
}

#[test]
fn a_failing_point_is_recorded_and_the_study_exits_1() {
    let dir = tempdir();
    let p = dir.path();
    // two continuation points cannot cover the range: `frc` exits 1 after writing its rows
    std::fs::write(
        p.join("f.toml"),
        "[study]\nanalysis = \"frc\"\n[study.options]\nfrom = 0.5\nto = 0.6\nharmonics = 3\n\
         max_points = 2\nno_stability = true\n[study.vary]\n\"damping.coefficient_n_s_m\" = [400, 500]\n",
    )
    .unwrap();
    let (code, err) = fails(
        &[
            "study",
            "f.toml",
            "--out",
            "o",
            "--quiet",
            "--set",
            "excitation.unbalance_eccentricity_m=0",
        ],
        p,
    );
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("2 of 2 study points failed"), "{err}");
    let meta = json(&p.join("o/study.json"));
    assert_eq!(meta["points_failed"], 2);
    assert_eq!(meta["points"][0]["outcome"], "failed");
    assert!(meta["points"][0]["message"]
        .as_str()
        .unwrap()
        .contains("covered"));
    // the command's rows are kept
    assert_eq!(meta["points"][0]["rows"], 2);
}

#[test]
fn study_file_errors_exit_2_naming_the_key_before_anything_runs() {
    let dir = tempdir();
    let p = dir.path();
    let cases: &[(&str, &str)] = &[
        ("[study]\nanalysis = \"swep\"\n", "study.analysis"),
        ("[study]\nanalysis = \"modes\"\nvaryy = 1\n", "study.varyy"),
        ("[study]\nanalysis = \"sweep\"\n[study.options]\nomega_bar = 2\n", "study.options.omega_bar"),
        ("[study]\nanalysis = \"sweep\"\n[study.options]\nomega_bars = \"fast\"\n", "study.options.omega_bars"),
        ("[study]\nanalysis = \"sweep\"\n[study.options]\nout = \"x\"\n", "study.options.out"),
        ("[study]\nanalysis = \"modes\"\n[study.vary]\n\"excitation.spin\" = [1]\n", "study.vary.\"excitation.spin\""),
        ("[study]\nanalysis = \"modes\"\n[study.vary]\n\"excitation.spin_bar\" = []\n", "study.vary.\"excitation.spin_bar\""),
        ("[study]\nanalysis = \"modes\"\n[study.vary]\n\"excitation.spin_bar\" = [0.1, \"a\"]\n", "study.vary.\"excitation.spin_bar\"[1]"),
        ("[study]\nanalysis = \"modes\"\n[study.vary]\n\"excitation.spin_bar\" = \"fast\"\n", "study.vary.\"excitation.spin_bar\""),
        ("[study]\nanalysis = \"modes\"\n[study.vary]\n\"excitation.spin_bar\" = { from = 0, to = 1, points = 0 }\n", "study.vary.\"excitation.spin_bar\".points"),
        ("[study]\nanalysis = \"modes\"\n[study.vary]\n\"bearing.ball_count\" = [7, 7.5]\n", "study.vary.\"bearing.ball_count\""),
        // the model refuses the last point: nothing has run when it says so
        ("[study]\nanalysis = \"modes\"\n[study.vary]\n\"rotor.disk_mass_kg\" = [10, 11]\n\"bearing.ball_count\" = [7, 40]\n", "bearing.ball_count"),
        ("[study]\nanalysis = \"modes\"\n[study.vary]\n\"excitation.spin_bar\" = [0.5, 200]\n", "excitation.spin_bar"),
        // two keys of one exclusive group: the second would replace the first at every point
        ("[study]\nanalysis = \"modes\"\n[study.vary]\n\"preload.force_n\" = [200, 300]\n\"preload.contact_angle_deg\" = [15, 16]\n", "study.vary.\"preload.force_n\""),
    ];
    for (i, (text, key)) in cases.iter().enumerate() {
        let file = format!("bad{i}.toml");
        let out = format!("out{i}");
        std::fs::write(p.join(&file), text).unwrap();
        let (code, err) = fails(&["study", &file, "--out", &out], p);
        assert_eq!(code, 2, "{text}: {err}");
        assert!(
            err.contains(key),
            "{text}: the message does not name {key}: {err}"
        );
        assert!(!p.join(&out).exists(), "{text}: something ran");
    }
    // the model's refusal names the point and its values
    let (_, err) = fails(&["study", "bad11.toml", "--out", "o"], p);
    assert!(
        err.contains("study point 1 (rotor.disk_mass_kg = 10, bearing.ball_count = 40)"),
        "{err}"
    );
    std::fs::write(p.join("m.toml"), MODES_STUDY).unwrap();
    for bad in ["0/3", "4/3", "2", "x/3"] {
        let (code, err) = fails(&["study", "m.toml", "--out", "o", "--shard", bad], p);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("--shard"), "{err}");
    }
    let (code, err) = fails(&["merge", "nowhere"], p);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn an_interrupted_study_keeps_its_points_and_resumes_to_the_same_files() {
    let dir = tempdir();
    let p = dir.path();
    let text = SWEEP_STUDY.replace(
        "\"excitation.spin_bar\" = [0.3, 0.5]",
        "\"excitation.spin_bar\" = [0.3, 0.4, 0.5]",
    );
    std::fs::write(p.join("s.toml"), text).unwrap();
    ok(&["study", "s.toml", "--out", "whole", "--quiet"], p);
    let mut child = bin()
        .args(["study", "s.toml", "--out", "cut", "--quiet"])
        .current_dir(p)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // SIGINT to the study alone once its first point is finished: it lets the point in
    // progress finish and starts no other
    let first = p.join("cut/points/000000/point.json");
    let t0 = std::time::Instant::now();
    while !first.is_file() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let meta = json(&p.join("cut/study.json"));
    assert_eq!(meta["complete"], false);
    let done = meta["points_done"].as_u64().unwrap();
    assert!((1..6).contains(&done), "{done} points done");
    assert!(!p.join("cut/study.csv.partial").exists());
    let out = ok(
        &["study", "s.toml", "--out", "cut", "--quiet", "--resume"],
        p,
    );
    assert!(out.contains(&format!("6 done ({done} kept")), "{out}");
    for f in ["study.csv", "study_points.csv"] {
        assert_eq!(
            std::fs::read(p.join("whole").join(f)).unwrap(),
            std::fs::read(p.join("cut").join(f)).unwrap(),
            "{f}"
        );
    }
    let (a, b) = (
        json(&p.join("whole/study.json")),
        json(&p.join("cut/study.json")),
    );
    assert_eq!(without_timing(&a), without_timing(&b));
}

#[test]
fn an_orbit_study_has_the_spectral_lines_as_rows_and_the_p2p_in_its_summary() {
    let dir = tempdir();
    let p = dir.path();
    std::fs::write(
        p.join("o.toml"),
        "[study]\nanalysis = \"orbit\"\n[study.options]\nomega_bar = 2.9\nsamples = 4096\n\
         [study.vary]\n\"excitation.spin_bar\" = [0.3, 0.5]\n",
    )
    .unwrap();
    ok(&["study", "o.toml", "--out", "o", "--quiet"], p);
    let lines = std::fs::read_to_string(p.join("o/points/000001/orbit_2.9000_lines.csv")).unwrap();
    let csv = std::fs::read_to_string(p.join("o/study.csv")).unwrap();
    let rows1: Vec<&str> = csv
        .lines()
        .filter(|l| l.starts_with("1,"))
        .map(|l| l.splitn(3, ',').nth(2).unwrap())
        .collect();
    assert_eq!(rows1, lines.lines().skip(1).collect::<Vec<_>>());
    let meta = json(&p.join("o/study.json"));
    let info = &meta["points"][1]["info"];
    let largest = ["xA", "yA", "xB", "yB", "zA"]
        .iter()
        .map(|c| info["p2p"][c].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert_eq!(
        meta["points"][1]["summary"]["max_p2p"].as_f64().unwrap(),
        largest
    );
}

/// A study file varying `keys` (name, number of values) over ranges, of `analysis`.
fn grid_study(analysis: &str, options: &str, keys: &[(&str, usize)]) -> String {
    let mut text = format!("[study]\nanalysis = \"{analysis}\"\n{options}[study.vary]\n");
    for (k, n) in keys {
        text.push_str(&format!(
            "\"{k}\" = {{ from = 1.0, to = 2.0, points = {n} }}\n"
        ));
    }
    text
}

#[test]
fn a_grid_beyond_the_limit_is_refused_before_anything_is_written() {
    let dir = tempdir();
    let p = dir.path();
    let keys = [
        "rotor.disk_mass_kg",
        "excitation.spin_bar",
        "damping.coefficient_n_s_m",
        "rotor.shaft_length_m",
    ];
    // 65536⁴ = 2^64 points wrapped to 0 before; 1000³ = 10^9 was not refused
    let cases = [
        keys.map(|k| (k, 65_536)).to_vec(),
        keys[..3].iter().map(|k| (*k, 1000)).collect(),
    ];
    for (i, grid) in cases.iter().enumerate() {
        let file = format!("g{i}.toml");
        std::fs::write(p.join(&file), grid_study("modes", "", grid)).unwrap();
        let t0 = std::time::Instant::now();
        let (code, err) = fails(&["study", &file, "--out", "o"], p);
        assert_eq!(code, 2, "{err}");
        assert!(
            t0.elapsed().as_secs() < 10,
            "the refusal took {:?}",
            t0.elapsed()
        );
        assert!(
            err.contains("study.vary") && err.contains("more than the limit of 1000000"),
            "{err}"
        );
        for (k, n) in grid {
            assert!(
                err.contains(&format!("study.vary.\"{k}\" ({n} values)")),
                "{err}"
            );
        }
        assert!(!p.join("o").exists(), "something was written");
    }
    // the limit itself is a grid: one shard of it runs, checking only its own first point
    let limit = [(keys[0], 1000), (keys[1], 1000)];
    std::fs::write(p.join("l.toml"), grid_study("modes", "", &limit)).unwrap();
    let out = ok(
        &[
            "study",
            "l.toml",
            "--out",
            "l",
            "--shard",
            "1/100000",
            "--no-precheck",
            "--quiet",
        ],
        p,
    );
    assert!(out.contains("study points 0…9 of 1000000"), "{out}");
    assert!(out.contains("10 done"), "{out}");
}

#[test]
fn every_list_is_limited_to_100000_values() {
    let dir = tempdir();
    let p = dir.path();
    let many = |n: usize| vec!["2.0"; n].join(", ");
    let cases = [
        (
            format!(
                "[study]\nanalysis = \"modes\"\n[study.vary]\n\"rotor.disk_mass_kg\" = [{}]\n",
                (0..100_001)
                    .map(|i| format!("{}.0", 8 + i))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            "study.vary.\"rotor.disk_mass_kg\": 100001 values, more than the limit of 100000",
        ),
        (
            grid_study("modes", "", &[("rotor.disk_mass_kg", 100_001)]),
            "study.vary.\"rotor.disk_mass_kg\".points: must be between 1 and 100000",
        ),
        (
            format!(
                "[study]\nanalysis = \"sweep\"\n[study.options]\nomega_bars = [{}]\n",
                many(100_001)
            ),
            "study.options.omega_bars: 100001 values, more than the limit of 100000",
        ),
    ];
    for (i, (text, want)) in cases.iter().enumerate() {
        let file = format!("l{i}.toml");
        std::fs::write(p.join(&file), text).unwrap();
        let (code, err) = fails(&["study", &file, "--out", "o"], p);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(want), "{want}: {err}");
        assert!(!p.join("o").exists());
    }
    // --omega-bars on the command line (two arguments: one may hold only 128 KiB)
    let half = vec!["2"; 50_000].join(",");
    let rest = |n: usize| vec!["2"; n].join(",");
    for cmd in [&["sweep"][..], &["frc", "--method", "qp"], &["resonances"]] {
        let mut args: Vec<&str> = vec!["--out", "o"];
        args.extend(cmd);
        let over = rest(50_001);
        args.extend(["--omega-bars", &half, "--omega-bars", &over]);
        let (code, err) = fails(&args, p);
        assert_eq!(code, 2, "{cmd:?}: {err}");
        assert!(
            err.contains("--omega-bars: 100001 values, more than the limit of 100000"),
            "{cmd:?}: {err}"
        );
        assert!(!p.join("o").exists());
    }
    // 100000 pass the limit (and meet the next check)
    let full = rest(50_000);
    let (code, err) = fails(
        &[
            "--out",
            "o",
            "frc",
            "--method",
            "qp",
            "--from",
            "1",
            "--omega-bars",
            &half,
            "--omega-bars",
            &full,
        ],
        p,
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--omega-bars: give either the list or the range (--from), not both"),
        "{err}"
    );
}

#[test]
fn the_precheck_says_how_far_it_got_and_can_be_left_to_the_points() {
    let dir = tempdir();
    let p = dir.path();
    std::fs::write(
        p.join("g.toml"),
        grid_study("modes", "", &[("rotor.disk_mass_kg", 50)]),
    )
    .unwrap();
    let run = |extra: &[&str], every: &str| {
        let mut args = vec!["study", "g.toml", "--out", "o", "--shard", "1/50"];
        args.extend(extra);
        let out = bin()
            .args(&args)
            .env("ROTORDYN_PRECHECK_EVERY_MS", every)
            .current_dir(p)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stderr).to_string()
    };
    // a line as often as asked (here after every point), none when quick
    let err = run(&[], "0");
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("study: checking the points before running: "))
        .collect();
    assert_eq!(lines.len(), 50, "{err}");
    assert!(lines[49].contains("50 of 50"), "{err}");
    assert!(!run(&[], "60000").contains("checking the points"));
    assert!(!run(&["--quiet"], "0").contains("checking the points"));
    assert!(run(&["--no-precheck"], "0").contains("checking the points before running: 1 of 1"));

    // skipped, a point the model refuses stops the study when it comes, exit 2 naming it
    std::fs::write(
        p.join("b.toml"),
        "[study]\nanalysis = \"modes\"\n[study.vary]\n\"bearing.ball_count\" = [7, 8, 40]\n",
    )
    .unwrap();
    let (code, err) = fails(&["study", "b.toml", "--out", "b", "--quiet"], p);
    assert_eq!(code, 2, "{err}");
    assert!(!p.join("b").exists(), "the pre-check let something run");
    let (code, err) = fails(
        &["study", "b.toml", "--out", "b", "--quiet", "--no-precheck"],
        p,
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("study point 2 (bearing.ball_count = 40)"),
        "{err}"
    );
    assert!(p.join("b/points/000001/point.json").is_file());
}
