//! Exact verdicts: a claim's variant evaluated at independent random points of
//! $\mathrm{GF}(p)$ (see the [module docs](super) for what qualifies and what the bound means).

use super::FMat;
use super::fjet;
use super::sample::{FSample, draw_point};
use super::series::Series;
use crate::ast::{Claim, Override, Rel, Variant};
use crate::error::VerifyError;
use crate::eval::Env;
use crate::matrix::Mat;
use crate::program::Unit;
use crate::sample::rng_for;
use std::collections::HashMap;

/// Fewest points for `certified`.
pub const MIN_POINTS: usize = 2;
/// Most points tried before giving up on reaching [`TARGET_LOG2`].
pub const MAX_POINTS: usize = 32;
/// The error bound `certified` must reach: at most $2^{-100}$ per claim form.
pub const TARGET_LOG2: f64 = -100.0;
/// Most redraws (a denominator vanished at the point) per claim form.
pub const MAX_REDRAWS: usize = 100;
/// Float samples searched for a point strictly inside a claim's `assume` clauses.
pub const INTERIOR_SAMPLES: usize = 256;

/// The exact verdict of one form of a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExactVerdict {
    /// The identity holds at every field point tried; error bound in the result.
    Certified,
    /// A field point violates it.
    RefutedExactly,
    /// Its evaluation uses an operation that is not rational (named in the reason).
    NotRational,
    /// It is not an identity the field can test: an inequality, an equality `assume`, or an
    /// evaluation error in the field (reason given).
    NotApplicable,
    /// Rational, but no verdict: the degree bound reaches $p$, or denominators vanished at
    /// too many points.
    Undecided,
    /// Violated in the field, but the claim rests on an input the field cannot hold exactly:
    /// a domain that fixes an entry to a constant the field has no element for
    /// (`[sqrt(2), sqrt(2)]`, `pi`), or two numbers written that round to one double. The field evaluated the
    /// nearest double, not the number written, so the violation refutes nothing (named in
    /// the reason); the float verdict stands.
    InexactInput,
    /// It holds at every point, but the integers behind its difference may be so large
    /// ([`crate::exact::height`]) that a random prime of $[2^{60}, 2^{61})$ divides them with
    /// probability near 1: a zero in the field need not be a zero. No certificate; the float
    /// verdict stands.
    NotCertifiable,
}

impl ExactVerdict {
    /// Every verdict, in the order the reports count them.
    pub const ALL: [ExactVerdict; 7] = [
        ExactVerdict::Certified,
        ExactVerdict::RefutedExactly,
        ExactVerdict::NotRational,
        ExactVerdict::NotApplicable,
        ExactVerdict::Undecided,
        ExactVerdict::InexactInput,
        ExactVerdict::NotCertifiable,
    ];
    /// `certified`, `refuted-exactly`, `not-rational`, `not-applicable`, `undecided`,
    /// `inexact-input`, `not-certifiable`.
    ///
    /// # Example
    /// ```
    /// assert_eq!(hauv_verify::exact::ExactVerdict::RefutedExactly.name(), "refuted-exactly");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            ExactVerdict::Certified => "certified",
            ExactVerdict::RefutedExactly => "refuted-exactly",
            ExactVerdict::NotRational => "not-rational",
            ExactVerdict::NotApplicable => "not-applicable",
            ExactVerdict::Undecided => "undecided",
            ExactVerdict::InexactInput => "inexact-input",
            ExactVerdict::NotCertifiable => "not-certifiable",
        }
    }
    /// Did the claim qualify for exact mode (a rational identity)?
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::ExactVerdict;
    /// assert!(ExactVerdict::Certified.qualifies() && !ExactVerdict::NotRational.qualifies());
    /// ```
    pub fn qualifies(self) -> bool {
        matches!(
            self,
            ExactVerdict::Certified
                | ExactVerdict::RefutedExactly
                | ExactVerdict::Undecided
                | ExactVerdict::InexactInput
                | ExactVerdict::NotCertifiable
        )
    }
}

