//! The pseudo-arclength predictor–corrector stepper with step control, range-end landing,
//! fold location and closure detection. The corrector works in preallocated buffers (the
//! bordered Jacobian is factorised in place); only accepted points allocate.

use super::workspace::LuInPlace;
use super::{ContinuationError, ContinuationOptions, ContinuationProblem, Fold, Point};
use crate::numerics::linalg::{dot, norm2};

/// Side condition of a corrector.
#[derive(Clone, Copy)]
enum Constraint {
    /// `tᵀ(ỹ − base) = ds` with the stepper's `base` and `t0` buffers.
    Arclength { ds: f64 },
    /// `λ̃ = value`.
    FixedLambda { value: f64 },
}

/// Result of a converged corrector (the solution is in the `y` buffer).
#[derive(Clone, Copy)]
struct Corrected {
    iterations: usize,
    residual_norm: f64,
}

/// The pseudo-arclength stepper: holds the problem, the last point and the step size.
pub struct PseudoArclength<P: ContinuationProblem> {
    problem: P,
    options: ContinuationOptions,
    m: usize,
    /// Lower bounds of the scales (`x_scale`, then `lambda_scale`).
    floor: Vec<f64>,
    /// Scales of the current step (`m + 1`).
    scale: Vec<f64>,
    current: Option<Point>,
    ds: f64,
    r: Vec<f64>,
    jx: Vec<f64>,
    jl: Vec<f64>,
    lu: LuInPlace,
    /// Corrector iterate (scaled, `m + 1`).
    y: Vec<f64>,
    /// Newton update / right-hand side (`m + 1`).
    rhs: Vec<f64>,
    /// Base point of the step (scaled).
    base: Vec<f64>,
    /// Tangent at the base point (scaled).
    t0: Vec<f64>,
    /// Tangent at the last corrected point (scaled).
    t1: Vec<f64>,
    /// The first point, unscaled `[x, λ]`, and its unscaled tangent, for closure detection.
    first: Vec<f64>,
    first_tangent: Vec<f64>,
    /// Largest scaled distance from the first point reached so far.
    farthest: f64,
}

impl<P: ContinuationProblem> std::fmt::Debug for PseudoArclength<P> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PseudoArclength")
            .field("m", &self.m)
            .field("ds", &self.ds)
            .field("current_lambda", &self.current.as_ref().map(|p| p.lambda))
            .finish_non_exhaustive()
    }
}

impl<P: ContinuationProblem> PseudoArclength<P> {
    /// A stepper for `problem`.
    ///
    /// # Errors
    ///
    /// [`ContinuationError::InvalidOptions`].
    pub fn new(problem: P, options: ContinuationOptions) -> Result<Self, ContinuationError> {
        let m = problem.dim();
        options.validate(m)?;
        let mut floor = if options.x_scale.is_empty() {
            vec![1.0; m]
        } else {
            options.x_scale.clone()
        };
        floor.push(options.lambda_scale);
        Ok(Self {
            problem,
            ds: options.ds_initial,
            options,
            m,
            scale: floor.clone(),
            floor,
            current: None,
            r: vec![0.0; m],
            jx: vec![0.0; m * m],
            jl: vec![0.0; m],
            lu: LuInPlace::new(m + 1),
            y: vec![0.0; m + 1],
            rhs: vec![0.0; m + 1],
            base: vec![0.0; m + 1],
            t0: vec![0.0; m + 1],
            t1: vec![0.0; m + 1],
            first: Vec::new(),
            first_tangent: Vec::new(),
            farthest: 0.0,
        })
    }

    /// The problem.
    pub fn problem(&self) -> &P {
        &self.problem
    }

    /// The problem, mutably (e.g. for an observer that evaluates stability).
    pub fn problem_mut(&mut self) -> &mut P {
        &mut self.problem
    }

    /// The options.
    pub fn options(&self) -> &ContinuationOptions {
        &self.options
    }

    /// The last accepted point.
    pub fn current(&self) -> Option<&Point> {
        self.current.as_ref()
    }

