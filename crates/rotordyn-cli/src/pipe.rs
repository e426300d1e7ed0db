//! A closed standard output (`rotordyn … | head`): the run ends quietly instead of panicking.
//!
//! Rust ignores SIGPIPE, so a write to a pipe whose reader has gone fails with `EPIPE`, and
//! `println!` turns that failure into a panic with a backtrace hint. The hook installed here
//! recognises that one panic and exits with the status a shell reports for a process killed
//! by SIGPIPE (141), as `cat` or `grep` would; every other panic goes to the previous hook.

/// Exit status when the reader of standard output has gone (128 + SIGPIPE).
pub const EXIT_BROKEN_PIPE: i32 = 141;

/// Installs the hook (once, at start-up, before anything is printed).
pub fn install() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if is_closed_stdout(message) {
            crate::output::exit_now(EXIT_BROKEN_PIPE);
        }
        previous(info);
    }));
}

/// The panic message of `print!`/`println!` when standard output is a closed pipe.
fn is_closed_stdout(message: &str) -> bool {
    message.starts_with("failed printing to stdout") && message.contains("Broken pipe")
}

#[cfg(test)]
mod tests {
    use super::is_closed_stdout;

    #[test]
    fn only_the_broken_pipe_panic_of_print_is_recognised() {
        assert!(is_closed_stdout(
            "failed printing to stdout: Broken pipe (os error 32)"
        ));
        assert!(!is_closed_stdout(
            "failed printing to stdout: No space left on device (os error 28)"
        ));
        assert!(!is_closed_stdout("index out of bounds: Broken pipe"));
    }
}