/// The exact result of one form of a claim.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactResult {
    /// The verdict.
    pub verdict: ExactVerdict,
    /// Why it does not qualify, or where it is refuted.
    pub reason: Option<String>,
    /// Field points at which the claim was evaluated.
    pub points: usize,
    /// Points redrawn because a denominator vanished there.
    pub redrawn: usize,
    /// Degree bound of the difference's numerator (largest over the links and entries).
    pub degree: u64,
    /// Degree bound of the redrawn denominators.
    pub divisor_degree: u64,
    /// Bound on $\log_2$ of the 1-norm of the difference's integer numerator (largest over
    /// the links, entries and points; [`crate::exact::height`]): at most $\lfloor h/60\rfloor$
    /// primes of the range divide a non-zero integer below $2^h$.
    pub height_bits: f64,
    /// For `certified`: $\log_2$ of the bound on the probability that a false identity passes
    /// every point; `None` when the difference is a constant (the bound is 0).
    pub log2_error: Option<f64>,
    /// `assume` clauses ignored in the field (inequalities: see the module docs).
    pub ignored_assumptions: usize,
}

impl ExactResult {
    fn stop(verdict: ExactVerdict, reason: String) -> ExactResult {
        ExactResult {
            verdict,
            reason: Some(reason),
            points: 0,
            redrawn: 0,
            degree: 0,
            divisor_degree: 0,
            height_bits: 0.0,
            log2_error: None,
            ignored_assumptions: 0,
        }
    }
    /// The error bound as text: `≤ 2^-123`, `0` (constant difference) or `-`. The exponent
    /// is rounded up, towards the weaker statement: an established $2^{-100.4}$ prints as
    /// $\le 2^{-100}$, which is true, never as $\le 2^{-101}$, which is not established.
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
    /// let prog = hauv_verify::Program { units: vec![unit] };
    /// let r = hauv_verify::exact::check_program(&prog, 1);
    /// assert!(r[0].1[0].bound_text().starts_with("≤ 2^-"), "{}", r[0].1[0].bound_text());
    /// ```
    pub fn bound_text(&self) -> String {
        match (self.verdict, self.log2_error) {
            (ExactVerdict::Certified, Some(l)) => format!("≤ 2^{}", l.ceil() as i64),
            (ExactVerdict::Certified, None) => "0".into(),
            _ => "-".into(),
        }
    }
}

/// The symbols' values at a point.
fn values(s: &FSample) -> HashMap<String, FMat> {
    s.iter().map(|(k, d)| (k.clone(), d.value())).collect()
}

/// Applies `with` overrides in the field, like the float path: `x const` zeroes the
/// derivatives, `ddt(x) = e` sets the first derivative to the value of `e`.
fn apply_overrides<'a>(
    unit: &'a Unit,
    s: &mut FSample,
    overrides: impl Iterator<Item = &'a Override> + Clone,
) -> Result<(), VerifyError> {
    for o in overrides.clone() {
        if let Override::Const(n) = o
            && let Some(d) = s.get_mut(n)
        {
            for ser in &mut d.series {
                let mut c = [crate::exact::Fp::ZERO; 4];
                c[0] = ser.c[0];
                // the value's fraction stays; zeroed rates only shrink the 1-norm
                *ser = Series {
                    height: ser.height,
                    ..Series::sampled(c)
                };
            }
        }
    }
    for o in overrides {
        if let Override::Rate(n, e) = o {
            let vals = values(s);
            let v = Env::new(&vals, &unit.lets).eval(e)?;
            let d = s.get_mut(n).expect("checked at load");
            if d.rows != v.rows || d.cols != v.cols {
                return Err(VerifyError::shape(
                    e.pos(),
                    &format!("with ddt({n}) ="),
                    crate::value::Shape(d.rows, d.cols),
                    v.shape(),
                ));
            }
            for (ser, x) in d.series.iter_mut().zip(&v.e) {
                ser.c[1] = x.value();
                // x0 + (N/D)τ + …: numerator max(n_x + d, n + 1), denominator d
                ser.num = (ser.num.saturating_add(x.s.den)).max(x.s.num.saturating_add(1));
                ser.den = ser.den.saturating_add(x.s.den);
                // the old series plus (N/D)·τ: a sum's height (the old rate's term included)
                ser.height = ser.height.sum(x.s.height);
            }
            FMat::status(e.pos())?;
        }
    }
    Ok(())
}

