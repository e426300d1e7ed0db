//! One driver for a response curve over a range of the swept variable, whatever balance method
//! solves its points: periodic harmonic balance ([`super::frc`]) or the invariant torus
//! ([`super::torus`]).
//!
//! The method ([`CurveMethod`]) knows how to find a solution at a value of the swept variable
//! ([`CurveMethod::start`]), how to continue one segment of the curve from it
//! ([`CurveMethod::segment`], with its own reasons to end a segment early), how to mark the end
//! of a segment, and how to fill in the stability of its points ([`CurveMethod::stability`]).
//! The driver ([`cover`]) owns the rest, as argmin's executor owns its loop: which parts of the
//! range are still uncovered, where the next segment starts after a gap or a failure
//! ([`Cover`]), the point budget, the observer calls (every point as it is found, at the
//! method's [`CurveMethod::STAGE`]; [`Flow::Stop`] ends the run after that point) and the
//! stability pass after the curve is traced. It returns the points with the segments that
//! traced them ([`CurveRun`]), from which [`CurveRun::coverage`] gives the covered intervals
//! and the gaps with their reasons.
//!
//! The swept variable is in units of ω₁ throughout (ω̄ or Ω̄, written `bar`).
//! [`stability_points`] is the shared choice of the points whose stability is evaluated.

use super::observe::{Flow, Observer, Progress};
use crate::numerics::continuation::{ContinuationError, StopReason};

/// A balance method whose solutions are continued over a range of the swept variable.
pub trait CurveMethod {
    /// A point of the curve as reported to the observer and kept in the result.
    type Row;
    /// A converged solution to start a segment from.
    type Start;
    /// The stage name of the observer's reports of the points as they are found.
    const STAGE: &'static str;

    /// The swept value of `row` (units of ω₁).
    fn bar(&self, row: &Self::Row) -> f64;

    /// A solution at the swept value `bar`; `near` is the last point traced so far, if any (a
    /// guess the method may fall back on). `None` when no solution could be found there.
    fn start(&mut self, bar: f64, near: Option<&Self::Row>) -> Option<Self::Start>;

    /// Continues one segment from `start` as `spec` says, giving every point to `emit` as it
    /// is found (in continuation order; [`Flow::Stop`] from `emit` must end the segment after
    /// that point). The method may end the segment early for reasons of its own (then
    /// [`Traced::stop`] is [`StopReason::ObserverStopped`]).
    ///
    /// # Errors
    ///
    /// The continuation could not start from `start` (no point was emitted).
    fn segment(
        &mut self,
        start: &Self::Start,
        spec: &SegmentSpec,
        emit: &mut dyn FnMut(Self::Row) -> Flow,
    ) -> Result<Traced, ContinuationError>;

    /// Marks `last`, the last point of a segment after which the curve restarts (by default
    /// nothing).
    fn mark_segment_end(&mut self, last: &mut Self::Row) {
        let _ = last;
    }

    /// Fills in the stability of the traced points; the observer may see points again (at a
    /// stage of the method's own) and stop the pass. Returns whether it was stopped.
    fn stability(
        &mut self,
        run: &mut CurveRun<Self::Row>,
        observer: &mut dyn Observer<Self::Row>,
    ) -> bool;

    /// The swept variable's symbol for gap reasons (`ω̄` or `Ω̄`).
    fn variable(&self) -> &'static str;

    /// Why no segment could start at the swept values `tried` (already formatted), in words,
    /// for a gap's reason.
    fn no_start_reason(&self, tried: &str) -> String;
}

/// How the driver covers the range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cover {
    /// Fill every uncovered part, up to `max_segments` segments: the first starts at the lower
    /// end going up; while part of the range is uncovered, the next starts at an uncovered end
    /// of the range going inwards, else inside an interior gap (at its middle, quarter,
    /// three-quarter point) in both directions. A start where no solution is found, or from
    /// which the continuation cannot start, is not tried again.
    FillGaps {
        /// Largest number of segments.
        max_segments: usize,
    },
    /// March upwards from the lower end: after a segment that ends before the upper end, or a
    /// start where no solution is found, restart `skip_bar` beyond the farthest value reached
    /// (the skipped interval is reported in [`CurveRun::skipped`]). A continuation that cannot
    /// start counts as a segment without points; if it is the very first, the run fails.
    March {
        /// The interval skipped before a restart (units of ω₁).
        skip_bar: f64,
    },
}

