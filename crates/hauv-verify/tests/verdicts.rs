//! Honest verdicts: what cannot be evaluated is `inconclusive` (with the reason), never
//! `fails` or `holds`; a strict inequality that ties within rounding is undecided; residuals
//! are never infinite; the evidence lint catches tautologies.

use hauv_verify::evidence::Evidence;
use hauv_verify::{FAIL, MAX_REJECTED, Outcome, Program, Settings, load_text, run};

fn report(text: &str, samples: usize) -> hauv_verify::Report {
    let unit = load_text("t.hauv", text).unwrap_or_else(|e| panic!("{e}"));
    run(
        &Program { units: vec![unit] },
        &Settings {
            samples,
            seed: 3,
            search_steps: 100,
            ..Default::default()
        },
        &[],
    )
}

fn one(header: &str, claim: &str) -> hauv_verify::ClaimReport {
    report(&format!("{header}\nclaim t \"test\": {claim}\n"), 400)
        .claims
        .remove(0)
}

const A: &str = "symbol a : scalar varying in [1, 2]";

#[test]
fn nan_everywhere_is_inconclusive_not_fails() {
    for claim in ["sqrt(-a) = 0", "(a - a) / (a - a) = 1"] {
        let c = one(A, claim);
        assert_eq!(c.printed.float.outcome, Outcome::Inconclusive, "{claim}");
        assert_eq!(c.verdict(), hauv_verify::Verdict::Inconclusive, "{claim}");
        let why = c.printed.float.reason.as_deref().unwrap();
        assert!(why.contains("every sample was rejected"), "{claim}: {why}");
        assert!(why.contains("NaN"), "{claim}: {why}");
        assert_eq!(c.printed.float.evaluated, 0);
        assert_eq!(c.printed.float.rejected, 400);
        assert!(c.printed.float.counterexample.is_none(), "{claim}");
    }
}

#[test]
fn overflow_is_rejected_and_the_residual_stays_finite() {
    let c = one(A, "a * 1e300 * 1e300 = a");
    assert_eq!(c.printed.float.outcome, Outcome::Inconclusive);
    assert!(
        c.printed
            .float
            .reason
            .as_deref()
            .unwrap()
            .contains("overflow")
    );
    // no residual at all rather than an infinite one, and no null in JSON
    let r = report(&format!("{A}\nclaim t \"x\": a * 1e300 * 1e300 = a\n"), 100);
    let j = r.json();
    assert!(!j.to_string().contains("null"), "{j}");
    assert!(j[0].get("residual").is_none(), "{j}");
    assert_eq!(r.claims[0].verdict(), hauv_verify::Verdict::Inconclusive);
}

#[test]
fn a_stated_fraction_of_rejections_makes_it_inconclusive() {
    // sqrt of a negative number for half of the samples: a true identity where it is defined,
    // but too much is rejected to call it established
    let c = one(
        "symbol a : scalar varying in [-1, 1]",
        "sqrt(a) * sqrt(a) = a",
    );
    assert_eq!(c.printed.float.outcome, Outcome::Inconclusive);
    let frac = c.printed.float.rejected as f64
        / (c.printed.float.rejected + c.printed.float.evaluated) as f64;
    assert!(frac > MAX_REJECTED, "{frac}");
    assert!(
        c.printed
            .float
            .reason
            .as_deref()
            .unwrap()
            .contains("more than 10 %"),
        "{:?}",
        c.printed.float.reason
    );
    // a few rejections (≈ 0.5 %) are reported but do not change the verdict
    let c = one(
        "symbol a : scalar varying in [-0.01, 2]",
        "sqrt(a) * sqrt(a) = a",
    );
    assert_eq!(
        c.printed.float.outcome,
        Outcome::Holds,
        "{:?}",
        c.printed.float.reason
    );
    assert!(c.printed.float.rejected > 0);
    assert_eq!(c.printed.float.reason, None);
    // a real failure wins over rejections: the counterexample is definitive
    let c = one(
        "symbol a : scalar varying in [-1, 1]",
        "sqrt(a) * sqrt(a) = 2 * a",
    );
    assert_eq!(c.printed.float.outcome, Outcome::Fails);
    assert!(c.printed.float.counterexample.is_some());
}

