//! One observer shape for every long loop of the studies (sweeps, continuation, Campbell
//! diagrams, parameter studies): the loop reports each finished item with its progress, and the
//! observer answers whether to go on.
//!
//! The observer is where a caller shows progress, writes results as they come (checkpoints for
//! `--resume`, partial files), and stops a run (Ctrl-C, a time budget). A loop checks the answer
//! after every item and returns what it has finished when told to stop; a stopped loop is not an
//! error, and its result says it stopped (see each study's result type).
//!
//! Any `FnMut(&T, Progress) -> Flow` closure is an observer; [`Quiet`] watches nothing.
//!
//! ```
//! use rotordyn::analysis::observe::{Flow, Observer, Progress};
//!
//! // stop after three items
//! let mut seen = 0;
//! let mut obs = |_: &f64, p: Progress| {
//!     seen += 1;
//!     if p.done >= 3 { Flow::Stop } else { Flow::Continue }
//! };
//! let mut out = Vec::new();
//! for (i, x) in [1.0, 2.0, 3.0, 4.0].iter().enumerate() {
//!     out.push(*x);
//!     if obs.item(x, Progress { stage: "demo", done: i + 1, total: Some(4) }) == Flow::Stop {
//!         break;
//!     }
//! }
//! assert_eq!(out.len(), 3);
//! ```

use std::sync::atomic::{AtomicBool, Ordering};

/// The observer's answer after an item.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Flow {
    /// Go on with the next item.
    #[default]
    Continue,
    /// Return what is finished.
    Stop,
}

/// How far a loop is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress<'a> {
    /// What the loop is doing, for a progress line ("sweep up", "frc branch 2", …).
    pub stage: &'a str,
    /// Items finished in this stage, the reported one included.
    pub done: usize,
    /// Items the stage will have when it runs to its end, where known in advance (a sweep's
    /// grid; not a continuation, whose points are found as it goes).
    pub total: Option<usize>,
}

/// Watches a loop whose items are `T`.
pub trait Observer<T: ?Sized> {
    /// Called after each finished item; [`Flow::Stop`] ends the loop after it.
    fn item(&mut self, item: &T, progress: Progress<'_>) -> Flow;
}

impl<T: ?Sized, F: FnMut(&T, Progress<'_>) -> Flow> Observer<T> for F {
    fn item(&mut self, item: &T, progress: Progress<'_>) -> Flow {
        self(item, progress)
    }
}

/// An observer that watches nothing and never stops the loop.
#[derive(Debug, Clone, Copy, Default)]
pub struct Quiet;

impl<T: ?Sized> Observer<T> for Quiet {
    fn item(&mut self, _: &T, _: Progress<'_>) -> Flow {
        Flow::Continue
    }
}

/// A long item's sign of life: called between the steps of one item (the accepted steps of an
/// integration), it answers whether to go on; [`Flow::Stop`] abandons the item in progress.
/// Where an observer sees items seconds apart, a pulse lets a caller stop within a step (a
/// Ctrl-C during an orbit's record). Any `FnMut() -> Flow` closure is one; [`Quiet`] never
/// stops. A pulse must not change the numbers: it only watches.
pub trait Pulse {
    /// Called between steps; [`Flow::Stop`] abandons the item.
    fn beat(&mut self) -> Flow;
}

impl<F: FnMut() -> Flow> Pulse for F {
    fn beat(&mut self) -> Flow {
        self()
    }
}

impl Pulse for Quiet {
    fn beat(&mut self) -> Flow {
        Flow::Continue
    }
}

/// An observer that stops when a flag is raised (a signal handler's), passing items on to
/// `inner` first.
pub struct StopOn<'f, O> {
    /// The flag: the loop stops after the item during which it was raised.
    pub flag: &'f AtomicBool,
    /// The observer that sees every item.
    pub inner: O,
}

impl<T: ?Sized, O: Observer<T>> Observer<T> for StopOn<'_, O> {
    fn item(&mut self, item: &T, progress: Progress<'_>) -> Flow {
        let inner = self.inner.item(item, progress);
        if inner == Flow::Stop || self.flag.load(Ordering::Relaxed) {
            Flow::Stop
        } else {
            Flow::Continue
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(items: &[u32], obs: &mut impl Observer<u32>) -> usize {
        let mut n = 0;
        for (i, x) in items.iter().enumerate() {
            n += 1;
            let p = Progress {
                stage: "t",
                done: i + 1,
                total: Some(items.len()),
            };
            if obs.item(x, p) == Flow::Stop {
                break;
            }
        }
        n
    }

    #[test]
    fn quiet_runs_to_the_end_and_a_raised_flag_stops_after_the_item() {
        assert_eq!(run(&[1, 2, 3], &mut Quiet), 3);
        let flag = AtomicBool::new(false);
        let mut seen = Vec::new();
        let mut obs = StopOn {
            flag: &flag,
            inner: |x: &u32, _: Progress| {
                seen.push(*x);
                if *x == 2 {
                    flag.store(true, Ordering::Relaxed);
                }
                Flow::Continue
            },
        };
        assert_eq!(run(&[1, 2, 3, 4], &mut obs), 2);
        assert_eq!(seen, vec![1, 2]);
    }
}
