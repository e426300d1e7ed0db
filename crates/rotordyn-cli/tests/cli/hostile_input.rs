//! Hostile but realistic input, generated: every configuration key × kinds of bad value (wrong
//! type, sign, zero, non-finite, huge, tiny), the physically impossible bearings of the issue,
//! and every numerical option × bad values. Each must exit with status 2, name the key or flag,
//! print no panic, and write nothing.
//!
//! The table of what is bad for which key is written here from the physics, independently of
//! the tool's own rule table (`validate::RULES`).

use crate::support::{bin, tempdir, user_error};
use std::path::Path;

/// Kinds of bad value for a real-valued key.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum K {
    Text,
    Negative,
    Zero,
    Nan,
    Inf,
    NegInf,
    Huge,
    Tiny,
}

const ALL: &[K] = &[
    K::Text,
    K::Negative,
    K::Zero,
    K::Nan,
    K::Inf,
    K::NegInf,
    K::Huge,
    K::Tiny,
];
/// Zero and tiny are legal (a damping, an eccentricity, a position, an angle that may be 0).
const ZERO_OK: &[K] = &[K::Text, K::Negative, K::Nan, K::Inf, K::NegInf, K::Huge];
/// Signed quantities: negative, zero and tiny are legal.
const SIGNED: &[K] = &[K::Text, K::Nan, K::Inf, K::NegInf, K::Huge];

fn value(k: K) -> &'static str {
    match k {
        K::Text => "\"abc\"",
        K::Negative => "-1.0",
        K::Zero => "0.0",
        K::Nan => "nan",
        K::Inf => "inf",
        K::NegInf => "-inf",
        K::Huge => "1e300",
        K::Tiny => "1e-300",
    }
}

/// Real-valued keys with the kinds of value that are bad for them.
const REAL_KEYS: &[(&str, &[K])] = &[
    ("rotor.shaft_length_m", ALL),
    ("rotor.shaft_diameter_m", ALL),
    ("rotor.shaft_density_kg_m3", ALL),
    ("rotor.disk_position_m", ZERO_OK),
    ("rotor.disk_mass_kg", ALL),
    ("rotor.disk_diametral_inertia_kg_m2", ALL),
    ("rotor.disk_polar_inertia_kg_m2", ALL),
    ("bearing.outer_race_radius_m", ALL),
    ("bearing.inner_race_radius_m", ALL),
    ("bearing.groove_radius_m", ALL),
    ("bearing.ball_diameter_m", ALL),
    ("bearing.youngs_modulus_pa", ALL),
    // −1 is the thermodynamic limit, excluded; 0 is legal (cork)
    (
        "bearing.poisson_ratio",
        &[K::Text, K::Negative, K::Nan, K::Inf, K::NegInf, K::Huge],
    ),
    ("bearing.free_contact_angle_deg", ZERO_OK),
    ("bearing.kn_n_per_m1_5", ALL),
    ("bearing.cage_phase_deg", SIGNED),
    ("bearing.radial_stiffness_n_m", ALL),
    ("bearing.axial_stiffness_n_m", ALL),
    ("preload.force_n", ALL),
    ("preload.axial_approach_m", ALL),
    // tiny is below the free contact angle: no preload reaches it
    ("preload.contact_angle_deg", ALL),
    ("damping.coefficient_n_s_m", ZERO_OK),
    ("excitation.unbalance_eccentricity_m", ZERO_OK),
    ("excitation.spin_bar", SIGNED),
    ("excitation.spin_rad_s", SIGNED),
    ("gravity.acceleration_m_s2", ZERO_OK),
    ("campbell.spin_bar_from", ZERO_OK),
    (
        "campbell.spin_bar_to",
        &[
            K::Text,
            K::Negative,
            K::Zero,
            K::Nan,
            K::Inf,
            K::NegInf,
            K::Huge,
        ],
    ),
    ("sweep.omega_bar_from", ALL),
    ("sweep.omega_bar_to", ALL),
    ("sweep.rtol", ALL),
    ("sweep.atol", ALL),
    ("sweep.window_periods", ALL),
    ("sweep.max_window_periods", ALL),
    ("sweep.steady_tolerance", ALL),
    ("sweep.displacement_bound_z0", ALL),
    ("sweep.error_floor", ZERO_OK),
    ("sweep.min_decay_times", ZERO_OK),
    ("sweep.phase_resolution_deg", ALL),
];

