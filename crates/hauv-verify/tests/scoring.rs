//! The float checker's bookkeeping, value by value: the relative residual of each relation
//! (=, ≤, ≥), scalars compared with every entry of a matrix, which term of a relation is NaN
//! or infinite, the counts (evaluated, rejected, marginal) over the chunks, readings with
//! their own `with` overrides, and the local search that finds a violation random samples
//! miss. Each expectation is worked out by hand from the claim.

use hauv_verify::{FloatResult, Outcome, Program, Settings, load_text, run};

fn check(header: &str, claims: &str, samples: usize) -> Vec<hauv_verify::ClaimReport> {
    let unit =
        load_text("s.hauv", &format!("{header}\n{claims}")).unwrap_or_else(|e| panic!("{e}"));
    let settings = Settings {
        samples,
        seed: 5,
        search_steps: 200,
        ..Default::default()
    };
    run(&Program { units: vec![unit] }, &settings, &[]).claims
}

fn printed(header: &str, claim: &str, samples: usize) -> FloatResult {
    check(header, &format!("claim t \"t\": {claim}\n"), samples)
        .remove(0)
        .printed
        .float
}

const A: &str = "symbol a : scalar varying in [1, 2]";
const X: &str = "symbol x : vec3 varying in [-2, 2]";

#[test]
fn residuals_are_the_difference_over_the_magnitudes() {
    // |2a − a| / (|2a| + |a|) = 1/3 at every a > 0, for = and for both inequalities
    for claim in ["2 * a = a", "2 * a <= a", "a >= 2 * a"] {
        let r = printed(A, claim, 64);
        assert_eq!(r.outcome, Outcome::Fails, "{claim}");
        // one rounding in each of a handful of operations
        assert!(
            (r.residual - 1.0 / 3.0).abs() < 1e-14,
            "{claim}: {}",
            r.residual
        );
    }
    // a true inequality's score is negative: (a − 2a)/(3a) = −1/3
    let r = printed(A, "a <= 2 * a", 64);
    assert_eq!(r.outcome, Outcome::Holds);
    assert!((r.residual + 1.0 / 3.0).abs() < 1e-14, "{}", r.residual);
}

#[test]
fn every_entry_of_a_matrix_relation_is_compared() {
    assert_eq!(printed(X, "x - x = 0 * x", 64).outcome, Outcome::Holds);
    // vectors that differ in their third entry alone: |x₃ − (x₃ + 1)| / (|x₃| + |x₃ + 1|)
    let r = printed(X, "x = x + [0; 0; 1]", 64);
    assert_eq!(r.outcome, Outcome::Fails, "{r:?}");
    assert_eq!(r.link, Some(0));
    // the worst sample has x₃ near −1/2: a score of at least 1/(|x₃| + |x₃ + 1|) ≥ 1/5 on
    // [−2, 2], and 1 at best (plus one rounding of the quotient, hence 1 + 1e-15)
    assert!(
        r.residual > 0.2 && r.residual <= 1.0 + 1e-15,
        "{}",
        r.residual
    );
}

#[test]
fn the_rejection_names_the_term_and_what_it_is() {
    // e^(1000 a) overflows; e^(1000 a) − e^(1000 a) is ∞ − ∞ = NaN
    let cases = [
        (
            "exp(1000 * a) = a",
            "term 1 of the relation is infinite (overflow) (entry 1)",
        ),
        (
            "a = exp(1000 * a)",
            "term 2 of the relation is infinite (overflow) (entry 1)",
        ),
        (
            "exp(1000 * a) - exp(1000 * a) = a",
            "term 1 of the relation is NaN (entry 1)",
        ),
        (
            "a = exp(1000 * a) - exp(1000 * a)",
            "term 2 of the relation is NaN (entry 1)",
        ),
        (
            "a <= a + 1 <= exp(1000 * a)",
            "term 3 of the relation is infinite (overflow)",
        ),
        // a finite value (a) whose magnitude estimate |1.5e308| + |1.5e308| + |a| overflowed
        (
            "1.5e308 - 1.5e308 + a = a",
            "term 1 of the relation is infinite (overflow)",
        ),
    ];
    for (claim, why) in cases {
        let r = printed(A, claim, 32);
        assert_eq!(r.outcome, Outcome::Inconclusive, "{claim}");
        assert_eq!((r.evaluated, r.rejected), (0, 32), "{claim}");
        let first = r.rejection.as_deref().unwrap_or("");
        assert!(first.contains(why), "{claim}: {first}");
    }
}

#[test]
fn every_sample_is_counted_once_over_the_chunks() {
    // 100 samples over 16 chunks of 7 (the last ones short or empty)
    for n in [1, 15, 16, 17, 100, 113] {
        let r = printed(A, "a + a = 2 * a", n);
        assert_eq!((r.evaluated, r.rejected, r.excluded), (n, 0, 0), "{n}");
        assert_eq!(r.outcome, Outcome::Holds);
    }
}

#[test]
fn relative_errors_between_rounding_and_failure_are_marginal() {
    // a relative error of 1e-10 (score 5e-11) is above the rounding estimate (2.3e-13) and
    // below the failure threshold (1e-8): every sample is marginal, in every chunk
    let r = printed(A, "a * (1 + 1e-10) = a", 100);
    assert_eq!(r.marginal, 100, "{r:?}");
    assert_eq!(r.evaluated, 100);
    let exact = printed(A, "a * 2 = a + a", 100);
    assert_eq!(exact.marginal, 0);
}

