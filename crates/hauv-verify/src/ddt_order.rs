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
}

/// `Ok(None)`: gave up (too large or too deep to analyse: the evaluator reports that itself).
type R = Result<Option<usize>, VerifyError>;

impl Walk<'_> {
    fn order(&self, e: &Expr, params: &[(&str, usize)], depth: usize) -> R {
        self.steps.set(self.steps.get() + 1);
        if self.steps.get() > MAX_STEPS || depth > MAX_EVAL_DEPTH {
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
