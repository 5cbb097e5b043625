//! Checking claims: random sampling, a local search for inequalities, and counterexample
//! minimisation.
//!
//! **Tolerance.** Every value carries a magnitude jet bounding the sum of the absolute values
//! of the terms that produced it ([`crate::value::Value`]). For an equality the score of a
//! sample is the relative residual $\rho = \max_i |l_i - r_i| / (\mathrm{mag}(l_i) + \mathrm{mag}(r_i))$:
//! a true identity leaves only rounding, $\rho \lesssim n\,\epsilon_{mach}$ for $n$ roundings.
//! An inequality $a \le b$ scores $\delta = (a - b)/(\mathrm{mag}(a) + \mathrm{mag}(b))$.
//!
//! **One rule for every relation.** A sample *fails* only if its score exceeds [`FAIL`]
//! $= 10^{-8}$, far beyond rounding. It *passes* if the score is at most [`TOL`]
//! $= 1024\,\epsilon_{mach}$ (room for ~1000 roundings); in between it is *marginal*, counts
//! as passing, and the claim's note says how many. For a strict inequality $a < b$ a pass
//! needs $\delta < -$[`TOL`]: a score in $[-\mathrm{TOL}, \mathrm{FAIL}]$ is a *tie within
//! rounding* — floating point cannot tell $a < b$ from $a = b$ there — and a claim with ties
//! and no failure is `inconclusive`, never `fails`.
//!
//! **Verdicts.** `fails` if some sample fails (a counterexample, minimised); otherwise
//! `inconclusive` when the samples cannot support a verdict — a sample whose evaluation errs,
//! gives NaN or overflows is *rejected* (not a failure), and more than [`MAX_REJECTED`] of them,
//! fewer than [`MIN_VALID`] valid samples, or any tie make the claim inconclusive, with the
//! reason — and `holds` otherwise. Samples outside an `assume` are *excluded*: they are not in
//! the claim's domain and do not count as rejected.

use crate::ast::{Claim, Override, Rel, Relation, Variant};
use crate::error::VerifyError;
use crate::eval::Env;
use crate::matrix::Mat;
use crate::program::Unit;
use crate::sample::{Sample, draw_sample, rng_for};
use crate::search::{climb, describe, minimise};
use crate::value::{Jet, Value};

/// Pass threshold on the relative residual: 1024 machine epsilons.
pub const TOL: f64 = 1024.0 * f64::EPSILON;
/// Failure threshold: a residual this far beyond rounding is a real failure.
pub const FAIL: f64 = 1e-8;
/// Largest fraction of rejected samples (evaluation error, NaN, overflow) a verdict other than
/// `fails` tolerates; beyond it the claim is `inconclusive`.
pub const MAX_REJECTED: f64 = 0.1;
/// Fewest valid samples for `holds` (or all of them if fewer are asked for).
pub const MIN_VALID: usize = 50;

/// The verdict of one form of a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Every valid sample passed, enough of them, no tie.
    Holds,
    /// A sample failed beyond [`FAIL`].
    Fails,
    /// No failure, but the samples cannot support a verdict (see the result's `reason`).
    Inconclusive,
}

impl Outcome {
    /// `holds`, `fails` or `inconclusive`.
    ///
    /// # Example
    /// ```
    /// assert_eq!(hauv_verify::Outcome::Holds.name(), "holds");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Holds => "holds",
            Outcome::Fails => "fails",
            Outcome::Inconclusive => "inconclusive",
        }
    }
}

/// How many samples and how hard to search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Random samples per claim variant.
    pub samples: usize,
    /// Seed; each claim's generator is derived from (seed, claim ID).
    pub seed: u64,
    /// Hill-climbing steps per start for inequalities.
    pub search_steps: usize,
    /// Budget of one evaluation (the claims of one group at one sample), in elementary
    /// operations ([`crate::limits::DEFAULT_MAX_WORK`]; `hauv verify --max-work`): past it the
    /// evaluation is an error naming the place.
    pub max_work: u64,
    /// Budget of the whole run, every claim at every sample
    /// ([`crate::limits::DEFAULT_MAX_RUN_WORK`]; `--max-total-work`): past it the run stops and
    /// [`crate::report::Report::cut_short`] says so.
    pub max_run_work: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            samples: 2000,
            seed: 1,
            search_steps: 400,
            max_work: crate::limits::DEFAULT_MAX_WORK,
            max_run_work: crate::limits::DEFAULT_MAX_RUN_WORK,
        }
    }
}

/// Status of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Status {
    Pass,
    Marginal,
    /// A strict inequality within rounding of equality.
    Tie,
    Fail,
}

