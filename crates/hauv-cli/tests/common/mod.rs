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

/// Sends `sig` (`-INT`, `-TERM`, `-KILL`) to a process.
#[allow(dead_code)] // used by the tests that interrupt the binary
pub fn kill(pid: u32, sig: &str) {
    Command::new("kill")
        .args([sig, &pid.to_string()])
        .status()
        .unwrap();
}
