//! The checker checked: known identities hold, perturbed ones fail, broken files are reported
//! with file, line:column and shapes, and no input makes it panic.

use hauv_verify::{Program, Settings, VerifyError, load_text, run};
use proptest::prelude::*;

const HEADER: &str = "
symbol a : vec3 varying in ball(2)
symbol b : vec3 varying in ball(2)
symbol c : vec3 varying in [-1, 1]
symbol s : scalar varying in [0.5, 2]
symbol A : mat3 varying in spd(0.5, 4)
symbol B : mat3 varying in sym(2)
";

/// Shape of an identity's sides, to perturb it with a term of the right shape.
#[derive(Clone, Copy)]
enum Kind {
    Scalar,
    Vector,
    Matrix,
}
use Kind::*;

/// True identities `(lhs, relation, rhs, shape)`; `K` is a placeholder for a random constant.
const TRUE: &[(&str, &str, &str, Kind)] = &[
    ("K * (a ^ b)", "=", "-(K * b) ^ a", Vector),
    ("a ^ (b ^ c)", "=", "b * dot(a, c) - c * dot(a, b)", Vector),
    (
        "a ^ (b ^ c) + b ^ (c ^ a) + c ^ (a ^ b)",
        "=",
        "zeros(3, 1)",
        Vector,
    ),
    ("S(a) * S(b) - S(b) * S(a)", "=", "S(a ^ b)", Matrix),
    (
        "ddt(K * a' * B * a)",
        "=",
        "K * (ddt(a)' * B * a + a' * ddt(B) * a + a' * B * ddt(a))",
        Scalar,
    ),
    ("ddt(inv(A))", "=", "-inv(A) * ddt(A) * inv(A)", Matrix),
    ("inv(A) * A", "=", "I(3)", Matrix),
    (
        "ddt(ddt(s * s))",
        "=",
        "2 * ddt(s) * ddt(s) + 2 * s * ddt(ddt(s))",
        Scalar,
    ),
    ("ddt(exp(K * s))", "=", "K * ddt(s) * exp(K * s)", Scalar),
    ("ddt(sqrt(s))", "=", "ddt(s) / (2 * sqrt(s))", Scalar),
    (
        "ddt(ddt(ddt(s * s * s)))",
        "=",
        "6 * pow(ddt(s), 3) + 18 * s * ddt(s) * ddt(ddt(s)) + 3 * s * s * ddt(ddt(ddt(s)))",
        Scalar,
    ),
    ("sum(i = 1..3, a[i] * b[i])", "=", "a' * b", Scalar),
    ("[a, b] * [K; 1]", "=", "K * a + b", Vector),
    ("norm(a ^ b)", "<=", "norm(a) * norm(b)", Scalar),
    (
        "dot(a, b) * dot(a, b)",
        "<=",
        "dot(a, a) * dot(b, b)",
        Scalar,
    ),
    ("min_eig(A)", ">", "0", Scalar),
];

fn identity(i: usize, k: f64) -> (String, String, String, Kind) {
    let (l, r, rhs, kind) = TRUE[i];
    let k = format!("({k})");
    (
        l.replace('K', &k),
        r.to_string(),
        rhs.replace('K', &k),
        kind,
    )
}