/// The float check of one form (printed, a reading, or corrected) of a claim; its
/// [`crate::verdict::FormResult`] pairs it with the form and exact mode's result.
#[derive(Debug, Clone, PartialEq)]
pub struct FloatResult {
    /// The verdict.
    pub outcome: Outcome,
    /// Why it is inconclusive (or, for `fails`/`holds`, `None`).
    pub reason: Option<String>,
    /// Largest score over the valid samples (relative residual, or δ for inequalities);
    /// always finite, `-inf` only when there was no valid sample.
    pub residual: f64,
    /// The failing link of a chain (0-based), if it failed.
    pub link: Option<usize>,
    /// Minimised counterexample, if it failed.
    pub counterexample: Option<String>,
    /// Samples evaluated.
    pub evaluated: usize,
    /// Samples rejected: evaluation error, NaN, overflow, model singularity.
    pub rejected: usize,
    /// The first rejection's reason.
    pub rejection: Option<String>,
    /// Samples outside the claim's `assume` (not in its domain; not counted as rejected).
    pub excluded: usize,
    /// Samples above the rounding estimate but below the failure threshold.
    pub marginal: usize,
    /// Samples where a strict inequality ties within rounding.
    pub ties: usize,
}

impl FloatResult {
    /// Did it hold?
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
    /// let r = hauv_verify::report::run(&prog, &hauv_verify::Settings { samples: 100, ..Default::default() }, &[]);
    /// assert!(r.claims[0].printed.holds());
    /// ```
    pub fn holds(&self) -> bool {
        self.outcome == Outcome::Holds
    }
}

/// Applies `with` overrides to a sample: `x const` zeroes the derivatives of `x`;
/// `ddt(x) = e` sets the first derivative of `x` to the value of `e` at the sampled instant.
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
/// use hauv_verify::{check::apply_overrides, sample::{draw_sample, rng_for}};
/// let base = draw_sample(&mut rng_for(1, "c"), &unit.symbols);
/// let v = &unit.claims[0].readings[0];
/// let s = apply_overrides(&unit, &base, v.with.iter()).unwrap();
/// assert!(s["x"].v.iter().all(|j| j.v1 == 0.0 && j.v2 == 0.0)); // x const: no derivatives
/// assert!(base["x"].v.iter().any(|j| j.v1 != 0.0));
/// ```
pub fn apply_overrides<'a>(
    unit: &Unit,
    base: &Sample,
    overrides: impl Iterator<Item = &'a Override> + Clone,
) -> Result<Sample, VerifyError> {
    let mut s = base.clone();
    for o in overrides.clone() {
        if let Override::Const(n) = o
            && let Some(v) = s.get_mut(n)
        {
            for (j, m) in v.v.iter_mut().zip(v.mag.iter_mut()) {
                *j = Jet::from_re(j.re);
                *m = Jet::from_re(m.re);
            }
        }
    }
    for o in overrides {
        if let Override::Rate(n, e) = o {
            let val = Env::new(&s, &unit.lets).eval(e)?;
            let target = s.get_mut(n).expect("checked at load");
            if target.shape() != val.shape() {
                return Err(VerifyError::shape(
                    e.pos(),
                    &format!("with ddt({n}) ="),
                    target.shape(),
                    val.shape(),
                ));
            }
            for i in 0..target.v.len() {
                target.v[i].v1 = val.v[i].re;
                target.mag[i].v1 = val.mag[i].re;
            }
        }
    }
    Ok(s)
}

/// Why a sample could not be scored.
pub(crate) enum Reject {
    /// Evaluation error (message) — a model singularity, a shape error at this sample, …
    Error(String),
    /// A side evaluated to NaN or ±inf, or the residual overflowed.
    NonFinite(String),
}

impl Reject {
    fn message(self) -> String {
        match self {
            Reject::Error(m) | Reject::NonFinite(m) => m,
        }
    }
}

