//! `rotordyn frc --method hbm` end to end.

use crate::support::{rotordyn, tempdir};

#[test]
fn frc_writes_the_contract_columns_and_plots() {
    let dir = tempdir();
    let p = dir.path();
    let out = rotordyn(
        &[
            "frc",
            "--method",
            "hbm",
            "--from",
            "1.5",
            "--to",
            "3.0",
            "--harmonics",
            "7",
            "--out",
            "f",
            "--set",
            "excitation.unbalance_eccentricity_m=0",
            "--set",
            "excitation.support_acceleration_m_s2=[0,10,0,10,0]",
        ],
        p,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(p.join("f/frc.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "branch",
        "point",
        "omega_bar",
        "spin_bar",
        "p2p_xA",
        "p2p_yA",
        "p2p_xB",
        "p2p_yB",
        "p2p_zA",
        "stable",
        "bifurcation",
        "residual",
        "harmonics",
    ] {
        assert!(header.contains(&col), "column {col} missing");
    }
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert!(rows.len() > 10);
    let iw = header.iter().position(|c| *c == "omega_bar").unwrap();
    let is = header.iter().position(|c| *c == "stable").unwrap();
    let ir = header.iter().position(|c| *c == "residual").unwrap();
    let first: f64 = rows[0][iw].parse().unwrap();
    let last: f64 = rows.last().unwrap()[iw].parse().unwrap();
    assert!(
        (first - 1.5).abs() < 1e-9 && (last - 3.0).abs() < 1e-6,
        "{first} … {last}"
    );
    assert!(rows.iter().all(|r| r[is] == "true" || r[is] == "false"));
    assert!(rows.iter().all(|r| r[ir].parse::<f64>().unwrap() < 1e-6));
    // the soft resonance of the cylindrical modes folds twice at least
    let folds = rows
        .iter()
        .filter(|r| r.iter().any(|f| f == "fold"))
        .count();
    assert!(folds >= 2, "{folds} folds");
    for f in ["frc_yB.svg", "frc_yB.png", "frc.json"] {
        assert!(p.join("f").join(f).exists(), "{f} missing");
    }
    let svg = std::fs::read_to_string(p.join("f/frc_yB.svg")).unwrap();
    assert!(svg.contains("stable") && svg.contains("bifurcations"));
}

#[test]
fn non_periodic_requests_name_the_lock_ratio_and_exit_2() {
    let dir = tempdir();
    let p = dir.path();
    for args in [vec!["frc"], vec!["frc", "--sweep", "spin"]] {
        let out = rotordyn(&args, p);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("--lock-ratio"), "{err}");
    }
    for (args, key) in [
        (vec!["frc", "--lock-ratio", "pi"], "--lock-ratio"),
        (vec!["frc", "--lock-ratio", "0.3333"], "--lock-ratio"),
        (vec!["frc", "--method", "shooting"], "--method"),
        (vec!["frc", "--harmonics", "0"], "--harmonics"),
        (
            vec![
                "frc",
                "--set",
                "bearing.cage=\"rotating\"",
                "--set",
                "excitation.unbalance_eccentricity_m=0",
            ],
            "cage",
        ),
    ] {
        let out = rotordyn(&args, p);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(key), "{args:?}: {err}");
    }
}