fn check(body: &str, samples: usize, seed: u64) -> hauv_verify::ClaimReport {
    let text = format!("{HEADER}\nclaim t \"test\": {body}\n");
    let unit = load_text("t.hauv", &text).unwrap_or_else(|e| panic!("{body}: {e}"));
    let prog = Program { units: vec![unit] };
    let mut r = run(
        &prog,
        &Settings {
            samples,
            seed,
            search_steps: 200,
            ..Default::default()
        },
        &[],
    );
    r.claims.remove(0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn known_identities_hold(i in 0..TRUE.len(), k in -5.0f64..5.0, seed in 0u64..1000) {
        let (l, r, rhs, _) = identity(i, k);
        let body = format!("{l} {r} {rhs}");
        let c = check(&body, 60, seed);
        prop_assert!(c.printed.holds(), "{body}: residual {:e} at {:?}", c.printed.float.residual, c.printed.float.counterexample);
    }

    #[test]
    fn perturbed_identities_fail(i in 0..TRUE.len(), k in -5.0f64..5.0, eps in 1e-5f64..1.0, seed in 0u64..1000) {
        // Perturb the right-hand side of an equality by a term of relative size eps, or move
        // the bound of an inequality the wrong way; both must be found and minimised.
        let (l, r, rhs, kind) = identity(i, k);
        let perturbed = match (r.as_str(), kind) {
            ("=", Scalar) => format!("{l} = ({rhs}) * (1 + {eps}) + {eps}"),
            ("=", Vector) => format!("{l} = {rhs} + {eps} * (a + c + [1; 1; 1])"),
            ("=", Matrix) => format!("{l} = {rhs} + {eps} * (I(3) + A)"),
            ("<=", _) => format!("{l} <= {rhs} - {eps} * (1 + norm(a) * norm(b)) - 0.5"),
            _ => format!("{l} {r} {rhs} + 5"),
        };
        let c = check(&perturbed, 300, seed);
        prop_assert!(!c.printed.holds(), "{perturbed} should fail (residual {:e})", c.printed.float.residual);
        prop_assert!(c.printed.float.counterexample.is_some());
    }
}

fn load_err(body: &str) -> VerifyError {
    load_text("bad.hauv", body).expect_err("should not load")
}

#[test]
fn shape_mismatch_names_position_and_both_shapes() {
    let e = load_err("symbol a : vec3\nsymbol M : mat6\nclaim t \"x\": M * a = a\n");
    let msg = e.to_string();
    assert!(msg.starts_with("bad.hauv:3:"), "{msg}");
    assert!(
        msg.contains("6×6 matrix") && msg.contains("3-vector"),
        "{msg}"
    );
    let e = load_err("symbol a : vec3\nsymbol b : vec6\nclaim t \"x\": a + b = a\n").to_string();
    assert!(
        e.contains("bad.hauv:3:16") && e.contains("3-vector vs 6-vector"),
        "{e}"
    );
}

#[test]
fn syntax_errors_name_line_and_column() {
    let e = load_err("symbol a : vec3\nclaim t \"x\": a = (a\n").to_string();
    assert!(e.starts_with("bad.hauv:3:1: syntax error"), "{e}");
    let e = load_err("symbol a : vec3\nclaim t \"x\": a ^ a ^ a = a\n").to_string();
    assert!(e.contains("bad.hauv:2:") && e.contains("ambiguous"), "{e}");
    let e = load_err("symbol a : tensor3\n").to_string();
    assert!(
        e.contains("bad.hauv:1:12") && e.contains("unknown shape"),
        "{e}"
    );
    let e = load_err("symbol a : vec3 in ball(1\n").to_string();
    assert!(
        e.contains("bad.hauv:2:1") && e.contains("expected `)`"),
        "{e}"
    );
    let e = load_err("claim t \"unterminated: a = a\n").to_string();
    assert!(
        e.contains("bad.hauv:1:9") && e.contains("unterminated string"),
        "{e}"
    );
}

#[test]
fn unknown_names_are_reported() {
    let e = load_err("symbol a : vec3\nclaim t \"x\": a = bogus\n").to_string();
    assert!(
        e.contains("bad.hauv:2:18") && e.contains("unknown symbol `bogus`"),
        "{e}"
    );
    let e = load_err("symbol a : vec3\nclaim t \"x\": a = frob(a)\n").to_string();
    assert!(e.contains("unknown function `frob`"), "{e}");
    let e = load_err("symbol a : vec3\nclaim t \"x\" with q const: a = a\n").to_string();
    assert!(e.contains("unknown symbol in `with` `q`"), "{e}");
    let e = load_err("symbol a : vec3\nsymbol a : vec3\n").to_string();
    assert!(
        e.contains("bad.hauv:2:1") && e.contains("already defined at bad.hauv:1:1"),
        "{e}"
    );
}

#[test]
fn ddt_deeper_than_the_jet_is_not_silently_wrong() {
    // jets carry three derivatives: a fourth ddt is refused when the file loads, at the ddt
    // that goes one too deep — also when the nesting runs through lets and function calls
    let e = load_err(&format!(
        "{HEADER}\nclaim t \"x\": ddt(ddt(ddt(ddt(s)))) = 0\n"
    ))
    .to_string();
    assert!(e.contains("ddt nested 4 times"), "{e}");
    let line = HEADER.lines().count() + 2;
    assert!(e.starts_with(&format!("bad.hauv:{line}:14:")), "{e}");
    let through_lets = format!(
        "{HEADER}\nlet d2(x) = ddt(ddt(x))\nlet v = ddt(s)\nclaim t \"x\": d2(ddt(v)) = 0\n"
    );
    let e = load_err(&through_lets).to_string();
    assert!(e.contains("ddt nested 4 times"), "{e}");
    // three is the most, also through lets: it loads and is evaluated
    let three = format!(
        "{HEADER}\nlet d2(x) = ddt(ddt(x))\nclaim t \"x\": d2(ddt(s)) = ddt(ddt(ddt(s)))\n"
    );
    assert!(load_text("ok.hauv", &three).is_ok());
    let c = check("ddt(ddt(ddt(s))) = ddt(ddt(ddt(s)))", 20, 1);
    assert!(c.printed.holds());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        let _ = load_text("fuzz.hauv", &text);
    }

    #[test]
    fn near_miss_programs_never_panic(cut in 0usize..400) {
        let src = format!("{HEADER}\nclaim t \"x\": a ^ (b ^ c) = b * dot(a, c) - c * dot(a, b)\n  corrected: a = a\n");
        let cut = cut.min(src.len());
        let cut = (0..=cut).rev().find(|i| src.is_char_boundary(*i)).unwrap();
        let _ = load_text("fuzz.hauv", &src[..cut]);
    }
}

