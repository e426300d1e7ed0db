//! The rotor's continuation covers the range it is asked for: a start inside a resonance
//! band, a range crossed by a fold, the stop reasons, the point count of a linear FRC
//! against the exact linear response, and Floquet verdicts against every-point Hill.
#![allow(clippy::needless_range_loop)]

use crate::support::support_only;
use rotordyn::analysis::frc::{
    continue_frc_observed, BranchEnd, Frc, FrcOptions, FrcSweep, StabilityMethod, StartMethod,
};
use rotordyn::analysis::observe::Quiet;
use rotordyn::model::drive::{Drive, DrivenRotor};
use rotordyn::model::system::{BearingSpec, RotorBearingSystem, SystemSpec};
use rotordyn::numerics::linalg::DenseLu;

/// The paper's case with the unbalance off (support vibration [0, 10, 0, 10, 5] m/s²).
fn bar(f: &Frc, k: usize, w1: f64) -> f64 {
    f.points[k].omega_rad_s / w1
}

/// p2p y_B of branch `b` interpolated at ω̄ = `at` on a monotone stretch.
fn p2p_yb_at(f: &Frc, branch: usize, at: f64, w1: f64) -> Option<f64> {
    let br = &f.branches[branch - 1];
    let range = br.first_point..br.first_point + br.points;
    let pts = &f.points[range];
    pts.windows(2).find_map(|w| {
        let (a, b) = (w[0].omega_rad_s / w1, w[1].omega_rad_s / w1);
        if (a - at) * (b - at) <= 0.0 && a != b {
            let t = (at - a) / (b - a);
            Some(w[0].p2p_m[3] + t * (w[1].p2p_m[3] - w[0].p2p_m[3]))
        } else {
            None
        }
    })
}

#[test]
fn a_range_crossed_by_a_fold_is_covered_from_both_ends() {
    let s = support_only();
    let w1 = s.omega1();
    let opts = FrcOptions {
        harmonics: 9,
        from_bar: 2.0,
        to_bar: 2.6,
        ..Default::default()
    };
    let f = continue_frc_observed(&s, FrcSweep::Frequency, &opts, &mut Quiet).unwrap();
    assert!(f.coverage.complete(), "{:?}", f.coverage);
    assert_eq!(f.coverage.covered, vec![(2.0, 2.6)]);
    assert!(f.branches.len() >= 2, "{:?}", f.branches);
    // the first branch turns at the fold of the soft resonance and leaves through 2.0 …
    let first = &f.branches[0];
    assert_eq!(first.end, BranchEnd::ReachedEnd { at_bar: 2.0 });
    assert!(!first.folds_bar.is_empty() && first.span_bar.1 < 2.2);
    assert!(first.describe_end("ω̄", (2.0, 2.6)).contains("fold"));
    // … and the second starts at the uncovered end going down
    let second = &f.branches[1];
    assert_eq!((second.start_bar, second.direction), (2.6, -1));
    let ends: Vec<f64> = (0..f.points.len()).map(|k| bar(&f, k, w1)).collect();
    assert!(ends.iter().any(|w| (w - 2.6).abs() < 1e-9));
    assert!(ends.iter().all(|w| *w >= 2.0 - 1e-9 && *w <= 2.6 + 1e-9));
    // every point is a solution
    assert!(f.points.iter().all(|p| p.residual < 1e-8));
}

