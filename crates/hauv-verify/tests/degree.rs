//! The degree bounds behind every Schwartz–Zippel certificate, against true degrees computed
//! another way. Random expression trees over series (sums, differences, products, quotients,
//! time derivatives, the circle's cosine and sine) are evaluated along a random line of the
//! sampled variables, x = α + s·β; the value at t₀ is then a rational function of s whose
//! numerator degree cannot exceed the total degree the checker claims. The test finds, by
//! linear algebra in GF(p), whether some N/D with deg N ≤ num and deg D ≤ den matches the
//! values at num + den + 8 points — it must, if the bound is a bound — and checks that the
//! same search with num − 1 fails where the bound is attained (so the check has power).

use hauv_verify::exact::series::{ORDER, Series};
use hauv_verify::exact::{Fp, P};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// An expression tree over `V` sampled variables (each a series with random affine
/// coefficients in s), with the circle parameter of variable `i` for trigonometry.
#[derive(Debug, Clone)]
enum Tree {
    Var(usize),
    Const(u64),
    Add(Box<Tree>, Box<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Box<Tree>, Box<Tree>),
    Div(Box<Tree>, Box<Tree>),
    Ddt(Box<Tree>),
    Cos(usize),
    Sin(usize),
}

const V: usize = 2;

/// A random tree of the given depth; `dynamic` admits time derivatives and trigonometry.
fn random_tree(rng: &mut ChaCha8Rng, depth: usize, dynamic: bool) -> Tree {
    if depth == 0 || rng.random_range(0..4) == 0 {
        return match rng.random_range(0..5) {
            0 => Tree::Const(rng.random_range(1..100)),
            1 if dynamic => Tree::Cos(rng.random_range(0..V)),
            2 if dynamic => Tree::Sin(rng.random_range(0..V)),
            _ => Tree::Var(rng.random_range(0..V)),
        };
    }
    let pick = rng.random_range(0..6);
    let mut sub = || Box::new(random_tree(rng, depth - 1, dynamic));
    match pick {
        0 => Tree::Add(sub(), sub()),
        1 => Tree::Sub(sub(), sub()),
        5 if dynamic => Tree::Ddt(sub()),
        4 | 5 => Tree::Div(sub(), sub()),
        _ => Tree::Mul(sub(), sub()),
    }
}

/// The line: per variable, its four coefficients and its circle parameter, each α + s·β.
struct Line {
    alpha: Vec<[Fp; ORDER + 1]>,
    beta: Vec<[Fp; ORDER + 1]>,
    /// false: every variable is constant in time (its derivative coefficients are zero)
    varying: bool,
}

fn uniform(rng: &mut ChaCha8Rng) -> Fp {
    Fp::new(rng.random::<u64>() % P)
}

impl Line {
    fn random(rng: &mut ChaCha8Rng, varying: bool) -> Line {
        let mut draw = || std::array::from_fn(|_| uniform(rng));
        Line {
            alpha: (0..V).map(|_| draw()).collect(),
            beta: (0..V).map(|_| draw()).collect(),
            varying,
        }
    }
    fn at(&self, i: usize, k: usize, s: Fp) -> Fp {
        if !self.varying && (1..ORDER).contains(&k) {
            return Fp::ZERO;
        }
        self.alpha[i][k] + s * self.beta[i][k]
    }
}

/// The tree's series at the point s of the line (None where a divisor vanishes).
fn eval(t: &Tree, line: &Line, s: Fp) -> Option<Series> {
    let var = |i: usize| Series::sampled(std::array::from_fn(|k| line.at(i, k, s)));
    Some(match t {
        Tree::Var(i) => var(*i),
        Tree::Const(c) => Series::constant(Fp::new(*c)),
        Tree::Add(a, b) => eval(a, line, s)?.add(&eval(b, line, s)?),
        Tree::Sub(a, b) => eval(a, line, s)?.sub(&eval(b, line, s)?),
        Tree::Mul(a, b) => eval(a, line, s)?.mul(&eval(b, line, s)?),
        Tree::Div(a, b) => eval(a, line, s)?.div(&eval(b, line, s)?)?,
        Tree::Ddt(a) => eval(a, line, s)?.ddt(),
        // the reference prime is 3 mod 4: 1 + t² never vanishes
        Tree::Cos(i) => var(*i).trig(line.at(*i, ORDER, s))?.0,
        Tree::Sin(i) => var(*i).trig(line.at(*i, ORDER, s))?.1,
    })
}

/// Is there N/D, deg N ≤ n, deg D ≤ d, D ≠ 0, with N(sᵢ) = yᵢ D(sᵢ) at every point? A
/// homogeneous linear system in the n + d + 2 coefficients, solved by elimination in GF(p):
/// a solution exists iff its rank is below the number of unknowns (and then D ≠ 0 unless
/// every y is 0 — a zero function has N = 0, D = 1).
fn fits(points: &[(Fp, Fp)], n: u64, d: u64) -> bool {
    let (n, d) = (n as usize, d as usize);
    let cols = n + 1 + d + 1;
    let mut rows: Vec<Vec<Fp>> = points
        .iter()
        .map(|&(s, y)| {
            let mut r = Vec::with_capacity(cols);
            let mut p = Fp::ONE;
            for _ in 0..=n {
                r.push(p);
                p = p * s;
            }
            let mut p = Fp::ONE;
            for _ in 0..=d {
                r.push(-(y * p));
                p = p * s;
            }
            r
        })
        .collect();
    let mut rank = 0;
    for c in 0..cols {
        let Some(piv) = (rank..rows.len()).find(|&r| !rows[r][c].is_zero()) else {
            continue;
        };
        rows.swap(rank, piv);
        let inv = rows[rank][c].inv().unwrap();
        for x in rows[rank].iter_mut() {
            *x = *x * inv;
        }
        for r in 0..rows.len() {
            if r != rank && !rows[r][c].is_zero() {
                let f = rows[r][c];
                let pivot_row = rows[rank].clone();
                for (x, y) in rows[r].iter_mut().zip(pivot_row) {
                    *x = *x - f * y;
                }
            }
        }
        rank += 1;
    }
    rank < cols
}

