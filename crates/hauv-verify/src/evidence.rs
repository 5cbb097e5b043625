//! What a verdict rests on: the evidence level of a claim, and the lint that catches a claim
//! whose two sides are the same expression once the `let`s are expanded.
//!
//! Levels, from strongest to weakest:
//! - `independent`: two different computations agree (e.g. Eq. 5 against the body-by-body
//!   momentum rate, or V̇ along the plant against the paper's right-hand side);
//! - `consistency`: a step against its own definition, or a rule the jet arithmetic itself
//!   executes (product rule, Leibniz): it shows the transcription is consistent;
//! - `generic`: true for any model of that shape (Rayleigh quotient, Cauchy–Schwarz);
//! - `by-construction`: the comparison cannot fail (the sides cancel symbolically).
//!
//! The level is declared in the transcription (`evidence LEVEL "reason"`) and checked: a claim
//! whose sides are identical after expanding `let`s is `by-construction` whatever it declares,
//! and the report says so.

use crate::ast::{Claim, Expr, Relation};
use crate::program::Unit;
use std::collections::HashMap;
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

/// Evidence level of a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Evidence {
    /// Two different computations agree.
    Independent,
    /// A step against its own definition or an AD rule.
    Consistency,
    /// True for any model of that shape.
    Generic,
    /// The comparison cannot fail.
    ByConstruction,
}

impl Evidence {
    /// The names as written in `.hauv` files and reports.
    pub const NAMES: [&'static str; 4] =
        ["independent", "consistency", "generic", "by-construction"];

    /// Parses a level name.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::evidence::Evidence;
    /// assert_eq!(Evidence::parse("independent"), Some(Evidence::Independent));
    /// assert_eq!(Evidence::parse("trust-me"), None);
    /// ```
    pub fn parse(s: &str) -> Option<Evidence> {
        Some(match s {
            "independent" => Evidence::Independent,
            "consistency" => Evidence::Consistency,
            "generic" => Evidence::Generic,
            "by-construction" | "by_construction" => Evidence::ByConstruction,
            _ => return None,
        })
    }
    /// The level's name.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::evidence::Evidence;
    /// assert_eq!(Evidence::Independent.name(), "independent");
    /// ```
    pub fn name(self) -> &'static str {
        Evidence::NAMES[self as usize]
    }
}

impl std::fmt::Display for Evidence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Most expression nodes hashed per relation link before the lint gives up (expanding `let`s
/// turns a DAG into a tree; the whole transcription needs < 10⁵).
pub const MAX_LINT_NODES: usize = 1_000_000;

struct Hashing<'a> {
    lets: &'a HashMap<String, crate::ast::Let>,
    memo: HashMap<String, u64>,
    nodes: usize,
    depth: usize,
}

fn h<T: Hash>(parts: T) -> u64 {
    let mut s = DefaultHasher::new();
    parts.hash(&mut s);
    s.finish()
}

impl Hashing<'_> {
    /// Structural hash of `e` with every `let` expanded (positions ignored); `None` when the
    /// node budget or the depth limit is exceeded.
    fn hash(&mut self, e: &Expr, bound: &HashMap<String, u64>) -> Option<u64> {
        self.nodes += 1;
        self.depth += 1;
        if self.nodes > MAX_LINT_NODES || self.depth > crate::limits::MAX_EVAL_DEPTH {
            return None;
        }
        let out = match e {
            Expr::Num(x, _, _) => h(("num", x.to_bits())),
            Expr::Var(n, _) => {
                if let Some(v) = bound.get(n) {
                    *v
                } else if let Some(l) = self.lets.get(n).filter(|l| l.params.is_empty()) {
                    if let Some(v) = self.memo.get(n) {
                        *v
                    } else {
                        let v = self.hash(&l.body, &HashMap::new())?;
                        self.memo.insert(n.clone(), v);
                        v
                    }
                } else {
                    h(("sym", n))
                }
            }
            Expr::Call(f, args, _) => {
                let a: Vec<u64> = args
                    .iter()
                    .map(|x| self.hash(x, bound))
                    .collect::<Option<_>>()?;
                match self.lets.get(f).filter(|l| l.params.len() == a.len()) {
                    Some(l) => {
                        let inner: HashMap<String, u64> = l.params.iter().cloned().zip(a).collect();
                        self.hash(&l.body, &inner)?
                    }
                    None => h(("call", f, a)),
                }
            }
            Expr::Bin(op, a, b, _) => {
                let (x, y) = (self.hash(a, bound)?, self.hash(b, bound)?);
                h(("bin", format!("{op:?}"), x, y))
            }
            Expr::Neg(a, _) => h(("neg", self.hash(a, bound)?)),
            Expr::Transpose(a, _) => h(("t", self.hash(a, bound)?)),
            Expr::Index(a, i, _) => {
                let x = self.hash(a, bound)?;
                let ii: Vec<u64> = i
                    .iter()
                    .map(|x| self.hash(x, bound))
                    .collect::<Option<_>>()?;
                h(("idx", x, ii))
            }
            Expr::Matrix(rows, _) => {
                let mut r = Vec::new();
                for row in rows {
                    let v: Vec<u64> = row
                        .iter()
                        .map(|x| self.hash(x, bound))
                        .collect::<Option<_>>()?;
                    r.push(v);
                }
                h(("mat", r))
            }
            Expr::Sum {
                var,
                from,
                to,
                body,
                ..
            } => {
                let (a, b) = (self.hash(from, bound)?, self.hash(to, bound)?);
                let mut inner = bound.clone();
                inner.insert(var.clone(), h(("index", var)));
                h(("sum", a, b, self.hash(body, &inner)?))
            }
        };
        self.depth -= 1;
        Some(out)
    }
}

