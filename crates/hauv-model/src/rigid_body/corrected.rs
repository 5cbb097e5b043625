//! The physically consistent rigid body (`ModelForm::Corrected`), derived from the momentum
//! of the hull plus its moving internal masses.
//!
//! The system is the hull (mass $m_s - m_p$, first moment $\Lambda$, inertia in $I_s$), the
//! battery (point mass $m_p$ at $\epsilon_p$, translating in the body) and the ballast water
//! (point mass $\epsilon_b$ at the fixed tank position $r_b$). Its momentum about the body
//! origin $o$, in body coordinates, is ([`momentum`])
//!
//! $$ l = m v + \omega\wedge c + m_p\dot\epsilon_p,\qquad
//!    h_o = c \wedge v + I_o(\epsilon)\,\omega + m_p\,\epsilon_p\wedge\dot\epsilon_p,\qquad
//!    c = m r_g = \Lambda + \Upsilon. $$
//!
//! As in Eq. 2, the balance is that of the variable-mass system with the water drawn in from
//! fluid at rest in NED (Assumption 1): $\dot l + \omega\wedge l = \mathcal F_o$,
//! $\dot h_o + \omega\wedge h_o + v\wedge l = \mathcal M_o$. Expanding exactly gives
//!
//! $$ \tau_{RB} = M_{RB}(\epsilon)\dot\nu + C_{RB}(\nu,\epsilon)\nu +
//!    T(\nu,\epsilon)\dot\epsilon + F_m, \qquad
//!    F_m = \begin{pmatrix} m_p\ddot\epsilon_p \\ \epsilon_p \wedge m_p\ddot\epsilon_p \end{pmatrix}, $$
//!
//! with no term quadratic in $\dot\epsilon$ (they cancel), so the only neglected dynamics of
//! the control-oriented model is the battery's acceleration. Differences from the printed form:
//!
//! - $M_{RB}$: $I_o = I_s - m_p S^2(\epsilon_p) - \epsilon_b S^2(r_b)$ instead of the printed
//!   point-mass $-mS^2(r_g)$, which has rank 3 (claim `mass.rank`, `Io.def`);
//! - $C_{RB}$: the skew-symmetric Kirchhoff form, so $x^T C x = 0$ for every $x$ (claim
//!   `skew.Mdot2C`); it equals the printed $C_{RB}\nu$ on $\nu$ only when $I_o$ is the printed one;
//! - $T$: the battery column has the relative-motion Coriolis factor $2m_pS(\omega)$ and lever
//!   arm $\epsilon_p$, the ballast column the lever arm $r_b$, where the printed form has
//!   $m_pS(\omega)$ and $r_g$ (claims `eq2.matrix`, `eq3.matrix`, `eq5` against the exact
//!   derivative of the momentum: the quasi-static gap).

use crate::hydro::coriolis_from_mass;
use crate::kinematics::skew;
use crate::mass::{Epsilon, MassDistribution, mass_distribution};
use crate::params::PhysicalParams;
use crate::scalar::{Scalar, lift};
use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};

/// $M_{RB}(\epsilon) = \begin{pmatrix} mI & -S(c) \\ S(c) & I_o(\epsilon)\end{pmatrix}$,
/// $c = m r_g$: symmetric, positive definite for valid parameters.
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// let m = hauv_model::corrected::mass_matrix(&*p, &eps);
/// assert_eq!(m, m.transpose());
/// assert!(m.cholesky().is_some()); // a true mass matrix (the printed one has rank 3)
/// assert!((m[(0, 0)] - (p.m_s + 0.6)).abs() < 1e-12);
/// ```
pub fn mass_matrix<T: Scalar>(p: &impl PhysicalParams<T>, eps: &Epsilon<T>) -> Matrix6<T> {
    mass_matrix_from(&mass_distribution(p, eps))
}

