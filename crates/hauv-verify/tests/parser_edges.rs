//! The parser at its edges: the depth limit at exactly [`MAX_DEPTH`] (depth measured here by
//! walking the tree, not by the parser's own count), what an unknown item keyword is told, the
//! default domain of a symbol, and empty domains.

use hauv_verify::ast::{Domain, Expr};
use hauv_verify::limits::{MAX_DEPTH, MAX_DIM};
use hauv_verify::{parse_expr, parse_file};

/// The depth of an expression tree, a leaf counting one: computed from the tree itself.
fn depth(e: &Expr) -> usize {
    let below = match e {
        Expr::Num(..) | Expr::Var(..) => 0,
        Expr::Call(_, args, _) => args.iter().map(depth).max().unwrap_or(0),
        Expr::Bin(_, a, b, _) => depth(a).max(depth(b)),
        Expr::Neg(a, _) | Expr::Transpose(a, _) => depth(a),
        Expr::Index(a, idx, _) => idx.iter().map(depth).max().unwrap_or(0).max(depth(a)),
        Expr::Matrix(rows, _) => rows.iter().flatten().map(depth).max().unwrap_or(0),
        Expr::Sum { from, to, body, .. } => depth(from).max(depth(to)).max(depth(body)),
    };
    1 + below
}

fn too_deep(text: &str) -> bool {
    match parse_expr("edge.hauv", text) {
        Ok(_) => false,
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.contains(&format!("nested deeper than {MAX_DEPTH} levels")),
                "{msg}"
            );
            true
        }
    }
}

/// A chain of transposes and a chain of sums (neither recurses in the parser, so only the
/// tree's depth is limited): a tree of exactly `MAX_DEPTH` levels parses, one more is refused.
#[test]
fn a_tree_of_exactly_the_depth_limit_parses_and_one_more_level_does_not() {
    let primes = |k: usize| format!("x{}", "'".repeat(k));
    let at = parse_expr("edge.hauv", &primes(MAX_DEPTH - 1)).expect("at the limit");
    assert_eq!(depth(&at), MAX_DEPTH);
    assert!(too_deep(&primes(MAX_DEPTH)));

    let chain = |n: usize| vec!["x"; n].join(" + ");
    let at = parse_expr("edge.hauv", &chain(MAX_DEPTH)).expect("at the limit");
    assert_eq!(depth(&at), MAX_DEPTH);
    assert!(too_deep(&chain(MAX_DEPTH + 1)));
}

#[test]
fn an_unknown_item_keyword_is_told_the_three_keywords() {
    for text in ["clam c \"x\": x = x", "symbol x : scalar\nsymbl y : scalar"] {
        let err = parse_file("edge.hauv", text).unwrap_err().to_string();
        assert!(err.contains("expected `symbol`, `let` or `claim`"), "{err}");
    }
}

/// Without `in`, a symbol's entries are drawn from [−1, 1] (the crate docs' grammar says so).
#[test]
fn a_symbol_without_a_domain_samples_minus_one_to_one() {
    let f = parse_file("edge.hauv", "symbol x : vec3\nsymbol y : scalar in [0, 2]").unwrap();
    assert_eq!(f.symbols[0].domain, Domain::Interval(-1.0, 1.0));
    assert_eq!(f.symbols[1].domain, Domain::Interval(0.0, 2.0));
}

#[test]
fn an_empty_domain_is_refused_with_its_bounds() {
    for (text, expect) in [
        ("symbol x : scalar in [1, 0]", "empty interval [1, 0]"),
        ("symbol x : vec2 in box([0, 1], [1, 0])", "lo ≤ hi"),
        ("symbol x : vec2 in box([0, 1], [1])", "equal length"),
        ("symbol x : mat2 in spd(2, 1)", "bad bounds 2, 1 for spd"),
        ("symbol x : mat2 in spd(0, 1)", "bad bounds 0, 1 for spd"),
        ("symbol x : mat2 in diag(2, 1)", "bad bounds 2, 1 for diag"),
    ] {
        let err = parse_file("edge.hauv", text).unwrap_err().to_string();
        assert!(err.contains(expect), "{text}: {err}");
    }
    // a diagonal may hold zero and negative entries; an interval may be a point
    parse_file("edge.hauv", "symbol x : mat2 in diag(-1, 0)").unwrap();
    parse_file("edge.hauv", "symbol x : scalar in [1, 1]").unwrap();
}