#[test]
fn locked_ratio_and_spin_sweeps_run() {
    let dir = tempdir();
    let p = dir.path();
    let out = rotordyn(
        &[
            "frc",
            "--lock-ratio",
            "2",
            "--from",
            "2.6",
            "--to",
            "3.2",
            "--harmonics",
            "8",
            "--out",
            "l",
            "--format",
            "json",
        ],
        p,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["sweep"], "locked 2/1");
    // ω = 2Ω along the whole curve
    let csv = std::fs::read_to_string(p.join("l/frc.csv")).unwrap();
    for l in csv.lines().skip(1) {
        let f: Vec<f64> = l
            .split(',')
            .skip(2)
            .take(2)
            .map(|x| x.parse().unwrap())
            .collect();
        assert!((f[0] - 2.0 * f[1]).abs() < 1e-9 * f[0], "{l}");
    }
    let out = rotordyn(
        &[
            "frc",
            "--sweep",
            "spin",
            "--from",
            "0.3",
            "--to",
            "1.2",
            "--harmonics",
            "5",
            "--out",
            "s",
            "--set",
            "excitation.support_acceleration_m_s2=[0,0,0,0,0]",
        ],
        p,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn harmonic_tolerance_raises_h_until_the_top_harmonics_are_small() {
    let dir = tempdir();
    let p = dir.path();
    let args = [
        "frc",
        "--from",
        "1.8",
        "--to",
        "2.3",
        "--harmonics",
        "2",
        "--no-stability",
        "--out",
        "h",
        "--format",
        "json",
        "--set",
        "excitation.unbalance_eccentricity_m=0",
        "--set",
        "excitation.support_acceleration_m_s2=[0,10,0,10,0]",
    ];
    let share_at = |extra: &[&str]| -> (u64, f64) {
        let mut a: Vec<&str> = args.to_vec();
        a.extend_from_slice(extra);
        let out = rotordyn(&a, p);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        (
            v["harmonics"].as_u64().unwrap(),
            v["max_harmonic_share"].as_f64().unwrap(),
        )
    };
    let (h0, share0) = share_at(&[]);
    assert_eq!(h0, 2);
    let tol = share0 / 20.0;
    let tol_s = format!("{tol:e}");
    let (h1, share1) = share_at(&["--harmonic-tolerance", &tol_s, "--max-harmonics", "18"]);
    assert!(h1 > 2, "H was not raised");
    assert!(
        share1 <= tol || h1 == 18,
        "share {share1:e} above {tol:e} at H = {h1}"
    );
}

#[test]
fn a_range_crossed_by_a_fold_is_covered_and_said_so_in_frc_json() {
    let dir = tempdir();
    let p = dir.path();
    let out = rotordyn(
        &[
            "frc",
            "--from",
            "2.0",
            "--to",
            "2.6",
            "--harmonics",
            "9",
            "--out",
            "c",
            "--set",
            "excitation.unbalance_eccentricity_m=0",
        ],
        p,
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // the table names each branch's start and end in words, in ω̄
    assert!(stdout.contains("branch 2"), "{stdout}");
    assert!(stdout.contains("fold"), "{stdout}");
    assert!(
        !stdout.contains("rad/s") && !stdout.contains("lambda"),
        "{stdout}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p.join("c/frc.json")).unwrap()).unwrap();
    let c = &v["coverage"];
    assert_eq!(c["complete"], true, "{c}");
    assert_eq!(c["intervals"], serde_json::json!([[2.0, 2.6]]));
    let branches = c["branches"].as_array().unwrap();
    assert!(branches.len() >= 2);
    assert_eq!(branches[0]["end"], "reached_end");
    assert!(branches[0]["stopped"]
        .as_str()
        .unwrap()
        .contains("lower end"));
    assert_eq!(branches[1]["start"], 2.6);
    assert_eq!(branches[1]["direction"], "down");
    // the CSV's branch column follows the branches
    let csv = std::fs::read_to_string(p.join("c/frc.csv")).unwrap();
    let ids: std::collections::BTreeSet<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert!(ids.contains("1") && ids.contains("2"), "{ids:?}");
}

#[test]
fn partial_coverage_exits_non_zero_unless_allowed() {
    let dir = tempdir();
    let p = dir.path();
    let args = [
        "frc",
        "--from",
        "0.5",
        "--to",
        "3.0",
        "--harmonics",
        "5",
        "--no-stability",
        "--max-points",
        "12",
        "--out",
        "p",
        "--set",
        "excitation.unbalance_eccentricity_m=0",
    ];
    let out = rotordyn(&args, p);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("not covered") && err.contains("--allow-partial"),
        "{err}"
    );
    assert!(err.contains("point limit"), "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p.join("p/frc.json")).unwrap()).unwrap();
    assert_eq!(v["coverage"]["complete"], false);
    assert_eq!(v["points"], 12);
    let mut allowed = args.to_vec();
    allowed.push("--allow-partial");
    let out = rotordyn(&allowed, p);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("warning") && err.contains("not covered"),
        "{err}"
    );
}

#[test]
fn a_start_inside_the_soft_resonance_band_succeeds() {
    let dir = tempdir();
    let p = dir.path();
    let out = rotordyn(
        &[
            "frc",
            "--from",
            "2.2",
            "--to",
            "2.4",
            "--harmonics",
            "9",
            "--out",
            "s",
            "--format",
            "json",
            "--set",
            "excitation.unbalance_eccentricity_m=0",
        ],
        p,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["coverage"]["complete"], true);
    assert_eq!(
        v["coverage"]["branches"][0]["start_method"],
        "amplitude_homotopy"
    );
}
