//! The parser at its edges: the depth limit at exactly [`MAX_DEPTH`] (depth measured here by
//! walking the tree, not by the parser's own count), what an unknown item keyword is told, the
//! default domain of a symbol, and empty domains.

use hauv_verify::ast::{Domain, Expr};
use hauv_verify::limits::MAX_DEPTH;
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