#[test]
fn assumptions_exclude_samples_without_rejecting_them() {
    let c = one(
        "symbol a : scalar varying in [-1, 1]",
        "sqrt(a) * sqrt(a) = a\n  assume a > 0",
    );
    assert_eq!(
        c.printed.float.outcome,
        Outcome::Holds,
        "{:?}",
        c.printed.float.reason
    );
    assert_eq!(c.printed.float.rejected, 0);
    assert!(
        c.printed.float.excluded > 100,
        "{}",
        c.printed.float.excluded
    );
    // an assumption nothing satisfies: inconclusive, and it says so
    let c = one(A, "a = 2 * a\n  assume a > 5");
    assert_eq!(c.printed.float.outcome, Outcome::Inconclusive);
    assert!(
        c.printed
            .float
            .reason
            .as_deref()
            .unwrap()
            .contains("no sample satisfied the assumptions")
    );
}

#[test]
fn one_rule_for_strict_inequalities() {
    // a tie within rounding cannot establish `<`, and cannot refute it either
    let c = one(A, "a - a < 0");
    assert_eq!(c.printed.float.outcome, Outcome::Inconclusive);
    assert!(c.printed.float.ties >= 400, "{} ties", c.printed.float.ties); // every random sample ties
    assert!(
        c.printed
            .float
            .reason
            .as_deref()
            .unwrap()
            .contains("tie within rounding")
    );
    // beyond the failure threshold it fails, as any relation does
    let c = one(A, "a < 0");
    assert_eq!(c.printed.float.outcome, Outcome::Fails);
    assert!(c.printed.float.residual > FAIL);
    // clearly true: holds
    assert_eq!(one(A, "0 < a").printed.float.outcome, Outcome::Holds);
    // the non-strict form of the tie holds
    assert_eq!(one(A, "a - a <= 0").printed.float.outcome, Outcome::Holds);
}

#[test]
fn the_lint_flags_a_tautology_and_overrides_the_declared_level() {
    let text = "
symbol a : vec3 varying in ball(1)
symbol b : vec3 varying in ball(1)
let c = a ^ b
let f(x, y) = x ^ y
claim taut \"same after expansion\": c = f(a, b)
  evidence independent \"claimed, but the sides are one expression\"
claim real \"two computations\": a ^ b = S(a) * b
  evidence independent
claim swapped \"not the same expression\": c = -f(b, a)
  evidence consistency
";
    let r = report(text, 200);
    let taut = &r.claims[0];
    assert_eq!(taut.declared.as_ref().unwrap().0, Evidence::Independent);
    assert_eq!(taut.evidence(), Some(Evidence::ByConstruction));
    assert_eq!(taut.lint.len(), 1, "{:?}", taut.lint);
    assert!(taut.full_note().contains("lint"));
    assert_eq!(r.claims[1].evidence(), Some(Evidence::Independent));
    assert!(r.claims[1].lint.is_empty());
    assert_eq!(r.claims[2].evidence(), Some(Evidence::Consistency));
    assert!(r.claims[2].lint.is_empty());
    let t = r.tally();
    assert_eq!(t.linted, 1);
    assert_eq!(t.by_evidence[3], ("by-construction", 1));
    let json = r.json();
    assert_eq!(json[0]["evidence"], "by-construction");
    assert_eq!(json[0]["declared_evidence"], "independent");
}

