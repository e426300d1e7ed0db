//! `rotordyn frc --method qp` and `rotordyn orbit --method qp` end to end.

use crate::support::{rotordyn, tempdir};

#[test]
fn frc_qp_at_given_points_writes_the_contract_columns() {
    let dir = tempdir();
    let p = dir.path();
    let out = rotordyn(
        &[
            "frc",
            "--method",
            "qp",
            "--omega-bars",
            "0.3,0.5,0.7071",
            "--out",
            "q",
            "--quiet",
            "--time-checks",
            "1",
        ],
        p,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(p.join("q/frc.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "omega_bar",
        "p2p_xA",
        "p2p_yA",
        "p2p_xB",
        "p2p_yB",
        "p2p_zA",
        "stable",
        "harmonics",
        "grid",
        "envelope_error",
        "fine_residual",
        "max_lyapunov",
        "time_check",
        "quality",
    ] {
        assert!(header.contains(&col), "missing column {col}");
    }
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for r in &rows {
        assert_eq!(r[col("quality")], "ok");
        assert_eq!(r[col("stable")], "true");
        let p2p: f64 = r[col("p2p_yB")].parse().unwrap();
        assert!(p2p > 0.0 && p2p < 1.0);
    }
    let w: f64 = rows[2][col("omega_bar")].parse().unwrap();
    assert_eq!(
        w,
        "0.7071".parse::<f64>().unwrap(),
        "solved at exactly the given ω̄"
    );
    assert_eq!(rows[0][col("time_check")], "agrees");
    for f in ["frc.json", "frc_yB.svg", "frc_yB.png", "frc_zA.png"] {
        assert!(p.join("q").join(f).exists(), "{f}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p.join("q/frc.json")).unwrap()).unwrap();
    assert_eq!(json["method"], "qp");
    assert_eq!(json["coverage"], 1.0);
}

#[test]
fn frc_qp_continues_a_short_curve() {
    let dir = tempdir();
    let p = dir.path();
    let out = rotordyn(
        &[
            "frc",
            "--method",
            "qp",
            "--from",
            "0.3",
            "--to",
            "0.6",
            "--no-stability",
            "--format",
            "json",
            "--out",
            "c",
        ],
        p,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["stop"], "ReachedEnd");
    assert!(json["points"].as_u64().unwrap() >= 3);
    assert_eq!(json["quality"]["ok"], json["points"]);
}

#[test]
fn frc_qp_refuses_bad_flags_with_exit_code_2() {
    let dir = tempdir();
    let p = dir.path();
    for (args, needle) in [
        (
            vec!["frc", "--method", "qp", "--truncation", "hexagon"],
            "--truncation",
        ),
        (
            vec!["frc", "--method", "qp", "--oversampling", "2"],
            "--oversampling",
        ),
        (
            vec![
                "frc",
                "--method",
                "qp",
                "--omega-bars",
                "0.5",
                "--from",
                "0.3",
            ],
            "--omega-bars",
        ),
        (
            vec!["frc", "--method", "qp", "--omega-bars", "0.5,-1"],
            "--omega-bars",
        ),
        (
            vec!["frc", "--method", "qp", "--support-harmonics", "0"],
            "--support-harmonics",
        ),
        (
            vec!["frc", "--method", "qp", "--lock-ratio", "2"],
            "--lock-ratio",
        ),
        (
            vec![
                "frc",
                "--method",
                "qp",
                "--set",
                "bearing.cage=\"rotating\"",
                "--omega-bars",
                "0.5",
            ],
            "cage",
        ),
        (
            vec!["orbit", "--method", "magic", "--omega-bar", "0.5"],
            "--method",
        ),
    ] {
        let out = rotordyn(&args, p);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn orbit_qp_writes_the_trajectory_on_the_torus() {
    let dir = tempdir();
    let p = dir.path();
    let out = rotordyn(
        &[
            "orbit",
            "--method",
            "qp",
            "--omega-bar",
            "0.7071",
            "--samples",
            "4000",
            "--format",
            "json",
            "--out",
            "o",
        ],
        p,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["stable"], true);
    assert_eq!(json["time_check"]["stable"], true);
    let envelope = json["p2p"]["yB"].as_f64().unwrap();
    // the trajectory stays inside the envelope and comes close to it
    let csv = std::fs::read_to_string(p.join("o/orbit_0.7071_qp.csv")).unwrap();
    let yb: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(5).unwrap().parse().unwrap())
        .collect();
    assert_eq!(yb.len(), 4000);
    let (lo, hi) = yb
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    assert!(
        hi - lo <= envelope * (1.0 + 1e-3) && hi - lo > 0.95 * envelope,
        "{} vs {envelope}",
        hi - lo
    );
    let lines = std::fs::read_to_string(p.join("o/orbit_0.7071_qp_lines.csv")).unwrap();
    assert!(lines.starts_with("k_spin,k_support,omega_over_omega1,label"));
    assert!(p.join("o/orbit_0.7071_qp.png").exists());
}
