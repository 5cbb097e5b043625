//! The evaluator: expressions to values, with shape checks that name line:column and both
//! shapes.

use crate::ast::{Expr, Let, Op};
use crate::builtins;
use crate::error::{Pos, VerifyError};
use crate::limits::{MAX_DIM, MAX_EVAL_DEPTH, MAX_SUM_TERMS, max_work};
use crate::value::{Jet, Value, jabs};
use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::rc::Rc;

type R<T> = Result<T, VerifyError>;

/// Folds an expression without symbols to a number (`pi`, arithmetic on literals).
pub fn constant(e: &Expr) -> Option<f64> {
    Some(match e {
        Expr::Num(x, _) => *x,
        Expr::Var(n, _) if n == "pi" => std::f64::consts::PI,
        Expr::Neg(a, _) => -constant(a)?,
        Expr::Bin(op, a, b, _) => {
            let (a, b) = (constant(a)?, constant(b)?);
            match op {
                Op::Add => a + b,
                Op::Sub => a - b,
                Op::Mul => a * b,
                Op::Div => a / b,
                Op::Cross => return None,
            }
        }
        Expr::Call(f, args, _) if args.len() == 1 => {
            let x = constant(&args[0])?;
            match f.as_str() {
                "sqrt" => x.sqrt(),
                "exp" => x.exp(),
                _ => return None,
            }
        }
        _ => return None,
    })
}

/// A local binding (function parameter or sum index).
type Local<'e> = (&'e str, Rc<Value>);

/// Everything an expression can refer to: sampled symbols and `let` definitions.
pub struct Env<'a> {
    symbols: HashMap<&'a str, Rc<Value>>,
    lets: &'a HashMap<String, Let>,
    memo: RefCell<HashMap<&'a str, Rc<Value>>>,
    /// Work done so far (scalar jet operations), against [`crate::limits::max_work`].
    work: Cell<u64>,
    budget: u64,
}

impl<'a> Env<'a> {
    /// An environment over one sample (symbol name → jets).
    pub fn new(symbols: &'a HashMap<String, Value>, lets: &'a HashMap<String, Let>) -> Self {
        let symbols = symbols
            .iter()
            .map(|(k, v)| (k.as_str(), Rc::new(v.clone())))
            .collect();
        Env {
            symbols,
            lets,
            memo: RefCell::new(HashMap::new()),
            work: Cell::new(0),
            budget: max_work(),
        }
    }

    /// Charges `n` operations; an error at the budget names the place.
    fn charge(&self, n: usize, pos: &Pos) -> R<()> {
        let w = self.work.get().saturating_add(n as u64);
        self.work.set(w);
        if w > self.budget {
            return Err(VerifyError::invalid(
                pos,
                format!(
                    "evaluation exceeds the work limit of {} operations for one sample (raise it with --max-work if this is meant)",
                    self.budget
                ),
            ));
        }
        Ok(())
    }

    /// Evaluates an expression at the top level (no local variables).
    pub fn eval(&self, e: &'a Expr) -> R<Value> {
        Ok(Rc::unwrap_or_clone(self.eval_in(e, &[], 0)?))
    }

    /// Evaluates, sharing the result (no copy of a symbol's or a definition's value).
    pub fn eval_rc(&self, e: &'a Expr) -> R<Rc<Value>> {
        self.eval_in(e, &[], 0)
    }