#[test]
fn evidence_levels_parse_and_bad_ones_are_reported() {
    for (word, level) in [
        ("independent", Evidence::Independent),
        ("consistency", Evidence::Consistency),
        ("generic", Evidence::Generic),
        ("by-construction", Evidence::ByConstruction),
    ] {
        let text = format!("{A}\nclaim t \"x\": a = a\n  evidence {word}\n");
        let u = load_text("t.hauv", &text).unwrap();
        assert_eq!(u.claims[0].evidence.as_ref().unwrap().0, level);
    }
    let e = load_text(
        "t.hauv",
        &format!("{A}\nclaim t \"x\": a = a\n  evidence strong\n"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("t.hauv:3:") && e.contains("expected one of"),
        "{e}"
    );
    let e = load_text(
        "t.hauv",
        &format!("{A}\nclaim t \"x\": a = a\n  evidence generic\n  evidence generic\n"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("twice"), "{e}");
}

/// The verdict names the reports and the JSON carry are the documented three, each for its
/// outcome: a corrected form that holds, one that fails and one that cannot be evaluated.
#[test]
fn a_corrected_forms_verdict_is_named_for_its_outcome() {
    for (corrected, name, outcome) in [
        ("a + a = 2 * a", "holds", Outcome::Holds),
        ("a + a = 3 * a", "fails", Outcome::Fails),
        ("sqrt(-a) = 0", "inconclusive", Outcome::Inconclusive),
    ] {
        let c = one(A, &format!("a * a = a\n  corrected: {corrected}"));
        assert_eq!(c.corrected.as_ref().map(|f| f.float.outcome), Some(outcome));
        assert_eq!(c.corrected_verdict(), Some(name), "{corrected}");
        assert_eq!(outcome.name(), name);
    }
}

/// The claim verdicts that are more than the printed form's outcome: a failing form that a
/// reading repairs holds under that reading (and does not fail), a form that holds but uses a
/// failing step rests on it (and is not counted as holding), and a failure no reading
/// repairs fails; a claim no sample can reach is inconclusive. The summary counts each.
#[test]
fn readings_and_failing_steps_name_the_verdict() {
    use hauv_verify::Verdict;
    let src = "symbol x : vec3 in [-2, 2]
claim read \"t\": x + x = 3 * x
  reading \"doubled\": x + x = 2 * x
claim base \"t\": x = 2 * x
claim top \"t\": x = x
  uses base
claim free \"t\": x = x
  uses read
claim none \"t\": x = x
  assume x[1] > 3
";
    let r = report(src, 100);
    let v: Vec<Verdict> = r.claims.iter().map(|c| c.verdict()).collect();
    assert_eq!(
        v,
        vec![
            Verdict::HoldsUnderReading("doubled".into()),
            Verdict::Fails,
            Verdict::RestsOnFailing(vec!["base".into()]),
            Verdict::Holds,        // `read` does not fail: it holds under a reading
            Verdict::Inconclusive, // no sample satisfies the assumption
        ]
    );
    assert!(!r.claims[0].fails() && r.claims[1].fails());
    assert_eq!(
        r.claims[0]
            .holding_reading()
            .map(|f| f.form.to_string())
            .as_deref(),
        Some("doubled")
    );
    let t = r.tally();
    assert_eq!(
        (
            t.claims,
            t.holds,
            t.holds_under_reading,
            t.rests_on_failing,
            t.fails,
            t.fails_with_holding_correction,
            t.inconclusive
        ),
        (5, 1, 1, 1, 1, 0, 1)
    );
}

/// A claim's note counts the samples above the rounding estimate but below the failure
/// threshold, and only when there are some: `a = a·(1 + 10⁻¹²)` (relative residual ≈ 5·10⁻¹³,
/// above 1024 ε, below 10⁻⁸) holds with every sample marginal; `a + a = 2a` has no note.
#[test]
fn marginal_samples_are_noted_when_there_are_some() {
    let src = "symbol a : scalar in [1, 2]
claim near \"t\": a = a * (1 + 0.000000000001)
claim exact \"t\": a + a = 2 * a
";
    let r = report(src, 100);
    let (near, exact) = (&r.claims[0], &r.claims[1]);
    assert_eq!(near.printed.float.outcome, Outcome::Holds);
    assert_eq!(near.printed.float.marginal, 100);
    assert_eq!(
        near.full_note(),
        "100 sample(s) of the printed form above the rounding estimate but below 1e-8"
    );
    assert_eq!(exact.printed.float.marginal, 0);
    assert_eq!(exact.full_note(), "");
}
