//! Exact mode: claims evaluated in prime fields $\mathrm{GF}(p)$ — a random prime
//! $p \in [2^{60}, 2^{61})$ at every point ([`field`]) — with exact Taylor series for `ddt`,
//! and a verdict with a proof-grade error bound.
//!
//! A claim *qualifies* when its relation is an equality (or a chain of them) and every
//! operation its evaluation performs is rational: field arithmetic, transposes, blocks, `∧`,
//! `S(·)`, inverses, and `sin`/`cos` of sampled angles, whose values are the rational points
//! $\big((1-t^2)/(1+t^2),\ 2t/(1+t^2)\big)$ of the unit circle. This is decided by running the
//! evaluation — the model's own generic code included — and noting the first operation that
//! is not rational ([`fjet`]); there is no list of claims kept by hand.
//!
//! **Verdicts** ([`ExactVerdict`]): `certified` when the identity holds at $k$ independent
//! points, each in its own field $\mathrm{GF}(p_i)$ with $p_i$ a random prime of
//! $[2^{60}, 2^{61})$ drawn after the claim is fixed. A false identity's difference is
//! $a\,A/B$ with $A$, $B$ primitive integer polynomials and $a$ a non-zero integer. One point
//! passes it only if $p_i \mid a$ — at most $\lfloor h/60\rfloor$ of the $N \ge 2^{54.1}$
//! primes of the range divide an integer below $2^h$, the [`height`] bound — or if the point
//! is a root of $A$ modulo $p_i$, probability at most $d/(p_i - D)$ by the Schwartz–Zippel
//! lemma ($d$ the numerator degree bound [`series`] computes, $D$ that of the denominators
//! whose zeros are redrawn). So $k$ is chosen to make
//! $\big(\lfloor h/60\rfloor/N + d/(2^{60} - D)\big)^k \le 2^{-100}$. `refuted-exactly`
//! when some point violates it (a non-zero residue is a non-zero number); `not-certifiable`
//! when the height alone leaves no bound. A point where a denominator vanishes is redrawn.
//!
//! **Domains.** Inequality domains (`in ball(…)`, `[a, b]`, `assume a < b`) do not apply in
//! the field: a rational identity that holds on an open set of the reals holds everywhere
//! (its numerator polynomial vanishes on an open set), so the field may ignore them. What
//! the sampler does keep is *structure* that is not open: symmetric and diagonal matrices,
//! entries fixed by a degenerate interval (at the number written: a decimal `0.02` is
//! $1/50$, `spd(a, a)` is $aI$). A claim with an equality `assume` does not qualify, nor
//! one whose inequality `assume`s no float sample satisfies strictly (a set without
//! interior: the open-set argument needs one). An entry fixed to a number the field cannot
//! hold ($\sqrt 2$, $\pi$) turns a violation into [`ExactVerdict::InexactInput`].
//!
//! **Inputs.** Literals are the decimals written ([`Fp::from_decimal`]); a symbol's $k$-th
//! derivative is drawn from its rates domain as in the float sampler and stored as
//! $x^{(k)}/k!$; the points of a form hash its parsed text ([`check::point_key`]).
//!
//! **Aliasing.** One fixed prime could be defeated by the claim's constants: modulo
//! $2^{61} - 1$, $2^{61} \equiv 1$, so `pow(2, 61) = 1` would pass every point. A random
//! prime per point, with the height of the constants in the bound, closes that: the claim
//! cannot be written against a prime it does not know.

pub mod check;
pub mod field;
pub mod fjet;
pub mod height;
mod real_field;
pub mod sample;
pub mod series;

pub use check::{ExactResult, ExactVerdict, check_claim, check_program};

/// The exact value of a constant expression in this thread's field, with the height of its
/// fraction: literals at the number written (a decimal as $D\cdot 10^k$), `+ − × ÷` in the
/// field; `None` for what the field cannot hold (`pi`, `sqrt`, `exp`, a division by zero).
///
/// # Example
/// ```
/// let e = hauv_verify::parse_expr("t", "0.1 + 1/5").unwrap();
/// let (v, h) = hauv_verify::exact::fold(&e).unwrap();
/// assert_eq!(v * hauv_verify::exact::Fp::new(10), hauv_verify::exact::Fp::new(3));
/// assert!(h.den_bits() >= 50f64.log2()); // 1/10 + 1/5 as (5 + 10)/50
/// ```
pub fn fold(e: &crate::ast::Expr) -> Option<(Fp, height::Height)> {
    use crate::ast::{Expr, Op};
    Some(match e {
        Expr::Num(x, None, _) => (Fp::from_f64(*x)?, height::Height::of_f64(*x)),
        Expr::Num(_, Some(d), _) => (
            Fp::from_decimal(d.digits, d.exp10),
            height::Height::decimal(d.digits, d.exp10),
        ),
        Expr::Neg(a, _) => {
            let (x, h) = fold(a)?;
            (-x, h)
        }
        Expr::Bin(op, a, b, _) => {
            let ((x, hx), (y, hy)) = (fold(a)?, fold(b)?);
            match op {
                Op::Add => (x + y, hx.sum(hy)),
                Op::Sub => (x - y, hx.sum(hy)),
                Op::Mul => (x * y, hx.product(hy)),
                Op::Div => (x * y.inv()?, hx.quotient(hy)),
                Op::Cross => return None,
            }
        }
        _ => return None,
    })
}
pub use field::{Fp, P};
pub use fjet::FJet;

