//! The fallback when clarabel does not solve a sample: the unconstrained weighted least-squares
//! minimiser of the same objective, clipped to the bounds.

use crate::qp::{NV, Problem};
use nalgebra::SVector;

/// $\tilde x = \mathrm{clip}(-P^{-1} q,\ lo,\ hi)$ by a Cholesky solve ($P \succ 0$ through the
/// effort penalties). Not optimal when a bound is active, but feasible, finite and immediate;
/// a non-finite problem gives zero thrust and zero rates.
///
/// # Example
/// ```
/// use hauv_alloc::{AllocInput, AllocSettings, Allocator, fallback::clipped_wls};
/// use hauv_model::{Epsilon, VehicleParams};
/// use nalgebra::Vector6;
/// let p = VehicleParams::folaga();
/// let mut a = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
/// let mut eta = Vector6::zeros();
/// eta[2] = 5.0;
/// let eps = Epsilon::new(p.eps_p_mid.into(), p.eps_b_neutral());
/// let pr = a.problem(&AllocInput { tau_d: Vector6::new(500.0, 0.0, 0.0, 0.0, 0.0, 0.0), eta, eps });
/// let x = clipped_wls(&pr);
/// assert!((0..hauv_alloc::NV).all(|i| x[i] >= pr.lo[i] && x[i] <= pr.hi[i])); // inside the box
/// ```
pub fn clipped_wls(pr: &Problem) -> SVector<f64, NV> {
    let zero = SVector::<f64, NV>::zeros().zip_zip_map(&pr.lo, &pr.hi, |v, l, h| v.clamp(l, h));
    let Some(ch) = pr.p.cholesky() else {
        return zero;
    };
    let x = ch.solve(&(-pr.q));
    if !x.iter().all(|v| v.is_finite()) {
        return zero;
    }
    x.zip_zip_map(&pr.lo, &pr.hi, |v, l, h| v.clamp(l, h))
}
