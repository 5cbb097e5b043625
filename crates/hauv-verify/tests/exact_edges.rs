//! Exact mode at its edges (issue 26): each class of input that could once make a certificate
//! lie, with the verdict it must give now — fixed non-zero rates mean the same trajectory in
//! both modes, `sym`/`spd` only on square symbols, and points a claim cannot be written to
//! vanish at.

use hauv_verify::exact::sample::draw_point;
use hauv_verify::exact::{ExactVerdict, Fp, P, check_program};
use hauv_verify::sample::rng_for;
use hauv_verify::{Program, Settings, load_text, run};

/// `let l0 = base`, `let lk = l(k−1) * l(k−1)` up to `ln`: base^(2^n).
fn tower(base: u32, n: usize) -> String {
    let mut t = format!("let l0 = {base}\n");
    for i in 1..=n {
        t.push_str(&format!("let l{i} = l{} * l{}\n", i - 1, i - 1));
    }
    t
}

/// The float verdict and the exact verdict of the printed form of the single claim of `src`.
fn both(src: &str) -> (String, ExactVerdict) {
    let c = first_claim(src, 200);
    (c.verdict().to_string(), c.printed.exact.verdict)
}

/// [`both`] of the claim `claim` after the declarations `head`.
fn both_in(head: &str, claim: &str) -> (String, ExactVerdict) {
    both(&format!("{head}claim c \"t\": {claim}\n"))
}

/// The report of the first claim of `src`, checked at `samples` float samples.
fn first_claim(src: &str, samples: usize) -> hauv_verify::ClaimReport {
    let prog = Program {
        units: vec![load_text("e.hauv", src).unwrap_or_else(|e| panic!("{e}"))],
    };
    let settings = Settings {
        samples,
        ..Default::default()
    };
    run(&prog, &settings, &[]).claims.remove(0)
}

#[test]
fn a_fixed_rate_is_the_same_trajectory_in_both_modes() {
    // rates [3, 3] fixes every derivative of a at 3 (ẋ = ẍ = x⃛ = 3): the float sampler's
    // meaning. In normalised Taylor coefficients that is 3, 3/2, 3/6 — not 3, 3, 3, which
    // would make ẍ = 6 and x⃛ = 18 in the field alone
    let head = "symbol a : scalar varying in [1, 2] rates [3, 3]\n";
    for (claim, holds) in [
        ("ddt(a) = 3", true),
        ("ddt(ddt(a)) = 3", true),
        ("ddt(ddt(ddt(a))) = 3", true),
        ("ddt(ddt(a)) = 6", false),
        ("ddt(ddt(ddt(a))) = 18", false),
        // the product rule on the fixed trajectory: (a²)'' = 2ȧ² + 2aä = 18 + 6a
        ("ddt(ddt(a * a)) = 18 + 6 * a", true),
    ] {
        let (float, exact) = both(&format!("{head}claim r \"r\": {claim}\n"));
        let want = if holds {
            ExactVerdict::Certified
        } else {
            ExactVerdict::RefutedExactly
        };
        assert_eq!(exact, want, "{claim}: exact");
        assert_eq!(float == "holds", holds, "{claim}: float says {float}");
    }
    // a box of rates with one degenerate component: that component is fixed in both modes
    let head = "symbol v : vec2 varying in [1, 2] rates box([5, -1], [5, 1])\n";
    let (float, exact) = both(&format!("{head}claim r \"r\": ddt(ddt(v[1])) = 5\n"));
    assert_eq!((float.as_str(), exact), ("holds", ExactVerdict::Certified));
}

#[test]
fn sym_and_spd_need_a_square_symbol() {
    for (decl, col) in [
        ("symbol A : vec3 in sym(1)", 20),
        ("symbol A : mat2x3 in spd(1, 2)", 22),
        ("symbol A : mat3x2 varying in [0, 1] rates sym(1)", 43),
    ] {
        let src = format!("symbol x : scalar in [0, 1]\n{decl}\nclaim c \"c\": x = x\n");
        let e = load_text("shape.hauv", &src).unwrap_err().to_string();
        assert!(
            e.contains(&format!("shape.hauv:2:{col}")) && e.contains("needs a square matrix"),
            "{decl}: {e}"
        );
    }
    // square ones load, and keep their structure in both samplers
    let src = "symbol A : mat3 in sym(1)\nsymbol B : mat2 in spd(1, 2)\nclaim c \"c\": A' = A\n";
    assert!(load_text("ok.hauv", src).is_ok());
}

