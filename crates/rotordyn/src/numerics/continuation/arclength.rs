//! The pseudo-arclength predictor–corrector stepper with step control, range-end landing
//! and fold location.

use super::{ContinuationError, ContinuationOptions, ContinuationProblem, Fold, Point};
use crate::numerics::linalg::{dot, norm2, DenseLu};

/// Side condition of a corrector.
#[derive(Clone, Copy)]
enum Constraint<'a> {
    /// `tᵀ(ỹ − base) = ds`.
    Arclength {
        base: &'a [f64],
        tangent: &'a [f64],
        ds: f64,
    },
    /// `λ̃ = value`.
    FixedLambda { value: f64 },
}

struct Corrected {
    y: Vec<f64>,
    iterations: usize,
    residual_norm: f64,
}

/// The pseudo-arclength stepper: holds the problem, the last point and the step size.
pub struct PseudoArclength<P: ContinuationProblem> {
    problem: P,
    options: ContinuationOptions,
    m: usize,
    scale: Vec<f64>,
    current: Option<Point>,
    ds: f64,
    r: Vec<f64>,
    jx: Vec<f64>,
    jl: Vec<f64>,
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
        let mut scale = if options.x_scale.is_empty() {
            vec![1.0; m]
        } else {
            options.x_scale.clone()
        };
        scale.push(options.lambda_scale);
        Ok(Self {
            problem,
            ds: options.ds_initial,
            options,
            m,
            scale,
            current: None,
            r: vec![0.0; m],
            jx: vec![0.0; m * m],
            jl: vec![0.0; m],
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

    fn scaled(&self, x: &[f64], lambda: f64) -> Vec<f64> {
        x.iter()
            .chain(std::iter::once(&lambda))
            .zip(&self.scale)
            .map(|(v, s)| v / s)
            .collect()
    }

    fn unscaled(&self, y: &[f64]) -> (Vec<f64>, f64) {
        let x = y[..self.m]
            .iter()
            .zip(&self.scale)
            .map(|(v, s)| v * s)
            .collect();
        (x, y[self.m] * self.scale[self.m])
    }

    /// The scaled Jacobian bordered by `row`, from the last `jacobian` evaluation.
    fn bordered(&self, row: &[f64]) -> DenseLu {
        let m = self.m;
        let mut a = vec![0.0; (m + 1) * (m + 1)];
        for i in 0..m {
            for j in 0..m {
                a[i * (m + 1) + j] = self.jx[i * m + j] * self.scale[j];
            }
            a[i * (m + 1) + m] = self.jl[i] * self.scale[m];
        }
        a[m * (m + 1)..].copy_from_slice(row);
        DenseLu::new(&a, m + 1)
    }

    /// Newton on `R = 0` plus the side condition, from the scaled guess `y`. On success the
    /// Jacobian buffers hold the Jacobian at the solution.
    fn correct(&mut self, mut y: Vec<f64>, constraint: Constraint<'_>) -> Option<Corrected> {
        let m = self.m;
        let mut e_lambda = vec![0.0; m + 1];
        e_lambda[m] = 1.0;
        for it in 0..=self.options.max_newton_iter {
            let (x, lambda) = self.unscaled(&y);
            self.problem
                .jacobian(&x, lambda, &mut self.r, &mut self.jx, &mut self.jl);
            let norm = norm2(&self.r);
            if !norm.is_finite() {
                return None;
            }
            let (g, row) = match constraint {
                Constraint::Arclength { base, tangent, ds } => {
                    let d: Vec<f64> = y.iter().zip(base).map(|(a, b)| a - b).collect();
                    (dot(tangent, &d) - ds, tangent)
                }
                Constraint::FixedLambda { value } => (y[m] - value, &e_lambda[..]),
            };
            if norm <= self.options.newton_tol && g.abs() <= 1e-12 * (1.0 + y[m].abs()) {
                return Some(Corrected {
                    y,
                    iterations: it,
                    residual_norm: norm,
                });
            }
            if it == self.options.max_newton_iter {
                return None;
            }
            let lu = self.bordered(row);
            let mut rhs: Vec<f64> = self.r.iter().map(|v| -v).collect();
            rhs.push(-g);
            if !lu.solve_in_place(&mut rhs) {
                return None;
            }
            y.iter_mut().zip(&rhs).for_each(|(a, d)| *a += d);
        }
        None
    }

    /// Unit tangent at the last corrected point, oriented by `reference`, and the sign of
    /// the determinant of the augmented Jacobian bordered by it.
    fn tangent(&self, reference: &[f64]) -> Option<(Vec<f64>, f64)> {
        let lu = self.bordered(reference);
        let mut z = vec![0.0; self.m + 1];
        z[self.m] = 1.0;
        if !lu.solve_in_place(&mut z) {
            return None;
        }
        let nz = norm2(&z);
        z.iter_mut().for_each(|v| *v /= nz);
        // det[J; refᵀ] = (ref·z) det[J; zᵀ] with ref·z > 0 by construction.
        Some((z, lu.det_sign()))
    }

    /// Solves for the first point at the start of the range from the guess `x0`.
    ///
    /// # Errors
    ///
    /// [`ContinuationError::StartNotConverged`], [`ContinuationError::SingularJacobian`].
    pub fn start(&mut self, x0: &[f64]) -> Result<Point, ContinuationError> {
        assert_eq!(x0.len(), self.m, "x0 must have dim() entries");
        let lambda0 = if self.options.direction > 0 {
            self.options.lambda_min
        } else {
            self.options.lambda_max
        };
        let y0 = self.scaled(x0, lambda0);
        let target = lambda0 / self.scale[self.m];
        let corrected = self.correct(y0.clone(), Constraint::FixedLambda { value: target });
        let Some(c) = corrected else {
            let mut r = vec![0.0; self.m];
            self.problem.residual(x0, lambda0, &mut r);
            return Err(ContinuationError::StartNotConverged {
                lambda: lambda0,
                residual_norm: norm2(&r),
            });
        };
        let mut reference = vec![0.0; self.m + 1];
        reference[self.m] = self.options.direction as f64;
        let (tangent, det_sign) = self
            .tangent(&reference)
            .ok_or(ContinuationError::SingularJacobian { lambda: lambda0 })?;
        let (x, lambda) = self.unscaled(&c.y);
        let point = Point {
            x,
            lambda,
            residual_norm: c.residual_norm,
            iterations: c.iterations,
            step: 0.0,
            tangent,
            det_sign,
            fold: None,
            at_end: false,
        };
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
        let current = match &self.current {
            Some(p) if !p.at_end => p.clone(),
            _ => return Err(ContinuationError::NotRunning),
        };
        let m = self.m;
        let base = self.scaled(&current.x, current.lambda);
        let t0 = current.tangent.clone();
        let cos_max = self.options.max_turn_angle.cos();
        loop {
            if self.ds < self.options.ds_min {
                return Err(ContinuationError::StepTooSmall { at: current.lambda });
            }
            let ds = self.ds;
            if let Some(point) = self.try_step(&current, &base, &t0, ds, cos_max) {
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

    fn try_step(
        &mut self,
        current: &Point,
        base: &[f64],
        t0: &[f64],
        ds: f64,
        cos_max: f64,
    ) -> Option<Point> {
        let m = self.m;
        let guess: Vec<f64> = base.iter().zip(t0).map(|(b, t)| b + ds * t).collect();
        let c = self.correct(
            guess,
            Constraint::Arclength {
                base,
                tangent: t0,
                ds,
            },
        )?;
        let (mut tangent, mut det_sign) = self.tangent(t0)?;
        if dot(&tangent, t0) < cos_max {
            return None;
        }
        let (mut x, mut lambda) = self.unscaled(&c.y);
        let mut y = c.y;
        let mut iterations = c.iterations;
        let mut residual_norm = c.residual_norm;
        let mut at_end = false;
        let (lo, hi) = (self.options.lambda_min, self.options.lambda_max);
        if lambda > hi || lambda < lo {
            // Land exactly on the crossed end of the range.
            let end = if lambda > hi { hi } else { lo };
            let theta = (end - current.lambda) / (lambda - current.lambda);
            let xg: Vec<f64> = current
                .x
                .iter()
                .zip(&x)
                .map(|(a, b)| a + theta * (b - a))
                .collect();
            let yg = self.scaled(&xg, end);
            let landed = self.correct(
                yg,
                Constraint::FixedLambda {
                    value: end / self.scale[m],
                },
            )?;
            let (t, d) = self.tangent(t0)?;
            tangent = t;
            det_sign = d;
            (x, lambda) = self.unscaled(&landed.y);
            y = landed.y;
            iterations = landed.iterations;
            residual_norm = landed.residual_norm;
            at_end = true;
        }
        let step = dot(
            t0,
            &y.iter().zip(base).map(|(a, b)| a - b).collect::<Vec<_>>(),
        );
        let fold = if t0[m] * tangent[m] < 0.0 {
            Some(self.locate_fold(current, base, t0, step, &x, lambda, tangent[m]))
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
        })
    }

    /// Regula falsi (Illinois) on the `λ`-component of the tangent over the arclength
    /// `s ∈ (0, s_end)` from `current`.
    #[allow(clippy::too_many_arguments)]
    fn locate_fold(
        &mut self,
        current: &Point,
        base: &[f64],
        t0: &[f64],
        s_end: f64,
        x_end: &[f64],
        lambda_end: f64,
        g_end: f64,
    ) -> Fold {
        let m = self.m;
        let (mut a, mut ga) = (0.0, t0[m]);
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
            let guess: Vec<f64> = base.iter().zip(t0).map(|(p, t)| p + s * t).collect();
            let Some(c) = self.correct(
                guess,
                Constraint::Arclength {
                    base,
                    tangent: t0,
                    ds: s,
                },
            ) else {
                break;
            };
            let Some((t, _)) = self.tangent(t0) else {
                break;
            };
            let gs = t[m];
            let (x, lambda) = self.unscaled(&c.y);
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
            _ => interpolate(t0[m], g_end),
        }
    }
}
