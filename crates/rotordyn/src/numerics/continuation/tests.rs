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
