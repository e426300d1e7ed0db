//! The command-line tool end to end, as a user runs it: the default command, `check`, `modes`,
//! `init`, `--set`, `--config` and `campbell`.

use crate::support::{ok, ok_json, tempdir, user_error};

#[test]
fn no_command_runs_the_report_on_the_paper_case() {
    let dir = tempdir();
    // without a command the report goes to rotordyn-out/; what is checked here (the modes
    // table, the page) needs no more than a short, coarse range (the report's own test,
    // `report`, covers the paper's range): the torus over the default 0.2…7 would take a minute
    let out = ok(
        &[
            "--quiet",
            "--set",
            "sweep.omega_bar_from=0.4",
            "--set",
            "sweep.omega_bar_to=0.8",
            "--set",
            "sweep.points=9",
            "--set",
            "campbell.points=5",
        ],
        dir.path(),
    );
    assert!(out.contains("Natural frequencies") && out.contains("Report written to"));
    for w in ["axial", "cylindrical", "conical", "forward", "backward"] {
        assert!(out.contains(w), "{w} missing in {out}");
    }
    assert!(dir.path().join("rotordyn-out/index.html").exists());
}

#[test]
fn check_json_carries_the_contract_keys_and_consistent_physics() {
    let dir = tempdir();
    let v = ok_json(&["check", "--format", "json"], dir.path());
    for key in [
        "force_n",
        "axial_approach_m",
        "contact_angle_deg",
        "ball_load_n",
    ] {
        assert!(v["preload"][key].as_f64().unwrap() > 0.0, "preload.{key}");
    }
    assert!((v["preload"]["contact_angle_deg"].as_f64().unwrap() - 15.0).abs() < 1e-9);
    let g = &v["geometry"];
    let af = g["free_contact_angle_deg"].as_f64().unwrap().to_radians();
    assert!((af.to_degrees() - 11.23).abs() < 0.01);
    // z0 from Harris's pure-thrust relation δa = A0 sin(α − αf)/cos α
    let a0 = g["groove_centre_distance_a0_m"].as_f64().unwrap();
    let a = 15f64.to_radians();
    let z0 = v["preload"]["axial_approach_m"].as_f64().unwrap();
    assert!((z0 - a0 * (a - af).sin() / a.cos()).abs() < 1e-15);
    // Fa0 = N Kn δ^1.5 sin α
    let kn = g["kn_n_per_m1_5"].as_f64().unwrap();
    let delta = a0 * (af.cos() / a.cos() - 1.0);
    let fa = 7.0 * kn * delta.powf(1.5) * a.sin();
    assert!((v["preload"]["force_n"].as_f64().unwrap() / fa - 1.0).abs() < 1e-9);
    let k = v["stiffness_n_per_m"].as_array().unwrap();
    assert_eq!(k.len(), 5);
    assert!(k.iter().all(|r| r.as_array().unwrap().len() == 5));
    let w1 = v["omega1_rad_s"].as_f64().unwrap();
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 5);
    let mut last = 0.0;
    for (i, m) in modes.iter().enumerate() {
        assert_eq!(m["index"].as_u64().unwrap() as usize, i + 1);
        let w = m["omega_rad_s"].as_f64().unwrap();
        assert!(w >= last);
        last = w;
        assert!((m["omega_bar"].as_f64().unwrap() - w / w1).abs() < 1e-12);
        assert!((m["freq_hz"].as_f64().unwrap() - w / (2.0 * std::f64::consts::PI)).abs() < 1e-9);
        assert!(["axial", "cylindrical", "conical"].contains(&m["shape"].as_str().unwrap()));
        assert!(["forward", "backward", "none"].contains(&m["whirl"].as_str().unwrap()));
        assert!(m["damping_ratio"].as_f64().unwrap() > 0.0);
    }
    // modes --format json prints the same object
    let m = ok_json(&["modes", "--format", "json"], dir.path());
    assert_eq!(m["modes"], v["modes"]);
}

#[test]
fn init_writes_the_default_and_a_file_round_trips() {
    let dir = tempdir();
    ok(&["init", "my.toml"], dir.path());
    let text = std::fs::read_to_string(dir.path().join("my.toml")).unwrap();
    assert!(text.contains("contact_angle_deg = 15.0"));
    user_error(&["init", "my.toml"], dir.path(), "--force");
    let a = ok_json(&["modes", "--format", "json"], dir.path());
    let b = ok_json(
        &["--config", "my.toml", "modes", "--format", "json"],
        dir.path(),
    );
    assert_eq!(a["modes"], b["modes"]);
}

#[test]
fn set_overrides_and_replaces_the_other_preload_keys() {
    let dir = tempdir();
    let v = ok_json(
        &["check", "--format", "json", "--set", "preload.force_n=500"],
        dir.path(),
    );
    assert!((v["preload"]["force_n"].as_f64().unwrap() - 500.0).abs() < 1e-6);
    assert!(v["preload"]["contact_angle_deg"].as_f64().unwrap() > 15.0);
    // a file with a force key replaces the default's angle, and --set can replace it again
    std::fs::write(dir.path().join("f.toml"), "[preload]\nforce_n = 100.0\n").unwrap();
    let v = ok_json(
        &["--config", "f.toml", "check", "--format", "json"],
        dir.path(),
    );
    assert!((v["preload"]["force_n"].as_f64().unwrap() - 100.0).abs() < 1e-6);
    let v = ok_json(
        &[
            "--config",
            "f.toml",
            "--set",
            "preload.contact_angle_deg=20",
            "check",
            "--format",
            "json",
        ],
        dir.path(),
    );
    assert!((v["preload"]["contact_angle_deg"].as_f64().unwrap() - 20.0).abs() < 1e-9);
    // spin in rad/s replaces spin_bar
    let v = ok_json(
        &[
            "--set",
            "excitation.spin_rad_s=0",
            "modes",
            "--format",
            "json",
        ],
        dir.path(),
    );
    assert_eq!(v["spin_rad_s"].as_f64().unwrap(), 0.0);
}

