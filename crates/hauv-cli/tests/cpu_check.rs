//! The CLI on a CPU older than its build assumes: a clear error and exit 2, not SIGILL. The
//! CPUs are emulated by qemu's user mode (`qemu-x86_64 -cpu MODEL`), which executes the
//! binary's x86 code one instruction at a time and refuses those the model lacks as the CPU
//! would: Nehalem (2008: SSE4.2, no AVX) and Haswell (2013: the first with all of x86-64-v3).

use std::path::PathBuf;
use std::process::Command;

/// qemu's x86-64 user-mode emulator: `$HAUV_QEMU`, else `qemu-x86_64` on the PATH.
fn qemu() -> PathBuf {
    if let Some(p) = std::env::var_os("HAUV_QEMU") {
        return PathBuf::from(p);
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    for dir in std::env::split_paths(&path) {
        let cand = dir.join("qemu-x86_64");
        if cand.is_file() {
            return cand;
        }
    }
    panic!(
        "no qemu-x86_64: install Debian's qemu-user (`apt-get install qemu-user`, as .ci/run \
         does) or set HAUV_QEMU; the CLI's CPU check cannot be tried without an older CPU"
    );
}

/// `hauv --version` on an emulated `cpu`: (exit code, stdout, stderr).
fn version_on(cpu: &str) -> (Option<i32>, String, String) {
    let out = Command::new(qemu())
        .args(["-cpu", cpu, env!("CARGO_BIN_EXE_hauv"), "--version"])
        .output()
        .expect("qemu-x86_64 runs");
    let err = String::from_utf8_lossy(&out.stderr)
        .lines()
        // qemu's own notes on CPUID bits it does not emulate
        .filter(|l| !l.starts_with("qemu-x86_64: warning"))
        .collect::<Vec<_>>()
        .join("\n");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        err,
    )
}

#[test]
#[cfg(target_arch = "x86_64")]
fn an_older_cpu_gets_an_error_that_says_what_it_lacks() {
    let built = hauv_model::cpu::compiled_features();
    let (code, out, err) = version_on("Nehalem");
    if built.contains(&"avx") {
        // the workspace's own build (x86-64-v3): refused before the first AVX instruction
        assert_eq!(code, Some(2), "stdout {out:?}, stderr {err:?}");
        assert!(out.is_empty(), "{out}");
        assert!(
            err.starts_with("hauv: error: this build assumes CPU features"),
            "{err}"
        );
        for f in ["avx", "avx2", "fma", "bmi2"] {
            assert!(built.contains(&f) && err.contains(f), "{f} in {err}");
        }
        assert!(!err.contains("sse4.2"), "Nehalem has SSE4.2: {err}");
        assert!(err.contains("RUSTFLAGS=\"-C target-cpu=x86-64\""), "{err}");
    } else {
        // a build for an older baseline (RUSTFLAGS="-C target-cpu=x86-64") runs there
        assert_eq!(code, Some(0), "stderr {err:?}");
        assert!(out.starts_with("hauv "), "{out}");
    }
}

#[test]
#[cfg(target_arch = "x86_64")]
fn a_cpu_with_what_the_build_assumes_runs_it() {
    let built = hauv_model::cpu::compiled_features();
    if built.iter().any(|f| f.starts_with("avx512")) {
        // a build for this machine's AVX-512 (target-cpu=native): Haswell is no test of it
        return;
    }
    let (code, out, err) = version_on("Haswell");
    assert_eq!(code, Some(0), "stderr {err:?}");
    assert_eq!(out.trim(), format!("hauv {}", env!("CARGO_PKG_VERSION")));
}