/// A field element written as an expression of exact f64 literals: `hi · 2³¹ + lo`, each
/// literal below 2³¹ (exact in f64), the arithmetic done in the field.
fn literal_for(x: Fp) -> String {
    let r = x.raw();
    format!("({} * 2147483648 + {})", r >> 31, r & ((1 << 31) - 1))
}

#[test]
fn a_claim_built_to_vanish_at_its_points_is_refuted() {
    // Before the points depended on the claim's text, they were fixed by (seed, ID, form):
    // anyone could read them and write a false claim that vanishes there. Build that claim
    // against the points of the old stream name: (a − r₁)(a − r₂) = 0 is false (degree 2),
    // it vanishes at the old stream's first two points, which were all a certificate took.
    let head = "symbol a : scalar in [1, 2]\n";
    let decl = load_text("h.hauv", &format!("{head}claim t \"t\": a = a\n")).unwrap();
    let mut rng = rng_for(1, "exact/t/");
    let r1 = draw_point(&mut rng, &decl.symbols)["a"].series[0].c[0];
    let r2 = draw_point(&mut rng, &decl.symbols)["a"].series[0].c[0];
    assert!(r1.raw() < P && r2.raw() < P && r1 != r2);
    let claim = format!(
        "{head}claim t \"t\": (a - {}) * (a - {}) = 0\n",
        literal_for(r1),
        literal_for(r2)
    );
    let unit = load_text("adv.hauv", &claim).unwrap();
    // the construction is right: at those two values the product is zero in the field
    let at = |x: Fp| (x - r1) * (x - r2);
    assert!(at(r1).is_zero() && at(r2).is_zero() && !at(r1 + Fp::ONE).is_zero());
    let r = check_program(
        &Program {
            units: vec![unit.clone()],
        },
        1,
    );
    assert_eq!(
        r[0].1[0].verdict,
        ExactVerdict::RefutedExactly,
        "{:?}",
        r[0].1[0]
    );
    // and the points are still a function of the file: the same file, the same result
    let again = check_program(&Program { units: vec![unit] }, 1);
    assert_eq!(r, again);
}

#[test]
fn decimal_literals_are_the_numbers_written() {
    // 0.1 + 0.2 = 0.3 is false for doubles and true for the decimals: the field holds
    // 1/10, 2/10, 3/10 exactly, so the true identity is certified (it was refuted when the
    // field took the doubles), and a false one near it is still refuted
    let head = "symbol a : scalar in [1, 2]\n";
    let (float, exact) = both(&format!(
        "{head}claim d \"d\": 0.1 * a + 0.2 * a = 0.3 * a\n"
    ));
    assert_eq!((float.as_str(), exact), ("holds", ExactVerdict::Certified));
    let (_, exact) = both(&format!(
        "{head}claim d \"d\": 0.1 * a + 0.2 * a = 0.30000000001 * a\n"
    ));
    assert_eq!(exact, ExactVerdict::RefutedExactly);
    // a fixed entry at 0.02 is 1/50 in the field: 50 · x = 1 holds exactly as written
    let (float, exact) = both("symbol x : scalar in [0.02, 0.02]\nclaim f \"f\": 50 * x = 1\n");
    assert_eq!((float.as_str(), exact), ("holds", ExactVerdict::Certified));
    let (_, exact) =
        both("symbol v : vec2 in box([0.02, -1], [0.02, 1])\nclaim f \"f\": 50 * v[1] = 1\n");
    assert_eq!(exact, ExactVerdict::Certified);
    // 2⁻³ is a binary fraction: no decimal is kept for it, and it stays certified
    let (_, exact) = both(&format!("{head}claim e \"e\": 0.125 * 8 * a = a\n"));
    assert_eq!(exact, ExactVerdict::Certified);
}