/// Integer keys: text, a fraction, negative, zero, a huge and the largest integer are bad.
const INT_KEYS: &[&str] = &[
    "bearing.ball_count",
    "campbell.points",
    "sweep.points",
    "sweep.max_windows",
];
const INT_BAD: &[&str] = &[
    "\"seven\"",
    "7.5",
    "-1",
    "0",
    "1000000000000",
    "9223372036854775807",
];

/// Physically impossible or broken settings, with the key that must be blamed.
const IMPOSSIBLE: &[(&str, &str)] = &[
    // the cases
    ("preload.force_n=1e9", "preload.force_n"),
    ("preload.axial_approach_m=1", "preload.axial_approach_m"),
    ("preload.axial_approach_m=1e300", "preload.axial_approach_m"),
    ("preload.axial_approach_m=5e-3", "preload.axial_approach_m"),
    ("preload.contact_angle_deg=60", "preload.contact_angle_deg"),
    (
        "preload.contact_angle_deg=89.9",
        "preload.contact_angle_deg",
    ),
    ("preload.contact_angle_deg=11", "preload.contact_angle_deg"),
    ("bearing.groove_radius_m=1.0", "bearing.groove_radius_m"),
    ("bearing.groove_radius_m=5.0e-3", "bearing.groove_radius_m"),
    ("bearing.ball_count=30", "bearing.ball_count"),
    ("bearing.ball_count=12", "bearing.ball_count"),
    ("bearing.ball_count=1000", "bearing.ball_count"),
    ("bearing.ball_count=2", "bearing.ball_count"),
    (
        "bearing.outer_race_radius_m=27.0e-3",
        "bearing.outer_race_radius_m",
    ),
    (
        "bearing.youngs_modulus_pa=1e300",
        "bearing.youngs_modulus_pa",
    ),
    ("rotor.shaft_length_m=1e300", "rotor.shaft_length_m"),
    ("rotor.disk_position_m=0.6", "rotor.disk_position_m"),
    (
        "rotor.disk_diametral_inertia_kg_m2=1e300",
        "rotor.disk_diametral_inertia_kg_m2",
    ),
    (
        "excitation.support_acceleration_m_s2=[0, 1e5, 0, 0, 0]",
        "excitation.support_acceleration_m_s2",
    ),
    (
        "excitation.support_acceleration_m_s2=[0, nan, 0, 0, 0]",
        "excitation.support_acceleration_m_s2",
    ),
    (
        "excitation.support_acceleration_m_s2=[0, inf, 0, 0, 0]",
        "excitation.support_acceleration_m_s2",
    ),
    (
        "excitation.support_acceleration_m_s2=[0, 1, 0, 0]",
        "excitation.support_acceleration_m_s2",
    ),
    (
        "excitation.support_acceleration_m_s2=[0, \"a\", 0, 0, 0]",
        "excitation.support_acceleration_m_s2",
    ),
    (
        "excitation.support_acceleration_m_s2=5",
        "excitation.support_acceleration_m_s2",
    ),
    ("gravity.direction=[0, 0, 0]", "gravity.direction"),
    ("gravity.direction=[0, nan, 0]", "gravity.direction"),
    ("gravity.direction=[0, 1e300, 0]", "gravity.direction"),
    ("gravity.direction=[0, -1]", "gravity.direction"),
    ("excitation.spin_bar=1e300", "excitation.spin_bar"),
    ("bearing.model=\"cylinder\"", "bearing.model"),
    ("bearing.cage=\"floating\"", "bearing.cage"),
    ("bearing.tilt=\"maybe\"", "bearing.tilt"),
    ("gravity.enabled=1", "gravity.enabled"),
    ("sweep.direction=\"sideways\"", "sweep.direction"),
    ("sweep.start=\"later\"", "sweep.start"),
    ("sweep.steady_tolerance=1e300", "sweep.steady_tolerance"),
    ("sweep.steady_tolerance=0.5", "sweep.steady_tolerance"),
    ("sweep.atol=1e300", "sweep.atol"),
    ("sweep.rtol=0.5", "sweep.rtol"),
    ("sweep.max_window_periods=2", "sweep.max_window_periods"),
    ("sweep.omega_bar_to=0.1", "sweep.omega_bar_to"),
    ("sweep.points=1", "sweep.points"),
    ("sweep.max_windows=1", "sweep.max_windows"),
    ("campbell.spin_bar_to=0", "campbell.spin_bar_to"),
    ("campbell.points=1", "campbell.points"),
    ("rotor.shaft_lenght_m=1", "shaft_lenght_m"),
    // issue 22: a shaft wider than the inner race it passes through (R1 = 16 mm)
    ("rotor.shaft_diameter_m=0.04", "rotor.shaft_diameter_m"),
    ("rotor.shaft_diameter_m=0.1", "rotor.shaft_diameter_m"),
    // …one that leaves the inner ring a wall of 1 mm under the groove (< 0.2 dB = 2.3 mm)
    ("rotor.shaft_diameter_m=0.030", "rotor.shaft_diameter_m"),
    // a disk with Ip > 2 Id (no rigid body: perpendicular-axis theorem)
    (
        "rotor.disk_polar_inertia_kg_m2=0.3",
        "rotor.disk_polar_inertia_kg_m2",
    ),
    (
        "rotor.disk_polar_inertia_kg_m2=0.2001",
        "rotor.disk_polar_inertia_kg_m2",
    ),
    // densities of no solid: 1e5 (beyond osmium) and 100 kg/m³ (below any wood)
    ("rotor.shaft_density_kg_m3=1e5", "rotor.shaft_density_kg_m3"),
    (
        "rotor.shaft_density_kg_m3=23500",
        "rotor.shaft_density_kg_m3",
    ),
    ("rotor.shaft_density_kg_m3=100", "rotor.shaft_density_kg_m3"),
];

