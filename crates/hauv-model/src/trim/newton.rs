//! The trim's solver: Newton's method with rank-revealing minimum-norm steps and a
//! monotone backtracking line search, on any square or under-determined system of 8
//! equations given with its Jacobian.

/// Convergence: largest residual 1e-10 (m/s², m/s), ~1e5 ε above the rounding of ν̇ at
/// these magnitudes.
pub(super) const TOL: f64 = 1e-10;
/// Most Newton iterations.
pub(super) const MAX_ITER: usize = 60;
/// Step fractions the line search tries: $t = 1, \tfrac12, \dots, 2^{-13}$, the last one
/// above $10^{-4}$ (a step that must be cut further is no Newton step).
const LINE_SEARCH_TRIES: usize = 14;

/// The equations $r(z)$ (8 of them) and their Jacobian at `z`.
pub(super) type Equations = ([f64; 8], faer::Mat<f64>);

/// Where Newton stopped: the best iterate, its equations and Jacobian, their largest
/// residual, the iterations done and the rank of the last step taken.
pub(super) struct Outcome {
    pub z: Vec<f64>,
    pub r: [f64; 8],
    pub j: faer::Mat<f64>,
    pub residual: f64,
    pub iterations: usize,
    pub rank: usize,
}

impl Outcome {
    /// Is the largest residual within [`TOL`]? (NaN never is.)
    pub fn converged(&self) -> bool {
        self.residual <= TOL
    }
}

/// Largest absolute residual; NaN if any residual is NaN.
pub(super) fn max_abs(r: &[f64]) -> f64 {
    // f64::max drops a NaN, so a NaN is looked for first (a fold that only checked each new
    // value would lose a NaN followed by a finite residual)
    if r.iter().any(|v| v.is_nan()) {
        return f64::NAN;
    }
    r.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Minimum-norm least-squares step $\Delta = -J^+ r$ in scaled unknowns, and the rank of $J$.
pub(super) fn step(j: &faer::Mat<f64>, r: &[f64; 8], scale: &[f64]) -> Option<(Vec<f64>, usize)> {
    let n = j.ncols();
    let js = faer::Mat::<f64>::from_fn(8, n, |i, k| j[(i, k)] * scale[k]);
    let svd = js.thin_svd().ok()?;
    let (u, s, v) = (svd.U(), svd.S().column_vector(), svd.V());
    let smax = (0..s.nrows()).map(|i| s[i]).fold(0.0, f64::max);
    // rank threshold: 1e-10 of the largest singular value (the equations are accurate to
    // ~1e-15 relative; what is below this is a direction the equations do not see)
    let rank = (0..s.nrows()).filter(|&i| s[i] > 1e-10 * smax).count();
    let mut dz = vec![0.0; n];
    for k in 0..rank {
        let coef = -(0..8).map(|i| u[(i, k)] * r[i]).sum::<f64>() / s[k];
        for (q, d) in dz.iter_mut().enumerate() {
            *d += coef * v[(q, k)] * scale[q];
        }
    }
    Some((dz, rank))
}

/// Newton from `z0`, at most [`MAX_ITER`] steps. A step is taken at the largest fraction
/// $t = 1, \tfrac12, \dots, 2^{-13}$ that lowers the largest residual strictly
/// (or reaches [`TOL`]); an evaluation that fails at a candidate halves the step as well.
/// Newton stops when converged, when no fraction lowers the residual, or at the bound; the
/// error of an evaluation at `z0` itself is returned.
pub(super) fn solve<E>(
    eval: impl Fn(&[f64]) -> Result<Equations, E>,
    z0: Vec<f64>,
    scale: &[f64],
) -> Result<Outcome, E> {
    let (r, j) = eval(&z0)?;
    let mut o = Outcome {
        z: z0,
        residual: max_abs(&r),
        r,
        j,
        iterations: 0,
        rank: 0,
    };
    while o.iterations < MAX_ITER && !o.converged() {
        o.iterations += 1;
        let Some((dz, rank)) = step(&o.j, &o.r, scale) else {
            break;
        };
        o.rank = rank;
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..LINE_SEARCH_TRIES {
            let cand: Vec<f64> = o.z.iter().zip(&dz).map(|(a, d)| a + t * d).collect();
            if let Ok((rc, jc)) = eval(&cand) {
                let rn = max_abs(&rc);
                if rn < o.residual || rn <= TOL {
                    (o.z, o.r, o.j, o.residual) = (cand, rc, jc, rn);
                    accepted = true;
                    break;
                }
            }
            t *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    Ok(o)
}

#[cfg(test)]
mod tests;