#[test]
fn a_fixed_entry_the_field_cannot_hold_is_inexact_input_not_a_refutation() {
    // [sqrt(2), sqrt(2)] folds to a double; s² = 2 is true as written, and its exact
    // refutation (the double squared is not 2) would refute nothing
    let src = "symbol s : scalar in [sqrt(2), sqrt(2)]\nsymbol a : scalar in [1, 2]\nclaim q \"q\": s * s * a = 2 * a\n";
    let (float, exact) = both(src);
    assert_eq!(
        (float.as_str(), exact),
        ("holds", ExactVerdict::InexactInput)
    );
    let unit = load_text("q.hauv", src).unwrap();
    let r = check_program(&Program { units: vec![unit] }, 1);
    let why = r[0].1[0].reason.clone().unwrap();
    assert!(
        why.contains("`s` fixed by its domain at q.hauv:1:22") && why.contains("sqrt(2)"),
        "{why}"
    );
    // a claim that does not reach s keeps its own verdict
    let (_, exact) = both(&src.replace("s * s * a = 2 * a", "a * a = a + a"));
    assert_eq!(exact, ExactVerdict::RefutedExactly);
    // through a let, s is reached
    let (_, exact) = both(
        &src.replace("claim q", "let s2 = s * s\nclaim q")
            .replace("s * s * a", "s2 * a"),
    );
    assert_eq!(exact, ExactVerdict::InexactInput);
    // pi is not held either; an exact fold (1/4 + 1/4) is
    let (_, exact) = both("symbol t : scalar in [pi, pi]\nclaim p \"p\": t + t = 2 * t + 1\n");
    assert_eq!(exact, ExactVerdict::InexactInput);
    let (_, exact) = both("symbol t : scalar in [(1/4 + 1/4), 0.5]\nclaim p \"p\": 2 * t = 1\n");
    assert_eq!(exact, ExactVerdict::Certified);
}

#[test]
fn folded_bounds_are_exact_through_every_operation() {
    // each operation of a folded bound in the field: the double of each fold is another
    // number, the field keeps the one written
    for (dom, claim) in [
        ("[-(0.1), -(0.1)]", "10 * t = -1"),
        ("[(0.3 - 0.1), (0.3 - 0.1)]", "5 * t = 1"),
        ("[(0.1 * 3), (0.1 * 3)]", "10 * t = 3"),
        ("[(1 / 10), (1 / 10)]", "10 * t = 1"),
        ("[(0.7 + 0.1), (0.7 + 0.1)]", "10 * t = 8"),
    ] {
        let (_, exact) = both(&format!(
            "symbol t : scalar in {dom}\nclaim f \"f\": {claim}\n"
        ));
        assert_eq!(exact, ExactVerdict::Certified, "{dom}: {claim}");
    }
    // a bound the field cannot hold matters only where it fixes an entry: an interval or a
    // box with an interior leaves a violation refuted
    for dom in ["[1, sqrt(2)]", "box([1, 0], [sqrt(2), 1])"] {
        let (_, exact) = both(&format!(
            "symbol s : vec2 in {dom}\nclaim f \"f\": s[1] = 2 * s[1]\n"
        ));
        assert_eq!(exact, ExactVerdict::RefutedExactly, "{dom}");
    }
    // several exact bounds that round to different doubles are no conflict
    let (_, exact) =
        both("symbol v : vec2 in box([0.1, 0.3], [0.1, 0.4])\nclaim f \"f\": v[2] = 2 * v[2]\n");
    assert_eq!(exact, ExactVerdict::RefutedExactly);
    let (_, exact) =
        both("symbol v : vec2 in box([0.1, 0.3], [0.1, 0.4])\nclaim f \"f\": 10 * v[1] = 1\n");
    assert_eq!(exact, ExactVerdict::Certified);
    // two numbers written that are one double, fixing an entry: the field cannot tell them
    // apart, so a violation there is inexact input
    let (_, exact) =
        both("symbol x : scalar in [0.1, 0.10000000000000000001]\nclaim f \"f\": x = 2 * x\n");
    assert_eq!(exact, ExactVerdict::InexactInput);
}