    /// The step size of the next step.
    pub fn step_size(&self) -> f64 {
        self.ds
    }

    /// The scales of the unknowns and the parameter used by the last step (`m + 1`).
    pub fn scales(&self) -> &[f64] {
        &self.scale
    }

    /// Writes the scaled `(x, λ)` into `out`.
    fn scale_into(scale: &[f64], x: &[f64], lambda: f64, out: &mut [f64]) {
        let m = x.len();
        for j in 0..m {
            out[j] = x[j] / scale[j];
        }
        out[m] = lambda / scale[m];
    }

    fn unscaled(&self, y: &[f64]) -> (Vec<f64>, f64) {
        let x = y[..self.m]
            .iter()
            .zip(&self.scale)
            .map(|(v, s)| v * s)
            .collect();
        (x, y[self.m] * self.scale[self.m])
    }

    /// The scales for a step from the solution `x` (solution-relative if enabled).
    fn update_scale(&mut self, x: &[f64]) {
        if !self.options.scale_by_solution {
            return;
        }
        let size = norm2(x);
        for j in 0..self.m {
            self.scale[j] = self.floor[j].max(size);
        }
    }

    /// Fills the bordered scaled Jacobian `[R_x S_x, R_λ s_λ; row]` from the last
    /// `jacobian` evaluation and factorises it. `row` is `t0`, `t1` or `e_λ` (`None`).
    fn factor_bordered(&mut self, row: Border) -> bool {
        let m = self.m;
        let a = self.lu.matrix_mut();
        for i in 0..m {
            let dst = &mut a[i * (m + 1)..(i + 1) * (m + 1)];
            let src = &self.jx[i * m..(i + 1) * m];
            for ((d, s), sc) in dst[..m].iter_mut().zip(src).zip(&self.scale) {
                *d = s * sc;
            }
            dst[m] = self.jl[i] * self.scale[m];
        }
        let last = &mut a[m * (m + 1)..];
        match row {
            Border::Base => last.copy_from_slice(&self.t0),
            Border::Lambda => {
                last.fill(0.0);
                last[m] = 1.0;
            }
            Border::Direction(d) => {
                last.fill(0.0);
                last[m] = d;
            }
        }
        self.lu.factor()
    }

    /// Newton on `R = 0` plus the side condition, from the scaled guess in `self.y`
    /// (overwritten by the solution). On success the Jacobian buffers hold the Jacobian at
    /// the solution.
    fn correct(&mut self, constraint: Constraint) -> Option<Corrected> {
        let m = self.m;
        let mut previous_update = f64::INFINITY;
        let mut x = std::mem::take(&mut self.rhs);
        for it in 0..=self.options.max_newton_iter {
            // unscaled iterate into `x` (m entries used) — reuse the rhs buffer
            for j in 0..m {
                x[j] = self.y[j] * self.scale[j];
            }
            let lambda = self.y[m] * self.scale[m];
            self.problem
                .jacobian(&x[..m], lambda, &mut self.r, &mut self.jx, &mut self.jl);
            let norm = norm2(&self.r);
            if !norm.is_finite() {
                self.rhs = x;
                return None;
            }
            let g = match constraint {
                Constraint::Arclength { ds } => {
                    let mut s = 0.0;
                    for j in 0..=m {
                        s += self.t0[j] * (self.y[j] - self.base[j]);
                    }
                    s - ds
                }
                Constraint::FixedLambda { value } => self.y[m] - value,
            };
            if norm <= self.options.newton_tol && g.abs() <= 1e-12 * (1.0 + self.y[m].abs()) {
                self.rhs = x;
                return Some(Corrected {
                    iterations: it,
                    residual_norm: norm,
                });
            }
            if it == self.options.max_newton_iter {
                break;
            }
            let border = match constraint {
                Constraint::Arclength { .. } => Border::Base,
                Constraint::FixedLambda { .. } => Border::Lambda,
            };
            self.rhs = x;
            if !self.factor_bordered(border) {
                return None;
            }
            for j in 0..m {
                self.rhs[j] = -self.r[j];
            }
            self.rhs[m] = -g;
            if !self.lu.solve(&mut self.rhs) {
                return None;
            }
            let update = norm2(&self.rhs);
            // a corrector that contracts slowly is heading for a different branch or none
            if it >= 1
                && update > 1e-9 * (1.0 + norm2(&self.y))
                && update > self.options.max_contraction * previous_update
            {
                return None;
            }
            previous_update = update;
            for (a, d) in self.y.iter_mut().zip(&self.rhs) {
                *a += d;
            }
            x = std::mem::take(&mut self.rhs);
        }
        self.rhs = x;
        None
    }

