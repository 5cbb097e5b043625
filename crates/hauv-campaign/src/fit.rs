//! The best fuzzy approximation error of a run: $\omega_i^* = \min_\beta \max_t
//! |Q(z_{2i}(t))^T\beta - d_i(t)|$, a Chebyshev fit solved exactly as a linear program
//! (clarabel), with the least-squares fit (faer) as a cross-check and an upper bound.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};

/// A fit of one DOF.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The minimax error $\omega^*$.
    pub omega: f64,
    /// The minimising consequents $\beta^*$.
    pub beta: Vec<f64>,
}

/// Rows of $Q$ (one per sample, `l` memberships each) and the targets $d$.
pub struct Samples<'a> {
    /// $Q(z_{2i}(t_k))$, row-major `n × l`.
    pub q: &'a [f64],
    /// $d_i(t_k)$.
    pub d: &'a [f64],
    /// Rules $L$.
    pub l: usize,
}

impl Samples<'_> {
    fn n(&self) -> usize {
        self.d.len()
    }
    /// $\max_k |Q_k^T\beta - d_k|$.
    ///
    /// # Example
    /// ```
    /// use hauv_campaign::fit::Samples;
    /// let s = Samples { q: &[1.0, 0.0, 0.5, 0.5], d: &[1.0, 2.0], l: 2 };
    /// assert_eq!(s.max_error(&[1.0, 1.0]), 1.0); // |1 − 1|, |1 − 2|
    /// ```
    pub fn max_error(&self, beta: &[f64]) -> f64 {
        assert_eq!(beta.len(), self.l, "β has one consequent per rule");
        self.q
            .chunks_exact(self.l)
            .zip(self.d)
            .map(|(row, d)| {
                let qb: f64 = row.iter().zip(beta).map(|(q, b)| q * b).sum();
                (qb - d).abs()
            })
            .fold(0.0, f64::max)
    }
}

/// A rule whose membership never reaches this on the samples does not fire on the run: its
/// consequent would need to exceed 10⁶·max|d| to change $\mathcal F$ by max|d|, so fitting it
/// is numerically meaningless (least squares puts 10⁴⁹ there) and both fits keep it at 0.
pub const MIN_FIRING: f64 = 1e-6;

/// The rules that fire on the samples, and the samples restricted to them (empty when every
/// rule fires: the samples are then used as they are).
fn firing(s: &Samples) -> (Vec<usize>, Vec<f64>) {
    let n = s.n();
    let cols: Vec<usize> = (0..s.l)
        .filter(|j| (0..n).any(|k| s.q[k * s.l + j] >= MIN_FIRING))
        .collect();
    if cols.len() == s.l {
        return (cols, Vec::new());
    }
    let q =
        s.q.chunks_exact(s.l)
            .flat_map(|row| cols.iter().map(move |j| row[*j]))
            .collect();
    (cols, q)
}

/// Runs `fit` on the firing rules only; the function returned puts consequents back (0 elsewhere).
fn on_firing<R>(s: &Samples, fit: impl Fn(&Samples) -> R) -> (R, impl Fn(Fit) -> Fit) {
    let (cols, q) = firing(s);
    let all = cols.len() == s.l;
    let r = if all {
        fit(s)
    } else {
        fit(&Samples {
            q: &q,
            d: s.d,
            l: cols.len(),
        })
    };
    let put_back = move |sub: Fit| {
        if all {
            return sub;
        }
        let mut beta = vec![0.0; s.l];
        for (c, b) in cols.iter().zip(sub.beta) {
            beta[*c] = b;
        }
        Fit {
            omega: s.max_error(&beta),
            beta,
        }
    };
    (r, put_back)
}

/// [`on_firing`] for one fit.
fn one_on_firing(
    s: &Samples,
    fit: impl Fn(&Samples) -> Result<Fit, FitError>,
) -> Result<Fit, FitError> {
    let (r, put_back) = on_firing(s, fit);
    r.map(put_back)
}

/// Why a fit failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// No samples.
    #[error("no samples to fit")]
    Empty,
    /// clarabel did not solve the LP.
    #[error("the Chebyshev LP was not solved: {0:?}")]
    Solver(String),
}

