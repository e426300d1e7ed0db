//! Points of a continued branch.

/// A located (or estimated) fold between two consecutive points.
#[derive(Debug, Clone, PartialEq)]
pub struct Fold {
    /// Unknowns at the fold.
    pub x: Vec<f64>,
    /// Parameter at the fold.
    pub lambda: f64,
    /// `λ`-component of the unit scaled tangent there (≈ 0).
    pub tangent_lambda: f64,
    /// `false` if the location failed and `x`, `λ` are a linear interpolation.
    pub located: bool,
}

/// A converged point of the branch.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Unknowns.
    pub x: Vec<f64>,
    /// Parameter.
    pub lambda: f64,
    /// Euclidean norm of the residual at the point.
    pub residual_norm: f64,
    /// Newton iterations (linear solves) the corrector needed.
    pub iterations: usize,
    /// Scaled arclength step from the previous point (0 for the first point).
    pub step: f64,
    /// Unit tangent in scaled variables, `m + 1` entries (`λ̃` last).
    pub tangent: Vec<f64>,
    /// Sign of `det [R̃_x R̃_λ; tᵀ]` (scaled augmented Jacobian bordered by the tangent).
    pub det_sign: f64,
    /// A fold between the previous point and this one.
    pub fold: Option<Fold>,
    /// The point lies on an end of the parameter range (the last point).
    pub at_end: bool,
    /// The step to this point passed the first point of the branch again: the branch is a
    /// closed curve (the last point).
    pub closes: bool,
}

impl Point {
    /// `λ`-component of the unit scaled tangent.
    pub fn tangent_lambda(&self) -> f64 {
        *self.tangent.last().expect("tangent has m + 1 entries")
    }
}