/// What one point gave.
enum Point {
    /// Holds at the point, with the difference's degree bound and the bits of its height.
    Holds(u64, f64),
    /// Violated: which link and entry.
    Violated(usize, usize),
}

fn evaluate_point(
    unit: &Unit,
    claim: &Claim,
    var: &Variant,
    s: &mut FSample,
) -> Result<Point, VerifyError> {
    fjet::reset();
    apply_overrides(unit, s, claim.with.iter().chain(&var.with))?;
    let vals = values(s);
    let env = Env::new(&vals, &unit.lets);
    let terms: Vec<std::rc::Rc<FMat>> = var
        .relation
        .terms
        .iter()
        .map(|t| env.eval_rc(t))
        .collect::<Result<_, _>>()?;
    let mut degree = 0;
    let mut height_bits: f64 = 0.0;
    for k in 0..var.relation.rels.len() {
        let (a, b) = (&terms[k], &terms[k + 1]);
        let (na, nb) = (a.e.len(), b.e.len());
        if na != nb && na != 1 && nb != 1 {
            return Err(VerifyError::shape(&var.pos, "=", a.shape(), b.shape()));
        }
        for i in 0..na.max(nb) {
            let d = a.e[if na == 1 { 0 } else { i }].minus(b.e[if nb == 1 { 0 } else { i }]);
            let zero = d.value().is_zero();
            FMat::status(&var.pos)?;
            if !zero {
                return Ok(Point::Violated(k, i));
            }
            degree = degree.max(d.s.num);
            height_bits = height_bits.max(d.s.height.num_bits());
        }
    }
    Ok(Point::Holds(degree, height_bits))
}

/// Is there a float sample strictly inside the claim's assumptions (by more than the failure
/// threshold)? Ignoring an inequality in the field is sound only when the set it describes
/// has an interior (a rational identity that holds on an open set holds everywhere); a
/// strict point is the witness (continuity gives it a neighbourhood). Up to
/// [`INTERIOR_SAMPLES`] samples of the claim's domain, from a stream of their own.
fn assumptions_have_interior(unit: &Unit, claim: &Claim, var: &Variant, seed: u64) -> bool {
    let mut rng = rng_for(
        seed,
        &format!("interior/{}/{}", claim.id, var.form.seed_key()),
    );
    (0..INTERIOR_SAMPLES).any(|_| {
        let base = crate::sample::draw_sample(&mut rng, &unit.symbols);
        crate::check::strictly_inside(unit, claim, var, &base)
    })
}

/// The inputs of a claim's form that the field cannot hold exactly: the symbols it reaches
/// (through its relation, its overrides and every `let` on the way) whose domain fixes an
/// entry to a constant the field has no element for (`[sqrt(2), sqrt(2)]`). Decimal
/// literals are not among them: the field holds `0.1` as $1/10$ exactly.
fn inexact_inputs(unit: &Unit, claim: &Claim, var: &Variant) -> Vec<String> {
    let mut exprs: Vec<&crate::ast::Expr> = var.relation.terms.iter().collect();
    let mut names: Vec<String> = Vec::new();
    for o in claim.with.iter().chain(&var.with) {
        match o {
            Override::Rate(n, e) => {
                exprs.push(e);
                names.push(n.clone());
            }
            Override::Const(n) => names.push(n.clone()),
        }
    }
    names.extend(crate::program::symbols_used(unit, &exprs));
    unit.symbols
        .iter()
        .filter(|s| names.contains(&s.name))
        .filter_map(|s| {
            s.inexact_fixed
                .as_ref()
                .map(|(p, what)| format!("`{}` fixed by its domain at {p} to {what}", s.name))
        })
        .collect()
}

