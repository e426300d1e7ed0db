//! `rotordyn check | head -0`: a reader that goes away ends the run quietly (status 141, no
//! panic message), as `cat` would.
//!
//! A test binary of its own, and the pipe's read end closed before the command starts: while
//! any process holds a read end (another test's fork between `fork` and `exec` copies every
//! descriptor), the command's write would succeed into the pipe's buffer and the run would end
//! with 0. Here no reader exists when the command writes, whatever else the machine does.

use std::process::{Command, Stdio};

#[test]
fn a_closed_standard_output_ends_the_run_without_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    for args in [&["check"][..], &["modes", "--format", "json"][..]] {
        let (reader, writer) = std::io::pipe().unwrap();
        // the reader goes before the command has started, let alone printed anything
        drop(reader);
        let out = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
            .args(args)
            .current_dir(dir.path())
            .stdout(Stdio::from(writer))
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert_eq!(out.status.code(), Some(141), "{args:?}: {stderr}");
    }
}
