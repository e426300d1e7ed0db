//! Poincaré sections of the rotor: a periodic motion leaves one point per period, a linear
//! rotor under both excitations at an irrational ratio (the superposition of two harmonic
//! responses) leaves points on an exact ellipse in any plane, read as a curve of dimension 1.

use crate::support::{self, support_only};
use rotordyn::analysis::poincare::{section, PoincareOptions, SectionKind, Strobe};
use rotordyn::analysis::steady::RunState;
use rotordyn::model::system::RotorBearingSystem;

/// Linear springs with both excitations.
fn linear_joint() -> RotorBearingSystem {
    RotorBearingSystem::new(&support::linear_spec()).unwrap()
}

/// The largest residual of the least-squares conic `a x² + b xy + c y² + d x + e y = 1` through
/// `pts` (centred and scaled to unit size first), relative to 1.
fn conic_residual(pts: &[(f64, f64)]) -> f64 {
    let n = pts.len() as f64;
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let size = pts
        .iter()
        .map(|p| (p.0 - mx).hypot(p.1 - my))
        .fold(0.0, f64::max);
    // shifted off the centre, so that the conic does not pass through the origin
    let q: Vec<[f64; 5]> = pts
        .iter()
        .map(|p| {
            let (x, y) = ((p.0 - mx) / size + 3.0, (p.1 - my) / size + 3.0);
            [x * x, x * y, y * y, x, y]
        })
        .collect();
    // normal equations, solved by Gaussian elimination with partial pivoting
    let mut a = [[0.0; 6]; 5];
    for r in &q {
        for i in 0..5 {
            for j in 0..5 {
                a[i][j] += r[i] * r[j];
            }
            a[i][5] += r[i];
        }
    }
    for c in 0..5 {
        let p = (c..5)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, p);
        let pivot = a[c];
        for (r, row) in a.iter_mut().enumerate() {
            if r != c {
                let f = row[c] / pivot[c];
                for (x, p) in row.iter_mut().zip(&pivot).skip(c) {
                    *x -= f * p;
                }
            }
        }
    }
    let coef: Vec<f64> = (0..5).map(|i| a[i][5] / a[i][i]).collect();
    q.iter()
        .map(|r| (r.iter().zip(&coef).map(|(x, c)| x * c).sum::<f64>() - 1.0).abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_periodic_response_leaves_one_point_per_period() {
    let s = support_only();
    let opts = PoincareOptions {
        points: 40,
        discard: 5,
        ..PoincareOptions::default()
    };
    let sec = section(&s, 0.5, &RunState::rest(&s), &opts).unwrap();
    assert_eq!(sec.t.len(), 40);
    assert_eq!(sec.shape.kind, SectionKind::Periodic);
    assert_eq!(sec.shape.distinct, 1);
    // the points are one period apart, at multiples of the period
    let k0 = sec.t[0] / sec.period_s;
    assert!(
        (k0 - k0.round()).abs() < 1e-9,
        "first strobe at {k0} periods"
    );
    assert!((sec.t[1] - sec.t[0] - sec.period_s).abs() < 1e-12 * sec.t[1]);
    // the balls stay loaded at this small amplitude: no opening, no unloaded time; the loads
    // lie around the preload's ball load
    let c = sec.contact.expect("ball bearings");
    let preload_ball = s.preload().expect("preloaded").ball_load_n;
    for m in &c {
        assert_eq!(m.unloaded_share, 0.0);
        assert_eq!(m.openings_per_period, 0.0);
        assert!(m.min_ball_load_n > 0.0 && m.min_ball_load_n < m.max_ball_load_n);
        assert!(m.min_ball_load_n < preload_ball * 1.5 && m.max_ball_load_n > preload_ball * 0.5);
    }
}

#[test]
fn the_contact_loss_band_leaves_a_cloud_with_openings() {
    // the paper's case at ω̄ = 1.0, in the band where the balls lose contact (the time domain
    // says not steady there): the section is no curve, and the balls open and close again
    let s = RotorBearingSystem::new(&rotordyn::model::system::SystemSpec::paper_default()).unwrap();
    let opts = PoincareOptions {
        points: 200,
        discard: 20,
        ..PoincareOptions::default()
    };
    let sec = section(&s, 1.0, &RunState::rest(&s), &opts).unwrap();
    assert_ne!(sec.shape.kind, SectionKind::Periodic, "{:?}", sec.shape);
    assert_ne!(sec.shape.kind, SectionKind::Curve, "{:?}", sec.shape);
    let c = sec.contact.unwrap();
    assert!(c
        .iter()
        .any(|m| m.unloaded_share > 0.0 && m.openings_per_period > 0.0));
    assert!(c.iter().any(|m| m.max_recontact_speed_m_s > 0.0));
}

#[test]
fn a_linear_rotor_under_both_excitations_traces_an_ellipse() {
    let s = linear_joint();
    // ω/Ω irrational: the unbalance's phase at the strobes fills the circle
    let spin_bar = s.spin() / s.omega1();
    let omega_bar = spin_bar * 2f64.sqrt();
    let opts = PoincareOptions {
        points: 300,
        discard: 10,
        ..PoincareOptions::default()
    };
    let sec = section(&s, omega_bar, &RunState::rest(&s), &opts).unwrap();
    assert_eq!(sec.shape.kind, SectionKind::Curve, "{:?}", sec.shape);
    let d = sec.shape.dimension.unwrap();
    assert!((d - 1.0).abs() < 0.15, "D₂ = {d}");
    // the superposition of two harmonic responses: an exact ellipse in every plane
    for (i, j) in [(2, 3), (0, 1), (0, 4)] {
        let pts: Vec<(f64, f64)> = sec.states.iter().map(|y| (y[i], y[j])).collect();
        let r = conic_residual(&pts);
        assert!(r < 1e-5, "plane ({i}, {j}): conic residual {r:e}");
    }
    // strobed at the spin instead, the same motion leaves a curve too
    let spin = PoincareOptions {
        strobe: Strobe::Spin,
        ..opts
    };
    let sec = section(&s, omega_bar, &RunState::rest(&s), &spin).unwrap();
    assert_eq!(sec.shape.kind, SectionKind::Curve, "{:?}", sec.shape);
}

#[test]
fn bad_options_name_their_field() {
    let s = support_only();
    let bad = PoincareOptions {
        points: 3,
        ..PoincareOptions::default()
    };
    let e = section(&s, 0.5, &RunState::rest(&s), &bad).unwrap_err();
    assert!(
        e.to_string().starts_with("points: must be between 16"),
        "{e}"
    );
    let e = section(&s, -1.0, &RunState::rest(&s), &PoincareOptions::default()).unwrap_err();
    assert!(e.to_string().starts_with("omega_bar:"), "{e}");
}
