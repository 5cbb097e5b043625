//! Random samples of the declared symbols: a value in the symbol's domain and random first,
//! second and third time derivatives (a random smooth trajectory through that value).

use crate::ast::{Domain, Symbol};
use crate::value::{Jet, Value};
use nalgebra::DMatrix;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;

/// One point of the sampling: every symbol's jets.
pub type Sample = HashMap<String, Value>;

fn uniform(rng: &mut ChaCha8Rng, a: f64, b: f64) -> f64 {
    if a == b { a } else { rng.random_range(a..=b) }
}

fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    // Box–Muller; u1 in (0, 1]
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

fn random_orthogonal(rng: &mut ChaCha8Rng, n: usize) -> DMatrix<f64> {
    let g = DMatrix::from_fn(n, n, |_, _| gaussian(rng));
    g.qr().q()
}

/// Draws a matrix (row-major entries) from a domain.
///
/// # Example
/// ```
/// use hauv_verify::{ast::Domain, sample::{draw, rng_for}};
/// let x = draw(&mut rng_for(1, "d"), &Domain::Ball(2.0), 3, 1);
/// assert!(x.iter().map(|v| v * v).sum::<f64>() <= 4.0);
/// ```
pub fn draw(rng: &mut ChaCha8Rng, d: &Domain, rows: usize, cols: usize) -> Vec<f64> {
    let n = rows * cols;
    match d {
        Domain::Interval(a, b) => (0..n).map(|_| uniform(rng, *a, *b)).collect(),
        Domain::Box(lo, hi) => (0..n)
            .map(|i| uniform(rng, lo[i % lo.len()], hi[i % hi.len()]))
            .collect(),
        Domain::Ball(r) => {
            let g: Vec<f64> = (0..n).map(|_| gaussian(rng)).collect();
            let norm = g.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-300);
            let rad = r * rng.random::<f64>().powf(1.0 / n as f64);
            g.iter().map(|x| x / norm * rad).collect()
        }
        // every eigenvalue a: exactly a·I (Q·aI·Qᵀ would add rounding noise off the diagonal,
        // which a relative residual against an exact zero reads as a failure)
        Domain::Spd(a, b) if a == b => (0..n)
            .map(|i| if i / cols == i % cols { *a } else { 0.0 })
            .collect(),
        Domain::Spd(a, b) => {
            let q = random_orthogonal(rng, rows);
            let lam = DMatrix::from_diagonal(&nalgebra::DVector::from_fn(rows, |_, _| {
                uniform(rng, *a, *b)
            }));
            let m = &q * lam * q.transpose();
            let m = (&m + m.transpose()) * 0.5;
            (0..rows)
                .flat_map(|r| (0..cols).map(move |c| (r, c)))
                .map(|(r, c)| m[(r, c)])
                .collect()
        }
        Domain::Sym(r) => {
            let mut m = vec![0.0; n];
            for i in 0..rows {
                for j in i..cols {
                    let x = uniform(rng, -r, *r);
                    m[i * cols + j] = x;
                    m[j * cols + i] = x;
                }
            }
            m
        }
        Domain::Diag(a, b) => {
            let mut m = vec![0.0; n];
            for i in 0..rows.min(cols) {
                m[i * cols + i] = uniform(rng, *a, *b);
            }
            m
        }
    }
}

/// The domain of a symbol's derivatives: the declared `rates`, or one like the values'
/// centred on zero (symmetric stays symmetric, diagonal stays diagonal).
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
/// use hauv_verify::{ast::Domain, sample::rate_domain};
/// let x = unit.symbols.iter().find(|s| s.name == "x").unwrap();
/// assert_eq!(rate_domain(x), Domain::Ball(2.0)); // like the values, centred on zero
/// ```
pub fn rate_domain(s: &Symbol) -> Domain {
    if let Some(r) = &s.rates {
        return r.clone();
    }
    let half = |a: f64, b: f64| {
        if a == b {
            a.abs().max(1.0)
        } else {
            (b - a) / 2.0
        }
    };
    match &s.domain {
        Domain::Interval(a, b) => Domain::Interval(-half(*a, *b), half(*a, *b)),
        Domain::Box(lo, hi) => {
            let w: Vec<f64> = lo.iter().zip(hi).map(|(a, b)| half(*a, *b)).collect();
            Domain::Box(w.iter().map(|x| -x).collect(), w)
        }
        Domain::Ball(r) => Domain::Ball(*r),
        Domain::Spd(_, b) => Domain::Sym(*b),
        Domain::Sym(r) => Domain::Sym(*r),
        Domain::Diag(a, b) => Domain::Diag(-half(*a, *b), half(*a, *b)),
    }
}

