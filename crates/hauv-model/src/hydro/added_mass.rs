//! Added mass $M_A$ and its Coriolis–centripetal matrix $C_A(\nu)$ (Section IV, Eq. 6).

use crate::kinematics::skew;
use crate::scalar::Scalar;
use nalgebra::{Matrix6, Vector3, Vector6};

/// Lamb's $k$-factors of a prolate spheroid with semi-axes $a > b$ (Fossen 2021, §8.4.2):
///
/// $$ e = \sqrt{1 - (b/a)^2},\quad
///    \alpha_0 = \tfrac{2(1-e^2)}{e^3}\Big(\tfrac12 \ln\tfrac{1+e}{1-e} - e\Big),\quad
///    \beta_0 = \tfrac{1}{e^2} - \tfrac{1-e^2}{2e^3}\ln\tfrac{1+e}{1-e} $$
/// $$ k_1 = \tfrac{\alpha_0}{2-\alpha_0},\quad k_2 = \tfrac{\beta_0}{2-\beta_0},\quad
///    k' = \tfrac{e^4(\beta_0-\alpha_0)}{(2-e^2)\,(2e^2 - (2-e^2)(\beta_0-\alpha_0))} $$
///
/// Returns $(k_1, k_2, k')$: surge, sway/heave and pitch/yaw added-mass coefficients.
///
/// # Example
/// ```
/// // Fòlaga: 2.0 m long, 0.155 m diameter.
/// let (k1, k2, kp) = hauv_model::lamb_k_factors(1.0, 0.0775);
/// assert!((k1 - 0.0138).abs() < 5e-4 && (k2 - 0.973).abs() < 5e-3 && (kp - 0.921).abs() < 5e-3);
/// ```
pub fn lamb_k_factors(a: f64, b: f64) -> (f64, f64, f64) {
    let e = (1.0 - (b / a).powi(2)).sqrt();
    let log = ((1.0 + e) / (1.0 - e)).ln();
    let e2 = e * e;
    let e3 = e2 * e;
    let alpha0 = 2.0 * (1.0 - e2) / e3 * (0.5 * log - e);
    let beta0 = 1.0 / e2 - (1.0 - e2) / (2.0 * e3) * log;
    let k1 = alpha0 / (2.0 - alpha0);
    let k2 = beta0 / (2.0 - beta0);
    let d = beta0 - alpha0;
    let kp = e2 * e2 * d / ((2.0 - e2) * (2.0 * e2 - (2.0 - e2) * d));
    (k1, k2, kp)
}

/// The Coriolis–centripetal matrix of a constant, symmetric mass matrix $M$ in the
/// skew-symmetric parametrisation of Fossen \[7\] (Thm. 3.2):
///
/// $$ C(\nu) = \begin{pmatrix} 0 & -S(M_{11}\nu_1 + M_{12}\nu_2) \\
///    -S(M_{11}\nu_1 + M_{12}\nu_2) & -S(M_{21}\nu_1 + M_{22}\nu_2) \end{pmatrix} $$
///
/// so that $C(\nu)^T = -C(\nu)$ and $C(\nu)\nu = (\omega \wedge p_1,\ \omega\wedge p_2 + v \wedge p_1)$
/// with $p = M\nu$ the generalised momentum (Kirchhoff's equations).
///
/// # Example
/// ```
/// use hauv_model::{ValidParams, coriolis_from_mass};
/// use nalgebra::Vector6;
/// let m = ValidParams::folaga().m_a_matrix();
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// let c = coriolis_from_mass(&m, &nu);
/// assert!((c + c.transpose()).norm() < 1e-15); // skew-symmetric: C does no work
/// assert!(nu.dot(&(c * nu)).abs() < 1e-14);
/// ```
pub fn coriolis_from_mass<T: Scalar>(m: &Matrix6<T>, nu: &Vector6<T>) -> Matrix6<T> {
    let p = m * nu;
    let s1 = skew(&p.fixed_rows::<3>(0).into_owned());
    let s2 = skew(&p.fixed_rows::<3>(3).into_owned());
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s1));
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-s1));
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-s2));
    out
}

