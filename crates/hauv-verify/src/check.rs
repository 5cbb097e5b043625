//! Checking claims: random sampling, a local search for inequalities, and counterexample
//! minimisation.
//!
//! **Tolerance.** Every value carries a magnitude jet bounding the sum of the absolute values
//! of the terms that produced it ([`crate::value::Value`]). For an equality the score of a
//! sample is the relative residual $\rho = \max_i |l_i - r_i| / (\mathrm{mag}(l_i) + \mathrm{mag}(r_i))$:
//! a true identity leaves only rounding, $\rho \lesssim n\,\epsilon_{mach}$ for $n$ roundings.
//! A sample *passes* if $\rho \le$ [`TOL`] $= 1024\,\epsilon_{mach}$ (room for ~1000 roundings), and
//! *fails* only if $\rho >$ [`FAIL`] $= 10^{-8}$, far beyond rounding; in between it counts as
//! passing and the claim's note says so. An inequality $a \le b$ scores
//! $\delta = (a - b)/(\mathrm{mag}(a) + \mathrm{mag}(b))$ with the same thresholds; a strict one
//! $a < b$ passes only if $\delta < -$[`TOL`] (a tie within rounding does not establish it).

use crate::ast::{Claim, Override, Rel, Relation, Variant};
use crate::error::VerifyError;
use crate::eval::Env;
use crate::program::Unit;
use crate::sample::{Sample, contains, draw_sample, rate_domain, rng_for};
use crate::value::{Jet, Value};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Pass threshold on the relative residual: 1024 machine epsilons.
pub const TOL: f64 = 1024.0 * f64::EPSILON;
/// Failure threshold: a residual this far beyond rounding is a real failure.
pub const FAIL: f64 = 1e-8;

/// How many samples and how hard to search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Random samples per claim variant.
    pub samples: usize,
    /// Seed; each claim's generator is derived from (seed, claim ID).
    pub seed: u64,
    /// Hill-climbing steps per start for inequalities.
    pub search_steps: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            samples: 2000,
            seed: 1,
            search_steps: 400,
        }
    }
}

/// Status of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Status {
    Pass,
    Marginal,
    Fail,
}

/// Result of checking one variant (printed, a reading, or corrected) of a claim.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantResult {
    /// Reading name ("" for printed, "corrected" for the corrected form).
    pub name: String,
    /// No sample failed.
    pub holds: bool,
    /// Largest score over the samples (relative residual, or δ for inequalities).
    pub residual: f64,
    /// The failing link of a chain (0-based), if it failed.
    pub link: Option<usize>,
    /// Minimised counterexample, if it failed.
    pub counterexample: Option<String>,
    /// Samples evaluated.
    pub evaluated: usize,
    /// Samples rejected (assumptions not met, NaN, model singularity).
    pub rejected: usize,
    /// Samples above the rounding estimate but below the failure threshold.
    pub marginal: usize,
}

/// Applies `with` overrides to a sample: `x const` zeroes the derivatives of `x`;
/// `ddt(x) = e` sets the first derivative of `x` to the value of `e` at the sampled instant.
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

/// Scores a relation at a sample: per link (score, status).
fn score<'a>(env: &Env<'a>, rel: &'a Relation) -> Result<Vec<(f64, Status)>, VerifyError> {
    let vals: Vec<std::rc::Rc<Value>> = rel
        .terms
        .iter()
        .map(|t| env.eval_rc(t))
        .collect::<Result<_, _>>()?;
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
            let scale = (mx + my).max(f64::MIN_POSITIVE);
            let s = match r {
                Rel::Eq => (x - y).abs() / scale,
                Rel::Le | Rel::Lt => (x - y) / scale,
                Rel::Ge | Rel::Gt => (y - x) / scale,
            };
            worst = if s.is_nan() || worst.is_nan() {
                f64::NAN
            } else {
                worst.max(s)
            };
        }
        let status = if worst.is_nan() {
            Status::Fail
        } else {
            match r {
                Rel::Lt | Rel::Gt => {
                    if worst < -TOL {
                        Status::Pass
                    } else {
                        Status::Fail
                    }
                }
                _ => {
                    if worst <= TOL {
                        Status::Pass
                    } else if worst > FAIL {
                        Status::Fail
                    } else {
                        Status::Marginal
                    }
                }
            }
        };
        out.push((worst, status));
    }
    Ok(out)
}