/// The Chebyshev (minimax) fit over the firing rules ([`MIN_FIRING`]), exactly, by constraint
/// generation: the LP on a subset of the
/// samples (the least-squares fit's 64 worst residuals and an even spread of 64),
/// then the samples the subset's solution violates added, until it violates none. The
/// subset's optimum never exceeds the full one, so a subset solution that satisfies every
/// sample is the full LP's optimum ([`chebyshev_lp`] solves that LP at once).
///
/// # Example
/// ```
/// use hauv_campaign::fit::Samples;
/// // two rules, targets exactly representable by β = (2, −1)
/// let q = [1.0, 0.0, 0.0, 1.0, 0.5, 0.5];
/// let d = [2.0, -1.0, 0.5];
/// let s = Samples { q: &q, d: &d, l: 2 };
/// let f = hauv_campaign::fit::chebyshev(&s).unwrap();
/// assert!(f.omega < 1e-7 && (f.beta[0] - 2.0).abs() < 1e-6);
/// ```
pub fn chebyshev(s: &Samples) -> Result<Fit, FitError> {
    one_on_firing(s, chebyshev_firing)
}

/// [`chebyshev`] and [`least_squares`] of the same samples, each bit for bit what its own
/// function returns, from one SVD of $Q$ (each function computes it): what a campaign run's
/// analysis needs for every DOF.
///
/// # Example
/// ```
/// use hauv_campaign::fit::{Samples, chebyshev, chebyshev_and_least_squares, least_squares};
/// let q = [1.0, 0.0, 0.0, 1.0, 0.5, 0.5, 0.2, 0.8];
/// let d = [2.0, -1.0, 0.4, 0.1];
/// let s = Samples { q: &q, d: &d, l: 2 };
/// let (cheb, ls) = chebyshev_and_least_squares(&s);
/// assert_eq!((cheb, ls), (chebyshev(&s), least_squares(&s)));
/// ```
pub fn chebyshev_and_least_squares(s: &Samples) -> (Result<Fit, FitError>, Result<Fit, FitError>) {
    let ((cheb, ls), put_back) = on_firing(s, |s| match Basis::of(s) {
        Ok(basis) => (chebyshev_of(&basis, s), least_squares_of(&basis, s)),
        Err(e) => (Err(e.clone()), Err(e)),
    });
    (cheb.map(&put_back), ls.map(&put_back))
}

/// What constraint generation did: LPs solved and the rows of the last one.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rounds {
    lps: usize,
    rows: usize,
}

/// Most samples solved as one LP at once; above it, constraint generation.
const DIRECT_LP: usize = 256;

/// Most constraint-generation rounds before the full LP is solved instead.
const MAX_ROUNDS: usize = 100;

/// [`chebyshev_firing`] with its [`Rounds`], on samples whose columns are orthonormal (the
/// basis $U$ that [`chebyshev_of`] passes), as the fit of what the start
/// $\gamma_0 = U^Td$ — the least-squares fit when $U^TU = I$ — leaves: $\gamma = \gamma_0 +
/// \sqrt n\,\bar\omega\,\delta$ with $\delta$ the Chebyshev fit of $(\sqrt n\,U,\;(d -
/// U\gamma_0)/\bar\omega)$, $\bar\omega = \max|d - U\gamma_0| \ge \omega^*$.
///
/// Why: clarabel stops at a duality gap of 10⁻⁸ absolute or relative to max(1, |w|), and at
/// residuals relative to max(1, ‖x‖ + …). On $U$ itself (entries ~ $1/\sqrt n$, γ ~ $\sqrt
/// n\,|d|$) and $d$ (a roll ω* of 3·10⁻⁵ against |d| ~ 0.05) both are loose: on a fit whose
/// optimum is 10⁻⁷ against |d| ~ 1 the attained error came out 9·10⁻⁵ of itself above it
/// (`a_small_optimum_is_found_relative_to_itself`). Centred and scaled, the LP's entries, its
/// data and its solution are of order 1, and the gap is 10⁻⁸ of ω̄. The optimum is the same
/// LP's.
fn generate(s: &Samples) -> Result<(Fit, Rounds), FitError> {
    let (n, l) = (s.n(), s.l);
    if n == 0 {
        return Err(FitError::Empty);
    }
    let gamma0 = project(s.q, s.d, l);
    let left: Vec<f64> =
        s.q.chunks_exact(l)
            .zip(s.d)
            .map(|(row, d)| d - row.iter().zip(&gamma0).map(|(q, g)| q * g).sum::<f64>())
            .collect();
    let wbar = left.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    if !wbar.is_finite() {
        return Err(FitError::Solver("Chebyshev fit: data not finite".into()));
    }
    if wbar == 0.0 {
        // the start fits every sample exactly: no LP can do better
        let rounds = Rounds { lps: 0, rows: 0 };
        return Ok((
            Fit {
                omega: s.max_error(&gamma0),
                beta: gamma0,
            },
            rounds,
        ));
    }
    let c = (n as f64).sqrt();
    let q: Vec<f64> = s.q.iter().map(|x| x * c).collect();
    let d: Vec<f64> = left.iter().map(|e| e / wbar).collect();
    let (delta, rounds) = generate_scaled(&Samples { q: &q, d: &d, l })?;
    let beta: Vec<f64> = gamma0
        .iter()
        .zip(&delta.beta)
        .map(|(g, e)| g + c * wbar * e)
        .collect();
    Ok((
        Fit {
            omega: s.max_error(&beta),
            beta,
        },
        rounds,
    ))
}

