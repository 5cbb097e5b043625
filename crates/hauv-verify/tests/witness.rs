//! Refutation by certificate: a certified witness refutes a strict inequality it contradicts,
//! and nothing else does — a wrong witness must not refute.

use hauv_verify::{Settings, load_text, load_texts, report::run};

const HEAD: &str = "
symbol a : scalar in [1, 2]
symbol b : scalar in [1, 2]
symbol w : vec2 in ball(1)
symbol x : vec3 in [-2, 2]
symbol y : vec3 in [-2, 2]
let A = [a, a; a, a]
let B = [a, 0; 0, b]
";

/// The claim `c`'s certificate outcome and verdict in a file of HEAD plus `body`.
fn cert(body: &str) -> (Option<Result<String, String>>, String) {
    let prog =
        load_texts(&[("w.hauv", &format!("{HEAD}{body}"))]).unwrap_or_else(|e| panic!("{e}"));
    let r = run(
        &prog,
        &Settings {
            samples: 200,
            ..Default::default()
        },
        &[],
    );
    let c = r.claims.iter().find(|c| c.id == "c").unwrap();
    (
        c.certificate.clone().map(|(_, r)| r),
        c.verdict().to_string(),
    )
}

fn refuted(body: &str) -> String {
    match cert(body) {
        (Some(Ok(why)), v) => {
            assert_eq!(v, "fails (refuted by certificate)");
            why
        }
        other => panic!("{body}: not refuted: {other:?}"),
    }
}

fn not_refuted(body: &str) -> String {
    match cert(body) {
        (Some(Err(why)), v) => {
            assert_ne!(v, "fails (refuted by certificate)");
            why
        }
        other => panic!("{body}: {other:?}"),
    }
}

#[test]
fn a_certified_null_vector_refutes_positive_definiteness() {
    let why = refuted(
        "claim c \"A ≻ 0\": min_eig(A) > 0\n  refuted_by n\nclaim n \"null\": A * [w[1]; -w[1]] = zeros(2, 1)\n",
    );
    assert!(why.contains("null vector") && why.contains("`n`"), "{why}");
    // ≥ c with c > 0 is contradicted too
    refuted(
        "claim c \"A ≽ 1\": min_eig(A) >= 1\n  refuted_by n\nclaim n \"null\": A * [w[1]; -w[1]] = zeros(2, 1)\n",
    );
}

#[test]
fn a_wrong_witness_does_not_refute() {
    // the witness is false (not certified): A·(w1, w1) ≠ 0
    let why = not_refuted(
        "claim c \"A ≻ 0\": min_eig(A) > 0\n  refuted_by n\nclaim n \"not null\": A * [w[1]; w[1]] = zeros(2, 1)\n",
    );
    assert!(
        why.contains("refuted-exactly") && why.contains("not certified"),
        "{why}"
    );
    // a null vector of another matrix
    let why = not_refuted(
        "claim c \"B ≻ 0\": min_eig(B) > 0\n  refuted_by n\nclaim n \"null of A\": A * [w[1]; -w[1]] = zeros(2, 1)\n",
    );
    assert!(why.contains("is not the claim's"), "{why}");
    // v ≡ 0 is certified but shows nothing
    let why = not_refuted(
        "claim c \"A ≻ 0\": min_eig(A) > 0\n  refuted_by n\nclaim n \"zero\": A * [0 * w[1]; 0 * w[1]] = zeros(2, 1)\n",
    );
    assert!(why.contains("is zero"), "{why}");
    // λ_min ≥ 0 is not contradicted by a null vector
    let why = not_refuted(
        "claim c \"A ≽ 0\": min_eig(A) >= 0\n  refuted_by n\nclaim n \"null\": A * [w[1]; -w[1]] = zeros(2, 1)\n",
    );
    assert!(why.contains("no rule applies"), "{why}");
    // a right side that is not a literal zero
    let why = not_refuted(
        "claim c \"A ≻ 0\": min_eig(A) > 0\n  refuted_by n\nclaim n \"null\": A * [w[1]; -w[1]] = 0 * [w[1]; w[1]]\n",
    );
    assert!(why.contains("literal zero"), "{why}");
    // an assumption on the claim
    let why = not_refuted(
        "claim c \"A ≻ 0\": min_eig(A) > 0\n  assume a > 1.5\n  refuted_by n\nclaim n \"null\": A * [w[1]; -w[1]] = zeros(2, 1)\n",
    );
    assert!(why.contains("assume"), "{why}");
}

#[test]
fn a_certified_identity_refutes_a_strict_inequality_between_its_sides() {
    let why =
        refuted("claim c \"c\": x' * y > y' * x\n  refuted_by n\nclaim n \"n\": x' * y = y' * x\n");
    assert!(why.contains("identity"), "{why}");
    // the sides swapped, and < instead of >
    refuted("claim c \"c\": y' * x < x' * y\n  refuted_by n\nclaim n \"n\": x' * y = y' * x\n");
    // the identity satisfies a non-strict inequality: no refutation
    not_refuted(
        "claim c \"c\": x' * y >= y' * x\n  refuted_by n\nclaim n \"n\": x' * y = y' * x\n",
    );
    // other sides: no refutation
    not_refuted("claim c \"c\": x' * x > y' * x\n  refuted_by n\nclaim n \"n\": x' * y = y' * x\n");
}

#[test]
fn the_witness_is_another_claim_of_the_same_file() {
    for (w, what) in [("c", "itself"), ("nowhere", "unknown")] {
        let src = format!("{HEAD}claim c \"c\": min_eig(A) > 0\n  refuted_by {w}\n");
        let e = load_text("w.hauv", &src).unwrap_err().to_string();
        assert!(
            e.contains("w.hauv:10:14") && e.contains("expected another claim of this file"),
            "{what}: {e}"
        );
    }
    let src = format!(
        "{HEAD}claim c \"c\": min_eig(A) > 0\n  refuted_by n\n  refuted_by n\nclaim n \"n\": A = A\n"
    );
    let e = load_text("w.hauv", &src).unwrap_err().to_string();
    assert!(e.contains("names two witnesses"), "{e}");
}
