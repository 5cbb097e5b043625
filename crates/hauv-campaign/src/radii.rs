//! The radii the Lyapunov argument of Sec. IV gives, from the loosest (as printed) to the
//! tightest (the argument's own region and level set).
//!
//! With the adaptation law cancelling the $\tilde\beta$ term, Eq. 9 + Eq. 12 + Eq. 15 give,
//! unrelaxed,
//!
//! $$ \dot V \le -z_1^TK_1z_1 - z_2^TK_2z_2 + \textstyle\sum_i \omega_i|z_{2i}| =: b(z). $$
//!
//! Outside the **region** $R = \{z : b(z) \ge 0\}$, $V$ decreases. The radii, each with its name:
//!
//! - *printed*, Eq. 17: $6\max_i\omega_i/\varrho$, $\varrho = \min(K_1, K_2)$;
//! - *Cauchy–Schwarz*: $\|\omega\|_2/\varrho$ (from $\sum\omega_i|z_{2i}| \le \|\omega\|_2\|z_2\|$);
//! - *block-wise* ([`block_radius`]): keeping $\varrho_1 = \min K_1$ on $z_1$ and
//!   $\varrho_2 = \min K_2$ on $z_2$, $\max\|z\|$ over $\{\varrho_1\|z_1\|^2 + \varrho_2\|z_2\|^2 \le
//!   \|\omega\|_2\|z_2\|\}$;
//! - *region* ([`region_radius`]): $\max_{z\in R}\|z\|$ with the diagonal gains per DOF;
//! - *level set* ([`level_radius`]): the ultimate bound proper. $V_z = \tfrac12\|z_1\|^2 +
//!   \tfrac12 z_2^TMz_2$ decreases outside $R$, so the smallest sublevel set
//!   $\{V_z \le c^*\}$, $c^* = \max_R V_z$, is attracting, and on it
//!   $\|z\| \le \sqrt{2c^*/\lambda_{min}(\mathrm{diag}(I, M))}$.
//!
//! **The β̃ caveat.** With the paper's adaptation law (no σ-modification, no projection) the
//! argument bounds $V = V_z + \tfrac12\tilde\beta^T\Gamma^{-1}\tilde\beta$, not $z$ alone: the
//! radii above hold for $z$ with $\tilde\beta$'s share of $V$ frozen, which the law does not
//! guarantee. They are what the argument would give if it closed.

use nalgebra::{DMatrix, DVector};

/// $\max\|z\|$ over $\{\varrho_1\|z_1\|^2 + \varrho_2\|z_2\|^2 \le w\|z_2\|\}$:
/// $w/(2\sqrt{\varrho_1(\varrho_2 - \varrho_1)})$ when $\varrho_2 \ge 2\varrho_1$, else $w/\varrho_2$.
///
/// Derivation: with $a = \|z_1\|$, $b = \|z_2\|$, $a^2 \le (wb - \varrho_2b^2)/\varrho_1$, so
/// $a^2 + b^2 \le (wb - (\varrho_2 - \varrho_1)b^2)/\varrho_1$ on $0 \le b \le w/\varrho_2$; its
/// maximum is at $b = w/(2(\varrho_2 - \varrho_1))$ when that lies in the range
/// ($\varrho_2 \ge 2\varrho_1$), else at $b = w/\varrho_2$, $a = 0$.
///
/// # Example
/// ```
/// use hauv_campaign::radii::block_radius;
/// // the built-in gains: ϱ₁ = 0.1, ϱ₂ = 0.5 — four times tighter than ‖ω‖/ϱ = 10 ‖ω‖
/// assert!((block_radius(1.0, 0.1, 0.5) - 2.5).abs() < 1e-12);
/// assert_eq!(block_radius(1.0, 0.1, 0.15), 1.0 / 0.15); // ϱ₂ < 2ϱ₁: on the z₂ axis
/// ```
pub fn block_radius(w: f64, rho1: f64, rho2: f64) -> f64 {
    if rho2 >= 2.0 * rho1 {
        w / (2.0 * (rho1 * (rho2 - rho1)).sqrt())
    } else {
        w / rho2
    }
}

