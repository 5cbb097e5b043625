//! The evaluator: expressions to values, with shape checks that name line:column and both
//! shapes.

use crate::ast::{Expr, Let, Op};
use crate::builtins;
use crate::error::{Pos, VerifyError};
use crate::limits::{MAX_DIM, MAX_EVAL_DEPTH, MAX_SUM_TERMS, max_work};
use crate::matrix::{Entry, Mat};
use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::rc::Rc;

type R<T> = Result<T, VerifyError>;

/// Folds an expression without symbols to a number (`pi`, arithmetic on literals).
///
/// # Example
/// ```
/// const SRC: &str = "
/// symbol x : vec3 varying in ball(2)
/// symbol y : vec3 in [-2, 2]
/// let n2(a) = a' * a
/// claim c \"with x fixed\": n2(x) = x' * x
///   reading \"x at rest\" with x const: ddt(n2(x)) = 0
/// claim k \"a constant\": 2 * pi = pi + pi
/// ";
/// let unit = hauv_verify::load_text("t.hauv", SRC).unwrap();
/// let k = &unit.claims[1].printed.relation.terms;
/// assert_eq!(hauv_verify::eval::constant(&k[0]), Some(2.0 * std::f64::consts::PI));
/// assert_eq!(hauv_verify::eval::constant(&unit.claims[0].printed.relation.terms[0]), None);
/// ```
pub fn constant(e: &Expr) -> Option<f64> {
    Some(match e {
        Expr::Num(x, _, _) => *x,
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
type Local<'e, M> = (&'e str, Rc<M>);

/// Everything an expression can refer to: sampled symbols and `let` definitions. `M` is the
/// kind of value: [`crate::value::Value`] (floats) or [`crate::exact::FMat`] (exact mode).
pub struct Env<'a, M: Mat> {
    symbols: HashMap<&'a str, Rc<M>>,
    lets: &'a HashMap<String, Let>,
    memo: RefCell<HashMap<&'a str, Rc<M>>>,
    /// Work done so far (scalar jet operations), against [`crate::limits::max_work`].
    work: Cell<u64>,
    budget: u64,
}

impl<'a, M: Mat> Env<'a, M> {
    /// An environment over one sample (symbol name → jets).
    ///
    /// # Example
    /// ```
    /// const SRC: &str = "
    /// symbol x : vec3 varying in ball(2)
    /// symbol y : vec3 in [-2, 2]
    /// let n2(a) = a' * a
    /// claim c \"with x fixed\": n2(x) = x' * x
    ///   reading \"x at rest\" with x const: ddt(n2(x)) = 0
    /// claim k \"a constant\": 2 * pi = pi + pi
    /// ";
    /// let unit = hauv_verify::load_text("t.hauv", SRC).unwrap();
    /// use hauv_verify::{eval::Env, sample::{draw_sample, rng_for}, value::Value};
    /// let s = draw_sample(&mut rng_for(1, "e"), &unit.symbols);
    /// let env: Env<'_, Value> = Env::new(&s, &unit.lets);
    /// let t = &unit.claims[0].printed.relation.terms;
    /// assert!(env.eval(&t[0]).is_ok());
    /// ```
    pub fn new(symbols: &'a HashMap<String, M>, lets: &'a HashMap<String, Let>) -> Self {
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

    /// The environment with an evaluation budget of `n` operations instead of the current
    /// run's ([`crate::limits::max_work`]).
    ///
    /// # Example
    /// ```
    /// use hauv_verify::{eval::Env, sample::{draw_sample, rng_for}, value::Value};
    /// let unit = hauv_verify::load_text("t.hauv", "symbol x : vec3 in [-2, 2]\nclaim c \"twice\": x + x = 2 * x\n").unwrap();
    /// let s = draw_sample(&mut rng_for(1, "e"), &unit.symbols);
    /// let t = &unit.claims[0].printed.relation.terms[0];
    /// // x, x and their sum: 9 operations
    /// assert!(Env::<Value>::new(&s, &unit.lets).with_max_work(9).eval(t).is_ok());
    /// assert!(Env::<Value>::new(&s, &unit.lets).with_max_work(8).eval(t).is_err());
    /// ```
    pub fn with_max_work(mut self, n: u64) -> Self {
        self.budget = n;
        self
    }

    /// Operations charged so far (scalar jet operations of every evaluation in this
    /// environment).
    pub fn work(&self) -> u64 {
        self.work.get()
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
    ///
    /// # Example
    /// ```
    /// const SRC: &str = "
    /// symbol x : vec3 varying in ball(2)
    /// symbol y : vec3 in [-2, 2]
    /// let n2(a) = a' * a
    /// claim c \"with x fixed\": n2(x) = x' * x
    ///   reading \"x at rest\" with x const: ddt(n2(x)) = 0
    /// claim k \"a constant\": 2 * pi = pi + pi
    /// ";
    /// let unit = hauv_verify::load_text("t.hauv", SRC).unwrap();
    /// use hauv_verify::{eval::Env, sample::{draw_sample, rng_for}, value::Value};
    /// let s = draw_sample(&mut rng_for(1, "e"), &unit.symbols);
    /// let env: Env<'_, Value> = Env::new(&s, &unit.lets);
    /// let t = &unit.claims[0].printed.relation.terms;
    /// let (a, b) = (env.eval(&t[0]).unwrap(), env.eval(&t[1]).unwrap());
    /// assert!((a.re()[0] - b.re()[0]).abs() < 1e-12); // n2(x) = x'x
    /// ```
    pub fn eval(&self, e: &'a Expr) -> R<M> {
        Ok(Rc::unwrap_or_clone(self.eval_in(e, &[], 0)?))
    }

    /// Evaluates, sharing the result (no copy of a symbol's or a definition's value).
    ///
    /// # Example
    /// ```
    /// const SRC: &str = "
    /// symbol x : vec3 varying in ball(2)
    /// symbol y : vec3 in [-2, 2]
    /// let n2(a) = a' * a
    /// claim c \"with x fixed\": n2(x) = x' * x
    ///   reading \"x at rest\" with x const: ddt(n2(x)) = 0
    /// claim k \"a constant\": 2 * pi = pi + pi
    /// ";
    /// let unit = hauv_verify::load_text("t.hauv", SRC).unwrap();
    /// use hauv_verify::{eval::Env, sample::{draw_sample, rng_for}, value::Value};
    /// let s = draw_sample(&mut rng_for(1, "e"), &unit.symbols);
    /// let env: Env<'_, Value> = Env::new(&s, &unit.lets);
    /// let t = &unit.claims[0].printed.relation.terms;
    /// let a = env.eval_rc(&t[0]).unwrap();
    /// assert_eq!((a.rows, a.cols), (1, 1));
    /// ```
    pub fn eval_rc(&self, e: &'a Expr) -> R<Rc<M>> {
        self.eval_in(e, &[], 0)
    }

    fn eval_in(&self, e: &'a Expr, locals: &[Local<'a, M>], depth: usize) -> R<Rc<M>> {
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
        M::status(e.pos())?;
        self.charge(v.rows() * v.cols(), e.pos())?;
        Ok(v)
    }

    fn eval_node(
        &self,
        e: &'a Expr,
        locals: &[Local<'a, M>],
        depth: usize,
        ev: &dyn Fn(&'a Expr) -> R<Rc<M>>,
    ) -> R<Rc<M>> {
        match e {
            Expr::Num(x, None, _) => new(M::scalar(*x)),
            Expr::Num(x, Some(d), _) => new(M::from_fn(1, 1, |_| M::E::decimal(*x, *d))),
            Expr::Var(name, pos) => self.lookup(name, pos, locals, depth),
            Expr::Neg(a, _) => new(ev(a)?.neg()),
            Expr::Transpose(a, _) => new(ev(a)?.transpose()),
            Expr::Bin(op, a, b, pos) => {
                let (a, b) = (ev(a)?, ev(b)?);
                if *op == Op::Mul && !a.is_scalar() && !b.is_scalar() {
                    self.charge(a.rows() * a.cols() * b.cols(), pos)?;
                }
                new(binary(*op, &*a, &*b, pos)?)
            }
            Expr::Index(a, idx, pos) => {
                let v = ev(a)?;
                let i: Vec<usize> = idx
                    .iter()
                    .map(|x| index_of(&*ev(x)?, x.pos()))
                    .collect::<R<_>>()?;
                let (r, c) = match (i.as_slice(), v.cols()) {
                    ([i], 1) => (*i, 1),
                    ([i], _) if v.rows() == 1 => (1, *i),
                    ([i, j], _) => (*i, *j),
                    _ => {
                        return Err(VerifyError::invalid(
                            pos,
                            format!("index a {} with [i, j]", v.shape()),
                        ));
                    }
                };
                if r > v.rows() || c > v.cols() {
                    return Err(VerifyError::invalid(
                        pos,
                        format!("index ({r}, {c}) outside a {}", v.shape()),
                    ));
                }
                let k = (r - 1) * v.cols() + (c - 1);
                new(M::from_fn(1, 1, |_| v.get(k)))
            }
            Expr::Matrix(rows, pos) => {
                let rows: Vec<Vec<Rc<M>>> = rows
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
                let mut acc: Option<M> = None;
                let mut loc = locals.to_vec();
                loc.push((var.as_str(), Rc::new(M::scalar(a as f64))));
                for i in a..=b {
                    *loc.last_mut().expect("pushed") = (var.as_str(), Rc::new(M::scalar(i as f64)));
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
                let vals: Vec<Rc<M>> = args.iter().map(ev).collect::<R<_>>()?;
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
                    let loc: Vec<Local<'a, M>> =
                        l.params.iter().map(|p| p.as_str()).zip(vals).collect();
                    return self.eval_in(&l.body, &loc, depth + 1);
                }
                let vals: Vec<M> = vals.into_iter().map(Rc::unwrap_or_clone).collect();
                // an exact-mode stop (not rational, division by zero) explains a model error
                // it caused, so it is reported first
                match builtins::call(name, &vals, pos) {
                    Ok(v) => new(v),
                    Err(e) => {
                        M::status(pos)?;
                        Err(e)
                    }
                }
            }
        }
    }

    fn lookup(&self, name: &'a str, pos: &Pos, locals: &[Local<'a, M>], depth: usize) -> R<Rc<M>> {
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
            return Ok(Rc::new(M::from_fn(1, 1, |_| M::E::pi())));
        }
        Err(VerifyError::Unknown {
            pos: pos.clone(),
            what: "symbol",
            name: name.to_string(),
        })
    }
}

fn new<M>(v: M) -> R<Rc<M>> {
    Ok(Rc::new(v))
}

fn index_of<M: Mat>(v: &M, pos: &Pos) -> R<usize> {
    let x = v.get(0).as_f64().unwrap_or(f64::NAN);
    if !v.is_scalar() || x.fract() != 0.0 || x < 1.0 {
        return Err(VerifyError::invalid(
            pos,
            format!("an index must be a whole number ≥ 1, found {x}"),
        ));
    }
    Ok(x as usize)
}

/// Applies a binary operator, checking shapes.
///
/// # Example
/// ```
/// let pos = hauv_verify::Pos { file: "doc".into(), line: 1, col: 1 };
/// use hauv_verify::{ast::Op, eval::binary, value::{Jet, Value}};
/// let a = Value::from_jets(2, 1, vec![Jet::from_re(1.0), Jet::from_re(2.0)]);
/// let b = Value::from_jets(3, 1, vec![Jet::from_re(1.0); 3]);
/// assert_eq!(binary(Op::Add, &a, &a, &pos).unwrap().re(), vec![2.0, 4.0]);
/// assert!(binary(Op::Add, &a, &b, &pos).is_err()); // shapes checked: 2-vector + 3-vector
/// ```
pub fn binary<M: Mat>(op: Op, a: &M, b: &M, pos: &Pos) -> R<M> {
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
                Ok(b.scale(a.get(0)))
            } else if b.is_scalar() {
                Ok(a.scale(b.get(0)))
            } else if a.cols() == b.rows() {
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
            let s = b.get(0);
            Ok(a.map(|x| x.div(s)))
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
fn block<M: Mat>(rows: Vec<Vec<Rc<M>>>, pos: &Pos) -> R<M> {
    let mut bands: Vec<M> = Vec::new();
    for row in rows {
        let h = row[0].rows();
        if let Some(bad) = row.iter().find(|b| b.rows() != h) {
            return Err(VerifyError::shape(
                pos,
                "[ , ] (blocks side by side need equal rows)",
                row[0].shape(),
                bad.shape(),
            ));
        }
        let w: usize = row.iter().map(|b| b.cols()).sum();
        if w > MAX_DIM {
            return Err(VerifyError::invalid(
                pos,
                format!("a block row {w} wide exceeds the limit of {MAX_DIM}"),
            ));
        }
        // column c of the band: which block, and its column there
        let owner: Vec<(usize, usize)> = row
            .iter()
            .enumerate()
            .flat_map(|(k, b)| (0..b.cols()).map(move |c| (k, c)))
            .collect();
        bands.push(M::from_fn(h, w, |i| {
            let (k, c) = owner[i % w];
            row[k].at(i / w, c)
        }));
    }
    let w = bands[0].cols();
    if let Some(bad) = bands.iter().find(|b| b.cols() != w) {
        return Err(VerifyError::shape(
            pos,
            "[ ; ] (stacked blocks need equal columns)",
            bands[0].shape(),
            bad.shape(),
        ));
    }
    let h: usize = bands.iter().map(|b| b.rows()).sum();
    if h > MAX_DIM || w > MAX_DIM {
        return Err(VerifyError::invalid(
            pos,
            format!("a {h} × {w} block matrix exceeds the limit of {MAX_DIM} × {MAX_DIM}"),
        ));
    }
    let owner: Vec<(usize, usize)> = bands
        .iter()
        .enumerate()
        .flat_map(|(k, b)| (0..b.rows()).map(move |r| (k, r)))
        .collect();
    Ok(M::from_fn(h, w, |i| {
        let (k, r) = owner[i / w];
        bands[k].at(r, i % w)
    }))
}
