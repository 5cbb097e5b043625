//! The evaluator at its edges: indexing (a column vector and a row vector by one index, a
//! matrix by two, a matrix by one is an error) and the nesting bound through `let`s, at
//! exactly MAX_EVAL_DEPTH and one beyond.

use hauv_verify::eval::Env;
use hauv_verify::limits::{MAX_EVAL_DEPTH, with_eval_stack};
use hauv_verify::load_text;
use hauv_verify::sample::{draw_sample, rng_for};
use hauv_verify::value::Value;

#[test]
fn vectors_take_one_index_and_matrices_two() {
    const SRC: &str = "symbol x : vec3 in [-2, 2]
symbol A : mat3 in [-1, 1]
claim i \"indexing\": x[2] = x'[2] = A[2, 3] = A'[3, 2]
";
    let unit = load_text("i.hauv", SRC).unwrap();
    let s = draw_sample(&mut rng_for(2, "i"), &unit.symbols);
    let env: Env<'_, Value> = Env::new(&s, &unit.lets);
    let t = &unit.claims[0].printed.relation.terms;
    let get = |k: usize| env.eval(&t[k]).map(|v| v.re());
    let (x, a) = (s["x"].re(), s["A"].re());
    assert_eq!(get(0).unwrap(), vec![x[1]]);
    assert_eq!(get(1).unwrap(), vec![x[1]]); // the row vector x' by one index
    assert_eq!(get(2).unwrap(), vec![a[3 + 2]]); // row-major: row 2, column 3
    assert_eq!(get(3).unwrap(), vec![a[3 + 2]]);
    // a matrix by one index is refused when the file is loaded, at its place
    let bad = SRC.replace("A'[3, 2]", "A[2]");
    let e = load_text("i.hauv", &bad).unwrap_err().to_string();
    assert!(
        e.contains("i.hauv:3:") && e.contains("index a 3×3 matrix with [i, j]"),
        "{e}"
    );
    // beyond the last row or the last column, whichever of the two
    for (idx, rc) in [
        ("x[4]", "(4, 1)"),
        ("A[4, 1]", "(4, 1)"),
        ("A[1, 4]", "(1, 4)"),
        ("x'[4]", "(1, 4)"),
    ] {
        let bad = SRC.replace("x'[2]", idx);
        let e = load_text("i.hauv", &bad).unwrap_err().to_string();
        assert!(e.contains(&format!("index {rc} outside")), "{idx}: {e}");
    }
    // an index is a whole number ≥ 1: not 0, not 1.5, not a vector
    for idx in ["x[0]", "x[1.5]", "x[-1]", "A[x, 1]"] {
        let bad = SRC.replace("x'[2]", idx);
        let e = load_text("i.hauv", &bad).unwrap_err().to_string();
        assert!(
            e.contains("an index must be a whole number ≥ 1"),
            "{idx}: {e}"
        );
    }
}

#[test]
fn let_chains_nest_up_to_the_bound_and_no_further() {
    // evaluating l_n: the body of l_k is evaluated at depth n − k + 1, so the symbol at the
    // bottom (the body of l_0) is at depth n + 1
    let chain = |n: usize| {
        let mut t = String::from("symbol a : scalar in [1, 2]\nlet l0 = a\n");
        for i in 1..=n {
            t.push_str(&format!("let l{i} = l{}\n", i - 1));
        }
        t.push_str(&format!("claim c \"c\": l{n} = a\n"));
        t
    };
    // loading already evaluates every claim once (shapes), so the bound shows there
    let at = |n: usize| {
        with_eval_stack(move || {
            let unit = load_text("d.hauv", &chain(n)).map_err(|e| e.to_string())?;
            let s = draw_sample(&mut rng_for(3, "d"), &unit.symbols);
            let env: Env<'_, Value> = Env::new(&s, &unit.lets);
            env.eval(&unit.claims[0].printed.relation.terms[0])
                .map(|v| v.re()[0] == s["a"].re()[0])
                .map_err(|e| e.to_string())
        })
    };
    assert_eq!(at(MAX_EVAL_DEPTH - 1), Ok(true));
    let e = at(MAX_EVAL_DEPTH).unwrap_err();
    assert!(
        e.contains(&format!("deeper than {MAX_EVAL_DEPTH} levels")),
        "{e}"
    );
}