#[test]
fn spd_with_equal_bounds_is_a_multiple_of_the_identity() {
    // every eigenvalue 2: the matrix is 2·I in both samplers (it was a free symmetric matrix
    // in the field, which refuted this true claim)
    let (float, exact) = both("symbol A : mat3 in spd(2, 2)\nclaim s \"s\": A = 2 * I(3)\n");
    assert_eq!((float.as_str(), exact), ("holds", ExactVerdict::Certified));
    let (_, exact) = both("symbol A : mat3 in spd(2, 3)\nclaim s \"s\": A = 2 * I(3)\n");
    assert_eq!(exact, ExactVerdict::RefutedExactly);
}

#[test]
fn an_assumption_without_interior_is_not_ignored() {
    // u·u ≤ 0 is the single point u = 0: the claim u = 0 is true there, and false off it,
    // so the field may not drop the assumption
    let head = "symbol u : scalar in [-1, 1]\nsymbol a : scalar in [1, 2]\n";
    let unit = load_text(
        "i.hauv",
        &format!("{head}claim z \"z\": u * a = 0\n  assume u * u <= 0\n"),
    )
    .unwrap();
    let r = check_program(&Program { units: vec![unit] }, 1);
    assert_eq!(r[0].1[0].verdict, ExactVerdict::NotApplicable);
    assert!(
        r[0].1[0].reason.as_deref().unwrap().contains("no interior"),
        "{:?}",
        r[0].1[0].reason
    );
    // the witness must be strict by more than the failure threshold: an assumption that
    // holds with equality at every sample (a − a ≤ 0) shows no interior point, and exact mode
    // stays on the safe side (not-applicable) rather than take a tie for an interior
    let unit = load_text(
        "i.hauv",
        &format!("{head}claim t \"t\": u * a = a * u\n  assume a - a <= 0\n"),
    )
    .unwrap();
    let r = check_program(&Program { units: vec![unit] }, 1);
    assert_eq!(r[0].1[0].verdict, ExactVerdict::NotApplicable);
    // an assumption with an interior is still ignored, and the identity certified
    let unit = load_text(
        "i.hauv",
        &format!("{head}claim w \"w\": u * a = a * u\n  assume u * u <= 0.25\n"),
    )
    .unwrap();
    let r = check_program(&Program { units: vec![unit] }, 1);
    assert_eq!(
        (r[0].1[0].verdict, r[0].1[0].ignored_assumptions),
        (ExactVerdict::Certified, 1)
    );
}

#[test]
fn decimal_exactness_agrees_with_a_second_computation() {
    use hauv_verify::{decimal_is_exact, decimal_parts};
    // a second computation: in GF(p) the decimal D·10^k and the double m·2^e are the same
    // element exactly when they are the same rational (for numbers this small, no two
    // different ones alias modulo p = 2^61 − 1)
    let exact_by_field = |s: &str, x: f64| -> bool {
        let (d, k) = decimal_parts(s).unwrap();
        Fp::from_decimal(d, k) == Fp::from_f64(x).unwrap()
    };
    let mut n = 0;
    for s in [
        "0.1",
        "0.5",
        "0.25",
        "0.02",
        "0.75",
        "1.5",
        "3",
        "10",
        "1e3",
        "2.5e-1",
        "0.0625",
        "1e-3",
        "0.3",
        "123.456",
        "1024",
        "0.001953125",
        "7.8125e-3",
        "9007199254740992",
        "0.2",
    ] {
        let x: f64 = s.parse().unwrap();
        assert_eq!(decimal_is_exact(s, x), exact_by_field(s, x), "{s}");
        n += decimal_is_exact(s, x) as usize;
    }
    assert_eq!(n, 13, "the binary fractions of the list");
    // beyond 2^53 an odd integer is not a double
    assert!(!decimal_is_exact("9007199254740993", 9007199254740993.0));
    assert!(decimal_is_exact("9007199254740994", 9007199254740994.0));
}