    /// Unit tangent at the last corrected point into `t1`, oriented by `border`, and the
    /// sign of the determinant of the augmented Jacobian bordered by it.
    fn tangent(&mut self, border: Border) -> Option<f64> {
        if !self.factor_bordered(border) {
            return None;
        }
        let m = self.m;
        self.t1.fill(0.0);
        self.t1[m] = 1.0;
        if !self.lu.solve(&mut self.t1) {
            return None;
        }
        let nz = norm2(&self.t1);
        self.t1.iter_mut().for_each(|v| *v /= nz);
        // det[J; refᵀ] = (ref·z) det[J; zᵀ] with ref·z > 0 by construction.
        Some(self.lu.det_sign())
    }

    /// Solves for the first point from the guess `x0`: at `lambda_start` if given, else at
    /// the range end of `direction`.
    ///
    /// # Errors
    ///
    /// [`ContinuationError::StartNotConverged`], [`ContinuationError::SingularJacobian`].
    pub fn start(&mut self, x0: &[f64]) -> Result<Point, ContinuationError> {
        assert_eq!(x0.len(), self.m, "x0 must have dim() entries");
        let m = self.m;
        let lambda0 = self
            .options
            .lambda_start
            .unwrap_or(if self.options.direction > 0 {
                self.options.lambda_min
            } else {
                self.options.lambda_max
            });
        self.scale.copy_from_slice(&self.floor);
        self.update_scale(x0);
        let mut y = std::mem::take(&mut self.y);
        Self::scale_into(&self.scale, x0, lambda0, &mut y);
        self.y = y;
        let target = lambda0 / self.scale[m];
        let Some(c) = self.correct(Constraint::FixedLambda { value: target }) else {
            let mut r = vec![0.0; m];
            self.problem.residual(x0, lambda0, &mut r);
            return Err(ContinuationError::StartNotConverged {
                lambda: lambda0,
                residual_norm: norm2(&r),
            });
        };
        let det_sign = self
            .tangent(Border::Direction(self.options.direction as f64))
            .ok_or(ContinuationError::SingularJacobian { lambda: lambda0 })?;
        let (x, lambda) = self.unscaled(&self.y);
        let point = Point {
            x,
            lambda,
            residual_norm: c.residual_norm,
            iterations: c.iterations,
            step: 0.0,
            tangent: self.t1.clone(),
            det_sign,
            fold: None,
            at_end: false,
            closes: false,
        };
        self.first = point.x.iter().copied().chain([point.lambda]).collect();
        self.first_tangent = self
            .t1
            .iter()
            .zip(&self.scale)
            .map(|(t, s)| t * s)
            .collect();
        self.farthest = 0.0;
        self.ds = self.options.ds_initial;
        self.current = Some(point.clone());
        Ok(point)
    }