/// Scores a relation at a sample: per link (score, status).
fn score<'a>(env: &Env<'a, Value>, rel: &'a Relation) -> Result<Vec<(f64, Status)>, Reject> {
    let vals: Vec<std::rc::Rc<Value>> = rel
        .terms
        .iter()
        .map(|t| env.eval_rc(t))
        .collect::<Result<_, _>>()
        .map_err(|e| Reject::Error(e.to_string()))?;
    let mut out = Vec::with_capacity(rel.rels.len());
    for (k, r) in rel.rels.iter().enumerate() {
        let (a, b) = (&vals[k], &vals[k + 1]);
        let n = a.v.len().max(b.v.len());
        let get = |v: &Value, i: usize| {
            if v.v.len() == 1 {
                (v.v[0].re, v.mag[0].re)
            } else {
                (v.v[i].re, v.mag[i].re)
            }
        };
        let mut worst = f64::NEG_INFINITY;
        for i in 0..n {
            let ((x, mx), (y, my)) = (get(a, i), get(b, i));
            if !(x.is_finite() && y.is_finite() && mx.is_finite() && my.is_finite()) {
                let side = if x.is_finite() && mx.is_finite() {
                    k + 1
                } else {
                    k
                };
                return Err(Reject::NonFinite(format!(
                    "term {} of the relation is {} (entry {})",
                    side + 1,
                    if get(&vals[side], i).0.is_nan() || get(&vals[side], i).1.is_nan() {
                        "NaN"
                    } else {
                        "infinite (overflow)"
                    },
                    i + 1
                )));
            }
            let scale = (mx + my).max(f64::MIN_POSITIVE);
            let s = match r {
                Rel::Eq => (x - y).abs() / scale,
                Rel::Le | Rel::Lt => (x - y) / scale,
                Rel::Ge | Rel::Gt => (y - x) / scale,
            };
            if !s.is_finite() {
                return Err(Reject::NonFinite(
                    "the residual overflowed (sides of opposite sign near the largest float)"
                        .into(),
                ));
            }
            worst = worst.max(s);
        }
        let status = if worst > FAIL {
            Status::Fail
        } else if matches!(r, Rel::Lt | Rel::Gt) && worst >= -TOL {
            Status::Tie
        } else if worst <= TOL {
            Status::Pass
        } else {
            Status::Marginal
        };
        out.push((worst, status));
    }
    Ok(out)
}

/// Outcome of evaluating a variant at one sample.
pub(crate) enum Eval {
    /// Could not be evaluated (reason).
    Rejected(String),
    /// Outside the claim's `assume`.
    Excluded,
    Scored(Vec<(f64, Status)>),
}

pub(crate) fn evaluate(unit: &Unit, claim: &Claim, var: &Variant, base: &Sample) -> Eval {
    let sample = match apply_overrides(unit, base, claim.with.iter().chain(&var.with)) {
        Ok(s) => s,
        Err(e) => return Eval::Rejected(format!("in a `with` rate: {e}")),
    };
    let env = Env::new(&sample, &unit.lets);
    evaluate_env(&env, claim, var)
}

/// Evaluates a variant in an environment already built (shared by every variant with the
/// same overrides at one sample).
fn evaluate_env<'a>(env: &Env<'a, Value>, claim: &'a Claim, var: &'a Variant) -> Eval {
    for a in &claim.assume {
        match score(env, a) {
            Ok(links) if links.iter().all(|(_, st)| *st == Status::Pass) => {}
            Ok(_) => return Eval::Excluded,
            Err(r) => return Eval::Rejected(format!("in an `assume`: {}", r.message())),
        }
    }
    match score(env, &var.relation) {
        Ok(links) => Eval::Scored(links),
        Err(r) => Eval::Rejected(r.message()),
    }
}

/// Does the sample lie strictly inside every `assume` of the claim, by more than the failure
/// threshold [`FAIL`] (relative)? Such a point has a neighbourhood inside the assumptions,
/// so their set has an interior: the witness exact mode needs before it ignores them.
pub(crate) fn strictly_inside(unit: &Unit, claim: &Claim, var: &Variant, base: &Sample) -> bool {
    let Ok(sample) = apply_overrides(unit, base, claim.with.iter().chain(&var.with)) else {
        return false;
    };
    let env = Env::new(&sample, &unit.lets);
    claim
        .assume
        .iter()
        .all(|a| score(&env, a).is_ok_and(|links| links.iter().all(|(s, _)| *s < -FAIL)))
}

pub(crate) fn failing(links: &[(f64, Status)]) -> Option<usize> {
    links.iter().position(|(_, st)| *st == Status::Fail)
}