#[test]
fn sums_run_from_their_first_index_to_their_last_up_to_the_bound() {
    use hauv_verify::limits::MAX_SUM_TERMS;
    let value = |from: usize, to: usize| {
        let src = format!(
            "symbol a : scalar in [1, 2]\nclaim s \"s\": sum(i = {from}..{to}, i * a) = a\n"
        );
        load_text("s.hauv", &src).and_then(|unit| {
            let s = draw_sample(&mut rng_for(4, "s"), &unit.symbols);
            let env: Env<'_, Value> = Env::new(&s, &unit.lets);
            let v = env.eval(&unit.claims[0].printed.relation.terms[0])?;
            Ok(v.re()[0] / s["a"].re()[0])
        })
    };
    // Σ_{i=3}^{7} i = 25; one term; exactly MAX_SUM_TERMS terms (Σ i = n(n+1)/2)
    assert_eq!(value(3, 7).unwrap(), 25.0);
    assert_eq!(value(4, 4).unwrap(), 4.0);
    let n = MAX_SUM_TERMS as f64;
    // rounding: 10⁴ additions, each off by at most ε · 10⁸ (the partial sums, times a ≤ 2)
    let exact = n * (n + 1.0) / 2.0;
    assert!((value(1, MAX_SUM_TERMS).unwrap() - exact).abs() < 1e4 * f64::EPSILON * 1e8);
    // one more is refused, and so is an empty sum
    let e = value(1, MAX_SUM_TERMS + 1).unwrap_err().to_string();
    assert!(
        e.contains(&format!("more than {MAX_SUM_TERMS} terms")),
        "{e}"
    );
    let e = value(3, 1).unwrap_err().to_string();
    assert!(e.contains("empty sum 3..1"), "{e}");
}

/// The nesting bound counts function calls and sum bodies too: a call's body is one level
/// below the call, a sum's body one below the sum.
#[test]
fn function_calls_and_sum_bodies_count_towards_the_nesting_bound() {
    let outcome = |src: String| {
        with_eval_stack(move || {
            load_text("d.hauv", &src)
                .map(|_| ())
                .map_err(|e| e.to_string())
        })
    };
    let deeper = |r: Result<(), String>| {
        r.unwrap_err()
            .contains(&format!("deeper than {MAX_EVAL_DEPTH} levels"))
    };
    // f_k(x) = f_{k−1}(x), f_0(x) = x: evaluating f_n(a), the body of f_0 is at depth n + 1
    let calls = |n: usize| {
        let mut t = String::from("symbol a : scalar in [1, 2]\nlet f0(x) = x\n");
        for i in 1..=n {
            t.push_str(&format!("let f{i}(x) = f{}(x)\n", i - 1));
        }
        t + &format!("claim c \"c\": f{n}(a) = a\n")
    };
    assert_eq!(outcome(calls(MAX_EVAL_DEPTH - 1)), Ok(()));
    assert!(deeper(outcome(calls(MAX_EVAL_DEPTH))));
    // l_0 = sum(i = 1..1, −a) under n lets: the sum at depth n + 1, its body −a at n + 2 and
    // the a inside it at n + 3 (its bounds only at n + 2)
    let sums = |n: usize| {
        let mut t = String::from("symbol a : scalar in [1, 2]\nlet l0 = sum(i = 1..1, -a)\n");
        for i in 1..=n {
            t.push_str(&format!("let l{i} = l{}\n", i - 1));
        }
        t + &format!("claim c \"c\": l{n} = -a\n")
    };
    assert_eq!(outcome(sums(MAX_EVAL_DEPTH - 3)), Ok(()));
    assert!(deeper(outcome(sums(MAX_EVAL_DEPTH - 2))));
}