#[test]
fn readings_are_evaluated_with_their_own_overrides() {
    let hdr = format!("{X}\nlet n2(v) = v' * v");
    let claims = "claim c \"the rate of |x|²\": ddt(n2(x)) = 2 * x' * ddt(x)\n  reading \"x at rest\" with x const: ddt(n2(x)) = 0\n";
    let c = check(&hdr, claims, 64).remove(0);
    assert_eq!(c.printed.float.outcome, Outcome::Holds);
    assert_eq!(c.readings.len(), 1);
    // only with its override does the reading hold (ddt(x) = 0 there)
    assert_eq!(
        c.readings[0].float.outcome,
        Outcome::Holds,
        "{:?}",
        c.readings[0]
    );
    let without = printed(&hdr, "ddt(n2(x)) = 0", 64);
    assert_eq!(without.outcome, Outcome::Fails);
}

#[test]
fn the_local_search_finds_a_violation_random_samples_miss() {
    // |x|² ≥ 0.01 fails only within 0.1 of the origin: 200 uniform samples of [−2, 2]³
    // land there with probability 200 · (4π/3 · 0.1³)/64 ≈ 0.013, so it is the hill-climb
    // from the best samples that finds it (its steps count as evaluations)
    let r = printed(X, "x' * x >= 0.01", 200);
    assert_eq!(r.outcome, Outcome::Fails, "{r:?}");
    assert!(r.counterexample.is_some() && r.evaluated > 200);
    // a violation the samples find already (half of them here) is not searched for again
    let r = printed(A, "a <= 1.5", 64);
    assert_eq!((r.outcome, r.evaluated), (Outcome::Fails, 64));
    // and an equality that holds does not go searching
    assert_eq!(printed(X, "x' * x = x' * x", 200).outcome, Outcome::Holds);
}

#[test]
fn too_few_valid_samples_is_inconclusive_and_enough_is_not() {
    // `assume a > 1.95` keeps ~5 % of 400 samples, ~20 < MIN_VALID = 50
    let r = printed(A, "a + a = 2 * a\n  assume a > 1.95", 400);
    assert_eq!(r.outcome, Outcome::Inconclusive, "{r:?}");
    assert!(r.reason.as_deref().unwrap().starts_with("only "), "{r:?}");
    assert!(r.evaluated > 0 && r.evaluated < hauv_verify::MIN_VALID);
    // fewer samples asked than MIN_VALID: all of them valid is enough
    let r = printed(A, "a + a = 2 * a", 7);
    assert_eq!((r.outcome, r.evaluated), (Outcome::Holds, 7));
}

#[test]
fn constant_expressions_fold_to_their_value() {
    use hauv_verify::eval::constant;
    let unit = load_text(
        "k.hauv",
        "symbol a : scalar\nclaim k \"k\": 1 + 2 = 5 - 2 = 6 / 2 = -(-pi) - pi + 3 = sqrt(9) = exp(0) * 3 = a\n",
    )
    .unwrap();
    let terms = &unit.claims[0].printed.relation.terms;
    let values: Vec<Option<f64>> = terms.iter().map(constant).collect();
    assert_eq!(
        values,
        vec![
            Some(3.0),
            Some(3.0),
            Some(3.0),
            Some(3.0),
            Some(3.0),
            Some(3.0),
            None
        ]
    );
}

#[test]
fn exactly_a_tenth_rejected_is_still_conclusive() {
    // 0 · e^(1000 (a − c)) is 0 while 1000 (a − c) < ln(f64::MAX) ≈ 709.78 and 0 · ∞ = NaN
    // (rejected) above: bisect c until exactly n of 100 samples are rejected
    let with_rejected = |n: usize| {
        let (mut lo, mut hi) = (0.2f64, 1.3f64); // every sample rejected at lo, none at hi
        for _ in 0..60 {
            let c = 0.5 * (lo + hi);
            let r = printed(A, &format!("a = a + 0 * exp(1000 * (a - {c}))"), 100);
            match r.rejected.cmp(&n) {
                std::cmp::Ordering::Equal => return r,
                std::cmp::Ordering::Greater => lo = c,
                std::cmp::Ordering::Less => hi = c,
            }
        }
        panic!("100 distinct samples: some threshold rejects exactly {n}");
    };
    // at MAX_REJECTED = 10 % the claim is still decided
    let r = with_rejected(10);
    assert_eq!((r.evaluated, r.rejected), (90, 10));
    assert_eq!(r.outcome, Outcome::Holds, "{r:?}");
    // one more rejected sample is over the bound
    let r = with_rejected(11);
    assert_eq!(r.outcome, Outcome::Inconclusive, "{r:?}");
    assert!(
        r.reason
            .as_deref()
            .unwrap()
            .starts_with("11 of 100 samples rejected, more than 10 %"),
        "{r:?}"
    );
}

#[test]
fn only_one_argument_calls_fold() {
    // `sqrt` and `exp` fold with one argument; any other arity is left to the evaluator
    use hauv_verify::ast::Expr;
    use hauv_verify::eval::constant;
    let unit = load_text("k.hauv", "symbol a : scalar\nclaim k \"k\": sqrt(4) = a\n").unwrap();
    let Expr::Call(_, args, span) = &unit.claims[0].printed.relation.terms[0] else {
        panic!("a call");
    };
    assert_eq!(
        constant(&unit.claims[0].printed.relation.terms[0]),
        Some(2.0)
    );
    let two = Expr::Call(
        "sqrt".into(),
        vec![args[0].clone(), args[0].clone()],
        span.clone(),
    );
    assert_eq!(constant(&two), None);
    let none = Expr::Call("exp".into(), vec![], span.clone());
    assert_eq!(constant(&none), None);
}
