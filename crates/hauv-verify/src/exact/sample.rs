//! Random points of the field for the declared symbols: independent uniform entries, except
//! the structure a domain imposes that is not an open condition (symmetry, a diagonal, an
//! entry fixed by a degenerate interval), and zero derivatives for symbols that do not vary.
//! A symbol's `k`-th derivative is drawn from its rates domain, as in the float sampler, and
//! stored as the normalised Taylor coefficient $x^{(k)}/k!$.

use super::FMat;
use super::field::{Fp, modulus};
use super::fjet::FJet;
use super::height::Height;
use super::series::{ORDER, Series};
use crate::ast::{Domain, Symbol};
use crate::sample::rate_domain;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;

/// A uniform element of this thread's field (rejection sampling on 61 bits: no bias; the
/// modulus is at least $2^{60}$, so at most two draws on average).
///
/// # Example
/// ```
/// let a = hauv_verify::exact::sample::uniform(&mut hauv_verify::sample::rng_for(1, "u"));
/// assert!(a.raw() < hauv_verify::exact::P);
/// ```
pub fn uniform(rng: &mut ChaCha8Rng) -> Fp {
    let p = modulus();
    loop {
        let x = rng.random::<u64>() >> 3;
        if x < p {
            return Fp::new(x);
        }
    }
}

/// One symbol at one point: each entry's normalised Taylor coefficients and circle parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Drawn {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Per entry, the series (coefficients and degree bound).
    pub series: Vec<Series>,
    /// Per entry, the circle parameter of its trigonometry (`None` for a value fixed to a
    /// nonzero constant, whose sine is not rational; 0 for a value fixed to 0).
    pub t: Vec<Option<Fp>>,
}

impl Drawn {
    /// The value the evaluator sees (trigonometry from the current series).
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
    /// use hauv_verify::{exact::sample::draw_point, sample::rng_for};
    /// let pt = draw_point(&mut rng_for(1, "v"), &unit.symbols);
    /// let v = pt["x"].value();
    /// assert_eq!((v.rows, v.cols, v.e.len()), (3, 1, 3));
    /// ```
    pub fn value(&self) -> FMat {
        FMat {
            rows: self.rows,
            cols: self.cols,
            e: self
                .series
                .iter()
                .zip(&self.t)
                .map(|(s, t)| FJet::from_series(*s, *t))
                .collect(),
        }
    }
}

/// A point: every symbol drawn.
pub type FSample = HashMap<String, Drawn>;

/// Which entries of a `rows × cols` matrix in `d` are free, fixed (to a constant), or copies
/// (of the mirrored entry): the structure the field keeps.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Slot {
    Free,
    Fixed(f64),
    Mirror(usize),
}

fn slots(d: &Domain, rows: usize, cols: usize) -> Vec<Slot> {
    let n = rows * cols;
    let fixed_if = |a: f64, b: f64| if a == b { Slot::Fixed(a) } else { Slot::Free };
    match d {
        Domain::Interval(a, b) => vec![fixed_if(*a, *b); n],
        Domain::Box(lo, hi) => (0..n)
            .map(|i| fixed_if(lo[i % lo.len()], hi[i % hi.len()]))
            .collect(),
        Domain::Ball(r) => vec![
            if *r == 0.0 {
                Slot::Fixed(0.0)
            } else {
                Slot::Free
            };
            n
        ],
        // spd(a, a): every eigenvalue a, so the matrix is a·I (what the float sampler's
        // Q·aI·Qᵀ is, up to rounding), not a free symmetric matrix
        Domain::Spd(a, b) if a == b => (0..n)
            .map(|i| Slot::Fixed(if i / cols == i % cols { *a } else { 0.0 }))
            .collect(),
        Domain::Spd(..) | Domain::Sym(..) => (0..n)
            .map(|i| {
                let (r, c) = (i / cols, i % cols);
                if r > c {
                    Slot::Mirror(c * cols + r)
                } else {
                    Slot::Free
                }
            })
            .collect(),
        Domain::Diag(a, b) => (0..n)
            .map(|i| {
                if i / cols == i % cols {
                    fixed_if(*a, *b)
                } else {
                    Slot::Fixed(0.0)
                }
            })
            .collect(),
    }
}

