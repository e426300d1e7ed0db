//! With the `serde` feature, the specification and the options the command-line tool reads
//! from its TOML survive a round trip through TOML and JSON unchanged, under the serde names
//! that are the TOML keys (`kn_n_per_m1_5`, `steady_tolerance`, `[preload] force_n = …`,
//! `spin_bar = …`), and unknown keys are refused. serde_json parses floats exactly only with
//! its `float_roundtrip` feature, so the JSON values are ones its default parser reads exactly;
//! toml reads every float it writes exactly.
#![cfg(feature = "serde")]

use rotordyn::analysis::campbell::CampbellOptions;
use rotordyn::analysis::steady::SteadyOptions;
use rotordyn::model::bearing::BallBearingSpec;
use rotordyn::model::pair::{Cage, PairSpec, Preload};
use rotordyn::model::rotor::RotorGeometry;
use rotordyn::model::system::{BearingSpec, Gravity, Spin, SystemSpec};
use rotordyn::model::Field;
use serde::de::DeserializeOwned;
use serde::Serialize;

fn via_toml<T: Serialize + DeserializeOwned>(v: &T) -> T {
    let text = toml::to_string(v).expect("serialises to TOML");
    toml::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn via_json<T: Serialize + DeserializeOwned>(v: &T) -> T {
    let text = serde_json::to_string(v).expect("serialises to JSON");
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// Specs that take every branch: each preload, each spin, gravity on and off, both cages,
/// the optional bearing fields given and not, the linear bearing.
fn specs() -> Vec<SystemSpec> {
    let paper = SystemSpec::paper_default();
    let mut out = vec![paper.clone()];
    for (i, preload) in [
        Preload::ForceN(300.0),
        Preload::AxialApproachM(2.5e-5),
        Preload::ContactAngleDeg(17.5),
    ]
    .into_iter()
    .enumerate()
    {
        let mut s = paper.clone();
        s.bearing = BearingSpec::Ball(PairSpec {
            bearing: BallBearingSpec {
                free_contact_angle_deg: (i == 1).then_some(15.0),
                kn_override_n_per_m1_5: (i == 2).then_some(1.25e10),
                ..BallBearingSpec::paper()
            },
            preload,
            tilt: i != 0,
            cage: if i == 1 { Cage::Rotating } else { Cage::Fixed },
            cage_phase_deg: -12.5 * i as f64,
        });
        s.spin = if i == 0 {
            Spin::RadPerS(1234.5)
        } else {
            Spin::Bar(-0.75)
        };
        s.gravity = (i == 2).then_some(Gravity {
            acceleration_m_s2: 9.80665,
            direction: [0.0, -1.0, 0.125],
        });
        out.push(s);
    }
    let mut linear = paper;
    linear.bearing = BearingSpec::Linear {
        radial_stiffness_n_m: 1.2e8,
        axial_stiffness_n_m: 4.0e7,
    };
    out.push(linear);
    out
}

#[test]
fn specs_round_trip_through_toml_and_json() {
    for spec in specs() {
        assert_eq!(via_toml(&spec), spec);
        assert_eq!(via_json(&spec), spec);
    }
}

#[test]
fn options_and_fields_round_trip() {
    let steady = SteadyOptions {
        tolerance: 2.5e-4,
        shooting: false,
        lock_max_denominator: 7,
        max_windows: 12,
        displacement_bound_m: 0.25,
        ..Default::default()
    };
    assert_eq!(via_toml(&steady), steady);
    assert_eq!(via_json(&steady), steady);
    let campbell = CampbellOptions {
        spin_bar_from: 0.5,
        spin_bar_to: 2.5,
        points: 9,
    };
    assert_eq!(via_toml(&campbell), campbell);
    assert_eq!(via_json(&campbell), campbell);
    for field in [Field::HertzConstant, Field::PreloadForce, Field::SpinBar] {
        assert_eq!(via_json(&field), field);
    }
}

#[test]
fn serde_names_are_the_toml_keys() {
    // the [preload], spin and [bearing] keys of examples/paper.toml read into the engine's types
    let preload: Preload = toml::from_str("force_n = 300.0").unwrap();
    assert_eq!(preload, Preload::ForceN(300.0));
    let spin: Spin = toml::from_str("spin_rad_s = 100.0").unwrap();
    assert_eq!(spin, Spin::RadPerS(100.0));
    let ball: BallBearingSpec = toml::from_str(
        "outer_race_radius_m = 27.5167e-3\ninner_race_radius_m = 16.000e-3\n\
         groove_radius_m = 5.930e-3\nball_diameter_m = 11.510e-3\nball_count = 7\n\
         youngs_modulus_pa = 2.1e11\npoisson_ratio = 0.3\nkn_n_per_m1_5 = 1.0e10\n",
    )
    .unwrap();
    assert_eq!(
        ball,
        BallBearingSpec {
            kn_override_n_per_m1_5: Some(1.0e10),
            ..BallBearingSpec::paper()
        }
    );
    let cage: PairSpec = toml::from_str(&toml::to_string(&PairSpec::paper()).unwrap()).unwrap();
    assert_eq!(cage, PairSpec::paper());
    assert!(toml::to_string(&PairSpec::paper())
        .unwrap()
        .contains("cage = \"fixed\""));
    let steady = toml::to_string(&SteadyOptions::default()).unwrap();
    assert!(steady.contains("steady_tolerance = 0.001"), "{steady}");
    // steady options left out take the defaults
    let partial: SteadyOptions = toml::from_str("rtol = 1e-9").unwrap();
    assert_eq!(
        partial,
        SteadyOptions {
            rtol: 1e-9,
            ..Default::default()
        }
    );
}

#[test]
fn unknown_keys_are_refused() {
    let mut rotor = toml::to_string(&RotorGeometry::paper()).unwrap();
    rotor.push_str("shaft_lenght_m = 1.0\n");
    let e = toml::from_str::<RotorGeometry>(&rotor).unwrap_err();
    assert!(e.to_string().contains("shaft_lenght_m"), "{e}");
    for text in [
        "tolerance = 1e-3",
        "displacement_bound_z0 = 100.0",
        "spin_bar_from = 0.0",
    ] {
        assert!(toml::from_str::<SteadyOptions>(text).is_err(), "{text}");
    }
    assert!(toml::from_str::<Preload>("force = 300.0").is_err());
    assert!(toml::from_str::<Preload>("force_n = 300.0\ncontact_angle_deg = 15.0").is_err());
    let mut spec = serde_json::to_value(SystemSpec::paper_default()).unwrap();
    spec["damping"] = serde_json::json!(500.0);
    assert!(serde_json::from_value::<SystemSpec>(spec).is_err());
}
