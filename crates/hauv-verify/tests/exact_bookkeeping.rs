//! Exact mode's bookkeeping, number by number: the Schwartz–Zippel bound
//! (degree / (p − divisor degree))^points with p = 2⁶¹ − 1, how many points it takes to reach
//! 2⁻¹⁰⁰ (and that 32 is the most), a constant difference (bound 0 after 2 points), a
//! violation's place, redraws when a denominator vanishes (at most 100), and `with`
//! overrides evaluated in the field.

use hauv_verify::exact::check::{MAX_POINTS, MAX_REDRAWS};
use hauv_verify::exact::{ExactResult, ExactVerdict, check_program};
use hauv_verify::{Program, load_text};

/// The exact result of every form of the single claim of `src`.
fn exact(src: &str) -> Vec<ExactResult> {
    let unit = load_text("b.hauv", src).unwrap_or_else(|e| panic!("{e}"));
    check_program(&Program { units: vec![unit] }, 1).remove(0).1
}

/// `l_k = a^(2^k)` by k squarings (degree 2^k in a).
fn squarings(k: usize) -> String {
    let mut t = String::from("symbol a : scalar in [1, 2]\nlet l0 = a\n");
    for i in 1..=k {
        t.push_str(&format!("let l{i} = l{} * l{}\n", i - 1, i - 1));
    }
    t
}

/// a^(2^k) claimed equal to itself times one.
fn power_claim(k: usize) -> String {
    squarings(k) + &format!("claim p \"p\": l{k} * 1 = l{k}\n")
}

#[test]
fn the_error_bound_is_the_degree_over_p_per_point() {
    // every prime is at least 2^60 and the constants are small (no prime of the range divides
    // an integer below 2^60): degree 2 gives 2/2^60 = 2^-59 a point, 2^-118 after the 2
    // points every certificate needs
    let r = exact(
        "symbol x : vec3 in [-2, 2]\nsymbol y : vec3 in [-2, 2]\nclaim b \"b\": x' * y = y' * x\n",
    );
    assert_eq!(r[0].verdict, ExactVerdict::Certified);
    assert_eq!((r[0].degree, r[0].points, r[0].redrawn), (2, 2, 0));
    assert_eq!(r[0].log2_error, Some(-118.0));
    assert_eq!(r[0].bound_text(), "≤ 2^-118");
    // degree 2⁵⁶: 2⁻⁴ a point, 25 points reach exactly 2⁻¹⁰⁰
    let r = exact(&power_claim(56));
    assert_eq!(
        (r[0].verdict, r[0].degree),
        (ExactVerdict::Certified, 1 << 56)
    );
    assert_eq!((r[0].points, r[0].log2_error), (25, Some(-100.0)));
    // degree 2⁵⁷: 2⁻³ a point, 32 points reach only 2⁻⁹⁶
    let r = exact(&power_claim(57));
    assert_eq!(
        (r[0].verdict, r[0].points),
        (ExactVerdict::Undecided, MAX_POINTS)
    );
    assert_eq!(r[0].log2_error, Some(-96.0));
    assert_eq!(r[0].reason.as_deref(), Some("32 points reach only 2^-96"));
    // degree 2⁶⁰ is not below the smallest prime of the range: no bound at all
    let r = exact(&power_claim(60));
    assert_eq!((r[0].verdict, r[0].points), (ExactVerdict::Undecided, 1));
    assert!(
        r[0].reason
            .as_deref()
            .unwrap()
            .contains("is not below the primes ≥ 2^60"),
        "{:?}",
        r[0].reason
    );
    assert_eq!(r[0].bound_text(), "-");
}

#[test]
fn a_constant_difference_needs_two_points_and_has_bound_zero() {
    let r = exact("symbol a : scalar in [1, 2]\nclaim c \"c\": 1 + 1 = 2\n");
    assert_eq!(r[0].verdict, ExactVerdict::Certified);
    assert_eq!((r[0].degree, r[0].points, r[0].log2_error), (0, 2, None));
    assert_eq!(r[0].bound_text(), "0");
}

#[test]
fn a_violation_names_its_point_link_and_entry() {
    let r = exact("symbol a : scalar in [1, 2]\nclaim v \"v\": [a; a] = [a; a] = [a; 2 * a]\n");
    assert_eq!(r[0].verdict, ExactVerdict::RefutedExactly);
    assert_eq!(
        r[0].reason.as_deref(),
        Some("violated at field point 1 (entry 2 of link 2)")
    );
    assert_eq!(r[0].points, 1);
    assert_eq!(r[0].bound_text(), "-");
}

#[test]
fn a_denominator_that_always_vanishes_is_redrawn_up_to_the_bound() {
    let r = exact("symbol a : scalar in [1, 2]\nclaim z \"z\": 1 / (a - a) = 1 / (a - a)\n");
    assert_eq!(r[0].verdict, ExactVerdict::Undecided);
    assert_eq!((r[0].redrawn, r[0].points), (MAX_REDRAWS + 1, 0));
    assert!(
        r[0].reason
            .as_deref()
            .unwrap()
            .starts_with("a denominator vanished at 101 points")
    );
}