/// [`mass_matrix`] from a mass distribution already computed.
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// let md = hauv_model::mass_distribution(&*p, &eps);
/// assert_eq!(hauv_model::corrected::mass_matrix_from(&md), hauv_model::corrected::mass_matrix(&*p, &eps));
/// ```
pub fn mass_matrix_from<T: Scalar>(md: &MassDistribution<T>) -> Matrix6<T> {
    let s = skew(&md.first_moment);
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * md.m));
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s));
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&md.i_o);
    m
}

/// $C_{RB}(\nu,\epsilon)$ in the skew-symmetric Kirchhoff form of $M_{RB}(\epsilon)$
/// (see [`crate::coriolis_from_mass`]).
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// let c = hauv_model::corrected::coriolis(&*p, &nu, &eps);
/// assert!((c + c.transpose()).norm() < 1e-13); // skew-symmetric
/// ```
pub fn coriolis<T: Scalar>(
    p: &impl PhysicalParams<T>,
    nu: &Vector6<T>,
    eps: &Epsilon<T>,
) -> Matrix6<T> {
    coriolis_from_mass(&mass_matrix(p, eps), nu)
}

/// $T(\nu,\epsilon)$, the exact coefficient of $\dot\epsilon = (\dot\epsilon_p, \dot\epsilon_b)$:
///
/// $$ T = \begin{pmatrix} 2m_pS(\omega) & v - S(r_b)\omega \\
///    2m_pS(\epsilon_p)S(\omega) & S(r_b)v - S^2(r_b)\omega\end{pmatrix} $$
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// let eps_dot = Epsilon::new(Vector3::new(0.002, 0.0, 0.0), 0.01);
/// let t = hauv_model::corrected::actuation(&*p, &nu, &eps);
/// let f = hauv_model::corrected::actuation_force(&*p, &nu, &eps, &eps_dot);
/// assert!((t * eps_dot.stacked() - f).norm() < 1e-15);
/// ```
pub fn actuation<T: Scalar>(
    p: &impl PhysicalParams<T>,
    nu: &Vector6<T>,
    eps: &Epsilon<T>,
) -> SMatrix<T, 6, 4> {
    let v = Vector3::new(nu[0], nu[1], nu[2]);
    let w = Vector3::new(nu[3], nu[4], nu[5]);
    let sw = skew(&w) * (p.m_p() * lift::<T>(2.0));
    let sb = skew(&p.r_b());
    let mut t = SMatrix::<T, 6, 4>::zeros();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(&sw);
    t.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(skew(&eps.p) * sw));
    t.fixed_view_mut::<3, 1>(0, 3).copy_from(&(v - sb * w));
    t.fixed_view_mut::<3, 1>(3, 3)
        .copy_from(&(sb * v - sb * sb * w));
    t
}

