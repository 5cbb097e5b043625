//! Recursive-descent parser of the derivation language (see the crate docs for the grammar).

use crate::ast::*;
use crate::error::{Pos, VerifyError};
use crate::lexer::{Lexer, Tok, Token};
use crate::limits::{MAX_DEPTH, MAX_DIM};
use crate::verdict::Form;

struct Parser<'a> {
    lexer: Lexer<'a>,
    /// The current token (one token of lookahead is all the grammar needs).
    cur: Token,
    /// Current recursion depth of the expression parser (bounded by [`MAX_DEPTH`]).
    nest: usize,
    /// Constants folded since the last domain began that the field cannot hold (`sqrt`,
    /// `pi`, `exp`), with their text.
    inexact_folds: Vec<String>,
    /// Constants folded since the last symbol began whose double is not their value: the
    /// double's bits and the exact value.
    exact_folds: Vec<(u64, Expr)>,
}

type R<T> = Result<T, VerifyError>;
/// An expression with the depth of its tree.
type D = R<(Expr, usize)>;

fn too_deep(pos: Pos) -> VerifyError {
    VerifyError::syntax(
        pos,
        format!(
            "expression nested deeper than {MAX_DEPTH} levels (parentheses, signs and each term of a chain like a + b + … count one): split it with `let`"
        ),
    )
}

/// A node of depth `d` at `pos`, or the depth error.
fn node(e: Expr, d: usize, pos: &Pos) -> D {
    if d > MAX_DEPTH {
        return Err(too_deep(pos.clone()));
    }
    Ok((e, d))
}

const ITEM_KEYWORDS: [&str; 3] = ["symbol", "let", "claim"];
const CLAIM_KEYWORDS: [&str; 9] = [
    "refuted_by",
    "with",
    "evidence",
    "assume",
    "reading",
    "corrected",
    "because",
    "note",
    "uses",
];

/// Parses one derivation file.
pub fn parse_file(file: &str, text: &str) -> R<File> {
    let mut lexer = Lexer::new(file, text);
    let mut p = Parser {
        cur: lexer.next_token()?,
        lexer,
        nest: 0,
        inexact_folds: Vec::new(),
        exact_folds: Vec::new(),
    };
    let mut out = File::default();
    loop {
        match p.peek().clone() {
            Tok::Eof => return Ok(out),
            Tok::Ident(k) if k == "symbol" => out.symbols.push(p.symbol()?),
            Tok::Ident(k) if k == "let" => out.lets.push(p.let_def()?),
            Tok::Ident(k) if k == "claim" => out.claims.push(p.claim()?),
            _ => return Err(p.expected("`symbol`, `let` or `claim`")),
        }
    }
}

/// Parses a standalone expression (for tests and the `--only` helpers).
pub fn parse_expr(file: &str, text: &str) -> R<Expr> {
    let mut lexer = Lexer::new(file, text);
    let mut p = Parser {
        cur: lexer.next_token()?,
        lexer,
        nest: 0,
        inexact_folds: Vec::new(),
        exact_folds: Vec::new(),
    };
    let e = p.expr()?;
    if *p.peek() != Tok::Eof {
        return Err(p.expected("end of expression"));
    }
    Ok(e)
}