#[test]
fn with_overrides_hold_in_the_field() {
    let src = "symbol x : vec3 varying in [-2, 2]
symbol y : vec3 in [-2, 2]
claim w \"|x|² changes at 2 x'ẋ\": ddt(x' * x) = 2 * x' * ddt(x)
  reading \"x at rest\" with x const: ddt(x' * x) = 0
  reading \"ẋ = y\" with ddt(x) = y: ddt(x' * x) = 2 * x' * y
";
    let r = exact(src);
    assert_eq!(r.len(), 3);
    for f in &r {
        assert_eq!(f.verdict, ExactVerdict::Certified, "{:?}", f.reason);
    }
    // and without its override the reading is refuted
    let bare = src.replace(" with ddt(x) = y", "");
    let r = exact(&bare);
    assert_eq!(r[2].verdict, ExactVerdict::RefutedExactly);
    let bare = src.replace(" with x const", "");
    assert_eq!(exact(&bare)[1].verdict, ExactVerdict::RefutedExactly);
    // a rate of the wrong shape is refused when the file is loaded (so the field never
    // sees one)
    let bad = src.replace("with ddt(x) = y", "with ddt(x) = y'");
    let e = load_text("b.hauv", &bad).unwrap_err().to_string();
    assert!(
        e.contains("shape mismatch in with ddt(x) =: 3-vector vs 1×3 matrix"),
        "{e}"
    );
}

#[test]
fn verdicts_are_named_as_reports_print_them() {
    use ExactVerdict::*;
    let all = [
        Certified,
        RefutedExactly,
        NotRational,
        NotApplicable,
        Undecided,
        InexactInput,
        NotCertifiable,
    ];
    let names: Vec<&str> = all.iter().map(|v| v.name()).collect();
    assert_eq!(
        names,
        [
            "certified",
            "refuted-exactly",
            "not-rational",
            "not-applicable",
            "undecided",
            "inexact-input",
            "not-certifiable"
        ]
    );
    let q: Vec<bool> = all.iter().map(|v| v.qualifies()).collect();
    assert_eq!(q, [true, true, false, false, true, true, true]);
}

#[test]
fn inequality_assumptions_are_counted_as_ignored_and_equalities_refuse_the_claim() {
    let r = exact(
        "symbol a : scalar in [1, 2]\nclaim i \"i\": a * a = a * a\n  assume a > 1.5\n  assume a < 1.9\n",
    );
    assert_eq!(
        (r[0].verdict, r[0].ignored_assumptions),
        (ExactVerdict::Certified, 2)
    );
    let r = exact("symbol a : scalar in [1, 2]\nclaim e \"e\": a * a = a * a\n  assume a = 1.5\n");
    assert_eq!(r[0].verdict, ExactVerdict::NotApplicable);
    assert!(
        r[0].reason
            .as_deref()
            .unwrap()
            .starts_with("an equality `assume`")
    );
    let r = exact("symbol a : scalar in [1, 2]\nclaim n \"n\": a <= a + 1\n");
    assert_eq!(r[0].verdict, ExactVerdict::NotApplicable);
    assert_eq!(
        r[0].reason.as_deref(),
        Some("an inequality: GF(p) has no order")
    );
}

/// A denominator of degree D leaves p − D field values where it does not vanish: the bound
/// per point is degree / (p − D), p ≥ 2^60, visible once D is a sizeable fraction of p.
#[test]
fn the_bound_counts_the_denominators_degree() {
    let t = squarings(56) + "claim q \"q\": l56 / l56 = 1\n";
    let r = exact(&t);
    assert_eq!(r[0].verdict, ExactVerdict::Certified, "{:?}", r[0].reason);
    // the quotient's denominator, and the circle's 1 + t² of the one entry where the prime
    // is 1 mod 4
    assert!((1 << 56..=(1 << 56) + 2).contains(&r[0].divisor_degree));
    let p = 2f64.powi(60);
    let per_point = (r[0].degree as f64).log2() - (p - r[0].divisor_degree as f64).log2();
    // D = p/16 costs log2(16/15) ≈ 0.093 bits a point against the bound with D = 0:
    // 56 − 59.907 = −3.907 instead of −4, so 26 points instead of 25
    let deg = (r[0].degree as f64).log2();
    assert!(
        per_point > deg - 60.0 && per_point < deg - 59.9,
        "{per_point}"
    );
    assert_eq!(r[0].points, 26);
    let points = (-100.0 / per_point).ceil() as usize;
    assert_eq!(r[0].points, points.max(2));
    assert!((r[0].log2_error.unwrap() - per_point * points as f64).abs() < 1e-9);
}

#[test]
fn the_printed_bound_is_rounded_towards_the_weaker_statement() {
    // degree 3: (3/2^60)² = 2^-116.83 is established; "≤ 2^-117" would claim more than that
    let r = exact(
        "symbol a : scalar in [1, 2]\nsymbol b : scalar in [1, 2]\nsymbol c : scalar in [1, 2]\nclaim t \"t\": a * b * c = c * b * a\n",
    );
    assert_eq!(
        (r[0].verdict, r[0].degree, r[0].points),
        (ExactVerdict::Certified, 3, 2)
    );
    let l = r[0].log2_error.unwrap();
    let p = 2f64.powi(60);
    // the established exponent, computed apart from the checker's own formula
    assert!((l - 2.0 * (3.0f64 / p).log2()).abs() < 1e-9, "{l}");
    assert!(l > -117.0 && l < -116.0, "{l}");
    assert_eq!(r[0].bound_text(), "≤ 2^-116");
    // and at the edges: an integer exponent prints as itself, a fraction rounds up
    let at = |l: f64| {
        ExactResult {
            log2_error: Some(l),
            ..r[0].clone()
        }
        .bound_text()
    };
    assert_eq!(at(-100.0), "≤ 2^-100");
    assert_eq!(at(-100.4), "≤ 2^-100");
    assert_eq!(at(-100.999), "≤ 2^-100");
    assert_eq!(at(-101.0), "≤ 2^-101");
}
