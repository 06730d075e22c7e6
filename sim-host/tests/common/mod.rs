//! What the binary's integration tests share: the binary, and the check of a one-line error.

#![allow(dead_code, reason = "each test file uses a part")]

use std::process::{Command, Output};

/// The `mazeswarm` binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mazeswarm"))
}

/// `out` failed with exit status 2 and one line on stderr, `mazeswarm: ...`, containing
/// `needle`, and did not panic.
pub fn one_line_error(out: &Output, needle: &str) {
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "stderr: {err}");
    assert!(err.starts_with("mazeswarm: "), "{err}");
    assert!(err.contains(needle), "{err:?} lacks {needle:?}");
    assert!(!err.contains("panicked"));
}