#[test]
fn a_start_inside_the_resonance_band_is_reached_by_the_amplitude_homotopy() {
    let s = support_only();
    let w1 = s.omega1();
    let opts = FrcOptions {
        harmonics: 9,
        from_bar: 2.2,
        to_bar: 2.4,
        stability: false,
        ..Default::default()
    };
    let f = continue_frc_observed(&s, FrcSweep::Frequency, &opts, &mut Quiet).unwrap();
    assert!(f.coverage.complete());
    assert!(
        matches!(f.branches[0].start, StartMethod::AmplitudeHomotopy { .. }),
        "{:?}",
        f.branches[0].start
    );
    // the same solution as the curve continued from 2.6 down by Newton (another route)
    let wide = continue_frc_observed(
        &s,
        FrcSweep::Frequency,
        &FrcOptions {
            from_bar: 2.0,
            to_bar: 2.6,
            ..opts.clone()
        },
        &mut Quiet,
    )
    .unwrap();
    let from_above = wide
        .branches
        .iter()
        .find(|b| b.start_bar == 2.6)
        .expect("a branch from the upper end");
    let reference = p2p_yb_at(&wide, from_above.index, 2.3, w1).unwrap();
    let here = p2p_yb_at(&f, 1, 2.3, w1).unwrap();
    assert!(
        (here - reference).abs() < 2e-3 * reference,
        "p2p y_B at ω̄ 2.3: {here:e} vs {reference:e}"
    );
}

#[test]
fn the_point_limit_ends_a_branch_and_leaves_the_rest_uncovered() {
    let s = support_only();
    let opts = FrcOptions {
        harmonics: 5,
        from_bar: 0.5,
        to_bar: 3.0,
        max_points: 15,
        stability: false,
        ..Default::default()
    };
    let f = continue_frc_observed(&s, FrcSweep::Frequency, &opts, &mut Quiet).unwrap();
    assert_eq!(f.points.len(), 15);
    assert!(matches!(
        f.branches.last().unwrap().end,
        BranchEnd::MaxPoints { .. }
    ));
    assert!(!f.coverage.complete());
    assert!(f.coverage.gaps[0].reason.contains("point limit"));
    assert!(f.coverage.fraction() < 1.0);
}

/// The unbalance response on linear bearings (the case) and its exact harmonic
/// solution `[(K − Ω²M) a + Ω D b, −Ω D a + (K − Ω²M) b] = [F_c, F_s]`.
#[test]
fn a_linear_frc_needs_few_points_and_resolves_its_peaks() {
    let mut spec = SystemSpec::paper_default();
    spec.bearing = BearingSpec::Linear {
        radial_stiffness_n_m: 3e7,
        axial_stiffness_n_m: 6e7,
    };
    spec.damping_n_s_m = 500.0;
    spec.unbalance_eccentricity_m = 1e-5;
    spec.support_acceleration_m_s2 = [0.0; 5];
    let s = RotorBearingSystem::new(&spec).unwrap();
    let w1 = s.omega1();
    let opts = FrcOptions {
        harmonics: 15,
        from_bar: 0.2,
        to_bar: 2.5,
        ..Default::default()
    };
    let f = continue_frc_observed(&s, FrcSweep::Spin, &opts, &mut Quiet).unwrap();
    assert!(f.coverage.complete());
    assert!(
        f.points.len() >= 30 && f.points.len() <= 300,
        "{} points",
        f.points.len()
    );
    assert!(f.points.iter().all(|p| p.stable == Some(true)));
    let exact = |spin: f64| -> [f64; 5] {
        let sys = DrivenRotor::new(
            &s,
            Drive {
                spin_rad_s: spin,
                ..Drive::configured(&s)
            },
        );
        let k = s.statics().stiffness_n_m;
        let m = s.mass_matrix();
        let d = s.velocity_matrix_at(spin);
        let fc = sys.excitation5(0.0);
        let fs = sys.excitation5(0.5 * std::f64::consts::PI / spin);
        let mut a = vec![0.0; 100];
        for i in 0..5 {
            for j in 0..5 {
                let kd = k[i][j] - spin * spin * m[i][j];
                a[i * 10 + j] = kd;
                a[i * 10 + 5 + j] = spin * d[i][j];
                a[(5 + i) * 10 + j] = -spin * d[i][j];
                a[(5 + i) * 10 + 5 + j] = kd;
            }
        }
        let mut rhs: Vec<f64> = fc.iter().chain(fs.iter()).copied().collect();
        assert!(DenseLu::new(&a, 10).solve_in_place(&mut rhs));
        std::array::from_fn(|i| 2.0 * rhs[i].hypot(rhs[5 + i]))
    };
    // every continued point is the exact response
    for p in f.points.iter().step_by(7) {
        let e = exact(p.spin_rad_s);
        for i in 0..4 {
            assert!(
                (p.p2p_m[i] - e[i]).abs() <= 1e-6 * e[i] + 1e-15,
                "Ω̄ = {}: coordinate {i}: {:e} vs {:e}",
                p.spin_rad_s / w1,
                p.p2p_m[i],
                e[i]
            );
        }
    }
    // and the curve does not step over the peaks: its maximum is within 2 % of the exact
    // maximum on a fine grid
    let fine_max = (0..4000)
        .map(|k| exact((0.2 + 2.3 * k as f64 / 3999.0) * w1)[3])
        .fold(0.0, f64::max);
    let curve_max = f.points.iter().map(|p| p.p2p_m[3]).fold(0.0, f64::max);
    assert!(
        curve_max > 0.98 * fine_max,
        "peak {curve_max:e} vs exact {fine_max:e}"
    );
}