pub(crate) fn objective(links: &[(f64, Status)]) -> f64 {
    links
        .iter()
        .map(|(s, _)| *s)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Running results of one variant over a chunk of samples.
#[derive(Clone)]
struct Acc {
    res: FloatResult,
    best: Vec<(f64, Sample)>,
    fail: Option<(usize, Sample)>,
}

impl Acc {
    fn new() -> Self {
        Acc {
            res: FloatResult {
                outcome: Outcome::Holds,
                reason: None,
                residual: f64::NEG_INFINITY,
                link: None,
                counterexample: None,
                evaluated: 0,
                rejected: 0,
                rejection: None,
                excluded: 0,
                marginal: 0,
                ties: 0,
            },
            best: Vec::new(),
            fail: None,
        }
    }
    fn record(&mut self, e: Eval, s: &Sample, is_ineq: bool) {
        match e {
            Eval::Rejected(why) => {
                self.res.rejected += 1;
                self.res.rejection.get_or_insert(why);
            }
            Eval::Excluded => self.res.excluded += 1,
            Eval::Scored(links) => {
                self.res.evaluated += 1;
                let obj = objective(&links);
                self.res.residual = self.res.residual.max(obj);
                if links.iter().any(|(_, st)| *st == Status::Marginal) {
                    self.res.marginal += 1;
                }
                if links.iter().any(|(_, st)| *st == Status::Tie) {
                    self.res.ties += 1;
                }
                if let Some(k) = failing(&links) {
                    if self.fail.is_none() {
                        self.fail = Some((k, s.clone()));
                    }
                } else if is_ineq
                    && (self.best.len() < 4 || self.best.last().is_some_and(|b| obj > b.0))
                {
                    self.best.push((obj, s.clone()));
                    self.best.sort_by(|a, b| b.0.total_cmp(&a.0));
                    self.best.truncate(4);
                }
            }
        }
    }
    fn merge(mut self, o: Acc) -> Acc {
        self.res.residual = self.res.residual.max(o.res.residual);
        self.res.evaluated += o.res.evaluated;
        self.res.rejected += o.res.rejected;
        self.res.excluded += o.res.excluded;
        self.res.marginal += o.res.marginal;
        self.res.ties += o.res.ties;
        if self.res.rejection.is_none() {
            self.res.rejection = o.res.rejection;
        }
        if self.fail.is_none() {
            self.fail = o.fail;
        }
        self.best.extend(o.best);
        self.best.sort_by(|a, b| b.0.total_cmp(&a.0));
        self.best.truncate(4);
        self
    }
}

/// The variants of a claim in report order: printed, readings, corrected.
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
/// assert_eq!(hauv_verify::check::variants(&unit.claims[0]).len(), 1); // printed only
/// ```
pub fn variants(c: &Claim) -> Vec<&Variant> {
    std::iter::once(&c.printed)
        .chain(&c.readings)
        .chain(&c.corrected)
        .collect()
}

/// Number of sample chunks: fixed (not the thread count), so results are identical for any
/// number of threads.
const CHUNKS: usize = 16;

/// Checks claims of one unit. All claims of a unit share the random samples (each sample is
/// one random point of every symbol of the file) and the values of the `let` definitions at
/// that sample, which makes a file of many claims over one model cheap. Returns, per claim,
/// the results of [`variants`].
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
/// let claims: Vec<_> = unit.claims.iter().collect();
/// let r = hauv_verify::check::check_unit(&unit, &claims, &hauv_verify::Settings { samples: 100, ..Default::default() });
/// assert!(r.iter().all(|forms| forms[0].holds()));
/// ```
pub fn check_unit(unit: &Unit, claims: &[&Claim], set: &Settings) -> Vec<Vec<FloatResult>> {
    crate::limits::within_settings(set, || check_unit_here(unit, claims, set))
}

/// The body of [`check_unit`], on the evaluation threads.
fn check_unit_here(unit: &Unit, claims: &[&Claim], set: &Settings) -> Vec<Vec<FloatResult>> {
    use rayon::prelude::*;
    let jobs: Vec<(usize, &Claim, &Variant)> = claims
        .iter()
        .enumerate()
        .flat_map(|(ci, c)| variants(c).into_iter().map(move |v| (ci, *c, v)))
        .collect();
    // group variants by their overrides: one environment per group and sample
    let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
    for (j, (_, c, v)) in jobs.iter().enumerate() {
        let key: String = c
            .with
            .iter()
            .chain(&v.with)
            .map(|o| o.canon())
            .collect::<Vec<_>>()
            .join(";");
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, members)) => members.push(j),
            None => groups.push((key, vec![j])),
        }
    }
    let is_ineq: Vec<bool> = jobs
        .iter()
        .map(|(_, _, v)| v.relation.rels.iter().any(|r| *r != Rel::Eq))
        .collect();
    let per_chunk = set.samples.div_ceil(CHUNKS);
    let accs: Vec<Acc> = (0..CHUNKS)
        .into_par_iter()
        .map(|chunk| {
            let mut accs: Vec<Acc> = jobs.iter().map(|_| Acc::new()).collect();
            let mut rng = rng_for(set.seed, &format!("{}#{chunk}", unit.file));
            let n = per_chunk.min(set.samples.saturating_sub(chunk * per_chunk));
            for _ in 0..n {
                if crate::limits::should_stop() {
                    break; // a signal, or the run's work budget: the caller reports it
                }
                let base = draw_sample(&mut rng, &unit.symbols);
                for (_, members) in &groups {
                    let (_, c0, v0) = jobs[members[0]];
                    let sample = apply_overrides(unit, &base, c0.with.iter().chain(&v0.with));
                    let sample = match sample {
                        Ok(s) => s,
                        Err(e) => {
                            for j in members {
                                accs[*j].record(
                                    Eval::Rejected(format!("in a `with` rate: {e}")),
                                    &base,
                                    false,
                                );
                            }
                            continue;
                        }
                    };
                    let env = Env::new(&sample, &unit.lets);
                    for &j in members {
                        let (_, c, v) = jobs[j];
                        accs[j].record(evaluate_env(&env, c, v), &base, is_ineq[j]);
                    }
                    crate::limits::charge_run(env.work());
                }
            }
            accs
        })
        .reduce_with(|a, b| a.into_iter().zip(b).map(|(x, y)| x.merge(y)).collect())
        .unwrap_or_default();
    let finished: Vec<FloatResult> = jobs
        .par_iter()
        .zip(accs)
        .map(|(&(_, c, v), acc)| finish(unit, c, v, acc, set))
        .collect();
    let mut out: Vec<Vec<FloatResult>> = vec![Vec::new(); claims.len()];
    for ((ci, _, _), r) in jobs.iter().zip(finished) {
        out[*ci].push(r);
    }
    out
}