/// What the driver asks of one segment.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentSpec {
    /// The segment's number (0, 1, …).
    pub index: usize,
    /// Where it starts (units of ω₁).
    pub start_bar: f64,
    /// Initial direction in the swept variable (+1 up, −1 down).
    pub direction: i32,
    /// Most points it may have (the rest of the run's budget; `usize::MAX` without one).
    pub max_points: usize,
    /// The number its first point has among all points of the run.
    pub first_row: usize,
    /// Earlier segments started from the same solution (numbers), which it may run onto
    /// without that counting as joining them.
    pub siblings: std::ops::Range<usize>,
}

/// How a segment ended, as the method reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct Traced {
    /// The continuation's stop ([`StopReason::ObserverStopped`] also when the method ended it).
    pub stop: StopReason,
    /// The earlier segment (number) it ran onto, if it did.
    pub joined: Option<usize>,
    /// The swept values of the folds along it.
    pub folds_bar: Vec<f64>,
}

/// One segment of the curve, as traced by the driver.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Number (0, 1, …).
    pub index: usize,
    /// Where it started (units of ω₁).
    pub start_bar: f64,
    /// Initial direction (+1 up, −1 down).
    pub direction: i32,
    /// How it ended; `None` when the continuation could not start ([`Cover::March`] only).
    pub traced: Option<Traced>,
    /// The observer stopped the run during it.
    pub stopped: bool,
    /// Smallest and largest swept value of its points (`(start, start)` without points).
    pub span_bar: (f64, f64),
    /// Its points are `CurveRun::rows[first_row .. first_row + rows]`.
    pub first_row: usize,
    /// Number of points.
    pub rows: usize,
}

/// A traced curve: the points and the segments that traced them.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveRun<R> {
    /// The points, segment after segment, each in continuation order.
    pub rows: Vec<R>,
    /// The segments.
    pub segments: Vec<Segment>,
    /// The requested range (units of ω₁).
    pub requested: (f64, f64),
    /// Swept values where no segment could be started.
    pub failed_starts: Vec<f64>,
    /// Intervals skipped before a restart ([`Cover::March`]).
    pub skipped: Vec<(f64, f64)>,
    /// The observer stopped the run (during the tracing or the stability pass).
    pub stopped: bool,
    /// The point budget ran out.
    pub budget_hit: bool,
    /// The segment limit ([`Cover::FillGaps`]).
    pub max_segments: Option<usize>,
    /// The point budget (for the gap reason).
    pub max_points: Option<usize>,
}

/// Settings of the driver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePlan {
    /// Start of the range (units of ω₁).
    pub from_bar: f64,
    /// End of the range.
    pub to_bar: f64,
    /// Largest number of points over all segments (`None`: the method's per-segment limit
    /// only).
    pub max_points: Option<usize>,
    /// How the range is covered.
    pub cover: Cover,
    /// Run the method's stability pass after the tracing.
    pub stability: bool,
}

/// A part of the requested range that no segment covers.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Gap {
    /// Lower end (ω̄ or Ω̄).
    pub from_bar: f64,
    /// Upper end.
    pub to_bar: f64,
    /// Why it was not covered.
    pub reason: String,
}

/// What part of the requested range the segments cover.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Coverage {
    /// The requested range (ω̄ or Ω̄).
    pub requested: (f64, f64),
    /// The union of the segments' spans, merged and sorted.
    pub covered: Vec<(f64, f64)>,
    /// The uncovered parts with the reason.
    pub gaps: Vec<Gap>,
}

impl Coverage {
    /// Whether the whole requested range is covered.
    pub fn complete(&self) -> bool {
        self.gaps.is_empty()
    }

