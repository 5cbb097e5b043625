//! Shared helpers of the CLI tests.

use std::process::Command;

/// Runs the `hauv` binary: (exit code, stdout, stderr).
pub fn hauv(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_hauv"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}
