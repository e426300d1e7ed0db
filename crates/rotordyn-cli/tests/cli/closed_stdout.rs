//! `rotordyn check | head -0`: a reader that goes away ends the run quietly (status 141, no
//! panic message), as `cat` would.

use crate::support::{bin, tempdir};
use std::process::Stdio;

#[test]
fn a_closed_standard_output_ends_the_run_without_a_panic() {
    let dir = tempdir();
    for args in [&["check"][..], &["modes", "--format", "json"][..]] {
        let mut child = bin()
            .args(args)
            .current_dir(dir.path())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // The reader goes before the command has computed anything to print.
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert_eq!(out.status.code(), Some(141), "{args:?}: {stderr}");
    }
}
