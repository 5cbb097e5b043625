//! The instruction-set features this build was compiled for, against the CPU it runs on.
//!
//! The workspace builds for `x86-64-v3` on x86-64 (`.cargo/config.toml`: AVX2, FMA, BMI1/2,
//! F16C, LZCNT, MOVBE — every x86-64 CPU since 2013–2015, the baseline of RHEL 10): the same
//! IEEE operations in the same order, so every result is bit for bit the baseline build's, in
//! fewer instructions. A binary so built stops with SIGILL on an older CPU (one copied to an
//! older node of a cluster, say); the `hauv` CLI calls [`exit_unless_cpu_supports_build`] first
//! and stops with a message that says what the CPU lacks and how to build for it instead.

/// [`CHECKED_FEATURES`] and [`compiled`] from one list, so that they cannot disagree
/// (`cfg!` takes a literal, not a constant's element).
macro_rules! checked_features {
    ($($f:tt),* $(,)?) => {
        /// The features a build can be compiled for that [`exit_unless_cpu_supports_build`]
        /// checks: the `x86-64-v2`, `-v3` and `-v4` levels, by the names of `target_feature`
        /// and [`std::arch::is_x86_feature_detected`].
        pub const CHECKED_FEATURES: &[&str] = &[$($f),*];

        /// Whether this build was compiled for `feature`.
        fn compiled(feature: &str) -> bool {
            match feature {
                $($f => cfg!(all(target_arch = "x86_64", target_feature = $f)),)*
                _ => false,
            }
        }
    };
}

checked_features!(
    "sse3", "ssse3", "sse4.1", "sse4.2", "popcnt", "avx", "avx2", "bmi1", "bmi2", "f16c", "fma",
    "lzcnt", "movbe", "xsave", "avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl",
);

/// The features of [`CHECKED_FEATURES`] this build was compiled for (`-C target-cpu` or
/// `-C target-feature`); none off x86-64.
///
/// # Example
/// ```
/// // the baseline x86-64 build assumes none of them; the workspace's own assumes x86-64-v3
/// let built = hauv_model::cpu::compiled_features();
/// assert!(built.iter().all(|f| hauv_model::cpu::CHECKED_FEATURES.contains(f)));
/// ```
pub fn compiled_features() -> Vec<&'static str> {
    CHECKED_FEATURES
        .iter()
        .copied()
        .filter(|f| compiled(f))
        .collect()
}

/// Whether the running CPU (and its operating system, for the AVX registers) has `feature`,
/// a name of [`CHECKED_FEATURES`]; `false` for any other name, and off x86-64. Read from
/// CPUID and XGETBV themselves: [`std::arch::is_x86_feature_detected`] answers `true`
/// without asking the CPU for a feature the build was compiled for, which is the question.
///
/// # Example
/// ```
/// // the machine that runs the tests runs this build, so it has what the build assumes
/// for f in hauv_model::cpu::compiled_features() {
///     assert!(hauv_model::cpu::cpu_has(f), "{f}");
/// }
/// assert!(!hauv_model::cpu::cpu_has("no-such-feature"));
/// ```
pub fn cpu_has(feature: &str) -> bool {
    Cpuid::read().has(feature)
}

/// What CPUID and XGETBV say of the features of [`CHECKED_FEATURES`], read once.
#[derive(Debug, Clone, Copy)]
struct Cpuid {
    /// CPUID.1:ECX.
    l1_ecx: u32,
    /// CPUID.(7, 0):EBX.
    l7_ebx: u32,
    /// CPUID.80000001h:ECX.
    ext_ecx: u32,
    /// XCR0, the registers the OS saves and restores (0 when it did not enable XSAVE).
    xcr0: u32,
}

impl Cpuid {
    #[cfg(target_arch = "x86_64")]
    fn read() -> Self {
        use std::arch::x86_64::{__cpuid, __cpuid_count};
        let max = __cpuid(0).eax;
        let l1_ecx = __cpuid(1).ecx;
        let l7_ebx = if max >= 7 { __cpuid_count(7, 0).ebx } else { 0 };
        let ext_ecx = if __cpuid(0x8000_0000).eax >= 0x8000_0001 {
            __cpuid(0x8000_0001).ecx
        } else {
            0
        };
        let xcr0 = if l1_ecx >> 27 & 1 == 1 {
            let (lo, _hi): (u32, u32);
            // SAFETY: XGETBV with ECX = 0 is defined whenever CPUID.1:ECX.OSXSAVE is set, as
            // it is here; it reads a register and touches no memory
            unsafe {
                std::arch::asm!("xgetbv", in("ecx") 0u32, out("eax") lo, out("edx") _hi,
                    options(nomem, nostack, preserves_flags));
            }
            lo
        } else {
            0
        };
        Cpuid {
            l1_ecx,
            l7_ebx,
            ext_ecx,
            xcr0,
        }
    }

    #[cfg(not(target_arch = "x86_64"))]
    fn read() -> Self {
        Cpuid {
            l1_ecx: 0,
            l7_ebx: 0,
            ext_ecx: 0,
            xcr0: 0,
        }
    }

