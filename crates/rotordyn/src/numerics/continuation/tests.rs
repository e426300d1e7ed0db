//! Unit tests of the continuation on an S-shaped scalar branch.

use super::*;

/// `R(x, λ) = x³ − x − λ`: an S-shaped branch with folds at `x = ±1/√3`,
/// `λ = ∓2/(3√3)`.
struct Cubic;
impl ContinuationProblem for Cubic {
    fn dim(&self) -> usize {
        1
    }
    fn residual(&mut self, x: &[f64], lambda: f64, r: &mut [f64]) {
        r[0] = x[0].powi(3) - x[0] - lambda;
    }
    fn jacobian(&mut self, x: &[f64], l: f64, r: &mut [f64], jx: &mut [f64], jl: &mut [f64]) {
        self.residual(x, l, r);
        jx[0] = 3.0 * x[0] * x[0] - 1.0;
        jl[0] = -1.0;
    }
}

#[test]
fn s_curve_folds_are_located_and_end_is_hit() {
    let opts = ContinuationOptions {
        lambda_min: -1.0,
        lambda_max: 1.0,
        ds_initial: 0.05,
        ds_max: 0.2,
        ..Default::default()
    };
    // Start on the lower branch at λ = −1 (x ≈ −1.3247).
    let branch = trace(&mut Cubic, &[-1.3], &opts, |_, _| ObserverControl::Continue).unwrap();
    assert_eq!(branch.stop, StopReason::ReachedEnd);
    let last = branch.points.last().unwrap();
    assert_eq!(last.lambda, 1.0);
    assert!(last.at_end);
    let folds: Vec<_> = branch.folds().collect();
    assert_eq!(folds.len(), 2);
    let xf = 1.0 / 3f64.sqrt();
    let lf = 2.0 / (3.0 * 3f64.sqrt());
    assert!(folds[0].located && folds[1].located);
    assert!((folds[0].lambda - lf).abs() < 1e-10, "{}", folds[0].lambda);
    assert!((folds[0].x[0] + xf).abs() < 1e-5);
    assert!((folds[1].lambda + lf).abs() < 1e-10, "{}", folds[1].lambda);
    for p in &branch.points {
        assert!((p.x[0].powi(3) - p.x[0] - p.lambda).abs() < 1e-9);
    }
    // Determinant sign of the augmented Jacobian is constant through folds.
    assert!(branch
        .points
        .iter()
        .all(|p| p.det_sign == branch.points[0].det_sign));
}

#[test]
fn observer_and_max_points_stop() {
    let opts = ContinuationOptions {
        lambda_min: -1.0,
        lambda_max: 1.0,
        max_points: 5,
        ..Default::default()
    };
    let b = trace(&mut Cubic, &[-1.3], &opts, |_, _| ObserverControl::Continue).unwrap();
    assert_eq!(b.stop, StopReason::MaxPoints);
    assert_eq!(b.points.len(), 5);
    let mut seen = 0;
    let b = trace(&mut Cubic, &[-1.3], &opts, |_, _| {
        seen += 1;
        if seen == 3 {
            ObserverControl::Stop
        } else {
            ObserverControl::Continue
        }
    })
    .unwrap();
    assert_eq!(b.stop, StopReason::ObserverStopped);
    assert_eq!(b.points.len(), 3);
}

#[test]
fn direction_minus_starts_at_lambda_max() {
    let opts = ContinuationOptions {
        lambda_min: -1.0,
        lambda_max: 1.0,
        direction: -1,
        ..Default::default()
    };
    let b = trace(&mut Cubic, &[1.3], &opts, |_, _| ObserverControl::Continue).unwrap();
    assert_eq!(b.points[0].lambda, 1.0);
    assert_eq!(b.points.last().unwrap().lambda, -1.0);
    assert!(b.points[0].tangent_lambda() < 0.0);
    assert_eq!(b.folds().count(), 2);
}

#[test]
fn invalid_options_are_rejected() {
    let opts = ContinuationOptions {
        direction: 0,
        ..Default::default()
    };
    assert!(matches!(
        PseudoArclength::new(Cubic, opts),
        Err(ContinuationError::InvalidOptions { .. })
    ));
}

/// `R(x, λ) = x² + λ² − 1`: a closed branch (the unit circle) inside the range.
struct Circle;
impl ContinuationProblem for Circle {
    fn dim(&self) -> usize {
        1
    }
    fn residual(&mut self, x: &[f64], lambda: f64, r: &mut [f64]) {
        r[0] = x[0] * x[0] + lambda * lambda - 1.0;
    }
    fn jacobian(&mut self, x: &[f64], l: f64, r: &mut [f64], jx: &mut [f64], jl: &mut [f64]) {
        self.residual(x, l, r);
        jx[0] = 2.0 * x[0];
        jl[0] = 2.0 * l;
    }
}