    /// Covered share of the requested range (0…1).
    pub fn fraction(&self) -> f64 {
        let w = self.requested.1 - self.requested.0;
        let c: f64 = self.covered.iter().map(|(a, b)| b - a).sum();
        (c / w).clamp(0.0, 1.0)
    }
}

/// Merged, sorted union of intervals.
fn union(mut spans: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    spans.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (a, b) in spans {
        match out.last_mut() {
            Some(last) if a <= last.1 => last.1 = last.1.max(b),
            _ => out.push((a, b)),
        }
    }
    out
}

/// The parts of `[lo, hi]` outside `covered` (sorted, merged), ignoring slivers below `tol`.
fn complement(lo: f64, hi: f64, covered: &[(f64, f64)], tol: f64) -> Vec<(f64, f64)> {
    let mut gaps = Vec::new();
    let mut at = lo;
    for &(a, b) in covered {
        if a > at + tol {
            gaps.push((at, a.min(hi)));
        }
        at = at.max(b);
    }
    if hi > at + tol {
        gaps.push((at, hi));
    }
    gaps
}

/// A candidate start: swept value and directions to trace from it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Candidate {
    bar: f64,
    directions: &'static [i32],
}

/// Candidate starts for a gap `(a, b)` of `[lo, hi]`, most promising first: the uncovered
/// end of the range (going inwards), then points inside the gap in both directions.
fn candidates(gap: (f64, f64), lo: f64, hi: f64, tol: f64) -> Vec<Candidate> {
    let (a, b) = gap;
    let mut c = Vec::new();
    if a <= lo + tol {
        c.push(Candidate {
            bar: lo,
            directions: &[1],
        });
    }
    if b >= hi - tol {
        c.push(Candidate {
            bar: hi,
            directions: &[-1],
        });
    }
    for f in [0.5, 0.25, 0.75] {
        c.push(Candidate {
            bar: a + f * (b - a),
            directions: &[1, -1],
        });
    }
    c
}

impl<R> CurveRun<R> {
    /// Tolerance on the swept variable below which an uncovered sliver is no gap.
    fn tol(&self) -> f64 {
        1e-9 * (self.requested.1 - self.requested.0)
    }

    /// The union of the segments' spans (segments without points excluded).
    pub fn covered(&self) -> Vec<(f64, f64)> {
        union(
            self.segments
                .iter()
                .filter(|s| s.rows > 0)
                .map(|s| s.span_bar)
                .collect(),
        )
    }

    /// The covered intervals and the gaps, each with its reason: the stop, the budget, the
    /// segment limit, the failed starts inside it (worded by `method`), a restart past it
    /// ([`Cover::March`]), or no segment reached it.
    pub fn coverage<M: CurveMethod<Row = R> + ?Sized>(&self, method: &M) -> Coverage {
        let (lo, hi) = self.requested;
        let tol = self.tol();
        let covered = self.covered();
        let gaps = complement(lo, hi, &covered, tol)
            .into_iter()
            .map(|(from_bar, to_bar)| {
                let tried: Vec<String> = self
                    .failed_starts
                    .iter()
                    .filter(|f| **f >= from_bar - tol && **f <= to_bar + tol)
                    .map(|f| format!("{f:.4}"))
                    .collect();
                let reason = if self.stopped {
                    "the run was stopped".to_string()
                } else if self.budget_hit {
                    let n = self.max_points.unwrap_or(0);
                    format!("the point limit ({n}) was reached")
                } else if let Some(n) = self.max_segments.filter(|n| self.segments.len() >= *n) {
                    format!("the branch limit ({n}) was reached")
                } else if !tried.is_empty() {
                    method.no_start_reason(&tried.join(", "))
                } else if self
                    .skipped
                    .iter()
                    .any(|(a, b)| *b > from_bar + tol && *a < to_bar - tol)
                {
                    "skipped when the curve restarted past the end of a segment".to_string()
                } else {
                    "no branch reached it".to_string()
                };
                Gap {
                    from_bar,
                    to_bar,
                    reason,
                }
            })
            .collect();
        Coverage {
            requested: self.requested,
            covered,
            gaps,
        }
    }
}