/// Draws every symbol: value, and for varying symbols three random derivatives.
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
/// let s = hauv_verify::sample::draw_sample(&mut hauv_verify::sample::rng_for(1, "s"), &unit.symbols);
/// assert_eq!(s.len(), 2);
/// ```
pub fn draw_sample(rng: &mut ChaCha8Rng, symbols: &[Symbol]) -> Sample {
    let mut out = HashMap::with_capacity(symbols.len());
    for s in symbols {
        let x = draw(rng, &s.domain, s.rows, s.cols);
        let (d1, d2, d3) = if s.varying {
            let rd = rate_domain(s);
            (
                draw(rng, &rd, s.rows, s.cols),
                draw(rng, &rd, s.rows, s.cols),
                draw(rng, &rd, s.rows, s.cols),
            )
        } else {
            let z = vec![0.0; x.len()];
            (z.clone(), z.clone(), z)
        };
        let jets = (0..x.len())
            .map(|i| Jet::new(x[i], d1[i], d2[i], d3[i]))
            .collect();
        out.insert(s.name.clone(), Value::from_jets(s.rows, s.cols, jets));
    }
    out
}

/// Is a row-major matrix inside the domain (up to rounding)?
///
/// # Example
/// ```
/// use hauv_verify::{ast::Domain, sample::contains};
/// assert!(contains(&Domain::Interval(0.0, 1.0), 1, 2, &[0.0, 1.0]));
/// assert!(!contains(&Domain::Interval(0.0, 1.0), 1, 1, &[1.5]));
/// ```
pub fn contains(d: &Domain, rows: usize, cols: usize, x: &[f64]) -> bool {
    let tol = 1e-12;
    let symmetric = || {
        (0..rows).all(|i| {
            (0..cols).all(|j| {
                (x[i * cols + j] - x[j * cols + i]).abs() <= tol * (1.0 + x[i * cols + j].abs())
            })
        })
    };
    match d {
        Domain::Interval(a, b) => x.iter().all(|v| *v >= a - tol && *v <= b + tol),
        Domain::Box(lo, hi) => x
            .iter()
            .enumerate()
            .all(|(i, v)| *v >= lo[i % lo.len()] - tol && *v <= hi[i % hi.len()] + tol),
        Domain::Ball(r) => x.iter().map(|v| v * v).sum::<f64>().sqrt() <= r * (1.0 + tol),
        Domain::Sym(r) => symmetric() && x.iter().all(|v| v.abs() <= r + tol),
        Domain::Diag(a, b) => (0..rows).all(|i| {
            (0..cols).all(|j| {
                let v = x[i * cols + j];
                if i == j {
                    v >= a - tol && v <= b + tol
                } else {
                    v == 0.0
                }
            })
        }),
        Domain::Spd(a, b) => {
            if !symmetric() {
                return false;
            }
            let e = DMatrix::from_row_slice(rows, cols, x).symmetric_eigenvalues();
            e.min() >= a * (1.0 - tol) && e.max() <= b * (1.0 + tol)
        }
    }
}

/// The seed of one claim's generator: the campaign seed mixed with the claim's ID (FNV-1a),
/// so results do not depend on the order or the thread that checks a claim.
///
/// # Example
/// ```
/// use hauv_verify::sample::claim_seed;
/// assert_eq!(claim_seed(1, "eq2"), claim_seed(1, "eq2")); // by ID, not by order or thread
/// assert_ne!(claim_seed(1, "eq2"), claim_seed(1, "eq3"));
/// ```
pub fn claim_seed(seed: u64, id: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325 ^ seed.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    for b in id.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// A generator for a claim.
///
/// # Example
/// ```
/// use rand::RngExt;
/// let (mut a, mut b) = (hauv_verify::sample::rng_for(7, "c"), hauv_verify::sample::rng_for(7, "c"));
/// assert_eq!(a.random::<u64>(), b.random::<u64>());
/// ```
pub fn rng_for(seed: u64, id: &str) -> ChaCha8Rng {
    use rand::SeedableRng;
    ChaCha8Rng::seed_from_u64(claim_seed(seed, id))
}