mod hostile {
    use proptest::prelude::*;

    /// Random deep nesting: parentheses, signs, long chains, calls, blocks.
    fn deep() -> impl Strategy<Value = String> {
        (0usize..6, 1usize..6000).prop_map(|(kind, n)| match kind {
            0 => format!("{}a{}", "(".repeat(n), ")".repeat(n)),
            1 => format!("{}a", "-".repeat(n)),
            2 => vec!["a"; n].join(" + "),
            3 => format!("{}a{}", "abs(".repeat(n), ")".repeat(n)),
            4 => format!("{}a{}", "[".repeat(n), "]".repeat(n)),
            _ => vec!["a"; n].join(" * "),
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Deep or huge input never overflows the stack: the file loads, or it is an error
        /// naming its place.
        #[test]
        fn deep_expressions_load_or_fail_cleanly(e in deep()) {
            let text = format!("symbol a : scalar\nclaim x \"t\": {e} = a\n");
            match hauv_verify::load_text("deep.hauv", &text) {
                Ok(_) => prop_assert!(e.len() < 2000),
                Err(err) => prop_assert!(err.to_string().starts_with("deep.hauv:2:"), "{}", err),
            }
        }

        /// Dimension and range arguments outside their bounds are errors, never allocations.
        #[test]
        fn sizes_are_bounded(n in -1e12f64..1e12) {
            let n = n.round();
            for e in [format!("I({n})"), format!("zeros({n}, 2)"), format!("sum(i = 1..{n}, a)")] {
                let text = format!("symbol a : scalar\nclaim x \"t\": {e} = {e}\n");
                let r = hauv_verify::load_text("size.hauv", &text);
                if !(1.0..=64.0).contains(&n) && !e.starts_with("sum") {
                    prop_assert!(r.is_err());
                }
                if e.starts_with("sum") && n > 10_000.0 {
                    prop_assert!(r.is_err());
                }
            }
        }
    }
}

/// The evaluation-depth bound leaves room for real nesting: a 960-level chain of `let`s is
/// checked on the worker threads without overflowing their stacks, and a deeper one is an
/// error naming its place (MAX_EVAL_DEPTH = 1000) — whatever the caller's stack and the build's
/// optimisation (an unoptimised build overflowed rayon's 2 MiB stacks before EVAL_STACK_BYTES).
#[test]
fn deep_let_chains_evaluate_on_worker_threads_or_fail_cleanly() {
    let chain = |prev: &str| format!("{prev} + {}", vec!["a"; 190].join(" + "));
    let program = move |n: usize| {
        let mut t = format!("symbol a : scalar varying\nlet l0 = {}\n", chain("a"));
        for i in 1..n {
            t.push_str(&format!("let l{i} = {}\n", chain(&format!("l{}", i - 1))));
        }
        t.push_str(&format!(
            "claim x \"t\": ddt(l{}) = {} * ddt(a)\n",
            n - 1,
            191 + 190 * (n - 1)
        ));
        t
    };
    // called from a thread with a 256 KiB stack, far less than 960 evaluator frames need
    // in any build: loading and checking move to threads of their own (EVAL_STACK_BYTES)
    let small = std::thread::Builder::new().stack_size(256 << 10);
    let report = small
        .spawn(move || {
            let unit = hauv_verify::load_text("ok.hauv", &program(5)).unwrap();
            let prog = hauv_verify::Program { units: vec![unit] };
            let settings = hauv_verify::Settings {
                samples: 64,
                ..Default::default()
            };
            let report = hauv_verify::run(&prog, &settings, &[]);
            let err = hauv_verify::load_text("deep.hauv", &program(7)).unwrap_err();
            assert!(err.to_string().contains("nests deeper than 1000"), "{err}");
            report
        })
        .unwrap()
        .join()
        .unwrap();
    assert_eq!(report.claims[0].verdict(), hauv_verify::Verdict::Holds);
}