/// $\max\,(y + x_0)^TP(y + x_0)$ over the ellipsoid $y^T\mathrm{diag}(d)\,y \le c$ ($P \succeq 0$,
/// $d > 0$): a trust-region problem with a convex objective, solved exactly from the
/// eigen-decomposition of $A = D^{-1/2}PD^{-1/2}$ and the secular equation of its multiplier
/// (bisection), including the "hard case" where the centre has no component along $A$'s top
/// eigenvector.
///
/// # Example
/// ```
/// use hauv_campaign::radii::max_quadratic_on_ellipsoid;
/// use nalgebra::DMatrix;
/// // a circle of radius 1 centred at (2, 0): the farthest point from 0 is at distance 3
/// let (v, y) = max_quadratic_on_ellipsoid(&DMatrix::identity(2, 2), &[1.0, 1.0], &[2.0, 0.0], 1.0);
/// assert!((v - 9.0).abs() < 1e-9);
/// assert!((y[0] - 1.0).abs() < 1e-9 && y[1].abs() < 1e-9); // attained at y = (1, 0)
/// ```
///
/// Returns the maximum and the $y$ that attains it.
pub fn max_quadratic_on_ellipsoid(
    p: &DMatrix<f64>,
    d: &[f64],
    x0: &[f64],
    c: f64,
) -> (f64, DVector<f64>) {
    let n = d.len();
    let x0v = DVector::from_column_slice(x0);
    let base = (x0v.transpose() * p * &x0v)[(0, 0)];
    if c <= 0.0 {
        return (base, DVector::zeros(n));
    }
    let s = DVector::from_iterator(n, d.iter().map(|x| 1.0 / x.sqrt()));
    let a = DMatrix::from_fn(n, n, |i, j| s[i] * p[(i, j)] * s[j]);
    let g = s.component_mul(&(p * &x0v)); // D^{-1/2} P x₀
    let eig = a.symmetric_eigen();
    let lam = eig.eigenvalues.clone();
    let gh = eig.eigenvectors.transpose() * &g; // g in the eigenbasis
    let lmax = lam.max();
    // f(w) = wᵀAw + 2gᵀw + x₀ᵀPx₀ on ‖w‖² ≤ c; at the maximum Aw + g = μw with μ ≥ λmax
    let value = |w: &DVector<f64>| {
        let v = (0..n)
            .map(|i| lam[i] * w[i] * w[i] + 2.0 * gh[i] * w[i])
            .sum::<f64>()
            + base;
        (v, s.component_mul(&(&eig.eigenvectors * w)))
    };
    let scale = lmax.abs().max(f64::MIN_POSITIVE);
    let top = |i: usize| lam[i] >= lmax - 1e-12 * scale;
    let secular = |mu: f64| -> f64 { (0..n).map(|i| (gh[i] / (mu - lam[i])).powi(2)).sum::<f64>() };
    // the hard case: with the top components of g (numerically) absent, the other
    // components at μ = λmax already fill less than the ball; the top eigenvector takes the rest
    let gtop: f64 = (0..n).filter(|&i| top(i)).map(|i| gh[i] * gh[i]).sum();
    let rest_at_top: f64 = (0..n)
        .filter(|&i| !top(i))
        .map(|i| (gh[i] / (lmax - lam[i])).powi(2))
        .sum();
    if gtop.sqrt() <= 1e-12 * g.norm().max(f64::MIN_POSITIVE) && rest_at_top <= c {
        let mut w = DVector::zeros(n);
        for i in (0..n).filter(|&i| !top(i)) {
            w[i] = gh[i] / (lmax - lam[i]);
        }
        // the remaining radius along a top eigenvector, signed with g's (tiny) component
        let rem = (c - rest_at_top).max(0.0).sqrt();
        let k = (0..n).find(|&i| top(i)).unwrap_or(0);
        w[k] = if gh[k] < 0.0 { -rem } else { rem };
        return value(&w);
    }
    // easy case: secular(μ) = c has one root above λmax (secular decreases there)
    let mut lo = lmax;
    let mut hi = lmax + g.norm() / c.sqrt() + scale * f64::EPSILON;
    while secular(hi) > c {
        hi = lmax + 2.0 * (hi - lmax);
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if secular(mid) > c { lo = mid } else { hi = mid }
    }
    let w = DVector::from_fn(n, |i, _| gh[i] / (hi - lam[i]));
    value(&w)
}

