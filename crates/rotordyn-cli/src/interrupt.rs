//! SIGINT / SIGTERM: an orderly stop where a command can stop between steps, an immediate exit
//! (status 130) elsewhere.
//!
//! A command that can stop (a sweep, between points) calls [`stoppable`] and polls [`flag`];
//! the first signal then sets the flag, and the command keeps what it finished, writes its files
//! marked incomplete and exits with 130. A second signal, or a signal while nothing stoppable
//! runs, exits at once with 130 (the folder's manifest then says `complete: false`).

use std::sync::atomic::{AtomicBool, Ordering};

static STOP: AtomicBool = AtomicBool::new(false);
static STOPPABLE: AtomicBool = AtomicBool::new(false);

/// Exit status of an interrupted run (128 + SIGINT).
pub const EXIT_INTERRUPTED: u8 = 130;

/// Installs the handler (once, at start-up). A failure to install it leaves the default
/// behaviour (the signal kills the process), which is reported but not fatal.
pub fn install() {
    let result = ctrlc::set_handler(|| {
        if STOPPABLE.load(Ordering::SeqCst) && !STOP.swap(true, Ordering::SeqCst) {
            eprintln!("\ninterrupted: finishing the points in progress (again to quit at once)");
        } else {
            rotordyn_io::output::exit_now(EXIT_INTERRUPTED as i32);
        }
    });
    if let Err(e) = result {
        eprintln!("warning: cannot install the interrupt handler: {e}");
    }
}

/// From now on the first signal asks for an orderly stop instead of exiting.
pub fn stoppable() {
    STOPPABLE.store(true, Ordering::SeqCst);
}

/// The stop flag, set by the first signal while [`stoppable`].
pub fn flag() -> &'static AtomicBool {
    &STOP
}

/// The error of a run stopped by a signal: exit status 130.
#[derive(Debug)]
pub struct Interrupted(pub String);

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Interrupted {}
