//! Hydrodynamic damping $D(\nu)$ (Section IV, Eq. 6): linear plus quadratic.

use crate::params::{PhysicalParams, VehicleParams};
use crate::scalar::Scalar;
use nalgebra::{Matrix6, Vector6};

/// Damping matrix $D(\nu) = D_l + \mathrm{diag}(d_{q,i}\,|\nu_i|)$.
///
/// With $D_l \succ 0$ (diagonal, validated strictly positive) and $d_{q,i} \ge 0$,
/// $\nu^T D(\nu)\nu = \sum_i (d_{l,i} + d_{q,i}|\nu_i|)\nu_i^2 > 0$ for $\nu \ne 0$: damping only
/// dissipates.
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// let d = hauv_model::damping(&*p, &nu);
/// assert!(nu.dot(&(d * nu)) > 0.0); // dissipates
/// assert_eq!(d[(0, 0)], p.d_l[0] + p.d_q[0] * 1.0);
/// ```
pub fn damping<T: Scalar>(p: &impl PhysicalParams<T>, nu: &Vector6<T>) -> Matrix6<T> {
    let (dl, dq) = (p.d_l(), p.d_q());
    let mut d = Matrix6::zeros();
    for i in 0..6 {
        d[(i, i)] = dl[i] + dq[i] * nu[i].abs();
    }
    d
}

/// $D(\nu)\nu$ without forming the matrix: $(d_{l,i} + d_{q,i}|\nu_i|)\,\nu_i$.
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// assert!((hauv_model::damping_force(&*p, &nu) - hauv_model::damping(&*p, &nu) * nu).norm() < 1e-15);
/// ```
pub fn damping_force<T: Scalar>(p: &impl PhysicalParams<T>, nu: &Vector6<T>) -> Vector6<T> {
    let (dl, dq) = (p.d_l(), p.d_q());
    Vector6::from_fn(|i, _| (dl[i] + dq[i] * nu[i].abs()) * nu[i])
}

/// $\partial\,(D(\nu)\nu)/\partial\nu = \mathrm{diag}(d_{l,i} + 2\,d_{q,i}|\nu_i|)$ of
/// [`damping_force`] (at $\nu_i = 0$ the quadratic term's slope is 0 from both sides).
///
/// # Example
/// ```
/// use hauv_model::{ValidParams, damping_force, damping_jacobian};
/// use nalgebra::Vector6;
/// let p = ValidParams::folaga();
/// let nu = Vector6::new(1.0, -0.1, 0.0, 0.02, 0.1, -0.2);
/// let jac = damping_jacobian(&*p, &nu);
/// for k in 0..6 {
///     // D(ν)ν is quadratic on each side of 0: a central difference inside one side is exact
///     // up to rounding (h = 1e-3 < |ν_k| except at ν_k = 0, where both sides agree)
///     let h = 1e-3;
///     let mut up = nu;
///     let mut dn = nu;
///     up[k] += h;
///     dn[k] -= h;
///     let fd = (damping_force(&*p, &up)[k] - damping_force(&*p, &dn)[k]) / (2.0 * h);
///     let tol = if nu[k] == 0.0 { p.d_q[k] * h + 1e-9 } else { 1e-9 };
///     assert!((jac[(k, k)] - fd).abs() < tol, "{k}");
/// }
/// ```
pub fn damping_jacobian(p: &VehicleParams, nu: &Vector6<f64>) -> Matrix6<f64> {
    Matrix6::from_fn(|i, j| {
        if i == j {
            p.d_l[i] + 2.0 * p.d_q[i] * nu[i].abs()
        } else {
            0.0
        }
    })
}