/// The region's radius, $\max\|z\|$ over $\{z : b(z) \ge 0\}$ with diagonal gains: $R$ is
/// the ellipsoid $\sum k_{1i}a_i^2 + \sum k_{2i}(|z_{2i}| - c_i)^2 \le C$,
/// $c_i = \omega_i/(2k_{2i})$, $C = \sum\omega_i^2/(4k_{2i})$ (by symmetry the orthant
/// $z_2 \ge 0$ gives the maximum).
///
/// # Example
/// ```
/// use hauv_campaign::radii::{block_radius, region_radius};
/// // one DOF disturbed: the region is the block-wise one (the other z₂ stay at 0)
/// let (k1, k2) = ([0.1; 6], [0.5; 6]);
/// let w = [0.0, 2.0, 0.0, 0.0, 0.0, 0.0];
/// assert!((region_radius(&k1, &k2, &w) - block_radius(2.0, 0.1, 0.5)).abs() < 1e-9);
/// ```
pub fn region_radius(k1: &[f64; 6], k2: &[f64; 6], omega: &[f64; 6]) -> f64 {
    let (d, x0, c) = region(k1, k2, omega, &[1.0; 6]);
    max_quadratic_on_ellipsoid(&DMatrix::identity(12, 12), &d, &x0, c)
        .0
        .max(0.0)
        .sqrt()
}

/// The region as an ellipsoid $(y)^T\mathrm{diag}(d)y \le C$ around $x_0$, in the orthant given by
/// `sign` (±1 per $z_2$ component).
fn region(
    k1: &[f64; 6],
    k2: &[f64; 6],
    omega: &[f64; 6],
    sign: &[f64; 6],
) -> (Vec<f64>, Vec<f64>, f64) {
    let d: Vec<f64> = k1.iter().chain(k2).copied().collect();
    let x0: Vec<f64> = (0..12)
        .map(|i| {
            if i < 6 {
                0.0
            } else {
                sign[i - 6] * omega[i - 6] / (2.0 * k2[i - 6])
            }
        })
        .collect();
    let c = (0..6).map(|i| omega[i] * omega[i] / (4.0 * k2[i])).sum();
    (d, x0, c)
}

/// The level set of the argument: $c^* = \max_R V_z$, the radius $\max\|z\|$ on
/// $\{V_z \le c^*\}$, and the same per component (the scaled variant: each of the 12
/// components of $z$ against its own bound, so that no m, rad, m/s and rad/s are added).
#[derive(Debug, Clone, PartialEq)]
pub struct LevelSet {
    /// $c^*$, the level \[the units of $V$\].
    pub cstar: f64,
    /// $\sqrt{2c^*/\lambda_{min}}$.
    pub radius: f64,
    /// $\max|z_j|$ on the level set, $\sqrt{2c^*(P^{-1})_{jj}}$ with $P = \mathrm{diag}(I, M)$
    /// (a linear function's maximum on an ellipsoid), worst over the mass matrices.
    pub component: [f64; 12],
}