/// One drawn entry: its value, its circle parameter, and for a fixed entry the height of the
/// number it is fixed to (`None`: a sampled variable).
type Entry = (Fp, Option<Fp>, Option<Height>);

/// Entries drawn from a domain, with their circle parameters; a fixed entry at the number
/// written (`exact`: the exact values of the bounds whose double is another number).
fn draw_entries(
    rng: &mut ChaCha8Rng,
    d: &Domain,
    rows: usize,
    cols: usize,
    exact: &[(u64, crate::ast::Expr)],
) -> Vec<Entry> {
    let s = slots(d, rows, cols);
    let mut out: Vec<Entry> = Vec::with_capacity(s.len());
    for slot in s {
        let e = match slot {
            Slot::Free => (uniform(rng), Some(uniform(rng)), None),
            Slot::Fixed(x) => {
                let (v, h) = exact
                    .iter()
                    .find(|(bits, _)| *bits == x.to_bits())
                    .and_then(|(_, e)| super::fold(e))
                    .or(Fp::from_f64(x).map(|v| (v, Height::of_f64(x))))
                    .unwrap_or((Fp::ZERO, Height::UNKNOWN));
                (v, (x == 0.0).then_some(Fp::ZERO), Some(h))
            }
            Slot::Mirror(j) => out[j],
        };
        out.push(e);
    }
    out
}

/// Draws every symbol at one point.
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
/// let pt = hauv_verify::exact::sample::draw_point(&mut hauv_verify::sample::rng_for(1, "p"), &unit.symbols);
/// assert_eq!(pt.len(), 2);
/// ```
pub fn draw_point(rng: &mut ChaCha8Rng, symbols: &[Symbol]) -> FSample {
    let mut out = HashMap::with_capacity(symbols.len());
    for s in symbols {
        let x = draw_entries(rng, &s.domain, s.rows, s.cols, &s.exact_bounds);
        let mut coeffs = vec![[Fp::ZERO; ORDER]; x.len()];
        let mut heights = vec![[Height::ZERO; ORDER]; x.len()];
        for ((c, h), v) in coeffs.iter_mut().zip(heights.iter_mut()).zip(&x) {
            c[0] = v.0;
            h[0] = v.2.unwrap_or(Height::ZERO);
        }
        if s.varying {
            // the rates domain bounds the k-th derivative x⁽ᵏ⁾ itself, as in the float
            // sampler; the series holds x⁽ᵏ⁾/k! (a fixed rate c is ẋ = ẍ = x⃛ = c in both
            // modes; a free entry stays uniform, scaled by a unit)
            let rd = rate_domain(s);
            let mut factorial = Fp::ONE;
            for k in 1..ORDER {
                factorial = factorial * Fp::new(k as u64);
                let inv = factorial.inv().expect("k! ≠ 0 for k < p");
                // a fixed rate c is the fraction c/k!; a free one stays a variable
                let kf = Height::integer((1..=k as u128).product());
                for ((c, h), v) in coeffs.iter_mut().zip(heights.iter_mut()).zip(draw_entries(
                    rng,
                    &rd,
                    s.rows,
                    s.cols,
                    &s.exact_bounds,
                )) {
                    c[k] = v.0 * inv;
                    h[k] = v.2.map_or(Height::ZERO, |h| h.quotient(kf));
                }
            }
        }
        let t = x.iter().map(|v| v.1).collect();
        out.insert(
            s.name.clone(),
            Drawn {
                rows: s.rows,
                cols: s.cols,
                series: coeffs
                    .into_iter()
                    .zip(heights)
                    .map(|(c, h)| Series::sampled_with(c, h))
                    .collect(),
                t,
            },
        );
    }
    out
}
