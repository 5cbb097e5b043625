//! Searching for violations (hill climbing for inequalities) and minimising counterexamples.

use crate::ast::{Claim, Variant};
use crate::check::{Eval, FloatResult, evaluate, failing, objective};
use crate::program::Unit;
use crate::sample::{Sample, contains, rate_domain};
use crate::value::{Jet, Value};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Hill climbing from `start` to violate an inequality: each step moves one coordinate (a
/// value entry or one of its three derivatives) by a random amount, stays in the domain, and
/// is kept if it raises the score; the step shrinks when moves stop paying.
pub(crate) fn climb(
    unit: &Unit,
    claim: &Claim,
    var: &Variant,
    start: Sample,
    steps: usize,
    rng: &mut ChaCha8Rng,
    res: &mut FloatResult,
) -> Option<(usize, Sample)> {
    let mut cur = start;
    let mut cur_obj = match evaluate(unit, claim, var, &cur) {
        Eval::Scored(l) => objective(&l),
        Eval::Rejected(_) | Eval::Excluded => return None,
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
pub(crate) fn minimise(unit: &Unit, claim: &Claim, var: &Variant, mut s: Sample) -> Sample {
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