/// The links of `rel` (0-based) whose two sides are the same expression after expanding the
/// unit's `let`s. Overrides (`with`) are the same on both sides of a link, so they cannot make
/// identical sides differ.
///
/// # Example
/// ```
/// const SRC: &str = "
/// symbol x : vec3 varying in ball(2)
/// symbol y : vec3 in [-2, 2]
/// claim jacobi \"a triple product\": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
/// claim same \"identical sides\": x + y = x + y
///   evidence independent \"(declared, but the sides are the same expression)\"
/// ";
/// let unit = hauv_verify::load_text("t.hauv", SRC).unwrap();
/// let same = &unit.claims[1];
/// assert_eq!(hauv_verify::evidence::identical_links(&unit, &same.printed.relation), vec![0]);
/// assert!(hauv_verify::evidence::identical_links(&unit, &unit.claims[0].printed.relation).is_empty());
/// ```
pub fn identical_links(unit: &Unit, rel: &Relation) -> Vec<usize> {
    let mut hs = Hashing {
        lets: &unit.lets,
        memo: HashMap::new(),
        nodes: 0,
        depth: 0,
    };
    let hashes: Vec<Option<u64>> = rel
        .terms
        .iter()
        .map(|t| {
            hs.nodes = 0;
            hs.depth = 0;
            hs.hash(t, &HashMap::new())
        })
        .collect();
    (0..rel.rels.len())
        .filter(|&k| matches!((hashes[k], hashes[k + 1]), (Some(a), Some(b)) if a == b))
        .collect()
}

/// The lint of one claim: for each form (printed, readings, corrected) with identical sides,
/// a message naming the form and the link.
///
/// # Example
/// ```
/// const SRC: &str = "
/// symbol x : vec3 varying in ball(2)
/// symbol y : vec3 in [-2, 2]
/// claim jacobi \"a triple product\": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
/// claim same \"identical sides\": x + y = x + y
///   evidence independent \"(declared, but the sides are the same expression)\"
/// ";
/// let unit = hauv_verify::load_text("t.hauv", SRC).unwrap();
/// assert_eq!(hauv_verify::evidence::lint(&unit, &unit.claims[1]).len(), 1);
/// assert!(hauv_verify::evidence::lint(&unit, &unit.claims[0]).is_empty());
/// ```
pub fn lint(unit: &Unit, claim: &Claim) -> Vec<String> {
    crate::check::variants(claim)
        .into_iter()
        .flat_map(|v| {
            let form = v.form.to_string();
            let n = v.relation.rels.len();
            identical_links(unit, &v.relation)
                .into_iter()
                .map(move |k| {
                    if n == 1 {
                        format!("{form} form: both sides are the same expression after expanding the lets")
                    } else {
                        format!("{form} form, step {}: both sides are the same expression after expanding the lets", k + 1)
                    }
                })
        })
        .collect()
}

/// The level a claim's verdict rests on: the declared one, unless the lint finds identical
/// sides in the printed or corrected form (then `by-construction`). `None` if undeclared and
/// the lint finds nothing.
///
/// # Example
/// ```
/// use hauv_verify::evidence::{Evidence, effective};
/// assert_eq!(effective(Some(Evidence::Independent), &[]), Some(Evidence::Independent));
/// // a lint finding downgrades any declaration to by-construction
/// let lint = ["printed form: both sides are the same expression after expanding the lets".to_string()];
/// assert_eq!(effective(Some(Evidence::Independent), &lint), Some(Evidence::ByConstruction));
/// ```
pub fn effective(declared: Option<Evidence>, lint: &[String]) -> Option<Evidence> {
    if lint
        .iter()
        .any(|m| m.starts_with("printed form") || m.starts_with("corrected form"))
    {
        Some(Evidence::ByConstruction)
    } else {
        declared
    }
}
