//! A child process that ends with its parent: a study's point runs as a child `rotordyn` whose
//! standard input is a pipe from the study. The study never writes to it; the kernel closes it
//! when the study ends, however it ends (`kill -9` included), and the child, seeing end of
//! file, exits at once (status 130, its folder's manifest saying `complete: false`) instead of
//! computing on for nobody.

use std::io::Read;

/// The environment variable that asks a child to watch its standard input.
pub const ENV: &str = "ROTORDYN_EXIT_WITH_PARENT";

/// Starts the watch when the environment asks for it (once, at start-up).
pub fn install() {
    if std::env::var_os(ENV).is_none_or(|v| v != "1") {
        return;
    }
    std::thread::spawn(|| {
        let mut sink = [0u8; 64];
        let mut stdin = std::io::stdin();
        // end of file or an error: the parent is gone
        while matches!(stdin.read(&mut sink), Ok(n) if n > 0) {}
        rotordyn_io::output::exit_now(crate::interrupt::EXIT_INTERRUPTED as i32);
    });
}
