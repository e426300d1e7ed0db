//! The driver loop: owns termination and calls the observer per point.

use super::{
    ContinuationError, ContinuationOptions, ContinuationProblem, Fold, Point, PseudoArclength,
};

/// What the observer of [`trace`] wants next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObserverControl {
    /// Go on.
    Continue,
    /// Stop after this point ([`StopReason::ObserverStopped`]).
    Stop,
}

/// Why [`trace`] stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum StopReason {
    /// A point on an end of the parameter range was reached.
    ReachedEnd,
    /// [`ContinuationOptions::max_points`] points were computed.
    MaxPoints,
    /// A step failed with the smallest step size after the point at `λ = at`.
    StepTooSmall {
        /// Parameter of the last accepted point.
        at: f64,
    },
    /// The observer returned [`ObserverControl::Stop`].
    ObserverStopped,
    /// The branch returned to its first point: it is a closed curve (an isola, or a loop
    /// of the branch through the start), fully traced.
    Closed,
}

/// A traced branch.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// The points in the order of continuation.
    pub points: Vec<Point>,
    /// Why the continuation stopped.
    pub stop: StopReason,
}

impl Branch {
    /// The folds found along the branch.
    pub fn folds(&self) -> impl Iterator<Item = &Fold> {
        self.points.iter().filter_map(|p| p.fold.as_ref())
    }
}

/// Traces a branch from the guess `x0` (solved at the start of the range) until an end of
/// the range, `max_points`, a step failure or the observer stops it. The observer sees
/// every point (the first included) together with the problem, e.g. to evaluate stability.
///
/// # Errors
///
/// Invalid options or a failed start ([`PseudoArclength::start`]).
pub fn trace<P, F>(
    problem: &mut P,
    x0: &[f64],
    options: &ContinuationOptions,
    mut observer: F,
) -> Result<Branch, ContinuationError>
where
    P: ContinuationProblem + ?Sized,
    F: FnMut(&mut P, &Point) -> ObserverControl,
{
    let mut stepper = PseudoArclength::new(problem, options.clone())?;
    let first = stepper.start(x0)?;
    let mut points = Vec::new();
    let control = observer(stepper.problem_mut(), &first);
    points.push(first);
    if control == ObserverControl::Stop {
        return Ok(Branch {
            points,
            stop: StopReason::ObserverStopped,
        });
    }
    let stop = loop {
        if points.len() >= options.max_points {
            break StopReason::MaxPoints;
        }
        match stepper.step() {
            Ok(point) => {
                let control = observer(stepper.problem_mut(), &point);
                let (at_end, closes) = (point.at_end, point.closes);
                points.push(point);
                if control == ObserverControl::Stop {
                    break StopReason::ObserverStopped;
                }
                if at_end {
                    break StopReason::ReachedEnd;
                }
                if closes {
                    break StopReason::Closed;
                }
            }
            Err(ContinuationError::StepTooSmall { at }) => break StopReason::StepTooSmall { at },
            Err(e) => return Err(e),
        }
    };
    Ok(Branch { points, stop })
}
