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
    let x = unconstrained_minimiser(pr).unwrap_or_else(SVector::zeros);
    x.zip_zip_map(&pr.lo, &pr.hi, |v, l, h| v.clamp(l, h))
}

/// The minimiser of the objective without its box, $\tilde x^\star = -P^{-1} q$, by a
/// Cholesky solve; `None` when $P$ is not numerically positive definite or the solve is not
/// finite. When it lies inside the box it is the QP's solution (the KKT conditions hold with
/// zero multipliers), which is how [`Allocator::solve_raw`](crate::Allocator::solve_raw)
/// skips clarabel.
///
/// # Example
/// ```
/// use hauv_alloc::{AllocInput, AllocSettings, Allocator, fallback::unconstrained_minimiser};
/// use hauv_model::{Epsilon, VehicleParams};
/// use nalgebra::Vector6;
/// let p = VehicleParams::folaga();
/// let mut a = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
/// let mut eta = Vector6::zeros();
/// eta[2] = 5.0;
/// let eps = Epsilon::new(p.eps_p_mid.into(), p.eps_b_neutral());
/// let pr = a.problem(&AllocInput { tau_d: Vector6::new(0.5, 0.0, 0.0, 0.0, 0.0, 0.1), eta, eps });
/// let x = unconstrained_minimiser(&pr).unwrap();
/// assert!((pr.p * x + pr.q).amax() < 1e-12); // the gradient vanishes
/// ```
pub fn unconstrained_minimiser(pr: &Problem) -> Option<SVector<f64, NV>> {
    let x = pr.p.cholesky()?.solve(&(-pr.q));
    x.iter().all(|v| v.is_finite()).then_some(x)
}