/// Points (s, value at t₀) along a line, with the tree's degree bounds (numerator, denominator).
type Fitted = (Vec<(Fp, Fp)>, u64, u64);

/// The values at t₀ along a line, with the tree's degree bounds (the same at every point).
fn sample_line(t: &Tree, line: &Line, need: usize, rng: &mut ChaCha8Rng) -> Option<Fitted> {
    let mut pts = Vec::new();
    let mut bounds = None;
    let mut tries = 0;
    while pts.len() < need && tries < 4 * need {
        tries += 1;
        let s = uniform(rng);
        let Some(v) = eval(t, line, s) else { continue };
        let y = v.value()?; // too many ddt: no value
        bounds = Some((v.num, v.den));
        pts.push((s, y));
    }
    let (n, d) = bounds?;
    (pts.len() == need).then_some((pts, n, d))
}

/// Checks `trees` random trees along random lines: returns (checked, non-constant,
/// attained), where attained counts the trees whose numerator bound is the least degree
/// that fits.
fn check_trees(seed: u64, trees: usize, dynamic: bool) -> (usize, usize, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut checked, mut nonconstant, mut attained) = (0, 0, 0);
    for _ in 0..trees {
        let tree = random_tree(&mut rng, 4, dynamic);
        let line = Line::random(&mut rng, dynamic);
        // a quick look at the bound first: keep the systems small
        let Some(probe) = eval(&tree, &line, Fp::new(12345)) else {
            continue;
        };
        if probe.value().is_none() || probe.num + probe.den > 60 {
            continue;
        }
        let need = (probe.num + probe.den) as usize + 8;
        let Some((pts, n, d)) = sample_line(&tree, &line, need, &mut rng) else {
            continue;
        };
        assert!(
            fits(&pts, n, d),
            "bound ({n}, {d}) understated for {tree:?}"
        );
        checked += 1;
        if n > 0 {
            nonconstant += 1;
            if !fits(&pts, n - 1, d) {
                attained += 1;
            }
        }
    }
    (checked, nonconstant, attained)
}

#[test]
fn degree_bounds_hold_on_random_expression_trees() {
    // with time derivatives and angles: the bound counts τ as a variable (a sampled entry
    // has degree 4), so along a line of the field variables it holds but is rarely attained
    let (checked, nonconstant, attained) = check_trees(26, 300, true);
    eprintln!(
        "dynamic: {checked} trees checked ({nonconstant} non-constant), numerator bound attained on {attained}"
    );
    assert!(checked >= 100, "only {checked} trees checked");
}

#[test]
fn degree_bounds_are_attained_on_rational_trees() {
    // variables constant in time, no derivatives or angles: sums, products and quotients of
    // generic rational functions reach their bounds, so an understated rule would show
    let (checked, nonconstant, attained) = check_trees(31, 300, false);
    eprintln!(
        "static: {checked} trees checked ({nonconstant} non-constant), numerator bound attained on {attained}"
    );
    assert!(checked >= 100, "only {checked} trees checked");
    // the rest have cancellations (x − x, x/x) or common factors the rules cannot see; a
    // third attained is far above what a rule understated by one would leave undetected
    assert!(
        attained * 3 >= nonconstant,
        "the bound is attained on only {attained} of {nonconstant} trees: the check has no power"
    );
}

#[test]
fn the_circle_parametrisation_has_degree_two_in_t() {
    // cos and sin of a sampled angle are (1 − t²)/(1 + t²) and 2t/(1 + t²) in the circle
    // parameter t, which the series must not understate
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let line = Line::random(&mut rng, true);
    // along a line of the field variables the circle parameter is affine in s, so cos needs
    // exactly (2, 2) and sin exactly (1, 2): a bound below either is caught by the fit
    for (t, (n_true, d_true)) in [(Tree::Cos(0), (2, 2)), (Tree::Sin(1), (1, 2))] {
        let (pts, n, d) = sample_line(&t, &line, 20, &mut rng).unwrap();
        assert!(fits(&pts, n, d), "{t:?}: bound ({n}, {d}) understated");
        assert!(n >= n_true && d >= d_true, "{t:?}: ({n}, {d})");
        assert!(fits(&pts, n_true, d_true), "{t:?}");
        assert!(
            !fits(&pts, n_true - 1, d_true),
            "{t:?}: a lower numerator fits"
        );
        assert!(
            !fits(&pts, n_true, d_true - 1),
            "{t:?}: a lower denominator fits"
        );
    }
    // an understated bound is caught: x·x has numerator degree 2 along the line, not 1
    let sq = Tree::Mul(Box::new(Tree::Var(0)), Box::new(Tree::Var(0)));
    let (pts, n, d) = sample_line(&sq, &line, 12, &mut rng).unwrap();
    assert!(fits(&pts, n, d) && !fits(&pts, 1, 0));
}
