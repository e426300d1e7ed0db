//! A closed standard output or error (`rotordyn … | head`, `2>&-`): the run ends quietly
//! instead of panicking or writing its messages into a file.
//!
//! Rust ignores SIGPIPE, so a write to a pipe whose reader has gone fails with `EPIPE`, and
//! `println!`/`eprintln!` turn that failure into a panic with a backtrace hint. The hook
//! installed here recognises that panic and exits with the status a shell reports for a process
//! killed by SIGPIPE (141), as `cat` or `grep` would; every other panic goes to the previous
//! hook. A standard stream that is not open at all (`2>&-`) is pointed at `/dev/null` first
//! ([`fill_closed_streams`]), so that no file the run opens takes its number and receives the
//! messages meant for it.

/// Exit status when the reader of standard output has gone (128 + SIGPIPE).
pub const EXIT_BROKEN_PIPE: i32 = 141;

/// Installs the hook (once, at start-up, before anything is printed), after
/// [`fill_closed_streams`].
pub fn install() {
    fill_closed_streams();
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if is_closed_stream(message) {
            rotordyn_io::output::exit_now(EXIT_BROKEN_PIPE);
        }
        previous(info);
    }));
}

/// The panic message of `print!`/`eprint!` (and their `ln` forms) when standard output or
/// error is a closed pipe.
fn is_closed_stream(message: &str) -> bool {
    (message.starts_with("failed printing to stdout")
        || message.starts_with("failed printing to stderr"))
        && message.contains("Broken pipe")
}

/// Opens `/dev/null` onto standard input, output and error where they are closed: `open`
/// returns the lowest free descriptor, so each `/dev/null` opened while that is 0, 1 or 2
/// fills a closed stream (and is kept open for the life of the process).
#[cfg(unix)]
pub fn fill_closed_streams() {
    use std::os::fd::{AsRawFd, IntoRawFd};
    for _ in 0..3 {
        let Ok(null) = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open("/dev/null")
        else {
            return;
        };
        if null.as_raw_fd() > 2 {
            return;
        }
        let _kept = null.into_raw_fd();
    }
}

/// Nothing to do where streams are not numbered descriptors.
#[cfg(not(unix))]
pub fn fill_closed_streams() {}

#[cfg(test)]
mod tests {
    use super::is_closed_stream;

    #[test]
    fn only_the_broken_pipe_panic_of_print_is_recognised() {
        assert!(is_closed_stream(
            "failed printing to stdout: Broken pipe (os error 32)"
        ));
        assert!(is_closed_stream(
            "failed printing to stderr: Broken pipe (os error 32)"
        ));
        assert!(!is_closed_stream(
            "failed printing to stdout: No space left on device (os error 28)"
        ));
        assert!(!is_closed_stream("index out of bounds: Broken pipe"));
    }
}