    /// Whether `feature` is there (the AVX ones only with their registers saved by the OS:
    /// XMM and YMM, and for AVX-512 the opmask and ZMM ones too).
    fn has(&self, feature: &str) -> bool {
        let bit = |r: u32, b: u32| r >> b & 1 == 1;
        let (l1, l7, ext) = (self.l1_ecx, self.l7_ebx, self.ext_ecx);
        let avx_os = self.xcr0 & 0b110 == 0b110;
        let avx512_os = self.xcr0 & 0xe6 == 0xe6;
        match feature {
            "sse3" => bit(l1, 0),
            "ssse3" => bit(l1, 9),
            "sse4.1" => bit(l1, 19),
            "sse4.2" => bit(l1, 20),
            "popcnt" => bit(l1, 23),
            "xsave" => bit(l1, 26),
            "movbe" => bit(l1, 22),
            "avx" => bit(l1, 28) && avx_os,
            "fma" => bit(l1, 12) && avx_os,
            "f16c" => bit(l1, 29) && avx_os,
            "avx2" => bit(l7, 5) && avx_os,
            "bmi1" => bit(l7, 3),
            "bmi2" => bit(l7, 8),
            "lzcnt" => bit(ext, 5),
            "avx512f" => bit(l7, 16) && avx512_os,
            "avx512dq" => bit(l7, 17) && avx512_os,
            "avx512cd" => bit(l7, 28) && avx512_os,
            "avx512bw" => bit(l7, 30) && avx512_os,
            "avx512vl" => bit(l7, 31) && avx512_os,
            _ => false,
        }
    }
}

/// Stops the process with exit code 2 when the CPU lacks a feature of the build, with a message
/// on stderr (prefixed by `program`) that names them and says how to build for this CPU;
/// returns otherwise. What a program calls first: the test is a few integer comparisons, and
/// the message is written in parts, without a list or a formatted string, whose copies the
/// compiler makes with AVX moves (a first version built its list with one and died of SIGILL
/// before printing). `hauv-cli`'s `cpu_check` runs the CLI on emulated CPUs without AVX and
/// without AVX2 to check this.
pub fn exit_unless_cpu_supports_build(program: &str) {
    // only baseline x86-64 instructions are known to work here: one pass over the features,
    // the message written in parts as the missing ones are found
    use std::io::Write;
    let (cpu, mut err, mut lacking) = (Cpuid::read(), std::io::stderr(), 0usize);
    for &f in CHECKED_FEATURES {
        if compiled(f) && !cpu.has(f) {
            if lacking == 0 {
                let _ = err.write_all(program.as_bytes());
                let _ = err.write_all(b": error: this build assumes CPU features this CPU lacks: ");
            } else {
                let _ = err.write_all(b", ");
            }
            let _ = err.write_all(f.as_bytes());
            lacking += 1;
        }
    }
    if lacking == 0 {
        return;
    }
    let _ = err.write_all(
        b"; rebuild for any x86-64 CPU with RUSTFLAGS=\"-C target-cpu=x86-64\" (the same \
          results, bit for bit), or for this one with RUSTFLAGS=\"-C target-cpu=native\"\n",
    );
    let _ = err.flush();
    std::process::exit(2);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Registers with every bit set, and XCR0 as given.
    fn all_bits(xcr0: u32) -> Cpuid {
        Cpuid {
            l1_ecx: u32::MAX,
            l7_ebx: u32::MAX,
            ext_ecx: u32::MAX,
            xcr0,
        }
    }

    #[test]
    fn each_feature_is_read_from_its_own_bit() {
        // (feature, register, bit) as the Intel SDM and AMD APM give them
        let table: [(&str, usize, u32); 19] = [
            ("sse3", 0, 0),
            ("ssse3", 0, 9),
            ("fma", 0, 12),
            ("sse4.1", 0, 19),
            ("sse4.2", 0, 20),
            ("movbe", 0, 22),
            ("popcnt", 0, 23),
            ("xsave", 0, 26),
            ("avx", 0, 28),
            ("f16c", 0, 29),
            ("bmi1", 1, 3),
            ("avx2", 1, 5),
            ("bmi2", 1, 8),
            ("avx512f", 1, 16),
            ("avx512dq", 1, 17),
            ("avx512cd", 1, 28),
            ("avx512bw", 1, 30),
            ("avx512vl", 1, 31),
            ("lzcnt", 2, 5),
        ];
        assert_eq!(table.len(), CHECKED_FEATURES.len());
        for (f, reg, b) in table {
            assert!(CHECKED_FEATURES.contains(&f), "{f}");
            assert!(all_bits(0xe7).has(f), "{f} with every bit");
            let mut c = all_bits(0xe7);
            *[&mut c.l1_ecx, &mut c.l7_ebx, &mut c.ext_ecx][reg] &= !(1 << b);
            assert!(!c.has(f), "{f} without bit {b} of register {reg}");
        }
    }

    #[test]
    fn the_avx_features_need_their_registers_saved_by_the_os() {
        // XMM and YMM (bits 1, 2) for AVX, FMA, F16C, AVX2; opmask and ZMM (5–7) for AVX-512
        for f in ["avx", "avx2", "fma", "f16c"] {
            assert!(all_bits(0b110).has(f) && !all_bits(0b010).has(f) && !all_bits(0).has(f));
        }
        for f in ["avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl"] {
            assert!(all_bits(0xe6).has(f) && !all_bits(0x66).has(f) && !all_bits(0b110).has(f));
        }
        for f in ["bmi1", "bmi2", "lzcnt", "movbe", "sse4.2"] {
            assert!(all_bits(0).has(f), "{f} needs no OS state");
        }
        assert!(!all_bits(0xff).has("avx10"));
    }
}