/// Numerical options: the command line before the flag, the flag, its bad values.
const OPTIONS: &[(&[&str], &str, &[&str])] = &[
    (
        &["sweep"],
        "--from",
        &["abc", "-1", "0", "nan", "inf", "1e300"],
    ),
    (
        &["sweep"],
        "--to",
        &["abc", "-1", "0", "nan", "inf", "1e300"],
    ),
    (&["sweep"], "--points", &["abc", "-1", "0", "1.5", "1e9"]),
    (
        &["sweep"],
        "--omega-bars",
        &["abc", "1,-1", "0", "nan", "1,inf", "1e300"],
    ),
    (&["resonances"], "--from", &["-1", "nan"]),
    (
        &["frc"],
        "--from",
        &["abc", "-1", "0", "nan", "inf", "1e300"],
    ),
    (&["frc"], "--to", &["abc", "-1", "0", "nan", "inf", "1e300"]),
    (
        &["frc"],
        "--harmonics",
        &["abc", "-1", "0", "nan", "61", "1000"],
    ),
    (
        &["frc"],
        "--max-harmonics",
        &["abc", "-1", "0", "nan", "61", "1000"],
    ),
    (
        &["frc"],
        "--oversampling",
        &["abc", "-1", "0", "1", "65", "1e9"],
    ),
    (
        &["frc"],
        "--stability-stride",
        &["abc", "-1", "0", "nan", "1e300"],
    ),
    (
        &["frc"],
        "--max-points",
        &["abc", "-1", "0", "nan", "1e300"],
    ),
    (
        &["frc"],
        "--max-branches",
        &["abc", "-1", "0", "1001", "1e300"],
    ),
    (&["frc"], "--stability-method", &["fourier", "0"]),
    (
        &["frc"],
        "--harmonic-tolerance",
        &["abc", "-1", "0", "nan", "inf", "1e300"],
    ),
    (
        &["orbit", "--omega-bar", "1"],
        "--approach-from",
        &["abc", "-1", "0", "nan", "inf", "1e300"],
    ),
    (
        &["orbit", "--omega-bar", "1"],
        "--approach-steps",
        &["abc", "-1", "0", "1e9", "100000"],
    ),
    (
        &["orbit", "--omega-bar", "1"],
        "--samples",
        &["abc", "-1", "0", "10", "1e300"],
    ),
    (
        &["orbit", "--omega-bar", "1"],
        "--plot-periods",
        &["abc", "-1", "0", "1e9", "100000"],
    ),
    (
        &["orbit"],
        "--omega-bar",
        &["abc", "-1", "0", "nan", "inf", "1e300"],
    ),
    (
        &["campbell"],
        "--spin-bar-from",
        &["abc", "-1", "nan", "inf", "1e300"],
    ),
    (
        &["campbell"],
        "--spin-bar-to",
        &["abc", "-1", "nan", "inf", "1e300"],
    ),
    (&["campbell"], "--points", &["abc", "-1", "0", "1", "1e9"]),
    // issue 22: a negative ratio reaches the ratio's check (not clap's "unexpected argument")
    (
        &["frc"],
        "--lock-ratio",
        &["-1", "-0.5", "-1/2", "0", "1/0", "abc", "nan", "inf"],
    ),
    (
        &["check"],
        "--threads",
        &["abc", "-1", "0", "1e9", "100000"],
    ),
];

