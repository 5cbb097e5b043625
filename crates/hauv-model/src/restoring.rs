//! Restoring forces $g(\eta,\epsilon)$: gravity and buoyancy (Eq. 6).

use crate::kinematics::rotation_body_to_ned;
use crate::mass::{Epsilon, MassDistribution, mass_distribution};
use crate::params::PhysicalParams;
use crate::scalar::Scalar;
use nalgebra::{Matrix3, Vector3, Vector6};

/// Gravity and buoyancy as they enter the left-hand side of Eq. 6:
///
/// $$ g(\eta,\epsilon) = -\begin{pmatrix} (R_b^n)^T (0,0,W-B)^T \\
///    r_g^b \wedge (R_b^n)^T (0,0,W)^T \end{pmatrix},\qquad W = m(\epsilon)\,g,\ B = \rho g\nabla, $$
///
/// with the weight of the *current* mass at the *current* COG and the buoyancy at the body
/// origin (the COB), so it exerts no moment.
///
/// # Example
/// ```
/// use hauv_model::{restoring_forces, Epsilon, VehicleParams};
/// use nalgebra::{Matrix3, Vector3, Vector6};
/// let p = VehicleParams::folaga();
/// let eps = Epsilon::new(Vector3::from(p.eps_p_mid), p.eps_b_neutral());
/// // Neutral buoyancy, COG below COB: no force and no moment at level trim.
/// assert!(restoring_forces(&p, &Vector6::zeros(), &eps).norm() < 1e-10);
/// ```
pub fn restoring_forces<T: Scalar>(
    p: &impl PhysicalParams<T>,
    eta: &Vector6<T>,
    eps: &Epsilon<T>,
) -> Vector6<T> {
    restoring_forces_from(p, &rotation_body_to_ned(eta), &mass_distribution(p, eps))
}

/// [`restoring_forces`] from a rotation $R_b^n$ and a mass distribution already computed.
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// use hauv_model::{mass_distribution, restoring_forces, restoring_forces_from, rotation_body_to_ned};
/// let eta = Vector6::new(0.0, 0.0, 5.0, 0.1, -0.2, 1.0);
/// let g = restoring_forces_from(&*p, &rotation_body_to_ned(&eta), &mass_distribution(&*p, &eps));
/// assert_eq!(g, restoring_forces(&*p, &eta, &eps));
/// ```
pub fn restoring_forces_from<T: Scalar>(
    p: &impl PhysicalParams<T>,
    r: &Matrix3<T>,
    md: &MassDistribution<T>,
) -> Vector6<T> {
    // (R_b^n)^T e_3: the NED down axis in body coordinates.
    let down = Vector3::new(r[(2, 0)], r[(2, 1)], r[(2, 2)]);
    let w = md.m * p.g();
    let b = p.buoyancy();
    let f = down * (w - b);
    let mom = md.r_g.cross(&(down * w));
    -Vector6::new(f.x, f.y, f.z, mom.x, mom.y, mom.z)
}