#[test]
fn a_closed_branch_is_reported_closed_not_as_an_end() {
    let opts = ContinuationOptions {
        lambda_min: -2.0,
        lambda_max: 2.0,
        lambda_start: Some(0.0),
        ds_initial: 0.05,
        ds_max: 0.1,
        ..Default::default()
    };
    let b = trace(&mut Circle, &[1.1], &opts, |_, _| ObserverControl::Continue).unwrap();
    assert_eq!(b.stop, StopReason::Closed);
    assert!(b.points.last().unwrap().closes);
    // once around: both folds (λ = ±1), and the arclength is the circumference
    assert_eq!(b.folds().count(), 2);
    let length: f64 = b.points.iter().map(|p| p.step).sum();
    assert!(
        (length - 2.0 * std::f64::consts::PI).abs() < 0.1,
        "arclength {length}"
    );
    for p in &b.points {
        assert!((p.x[0].powi(2) + p.lambda.powi(2) - 1.0).abs() < 1e-9);
    }
    // with closure detection off it would go round again until the point limit
    let again = trace(
        &mut Circle,
        &[1.1],
        &ContinuationOptions {
            detect_closure: false,
            max_points: 400,
            ..opts
        },
        |_, _| ObserverControl::Continue,
    )
    .unwrap();
    assert_eq!(again.stop, StopReason::MaxPoints);
}

#[test]
fn a_start_inside_the_range_and_a_step_failure_at_a_fold() {
    // start at λ = 0 on the lower branch going up
    let opts = ContinuationOptions {
        lambda_min: -1.0,
        lambda_max: 1.0,
        lambda_start: Some(0.0),
        ..Default::default()
    };
    let b = trace(&mut Cubic, &[-1.1], &opts, |_, _| ObserverControl::Continue).unwrap();
    assert_eq!(b.points[0].lambda, 0.0);
    assert!((b.points[0].x[0] + 1.0).abs() < 1e-9);
    assert_eq!(b.stop, StopReason::ReachedEnd);
    // a fixed large step that may not turn by more than 0.05 rad fails at the first fold
    let rigid = ContinuationOptions {
        lambda_min: -1.0,
        lambda_max: 1.0,
        ds_initial: 0.2,
        ds_min: 0.2,
        ds_max: 0.2,
        max_turn_angle: 0.05,
        ..Default::default()
    };
    let b = trace(&mut Cubic, &[-1.3], &rigid, |_, _| {
        ObserverControl::Continue
    })
    .unwrap();
    match b.stop {
        StopReason::StepTooSmall { at } => assert!(at < 0.385 + 1e-9, "{at}"),
        other => panic!("expected StepTooSmall, got {other:?}"),
    }
}

#[test]
fn solution_relative_scaling_bounds_the_relative_change_per_step() {
    // x = 1e6 λ: with unit scales a step of 0.1 moves λ by 1e-7; scaled by the solution the
    // branch is crossed in a few steps, each changing x by a bounded fraction of itself
    struct Steep;
    impl ContinuationProblem for Steep {
        fn dim(&self) -> usize {
            1
        }
        fn residual(&mut self, x: &[f64], lambda: f64, r: &mut [f64]) {
            r[0] = x[0] - 1e6 * lambda;
        }
        fn jacobian(&mut self, x: &[f64], l: f64, r: &mut [f64], jx: &mut [f64], jl: &mut [f64]) {
            self.residual(x, l, r);
            jx[0] = 1.0;
            jl[0] = -1e6;
        }
    }
    let opts = ContinuationOptions {
        lambda_min: 1.0,
        lambda_max: 2.0,
        ds_max: 0.1,
        scale_by_solution: true,
        max_relative_change: 0.05,
        newton_tol: 1e-6,
        ..Default::default()
    };
    let b = trace(&mut Steep, &[1e6], &opts, |_, _| ObserverControl::Continue).unwrap();
    assert_eq!(b.stop, StopReason::ReachedEnd);
    assert!(b.points.len() < 40, "{} points", b.points.len());
    for w in b.points.windows(2) {
        let rel = (w[1].x[0] - w[0].x[0]).abs() / w[0].x[0];
        assert!(rel <= 0.05 * 1.01, "relative change {rel}");
    }
}