/// The level-set radius: $\sqrt{2c^*/\lambda_{min}}$ with $c^* = \max_R V_z$ and
/// $\lambda_{min}$ the least eigenvalue of $\mathrm{diag}(I, M)$, both taken at their worst
/// over the given mass matrices (the controller's $\hat M$ at the corners of the ε range
/// flown). $R$ is the union of its $2^6$ orthant ellipsoids (each lies inside $R$, since
/// $||x| - c| \le |x - s c|$), so $c^*$ is the largest of their maxima.
///
/// # Example
/// ```
/// use hauv_campaign::radii::{level_radius, region_radius};
/// use nalgebra::Matrix6;
/// let (k1, k2, w) = ([0.1; 6], [0.5; 6], [0.3, 0.2, 0.1, 0.0, 0.05, 0.0]);
/// // M = I: V_z = ½‖z‖², the sublevel set is the ball of the region's radius
/// let r = level_radius(&k1, &k2, &w, &[Matrix6::identity()]);
/// assert!((r - region_radius(&k1, &k2, &w)).abs() < 1e-9 * r);
/// ```
pub fn level_radius(
    k1: &[f64; 6],
    k2: &[f64; 6],
    omega: &[f64; 6],
    masses: &[nalgebra::Matrix6<f64>],
) -> f64 {
    level_set(k1, k2, omega, masses).radius
}

/// [`level_radius`] with its level and per-component bounds.
///
/// # Example
/// ```
/// use hauv_campaign::radii::level_set;
/// use nalgebra::Matrix6;
/// let (k1, k2, w) = ([0.1; 6], [0.5; 6], [0.3, 0.2, 0.1, 0.0, 0.05, 0.0]);
/// let m = Matrix6::from_diagonal_element(4.0);
/// let l = level_set(&k1, &k2, &w, &[m]);
/// // z₁'s components are bounded by √(2c*), z₂'s by √(2c*/4); the radius by the loosest
/// assert!((l.component[0] - (2.0 * l.cstar).sqrt()).abs() < 1e-12);
/// assert!((l.component[6] - (2.0 * l.cstar / 4.0).sqrt()).abs() < 1e-12);
/// assert!((l.radius - l.component[0]).abs() < 1e-12);
/// ```
pub fn level_set(
    k1: &[f64; 6],
    k2: &[f64; 6],
    omega: &[f64; 6],
    masses: &[nalgebra::Matrix6<f64>],
) -> LevelSet {
    let mut cstar: f64 = 0.0;
    let mut lmin = f64::INFINITY;
    let mut pinv_diag = [0.0f64; 12];
    for m in masses {
        let mut p = DMatrix::identity(12, 12);
        p.view_mut((6, 6), (6, 6)).copy_from(m);
        lmin = lmin.min(m.symmetric_eigenvalues().min().min(1.0));
        match m.try_inverse() {
            Some(mi) => {
                for (j, x) in pinv_diag.iter_mut().enumerate() {
                    let v = if j < 6 { 1.0 } else { mi[(j - 6, j - 6)] };
                    *x = x.max(v);
                }
            }
            None => pinv_diag = [f64::INFINITY; 12],
        }
        for pattern in 0..64u32 {
            let sign: [f64; 6] =
                std::array::from_fn(|i| if pattern >> i & 1 == 1 { -1.0 } else { 1.0 });
            // a sign of a zero ω changes nothing: skip the duplicate patterns
            if (0..6).any(|i| omega[i] == 0.0 && sign[i] < 0.0) {
                continue;
            }
            let (d, x0, c) = region(k1, k2, omega, &sign);
            cstar = cstar.max(0.5 * max_quadratic_on_ellipsoid(&p, &d, &x0, c).0);
        }
    }
    let radius = if lmin.is_nan() || lmin <= 0.0 {
        f64::INFINITY
    } else {
        (2.0 * cstar / lmin).sqrt()
    };
    LevelSet {
        cstar,
        radius,
        component: pinv_diag.map(|x| (2.0 * cstar * x).sqrt()),
    }
}