/// Traces one segment and records it; `Err` when the continuation could not start (nothing
/// recorded, no point kept).
fn run_segment<M: CurveMethod + ?Sized>(
    method: &mut M,
    run: &mut CurveRun<M::Row>,
    start: &M::Start,
    spec: SegmentSpec,
    observer: &mut dyn Observer<M::Row>,
) -> Result<(), ContinuationError> {
    let first_row = run.rows.len();
    let mut stopped = false;
    let traced = {
        let rows = &mut run.rows;
        let mut emit = |row: M::Row| {
            let progress = Progress {
                stage: M::STAGE,
                done: rows.len() + 1,
                total: None,
            };
            stopped |= observer.item(&row, progress) == Flow::Stop;
            rows.push(row);
            if stopped {
                Flow::Stop
            } else {
                Flow::Continue
            }
        };
        method.segment(start, &spec, &mut emit)
    };
    let traced = match traced {
        Ok(t) => t,
        Err(e) => {
            run.rows.truncate(first_row);
            return Err(e);
        }
    };
    let span_bar = run.rows[first_row..]
        .iter()
        .map(|r| method.bar(r))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, u), v| {
            (l.min(v), u.max(v))
        });
    if traced.stop == StopReason::MaxPoints && traced.joined.is_none() && !stopped {
        run.budget_hit |= run.max_points.is_some();
    }
    run.stopped |= stopped;
    run.segments.push(Segment {
        index: spec.index,
        start_bar: spec.start_bar,
        direction: spec.direction,
        traced: Some(traced),
        stopped,
        span_bar,
        first_row,
        rows: run.rows.len() - first_row,
    });
    Ok(())
}

/// Fills the range with segments ([`Cover::FillGaps`]).
fn fill_gaps<M: CurveMethod + ?Sized>(
    method: &mut M,
    run: &mut CurveRun<M::Row>,
    max_segments: usize,
    observer: &mut dyn Observer<M::Row>,
) {
    let (lo, hi) = run.requested;
    let tol = run.tol();
    let budget = run.max_points.unwrap_or(usize::MAX);
    'cover: loop {
        let gaps = complement(lo, hi, &run.covered(), tol);
        if gaps.is_empty() || run.segments.len() >= max_segments || run.budget_hit || run.stopped {
            break;
        }
        let Some(cand) = gaps
            .iter()
            .flat_map(|g| candidates(*g, lo, hi, tol))
            .find(|c| !run.failed_starts.iter().any(|f| (f - c.bar).abs() <= tol))
        else {
            break;
        };
        let Some(start) = method.start(cand.bar, None) else {
            run.failed_starts.push(cand.bar);
            continue;
        };
        let siblings_from = run.segments.len();
        for &direction in cand.directions {
            let remaining = budget.saturating_sub(run.rows.len());
            if remaining == 0 || run.segments.len() >= max_segments {
                run.budget_hit = remaining == 0;
                break 'cover;
            }
            let index = run.segments.len();
            let spec = SegmentSpec {
                index,
                start_bar: cand.bar,
                direction,
                max_points: remaining,
                first_row: run.rows.len(),
                siblings: siblings_from..index + 1,
            };
            if run_segment(method, run, &start, spec, observer).is_err() {
                run.failed_starts.push(cand.bar);
                continue 'cover;
            }
        }
    }
}

