//! The fallback when clarabel does not solve a sample: the unconstrained weighted least-squares
//! minimiser of the same objective, clipped to the bounds.

use crate::qp::{NV, Problem};
use nalgebra::SVector;

/// $\tilde x = \mathrm{clip}(-P^{-1} q,\ lo,\ hi)$ by a Cholesky solve ($P \succ 0$ through the
/// effort penalties). Not optimal when a bound is active, but feasible, finite and immediate;
/// a non-finite problem gives zero thrust and zero rates.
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