/// The name of a form's random stream: its claim ID and form name, and a hash of everything
/// its value depends on as parsed — the relation, the overrides, every `let` and every
/// symbol declaration of the file. The points are then fixed for a fixed file
/// (reproducible), but a claim cannot be written to vanish at them: changing the claim's
/// text changes its points (a claim built on the points of another text is refuted, see the
/// tests).
///
/// # Example
/// ```
/// let a = hauv_verify::load_text("t.hauv", "symbol a : scalar in [1, 2]\nclaim c \"c\": a = a\n").unwrap();
/// let b = hauv_verify::load_text("t.hauv", "symbol a : scalar in [1, 2]\nclaim c \"c\": a = a * 1\n").unwrap();
/// use hauv_verify::exact::check::point_key;
/// let key = |u: &hauv_verify::Unit| point_key(u, &u.claims[0], &u.claims[0].printed);
/// assert_eq!(key(&a), key(&a.clone()));
/// assert_ne!(key(&a), key(&b)); // same ID, same form, another text: other points
/// ```
pub fn point_key(unit: &Unit, claim: &Claim, var: &Variant) -> String {
    let mut text = String::new();
    let rel = &var.relation;
    for (k, t) in rel.terms.iter().enumerate() {
        if k > 0 {
            text.push_str(&format!(" {:?} ", rel.rels[k - 1]));
        }
        text.push_str(&t.canon());
    }
    for o in claim.with.iter().chain(&var.with) {
        text.push_str(&format!(" with {}", o.canon()));
    }
    let mut lets: Vec<_> = unit.lets.values().collect();
    lets.sort_by(|a, b| a.name.cmp(&b.name));
    for l in lets {
        text.push_str(&format!(
            "\nlet {}({})={}",
            l.name,
            l.params.join(","),
            l.body.canon()
        ));
    }
    for sy in &unit.symbols {
        text.push_str(&format!(
            "\nsymbol {} {}x{} {} {:?} {:?}",
            sy.name, sy.rows, sy.cols, sy.varying, sy.domain, sy.rates
        ));
    }
    format!(
        "exact/{}/{}/{:016x}",
        claim.id,
        var.form.seed_key(),
        crate::sample::claim_seed(0, &text)
    )
}

/// The exact verdict of a claim's form `var` (printed, a reading, or corrected).
///
/// # Example
/// ```
/// const SRC: &str = "
/// symbol x : vec3 in [-2, 2]
/// symbol y : vec3 in [-2, 2]
/// let Sp(a) = [0, -a[1], a[2]; a[1], 0, -a[3]; -a[2], a[3], 0]
/// claim S.cross \"x∧y = S(x)y\": Sp(x) * y = x ^ y
///   evidence independent \"the printed matrix against the cross product\"
///   corrected: S(x) * y = x ^ y
///   because \"the printed matrix swaps x1 and x3\"
/// claim jacobi \"a triple product\": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
/// ";
/// use hauv_verify::exact::{ExactVerdict, check_claim};
/// let prog = hauv_verify::load_texts(&[("t.hauv", SRC)]).unwrap();
/// let (unit, claim) = prog.claims().next().unwrap();
/// let r = check_claim(unit, claim, &claim.printed, 1);
/// assert_eq!(r.verdict, ExactVerdict::RefutedExactly);
/// ```
pub fn check_claim(unit: &Unit, claim: &Claim, var: &Variant, seed: u64) -> ExactResult {
    crate::limits::on_eval_threads(|| check_claim_here(unit, claim, var, seed))
}

