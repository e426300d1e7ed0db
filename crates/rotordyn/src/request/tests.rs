//! The requests' tables and checks: every bound admits its ends and refuses what lies just
//! outside, relations name both fields, and the defaults are admissible.

use super::limits::{FieldBound, FieldError, Limit};
use super::{campbell, frc, orbit, sweep};

/// Values just inside and just outside a bound.
fn probes(b: &FieldBound) -> (Vec<f64>, Vec<f64>) {
    match b.limit {
        Limit::Int(lo, hi) => (
            vec![lo as f64, hi as f64],
            vec![(lo - 1) as f64, (hi + 1) as f64],
        ),
        Limit::Real(r) => {
            let d = r.describe();
            let (lo, hi) = d[1..d.len() - 1].split_once(", ").unwrap();
            let (lo, hi): (f64, f64) = (lo.parse().unwrap(), hi.parse().unwrap());
            let inside_lo = if d.starts_with('[') {
                lo
            } else {
                lo + 1e-9 * hi.abs()
            };
            let inside_hi = if d.ends_with(']') {
                hi
            } else {
                hi * (1.0 - 1e-9)
            };
            (
                vec![inside_lo, inside_hi],
                vec![lo - 1e-6 * hi.abs().max(1.0), hi * (1.0 + 1e-6), f64::NAN],
            )
        }
    }
}

fn check(b: &FieldBound, v: f64) -> Result<(), FieldError> {
    match b.limit {
        Limit::Int(..) => b.check_int(v as i64),
        Limit::Real(_) => b.check_real(v),
    }
}

#[test]
fn every_bound_admits_its_ends_and_refuses_beyond_them() {
    for table in [sweep::BOUNDS, frc::BOUNDS, orbit::BOUNDS, campbell::BOUNDS] {
        for b in table {
            let (inside, outside) = probes(b);
            for v in inside {
                check(b, v).unwrap_or_else(|e| panic!("{}: {v} refused: {e}", b.field));
            }
            for v in outside {
                let e = check(b, v).expect_err(&format!("{}: {v} admitted", b.field));
                assert_eq!(e.field, b.field);
            }
        }
    }
}

#[test]
fn the_defaults_are_valid_and_each_field_of_a_table_is_checked() {
    frc::FrcRequest::default().validate().unwrap();
    orbit::OrbitRequest::default().validate().unwrap();
    sweep::SweepRequest::default().validate().unwrap();
    campbell::CampbellRequest::default().validate().unwrap();
    // a value out of bounds in any counted field of the frc request is refused by that field
    let bad = |f: &str| {
        let mut r = frc::FrcRequest::default();
        match f {
            "harmonics" => r.harmonics = 0,
            "oversampling" => r.oversampling = 65,
            "stability_stride" => r.stability_stride = 0,
            "max_harmonics" => r.max_harmonics = 61,
            "max_points" => r.max_points = 1,
            "max_branches" => r.max_branches = 0,
            "spin_harmonics" => r.spin_harmonics = 21,
            "support_harmonics" => r.support_harmonics = 0,
            "diamond_order" => r.diamond_order = 31,
            "time_checks" => r.time_checks = 10_001,
            "omega_from" => r.omega_from = Some(0.0),
            "omega_to" => r.omega_to = Some(1e4),
            "harmonic_tolerance" => r.harmonic_tolerance = Some(0.5),
            "omega_bars" => r.omega_bars = Some(vec![1.0, -1.0]),
            _ => unreachable!("{f}"),
        }
        r.validate().unwrap_err().field
    };
    for b in frc::BOUNDS {
        assert_eq!(bad(b.field), b.field);
    }
}

#[test]
fn relations_name_both_fields_as_the_front_end_does() {
    let r = frc::FrcRequest {
        omega_from: Some(2.0),
        omega_to: Some(1.0),
        ..Default::default()
    };
    let e = r.validate().unwrap_err();
    assert_eq!((e.field, e.other()), ("omega_to", Some("omega_from")));
    let cli = |f: &str| match f {
        "omega_from" => "--from".to_string(),
        "omega_to" => "--to".to_string(),
        f => format!("--{f}"),
    };
    assert_eq!(e.render(cli), "--to: must exceed --from = 2, got 1");
    assert_eq!(
        e.render(|f| f.to_string()),
        "omega_to: must exceed omega_from = 2, got 1"
    );
    let both = sweep::SweepRequest {
        omega_bars: Some(vec![1.0]),
        points: Some(3),
        ..Default::default()
    };
    let e = both.validate().unwrap_err();
    assert_eq!((e.field, e.other()), ("omega_bars", Some("points")));
    let locked = frc::FrcRequest {
        method: "qp".into(),
        lock_ratio: Some("2".into()),
        ..Default::default()
    };
    assert_eq!(
        locked.validate().unwrap_err().render(|f| f.to_string()),
        "lock_ratio: a locked ratio is periodic; use method hbm with it"
    );
}

#[test]
fn the_grid_fills_in_the_defaults_and_checks_the_relations_on_the_result() {
    use crate::analysis::sweep::{Direction, Start};
    let d = sweep::SweepDefaults {
        omega_from: 0.5,
        omega_to: 1.5,
        points: 3,
        direction: sweep::Directions::Both,
        start: Start::Continue,
    };
    let g = sweep::SweepRequest::default().grid(&d, 2.0).unwrap();
    assert_eq!(g.omegas_rad_s, vec![1.0, 2.0, 3.0]);
    assert_eq!(g.directions, vec![Direction::Up, Direction::Down]);
    // a `to` below the configured `from` breaks the relation on the field given
    let e = sweep::SweepRequest {
        omega_to: Some(0.25),
        ..Default::default()
    }
    .grid(&d, 2.0)
    .unwrap_err();
    assert_eq!((e.field, e.other()), ("omega_to", Some("omega_from")));
    // an explicit list is sorted and scaled, the grid's defaults ignored
    let l = sweep::SweepRequest {
        omega_bars: Some(vec![2.0, 1.0]),
        direction: Some(sweep::Directions::Down),
        ..Default::default()
    }
    .grid(&d, 2.0)
    .unwrap();
    assert_eq!(l.omegas_rad_s, vec![2.0, 4.0]);
    assert_eq!(l.directions, vec![Direction::Down]);
}

#[test]
fn ratios_parse_as_the_command_line_documents() {
    assert_eq!(frc::parse_ratio("3/2").unwrap(), (3, 2));
    assert_eq!(frc::parse_ratio("4/2").unwrap(), (2, 1));
    assert_eq!(frc::parse_ratio("0.5").unwrap(), (1, 2));
    for bad in ["0", "-1", "x", "1/0", "0.123456789"] {
        assert_eq!(
            frc::parse_ratio(bad).unwrap_err().field,
            "lock_ratio",
            "{bad}"
        );
    }
}