#[test]
fn literals_exact_mode_cannot_hold_are_refused_at_their_place() {
    use hauv_verify::{decimal_is_exact, decimal_parts};
    // up to 38 significant digits and |exponent| ≤ 400 a decimal is kept exactly (u128)
    let d38 = format!("1.{}1", "0".repeat(36));
    let d39 = format!("1.{}1", "0".repeat(37));
    assert_eq!(decimal_parts(&d38), Some((10u128.pow(37) + 1, -37)));
    assert_eq!(decimal_parts(&d39), None);
    assert_eq!(decimal_parts("1e-400"), Some((1, -400)));
    assert_eq!(decimal_parts("1e-401"), None);
    assert_eq!(decimal_parts("5e400"), Some((5, 400)));
    assert_eq!(decimal_parts("5e401"), None);
    let src = |lit: &str| format!("symbol a : scalar in [1, 2]\nclaim c \"c\": {lit} * a = a\n");
    assert!(load_text("l.hauv", &src(&d38)).is_ok());
    assert!(load_text("l.hauv", &src("1e-400")).is_ok());
    for lit in [d39.as_str(), "1e-401"] {
        let e = load_text("l.hauv", &src(lit)).unwrap_err().to_string();
        assert!(
            e.contains("l.hauv:2:14") && e.contains("more than 38 significant digits"),
            "{lit}: {e}"
        );
    }
    // a double equal in significand but not exponent (or the reverse) is another number
    assert!(!decimal_is_exact("1", 2.0) && !decimal_is_exact("3", 1.0));
    assert!(decimal_is_exact("1", 1.0) && decimal_is_exact("3", 3.0));
    // a literal that underflows to 0.0 is not its double, and no panic on the way
    assert!(!decimal_is_exact("1e-400", 0.0));
    // an error names what it found: a number is shown as one
    let e = load_text(
        "l.hauv",
        "symbol a : scalar in [1, 2]\nclaim c \"c\": a = a 0.5\n",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("found number 0.5"), "{e}");
    // a claim ID's numeric parts are whole numbers (`eq5.2`), not decimals
    assert!(
        load_text(
            "l.hauv",
            "symbol a : scalar in [1, 2]\nclaim c.2 \"c\": a = a\n"
        )
        .is_ok()
    );
    let e = load_text(
        "l.hauv",
        "symbol a : scalar in [1, 2]\nclaim c.1.5 \"c\": a = a\n",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("the rest of a claim ID"), "{e}");
    // zero, however written, is the double zero
    for z in ["0", "0.000", "0e5", "00.0e-3"] {
        assert!(decimal_is_exact(z, 0.0), "{z}");
        assert!(!decimal_is_exact(z, 1.0), "{z}");
    }
}

#[test]
fn constants_that_alias_modulo_one_prime_are_refuted_by_random_primes() {
    // 2^61 ≡ 1 and 2^61 − 1 ≡ 0 modulo the reference prime 2^61 − 1: with that prime alone
    // each claim below held at every field point (and the first certified with bound 0),
    // though each is false over the rationals. A random prime per point refutes them all;
    // the float path refutes the first three, and the last is a false claim below float
    // resolution that exact mode alone sees
    let head = "symbol x : scalar in [1, 2]\n";
    for (claim, float) in [
        ("pow(2, 61) = 1", "fails"),
        ("2305843009213693952 = 1", "fails"),
        ("x * 2305843009213693952 = x", "fails"),
        (
            "x + (pow(2, 61) - 1) * pow(2, -50) * pow(2, -50) * x = x",
            "holds",
        ),
    ] {
        let (f, exact) = both(&format!("{head}claim a \"a\": {claim}\n"));
        assert_eq!(exact, ExactVerdict::RefutedExactly, "{claim}");
        assert_eq!(f, float, "{claim}: float");
        // the reference prime alone is fooled: the evaluation there finds no violation
        let unit = load_text("e.hauv", &format!("{head}claim a \"a\": {claim}\n")).unwrap();
        let e = &unit.claims[0].printed.relation.terms;
        let (l, r) = (
            hauv_verify::exact::fold(&e[0]),
            hauv_verify::exact::fold(&e[1]),
        );
        if let (Some((l, _)), Some((r, _))) = (l, r) {
            assert_eq!(l, r, "{claim}: equal modulo 2^61 − 1");
        }
    }
    // true identities with large constants are certified, the height in the bound: 2^4096
    // (twelve squarings of 2) is divisible by no prime but 2, and the bound allows for
    // ⌊4096/60⌋ primes of the range
    let sq = tower(2, 12);
    for claim in [
        "pow(2, 40) = 1099511627776",
        "x * l12 = x * l11 * l11",
        "x + (pow(2, 40) - pow(2, 40)) * pow(2, -50) * pow(2, -50) * x = x",
    ] {
        let (f, exact) = both(&format!("{head}{sq}claim a \"a\": {claim}\n"));
        assert_eq!(exact, ExactVerdict::Certified, "{claim} (float: {f})");
    }
    // integers so large that every prime of the range might divide them: no certificate
    let t = tower(3, 62);
    let unit = load_text(
        "e.hauv",
        &format!("{t}claim a \"a\": l62 * 2 = l62 + l62\n"),
    )
    .unwrap();
    let r = check_program(&Program { units: vec![unit] }, 1);
    assert_eq!(
        r[0].1[0].verdict,
        ExactVerdict::NotCertifiable,
        "{:?}",
        r[0].1[0].reason
    );
    assert!(
        r[0].1[0].height_bits > 60.0 * 2f64.powi(54),
        "{}",
        r[0].1[0].height_bits
    );
}