/// The body of [`check_claim`], on an evaluation thread.
fn check_claim_here(unit: &Unit, claim: &Claim, var: &Variant, seed: u64) -> ExactResult {
    if var.relation.rels.iter().any(|r| *r != Rel::Eq) {
        return ExactResult::stop(
            ExactVerdict::NotApplicable,
            "an inequality: GF(p) has no order".into(),
        );
    }
    if claim.assume.iter().any(|a| a.rels.contains(&Rel::Eq)) {
        return ExactResult::stop(
            ExactVerdict::NotApplicable,
            "an equality `assume` restricts the claim to a subvariety the field sampler cannot draw from".into(),
        );
    }
    if !claim.assume.is_empty() && !assumptions_have_interior(unit, claim, var, seed) {
        return ExactResult::stop(
            ExactVerdict::NotApplicable,
            format!(
                "the `assume` clauses hold strictly at none of {INTERIOR_SAMPLES} float samples: their set may have no interior (u*u <= 0 is the point u = 0), and the field ignores an assumption only where an open set of the reals satisfies it"
            ),
        );
    }
    let mut rng = rng_for(seed, &point_key(unit, claim, var));
    let mut res = ExactResult {
        ignored_assumptions: claim.assume.len(),
        ..ExactResult::stop(ExactVerdict::Certified, String::new())
    };
    res.reason = None;
    let (p_min, _) = crate::exact::field::PRIME_RANGE;
    let primes = crate::exact::field::primes_in_range_lower_bound();
    while res.points < MAX_POINTS {
        if crate::limits::should_stop() {
            break; // the caller reports the stop; the report is not used
        }
        // a fresh prime for every point, drawn after the claim is fixed: no constant of the
        // claim can be chosen to vanish modulo it
        let prime = crate::exact::field::random_prime(&mut rng);
        let (outcome, status) = crate::exact::field::with_modulus(prime, || {
            let mut s = draw_point(&mut rng, &unit.symbols);
            let outcome = evaluate_point(unit, claim, var, &mut s);
            (outcome, fjet::status())
        });
        res.divisor_degree = res.divisor_degree.max(status.divisor_degree);
        match outcome {
            Ok(Point::Holds(d, h)) => {
                res.points += 1;
                res.degree = res.degree.max(d);
                res.height_bits = res.height_bits.max(h);
            }
            Ok(Point::Violated(link, entry)) => {
                res.points += 1;
                let at = format!(
                    "violated at field point {} (entry {} of link {})",
                    res.points,
                    entry + 1,
                    link + 1
                );
                let inexact = inexact_inputs(unit, claim, var);
                if inexact.is_empty() {
                    res.verdict = ExactVerdict::RefutedExactly;
                    res.reason = Some(at);
                } else {
                    res.verdict = ExactVerdict::InexactInput;
                    res.reason = Some(format!(
                        "{at}, but the claim rests on {}: the field evaluated the nearest double, not the number written",
                        inexact.join("; ")
                    ));
                }
                return res;
            }
            Err(VerifyError::FieldZero { pos }) => {
                res.redrawn += 1;
                if res.redrawn > MAX_REDRAWS {
                    res.verdict = ExactVerdict::Undecided;
                    res.reason = Some(format!(
                        "a denominator vanished at {} points (last at {pos})",
                        res.redrawn
                    ));
                    return res;
                }
                continue;
            }
            Err(VerifyError::NotRational { pos, op }) => {
                return ExactResult::stop(ExactVerdict::NotRational, format!("{op} at {pos}"));
            }
            Err(e) => {
                return ExactResult::stop(
                    ExactVerdict::NotApplicable,
                    format!("cannot be evaluated in the field: {e}"),
                );
            }
        }
        // one point passes a false identity only if its prime divides the content of the
        // difference's numerator — a non-zero integer below 2^h, so divisible by at most
        // ⌊h/60⌋ primes of the range, each drawn with probability at most 1/N — or if the
        // point is a root of that numerator modulo the prime: d/(p − D), p ≥ 2^60
        let aliasing = (res.height_bits / (p_min as f64).log2()).floor() / primes;
        let room = (p_min as f64 - res.divisor_degree as f64).max(1.0);
        let root = res.degree as f64 / room;
        let per_point = aliasing + root;
        if per_point == 0.0 {
            // a constant difference with no room for aliasing: a zero is a zero
            res.log2_error = None;
            if res.points >= MIN_POINTS {
                return res;
            }
            continue;
        }
        if per_point >= 1.0 {
            let (verdict, why) = if aliasing >= root {
                (
                    ExactVerdict::NotCertifiable,
                    format!(
                        "holds at {} field point(s), but the integers behind the difference may reach {}: so many primes could divide them that a random prime of [2^60, 2^61) proves nothing",
                        res.points,
                        if res.height_bits.is_finite() {
                            format!("2^{:.0}", res.height_bits)
                        } else {
                            "beyond any bound the checker tracks".into()
                        }
                    ),
                )
            } else {
                (
                    ExactVerdict::Undecided,
                    format!(
                        "the degree bound {} is not below the primes ≥ 2^60",
                        res.degree
                    ),
                )
            };
            res.verdict = verdict;
            res.log2_error = None;
            res.reason = Some(why);
            return res;
        }
        let total = per_point.log2() * res.points as f64;
        res.log2_error = Some(total);
        if res.points >= MIN_POINTS && total <= TARGET_LOG2 {
            return res;
        }
    }
    res.verdict = ExactVerdict::Undecided;
    res.reason = Some(format!(
        "{MAX_POINTS} points reach only 2^{:.0}",
        res.log2_error.unwrap_or(0.0)
    ));
    res
}

