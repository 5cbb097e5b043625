//! How deep `ddt` nests in a claim, through `let`s and function calls. The sampled
//! trajectories carry three derivatives (`num_dual::Dual3_64`), so a fourth `ddt` has nothing
//! to differentiate: it is refused when the file is loaded, at the place of the `ddt` that
//! goes one too deep, rather than evaluated to a meaningless number.

use crate::ast::{Claim, Expr, Override};
use crate::error::VerifyError;
use crate::limits::MAX_EVAL_DEPTH;
use crate::program::Unit;
use std::cell::Cell;
use std::collections::HashMap;

/// Deepest nesting of `ddt` a claim may use: the sampled derivatives are three.
pub const MAX_DDT: usize = 3;

/// Expression nodes visited before the analysis gives up on a claim (its `let`s expand past
/// this only in files that the evaluator's own work limit refuses anyway).
const MAX_STEPS: u64 = 1_000_000;

struct Walk<'a> {
    unit: &'a Unit,
    memo: std::cell::RefCell<HashMap<String, usize>>,
    steps: Cell<u64>,
    /// [`MAX_STEPS`], or less in a test.
    max_steps: u64,
}

/// `Ok(None)`: gave up (too large or too deep to analyse: the evaluator reports that itself).
type R = Result<Option<usize>, VerifyError>;

impl Walk<'_> {
    fn order(&self, e: &Expr, params: &[(&str, usize)], depth: usize) -> R {
        self.steps.set(self.steps.get() + 1);
        if self.steps.get() > self.max_steps || depth > MAX_EVAL_DEPTH {
            return Ok(None);
        }
        let max_of = |es: &mut dyn Iterator<Item = &Expr>| -> R {
            let mut m = 0;
            for x in es {
                match self.order(x, params, depth + 1)? {
                    Some(k) => m = m.max(k),
                    None => return Ok(None),
                }
            }
            Ok(Some(m))
        };
        match e {
            Expr::Num(..) => Ok(Some(0)),
            Expr::Var(n, _) => {
                if let Some((_, k)) = params.iter().rev().find(|(p, _)| p == n) {
                    return Ok(Some(*k));
                }
                match self.unit.lets.get(n) {
                    Some(l) if l.params.is_empty() => {
                        if let Some(k) = self.memo.borrow().get(n) {
                            return Ok(Some(*k));
                        }
                        let k = self.order(&l.body, &[], depth + 1)?;
                        if let Some(k) = k {
                            self.memo.borrow_mut().insert(n.clone(), k);
                        }
                        Ok(k)
                    }
                    _ => Ok(Some(0)),
                }
            }
            Expr::Call(f, args, pos) if f == "ddt" => {
                let Some(k) = max_of(&mut args.iter())? else {
                    return Ok(None);
                };
                if k + 1 > MAX_DDT {
                    return Err(VerifyError::invalid(
                        pos,
                        format!(
                            "ddt nested {} times (through the lets it uses): the sampled trajectories carry {MAX_DDT} derivatives, so at most {MAX_DDT} nested ddt",
                            k + 1
                        ),
                    ));
                }
                Ok(Some(k + 1))
            }
            Expr::Call(f, args, _) => {
                let mut orders = Vec::with_capacity(args.len());
                for a in args {
                    match self.order(a, params, depth + 1)? {
                        Some(k) => orders.push(k),
                        None => return Ok(None),
                    }
                }
                match self.unit.lets.get(f) {
                    Some(l) if l.params.len() == args.len() => {
                        let bound: Vec<(&str, usize)> = l
                            .params
                            .iter()
                            .map(String::as_str)
                            .zip(orders.iter().copied())
                            .collect();
                        self.order(&l.body, &bound, depth + 1)
                    }
                    _ => Ok(Some(orders.into_iter().max().unwrap_or(0))),
                }
            }
            Expr::Bin(_, a, b, _) => max_of(&mut [a.as_ref(), b.as_ref()].into_iter()),
            Expr::Neg(a, _) | Expr::Transpose(a, _) => self.order(a, params, depth + 1),
            Expr::Index(a, idx, _) => max_of(&mut std::iter::once(a.as_ref()).chain(idx)),
            Expr::Matrix(rows, _) => max_of(&mut rows.iter().flatten()),
            Expr::Sum {
                var,
                from,
                to,
                body,
                ..
            } => {
                let Some(k) = max_of(&mut [from.as_ref(), to.as_ref()].into_iter())? else {
                    return Ok(None);
                };
                let mut inner = params.to_vec();
                inner.push((var.as_str(), 0));
                Ok(self.order(body, &inner, depth + 1)?.map(|b| b.max(k)))
            }
        }
    }
}