#[test]
fn block_matrices_are_assembled_block_by_block_within_the_size_limit() {
    use hauv_verify::limits::MAX_DIM;
    const SRC: &str = "symbol x : vec3 in [-2, 2]
symbol A : mat3 in [-1, 1]
claim b \"blocks\": [A, x; x', 7] = [A, x; x', 7]
";
    let unit = load_text("b.hauv", SRC).unwrap();
    let s = draw_sample(&mut rng_for(5, "b"), &unit.symbols);
    let env: Env<'_, Value> = Env::new(&s, &unit.lets);
    let m = env.eval(&unit.claims[0].printed.relation.terms[0]).unwrap();
    let (x, a) = (s["x"].re(), s["A"].re());
    assert_eq!((m.rows, m.cols), (4, 4));
    let mut want = Vec::new();
    for i in 0..3 {
        want.extend_from_slice(&a[3 * i..3 * i + 3]);
        want.push(x[i]);
    }
    want.extend_from_slice(&x);
    want.push(7.0);
    assert_eq!(m.re(), want);
    // the bounds (21 blocks of 3 and one of 1 make 64): MAX_DIM wide or high is accepted,
    // one more is not
    assert_eq!(MAX_DIM, 64);
    let row = |last: &str| format!("[{}, {last}]", vec!["x'"; 21].join(", "));
    let col = |last: &str| format!("[{}; {last}]", vec!["x"; 21].join("; "));
    let load = |e: &str| {
        let src = format!("symbol x : vec3 in [-2, 2]\nclaim w \"w\": {e} = {e}\n");
        load_text("b.hauv", &src).map_err(|e| e.to_string())
    };
    assert_eq!(load(&row("1")).map(|_| ()), Ok(()));
    assert_eq!(load(&col("1")).map(|_| ()), Ok(()));
    let e = load(&row("[1, 1]")).unwrap_err();
    assert!(e.contains("65 wide exceeds the limit of 64"), "{e}");
    let e = load(&col("[1; 1]")).unwrap_err();
    assert!(e.contains("a 65 × 1 block matrix exceeds"), "{e}");
    // blocks must fit: equal rows side by side, equal columns stacked
    let bad = SRC.replace("[A, x; x', 7] = [A, x; x', 7]", "[A, x'] = [A, x']");
    let e = load_text("b.hauv", &bad).unwrap_err().to_string();
    assert!(e.contains("blocks side by side need equal rows"), "{e}");
    let bad = SRC.replace("[A, x; x', 7] = [A, x; x', 7]", "[A; x] = [A; x]");
    let e = load_text("b.hauv", &bad).unwrap_err().to_string();
    assert!(e.contains("stacked blocks need equal columns"), "{e}");
}

#[test]
fn operators_check_their_operands_shapes() {
    const SRC: &str = "symbol x : vec3 in [-2, 2]
symbol A : mat3 in [-1, 1]
symbol a : scalar in [1, 2]
claim ok \"shapes that fit\": A * x / a - x * a = A * x / a - a * x
";
    assert!(load_text("o.hauv", SRC).is_ok());
    for (expr, what) in [
        ("x + A", "in +: 3-vector vs 3×3 matrix"),
        ("x - A", "in -: 3-vector vs 3×3 matrix"),
        ("x' * A * A * x' * x", "in *: 1×3 matrix vs 1×3 matrix"),
        (
            "A / x",
            "in / (divisor must be a scalar): 3×3 matrix vs 3-vector",
        ),
        (
            "x ^ (A * x)'",
            "in ∧ (needs two 3-vectors): 3-vector vs 1×3 matrix",
        ),
        (
            "(A * x)' ^ x",
            "in ∧ (needs two 3-vectors): 1×3 matrix vs 3-vector",
        ),
    ] {
        let src = format!(
            "symbol x : vec3 in [-2, 2]\nsymbol A : mat3 in [-1, 1]\nclaim c \"c\": {expr} = {expr}\n"
        );
        let e = load_text("o.hauv", &src).unwrap_err().to_string();
        assert!(e.contains(what), "{expr}: {e}");
    }
}