/// Outcome of evaluating a variant at one sample.
enum Eval {
    Rejected,
    Scored(Vec<(f64, Status)>),
}

fn evaluate(unit: &Unit, claim: &Claim, var: &Variant, base: &Sample) -> Eval {
    let sample = match apply_overrides(unit, base, claim.with.iter().chain(&var.with)) {
        Ok(s) => s,
        Err(_) => return Eval::Rejected,
    };
    let env = Env::new(&sample, &unit.lets);
    evaluate_env(&env, claim, var)
}

/// Evaluates a variant in an environment already built (shared by every variant with the
/// same overrides at one sample).
fn evaluate_env<'a>(env: &Env<'a>, claim: &'a Claim, var: &'a Variant) -> Eval {
    for a in &claim.assume {
        match score(env, a) {
            Ok(links)
                if links
                    .iter()
                    .all(|(s, st)| *st == Status::Pass && !s.is_nan()) => {}
            _ => return Eval::Rejected,
        }
    }
    match score(env, &var.relation) {
        Ok(links) if links.iter().any(|(s, _)| s.is_nan()) => Eval::Rejected,
        Ok(links) => Eval::Scored(links),
        Err(_) => Eval::Rejected,
    }
}

fn failing(links: &[(f64, Status)]) -> Option<usize> {
    links.iter().position(|(_, st)| *st == Status::Fail)
}

