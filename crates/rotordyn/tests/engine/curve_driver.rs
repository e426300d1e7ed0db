//! The response-curve driver (`analysis::curve`) on a toy method with a known gap: a "curve"
//! of points every 1/8 on [0, 1] that has no solution strictly inside (3/8, 5/8). Both ways of
//! covering the range, the observer's stop, the point budget, and the choice of the points
//! whose stability is evaluated.

use rotordyn::analysis::curve::{
    cover, stability_points, Cover, CurveMethod, CurvePlan, CurveRun, Refine, SegmentSpec, Traced,
};
use rotordyn::analysis::observe::{Flow, Observer, Progress, Quiet};
use rotordyn::numerics::continuation::{ContinuationError, StopReason};

const STEP: f64 = 0.125;

fn solvable(x: f64) -> bool {
    !(0.375 < x && x < 0.625)
}

/// The toy method; it records what the driver asked of it.
#[derive(Default)]
struct Toy {
    starts_tried: Vec<f64>,
    specs: Vec<SegmentSpec>,
    ends_marked: Vec<f64>,
    stability_calls: usize,
}

impl CurveMethod for Toy {
    type Row = f64;
    type Start = f64;
    const STAGE: &'static str = "toy";

    fn bar(&self, row: &f64) -> f64 {
        *row
    }

    fn start(&mut self, bar: f64, _near: Option<&f64>) -> Option<f64> {
        self.starts_tried.push(bar);
        solvable(bar).then_some(bar)
    }

    fn segment(
        &mut self,
        start: &f64,
        spec: &SegmentSpec,
        emit: &mut dyn FnMut(f64) -> Flow,
    ) -> Result<Traced, ContinuationError> {
        self.specs.push(spec.clone());
        let mut x = *start;
        let mut n = 0;
        let stop = loop {
            if n == spec.max_points {
                break StopReason::MaxPoints;
            }
            n += 1;
            if emit(x) == Flow::Stop {
                break StopReason::ObserverStopped;
            }
            let next = x + spec.direction as f64 * STEP;
            if !(0.0..=1.0).contains(&next) {
                break StopReason::ReachedEnd;
            }
            if !solvable(next) {
                break StopReason::StepTooSmall { at: x };
            }
            x = next;
        };
        Ok(Traced {
            stop,
            joined: None,
            folds_bar: Vec::new(),
        })
    }

    fn mark_segment_end(&mut self, last: &mut f64) {
        self.ends_marked.push(*last);
    }

    fn stability(&mut self, _run: &mut CurveRun<f64>, _obs: &mut dyn Observer<f64>) -> bool {
        self.stability_calls += 1;
        false
    }

    fn variable(&self) -> &'static str {
        "x"
    }

    fn no_start_reason(&self, tried: &str) -> String {
        format!("no start at {tried}")
    }
}

fn plan(cover: Cover, max_points: Option<usize>) -> CurvePlan {
    CurvePlan {
        from_bar: 0.0,
        to_bar: 1.0,
        max_points,
        cover,
        stability: true,
    }
}

#[test]
fn filling_gaps_comes_back_from_the_upper_end_and_reports_the_gap_with_the_starts_tried() {
    let mut toy = Toy::default();
    let fill = Cover::FillGaps { max_segments: 8 };
    let run = cover(&mut toy, &plan(fill, Some(100)), &mut Quiet).unwrap();
    assert_eq!(run.rows, [0.0, 0.125, 0.25, 0.375, 1.0, 0.875, 0.75, 0.625]);
    assert_eq!(run.segments.len(), 2);
    let (a, b) = (&run.segments[0], &run.segments[1]);
    assert_eq!(
        (a.start_bar, a.direction, a.span_bar),
        (0.0, 1, (0.0, 0.375))
    );
    assert_eq!(
        (b.start_bar, b.direction, b.span_bar),
        (1.0, -1, (0.625, 1.0))
    );
    assert_eq!((b.first_row, b.rows), (4, 4));
    assert_eq!(toy.specs[1].first_row, 4);
    // the interior gap was tried at its middle, quarter and three-quarter points, once each
    assert_eq!(toy.starts_tried, [0.0, 1.0, 0.5, 0.4375, 0.5625]);
    assert_eq!(run.failed_starts, [0.5, 0.4375, 0.5625]);
    let c = run.coverage(&toy);
    assert_eq!(c.covered, [(0.0, 0.375), (0.625, 1.0)]);
    assert_eq!(c.gaps.len(), 1);
    assert_eq!((c.gaps[0].from_bar, c.gaps[0].to_bar), (0.375, 0.625));
    assert_eq!(c.gaps[0].reason, "no start at 0.5000, 0.4375, 0.5625");
    assert!((c.fraction() - 0.75).abs() < 1e-12);
    assert_eq!(toy.stability_calls, 1);
    assert!(toy.ends_marked.is_empty());
}