/// $U^Td$ for $U$ row-major `n × l`: one pass over the rows, each sum in the order of the rows
/// (what `(0..n).map(|k| u[k·l + j]·d[k]).sum()` gives for every j).
fn project(u: &[f64], d: &[f64], l: usize) -> Vec<f64> {
    // -0.0: the start of `Iterator::sum` on floats (the sum of no terms, or of -0.0s, is -0.0)
    let mut acc = vec![-0.0; l];
    for (row, dk) in u.chunks_exact(l).zip(d) {
        for (a, q) in acc.iter_mut().zip(row) {
            *a += q * dk;
        }
    }
    acc
}

/// Samples in the first subset of constraint generation: an even spread of this many and as
/// many of the largest |d|.
const START: usize = 64;

/// Violated samples that join each later subset: the worst this many. The worst violators come
/// in runs of neighbouring, nearly equal samples, so a round adds fewer distinct constraints
/// than samples; on the six fits of run 0 of seed 1 (10⁵ samples each) 64 took 28 LPs and 32
/// took 35, and the fits 8 % fewer instructions. No sample leaves a subset: dropping those an
/// LP leaves slack cut another 10 %, but the solver's optimum then moved along a flat optimal
/// face and re-violated dropped samples, and 3 of 234 fits of 40 runs cycled to the round limit.
const ADD: usize = 64;

/// A sample's error and index, ordered from the least to the worst: a larger error, and among
/// equal errors the lower index ([`f64::total_cmp`]: a total order).
#[derive(Debug, Clone, Copy)]
struct Worse(f64, usize);

impl Ord for Worse {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Worse {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl PartialEq for Worse {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other).is_eq()
    }
}

impl Eq for Worse {}

/// The indices of the `take` largest errors `r` above `above` (ties: the lower index), in no
/// order: one pass keeping the worst so far in a heap whose top is the least of them, so that
/// a sample costs one comparison once the heap is full (the early rounds of constraint
/// generation have most of the 10⁵ samples above their optimum, which a list of them, then
/// selected from, would first collect).
fn worst_samples(r: &[f64], above: f64, take: usize) -> Vec<usize> {
    let mut heap = BinaryHeap::with_capacity(take);
    for (k, e) in r.iter().enumerate().filter(|(_, e)| **e > above) {
        let w = Reverse(Worse(*e, k));
        if heap.len() < take {
            heap.push(w);
        } else if let Some(mut least) = heap.peek_mut()
            && w < *least
        {
            *least = w;
        }
    }
    heap.into_iter().map(|Reverse(Worse(_, k))| k).collect()
}