/// Marches up the range with restarts ([`Cover::March`]).
fn march<M: CurveMethod + ?Sized>(
    method: &mut M,
    run: &mut CurveRun<M::Row>,
    skip_bar: f64,
    observer: &mut dyn Observer<M::Row>,
) -> Result<(), ContinuationError> {
    let (lo, hi) = run.requested;
    let mut start_bar = lo;
    while start_bar < hi {
        let Some(start) = method.start(start_bar, run.rows.last()) else {
            let next = (start_bar + skip_bar).min(hi);
            run.failed_starts.push(start_bar);
            run.skipped.push((start_bar, next));
            start_bar = next;
            continue;
        };
        let index = run.segments.len();
        let spec = SegmentSpec {
            index,
            start_bar,
            direction: 1,
            max_points: run
                .max_points
                .map_or(usize::MAX, |m| m.saturating_sub(run.rows.len())),
            first_row: run.rows.len(),
            siblings: index..index + 1,
        };
        if let Err(e) = run_segment(method, run, &start, spec, observer) {
            if run.rows.is_empty() {
                return Err(e);
            }
            run.segments.push(Segment {
                index,
                start_bar,
                direction: 1,
                traced: None,
                stopped: false,
                span_bar: (start_bar, start_bar),
                first_row: run.rows.len(),
                rows: 0,
            });
        }
        let seg = run.segments.last().expect("recorded");
        if run.stopped {
            break;
        }
        let finished = seg
            .traced
            .as_ref()
            .is_some_and(|t| t.stop == StopReason::ReachedEnd)
            && run
                .rows
                .last()
                .is_some_and(|r| method.bar(r) >= hi * (1.0 - 1e-9));
        if finished {
            break;
        }
        let reached = run.rows[seg.first_row..]
            .iter()
            .map(|r| method.bar(r))
            .fold(start_bar, f64::max);
        if let Some(last) = run.rows.last_mut() {
            method.mark_segment_end(last);
        }
        let next = (reached + skip_bar).min(hi);
        run.skipped.push((reached, next));
        start_bar = next;
    }
    Ok(())
}

/// Covers `plan`'s range with segments traced by `method`, reporting every point to
/// `observer` as it is found (stage [`CurveMethod::STAGE`], `done` the points so far), then,
/// with `plan.stability`, runs the method's stability pass over the points found (also after
/// the observer stopped the tracing).
///
/// ```
/// use rotordyn::analysis::curve::{cover, Cover, CurveMethod, CurvePlan, CurveRun, SegmentSpec, Traced};
/// use rotordyn::analysis::observe::{Flow, Observer, Quiet};
/// use rotordyn::numerics::continuation::{ContinuationError, StopReason};
///
/// /// Points every 0.125 from the start up to 1, no solution in (0.4, 0.6).
/// struct Steps;
/// impl CurveMethod for Steps {
///     type Row = f64;
///     type Start = f64;
///     const STAGE: &'static str = "steps";
///     fn bar(&self, row: &f64) -> f64 { *row }
///     fn start(&mut self, bar: f64, _: Option<&f64>) -> Option<f64> {
///         (!(0.4 < bar && bar < 0.6)).then_some(bar)
///     }
///     fn segment(&mut self, start: &f64, _: &SegmentSpec, emit: &mut dyn FnMut(f64) -> Flow)
///         -> Result<Traced, ContinuationError> {
///         let mut x = *start;
///         while x <= 1.0 + 1e-12 && !(0.4 < x && x < 0.6) {
///             if emit(x) == Flow::Stop { break; }
///             x += 0.125;
///         }
///         let stop = if x > 1.0 { StopReason::ReachedEnd } else { StopReason::StepTooSmall { at: x - 0.125 } };
///         Ok(Traced { stop, joined: None, folds_bar: vec![] })
///     }
///     fn stability(&mut self, _: &mut CurveRun<f64>, _: &mut dyn Observer<f64>) -> bool { false }
///     fn variable(&self) -> &'static str { "x" }
///     fn no_start_reason(&self, tried: &str) -> String { format!("no start at {tried}") }
/// }
///
/// let plan = CurvePlan { from_bar: 0.0, to_bar: 1.0, max_points: None,
///                        cover: Cover::March { skip_bar: 0.25 }, stability: false };
/// let run = cover(&mut Steps, &plan, &mut Quiet).unwrap();
/// assert_eq!(run.segments.len(), 2);
/// let gaps = run.coverage(&Steps).gaps;
/// assert_eq!((gaps.len(), gaps[0].from_bar, gaps[0].to_bar), (1, 0.375, 0.625));
/// ```
///
/// # Errors
///
/// [`Cover::March`] only: the continuation could not start from the first solution found.
pub fn cover<M: CurveMethod + ?Sized>(
    method: &mut M,
    plan: &CurvePlan,
    observer: &mut dyn Observer<M::Row>,
) -> Result<CurveRun<M::Row>, ContinuationError> {
    let mut run = CurveRun {
        rows: Vec::new(),
        segments: Vec::new(),
        requested: (plan.from_bar, plan.to_bar),
        failed_starts: Vec::new(),
        skipped: Vec::new(),
        stopped: false,
        budget_hit: false,
        max_segments: match plan.cover {
            Cover::FillGaps { max_segments } => Some(max_segments),
            Cover::March { .. } => None,
        },
        max_points: plan.max_points,
    };
    match plan.cover {
        Cover::FillGaps { max_segments } => fill_gaps(method, &mut run, max_segments, observer),
        Cover::March { skip_bar } => march(method, &mut run, skip_bar, observer)?,
    }
    if plan.stability && !run.rows.is_empty() {
        let stopped = method.stability(&mut run, observer);
        run.stopped |= stopped;
    }
    Ok(run)
}

