//! The CLI on a CPU older than its build assumes: a clear error and exit 2, not SIGILL. The
//! CPUs are emulated by qemu's user mode (`qemu-x86_64 -cpu MODEL`), which executes the
//! binary's x86 code one instruction at a time and refuses those the model lacks as the CPU
//! would: Nehalem (2008: SSE4.2, no AVX), Ivy Bridge (2012: AVX without AVX2) and Haswell
//! (2013: the first with all of x86-64-v3).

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

/// x86-64-v3 as the x86-64 psABI defines it (with v2 under it, and XSAVE, which rustc's
/// `x86-64-v3` enables too).
const V3: [&str; 14] = [
    "sse3", "ssse3", "sse4.1", "sse4.2", "popcnt", "avx", "avx2", "bmi1", "bmi2", "f16c", "fma",
    "lzcnt", "movbe", "xsave",
];

/// What the build assumes that a CPU with `has` lacks, as the error lists it.
fn lacking(has: &[&str]) -> String {
    let built = hauv_model::cpu::compiled_features();
    let v: Vec<&str> = built.into_iter().filter(|f| !has.contains(f)).collect();
    v.join(", ")
}

/// `cpu` refuses the build with exit 2 and the list of what it lacks, given what it `has`.
fn refused_on(cpu: &str, has: &[&str]) {
    let (code, out, err) = version_on(cpu);
    assert_eq!(code, Some(2), "{cpu}: stdout {out:?}, stderr {err:?}");
    assert!(out.is_empty(), "{out}");
    let expected = format!(
        "hauv: error: this build assumes CPU features this CPU lacks: {}; ",
        lacking(has)
    );
    assert!(
        err.starts_with(&expected),
        "{cpu}: {err}\nexpected {expected}"
    );
    assert!(err.contains("RUSTFLAGS=\"-C target-cpu=x86-64\""), "{err}");
}

#[test]
#[cfg(target_arch = "x86_64")]
fn an_older_cpu_gets_an_error_that_says_what_it_lacks() {
    let built = hauv_model::cpu::compiled_features();
    // Nehalem (2008): x86-64-v2; Ivy Bridge (2012): and AVX, F16C, XSAVE
    let nehalem = ["sse3", "ssse3", "sse4.1", "sse4.2", "popcnt"];
    let ivy = [&nehalem[..], &["avx", "f16c", "xsave"]].concat();
    if built.contains(&"avx2") {
        // the workspace's own build (x86-64-v3) assumes all of v3, and is refused before its
        // first AVX instruction by a CPU that lacks nine of it, or six
        for f in V3 {
            assert!(built.contains(&f), "{f} in {built:?}");
        }
        refused_on("Nehalem", &nehalem);
        assert_eq!(
            lacking(&nehalem),
            "avx, avx2, bmi1, bmi2, f16c, fma, lzcnt, movbe, xsave"
        );
        refused_on("IvyBridge", &ivy);
        assert_eq!(lacking(&ivy), "avx2, bmi1, bmi2, fma, lzcnt, movbe");
    } else {
        // a build for an older baseline (RUSTFLAGS="-C target-cpu=x86-64") runs there
        let (code, out, err) = version_on("Nehalem");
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