    fn eval_in(&self, e: &'a Expr, locals: &[Local<'a>], depth: usize) -> R<Rc<Value>> {
        if depth > MAX_EVAL_DEPTH {
            return Err(VerifyError::invalid(
                e.pos(),
                format!(
                    "evaluation nests deeper than {MAX_EVAL_DEPTH} levels through `let` definitions (a recursive `let`?)"
                ),
            ));
        }
        let ev = |x: &'a Expr| self.eval_in(x, locals, depth + 1);
        let v = self.eval_node(e, locals, depth, &ev)?;
        self.charge(v.v.len(), e.pos())?;
        Ok(v)
    }

    fn eval_node(
        &self,
        e: &'a Expr,
        locals: &[Local<'a>],
        depth: usize,
        ev: &dyn Fn(&'a Expr) -> R<Rc<Value>>,
    ) -> R<Rc<Value>> {
        match e {
            Expr::Num(x, _) => new(Value::scalar(*x)),
            Expr::Var(name, pos) => self.lookup(name, pos, locals, depth),
            Expr::Neg(a, _) => new(ev(a)?.neg()),
            Expr::Transpose(a, _) => new(ev(a)?.transpose()),
            Expr::Bin(op, a, b, pos) => {
                let (a, b) = (ev(a)?, ev(b)?);
                if *op == Op::Mul && !a.is_scalar() && !b.is_scalar() {
                    self.charge(a.rows * a.cols * b.cols, pos)?;
                }
                new(binary(*op, &a, &b, pos)?)
            }
            Expr::Index(a, idx, pos) => {
                let v = ev(a)?;
                let i: Vec<usize> = idx
                    .iter()
                    .map(|x| index_of(&*ev(x)?, x.pos()))
                    .collect::<R<_>>()?;
                let (r, c) = match (i.as_slice(), v.cols) {
                    ([i], 1) => (*i, 1),
                    ([i], _) if v.rows == 1 => (1, *i),
                    ([i, j], _) => (*i, *j),
                    _ => {
                        return Err(VerifyError::invalid(
                            pos,
                            format!("index a {} with [i, j]", v.shape()),
                        ));
                    }
                };
                if r > v.rows || c > v.cols {
                    return Err(VerifyError::invalid(
                        pos,
                        format!("index ({r}, {c}) outside a {}", v.shape()),
                    ));
                }
                let k = (r - 1) * v.cols + (c - 1);
                new(Value::scalar_jet(v.v[k], v.mag[k]))
            }
            Expr::Matrix(rows, pos) => {
                let rows: Vec<Vec<Rc<Value>>> = rows
                    .iter()
                    .map(|r| r.iter().map(ev).collect::<R<Vec<_>>>())
                    .collect::<R<_>>()?;
                new(block(rows, pos)?)
            }
            Expr::Sum {
                var,
                from,
                to,
                body,
                pos,
            } => {
                let (a, b) = (
                    index_of(&*ev(from)?, from.pos())?,
                    index_of(&*ev(to)?, to.pos())?,
                );
                if b >= a && b - a >= MAX_SUM_TERMS {
                    return Err(VerifyError::invalid(
                        pos,
                        format!("sum over {a}..{b} has more than {MAX_SUM_TERMS} terms"),
                    ));
                }
                let mut acc: Option<Value> = None;
                let mut loc = locals.to_vec();
                loc.push((var.as_str(), Rc::new(Value::scalar(a as f64))));
                for i in a..=b {
                    *loc.last_mut().expect("pushed") =
                        (var.as_str(), Rc::new(Value::scalar(i as f64)));
                    let term = self.eval_in(body, &loc, depth + 1)?;
                    acc = Some(match acc {
                        None => Rc::unwrap_or_clone(term),
                        Some(s) => binary(Op::Add, &s, &term, pos)?,
                    });
                }
                acc.map(Rc::new)
                    .ok_or_else(|| VerifyError::invalid(pos, format!("empty sum {a}..{b}")))
            }
            Expr::Call(name, args, pos) => {
                if name == "ddt" {
                    if args.len() != 1 {
                        return Err(VerifyError::invalid(pos, "ddt takes one argument"));
                    }
                    return new(ev(&args[0])?.ddt());
                }
                if name == "par" {
                    return match args.as_slice() {
                        [Expr::Var(p, ppos)] => new(builtins::parameter(p, ppos)?),
                        _ => Err(VerifyError::invalid(
                            pos,
                            "par takes a parameter name, e.g. par(m_p)",
                        )),
                    };
                }
                let vals: Vec<Rc<Value>> = args.iter().map(ev).collect::<R<_>>()?;
                if let Some(l) = self.lets.get(name).filter(|l| !l.params.is_empty()) {
                    if l.params.len() != vals.len() {
                        return Err(VerifyError::invalid(
                            pos,
                            format!(
                                "`{name}` takes {} arguments, given {}",
                                l.params.len(),
                                vals.len()
                            ),
                        ));
                    }
                    let loc: Vec<Local<'a>> =
                        l.params.iter().map(|p| p.as_str()).zip(vals).collect();
                    return self.eval_in(&l.body, &loc, depth + 1);
                }
                let vals: Vec<Value> = vals.into_iter().map(Rc::unwrap_or_clone).collect();
                new(builtins::call(name, &vals, pos)?)
            }
        }
    }

    fn lookup(&self, name: &'a str, pos: &Pos, locals: &[Local<'a>], depth: usize) -> R<Rc<Value>> {
        if let Some((_, v)) = locals.iter().rev().find(|(n, _)| *n == name) {
            return Ok(v.clone());
        }
        if let Some(v) = self.symbols.get(name) {
            return Ok(v.clone());
        }
        if let Some(v) = self.memo.borrow().get(name) {
            return Ok(v.clone());
        }
        if let Some((key, l)) = self.lets.get_key_value(name) {
            if !l.params.is_empty() {
                return Err(VerifyError::invalid(
                    pos,
                    format!("`{name}` is a function of {} arguments", l.params.len()),
                ));
            }
            let v = self.eval_in(&l.body, &[], depth + 1)?;
            self.memo.borrow_mut().insert(key.as_str(), v.clone());
            return Ok(v);
        }
        if name == "pi" {
            return Ok(Rc::new(Value::scalar(std::f64::consts::PI)));
        }
        Err(VerifyError::Unknown {
            pos: pos.clone(),
            what: "symbol",
            name: name.to_string(),
        })
    }
}

