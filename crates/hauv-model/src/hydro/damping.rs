//! Hydrodynamic damping $D(\nu)$ (Section IV, Eq. 6): linear plus quadratic.

use crate::params::PhysicalParams;
use crate::scalar::Scalar;
use nalgebra::{Matrix6, Vector6};

/// Damping matrix $D(\nu) = D_l + \mathrm{diag}(d_{q,i}\,|\nu_i|)$.
///
/// With $D_l \succ 0$ (diagonal, validated strictly positive) and $d_{q,i} \ge 0$,
/// $\nu^T D(\nu)\nu = \sum_i (d_{l,i} + d_{q,i}|\nu_i|)\nu_i^2 > 0$ for $\nu \ne 0$: damping only
/// dissipates.
pub fn damping<T: Scalar>(p: &impl PhysicalParams<T>, nu: &Vector6<T>) -> Matrix6<T> {
    let (dl, dq) = (p.d_l(), p.d_q());
    let mut d = Matrix6::zeros();
    for i in 0..6 {
        d[(i, i)] = dl[i] + dq[i] * nu[i].abs();
    }
    d
}

/// $D(\nu)\nu$ without forming the matrix: $(d_{l,i} + d_{q,i}|\nu_i|)\,\nu_i$.
pub fn damping_force<T: Scalar>(p: &impl PhysicalParams<T>, nu: &Vector6<T>) -> Vector6<T> {
    let (dl, dq) = (p.d_l(), p.d_q());
    Vector6::from_fn(|i, _| (dl[i] + dq[i] * nu[i].abs()) * nu[i])
}