fn objective(links: &[(f64, Status)]) -> f64 {
    links
        .iter()
        .map(|(s, _)| *s)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Running results of one variant over a chunk of samples.
#[derive(Clone)]
struct Acc {
    res: VariantResult,
    best: Vec<(f64, Sample)>,
    fail: Option<(usize, Sample)>,
}

impl Acc {
    fn new(name: &str) -> Self {
        Acc {
            res: VariantResult {
                name: name.to_string(),
                holds: true,
                residual: f64::NEG_INFINITY,
                link: None,
                counterexample: None,
                evaluated: 0,
                rejected: 0,
                marginal: 0,
            },
            best: Vec::new(),
            fail: None,
        }
    }
    fn record(&mut self, e: Eval, s: &Sample, is_ineq: bool) {
        match e {
            Eval::Rejected => self.res.rejected += 1,
            Eval::Scored(links) => {
                self.res.evaluated += 1;
                let obj = objective(&links);
                self.res.residual = self.res.residual.max(obj);
                if links.iter().any(|(_, st)| *st == Status::Marginal) {
                    self.res.marginal += 1;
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
        self.res.marginal += o.res.marginal;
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
pub fn check_unit(unit: &Unit, claims: &[&Claim], set: &Settings) -> Vec<Vec<VariantResult>> {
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
            let mut accs: Vec<Acc> = jobs.iter().map(|(_, _, v)| Acc::new(&v.name)).collect();
            let mut rng = rng_for(set.seed, &format!("{}#{chunk}", unit.file));
            let n = per_chunk.min(set.samples.saturating_sub(chunk * per_chunk));
            for _ in 0..n {
                let base = draw_sample(&mut rng, &unit.symbols);
                for (_, members) in &groups {
                    let (_, c0, v0) = jobs[members[0]];
                    let sample = apply_overrides(unit, &base, c0.with.iter().chain(&v0.with));
                    let Ok(sample) = sample else {
                        members.iter().for_each(|j| accs[*j].res.rejected += 1);
                        continue;
                    };
                    let env = Env::new(&sample, &unit.lets);
                    for &j in members {
                        let (_, c, v) = jobs[j];
                        accs[j].record(evaluate_env(&env, c, v), &base, is_ineq[j]);
                    }
                }
            }
            accs
        })
        .reduce_with(|a, b| a.into_iter().zip(b).map(|(x, y)| x.merge(y)).collect())
        .unwrap_or_default();
    let finished: Vec<VariantResult> = jobs
        .par_iter()
        .zip(accs)
        .map(|(&(_, c, v), acc)| finish(unit, c, v, acc, set))
        .collect();
    let mut out: Vec<Vec<VariantResult>> = vec![Vec::new(); claims.len()];
    for ((ci, _, _), r) in jobs.iter().zip(finished) {
        out[*ci].push(r);
    }
    out
}

/// Local search (inequalities), minimisation and description of a failure.
fn finish(unit: &Unit, claim: &Claim, var: &Variant, acc: Acc, set: &Settings) -> VariantResult {
    let Acc {
        mut res,
        best,
        mut fail,
    } = acc;
    let mut rng = rng_for(set.seed, &format!("{}/{}", claim.id, var.name));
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
        res.holds = false;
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
    if res.evaluated == 0 {
        res.holds = false;
        res.counterexample = Some("no sample satisfied the assumptions".into());
    }
    res
}

/// Hill climbing from `start` to violate an inequality: each step moves one coordinate (a
/// value entry or one of its three derivatives) by a random amount, stays in the domain, and
/// is kept if it raises the score; the step shrinks when moves stop paying.
fn climb(
    unit: &Unit,
    claim: &Claim,
    var: &Variant,
    start: Sample,
    steps: usize,
    rng: &mut ChaCha8Rng,
    res: &mut VariantResult,
) -> Option<(usize, Sample)> {
    let mut cur = start;
    let mut cur_obj = match evaluate(unit, claim, var, &cur) {
        Eval::Scored(l) => objective(&l),
        Eval::Rejected => return None,
    };
    let mut step = 0.5;
    let mut misses = 0;
    for _ in 0..steps {
        let sym = &unit.symbols[rng.random_range(0..unit.symbols.len())];
        let order = if sym.varying {
            rng.random_range(0..4usize)
        } else {
            0
        };
        let dom = if order == 0 {
            sym.domain.clone()
        } else {
            rate_domain(sym)
        };
        let mut cand = cur.clone();
        let v = cand.get_mut(&sym.name).expect("sampled");
        let i = rng.random_range(0..v.v.len());
        // a third of the moves jump to a bound of an interval domain (extremes violate first)
        let bound = match &dom {
            crate::ast::Domain::Interval(a, b) => Some((*a, *b)),
            crate::ast::Domain::Box(lo, hi) => Some((lo[i % lo.len()], hi[i % hi.len()])),
            _ => None,
        };
        let x = match bound {
            Some((a, b)) if rng.random::<f64>() < 0.33 => {
                if rng.random::<bool>() {
                    a
                } else {
                    b
                }
            }
            _ => {
                get(&v.v[i], order) + step * domain_width(&dom) * (rng.random::<f64>() * 2.0 - 1.0)
            }
        };
        set(&mut v.v[i], order, x);
        symmetrise(sym, v);
        v.mag = v.v.iter().map(|j| crate::value::jabs(*j)).collect();
        let coords: Vec<f64> = v.v.iter().map(|j| get(j, order)).collect();
        if !contains(&dom, sym.rows, sym.cols, &coords) {
            continue;
        }
        if let Eval::Scored(links) = evaluate(unit, claim, var, &cand) {
            res.evaluated += 1;
            let obj = objective(&links);
            if let Some(k) = failing(&links) {
                return Some((k, cand));
            }
            if obj > cur_obj {
                cur = cand;
                cur_obj = obj;
                res.residual = res.residual.max(obj);
                misses = 0;
            } else {
                misses += 1;
                if misses % 25 == 0 {
                    step = (step * 0.7).max(1e-4);
                }
            }
        }
    }
    None
}

fn domain_width(d: &crate::ast::Domain) -> f64 {
    use crate::ast::Domain::*;
    match d {
        Interval(a, b) | Diag(a, b) | Spd(a, b) => (b - a).abs().max(1e-3),
        Box(lo, hi) => lo.iter().zip(hi).map(|(a, b)| b - a).fold(1e-3, f64::max),
        Ball(r) | Sym(r) => *r,
    }
}

fn symmetrise(sym: &crate::ast::Symbol, v: &mut Value) {
    use crate::ast::Domain::*;
    let n = sym.rows;
    match sym.domain {
        Spd(..) | Sym(..) if sym.rows == sym.cols => {
            for i in 0..n {
                for j in (i + 1)..n {
                    v.v[j * n + i] = v.v[i * n + j];
                }
            }
        }
        Diag(..) => {
            for i in 0..n {
                for j in 0..sym.cols {
                    if i != j {
                        v.v[i * sym.cols + j] = Jet::from_re(0.0);
                    }
                }
            }
        }
        _ => {}
    }
}

/// Greedy minimisation: first try to zero each coordinate (values, then rates), then to round
/// the rest to one or two significant digits, keeping every change after which the sample
/// still fails far beyond rounding and stays in its domain.
fn minimise(unit: &Unit, claim: &Claim, var: &Variant, mut s: Sample) -> Sample {
    let still_fails = |s: &Sample| matches!(evaluate(unit, claim, var, s), Eval::Scored(l) if failing(&l).is_some());
    let round = |x: f64, digits: i32| {
        if x == 0.0 {
            return 0.0;
        }
        let e = x.abs().log10().floor() as i32 - (digits - 1);
        let p = 10f64.powi(e);
        (x / p).round() * p
    };
    for pass in 0..3 {
        for sym in &unit.symbols {
            let n = sym.rows * sym.cols;
            for order in 0..4usize {
                if order > 0 && !sym.varying {
                    continue;
                }
                for i in 0..n {
                    let (r, c) = (i / sym.cols, i % sym.cols);
                    let structured = matches!(
                        sym.domain,
                        crate::ast::Domain::Spd(..) | crate::ast::Domain::Sym(..)
                    );
                    if structured && c < r {
                        continue;
                    }
                    let cur = get(&s[&sym.name].v[i], order);
                    if cur == 0.0 {
                        continue;
                    }
                    let cands = match pass {
                        0 => vec![0.0],
                        1 => vec![round(cur, 1), round(cur, 2)],
                        _ => vec![1.0f64.copysign(cur), 0.5f64.copysign(cur)],
                    };
                    for cand in cands {
                        if cand == cur {
                            break;
                        }
                        let mut t = s.clone();
                        let v = t.get_mut(&sym.name).unwrap();
                        set(&mut v.v[i], order, cand);
                        if structured {
                            set(&mut v.v[c * sym.cols + r], order, cand);
                        }
                        v.mag = v.v.iter().map(|j| crate::value::jabs(*j)).collect();
                        let dom = if order == 0 {
                            sym.domain.clone()
                        } else {
                            rate_domain(sym)
                        };
                        let coords: Vec<f64> = v.v.iter().map(|j| get(j, order)).collect();
                        if contains(&dom, sym.rows, sym.cols, &coords) && still_fails(&t) {
                            s = t;
                            break;
                        }
                    }
                }
            }
        }
    }
    s
}

fn get(j: &Jet, order: usize) -> f64 {
    match order {
        0 => j.re,
        1 => j.v1,
        2 => j.v2,
        _ => j.v3,
    }
}

fn set(j: &mut Jet, order: usize, x: f64) {
    match order {
        0 => j.re = x,
        1 => j.v1 = x,
        2 => j.v2 = x,
        _ => j.v3 = x,
    }
}

fn fmt_num(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" { "0".into() } else { s }
}

/// A counterexample as text: the symbols with a non-zero value, and their non-zero derivatives.
pub fn describe(unit: &Unit, s: &Sample, used: &[String]) -> String {
    let mut parts = Vec::new();
    for sym in unit.symbols.iter().filter(|s| used.contains(&s.name)) {
        let v = &s[&sym.name];
        let show = |order: usize| -> Option<String> {
            let xs: Vec<f64> = v.v.iter().map(|j| get(j, order)).collect();
            if xs.iter().all(|x| x.abs() < 5e-5) {
                return None;
            }
            let body: Vec<String> = xs.iter().map(|x| fmt_num(*x)).collect();
            Some(if xs.len() == 1 {
                body[0].clone()
            } else {
                format!("({})", body.join(", "))
            })
        };
        if let Some(x) = show(0) {
            parts.push(format!("{}={x}", sym.name));
        }
        if sym.varying {
            for (order, mark) in [(1, "'"), (2, "''"), (3, "'''")] {
                if let Some(x) = show(order) {
                    parts.push(format!("{}{mark}={x}", sym.name));
                }
            }
        }
    }
    if parts.is_empty() {
        "all symbols zero".into()
    } else {
        parts.join(" ")
    }
}