    /// Takes one step along the branch (halving the step size on failure).
    ///
    /// # Errors
    ///
    /// [`ContinuationError::StepTooSmall`] if the step fails with `ds < ds_min`;
    /// [`ContinuationError::NotRunning`] before [`start`](Self::start) or after the end.
    pub fn step(&mut self) -> Result<Point, ContinuationError> {
        let current = match self.current.take() {
            Some(p) if !(p.at_end || p.closes) => p,
            other => {
                self.current = other;
                return Err(ContinuationError::NotRunning);
            }
        };
        let m = self.m;
        // rescale: the tangent follows the change of variables ỹ_j = y_j / s_j
        let old = std::mem::take(&mut self.base);
        let mut old_scale = old;
        old_scale.clear();
        old_scale.extend_from_slice(&self.scale);
        self.update_scale(&current.x);
        for j in 0..=m {
            self.t0[j] = current.tangent[j] * old_scale[j] / self.scale[j];
        }
        let nt = norm2(&self.t0);
        self.t0.iter_mut().for_each(|v| *v /= nt);
        let mut base = old_scale;
        Self::scale_into(&self.scale, &current.x, current.lambda, &mut base);
        self.base = base;
        let cos_max = self.options.max_turn_angle.cos();
        // limit on the predicted relative change of the solution
        let size = norm2(&current.x).max(norm2(&self.floor[..m]) / (m as f64).sqrt());
        let predicted: f64 = (0..m)
            .map(|j| (self.t0[j] * self.scale[j]).powi(2))
            .sum::<f64>()
            .sqrt();
        if predicted > 0.0 {
            let cap = self.options.max_relative_change * size / predicted;
            if self.ds > cap {
                self.ds = cap.max(self.options.ds_min);
            }
        }
        loop {
            if self.ds < self.options.ds_min {
                let at = current.lambda;
                self.current = Some(current);
                return Err(ContinuationError::StepTooSmall { at });
            }
            let ds = self.ds;
            if let Some(point) = self.try_step(&current, ds, cos_max) {
                let factor = if point.iterations == 0 {
                    2.0
                } else {
                    (self.options.target_iterations as f64 / point.iterations as f64)
                        .clamp(0.5, 2.0)
                };
                self.ds = (ds * factor).clamp(self.options.ds_min, self.options.ds_max);
                self.current = Some(point.clone());
                debug_assert_eq!(point.tangent.len(), m + 1);
                return Ok(point);
            }
            self.ds = 0.5 * ds;
        }
    }

    fn try_step(&mut self, current: &Point, ds: f64, cos_max: f64) -> Option<Point> {
        let m = self.m;
        for j in 0..=m {
            self.y[j] = self.base[j] + ds * self.t0[j];
        }
        let c = self.correct(Constraint::Arclength { ds })?;
        let mut det_sign = self.tangent(Border::Base)?;
        if dot(&self.t1, &self.t0) < cos_max {
            return None;
        }
        let (mut x, mut lambda) = self.unscaled(&self.y);
        let mut iterations = c.iterations;
        let mut residual_norm = c.residual_norm;
        let mut at_end = false;
        let (lo, hi) = (self.options.lambda_min, self.options.lambda_max);
        if lambda > hi || lambda < lo {
            // Land exactly on the crossed end of the range.
            let end = if lambda > hi { hi } else { lo };
            let theta = (end - current.lambda) / (lambda - current.lambda);
            for j in 0..m {
                let xg = current.x[j] + theta * (x[j] - current.x[j]);
                self.y[j] = xg / self.scale[j];
            }
            self.y[m] = end / self.scale[m];
            let landed = self.correct(Constraint::FixedLambda {
                value: end / self.scale[m],
            })?;
            det_sign = self.tangent(Border::Base)?;
            (x, lambda) = self.unscaled(&self.y);
            iterations = landed.iterations;
            residual_norm = landed.residual_norm;
            at_end = true;
        }
        let step: f64 = (0..=m)
            .map(|j| self.t0[j] * (self.y[j] - self.base[j]))
            .sum();
        let tangent = self.t1.clone();
        let closes = !at_end && self.closes_on_first(current, &x, lambda);
        let fold = if self.t0[m] * tangent[m] < 0.0 {
            Some(self.locate_fold(current, step, &x, lambda, tangent[m]))
        } else {
            None
        };
        Some(Point {
            x,
            lambda,
            residual_norm,
            iterations,
            step,
            tangent,
            det_sign,
            fold,
            at_end,
            closes,
        })
    }