/// Local search (inequalities), minimisation and description of a failure.
fn finish(unit: &Unit, claim: &Claim, var: &Variant, acc: Acc, set: &Settings) -> FloatResult {
    let Acc {
        mut res,
        best,
        mut fail,
    } = acc;
    let mut rng = rng_for(set.seed, &format!("{}/{}", claim.id, var.form.seed_key()));
    let is_ineq = var.relation.rels.iter().any(|r| *r != Rel::Eq);
    if fail.is_none() && is_ineq {
        for (_, start) in best {
            if let Some(found) = climb(
                unit,
                claim,
                var,
                start,
                set.search_steps,
                &mut rng,
                &mut res,
            ) {
                fail = Some(found);
                break;
            }
        }
    }
    if let Some((k, s)) = fail {
        res.outcome = Outcome::Fails;
        res.link = Some(k);
        let small = minimise(unit, claim, var, s);
        if let Eval::Scored(links) = evaluate(unit, claim, var, &small) {
            res.residual = res.residual.max(objective(&links));
        }
        let exprs: Vec<&crate::ast::Expr> = var
            .relation
            .terms
            .iter()
            .chain(claim.assume.iter().flat_map(|a| a.terms.iter()))
            .collect();
        let used = crate::program::symbols_used(unit, &exprs);
        res.counterexample = Some(describe(unit, &small, &used));
    }
    if res.outcome != Outcome::Fails {
        res.reason = inconclusive_reason(&res, set.samples);
        if res.reason.is_some() {
            res.outcome = Outcome::Inconclusive;
        }
    }
    res
}

/// Why a result without a failing sample cannot be called `holds` (see the module docs).
fn inconclusive_reason(r: &FloatResult, asked: usize) -> Option<String> {
    let why = |r: &FloatResult| {
        r.rejection
            .as_deref()
            .map(|m| format!(" (first: {m})"))
            .unwrap_or_default()
    };
    let tried = r.evaluated + r.rejected;
    let min_valid = MIN_VALID.min(asked.max(1));
    if r.evaluated == 0 && r.rejected == 0 {
        Some(format!(
            "no sample satisfied the assumptions ({} excluded)",
            r.excluded
        ))
    } else if r.evaluated == 0 {
        Some(format!("every sample was rejected{}", why(r)))
    } else if r.rejected as f64 > MAX_REJECTED * tried as f64 {
        Some(format!(
            "{} of {tried} samples rejected, more than {:.0} %{}",
            r.rejected,
            MAX_REJECTED * 100.0,
            why(r)
        ))
    } else if r.evaluated < min_valid {
        Some(format!(
            "only {} valid sample(s), fewer than {min_valid} ({} excluded by the assumptions, {} rejected)",
            r.evaluated, r.excluded, r.rejected
        ))
    } else if r.ties > 0 {
        Some(format!(
            "{} sample(s) tie within rounding: a strict inequality cannot be decided in floating point there",
            r.ties
        ))
    } else {
        None
    }
}

#[cfg(test)]
#[path = "check_tests.rs"]
mod tests;