/// Exact results of every form of every claim of a program (in load order), in parallel over
/// claims; the results do not depend on the thread count (each form has its own generator).
///
/// # Example
/// ```
/// const SRC: &str = "
/// symbol x : vec3 in [-2, 2]
/// symbol y : vec3 in [-2, 2]
/// let Sp(a) = [0, -a[1], a[2]; a[1], 0, -a[3]; -a[2], a[3], 0]
/// claim S.cross \"x∧y = S(x)y\": Sp(x) * y = x ^ y
///   evidence independent \"the printed matrix against the cross product\"
///   corrected: S(x) * y = x ^ y
///   because \"the printed matrix swaps x1 and x3\"
/// claim jacobi \"a triple product\": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
/// ";
/// use hauv_verify::exact::{ExactVerdict, check_program};
/// let prog = hauv_verify::load_texts(&[("t.hauv", SRC)]).unwrap();
/// let r = check_program(&prog, 1);
/// assert_eq!(r[1].0, "jacobi");
/// assert_eq!(r[1].1[0].verdict, ExactVerdict::Certified); // an identity over the rationals, checked modulo random primes
/// ```
pub fn check_program(prog: &crate::program::Program, seed: u64) -> Vec<(String, Vec<ExactResult>)> {
    crate::limits::on_eval_threads(|| check_program_here(prog, seed))
}

/// The body of [`check_program`], on the evaluation threads.
fn check_program_here(
    prog: &crate::program::Program,
    seed: u64,
) -> Vec<(String, Vec<ExactResult>)> {
    use rayon::prelude::*;
    let claims: Vec<(&Unit, &Claim)> = prog
        .units
        .iter()
        .flat_map(|u| u.claims.iter().map(move |c| (u, c)))
        .collect();
    claims
        .par_iter()
        .map(|(u, c)| {
            let r = crate::check::variants(c)
                .into_iter()
                .map(|v| check_claim_here(u, c, v, seed))
                .collect();
            (c.id.clone(), r)
        })
        .collect()
}