impl Parser<'_> {
    fn peek(&self) -> &Tok {
        &self.cur.tok
    }
    fn pos(&self) -> Pos {
        self.cur.pos.clone()
    }
    /// Takes the current token and reads the next (a lexical error surfaces here, at its
    /// place in the file).
    fn bump(&mut self) -> R<Token> {
        if self.cur.tok == Tok::Eof {
            return Ok(self.cur.clone());
        }
        let next = self.lexer.next_token()?;
        Ok(std::mem::replace(&mut self.cur, next))
    }
    fn describe(t: &Tok) -> String {
        match t {
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Num(x, _) => format!("number {x}"),
            Tok::Str(s) => format!("string \"{s}\""),
            Tok::Sym(s) => format!("`{s}`"),
            Tok::Eof => "end of file".into(),
        }
    }
    fn expected(&self, what: &str) -> VerifyError {
        VerifyError::syntax(
            self.pos(),
            format!("expected {what}, found {}", Self::describe(self.peek())),
        )
    }
    fn is_sym(&self, s: &str) -> bool {
        matches!(self.peek(), Tok::Sym(x) if *x == s)
    }
    fn is_kw(&self, s: &str) -> bool {
        matches!(self.peek(), Tok::Ident(x) if x == s)
    }
    fn eat_sym(&mut self, s: &str) -> R<()> {
        if self.is_sym(s) {
            self.bump()?;
            Ok(())
        } else {
            Err(self.expected(&format!("`{s}`")))
        }
    }
    fn ident(&mut self) -> R<String> {
        match self.peek().clone() {
            Tok::Ident(s) => {
                self.bump()?;
                Ok(s)
            }
            _ => Err(self.expected("a name")),
        }
    }
    fn string(&mut self) -> R<String> {
        match self.peek().clone() {
            Tok::Str(s) => {
                self.bump()?;
                Ok(s)
            }
            _ => Err(self.expected("a quoted string")),
        }
    }
    /// A constant: an expression without symbols, folded now.
    fn constant(&mut self) -> R<f64> {
        let pos = self.pos();
        let (e, _) = self.unary()?;
        let x = crate::eval::constant(&e)
            .ok_or_else(|| VerifyError::syntax(pos.clone(), "expected a constant number"))?;
        // the reference prime's field tells whether the double is the number written (a
        // coincidence there would need the two rationals to differ by a multiple of it)
        match crate::exact::fold(&e) {
            Some((v, _)) if crate::exact::Fp::from_f64(x) != Some(v) => {
                self.exact_folds.push((x.to_bits(), e.clone()))
            }
            Some(_) => {}
            None => self
                .inexact_folds
                .push(format!("{} (folded to {x})", e.canon())),
        }
        if !x.is_finite() {
            return Err(VerifyError::invalid(
                &pos,
                format!("expected a finite constant, found {x}"),
            ));
        }
        Ok(x)
    }

    fn symbol(&mut self) -> R<Symbol> {
        let pos = self.pos();
        self.bump()?; // symbol
        let name = self.ident()?;
        let display = self.display()?;
        self.eat_sym(":")?;
        let spos = self.pos();
        let shape = self.ident()?;
        let (rows, cols) = parse_shape(&shape, self)?.ok_or_else(|| {
            VerifyError::syntax(
                spos,
                format!("unknown shape `{shape}`: use scalar, vecN, matN or matNxM with 1 ≤ N, M ≤ {MAX_DIM}"),
            )
        })?;
        let mut varying = false;
        if self.is_kw("varying") {
            self.bump()?;
            varying = true;
        }
        let mut domain = Domain::Interval(-1.0, 1.0);
        let mut inexact_fixed = None;
        self.exact_folds.clear();
        if self.is_kw("in") {
            self.bump()?;
            let dpos = self.pos();
            self.inexact_folds.clear();
            domain = self.domain()?;
            square_only(&domain, rows, cols, &dpos)?;
            if has_fixed_entries(&domain) && !self.inexact_folds.is_empty() {
                inexact_fixed = Some((dpos, self.inexact_folds.join(", ")));
            }
        }
        let mut rates = None;
        if self.is_kw("rates") {
            self.bump()?;
            let dpos = self.pos();
            self.inexact_folds.clear();
            let d = self.domain()?;
            square_only(&d, rows, cols, &dpos)?;
            if has_fixed_entries(&d) && !self.inexact_folds.is_empty() {
                inexact_fixed.get_or_insert((dpos, self.inexact_folds.join(", ")));
            }
            rates = Some(d);
        }
        let mut exact_bounds = std::mem::take(&mut self.exact_folds);
        let key = |b: &(u64, Expr)| (b.0, crate::exact::fold(&b.1).map(|v| v.0.raw()));
        exact_bounds.sort_by_key(key);
        // one value written twice (`0.1` and `1/10`): one entry
        exact_bounds.dedup_by(|a, b| key(a) == key(b));
        let fixes = has_fixed_entries(&domain) || rates.as_ref().is_some_and(has_fixed_entries);
        if let Some(w) = exact_bounds.windows(2).find(|w| w[0].0 == w[1].0)
            && fixes
        {
            // two numbers written that round to one double, and an entry fixed to it: the
            // field could not tell which number was meant
            inexact_fixed.get_or_insert((
                pos.clone(),
                format!(
                    "two bounds that round to the same double {}",
                    f64::from_bits(w[0].0)
                ),
            ));
        }
        Ok(Symbol {
            display,
            exact_bounds,
            inexact_fixed,
            name,
            rows,
            cols,
            varying,
            domain,
            rates,
            pos,
        })
    }

    fn domain(&mut self) -> R<Domain> {
        let pos = self.pos();
        if self.is_sym("[") {
            self.bump()?;
            let a = self.constant()?;
            self.eat_sym(",")?;
            let b = self.constant()?;
            self.eat_sym("]")?;
            // `constant` returns finite numbers only, so `a > b` is the whole emptiness test
            if a > b {
                return Err(VerifyError::invalid(
                    &pos,
                    format!("empty interval [{a}, {b}]"),
                ));
            }
            return Ok(Domain::Interval(a, b));
        }
        let kind = self.ident()?;
        self.eat_sym("(")?;
        let d = match kind.as_str() {
            "box" => {
                let lo = self.const_list()?;
                self.eat_sym(",")?;
                let hi = self.const_list()?;
                if lo.len() != hi.len() || lo.iter().zip(&hi).any(|(a, b)| a > b) {
                    return Err(VerifyError::invalid(
                        &pos,
                        "box needs two lists of equal length with lo ≤ hi",
                    ));
                }
                Domain::Box(lo, hi)
            }
            "ball" | "sym" => {
                let r = self.constant()?;
                if r <= 0.0 {
                    return Err(VerifyError::invalid(
                        &pos,
                        format!("{kind}(r) needs a radius r > 0, found {r}"),
                    ));
                }
                if kind == "ball" {
                    Domain::Ball(r)
                } else {
                    Domain::Sym(r)
                }
            }
            "spd" | "diag" => {
                let a = self.constant()?;
                self.eat_sym(",")?;
                let b = self.constant()?;
                if a > b || (kind == "spd" && a <= 0.0) {
                    return Err(VerifyError::invalid(
                        &pos,
                        format!("bad bounds {a}, {b} for {kind}"),
                    ));
                }
                if kind == "spd" {
                    Domain::Spd(a, b)
                } else {
                    Domain::Diag(a, b)
                }
            }
            _ => {
                return Err(VerifyError::syntax(
                    pos,
                    format!("unknown domain `{kind}`: use [a, b], box, ball, spd, sym or diag"),
                ));
            }
        };
        self.eat_sym(")")?;
        Ok(d)
    }

    fn const_list(&mut self) -> R<Vec<f64>> {
        self.eat_sym("[")?;
        let mut v = vec![self.constant()?];
        while self.is_sym(",") {
            self.bump()?;
            v.push(self.constant()?);
        }
        self.eat_sym("]")?;
        Ok(v)
    }

    fn let_def(&mut self) -> R<Let> {
        let pos = self.pos();
        self.bump()?; // let
        let name = self.ident()?;
        let mut params = Vec::new();
        if self.is_sym("(") {
            self.bump()?;
            params.push(self.ident()?);
            while self.is_sym(",") {
                self.bump()?;
                params.push(self.ident()?);
            }
            self.eat_sym(")")?;
        }
        let display = self.display()?;
        self.eat_sym("=")?;
        let body = self.expr()?;
        Ok(Let {
            display,
            name,
            params,
            body,
            pos,
        })
    }

    /// An optional `display "FORM"` clause: how the report writes the name.
    fn display(&mut self) -> R<Option<String>> {
        if !self.is_kw("display") {
            return Ok(None);
        }
        self.bump()?;
        let pos = self.pos();
        let form = self.string()?;
        crate::display::DisplayForm::parse(&form)
            .map_err(|why| VerifyError::invalid(&pos, format!("display form {form:?}: {why}")))?;
        Ok(Some(form))
    }

    fn claim_id(&mut self) -> R<String> {
        let mut id = self.ident()?;
        while self.is_sym(".") {
            self.bump()?;
            match self.peek().clone() {
                Tok::Ident(s) => id.push_str(&format!(".{s}")),
                Tok::Num(x, _) if x.fract() == 0.0 => id.push_str(&format!(".{}", x as i64)),
                _ => return Err(self.expected("the rest of a claim ID")),
            }
            self.bump()?;
        }
        Ok(id)
    }

    fn overrides(&mut self) -> R<Vec<Override>> {
        let mut out = Vec::new();
        loop {
            if self.is_kw("ddt") {
                self.bump()?;
                self.eat_sym("(")?;
                let n = self.ident()?;
                self.eat_sym(")")?;
                self.eat_sym("=")?;
                out.push(Override::Rate(n, self.expr()?));
            } else {
                let n = self.ident()?;
                if !self.is_kw("const") {
                    return Err(self.expected("`const` (as in `with x const`)"));
                }
                self.bump()?;
                out.push(Override::Const(n));
            }
            if !self.is_sym(",") {
                return Ok(out);
            }
            self.bump()?;
        }
    }

    fn variant(&mut self, form: Form) -> R<Variant> {
        let pos = self.pos();
        let mut with = Vec::new();
        if self.is_kw("with") {
            self.bump()?;
            with = self.overrides()?;
        }
        self.eat_sym(":")?;
        let relation = self.relation()?;
        Ok(Variant {
            form,
            with,
            relation,
            pos,
        })
    }

    fn claim(&mut self) -> R<Claim> {
        let pos = self.pos();
        self.bump()?; // claim
        let id = self.claim_id()?;
        let equation = self.string()?;
        // `claim ID "…" with x const: rel` — overrides on the claim line apply to every variant
        let mut with = Vec::new();
        if self.is_kw("with") {
            self.bump()?;
            with = self.overrides()?;
        }
        let ppos = self.pos();
        self.eat_sym(":")?;
        let printed = Variant {
            form: Form::Printed,
            with: vec![],
            relation: self.relation()?,
            pos: ppos,
        };
        let mut c = Claim {
            id,
            equation,
            printed,
            readings: vec![],
            corrected: None,
            because: None,
            note: None,
            assume: vec![],
            with,
            uses: vec![],
            evidence: None,
            refuted_by: None,
            pos,
        };
        loop {
            let kw = match self.peek() {
                Tok::Ident(k) if CLAIM_KEYWORDS.contains(&k.as_str()) => k.clone(),
                Tok::Ident(k) if ITEM_KEYWORDS.contains(&k.as_str()) => return Ok(c),
                Tok::Eof => return Ok(c),
                _ => return Err(self.expected("a claim clause (with, assume, reading, corrected, because, note, uses, evidence, refuted_by) or the next item")),
            };
            self.bump()?;
            match kw.as_str() {
                "with" => c.with.extend(self.overrides()?),
                "assume" => c.assume.push(self.relation()?),
                "reading" => {
                    let npos = self.pos();
                    let name = self.string()?;
                    // a reading's name labels its verdict and seeds its samples: one that is
                    // empty, names another form, or repeats a reading would be read as that one
                    let taken = c
                        .readings
                        .iter()
                        .any(|r| r.form == Form::Reading(name.clone()));
                    if name.trim().is_empty() || name == "printed" || name == "corrected" || taken {
                        return Err(VerifyError::invalid(
                            &npos,
                            format!(
                                "claim `{}`: expected a reading name that is not empty, not `printed` or `corrected`, and not used by another reading of the claim, found \"{name}\"",
                                c.id
                            ),
                        ));
                    }
                    c.readings.push(self.variant(Form::Reading(name))?);
                }
                "corrected" => {
                    let v = self.variant(Form::Corrected)?;
                    if c.corrected.replace(v).is_some() {
                        return Err(VerifyError::invalid(
                            &c.pos,
                            format!("claim `{}` has two corrected forms", c.id),
                        ));
                    }
                }
                "because" => c.because = Some(self.string()?),
                "evidence" => {
                    let epos = self.pos();
                    let mut word = self.ident()?;
                    // `by-construction` lexes as `by`, `-`, `construction`
                    if word == "by" && self.is_sym("-") {
                        self.bump()?;
                        word = format!("by-{}", self.ident()?);
                    }
                    let level = crate::evidence::Evidence::parse(&word).ok_or_else(|| {
                        VerifyError::invalid(
                            &epos,
                            format!(
                                "evidence level `{word}`: expected one of {}",
                                crate::evidence::Evidence::NAMES.join(", ")
                            ),
                        )
                    })?;
                    let reason = if matches!(self.peek(), Tok::Str(_)) {
                        Some(self.string()?)
                    } else {
                        None
                    };
                    if c.evidence.replace((level, reason)).is_some() {
                        return Err(VerifyError::invalid(
                            &epos,
                            format!("claim `{}` declares its evidence twice", c.id),
                        ));
                    }
                }
                "refuted_by" => {
                    let wpos = self.pos();
                    let w = self.claim_id()?;
                    if c.refuted_by.replace((w, wpos.clone())).is_some() {
                        return Err(VerifyError::invalid(
                            &wpos,
                            format!("claim `{}` names two witnesses", c.id),
                        ));
                    }
                }
                "uses" => {
                    c.uses.push(self.claim_id()?);
                    while self.is_sym(",") {
                        self.bump()?;
                        c.uses.push(self.claim_id()?);
                    }
                }
                _ => c.note = Some(self.string()?),
            }
        }
    }

    fn relation(&mut self) -> R<Relation> {
        let mut terms = vec![self.expr()?];
        let mut rels = Vec::new();
        loop {
            let rel = match self.peek() {
                Tok::Sym("=") => Rel::Eq,
                Tok::Sym("<=") => Rel::Le,
                Tok::Sym(">=") => Rel::Ge,
                Tok::Sym("<") => Rel::Lt,
                Tok::Sym(">") => Rel::Gt,
                _ => break,
            };
            self.bump()?;
            rels.push(rel);
            terms.push(self.expr()?);
        }
        if rels.is_empty() {
            return Err(self.expected("a comparison (=, <=, >=, <, >)"));
        }
        Ok(Relation { terms, rels })
    }

    fn expr(&mut self) -> R<Expr> {
        Ok(self.expr_d()?.0)
    }

    fn expr_d(&mut self) -> D {
        self.nest += 1;
        if self.nest > MAX_DEPTH {
            return Err(too_deep(self.pos()));
        }
        let r = self.sum_chain();
        self.nest -= 1;
        r
    }

    fn sum_chain(&mut self) -> D {
        let (mut e, mut d) = self.term()?;
        loop {
            let op = match self.peek() {
                Tok::Sym("+") => Op::Add,
                Tok::Sym("-") => Op::Sub,
                _ => return Ok((e, d)),
            };
            let pos = self.pos();
            self.bump()?;
            let (r, dr) = self.term()?;
            (e, d) = node(
                Expr::Bin(op, Box::new(e), Box::new(r), pos.clone()),
                1 + d.max(dr),
                &pos,
            )?;
        }
    }

    fn term(&mut self) -> D {
        let (mut e, mut d) = self.cross()?;
        loop {
            let op = match self.peek() {
                Tok::Sym("*") => Op::Mul,
                Tok::Sym("/") => Op::Div,
                _ => return Ok((e, d)),
            };
            let pos = self.pos();
            self.bump()?;
            let (r, dr) = self.cross()?;
            (e, d) = node(
                Expr::Bin(op, Box::new(e), Box::new(r), pos.clone()),
                1 + d.max(dr),
                &pos,
            )?;
        }
    }

    fn cross(&mut self) -> D {
        let (l, dl) = self.unary()?;
        if !self.is_sym("^") {
            return Ok((l, dl));
        }
        let pos = self.pos();
        self.bump()?;
        let (r, dr) = self.unary()?;
        if self.is_sym("^") {
            return Err(VerifyError::syntax(
                self.pos(),
                "a ∧ b ∧ c is ambiguous (the cross product is not associative): write (a ∧ b) ∧ c or a ∧ (b ∧ c), and record the other as a `reading`",
            ));
        }
        node(
            Expr::Bin(Op::Cross, Box::new(l), Box::new(r), pos.clone()),
            1 + dl.max(dr),
            &pos,
        )
    }

    fn unary(&mut self) -> D {
        if self.is_sym("-") || self.is_sym("+") {
            let pos = self.pos();
            let neg = self.is_sym("-");
            self.bump()?;
            self.nest += 1;
            if self.nest > MAX_DEPTH {
                return Err(too_deep(pos));
            }
            let r = self.unary();
            self.nest -= 1;
            let (a, d) = r?;
            return if neg {
                node(Expr::Neg(Box::new(a), pos.clone()), d + 1, &pos)
            } else {
                Ok((a, d))
            };
        }
        self.postfix()
    }

    fn postfix(&mut self) -> D {
        let (mut e, mut d) = self.primary()?;
        loop {
            if self.is_sym("'") {
                let pos = self.pos();
                self.bump()?;
                (e, d) = node(Expr::Transpose(Box::new(e), pos.clone()), d + 1, &pos)?;
            } else if self.is_sym("[") {
                let pos = self.pos();
                self.bump()?;
                let (i0, d0) = self.expr_d()?;
                let mut idx = vec![i0];
                let mut di = d0;
                if self.is_sym(",") {
                    self.bump()?;
                    let (i1, d1) = self.expr_d()?;
                    idx.push(i1);
                    di = di.max(d1);
                }
                self.eat_sym("]")?;
                (e, d) = node(
                    Expr::Index(Box::new(e), idx, pos.clone()),
                    1 + d.max(di),
                    &pos,
                )?;
            } else {
                return Ok((e, d));
            }
        }
    }

    fn primary(&mut self) -> D {
        let pos = self.pos();
        match self.peek().clone() {
            Tok::Num(x, dec) => {
                self.bump()?;
                Ok((Expr::Num(x, dec, pos), 1))
            }
            Tok::Ident(name) => {
                if ITEM_KEYWORDS.contains(&name.as_str()) || CLAIM_KEYWORDS.contains(&name.as_str())
                {
                    return Err(self.expected("an expression"));
                }
                self.bump()?;
                if name == "sum" && self.is_sym("(") {
                    self.bump()?;
                    let var = self.ident()?;
                    self.eat_sym("=")?;
                    let (from, d0) = self.expr_d()?;
                    self.eat_sym("..")?;
                    let (to, d1) = self.expr_d()?;
                    self.eat_sym(",")?;
                    let (body, d2) = self.expr_d()?;
                    self.eat_sym(")")?;
                    let d = 1 + d0.max(d1).max(d2);
                    return node(
                        Expr::Sum {
                            var,
                            from: Box::new(from),
                            to: Box::new(to),
                            body: Box::new(body),
                            pos: pos.clone(),
                        },
                        d,
                        &pos,
                    );
                }
                if self.is_sym("(") {
                    self.bump()?;
                    let mut args = Vec::new();
                    let mut d = 0;
                    if !self.is_sym(")") {
                        let (a, da) = self.expr_d()?;
                        args.push(a);
                        d = da;
                        while self.is_sym(",") {
                            self.bump()?;
                            let (a, da) = self.expr_d()?;
                            args.push(a);
                            d = d.max(da);
                        }
                    }
                    self.eat_sym(")")?;
                    return node(Expr::Call(name, args, pos.clone()), d + 1, &pos);
                }
                Ok((Expr::Var(name, pos), 1))
            }
            Tok::Sym("(") => {
                self.bump()?;
                let e = self.expr_d()?;
                self.eat_sym(")")?;
                Ok(e)
            }
            Tok::Sym("[") => {
                self.bump()?;
                let (e0, mut d) = self.expr_d()?;
                let mut rows = vec![vec![e0]];
                loop {
                    let more = if self.is_sym(",") {
                        self.bump()?;
                        true
                    } else if self.is_sym(";") {
                        self.bump()?;
                        rows.push(Vec::new());
                        true
                    } else {
                        false
                    };
                    if !more {
                        break;
                    }
                    // each entry is at least one column: a row of more entries is too wide
                    // (at most MAX_DIM rows of at most MAX_DIM entries bounds the whole literal)
                    let row = rows.last().map_or(0, Vec::len);
                    if rows.len() > MAX_DIM || row >= MAX_DIM {
                        return Err(VerifyError::invalid(
                            &pos,
                            format!("matrix literal larger than {MAX_DIM} × {MAX_DIM}"),
                        ));
                    }
                    let (x, dx) = self.expr_d()?;
                    rows.last_mut().expect("a row").push(x);
                    d = d.max(dx);
                }
                self.eat_sym("]")?;
                node(Expr::Matrix(rows, pos.clone()), d + 1, &pos)
            }
            _ => Err(self.expected("an expression")),
        }
    }
}