/// [`generate`]'s constraint generation on the centred, scaled samples: the first subset is an
/// even spread of [`START`] samples and the [`START`] largest |d| (what least squares leaves);
/// each later one adds the [`ADD`] worst violators of the last solution. A subset's rows are
/// never violators (its optimum is the error its solution attains on them, computed as the
/// residuals here are), so every round grows the subset and the rounds end.
fn generate_scaled(s: &Samples) -> Result<(Fit, Rounds), FitError> {
    let n = s.n();
    if n <= DIRECT_LP {
        return lp(s).map(|f| (f, Rounds { lps: 1, rows: n }));
    }
    let l = s.l;
    // |Qγ − d| at every sample into `r`, and its largest value
    let resid = |gamma: &[f64], r: &mut Vec<f64>| -> f64 {
        r.clear();
        let mut worst = 0.0f64;
        for (row, d) in s.q.chunks_exact(l).zip(s.d) {
            let qg: f64 = row.iter().zip(gamma).map(|(q, g)| q * g).sum();
            let e = (qg - d).abs();
            worst = worst.max(e);
            r.push(e);
        }
        worst
    };
    // the start γ = 0: what least squares left, |d| (finite: ω̄ is)
    let mut r: Vec<f64> = s.d.iter().map(|d| d.abs()).collect();
    let mut active: Vec<usize> = (0..n).step_by(n.div_ceil(START)).collect();
    active.extend(worst_samples(&r, f64::NEG_INFINITY, START));
    for round in 1..=MAX_ROUNDS {
        active.sort_unstable();
        active.dedup();
        let q: Vec<f64> = active
            .iter()
            .flat_map(|&k| s.q[k * l..(k + 1) * l].iter().copied())
            .collect();
        let d: Vec<f64> = active.iter().map(|&k| s.d[k]).collect();
        let sub = lp(&Samples { q: &q, d: &d, l })?;
        let worst = resid(&sub.beta, &mut r);
        // the subset attains `sub.omega`; every sample within it (plus rounding) ⇒ optimal
        if worst <= sub.omega * (1.0 + 1e-12) + 1e-15 {
            let rounds = Rounds {
                lps: round,
                rows: active.len(),
            };
            return Ok((
                Fit {
                    omega: worst,
                    beta: sub.beta,
                },
                rounds,
            ));
        }
        active.extend(worst_samples(&r, sub.omega, ADD));
    }
    lp(s).map(|f| {
        let rounds = Rounds {
            lps: MAX_ROUNDS + 1,
            rows: n,
        };
        (f, rounds)
    })
}

/// The Chebyshev (minimax) fit as one LP over every sample (no constraint generation), over
/// the firing rules: the reference [`chebyshev`] is tested against.
///
/// # Example
/// ```
/// use hauv_campaign::fit::Samples;
/// // two rules, targets exactly representable by β = (2, −1)
/// let q = [1.0, 0.0, 0.0, 1.0, 0.5, 0.5];
/// let d = [2.0, -1.0, 0.5];
/// let s = Samples { q: &q, d: &d, l: 2 };
/// let f = hauv_campaign::fit::chebyshev_lp(&s).unwrap();
/// assert!(f.omega < 1e-7);
/// ```
pub fn chebyshev_lp(s: &Samples) -> Result<Fit, FitError> {
    one_on_firing(s, |s| in_basis(s, lp))
}

/// The LP $\min w$ s.t. $-w \le Q\beta - d \le w$ over every sample, in clarabel's form
/// $A x + s = b$, $s \ge 0$ with $x = (\beta, w)$.
fn lp(s: &Samples) -> Result<Fit, FitError> {
    let (n, l) = (s.n(), s.l);
    if n == 0 {
        return Err(FitError::Empty);
    }
    let mut colptr = vec![0usize];
    let mut rowval = Vec::with_capacity(2 * n * (l + 1));
    let mut nzval = Vec::with_capacity(2 * n * (l + 1));
    for j in 0..l {
        for k in 0..n {
            rowval.push(k);
            nzval.push(s.q[k * l + j]);
        }
        for k in 0..n {
            rowval.push(n + k);
            nzval.push(-s.q[k * l + j]);
        }
        colptr.push(rowval.len());
    }
    for k in 0..2 * n {
        rowval.push(k);
        nzval.push(-1.0);
    }
    colptr.push(rowval.len());
    let a = CscMatrix::new(2 * n, l + 1, colptr, rowval, nzval);
    let p = CscMatrix::zeros((l + 1, l + 1));
    let mut q = vec![0.0; l + 1];
    q[l] = 1.0;
    let b: Vec<f64> = s.d.iter().copied().chain(s.d.iter().map(|x| -x)).collect();
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        // the scaled LPs of `generate` are of order 1, where refining each KKT solve buys
        // nothing: on run 0 of seed 1 every ω* is within 2·10⁻⁹ of itself solved at a 10⁻¹³
        // gap, with and without it, and the fits take 23 % fewer instructions without
        .iterative_refinement_enable(false)
        .build()
        .map_err(|e| FitError::Solver(format!("{e:?}")))?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &[NonnegativeConeT(2 * n)], settings)
        .map_err(|e| FitError::Solver(format!("{e:?}")))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        other => return Err(FitError::Solver(format!("{other:?}"))),
    }
    let beta = solver.solution.x[..l].to_vec();
    // the error the minimiser actually attains (w itself carries the solver's tolerance)
    Ok(Fit {
        omega: s.max_error(&beta),
        beta,
    })
}

