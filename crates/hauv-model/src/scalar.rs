//! The scalar the model is generic over.
//!
//! Every model function takes `T: Scalar`, so the same code runs on `f64` (simulation) and on
//! [`num_dual`] dual numbers (exact time derivatives for the controller and the verifier).

use nalgebra::RealField;

/// A real scalar the model can be evaluated on: `f64`, or a `num_dual` dual number.
///
/// This is `nalgebra::RealField + Copy`; `num_dual::Dual64` implements both.
pub trait Scalar: RealField + Copy {}

impl<T: RealField + Copy> Scalar for T {}

/// Lifts an `f64` constant (a parameter, a literal) into the scalar type `T`.
///
/// For `f64` this compiles to nothing; for a dual number it gives a constant (zero derivative).
///
/// # Example
/// ```
/// use num_dual::Dual64;
/// let k: Dual64 = hauv_model::lift(2.5);
/// assert_eq!((k.re, k.eps), (2.5, 0.0)); // a constant: zero derivative
/// assert_eq!(hauv_model::lift::<f64>(2.5), 2.5);
/// ```
#[inline(always)]
pub fn lift<T: Scalar>(x: f64) -> T {
    nalgebra::convert(x)
}