    /// Whether the chord from `current` to `(x, λ)` passes the first point of the branch in
    /// the direction the branch left it, after the branch has been away from it: the branch
    /// closes on itself. The distance threshold (a tenth of the chord) exceeds the sagitta
    /// of an arc turning by at most `max_turn_angle` ≤ 0.5 rad (`≈ L/16`).
    fn closes_on_first(&mut self, current: &Point, x: &[f64], lambda: f64) -> bool {
        if !self.options.detect_closure || self.first.is_empty() {
            return false;
        }
        let m = self.m;
        let sc = |j: usize| self.scale[j];
        let value = |j: usize, xs: &[f64], l: f64| if j < m { xs[j] } else { l };
        let (mut chord2, mut along, mut dist_new2) = (0.0, 0.0, 0.0);
        for j in 0..=m {
            let a = value(j, &current.x, current.lambda) / sc(j);
            let b = value(j, x, lambda) / sc(j);
            let f = self.first[j] / sc(j);
            chord2 += (b - a) * (b - a);
            along += (b - a) * (f - a);
            dist_new2 += (b - f) * (b - f);
        }
        let chord = chord2.sqrt();
        self.farthest = self.farthest.max(dist_new2.sqrt());
        if chord == 0.0 || self.farthest < 4.0 * chord {
            return false;
        }
        let theta = (along / chord2).clamp(0.0, 1.0);
        let (mut d2, mut orientation) = (0.0, 0.0);
        for j in 0..=m {
            let a = value(j, &current.x, current.lambda) / sc(j);
            let b = value(j, x, lambda) / sc(j);
            let f = self.first[j] / sc(j);
            let p = a + theta * (b - a);
            d2 += (p - f) * (p - f);
            orientation += (b - a) * self.first_tangent[j] / sc(j);
        }
        theta > 0.0 && theta < 1.0 && d2.sqrt() <= 0.1 * chord && orientation > 0.0
    }

    /// Regula falsi (Illinois) on the `λ`-component of the tangent over the arclength
    /// `s ∈ (0, s_end)` from `current`.
    fn locate_fold(
        &mut self,
        current: &Point,
        s_end: f64,
        x_end: &[f64],
        lambda_end: f64,
        g_end: f64,
    ) -> Fold {
        let m = self.m;
        let (mut a, mut ga) = (0.0, self.t0[m]);
        let (mut b, mut gb) = (s_end, g_end);
        let interpolate = |ga: f64, gb: f64| -> Fold {
            let theta = ga / (ga - gb);
            Fold {
                x: current
                    .x
                    .iter()
                    .zip(x_end)
                    .map(|(p, q)| p + theta * (q - p))
                    .collect(),
                lambda: current.lambda + theta * (lambda_end - current.lambda),
                tangent_lambda: f64::NAN,
                located: false,
            }
        };
        if !self.options.locate_folds {
            return interpolate(ga, gb);
        }
        let mut best: Option<Fold> = None;
        for _ in 0..40 {
            let s = b - gb * (b - a) / (gb - ga);
            for j in 0..=m {
                self.y[j] = self.base[j] + s * self.t0[j];
            }
            if self.correct(Constraint::Arclength { ds: s }).is_none() {
                break;
            }
            if self.tangent(Border::Base).is_none() {
                break;
            }
            let gs = self.t1[m];
            let (x, lambda) = self.unscaled(&self.y);
            best = Some(Fold {
                x,
                lambda,
                tangent_lambda: gs,
                located: gs.abs() <= self.options.fold_tolerance,
            });
            if gs.abs() <= self.options.fold_tolerance || (b - a).abs() <= 1e-15 * s_end.abs() {
                break;
            }
            if gs * gb < 0.0 {
                a = b;
                ga = gb;
            } else {
                ga *= 0.5;
            }
            b = s;
            gb = gs;
        }
        match best {
            Some(f) if f.located => f,
            _ => interpolate(self.t0[m], g_end),
        }
    }
}

/// The last row of the bordered Jacobian.
#[derive(Clone, Copy)]
enum Border {
    /// The base tangent `t0` (corrector on the arclength hyperplane, tangents).
    Base,
    /// `e_λ` (corrector at fixed `λ`).
    Lambda,
    /// `d · e_λ` (orientation of the first tangent).
    Direction(f64),
}