/// The least-squares fit $\min_\beta \|Q\beta - d\|_2$ over the firing rules ([`MIN_FIRING`]), and
/// its max error — an upper bound of $\omega^*$. The minimum-norm solution $Q^+d$ from faer's
/// thin SVD (singular values below $\max(n, L)\,\epsilon\,\sigma_{max}$ dropped): $Q$ is rank
/// deficient whenever $z_2$ stays at one value (every row the same, rank 1) and has fewer
/// rows than rules on a short settled window, where a QR solve divides by rounding noise
/// (its max error came out at 2·10¹⁵ on a constant $z_2$) or refuses the shape.
///
/// # Example
/// ```
/// use hauv_campaign::fit::Samples;
/// // two rules, targets exactly representable by β = (2, −1)
/// let q = [1.0, 0.0, 0.0, 1.0, 0.5, 0.5];
/// let d = [2.0, -1.0, 0.5];
/// let s = Samples { q: &q, d: &d, l: 2 };
/// let f = hauv_campaign::fit::least_squares(&s).unwrap();
/// assert!((f.beta[1] + 1.0).abs() < 1e-12 && f.omega < 1e-12);
/// ```
pub fn least_squares(s: &Samples) -> Result<Fit, FitError> {
    one_on_firing(s, least_squares_firing)
}

/// $Q = U\Sigma V^T$, faer's thin SVD, keeping the singular values above
/// $\max(n, L)\,\epsilon\,\sigma_{max}$ (numpy's and faer's rcond).
struct Basis {
    /// $U$, row-major `n × r`: orthonormal columns spanning $Q$'s column space.
    u: Vec<f64>,
    /// The kept $\sigma_j$.
    sigma: Vec<f64>,
    /// $V$, row-major `l × r`.
    v: Vec<f64>,
}

