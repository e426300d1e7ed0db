//! Progress on standard error: the bar of the runs that count points (a sweep, a study) and the
//! spinner of those that cannot count ahead.

use indicatif::{ProgressBar, ProgressStyle};
use std::time::Instant;

/// A bar `what [====>   ] n/len points, elapsed, eta, message`; hidden when `hidden` (`--quiet`,
/// or off a terminal where a line per point is printed instead).
pub fn points_bar(what: &str, len: usize, hidden: bool) -> ProgressBar {
    let bar = if hidden {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(len as u64)
    };
    bar.set_style(
        ProgressStyle::with_template(&format!(
            "{{spinner}} {what} [{{bar:30}}] {{pos}}/{{len}} points, {{elapsed}} elapsed, eta {{eta}} {{msg}}"
        ))
        .expect("valid template")
        .progress_chars("=> "),
    );
    bar
}

/// The display of a run that cannot count ahead (a continuation, the resonance study's
/// recomputed states): a spinner with the latest message on a terminal, the message as a line
/// every few seconds off one, nothing when quiet.
pub struct Spinner {
    bar: ProgressBar,
    terminal: bool,
    quiet: bool,
    clock: Instant,
    last_line: Instant,
}

impl Spinner {
    /// Starts the display (and its clock).
    pub fn new(quiet: bool) -> Self {
        let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
        let bar = if quiet || !terminal {
            ProgressBar::hidden()
        } else {
            ProgressBar::new_spinner()
        };
        let clock = Instant::now();
        Spinner {
            bar,
            terminal,
            quiet,
            clock,
            last_line: clock,
        }
    }

    /// Shows `message`: on the spinner, or off a terminal as a line with the time so far when
    /// the last line is at least 3 s old.
    pub fn say(&mut self, message: String) {
        if self.terminal {
            self.bar.set_message(message);
            self.bar.tick();
        } else if !self.quiet && self.last_line.elapsed().as_secs_f64() >= 3.0 {
            self.last_line = Instant::now();
            eprintln!("{message}, {:.0} s", self.elapsed_s());
        }
    }

    /// Seconds since [`Spinner::new`].
    pub fn elapsed_s(&self) -> f64 {
        self.clock.elapsed().as_secs_f64()
    }

    /// Clears the spinner.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