/// One bad input: the arguments and the key or flag its message must name.
type Case = (Vec<String>, String);

/// `rotordyn --quiet --set SET CMD`, whose message must name `key`.
fn set_case(set: String, cmd: &str, key: &str) -> Case {
    (
        vec!["--quiet".into(), "--set".into(), set, cmd.into()],
        key.into(),
    )
}

/// Every configuration key × its kinds of bad value, and the physically impossible bearings,
/// read by `check` (it reads every section: what it accepts every command accepts).
fn bad_configurations() -> Vec<Case> {
    let mut cases = Vec::new();
    for (key, kinds) in REAL_KEYS {
        for k in *kinds {
            cases.push(set_case(format!("{key}={}", value(*k)), "check", key));
        }
    }
    for key in INT_KEYS {
        for v in INT_BAD {
            cases.push(set_case(format!("{key}={v}"), "check", key));
        }
    }
    for (set, key) in IMPOSSIBLE {
        cases.push(set_case(set.to_string(), "check", key));
    }
    cases
}

/// Every numerical option × bad values, the sections each command reads (validated before
/// anything else), and flags that do not apply or contradict each other.
fn bad_options() -> Vec<Case> {
    let mut cases = Vec::new();
    for (pre, flag, values) in OPTIONS {
        for v in *values {
            let mut a: Vec<String> = vec!["--quiet".into()];
            a.extend(pre.iter().map(|s| s.to_string()));
            a.push(flag.to_string());
            a.push(v.to_string());
            cases.push((a, flag.to_string()));
        }
    }
    for cmd in ["sweep", "frc", "campbell", "report", "resonances", "modes"] {
        for (set, key) in [
            ("campbell.points=0", "campbell.points"),
            ("campbell.spin_bar_from=nan", "campbell.spin_bar_from"),
            ("sweep.atol=1e300", "sweep.atol"),
            ("preload.force_n=1e9", "preload.force_n"),
        ] {
            cases.push(set_case(set.into(), cmd, key));
        }
    }
    for (args, name) in [
        (&["resonances", "--resume"][..], "--resume"),
        (&["frc", "--from", "3", "--to", "2"][..], "--to"),
        (
            &[
                "frc",
                "--harmonics",
                "21",
                "--max-harmonics",
                "11",
                "--harmonic-tolerance",
                "0.01",
            ][..],
            "--max-harmonics",
        ),
        (
            &["campbell", "--spin-bar-from", "2", "--spin-bar-to", "1"][..],
            "--spin-bar-to",
        ),
        (&["campbell", "--spin-bar-from", "5"][..], "--spin-bar-from"),
        (&["sweep", "--from", "9"][..], "--from"),
        (&["sweep", "--to", "0.1"][..], "--to"),
        (
            &["sweep", "--from", "2", "--to", "2", "--points", "3"][..],
            "--points",
        ),
        (&["sweep", "--resume"][..], "--resume"),
    ] {
        let mut a: Vec<String> = vec!["--quiet".into()];
        a.extend(args.iter().map(|s| s.to_string()));
        cases.push((a, name.to_string()));
    }
    cases
}

#[test]
fn generated_bad_configurations_and_options_exit_2_naming_the_key() {
    let dir = tempdir();
    let p = dir.path();
    let mut cases = bad_configurations();
    cases.extend(bad_options());
    assert!(cases.len() >= 300, "{} cases", cases.len());
    eprintln!("{} bad inputs", cases.len());
    // two workers: the machine is shared
    let chunks: Vec<_> = cases.chunks(cases.len().div_ceil(2)).collect();
    std::thread::scope(|s| {
        for chunk in chunks {
            s.spawn(move || {
                for (args, name) in chunk {
                    let a: Vec<&str> = args.iter().map(String::as_str).collect();
                    user_error(&a, p, name);
                }
            });
        }
    });
    // nothing was written by any rejected command
    let left: Vec<_> = std::fs::read_dir(p).unwrap().collect();
    assert!(left.is_empty(), "files written: {left:?}");
}