/// Every nesting construct obeys one rule: a leaf is one level and each wrapping adds one, so
/// a leaf wrapped `MAX_DEPTH − 1` times in any one construct parses and once more is refused.
/// (Parentheses build no tree node, so this counts wrappings rather than walking the tree.)
#[test]
fn every_construct_nests_to_exactly_the_depth_limit() {
    let n = MAX_DEPTH - 1;
    let wrap =
        |open: &str, close: &str, k: usize| format!("{}x{}", open.repeat(k), close.repeat(k));
    type Build<'a> = Box<dyn Fn(usize) -> String + 'a>;
    let constructs: [(&str, Build<'_>); 9] = [
        ("parentheses", Box::new(|k| wrap("(", ")", k))),
        ("negation", Box::new(|k| wrap("-", "", k))),
        ("transpose", Box::new(|k| wrap("", "'", k))),
        ("call", Box::new(|k| wrap("f(", ")", k))),
        ("index", Box::new(|k| wrap("y[", "]", k))),
        ("trailing index", Box::new(|k| wrap("", "[1]", k))),
        ("matrix", Box::new(|k| wrap("[", "]", k))),
        ("cross", Box::new(|k| wrap("y ^ (", ")", k))),
        ("sum", Box::new(|k| wrap("sum(i = 1..2, ", ")", k))),
    ];
    for (name, build) in &constructs {
        assert!(
            parse_expr("edge.hauv", &build(n)).is_ok(),
            "{name}: {n} wrappings are within the limit"
        );
        assert!(too_deep(&build(n + 1)), "{name}: {} wrappings", n + 1);
    }
}

/// The nesting count is of one expression: negations spread over many claims (each one level
/// deep) never add up to the limit.
#[test]
fn nesting_does_not_accumulate_across_expressions() {
    let mut text = String::from("symbol x : scalar\n");
    for k in 0..3 * MAX_DEPTH {
        text.push_str(&format!("claim c{k} \"negation\": -x = -(x)\n"));
    }
    let f = parse_file("edge.hauv", &text).expect("shallow claims");
    assert_eq!(f.claims.len(), 3 * MAX_DEPTH);
}

/// A keyword is not a variable: it cannot stand where an expression is expected.
#[test]
fn a_keyword_is_not_an_expression() {
    for k in [
        "symbol", "let", "claim", "with", "because", "evidence", "uses",
    ] {
        let err = parse_expr("edge.hauv", &format!("x + {k}"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("expected an expression"), "{k}: {err}");
    }
}

const CLAIM: &str = "symbol x : scalar\nclaim c \"x\": x = x\n";

/// The clauses after a claim's relation each land in their own field; an unknown word there
/// is told the clause keywords.
#[test]
fn claim_clauses_land_in_their_fields() {
    let f = parse_file(
        "edge.hauv",
        &format!("{CLAIM}with x const\nbecause \"it is x\"\nevidence consistency \"same code\""),
    )
    .unwrap();
    let c = &f.claims[0];
    assert_eq!(c.with.len(), 1, "the `with` clause");
    assert_eq!(c.because.as_deref(), Some("it is x"));
    assert!(c.evidence.is_some());

    let err = parse_file("edge.hauv", &format!("{CLAIM}becuase \"typo\""))
        .unwrap_err()
        .to_string();
    assert!(err.contains("a claim clause"), "{err}");
}

/// `by-construction` is lexed as three tokens and glued back; a bare `by` is an unknown level.
#[test]
fn evidence_by_alone_is_an_unknown_level() {
    let f = parse_file("edge.hauv", &format!("{CLAIM}evidence by-construction")).unwrap();
    assert_eq!(
        f.claims[0].evidence.as_ref().unwrap().0.name(),
        "by-construction"
    );
    let err = parse_file("edge.hauv", &format!("{CLAIM}evidence by \"why\""))
        .unwrap_err()
        .to_string();
    assert!(err.contains("evidence level `by`"), "{err}");
}

/// A matrix literal of exactly `MAX_DIM` × `MAX_DIM` parses; one more row or column does not.
#[test]
fn a_matrix_literal_of_the_largest_size_parses() {
    let lit = |rows: usize, cols: usize| {
        let row = vec!["1"; cols].join(", ");
        format!("[{}]", vec![row; rows].join("; "))
    };
    match parse_expr("edge.hauv", &lit(MAX_DIM, MAX_DIM)).expect("the largest literal") {
        Expr::Matrix(rows, _) => {
            assert_eq!(rows.len(), MAX_DIM);
            assert!(rows.iter().all(|r| r.len() == MAX_DIM));
        }
        e => panic!("not a matrix: {e:?}"),
    }
    for (r, c) in [(MAX_DIM + 1, 1), (1, MAX_DIM + 1), (MAX_DIM + 1, MAX_DIM)] {
        let err = parse_expr("edge.hauv", &lit(r, c)).unwrap_err().to_string();
        assert!(err.contains("matrix literal larger than"), "{r}×{c}: {err}");
    }
}

/// `vec N` with a separate number: whole numbers from 1 to `MAX_DIM` only.
#[test]
fn a_vector_length_is_a_whole_number_in_range() {
    let f = parse_file("edge.hauv", "symbol v : vec 3").unwrap();
    assert_eq!((f.symbols[0].rows, f.symbols[0].cols), (3, 1));
    let top = format!("symbol v : vec {MAX_DIM}");
    assert_eq!(
        parse_file("edge.hauv", &top).unwrap().symbols[0].rows,
        MAX_DIM
    );
    for bad in ["2.5".to_string(), "0".into(), format!("{}", MAX_DIM + 1)] {
        let err = parse_file("edge.hauv", &format!("symbol v : vec {bad}"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("a vector length must be a whole number"),
            "{bad}: {err}"
        );
    }
}

/// Each operator and construct is one level above its deepest operand: around an operand one
/// level under the limit (a chain of transposes) it parses, around an operand at the limit it
/// is refused. (Wrapping alone cannot show this where parentheses are needed, as for `^`.)
#[test]
fn each_operator_is_one_level_above_its_deepest_operand() {
    let operand = |depth: usize| format!("x{}", "'".repeat(depth - 1));
    let templates = [
        "-#",
        "y ^ #",
        "# ^ y",
        "y + #",
        "# - y",
        "y * #",
        "# / y",
        "#'",
        "f(y, #)",
        "[y, #]",
        "[y; #]",
        "#[1]",
        "y[#]",
        "y[1, #]",
        "sum(i = 1..2, #)",
        "sum(i = 1..#, y)",
    ];
    for t in templates {
        let below = t.replace('#', &operand(MAX_DEPTH - 1));
        let at = t.replace('#', &operand(MAX_DEPTH));
        let e = parse_expr("edge.hauv", &below).unwrap_or_else(|e| panic!("{t}: {e}"));
        assert_eq!(depth(&e), MAX_DEPTH, "{t}");
        assert!(too_deep(&at), "{t}");
    }
}

/// A reading's name labels its verdict (`holds-under-reading-…`) and keys its samples' seed:
/// an empty one, `printed`, `corrected` or a name used twice in a claim is refused where it
/// is written, and any other name (a repeat in another claim included) is accepted.
#[test]
fn reading_names_are_distinct_from_each_other_and_from_the_other_forms() {
    let claim = |id: &str, readings: &[&str]| {
        let mut c = format!("claim {id} \"t\": x = x\n");
        for r in readings {
            c.push_str(&format!("  reading \"{r}\": x = x\n"));
        }
        c
    };
    let src = |body: String| format!("symbol x : scalar\n{body}");
    for (readings, bad) in [
        (vec![""], ""),
        (vec!["  "], "  "),
        (vec!["printed"], "printed"),
        (vec!["corrected"], "corrected"),
        (vec!["a", "b", "a"], "a"),
    ] {
        let text = src(claim("c", &readings));
        let err = hauv_verify::load_text("r.hauv", &text)
            .unwrap_err()
            .to_string();
        let line = 2 + readings.len();
        assert!(
            err.starts_with(&format!("r.hauv:{line}:"))
                && err.contains(&format!("found \"{bad}\"")),
            "{readings:?}: {err}"
        );
    }
    let ok = src(claim("c", &["a", "b"]) + &claim("d", &["a"]));
    let unit = hauv_verify::load_text("r.hauv", &ok).unwrap();
    assert_eq!(unit.claims[0].readings.len(), 2);
    assert_eq!(unit.claims[1].readings.len(), 1);
}
