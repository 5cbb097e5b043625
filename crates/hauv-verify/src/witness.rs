//! Refutation by certificate: a strict inequality that a certified identity contradicts is
//! refuted exactly, by logic the tool checks rather than by a sample.
//!
//! A claim names its witness (`refuted_by mass.rank.null`, a claim of the same file); the
//! refutation is accepted only when
//! 1. the witness's printed form is `certified` in exact mode (an identity of rational
//!    functions, with the Schwartz–Zippel bound of its certificate), and neither claim has an
//!    `assume` or a `with` (so both speak of the same, unrestricted points); and
//! 2. the two relations contradict each other by one of two rules:
//!    - **null vector**: the claim is $\lambda_{\min}(A) > c$ with $c \ge 0$ (or $\ge c$ with
//!      $c > 0$) and the witness is $A\,v = 0$ (the same expression $A$, the right side a
//!      literal zero) with $v \not\equiv 0$, checked by finding a field point where an entry
//!      of $v$ is non-zero: $v$ is then a non-zero rational function, non-zero on an open
//!      dense set of real points, where $v^\top A v = 0$ gives $\lambda_{\min}(A) \le 0$;
//!    - **identity**: the claim is $L > R$ (or $L < R$) and the witness is $L = R$ for the
//!      same two expressions: $L \equiv R$ holds at every point, the strict inequality at none.
//!
//! Anything else (an uncertified witness, another matrix, a $v$ that vanishes, a non-strict
//! claim the identity satisfies) is not a refutation, and the reason is reported.

use crate::ast::{Claim, Expr, Op, Rel};
use crate::eval::Env;
use crate::exact::{ExactResult, ExactVerdict, FMat, fjet, sample::draw_point};
use crate::program::Unit;
use crate::sample::rng_for;
use std::collections::HashMap;

/// Field points tried for a non-zero entry of the null vector $v$.
pub const NONZERO_POINTS: usize = 8;

/// Does the witness (with its exact result) refute the claim? `Ok`: the evidence, in words;
/// `Err`: why it does not.
///
/// # Example
/// ```
/// const SRC: &str = "
/// symbol a : scalar in [1, 2]
/// symbol w : vec2 in ball(1)
/// let A = [a, a; a, a]
/// claim pd \"A ≻ 0\": min_eig(A) > 0
///   refuted_by pd.null
/// claim pd.null \"a null vector\": A * [w[1]; -w[1]] = zeros(2, 1)
/// ";
/// let unit = hauv_verify::load_text("w.hauv", SRC).unwrap();
/// let (claim, witness) = (&unit.claims[0], &unit.claims[1]);
/// let certificate = hauv_verify::exact::check_claim(&unit, witness, &witness.printed, 1);
/// let r = hauv_verify::witness::refutes(&unit, claim, witness, &certificate, 1);
/// assert!(r.unwrap().contains("null vector"));
/// ```
pub fn refutes(
    unit: &Unit,
    claim: &Claim,
    witness: &Claim,
    certificate: &ExactResult,
    seed: u64,
) -> Result<String, String> {
    if certificate.verdict != ExactVerdict::Certified {
        return Err(format!(
            "the witness `{}` is {} in exact mode, not certified",
            witness.id,
            certificate.verdict.name()
        ));
    }
    if !claim.assume.is_empty() || !witness.assume.is_empty() {
        return Err(
            "a claim or its witness has an `assume`: the two may speak of different points".into(),
        );
    }
    if !claim.with.is_empty() || !witness.with.is_empty() {
        return Err("a claim or its witness has a `with` override".into());
    }
    let (c, w) = (&claim.printed.relation, &witness.printed.relation);
    if c.terms.len() != 2 || w.terms.len() != 2 || w.rels[0] != Rel::Eq {
        return Err("the rules compare one relation with one equality".into());
    }
    let bound = format!("error bound {}", certificate.bound_text());
    // identity: L = R certified against L > R or L < R
    if matches!(c.rels[0], Rel::Gt | Rel::Lt) {
        let same = |a: &Expr, b: &Expr| a.canon() == b.canon();
        if (same(&c.terms[0], &w.terms[0]) && same(&c.terms[1], &w.terms[1]))
            || (same(&c.terms[0], &w.terms[1]) && same(&c.terms[1], &w.terms[0]))
        {
            return Ok(format!(
                "identity: `{}` certifies the two sides equal at every point ({bound}), so the strict inequality holds at none",
                witness.id
            ));
        }
    }
    // null vector: min_eig(A) > c ≥ 0 (or ≥ c > 0) against A v = 0 with v ≢ 0
    let Expr::Call(f, args, _) = &c.terms[0] else {
        return Err("no rule applies: the claim is neither `min_eig(A) > c` nor the witness's sides compared strictly".into());
    };
    let c_val = crate::eval::constant(&c.terms[1]);
    let strict_enough = match (c.rels[0], c_val) {
        (Rel::Gt, Some(v)) => v >= 0.0,
        (Rel::Ge, Some(v)) => v > 0.0,
        _ => false,
    };
    if f != "min_eig" || args.len() != 1 || !strict_enough {
        return Err(
            "no rule applies: the claim is not `min_eig(A) > c` with c ≥ 0 (or ≥ c with c > 0)"
                .into(),
        );
    }
    let Expr::Bin(Op::Mul, a, v, _) = &w.terms[0] else {
        return Err("the witness is not `A * v = 0`".into());
    };
    if a.canon() != args[0].canon() {
        return Err(format!(
            "the witness's matrix `{}` is not the claim's `{}`",
            a.canon(),
            args[0].canon()
        ));
    }
    if !is_literal_zero(&w.terms[1]) {
        return Err("the witness's right side is not a literal zero (`zeros(n, 1)` or 0)".into());
    }
    let Some(k) = nonzero_at(unit, witness, v, seed) else {
        return Err(format!(
            "v = `{}` is zero (or not evaluable in the field) at {NONZERO_POINTS} field points: no null vector shown",
            v.canon()
        ));
    };
    Ok(format!(
        "null vector: `{}` certifies A·v ≡ 0 ({bound}) with v (at {}) non-zero at field point {k}, so v is a non-zero rational function, vᵀAv = 0 on an open dense set and λ_min(A) ≤ 0 there",
        witness.id,
        v.pos()
    ))
}

/// `zeros(…)` or the literal 0.
fn is_literal_zero(e: &Expr) -> bool {
    match e {
        Expr::Call(f, _, _) => f == "zeros",
        Expr::Num(x, None, _) => *x == 0.0,
        _ => false,
    }
}

/// The first of [`NONZERO_POINTS`] field points (1-based) at which an entry of `v` is
/// non-zero, from a stream of the witness's own.
fn nonzero_at(unit: &Unit, witness: &Claim, v: &Expr, seed: u64) -> Option<usize> {
    let mut rng = rng_for(seed, &format!("witness/{}", witness.id));
    (1..=NONZERO_POINTS).find(|_| {
        let point = draw_point(&mut rng, &unit.symbols);
        let vals: HashMap<String, FMat> =
            point.iter().map(|(k, d)| (k.clone(), d.value())).collect();
        fjet::reset();
        let Ok(x) = Env::new(&vals, &unit.lets).eval(v) else {
            return false;
        };
        let st = fjet::status();
        st.not_rational.is_none()
            && !st.div_zero
            && !st.truncated
            && x.e.iter().any(|e| !e.value().is_zero())
    })
}