#[test]
fn a_fixed_entry_keeps_the_number_it_is_fixed_to() {
    // a symbol fixed to 2^61: the reference prime holds it as 1, and x = 1 would certify
    let (f, exact) = both(
        "symbol x : scalar in [2305843009213693952, 2305843009213693952]\nclaim a \"a\": x = 1\n",
    );
    assert_eq!((f.as_str(), exact), ("fails", ExactVerdict::RefutedExactly));
    // fixed to a decimal: the fraction written, in each point's field
    let (f, exact) = both("symbol x : scalar in [0.1, 0.1]\nclaim a \"a\": 10 * x = 1\n");
    assert_eq!((f.as_str(), exact), ("holds", ExactVerdict::Certified));
}

#[test]
fn a_model_constant_is_the_product_of_its_factors() {
    // the restoring force's heave entry at zero attitude is B − W = ρg∇ − (m_s + ε_b)g
    // (m = m_s + ε_b, the battery inside m_s): exact mode takes B as the exact product of
    // the three parameters it is made of, as the claim writes it, not as their rounded
    // f64 product
    let src = "symbol e : vec6 in [0, 0]\nsymbol ep : vec3 in [-0.01, 0.01]\nsymbol eb : scalar in [-0.5, 0.5]\n\
claim g3 \"heave\": grest(e, ep, eb)[3] = par(rho) * par(g) * par(volume) - (par(m_s) + eb) * par(g)\n";
    let (f, exact) = both(src);
    assert_eq!((f.as_str(), exact), ("holds", ExactVerdict::Certified));
}

#[test]
fn heights_reach_the_json_and_the_tally() {
    // 1024x − 1024x: the bound is ‖1024x‖ + ‖1024x‖ = 2^11, printed rounded up to 0.01 bit;
    // a saturated height has no number (the key is absent) and is counted as not certifiable
    let mut t = format!("symbol x : scalar in [1, 2]\n{}", tower(3, 62));
    t.push_str("claim a \"a\": 1024 * x = x * 1024\nclaim b \"b\": l62 * 2 = l62 + l62\n");
    let prog = Program {
        units: vec![load_text("h.hauv", &t).unwrap()],
    };
    let r = run(
        &prog,
        &Settings {
            samples: 100,
            ..Default::default()
        },
        &[],
    );
    let j = r.json();
    let exact = |i: usize| j[i]["exact"].clone();
    assert_eq!(exact(0)["verdict"], "certified");
    assert_eq!(exact(0)["log2_height_bound"], 11.01, "{}", exact(0));
    assert_eq!(exact(1)["verdict"], "not-certifiable");
    assert!(exact(1).get("log2_height_bound").is_none(), "{}", exact(1));
    let t = r.tally();
    assert_eq!(t.exact_count(ExactVerdict::InexactInput), 0);
    assert_eq!(t.exact_count(ExactVerdict::NotCertifiable), 1);
}

