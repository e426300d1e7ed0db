//! Options and errors of the continuation.

/// Options of the pseudo-arclength continuation. Step sizes are arclengths in the scaled
/// variables.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuationOptions {
    /// Lower end of the parameter range.
    pub lambda_min: f64,
    /// Upper end of the parameter range.
    pub lambda_max: f64,
    /// First step size.
    pub ds_initial: f64,
    /// Smallest step size; a step that fails below it ends the continuation.
    pub ds_min: f64,
    /// Largest step size.
    pub ds_max: f64,
    /// Maximum number of points on the branch, including the first.
    pub max_points: usize,
    /// Newton tolerance on the Euclidean norm of the residual.
    pub newton_tol: f64,
    /// Maximum Newton iterations per corrector.
    pub max_newton_iter: usize,
    /// Desired Newton iterations per step (step-size control).
    pub target_iterations: usize,
    /// `+1`: start at `lambda_min` towards increasing `λ`; `−1`: start at `lambda_max`
    /// towards decreasing `λ`.
    pub direction: i32,
    /// Scale of each unknown (`x̃ = x / x_scale`); empty means all ones.
    pub x_scale: Vec<f64>,
    /// Scale of the parameter (`λ̃ = λ / lambda_scale`).
    pub lambda_scale: f64,
    /// Largest angle (rad) between consecutive tangents; a step turning more is retried
    /// with half the step size (guards against branch jumping).
    pub max_turn_angle: f64,
    /// Locate folds between points (costs a few correctors per fold).
    pub locate_folds: bool,
    /// Tolerance on the `λ`-component of the unit scaled tangent at a located fold.
    pub fold_tolerance: f64,
    /// Start the branch at this parameter instead of the range end given by `direction`
    /// (it must lie in `[lambda_min, lambda_max]`).
    pub lambda_start: Option<f64>,
    /// Scale the unknowns by the solution's own size: `x̃_j = x_j / max(x_scale_j, ‖x‖₂)`,
    /// re-evaluated at every step, so that a step changes the solution by about `Δs` of its
    /// size whatever its magnitude.
    pub scale_by_solution: bool,
    /// Largest predicted relative change of the solution `‖Δx‖/max(‖x‖, ‖x_scale‖/√m)` per
    /// step; a longer predictor is shortened before the corrector runs.
    pub max_relative_change: f64,
    /// Largest contraction `‖δ_{k+1}‖/‖δ_k‖` of consecutive Newton updates of a corrector;
    /// a corrector contracting more slowly is abandoned and the step retried shorter.
    pub max_contraction: f64,
    /// Stop when the branch returns to its first point ([`StopReason::Closed`](super::StopReason::Closed)).
    pub detect_closure: bool,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        Self {
            lambda_min: 0.0,
            lambda_max: 1.0,
            ds_initial: 1e-2,
            ds_min: 1e-7,
            ds_max: 1e-1,
            max_points: 10_000,
            newton_tol: 1e-10,
            max_newton_iter: 12,
            target_iterations: 4,
            direction: 1,
            x_scale: Vec::new(),
            lambda_scale: 1.0,
            max_turn_angle: 0.5,
            locate_folds: true,
            fold_tolerance: 1e-9,
            lambda_start: None,
            scale_by_solution: false,
            max_relative_change: f64::INFINITY,
            max_contraction: 0.7,
            detect_closure: true,
        }
    }
}

impl ContinuationOptions {
    /// Checks the options for a problem with `m` unknowns.
    ///
    /// # Errors
    ///
    /// [`ContinuationError::InvalidOptions`] naming the offending field.
    pub fn validate(&self, m: usize) -> Result<(), ContinuationError> {
        let bad = |reason: &str| {
            Err(ContinuationError::InvalidOptions {
                reason: reason.to_string(),
            })
        };
        if !(self.lambda_min.is_finite() && self.lambda_max.is_finite())
            || self.lambda_min >= self.lambda_max
        {
            return bad("need finite lambda_min < lambda_max");
        }
        if !(self.ds_min > 0.0 && self.ds_min <= self.ds_initial && self.ds_initial <= self.ds_max)
        {
            return bad("need 0 < ds_min <= ds_initial <= ds_max");
        }
        if self.max_points == 0 {
            return bad("max_points must be at least 1");
        }
        if self.newton_tol.is_nan()
            || self.newton_tol <= 0.0
            || self.max_newton_iter == 0
            || self.target_iterations == 0
        {
            return bad("need newton_tol > 0, max_newton_iter >= 1, target_iterations >= 1");
        }
        if self.direction != 1 && self.direction != -1 {
            return bad("direction must be +1 or -1");
        }
        if !self.x_scale.is_empty() && self.x_scale.len() != m {
            return bad("x_scale must be empty or have one entry per unknown");
        }
        if self.x_scale.iter().any(|s| !(*s > 0.0 && s.is_finite()))
            || !(self.lambda_scale > 0.0 && self.lambda_scale.is_finite())
        {
            return bad("scales must be positive and finite");
        }
        if self.max_turn_angle.is_nan() || self.max_turn_angle <= 0.0 {
            return bad("max_turn_angle must be positive");
        }
        if let Some(l) = self.lambda_start {
            if !(l >= self.lambda_min && l <= self.lambda_max) {
                return bad("lambda_start must lie in [lambda_min, lambda_max]");
            }
        }
        if self.max_relative_change.is_nan() || self.max_relative_change <= 0.0 {
            return bad("max_relative_change must be positive");
        }
        if self.max_contraction.is_nan() || self.max_contraction <= 0.0 {
            return bad("max_contraction must be positive");
        }
        Ok(())
    }
}

/// Failures of the continuation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ContinuationError {
    /// Inconsistent options.
    #[error("invalid continuation options: {reason}")]
    InvalidOptions {
        /// What is wrong.
        reason: String,
    },
    /// The starting Newton iteration at fixed `λ` did not converge.
    #[error("initial point did not converge at lambda = {lambda} (|R| = {residual_norm:e})")]
    StartNotConverged {
        /// Start parameter.
        lambda: f64,
        /// Residual norm reached.
        residual_norm: f64,
    },
    /// The augmented Jacobian at a converged point was singular (no tangent).
    #[error("singular augmented Jacobian at lambda = {lambda}")]
    SingularJacobian {
        /// Parameter value.
        lambda: f64,
    },
    /// A step failed even with the smallest step size.
    #[error("step size below ds_min at lambda = {at}")]
    StepTooSmall {
        /// Parameter of the last accepted point.
        at: f64,
    },
    /// [`PseudoArclength::step`](super::PseudoArclength::step) was called before a successful [`PseudoArclength::start`](super::PseudoArclength::start)
    /// or after the range end was reached.
    #[error("continuation not started or already finished")]
    NotRunning,
}