/// $T(\nu,\epsilon)\dot\epsilon$ of [`actuation`] without forming the matrix:
///
/// $$ \begin{pmatrix} \dot\epsilon_b u_b + 2m_p\,\omega\wedge\dot\epsilon_p \\
///    \dot\epsilon_b\, r_b\wedge u_b + 2m_p\,\epsilon_p\wedge(\omega\wedge\dot\epsilon_p)
///    \end{pmatrix},\qquad u_b = v + \omega\wedge r_b $$
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// // pumping water in at rest: the water brought to rest with the hull costs nothing
/// let f = hauv_model::corrected::actuation_force(&*p, &Vector6::zeros(), &eps, &Epsilon::new(Vector3::zeros(), 0.02));
/// assert_eq!(f.norm(), 0.0);
/// ```
pub fn actuation_force<T: Scalar>(
    p: &impl PhysicalParams<T>,
    nu: &Vector6<T>,
    eps: &Epsilon<T>,
    eps_dot: &Epsilon<T>,
) -> Vector6<T> {
    let v = Vector3::new(nu[0], nu[1], nu[2]);
    let w = Vector3::new(nu[3], nu[4], nu[5]);
    let r_b = p.r_b();
    let u_b = v + w.cross(&r_b);
    let cor = w.cross(&eps_dot.p) * (p.m_p() * lift::<T>(2.0));
    let f = u_b * eps_dot.b + cor;
    let m = r_b.cross(&u_b) * eps_dot.b + eps.p.cross(&cor);
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// Linear momentum $l$ and angular momentum $h_o$ about the COB of hull + battery + water, in
/// body coordinates (the independent reference the tests differentiate):
///
/// $$ l = \sum_i m_i (v + \omega\wedge r_i + \dot r_i),\qquad
///    h_o = \sum_i r_i \wedge m_i(v + \omega\wedge r_i + \dot r_i) + \sum_i I_i\,\omega $$
///
/// evaluated body by body (not through $M_{RB}$), with $\dot r_i = \dot\epsilon_p$ for the
/// battery and $0$ for the hull and the water.
///
/// **Modelling assumption shared with the model:** ballast water is exchanged with fluid at
/// rest (its mass enters the momentum, no momentum flux), so the corrected $T\dot\epsilon$
/// carries $\dot\epsilon_b u_b$, $u_b = v + \omega\wedge r_b$. Under the other common convention
/// (water exchanged at the tank's velocity) the generalised force is smaller by
/// $\dot\epsilon_b(u_b, r_b\wedge u_b)$ — at most ≈ 0.04 N for the Fòlaga (0.020 kg/s, 2 m/s);
/// `crates/hauv-model/tests/general_body.rs` checks the energy balance of this convention and measures the gap.
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// let zero = Epsilon::zero();
/// let (l, h) = hauv_model::corrected::momentum(&*p, &nu, &eps, &zero);
/// // with the masses at rest in the body, (l, h) = M_RB ν
/// let mnu = hauv_model::corrected::mass_matrix(&*p, &eps) * nu;
/// assert!((l - mnu.fixed_rows::<3>(0)).norm() < 1e-12 && (h - mnu.fixed_rows::<3>(3)).norm() < 1e-12);
/// ```
pub fn momentum<T: Scalar>(
    p: &impl PhysicalParams<T>,
    nu: &Vector6<T>,
    eps: &Epsilon<T>,
    eps_dot: &Epsilon<T>,
) -> (Vector3<T>, Vector3<T>) {
    let v = Vector3::new(nu[0], nu[1], nu[2]);
    let w = Vector3::new(nu[3], nu[4], nu[5]);
    let m_h = p.m_s() - p.m_p();
    let lambda = p.lambda();
    // Hull: its mass m_h with first moment Λ and inertia I_s about o (which also holds the
    // battery's own centroidal inertia, a constant).
    let i_s = p.i_s();
    let l_hull = v * m_h + w.cross(&lambda);
    let h_hull = lambda.cross(&v) + i_s * w;
    // Battery: point mass at ε_p moving with ε̇_p.
    let m_p = p.m_p();
    let u_p = v + w.cross(&eps.p) + eps_dot.p;
    // Water: point mass ε_b at the fixed tank position.
    let r_b = p.r_b();
    let u_b = v + w.cross(&r_b);
    let l = l_hull + u_p * m_p + u_b * eps.b;
    let h = h_hull + eps.p.cross(&u_p) * m_p + r_b.cross(&u_b) * eps.b;
    (l, h)
}

/// The battery-acceleration term $F_m = (m_p\ddot\epsilon_p,\ \epsilon_p\wedge m_p\ddot\epsilon_p)$,
/// the only part of the exact rigid-body force the control-oriented model leaves out. It has
/// the structure of Eq. 20 with the lever arm $\epsilon_p$ in place of $r_g$.
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// let acc = Epsilon::new(Vector3::new(1e-3, 0.0, 0.0), 0.0);
/// let f = hauv_model::corrected::neglected_dynamics(&*p, &eps, &acc);
/// assert!((f[0] - p.m_p * 1e-3).abs() < 1e-15); // m_p ε̈_p
/// ```
pub fn neglected_dynamics<T: Scalar>(
    p: &impl PhysicalParams<T>,
    eps: &Epsilon<T>,
    eps_ddot: &Epsilon<T>,
) -> Vector6<T> {
    let f = eps_ddot.p * p.m_p();
    let mom = eps.p.cross(&f);
    Vector6::new(f.x, f.y, f.z, mom.x, mom.y, mom.z)
}