#[test]
fn legal_values_next_to_the_limits_are_accepted() {
    // the checks must not reject what is physically fine: the limits are limits
    let dir = tempdir();
    for set in [
        "bearing.ball_count=11",
        "preload.force_n=3000",
        "preload.axial_approach_m=50e-6",
        "preload.contact_angle_deg=30",
        "excitation.spin_bar=-0.5",
        "bearing.cage_phase_deg=-90",
        "damping.coefficient_n_s_m=0",
        "bearing.poisson_ratio=0",
        "excitation.support_acceleration_m_s2=[0, -20, 0, 20, 0]",
    ] {
        let out = bin()
            .args(["--quiet", "--set", set, "check"])
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{set}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// Runs `rotordyn --quiet [--set s]… check` in `dir`: (exit status, standard error).
fn check_with(sets: &[&str], dir: &Path) -> (Option<i32>, String) {
    let mut args = vec!["--quiet"];
    for s in sets {
        args.extend(["--set", s]);
    }
    args.push("check");
    let out = bin()
        .args(&args)
        .current_dir(dir)
        .output()
        .expect("run rotordyn");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_physical_bounds_of_the_rotor_say_why_and_admit_the_default() {
    let dir = tempdir();
    let p = dir.path();
    // the default (d = 25 mm in R1 = 16 mm, Ip = 2·Id exactly, steel) is accepted
    assert_eq!(check_with(&[], p), (Some(0), String::new()));
    // at the bounds: a ring wall of 0.2 dB (d/2 = R1 − 2.302 mm), a thin disk with rounded
    // inertias (Ip = 2·Id within 1e-9), osmium and a light wood
    for sets in [
        &["rotor.shaft_diameter_m=0.02739"][..],
        &["rotor.disk_polar_inertia_kg_m2=0.20000000001"],
        &[
            "rotor.disk_diametral_inertia_kg_m2=0.05",
            "rotor.disk_polar_inertia_kg_m2=0.1",
        ],
        &["rotor.shaft_density_kg_m3=22590"],
        &["rotor.shaft_density_kg_m3=500"],
    ] {
        let (code, err) = check_with(sets, p);
        assert_eq!(code, Some(0), "{sets:?}: {err}");
    }
    // beyond them: exit 2, the key, the reason with the numbers
    for (sets, key, why) in [
        (
            &["rotor.shaft_diameter_m=0.04"][..],
            "rotor.shaft_diameter_m",
            "does not fit in the inner rings: its radius d/2 = 0.02 m",
        ),
        (
            &["rotor.shaft_diameter_m=0.0274"],
            "rotor.shaft_diameter_m",
            "R1 − 0.2·dB = 0.013698 m",
        ),
        (
            &[
                "rotor.disk_diametral_inertia_kg_m2=0.05",
                "rotor.disk_polar_inertia_kg_m2=0.2",
            ],
            "rotor.disk_polar_inertia_kg_m2",
            "Ip ≤ 2·Id (perpendicular-axis theorem",
        ),
        (
            &["rotor.shaft_density_kg_m3=1e5"],
            "rotor.shaft_density_kg_m3",
            "[500, 23000] (kg/m³, the densities of solids",
        ),
    ] {
        let (code, err) = check_with(sets, p);
        assert_eq!(code, Some(2), "{sets:?}: {err}");
        assert!(
            err.starts_with(&format!("error: {key}: ")),
            "{sets:?}: {err}"
        );
        assert!(err.contains(why), "{sets:?}: `{why}` not in {err}");
    }
    assert!(std::fs::read_dir(p).unwrap().next().is_none());
}

#[test]
fn a_legal_case_outside_the_regime_warns_on_stderr() {
    let dir = tempdir();
    let out = bin()
        .args([
            "--set",
            "excitation.support_acceleration_m_s2=[0, 5000, 0, 0, 0]",
            "check",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("warning:") && err.contains("lose contact"),
        "{err}"
    );
    // the default case is inside the regime: no warning
    let out = bin()
        .args(["check"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
}