impl Basis {
    fn of(s: &Samples) -> Result<Self, FitError> {
        let (n, l) = (s.n(), s.l);
        if n == 0 {
            return Err(FitError::Empty);
        }
        let a = faer::Mat::<f64>::from_fn(n, l, |k, j| s.q[k * l + j]);
        // sequential on purpose: faer's default parallelism follows the current rayon pool,
        // whose size (a campaign's --threads) would then change the rounding of every run's fit
        let par = faer::Par::Seq;
        let size = n.min(l);
        // V and σ only: U is formed from Q below
        let mut v = faer::Mat::<f64>::zeros(l, size);
        let mut sv = faer::diag::Diag::<f64>::zeros(size);
        let (no, thin) = (
            faer::linalg::svd::ComputeSvdVectors::No,
            faer::linalg::svd::ComputeSvdVectors::Thin,
        );
        let mut mem = faer::dyn_stack::MemBuffer::new(faer::linalg::svd::svd_scratch::<f64>(
            n,
            l,
            no,
            thin,
            par,
            Default::default(),
        ));
        faer::linalg::svd::svd(
            a.as_ref(),
            sv.as_mut(),
            None,
            Some(v.as_mut()),
            par,
            faer::dyn_stack::MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(|e| FitError::Solver(format!("SVD {e:?}")))?;
        let smax = (0..size).map(|j| sv[j]).fold(0.0, f64::max);
        let tol = n.max(l) as f64 * f64::EPSILON * smax;
        let keep: Vec<usize> = (0..size).filter(|&j| sv[j] > tol).collect();
        // U as Q V Σ⁻¹ from Q itself, not faer's U: then Uγ is Qβ for β = VΣ⁻¹γ to the
        // rounding of the products, and an error the LP attains in U is the error β attains
        // on Q. faer's U differs from QVΣ⁻¹ by its backward error, which |β| ~ 10³ turns
        // into 1.6·10⁻⁴ of a roll ω* of 3·10⁻⁵ (run 0 of seed 1 from 600 s). Its columns stay
        // orthonormal to ≈ (σmax/σmin)·ε.
        // the kept columns of V, each contiguous, and their σ
        let vt: Vec<f64> = keep
            .iter()
            .flat_map(|&j| (0..l).map(move |i| (i, j)))
            .map(|(i, j)| v[(i, j)])
            .collect();
        let kept: Vec<f64> = keep.iter().map(|&j| sv[j]).collect();
        let mut u = Vec::with_capacity(n * keep.len());
        for row in s.q.chunks_exact(l) {
            for (vj, sj) in vt.chunks_exact(l).zip(&kept) {
                let qv: f64 = row.iter().zip(vj).map(|(q, v)| q * v).sum();
                u.push(qv / sj);
            }
        }
        Ok(Basis {
            u,
            sigma: kept,
            v: (0..l)
                .flat_map(|i| keep.iter().map(move |&j| (i, j)))
                .map(|(i, j)| v[(i, j)])
                .collect(),
        })
    }

    fn rank(&self) -> usize {
        self.sigma.len()
    }

    /// β = V Σ⁻¹ γ: the consequents whose $Q\beta$ is $U\gamma$.
    fn beta(&self, gamma: &[f64]) -> Vec<f64> {
        let (r, l) = (self.rank(), self.v.len() / self.rank().max(1));
        (0..l)
            .map(|i| {
                (0..r)
                    .map(|j| self.v[i * r + j] * gamma[j] / self.sigma[j])
                    .sum()
            })
            .collect()
    }
}

/// The Chebyshev fit in the basis $U$ of $Q$'s column space: where $z_2$ barely moves, $Q$'s
/// columns are nearly collinear (σ_min/σ_max ≈ 10⁻⁵ on a station keeping) and the optimum
/// needs |β| ~ 10³ against |d| ~ 10⁻²; an interior-point solve in β then stops with an
/// attained error 0.2 % above the optimum (measured on run 0 of seed 1, sway). In $\gamma =
/// \Sigma V^T\beta$ the columns are orthonormal and the LP is well scaled.
fn chebyshev_firing(s: &Samples) -> Result<Fit, FitError> {
    chebyshev_of(&Basis::of(s)?, s)
}

/// [`chebyshev_firing`] from the basis of `s`.
fn chebyshev_of(basis: &Basis, s: &Samples) -> Result<Fit, FitError> {
    in_basis_of(basis, s, |u| generate(u).map(|(f, _)| f))
}

/// Solves a Chebyshev fit `solve` in the basis $U$ and maps its $\gamma$ back to β.
fn in_basis(
    s: &Samples,
    solve: impl Fn(&Samples) -> Result<Fit, FitError>,
) -> Result<Fit, FitError> {
    in_basis_of(&Basis::of(s)?, s, solve)
}

/// [`in_basis`] with the basis of `s` given.
fn in_basis_of(
    basis: &Basis,
    s: &Samples,
    solve: impl Fn(&Samples) -> Result<Fit, FitError>,
) -> Result<Fit, FitError> {
    if basis.rank() == 0 {
        // Q = 0 to rounding: no rule can contribute
        let beta = vec![0.0; s.l];
        return Ok(Fit {
            omega: s.max_error(&beta),
            beta,
        });
    }
    let fit = solve(&Samples {
        q: &basis.u,
        d: s.d,
        l: basis.rank(),
    })?;
    let beta = basis.beta(&fit.beta);
    if !beta.iter().all(|b| b.is_finite()) {
        return Err(FitError::Solver("Chebyshev fit: not finite".into()));
    }
    Ok(Fit {
        omega: s.max_error(&beta),
        beta,
    })
}

fn least_squares_firing(s: &Samples) -> Result<Fit, FitError> {
    least_squares_of(&Basis::of(s)?, s)
}

/// The minimum-norm least-squares fit of `s` from its basis.
fn least_squares_of(basis: &Basis, s: &Samples) -> Result<Fit, FitError> {
    let r = basis.rank();
    // β = Σ_j (u_jᵀd/σ_j) v_j: the minimum-norm solution
    let beta = if r == 0 {
        vec![0.0; s.l]
    } else {
        basis.beta(&project(&basis.u, s.d, r))
    };
    if !beta.iter().all(|b| b.is_finite()) {
        return Err(FitError::Solver("least squares: not finite".into()));
    }
    Ok(Fit {
        omega: s.max_error(&beta),
        beta,
    })
}

#[cfg(test)]
#[path = "fit_tests.rs"]
mod tests;