#[test]
fn marching_restarts_past_the_gap_and_reports_the_skipped_intervals() {
    let mut toy = Toy::default();
    let march = Cover::March { skip_bar: STEP };
    let run = cover(&mut toy, &plan(march, None), &mut Quiet).unwrap();
    assert_eq!(run.rows, [0.0, 0.125, 0.25, 0.375, 0.625, 0.75, 0.875, 1.0]);
    assert_eq!(run.segments.len(), 2);
    assert_eq!(run.segments[1].index, 1);
    assert_eq!(run.segments[1].start_bar, 0.625);
    assert_eq!(toy.specs[1].max_points, usize::MAX);
    // 0.375 → 0.5 skipped after the segment end, 0.5 → 0.625 after the failed start
    assert_eq!(run.skipped, [(0.375, 0.5), (0.5, 0.625)]);
    assert_eq!(run.failed_starts, [0.5]);
    assert_eq!(toy.ends_marked, [0.375]);
    let c = run.coverage(&toy);
    assert_eq!(c.gaps.len(), 1);
    assert_eq!(c.gaps[0].reason, "no start at 0.5000");
}

#[test]
fn a_stop_from_the_observer_ends_the_run_after_that_point_and_the_budget_is_shared() {
    let mut toy = Toy::default();
    let mut seen = Vec::new();
    let mut obs = |x: &f64, p: Progress<'_>| {
        assert_eq!(p.stage, "toy");
        seen.push((*x, p.done));
        if seen.len() == 3 {
            Flow::Stop
        } else {
            Flow::Continue
        }
    };
    let fill = Cover::FillGaps { max_segments: 8 };
    let run = cover(&mut toy, &plan(fill, Some(100)), &mut obs).unwrap();
    assert_eq!(seen, [(0.0, 1), (0.125, 2), (0.25, 3)]);
    assert_eq!(run.rows.len(), 3);
    assert!(run.stopped && run.segments[0].stopped);
    assert_eq!(run.segments.len(), 1);
    assert_eq!(run.coverage(&toy).gaps[0].reason, "the run was stopped");
    // the stability of the points found is still evaluated
    assert_eq!(toy.stability_calls, 1);

    let mut toy = Toy::default();
    let run = cover(&mut toy, &plan(fill, Some(6)), &mut Quiet).unwrap();
    assert_eq!(run.rows, [0.0, 0.125, 0.25, 0.375, 1.0, 0.875]);
    assert_eq!(toy.specs[1].max_points, 2);
    assert!(run.budget_hit);
    let c = run.coverage(&toy);
    assert_eq!(c.gaps[0].reason, "the point limit (6) was reached");

    let mut toy = Toy::default();
    let one = Cover::FillGaps { max_segments: 1 };
    let run = cover(&mut toy, &plan(one, Some(100)), &mut Quiet).unwrap();
    assert_eq!(run.segments.len(), 1);
    assert_eq!(
        run.coverage(&toy).gaps[0].reason,
        "the branch limit (1) was reached"
    );
}

/// A verdict that changes between points 9 and 10 of 20.
fn verdicts(refine: Refine) -> Vec<usize> {
    let mut asked = Vec::new();
    let (results, evaluated, stopped) = stability_points(
        20,
        6,
        |_| false,
        refine,
        |a: Option<&bool>, b: Option<&bool>| a != b,
        |batch: &[usize]| {
            asked.extend_from_slice(batch);
            (batch.iter().map(|&i| (i, Some(i < 10))).collect(), false)
        },
    );
    assert!(!stopped);
    let done: Vec<usize> = (0..20).filter(|&i| evaluated[i]).collect();
    assert_eq!(
        done.iter().filter(|&&i| results[i].is_some()).count(),
        done.len()
    );
    let mut sorted = asked.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(
        sorted.len(),
        asked.len(),
        "a point evaluated twice: {asked:?}"
    );
    assert_eq!(sorted, done);
    // the change lies between two neighbouring evaluated points
    assert!(done.contains(&9) && done.contains(&10), "{done:?}");
    done
}

#[test]
fn stability_points_locate_a_change_between_neighbours_by_filling_or_bisecting() {
    assert_eq!(verdicts(Refine::Bisect), [0, 6, 9, 10, 12, 18, 19]);
    assert_eq!(verdicts(Refine::Fill), [0, 6, 7, 8, 9, 10, 11, 12, 18, 19]);
    // a marked point brings its neighbours; a stop asks for no further batch
    let mut batches = 0;
    let (_, evaluated, stopped) = stability_points(
        20,
        100,
        |i| i == 5,
        Refine::Bisect,
        |a: Option<&bool>, b: Option<&bool>| a != b,
        |batch: &[usize]| {
            batches += 1;
            (batch.iter().map(|&i| (i, Some(i < 10))).collect(), true)
        },
    );
    let done: Vec<usize> = (0..20).filter(|&i| evaluated[i]).collect();
    assert_eq!(done, [0, 4, 5, 6, 19]);
    assert!(stopped);
    assert_eq!(batches, 1);
}