#[test]
fn a_disagreement_says_which_float_limit_hid_the_difference() {
    // 1e-15 relative is within 1024 ε (the float path's resolution); 1e-11 is above it but
    // below the failure threshold 1e-8 (marginal): exact mode refutes both, and the
    // disagreement names the limit each one fell under
    let head = "symbol x : vec3 in [-2, 2]\nsymbol y : vec3 in [-2, 2]\n";
    for (k, want) in [
        ("1e-15", "below the float path's resolution"),
        ("1e-11", "marginal: residual"),
    ] {
        let src = format!("{head}claim p \"p\": (1 + {k}) * (x ^ y) = x ^ y\n");
        let prog = Program {
            units: vec![load_text("e.hauv", &src).unwrap()],
        };
        let r = run(
            &prog,
            &Settings {
                samples: 200,
                ..Default::default()
            },
            &[],
        );
        let c = &r.claims[0];
        assert_eq!(
            (c.verdict(), c.printed.exact.verdict),
            (hauv_verify::Verdict::Holds, ExactVerdict::RefutedExactly)
        );
        let d = c.disagreements().join("; ");
        assert!(d.contains(want), "{k}: {d}");
    }
}

/// The zero that stands in for a non-rational result means nothing: no constant a number
/// argument could read (an index, an exponent) and no angle `sin`/`cos` could take exactly
/// (the constant 0 is both, so a stand-in built from it must clear both).
#[test]
fn a_stand_in_for_a_non_rational_result_is_no_number_and_no_angle() {
    use hauv_verify::exact::{FJet, fjet};
    fjet::reset();
    let z = fjet::not_rational("abs");
    assert_eq!((z.konst, z.trig.is_some()), (None, false));
    let zero = FJet::zero();
    assert_eq!((zero.konst, zero.trig.is_some()), (Some(0.0), true));
    fjet::reset();
}

/// A negated literal is its negative where a number is read from it: `pow(a, -2)·a² = 1` is
/// certified exactly and `pow(a, -2) = a²` refuted (were the sign lost, the other way round).
#[test]
fn a_negated_literal_is_its_negative_where_a_number_is_read() {
    use hauv_verify::exact::FJet;
    assert_eq!(FJet::constant(2.0).negated().konst, Some(-2.0));
    let head = "symbol a : scalar varying in [1, 2]\n";
    let one = both_in(head, "pow(a, -2) * a * a = 1");
    assert_eq!(one, ("holds".to_string(), ExactVerdict::Certified));
    let sq = both_in(head, "pow(a, -2) = a * a");
    assert_eq!(sq, ("fails".to_string(), ExactVerdict::RefutedExactly));
}

/// Constants computed from literals stay numbers exactly where their value is exact: an
/// exponent `2 * 3` or `6 / 3` is 6 or 2 (a wrong product or quotient would no longer match
/// its field value and stop being a number: the claim would be `not-rational`), and a
/// negative multiple of an angle keeps its sign, sin(−2a) = −2 sin a cos a.
#[test]
fn exponents_from_products_and_quotients_and_negative_angle_multiples_are_exact() {
    let head = "symbol a : scalar varying in [1, 2]\n";
    for claim in [
        "pow(a, 2 * 3) = a * a * a * a * a * a",
        "pow(a, 6 / 3) = a * a",
        "sin(-2 * a) = -2 * sin(a) * cos(a)",
        "cos(-3 * a) = cos(3 * a)",
    ] {
        let got = both_in(head, claim);
        assert_eq!(
            got,
            ("holds".to_string(), ExactVerdict::Certified),
            "{claim}"
        );
    }
    let odd = both_in(head, "sin(-2 * a) = sin(2 * a)");
    assert_eq!(odd, ("fails".to_string(), ExactVerdict::RefutedExactly));
}

