//! `rotordyn poincare`: a command added in four files (the engine's module and its line, the
//! command's module and its line), run as a user would.

use crate::support::{ok_json, read_json, tempdir, user_error};

#[test]
fn a_section_of_the_joint_response_is_a_curve_with_its_files() {
    let dir = tempdir();
    let d = dir.path();
    // linear bearings, both excitations, ω/Ω = √2: a 2-torus, whose section is a closed curve
    let v = ok_json(
        &[
            "poincare",
            "--omega-bar",
            "0.70710678",
            "--points",
            "200",
            "--discard",
            "5",
            "--set",
            "bearing.model=\"linear\"",
            "--set",
            "bearing.radial_stiffness_n_m=1.2e8",
            "--set",
            "bearing.axial_stiffness_n_m=4e7",
            "--format",
            "json",
            "--out",
            "out",
        ],
        d,
    );
    assert_eq!(v["shape"]["kind"], "curve", "{v}");
    assert_eq!(v["points"], 200);
    let dim = v["shape"]["correlation_dimension"].as_f64().unwrap();
    assert!((dim - 1.0).abs() < 0.2, "D₂ = {dim}");
    for ext in ["csv", "json", "svg", "png"] {
        let p = d.join("out").join(format!("poincare_0.7071.{ext}"));
        assert!(p.exists(), "{} missing", p.display());
    }
    let csv = std::fs::read_to_string(d.join("out/poincare_0.7071.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "index,t_s,xA,yA,xB,yB,zA,vxA_m_s,vyA_m_s,vxB_m_s,vyB_m_s,vzA_m_s"
    );
    assert_eq!(lines.count(), 200);
    assert_eq!(read_json(&d.join("out/poincare_0.7071.json")), v);
    let manifest = read_json(&d.join("out/manifest.json"));
    let run = &manifest["runs"][0];
    assert_eq!(run["command"], "poincare", "{manifest}");
    assert_eq!(run["complete"], true, "{manifest}");
}

#[test]
fn bad_options_name_their_flag() {
    let dir = tempdir();
    let d = dir.path();
    user_error(
        &["poincare", "--omega-bar", "0.5", "--points", "3"],
        d,
        "--points: must be between 16",
    );
    user_error(
        &["poincare", "--omega-bar", "-1"],
        d,
        "--omega-bar: must be a positive number",
    );
    user_error(
        &["poincare", "--omega-bar", "0.5", "--plot", "xB"],
        d,
        "--plot:",
    );
    user_error(
        &[
            "poincare",
            "--omega-bar",
            "0.5",
            "--strobe",
            "spin",
            "--set",
            "excitation.spin_bar=0",
        ],
        d,
        "--strobe spin",
    );
}