/// Refuses a claim whose relations, assumptions or imposed rates nest `ddt` more than
/// [`MAX_DDT`] times, naming the place.
pub(crate) fn check(unit: &Unit, c: &Claim) -> Result<(), VerifyError> {
    let w = Walk {
        unit,
        memo: Default::default(),
        steps: Cell::new(0),
        max_steps: MAX_STEPS,
    };
    let variants = std::iter::once(&c.printed)
        .chain(&c.readings)
        .chain(&c.corrected);
    for v in variants {
        let rates = c.with.iter().chain(&v.with).filter_map(|o| match o {
            Override::Rate(_, e) => Some(e),
            Override::Const(_) => None,
        });
        let terms = v
            .relation
            .terms
            .iter()
            .chain(c.assume.iter().flat_map(|r| &r.terms))
            .chain(rates);
        for e in terms {
            w.order(e, &[], 0)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(text: &str) -> Unit {
        crate::program::load_text("t.hauv", text).unwrap()
    }

    /// The walk counts every node it visits and gives up past its bound (an expansion that
    /// large is left to the evaluator's work limit); within it, the order is exact.
    #[test]
    fn the_walk_gives_up_past_its_step_bound() {
        let u =
            unit("symbol x : scalar varying in [1, 2]\nclaim c \"t\": ddt(ddt(x + x)) = 0 * x\n");
        let e = &u.claims[0].printed.relation.terms[0]; // ddt, ddt, +, x, x: 5 nodes
        let walk = |max_steps| Walk {
            unit: &u,
            memo: Default::default(),
            steps: Cell::new(0),
            max_steps,
        };
        assert_eq!(walk(5).order(e, &[], 0), Ok(Some(2)));
        assert_eq!(walk(4).order(e, &[], 0), Ok(None));
        let w = walk(100);
        w.order(e, &[], 0).unwrap();
        assert_eq!(w.steps.get(), 5);
        // the depth bound is inclusive: a leaf at MAX_EVAL_DEPTH is read, one below it not
        let leaf = Expr::Num(1.0, None, e.pos().clone());
        assert_eq!(walk(100).order(&leaf, &[], MAX_EVAL_DEPTH), Ok(Some(0)));
        assert_eq!(walk(100).order(&leaf, &[], MAX_EVAL_DEPTH + 1), Ok(None));
        assert_eq!(walk(100).order(e, &[], MAX_EVAL_DEPTH), Ok(None));
    }

    /// Every kind of node visits its children one level deeper: each term below, started at
    /// the depth bound, reaches past it and gives up, while from the top it is walked whole
    /// with its true `ddt` order.
    #[test]
    fn every_node_kind_counts_its_depth() {
        let u = unit(
            "symbol x : scalar varying in [1, 2]\nsymbol v : vec3 varying in ball(2)\n\
             let a = ddt(x)\nlet f(b) = ddt(b)\nlet a0 = x\nlet g(b) = b\nlet g2(b) = -b\n\
             claim c \"t\": -x = x' = v[1] = [x] = sum(i = 1..2, x) = x + x = ddt(x) = a = f(x) = f(-x) = a0 = g(-x) = g2(x) = sum(i = 1..2, -x)\n",
        );
        let terms = &u.claims[0].printed.relation.terms;
        let orders = [0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0, 0];
        let walk = || Walk {
            unit: &u,
            memo: Default::default(),
            steps: Cell::new(0),
            max_steps: MAX_STEPS,
        };
        for (e, k) in terms.iter().zip(orders) {
            assert_eq!(walk().order(e, &[], 0), Ok(Some(k)), "{e:?}");
            assert_eq!(walk().order(e, &[], MAX_EVAL_DEPTH), Ok(None), "{e:?}");
        }
        // f(-x) one level above the bound: the argument's leaf lies past it (the body's
        // does not), so the arguments count their depth too
        assert_eq!(walk().order(&terms[9], &[], MAX_EVAL_DEPTH - 1), Ok(None));
        // a let's body, and a call's arguments, one level deeper than the name: with a leaf
        // body (a0 = x, g(b) = b) only the counted level reaches past the bound
        assert_eq!(walk().order(&terms[11], &[], MAX_EVAL_DEPTH - 1), Ok(None));
        // and a function's body one level deeper than its call: g2(x)'s argument stays within
        // the bound, the body's leaf (−b's b) does not
        assert_eq!(walk().order(&terms[12], &[], MAX_EVAL_DEPTH - 1), Ok(None));
        // a sum's body too, below its bounds
        assert_eq!(walk().order(&terms[13], &[], MAX_EVAL_DEPTH - 1), Ok(None));
        // a parameterless let is walked once (memoised); a function let per call
        let w = walk();
        assert_eq!(w.order(&terms[7], &[], 0), Ok(Some(1)));
        assert_eq!(w.memo.borrow().get("a"), Some(&1));
    }

    /// A function let is expanded only when it is called with its own number of arguments:
    /// used as a bare name, or with the wrong count, it is the evaluator's error to report,
    /// not a `ddt` count through a body whose parameters are unbound or bound wrongly.
    #[test]
    fn a_function_let_is_expanded_only_on_a_proper_call() {
        let head = "symbol x : scalar varying in [1, 2]\nlet f(b) = ddt(ddt(ddt(b)))\n";
        for claim in ["ddt(f) = 0 * x", "f(ddt(x), x) = 0 * x"] {
            let e = crate::program::load_text("t.hauv", &format!("{head}claim c \"t\": {claim}\n"))
                .expect_err(claim)
                .to_string();
            assert!(!e.contains("ddt nested"), "{claim}: {e}");
        }
        // called properly, the parameter carries its argument's order
        let e = crate::program::load_text(
            "t.hauv",
            &format!("{head}claim c \"t\": f(ddt(x)) = 0 * x\n"),
        )
        .expect_err("four")
        .to_string();
        assert!(e.contains("ddt nested 4 times"), "{e}");
    }
}