/// Added-mass Coriolis–centripetal matrix $C_A(\nu)$ for the added-mass matrix $M_A$
/// (see [`coriolis_from_mass`]); skew-symmetric, so $\nu^T C_A(\nu)\nu = 0$.
///
/// # Example
/// ```
/// use hauv_model::{ValidParams, coriolis_added_mass, coriolis_from_mass};
/// use nalgebra::Vector6;
/// let m_a = ValidParams::folaga().m_a_matrix();
/// let nu = Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.1);
/// assert_eq!(coriolis_added_mass(&m_a, &nu), coriolis_from_mass(&m_a, &nu));
/// ```
pub fn coriolis_added_mass<T: Scalar>(m_a: &Matrix6<T>, nu: &Vector6<T>) -> Matrix6<T> {
    coriolis_from_mass(m_a, nu)
}

/// $C(\nu)\nu$ of [`coriolis_from_mass`] without forming the matrix:
/// $(\omega\wedge p_1,\ \omega\wedge p_2 + v\wedge p_1)$ with $p = M\nu$ (Kirchhoff's equations).
///
/// # Example
/// ```
/// use hauv_model::{ValidParams, coriolis_force, coriolis_from_mass};
/// use nalgebra::Vector6;
/// let m_a = ValidParams::folaga().m_a_matrix();
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// let fast = coriolis_force(&m_a, &nu);
/// assert!((fast - coriolis_from_mass(&m_a, &nu) * nu).norm() < 1e-14);
/// // the Munk moment: surging at u with sway v, the left side of Eq. 6 carries (Y_v̇ − X_u̇)uv
/// // in yaw — a slender hull (Y_v̇ > X_u̇) is turned further into the sideslip
/// let munk = coriolis_force(&m_a, &Vector6::new(1.0, 0.1, 0.0, 0.0, 0.0, 0.0));
/// assert!((munk[5] - (m_a[(1, 1)] - m_a[(0, 0)]) * 0.1).abs() < 1e-14);
/// ```
pub fn coriolis_force<T: Scalar>(m: &Matrix6<T>, nu: &Vector6<T>) -> Vector6<T> {
    let p = m * nu;
    let v = Vector3::new(nu[0], nu[1], nu[2]);
    let w = Vector3::new(nu[3], nu[4], nu[5]);
    let p1 = Vector3::new(p[0], p[1], p[2]);
    let p2 = Vector3::new(p[3], p[4], p[5]);
    let f = w.cross(&p1);
    let mo = w.cross(&p2) + v.cross(&p1);
    Vector6::new(f.x, f.y, f.z, mo.x, mo.y, mo.z)
}

/// $\partial\,(C(\nu)\nu)/\partial\nu$ of [`coriolis_force`] for a constant $M$:
///
/// $$ \frac{\partial\,C(\nu)\nu}{\partial\nu} = C(\nu) + W(\nu)\,M, \qquad
///    W(\nu) = \begin{pmatrix} S(\omega) & 0 \\ S(v) & S(\omega) \end{pmatrix} $$
///
/// (differentiating $(\omega\wedge p_1,\ \omega\wedge p_2 + v\wedge p_1)$ with $p = M\nu$: the
/// derivative through $v, \omega$ is $C(\nu)$ of [`coriolis_from_mass`], the one through $p$ is
/// $W M$). The linearisation's velocity block for the corrected form.
///
/// # Example
/// ```
/// use hauv_model::{ValidParams, coriolis_force, coriolis_jacobian};
/// use nalgebra::Vector6;
/// use num_dual::{Dual64, DualNum};
/// let m = ValidParams::folaga().m_a_matrix();
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// let jac = coriolis_jacobian(&m, &nu);
/// for k in 0..6 {
///     // the k-th column against a dual-number derivative along e_k
///     let nu_d = Vector6::from_fn(|i, _| Dual64::new(nu[i], if i == k { 1.0 } else { 0.0 }));
///     let f = coriolis_force(&m.map(Dual64::from_re), &nu_d);
///     for i in 0..6 {
///         assert!((jac[(i, k)] - f[i].eps).abs() < 1e-14);
///     }
/// }
/// ```
pub fn coriolis_jacobian(m: &Matrix6<f64>, nu: &Vector6<f64>) -> Matrix6<f64> {
    let sv = skew(&Vector3::new(nu[0], nu[1], nu[2]));
    let sw = skew(&Vector3::new(nu[3], nu[4], nu[5]));
    let mut w = Matrix6::zeros();
    w.fixed_view_mut::<3, 3>(0, 0).copy_from(&sw);
    w.fixed_view_mut::<3, 3>(3, 0).copy_from(&sv);
    w.fixed_view_mut::<3, 3>(3, 3).copy_from(&sw);
    coriolis_from_mass(m, nu) + w * m
}
