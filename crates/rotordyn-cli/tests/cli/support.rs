//! What the command-line tests share: the binary Cargo built for them, running it in a
//! temporary folder, and reading what it printed or wrote.

use serde_json::Value;
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The `rotordyn` binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_rotordyn");

/// A fresh temporary folder, removed with its contents when dropped.
pub fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

/// A command for the binary, to be given arguments, a folder and streams.
pub fn bin() -> Command {
    Command::new(BIN)
}

/// Runs `rotordyn args` in `dir` to the end, both streams captured.
pub fn rotordyn(args: &[&str], dir: &Path) -> Output {
    bin()
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run rotordyn")
}

/// Runs `rotordyn args` in `dir` and returns its standard output; fails the test, with the
/// standard error, unless it exits 0.
pub fn ok(args: &[&str], dir: &Path) -> String {
    let out = rotordyn(args, dir);
    assert!(
        out.status.success(),
        "rotordyn {args:?} failed: {}",
        stderr(&out)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// [`ok`], its standard output read as JSON.
pub fn ok_json(args: &[&str], dir: &Path) -> Value {
    serde_json::from_str(&ok(args, dir)).expect("valid JSON")
}

/// Runs `rotordyn args` in `dir`, asserting that it fails: its exit code (−1 for a signal) and
/// standard error.
pub fn fails(args: &[&str], dir: &Path) -> (i32, String) {
    let out = rotordyn(args, dir);
    assert!(!out.status.success(), "rotordyn {args:?} succeeded");
    (out.status.code().unwrap_or(-1), stderr(&out))
}

/// Asserts a user error: exit code 2, `key` named on standard error, no panic and no
/// backtrace (it runs with `RUST_BACKTRACE=1`, so a panic would print one).
pub fn user_error(args: &[&str], dir: &Path, key: &str) {
    let out = bin()
        .args(args)
        .current_dir(dir)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("run rotordyn");
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "rotordyn {args:?}: {err}");
    assert!(
        err.contains(key),
        "rotordyn {args:?}: stderr does not name `{key}`: {err}"
    );
    assert!(
        !err.contains("panicked") && !err.contains("stack backtrace"),
        "rotordyn {args:?} panicked: {err}"
    );
}

/// The standard error of a finished run, as text.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Starts `rotordyn args` in `dir` in the background: standard output discarded, standard
/// error as `err` says.
pub fn spawn(args: &[&str], dir: &Path, err: Stdio) -> Child {
    bin()
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(err)
        .spawn()
        .expect("run rotordyn")
}

/// The JSON file at `path`.
pub fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The number of lines of the file at `path`, 0 while it does not exist.
pub fn lines(path: &Path) -> usize {
    std::fs::read_to_string(path)
        .map(|s| s.lines().count())
        .unwrap_or(0)
}

/// Waits, polling every 10 ms, until `cond` holds; fails the test with `what` after 120 s.
pub fn wait_until(what: &str, mut cond: impl FnMut() -> bool) {
    let start = Instant::now();
    while !cond() {
        assert!(start.elapsed() < Duration::from_secs(120), "{what}");
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// The names in the folder `dir`, sorted.
pub fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    v.sort();
    v
}