use crate::error::{Pos, VerifyError};
use crate::matrix::{Entry, Mat};
use crate::value::Value;

/// The error that stops an exact evaluation at a non-rational operation.
///
/// # Example
/// ```
/// let pos = hauv_verify::Pos { file: "doc".into(), line: 1, col: 1 };
/// let e = hauv_verify::exact::not_rational_error(&pos, "sqrt");
/// assert!(e.to_string().contains("sqrt"));
/// ```
pub fn not_rational_error(pos: &Pos, op: &str) -> VerifyError {
    VerifyError::NotRational {
        pos: pos.clone(),
        op: op.to_string(),
    }
}

impl Entry for FJet {
    type T = FJet;
    fn lift(t: FJet) -> Self {
        t
    }
    fn lower(self) -> FJet {
        self
    }
    fn constant(x: f64) -> Self {
        FJet::constant(x)
    }
    fn decimal(_x: f64, d: crate::ast::Decimal) -> Self {
        FJet::decimal(d.digits, d.exp10)
    }
    fn pi() -> Self {
        fjet::not_rational("π")
    }
    fn add(self, o: Self) -> Self {
        FJet::plus(self, o)
    }
    fn sub(self, o: Self) -> Self {
        FJet::minus(self, o)
    }
    fn mul(self, o: Self) -> Self {
        FJet::times(self, o)
    }
    fn div(self, o: Self) -> Self {
        FJet::over(self, o)
    }
    fn neg(self) -> Self {
        FJet::negated(self)
    }
    fn ddt(self) -> Self {
        FJet::ddt(self)
    }
    fn apply(self, f: impl Fn(FJet) -> FJet, _df: impl Fn(FJet) -> FJet) -> Self {
        f(self)
    }
    fn abs(self) -> Self {
        fjet::not_rational("abs")
    }
    fn powf(self, n: f64) -> Self {
        nalgebra::ComplexField::powf(self, FJet::constant(n))
    }
    fn sqrt_norm(self) -> Self {
        fjet::not_rational("norm (a square root)")
    }
    fn as_f64(self) -> Option<f64> {
        self.konst
    }
}

/// A matrix of exact scalars, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct FMat {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Entries.
    pub e: Vec<FJet>,
}

impl Mat for FMat {
    type E = FJet;
    fn rows(&self) -> usize {
        self.rows
    }
    fn cols(&self) -> usize {
        self.cols
    }
    fn get(&self, i: usize) -> FJet {
        self.e[i]
    }
    fn from_fn(rows: usize, cols: usize, f: impl FnMut(usize) -> FJet) -> Self {
        FMat {
            rows,
            cols,
            e: (0..rows * cols).map(f).collect(),
        }
    }
    /// Gauss–Jordan elimination in the field, pivoting on the first nonzero entry; a matrix
    /// singular at this point counts as a division by zero (the point is redrawn).
    fn inverse(&self, _pos: &Pos) -> Result<Self, VerifyError> {
        let n = self.rows;
        let mut a = self.clone();
        let mut inv = FMat::identity(n);
        for col in 0..n {
            let Some(piv) = (col..n).find(|&r| !a.at(r, col).value().is_zero()) else {
                // singular here: make the evaluator redraw the point
                let _ = FJet::constant(1.0).over(FJet::zero());
                return Ok(inv);
            };
            for m in [&mut a, &mut inv] {
                for c in 0..n {
                    m.e.swap(piv * n + c, col * n + c);
                }
            }
            let p = a.at(col, col);
            for m in [&mut a, &mut inv] {
                for c in 0..n {
                    m.e[col * n + c] = m.e[col * n + c].over(p);
                }
            }
            for r in (0..n).filter(|&r| r != col) {
                let f = a.at(r, col);
                for m in [&mut a, &mut inv] {
                    for c in 0..n {
                        m.e[r * n + c] = m.e[r * n + c].minus(f.times(m.e[col * n + c]));
                    }
                }
            }
        }
        Ok(inv)
    }
    fn as_float(&self) -> Option<&Value> {
        None
    }
    fn from_float(_: Value) -> Option<Self> {
        None
    }
    fn status(pos: &Pos) -> Result<(), VerifyError> {
        let st = fjet::status();
        if let Some(op) = st.not_rational {
            return Err(not_rational_error(pos, op));
        }
        if st.div_zero {
            return Err(VerifyError::FieldZero { pos: pos.clone() });
        }
        if st.truncated {
            return Err(VerifyError::invalid(
                pos,
                "a derivative beyond the third: `ddt` nested more than three times",
            ));
        }
        Ok(())
    }
}