/// Does the domain fix some entries to a constant (a degenerate interval or box component,
/// `diag(a, a)`, `spd(a, a)`)? Exact mode evaluates such an entry at the constant itself, so
/// the constant must be the number written.
fn has_fixed_entries(d: &Domain) -> bool {
    match d {
        Domain::Interval(a, b) | Domain::Diag(a, b) | Domain::Spd(a, b) => a == b,
        Domain::Box(lo, hi) => lo.iter().zip(hi).any(|(a, b)| a == b),
        Domain::Ball(_) | Domain::Sym(_) => false,
    }
}

/// `sym` and `spd` describe square matrices: on another shape the samplers would index past
/// the matrix (or build a different structure in each mode), so the file is rejected here.
fn square_only(d: &Domain, rows: usize, cols: usize, pos: &Pos) -> R<()> {
    let kind = match d {
        Domain::Sym(_) => "sym",
        Domain::Spd(..) => "spd",
        _ => return Ok(()),
    };
    if rows == cols {
        return Ok(());
    }
    Err(VerifyError::invalid(
        pos,
        format!("{kind}(…) needs a square matrix, found a {rows}×{cols} symbol"),
    ))
}

fn parse_shape(s: &str, p: &mut Parser) -> R<Option<(usize, usize)>> {
    if s == "scalar" {
        return Ok(Some((1, 1)));
    }
    let num = |t: &str| {
        t.parse::<usize>()
            .ok()
            .filter(|n| (1..=MAX_DIM).contains(n))
    };
    if let Some(rest) = s.strip_prefix("vec") {
        if rest.is_empty()
            && let Tok::Num(x, _) = *p.peek()
        {
            if !(x.fract() == 0.0 && (1.0..=MAX_DIM as f64).contains(&x)) {
                return Err(VerifyError::syntax(
                    p.pos(),
                    format!(
                        "a vector length must be a whole number from 1 to {MAX_DIM}, found {x}"
                    ),
                ));
            }
            p.bump()?;
            return Ok(Some((x as usize, 1)));
        }
        return Ok(num(rest).map(|n| (n, 1)));
    }
    if let Some(rest) = s.strip_prefix("mat") {
        if let Some((a, b)) = rest.split_once('x') {
            return Ok(num(a).zip(num(b)));
        }
        return Ok(num(rest).map(|n| (n, n)));
    }
    Ok(None)
}