/// A zeroth power is the constant 1 with nothing else to its name: `pow(a, 0)·a = a` is
/// certified with the degree, divisor degree and height bound of `1·a = a` (an inversion of
/// the 1 on the way would leave the verdict but add to the bookkeeping a bound is computed
/// from).
#[test]
fn a_zeroth_power_carries_no_bookkeeping() {
    let exact = |claim: &str| {
        let src = format!("symbol a : scalar varying in [1, 2]\nclaim c \"t\": {claim}\n");
        let x = first_claim(&src, 60).printed.exact;
        assert_eq!(x.verdict, ExactVerdict::Certified, "{claim}");
        (x.degree, x.divisor_degree, x.height_bits)
    };
    let plain = exact("1 * a = a");
    assert_eq!(exact("pow(a, 0) * a = a"), plain);
}

/// The field's random elements cover it: over 4000 draws every residue mod 8 occurs and both
/// halves of [0, p) are hit in proportion (a wrong shift of the 64 random bits would leave
/// only multiples of 8, or only the low part), each within 5 σ of the uniform count.
#[test]
fn uniform_field_elements_cover_the_field() {
    use hauv_verify::exact::{P, sample::uniform};
    let rng = &mut rng_for(7, "uniform");
    let n = 4000;
    let mut residues = [0usize; 8];
    let mut high = 0;
    for _ in 0..n {
        let x = uniform(rng).raw();
        assert!(x < P);
        residues[(x % 8) as usize] += 1;
        high += usize::from(x >= P / 2);
    }
    let within = |count: usize, p: f64| {
        let (mean, sd) = (n as f64 * p, (n as f64 * p * (1.0 - p)).sqrt());
        (count as f64 - mean).abs() <= 5.0 * sd
    };
    assert!(
        residues.iter().all(|&c| within(c, 1.0 / 8.0)),
        "{residues:?}"
    );
    assert!(within(high, 0.5), "{high} of {n} in the upper half");
}

/// An entry a box fixes (its bounds equal) is that constant in the field too, whichever entry
/// it is: `x[2] = 1` and `x[3] = 2` are certified, and a free entry beside them is not fixed.
#[test]
fn a_box_fixes_the_entry_whose_bounds_are_equal() {
    let head = "symbol x : vec3 in box([0, 1, 0], [1, 1, 1])\nsymbol y : vec3 in box([0, 0, 2], [1, 1, 2])\n";
    for claim in ["x[2] = 1", "y[3] = 2"] {
        let got = both_in(head, claim);
        assert_eq!(
            got,
            ("holds".to_string(), ExactVerdict::Certified),
            "{claim}"
        );
    }
    let free = both_in(head, "x[1] = 0");
    assert_eq!(free, ("fails".to_string(), ExactVerdict::RefutedExactly));
}

/// A `diag` domain frees exactly the diagonal in the field: each diagonal entry is free (a
/// claim that one vanishes is refuted exactly, as on the floats) and every other entry is 0.
#[test]
fn a_diag_domain_frees_the_diagonal_and_nothing_else() {
    let head = "symbol D : mat3 in diag(1, 2)\n";
    for k in 1..=3 {
        let got = both_in(head, &format!("D[{k},{k}] = 0"));
        assert_eq!(
            got,
            ("fails".to_string(), ExactVerdict::RefutedExactly),
            "D[{k},{k}]"
        );
    }
    let off = both(&format!(
        "{head}claim c \"t\": D[1,2] + D[2,1] + D[1,3] + D[3,1] + D[2,3] + D[3,2] = 0\n"
    ));
    assert_eq!(off, ("holds".to_string(), ExactVerdict::Certified));
}

/// Float and exact verdicts that disagree are named: an identity whose assumption leaves too
/// few valid float samples is inconclusive there but certified exactly (the assumption has
/// an interior), and `disagreements` says so.
#[test]
fn an_identity_certified_exactly_but_inconclusive_on_floats_is_a_disagreement() {
    let src = "symbol a : scalar in [1, 2]
claim c \"t\": a + a = 2 * a
  assume a > 1.9
";
    let c = first_claim(src, 200);
    assert_eq!(
        (c.verdict().to_string(), c.printed.exact.verdict),
        ("inconclusive".to_string(), ExactVerdict::Certified),
        "{:?}",
        c.printed.float.reason
    );
    let d = c.disagreements();
    assert_eq!(
        d,
        vec!["printed: certified exactly but inconclusive on the float samples".to_string()]
    );
}