#[test]
fn monodromy_verdicts_equal_every_point_hill_along_the_rotor_branch() {
    let mut spec = SystemSpec::paper_default();
    spec.unbalance_eccentricity_m = 0.0;
    spec.support_acceleration_m_s2 = [0.0, 10.0, 0.0, 10.0, 0.0];
    let s = RotorBearingSystem::new(&spec).unwrap();
    let base = FrcOptions {
        harmonics: 7,
        from_bar: 1.8,
        to_bar: 2.4,
        stability_stride: 1,
        ..Default::default()
    };
    let hill = continue_frc_observed(
        &s,
        FrcSweep::Frequency,
        &FrcOptions {
            stability_method: StabilityMethod::Hill,
            ..base.clone()
        },
        &mut Quiet,
    )
    .unwrap();
    let mono = continue_frc_observed(&s, FrcSweep::Frequency, &base, &mut Quiet).unwrap();
    assert_eq!(hill.points.len(), mono.points.len());
    let unstable = hill
        .points
        .iter()
        .filter(|p| p.stable == Some(false))
        .count();
    assert!(unstable > 0, "the range holds an unstable branch");
    // away from the stability boundary (|Re λ|·T above the methods' spread, 5e-3, and not
    // next to a fold) the verdicts agree, and so do the bifurcations between two such points
    let clear = |a: &rotordyn::analysis::frc::FrcPoint, b: &rotordyn::analysis::frc::FrcPoint| {
        let t = 2.0 * std::f64::consts::PI / a.omega_rad_s;
        let (ea, eb) = (a.max_real_exponent.unwrap(), b.max_real_exponent.unwrap());
        ea.abs().min(eb.abs()) * t > 5e-3
    };
    let (mut compared, mut skipped) = (0, 0);
    let near_fold = |k: usize| {
        (k.saturating_sub(1)..(k + 2).min(hill.points.len())).any(|j| hill.points[j].fold)
    };
    for (k, (a, b)) in hill.points.iter().zip(&mono.points).enumerate() {
        // at a fold a multiplier is 1 by definition: the verdict there is the boundary's
        if !clear(a, b) || near_fold(k) {
            skipped += 1;
            continue;
        }
        compared += 1;
        assert_eq!(
            a.stable, b.stable,
            "point {} of branch {}",
            a.index, a.branch
        );
        if k > 0
            && a.branch == hill.points[k - 1].branch
            && clear(&hill.points[k - 1], &mono.points[k - 1])
            && !near_fold(k - 1)
        {
            assert_eq!(a.bifurcation, b.bifurcation, "point {}", a.index);
        }
    }
    assert!(
        compared >= 2 * skipped,
        "{compared} compared, {skipped} at the boundary"
    );
    println!("{compared} points with equal verdicts, {skipped} within the boundary margin");
}
