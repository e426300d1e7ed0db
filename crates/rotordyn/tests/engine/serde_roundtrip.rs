//! With the `serde` feature, specs, options and outcomes survive a JSON round trip unchanged
//! (field names as in Rust, or the TOML key where that differs: the `serde_spec` module).
//! Floats come back bit for bit: the tests build serde_json with its `float_roundtrip`
//! feature (a dev-dependency), without which its parser may be off by one ulp.
#![cfg(feature = "serde")]

use rotordyn::analysis::steady::{Failure, Outcome, SteadyOptions};
use rotordyn::analysis::sweep::{Direction, SweepOptions};
use rotordyn::model::system::{BearingSpec, Gravity, RotorBearingSystem, Spin, SystemSpec};

fn round_trip<T>(v: &T) -> T
where
    T: serde::Serialize + serde::de::DeserializeOwned,
{
    let text = serde_json::to_string(v).expect("serialises");
    serde_json::from_str(&text).expect("deserialises")
}

#[test]
fn specs_options_and_outcomes_round_trip_through_json() {
    let mut spec = SystemSpec::paper_default();
    spec.spin = Spin::RadPerS(1234.5);
    spec.gravity = Some(Gravity {
        acceleration_m_s2: 9.80665,
        direction: [0.0, -1.0, 0.1],
    });
    assert_eq!(round_trip(&spec), spec);
    let mut linear = spec.clone();
    linear.bearing = BearingSpec::Linear {
        radial_stiffness_n_m: 1.2e8,
        axial_stiffness_n_m: 4.0e7,
    };
    assert_eq!(round_trip(&linear), linear);
    let system = RotorBearingSystem::new(&spec).unwrap();
    let mut sweep = SweepOptions::from_omega_bars(&system, &[0.3, 0.7, 1.1]);
    sweep.directions = vec![Direction::Down];
    sweep.steady = SteadyOptions {
        tolerance: 3e-4,
        ..Default::default()
    };
    assert_eq!(round_trip(&sweep), sweep);
    let failed = Outcome::Failed(Failure::RelativePhase {
        phase: 2,
        phases: 5,
        source: Box::new(Failure::BeyondBound {
            coordinate: 3,
            value_m: -1.5e-3,
            bound_m: 1e-3,
            t_s: 0.25,
        }),
    });
    let back = round_trip(&failed);
    assert_eq!(back, failed);
    // the message of the outputs' `message` column is the Display of the failure
    let Outcome::Failed(f) = back else {
        unreachable!()
    };
    assert_eq!(
        f.to_string(),
        "relative phase 2 of 5: displacement q[3] = -1.500e-3 m beyond the bound 1.000e-3 m at t = 0.250000 s"
    );
}