#[test]
fn linear_bearings_and_gravity() {
    let dir = tempdir();
    user_error(
        &["--set", "bearing.model=\"linear\"", "modes"],
        dir.path(),
        "bearing.radial_stiffness_n_m",
    );
    let v = ok_json(
        &[
            "--set",
            "bearing.model=\"linear\"",
            "--set",
            "bearing.radial_stiffness_n_m=1e8",
            "--set",
            "bearing.axial_stiffness_n_m=3e7",
            "modes",
            "--format",
            "json",
        ],
        dir.path(),
    );
    assert!(v["preload"].is_null());
    let w1 = v["omega1_rad_s"].as_f64().unwrap();
    let m = v["rotor"]["total_mass_kg"].as_f64().unwrap();
    assert!((w1 - (3e7 / m).sqrt()).abs() < 1e-6 * w1);
    let g = ok_json(
        &["--set", "gravity.enabled=true", "check", "--format", "json"],
        dir.path(),
    );
    let q = g["static_displacement_m"].as_array().unwrap();
    assert!(q[1].as_f64().unwrap() < 0.0 && q[3].as_f64().unwrap() < 0.0);
}

#[test]
fn bad_configurations_name_the_key_and_exit_2() {
    let dir = tempdir();
    let p = dir.path();
    let cases: &[(&str, &str)] = &[
        ("rotor.shaft_lenght_m=0.5", "shaft_lenght_m"),
        ("rotor.disk_mass_kg=\"ten\"", "rotor.disk_mass_kg"),
        ("rotor.disk_mass_kg=-10", "rotor.disk_mass_kg"),
        ("rotor.shaft_length_m=0", "rotor.shaft_length_m"),
        ("rotor.shaft_diameter_m=nan", "rotor.shaft_diameter_m"),
        ("rotor.disk_position_m=0.7", "rotor.disk_position_m"),
        ("bearing.ball_count=2", "bearing.ball_count"),
        ("bearing.ball_count=-7", "bearing.ball_count"),
        ("bearing.groove_radius_m=5.0e-3", "bearing.groove_radius_m"),
        (
            "bearing.outer_race_radius_m=27.0e-3",
            "bearing.outer_race_radius_m",
        ),
        ("bearing.youngs_modulus_pa=0", "bearing.youngs_modulus_pa"),
        ("bearing.poisson_ratio=0.6", "bearing.poisson_ratio"),
        ("bearing.poisson_ratio=-1", "bearing.poisson_ratio"),
        ("bearing.model=\"roller\"", "bearing.model"),
        ("bearing.cage=\"spinning\"", "bearing.cage"),
        ("bearing.kn_n_per_m1_5=-1", "bearing.kn_n_per_m1_5"),
        ("preload.contact_angle_deg=5", "preload.contact_angle_deg"),
        ("preload.force_n=-3", "preload.force_n"),
        ("preload.axial_approach_m=0", "preload.axial_approach_m"),
        ("damping.coefficient_n_s_m=-1", "damping.coefficient_n_s_m"),
        (
            "excitation.unbalance_eccentricity_m=inf",
            "excitation.unbalance_eccentricity_m",
        ),
        (
            "excitation.support_acceleration_m_s2=[0, 1]",
            "excitation.support_acceleration_m_s2",
        ),
        ("gravity.direction=[0, 0, 0]", "gravity.direction"),
        ("nosuchsection.x=1", "nosuchsection"),
    ];
    for (set, key) in cases {
        user_error(&["--set", set, "check"], p, key);
    }
    std::fs::write(
        p.join("two.toml"),
        "[preload]\nforce_n = 100.0\ncontact_angle_deg = 15.0\n",
    )
    .unwrap();
    user_error(&["--config", "two.toml", "check"], p, "preload.force_n");
    std::fs::write(p.join("syntax.toml"), "[rotor\nshaft_length_m = 1\n").unwrap();
    user_error(&["--config", "syntax.toml", "check"], p, "syntax.toml");
    user_error(&["--config", "missing.toml", "check"], p, "missing.toml");
    user_error(&["campbell", "--points", "1"], p, "points");
    user_error(
        &["campbell", "--spin-bar-from", "2", "--spin-bar-to", "1"],
        p,
        "spin-bar-from",
    );
}

#[test]
fn campbell_writes_csv_svg_and_png() {
    let dir = tempdir();
    let p = dir.path();
    let v = ok_json(
        &[
            "campbell",
            "--spin-bar-from",
            "0",
            "--spin-bar-to",
            "2",
            "--points",
            "11",
            "--format",
            "json",
            "--out",
            "out",
        ],
        p,
    );
    assert_eq!(v["tracks"].as_array().unwrap().len(), 5);
    let csv = std::fs::read_to_string(p.join("out/campbell.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "spin_bar,spin_rad_s,mode,shape,whirl,omega_rad_s,freq_hz,omega_bar,damping_ratio"
    );
    assert_eq!(lines.count(), 11 * 5);
    let png = std::fs::read(p.join("out/campbell.png")).unwrap();
    assert!(png.len() > 10_000 && png.starts_with(b"\x89PNG"));
    let svg = std::fs::read_to_string(p.join("out/campbell.svg")).unwrap();
    assert!(
        svg.contains("<svg") && svg.contains("Campbell diagram") && svg.contains("conical forward")
    );
}