/// How the points between two evaluated points whose verdicts differ are evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refine {
    /// Every point between them, in one pass over the evaluated points (each interval once).
    Fill,
    /// Their middle point, repeatedly, until every change lies between neighbours.
    Bisect,
}

/// Which points get their stability evaluated, and the evaluations: every `stride`-th point of
/// `0..n`, the last, each `marked` point with its two neighbours; then, wherever two
/// consecutive evaluated points `differ`, the points between them as `refine` says.
/// `evaluate` computes a batch of points (any order) and says whether it was stopped (then no
/// further batch is asked). Returns each point's result (`None`: not evaluated, or the
/// evaluation failed), whether it was evaluated, and whether `evaluate` stopped.
///
/// With [`Refine::Fill`] the evaluated points compared are those with a result (a failed
/// evaluation is skipped, except at point 0); with [`Refine::Bisect`] all evaluated points.
pub fn stability_points<S>(
    n: usize,
    stride: usize,
    marked: impl Fn(usize) -> bool,
    refine: Refine,
    differ: impl Fn(Option<&S>, Option<&S>) -> bool,
    mut evaluate: impl FnMut(&[usize]) -> (Vec<(usize, Option<S>)>, bool),
) -> (Vec<Option<S>>, Vec<bool>, bool) {
    let mut results: Vec<Option<S>> = (0..n).map(|_| None).collect();
    let mut evaluated = vec![false; n];
    if n == 0 {
        return (results, evaluated, false);
    }
    let mut batch: Vec<usize> = (0..n).step_by(stride.max(1)).collect();
    batch.push(n - 1);
    for i in (0..n).filter(|&i| marked(i)) {
        batch.extend(i.saturating_sub(1)..(i + 2).min(n));
    }
    batch.sort_unstable();
    batch.dedup();
    let mut stopped = false;
    let mut store = |batch: &[usize], results: &mut Vec<Option<S>>, evaluated: &mut Vec<bool>| {
        let todo: Vec<usize> = batch.iter().copied().filter(|&i| !evaluated[i]).collect();
        let (found, stop) = evaluate(&todo);
        for (i, r) in found {
            evaluated[i] = true;
            results[i] = r;
        }
        stop
    };
    stopped |= store(&batch, &mut results, &mut evaluated);
    match refine {
        Refine::Fill => {
            let mut i = 0;
            while i < n && !stopped {
                let Some(j) = (i + 1..n).find(|&j| results[j].is_some()) else {
                    break;
                };
                if j > i + 1 && differ(results[i].as_ref(), results[j].as_ref()) {
                    let inner: Vec<usize> = (i + 1..j).collect();
                    stopped |= store(&inner, &mut results, &mut evaluated);
                }
                i = j;
            }
        }
        Refine::Bisect => loop {
            let done: Vec<usize> = (0..n).filter(|&i| evaluated[i]).collect();
            let mids: Vec<usize> = done
                .windows(2)
                .filter(|w| {
                    w[1] > w[0] + 1 && differ(results[w[0]].as_ref(), results[w[1]].as_ref())
                })
                .map(|w| (w[0] + w[1]) / 2)
                .collect();
            if mids.is_empty() || stopped {
                break;
            }
            stopped |= store(&mids, &mut results, &mut evaluated);
        },
    }
    (results, evaluated, stopped)
}