fn new(v: Value) -> R<Rc<Value>> {
    Ok(Rc::new(v))
}

fn index_of(v: &Value, pos: &Pos) -> R<usize> {
    let x = v.v.first().map(|j| j.re).unwrap_or(f64::NAN);
    if !v.is_scalar() || x.fract() != 0.0 || x < 1.0 {
        return Err(VerifyError::invalid(
            pos,
            format!("an index must be a whole number ≥ 1, found {x}"),
        ));
    }
    Ok(x as usize)
}

/// Applies a binary operator, checking shapes.
pub fn binary(op: Op, a: &Value, b: &Value, pos: &Pos) -> R<Value> {
    match op {
        Op::Add | Op::Sub => {
            if a.shape() != b.shape() {
                let name = if op == Op::Add { "+" } else { "-" };
                return Err(VerifyError::shape(pos, name, a.shape(), b.shape()));
            }
            Ok(if op == Op::Add { a.add(b) } else { a.sub(b) })
        }
        Op::Mul => {
            if a.is_scalar() {
                Ok(b.scale(a.v[0], a.mag[0]))
            } else if b.is_scalar() {
                Ok(a.scale(b.v[0], b.mag[0]))
            } else if a.cols == b.rows {
                Ok(a.matmul(b))
            } else {
                Err(VerifyError::shape(pos, "*", a.shape(), b.shape()))
            }
        }
        Op::Div => {
            if !b.is_scalar() {
                return Err(VerifyError::shape(
                    pos,
                    "/ (divisor must be a scalar)",
                    a.shape(),
                    b.shape(),
                ));
            }
            let (s, ms) = (b.v[0], b.mag[0]);
            Ok(a.map(|x, mx| {
                let q = x / s;
                (q, mx / jabs(s) + jabs(q) * ms / jabs(s))
            }))
        }
        Op::Cross => {
            if a.shape() != crate::value::Shape(3, 1) || b.shape() != crate::value::Shape(3, 1) {
                return Err(VerifyError::shape(
                    pos,
                    "∧ (needs two 3-vectors)",
                    a.shape(),
                    b.shape(),
                ));
            }
            Ok(a.cross(b))
        }
    }
}

/// Assembles a block matrix from rows of blocks.
fn block(rows: Vec<Vec<Rc<Value>>>, pos: &Pos) -> R<Value> {
    let mut bands = Vec::new();
    for row in rows {
        let h = row[0].rows;
        if let Some(bad) = row.iter().find(|b| b.rows != h) {
            return Err(VerifyError::shape(
                pos,
                "[ , ] (blocks side by side need equal rows)",
                row[0].shape(),
                bad.shape(),
            ));
        }
        let w: usize = row.iter().map(|b| b.cols).sum();
        if w > MAX_DIM {
            return Err(VerifyError::invalid(
                pos,
                format!("a block row {w} wide exceeds the limit of {MAX_DIM}"),
            ));
        }
        let mut band = Value::zeros(h, w);
        let mut c0 = 0;
        for b in &row {
            for r in 0..h {
                for c in 0..b.cols {
                    band.v[r * w + c0 + c] = b.v[r * b.cols + c];
                    band.mag[r * w + c0 + c] = b.mag[r * b.cols + c];
                }
            }
            c0 += b.cols;
        }
        bands.push(band);
    }
    let w = bands[0].cols;
    if let Some(bad) = bands.iter().find(|b| b.cols != w) {
        return Err(VerifyError::shape(
            pos,
            "[ ; ] (stacked blocks need equal columns)",
            bands[0].shape(),
            bad.shape(),
        ));
    }
    let h: usize = bands.iter().map(|b| b.rows).sum();
    if h > MAX_DIM || w > MAX_DIM {
        return Err(VerifyError::invalid(
            pos,
            format!("a {h} × {w} block matrix exceeds the limit of {MAX_DIM} × {MAX_DIM}"),
        ));
    }
    let mut v: Vec<Jet> = Vec::with_capacity(h * w);
    let mut mag = Vec::with_capacity(h * w);
    for b in bands {
        v.extend(b.v);
        mag.extend(b.mag);
    }
    Ok(Value {
        rows: h,
        cols: w,
        v,
        mag,
    })
}
