//! The rigid body exactly as Eq. 2, 3, 4 and 5 print it (`ModelForm::AsPrinted`).
//!
//! A faithful transcription, right or wrong, kept so that it can be checked. $S(\cdot)$ is the
//! cross-product operator the text defines ([`crate::skew`]), not the garbled matrix printed in
//! Section II (claim `S.cross`).

use crate::kinematics::skew;
use crate::mass::{Epsilon, cog_rate_map, mass_distribution};
use crate::params::PhysicalParams;
use crate::scalar::Scalar;
use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};

fn blocks<T: Scalar>(a: Matrix3<T>, b: Matrix3<T>, c: Matrix3<T>, d: Matrix3<T>) -> Matrix6<T> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&b);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&c);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&d);
    m
}

/// $M_{RB}(\epsilon)$ as printed: the $\dot\nu$ blocks of Eq. 2 and Eq. 3,
///
/// $$ M_{RB} = \begin{pmatrix} mI & -mS(r_g) \\ mS(r_g) & -mS^2(r_g) \end{pmatrix}, $$
///
/// i.e. with the printed $I_o = -mS(r_g)S(r_g)$: the inertia of a point mass at $r_g$. This
/// matrix has rank 3 ($\nu^T M_{RB}\nu = m|v + \omega\wedge r_g|^2$ vanishes for
/// $v = r_g \wedge\omega$), so it is **not** a mass matrix (claim `mass.rank`).
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps: Epsilon<f64> = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// let m = hauv_model::printed::mass_matrix_as_printed(&*p, &eps);
/// // rank 3: ν = (r_g ∧ ω, ω) has zero kinetic energy — not a mass matrix
/// let r_g = hauv_model::mass_distribution(&*p, &eps).r_g;
/// let w = Vector3::new(0.1, -0.2, 0.3);
/// let v = r_g.cross(&w);
/// let null = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
/// assert!(null.dot(&(m * null)).abs() < 1e-15);
/// ```
pub fn mass_matrix_as_printed<T: Scalar>(
    p: &impl PhysicalParams<T>,
    eps: &Epsilon<T>,
) -> Matrix6<T> {
    let md = mass_distribution(p, eps);
    let s = skew(&md.r_g);
    blocks(
        Matrix3::identity() * md.m,
        -s * md.m,
        s * md.m,
        -(s * s) * md.m,
    )
}

/// $C_{RB}(\nu,\epsilon)$ as printed: the $\nu$ blocks of Eq. 2 and Eq. 3,
///
/// $$ C_{RB} = \begin{pmatrix} mS(\omega) & -mS(\omega)S(r_g) \\
///    mS(r_g)S(\omega) & -mS(\omega)S^2(r_g) \end{pmatrix}. $$
///
/// Not skew-symmetric, although $\nu^T C_{RB}\nu = 0$ still holds.
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps: Epsilon<f64> = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// let c = hauv_model::printed::coriolis_as_printed(&*p, &nu, &eps);
/// assert!(nu.dot(&(c * nu)).abs() < 1e-12); // no work, although not skew-symmetric
/// assert!((c + c.transpose()).norm() > 1e-3);
/// ```
pub fn coriolis_as_printed<T: Scalar>(
    p: &impl PhysicalParams<T>,
    nu: &Vector6<T>,
    eps: &Epsilon<T>,
) -> Matrix6<T> {
    let md = mass_distribution(p, eps);
    let s = skew(&md.r_g);
    let sw = skew(&Vector3::new(nu[3], nu[4], nu[5]));
    blocks(
        sw * md.m,
        -(sw * s) * md.m,
        s * sw * md.m,
        -(sw * s * s) * md.m,
    )
}

/// $T(\nu,\epsilon)$ as printed: the $(\dot r_g, \dot m)$ blocks of Eq. 2 and 3, composed with
/// the map of Eq. 4, so that it multiplies $\dot\epsilon = (\dot\epsilon_p, \dot\epsilon_b)$:
///
/// $$ T = \begin{pmatrix} mS(\omega) & v_o - S(r_g)\omega \\
///    mS(r_g)S(\omega) & S(r_g)v_o - S^2(r_g)\omega \end{pmatrix}
///    \begin{pmatrix} \frac{m_p}{m}I & \frac{1}{m}(r_b - r_g) \\ 0^T & 1\end{pmatrix} $$
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps: Epsilon<f64> = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// let t = hauv_model::printed::actuation_as_printed(&*p, &nu, &eps);
/// assert_eq!(t.shape(), (6, 4));
/// ```
pub fn actuation_as_printed<T: Scalar>(
    p: &impl PhysicalParams<T>,
    nu: &Vector6<T>,
    eps: &Epsilon<T>,
) -> SMatrix<T, 6, 4> {
    let md = mass_distribution(p, eps);
    let s = skew(&md.r_g);
    let v = Vector3::new(nu[0], nu[1], nu[2]);
    let w = Vector3::new(nu[3], nu[4], nu[5]);
    let sw = skew(&w);
    let mut t_rg = SMatrix::<T, 6, 4>::zeros();
    t_rg.fixed_view_mut::<3, 3>(0, 0).copy_from(&(sw * md.m));
    t_rg.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(s * sw * md.m));
    t_rg.fixed_view_mut::<3, 1>(0, 3).copy_from(&(v - s * w));
    t_rg.fixed_view_mut::<3, 1>(3, 3)
        .copy_from(&(s * v - s * s * w));
    t_rg * cog_rate_map(p, eps)
}
