//! The control-oriented model of Eq. 6–7, assembled term by term.

use crate::error::ModelError;
use crate::hydro::{coriolis_added_mass, coriolis_from_mass, damping};
use crate::kinematics::{rotation_and_jacobian, rotation_and_kinematics_with_rates};
use crate::mass::{Epsilon, MassDistribution, mass_distribution};
use crate::params::PhysicalParams;
use crate::restoring::restoring_forces_from;
use crate::rigid_body::{ModelForm, RigidBody, corrected, rigid_body};
use crate::scalar::Scalar;
use nalgebra::{Cholesky, Matrix3, Matrix6, Vector6};

/// Every term of Eq. 6–7 at one state:
///
/// $$ M(\epsilon)\dot\nu + C(\nu,\epsilon)\nu + D(\nu)\nu + g(\eta,\epsilon) +
///    T(\nu,\epsilon)\dot\epsilon + d = \tau,\qquad \dot\eta = J(\eta)\nu $$
///
/// with $M = M_{RB} + M_A$ and $C = C_{RB} + C_A$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelTerms<T: Scalar> {
    /// $M_{RB}$, $C_{RB}$, $T$ (Eq. 5).
    pub rigid: RigidBody<T>,
    /// Added mass $M_A$.
    pub m_a: Matrix6<T>,
    /// Added-mass Coriolis $C_A(\nu)$.
    pub c_a: Matrix6<T>,
    /// Damping $D(\nu)$.
    pub d: Matrix6<T>,
    /// Restoring forces $g(\eta,\epsilon)$.
    pub g: Vector6<T>,
    /// $J(\eta)$ (Eq. 7).
    pub j: Matrix6<T>,
    /// Mass, COG and inertia at $\epsilon$.
    pub mass: MassDistribution<T>,
}

impl<T: Scalar> ModelTerms<T> {
    /// $M(\epsilon) = M_{RB}(\epsilon) + M_A$.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Epsilon, ModelForm, ValidParams, model_terms};
    /// use nalgebra::{Vector3, Vector6};
    /// let p = ValidParams::folaga();
    /// let (eta, nu) = (Vector6::new(0.0, 0.0, 5.0, 0.1, -0.1, 0.5), Vector6::new(1.0, 0.1, 0.0, 0.0, 0.05, 0.1));
    /// let eps = Epsilon::new(Vector3::from(p.eps_p_mid), 0.5);
    /// let t = model_terms(&*p, ModelForm::Corrected, &eta, &nu, &eps).unwrap();
    /// assert_eq!(t.mass_matrix(), t.rigid.m_rb + t.m_a);
    /// ```
    pub fn mass_matrix(&self) -> Matrix6<T> {
        self.rigid.m_rb + self.m_a
    }
    /// $C(\nu,\epsilon) = C_{RB}(\nu,\epsilon) + C_A(\nu)$.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Epsilon, ModelForm, ValidParams, model_terms};
    /// use nalgebra::{Vector3, Vector6};
    /// let p = ValidParams::folaga();
    /// let (eta, nu) = (Vector6::new(0.0, 0.0, 5.0, 0.1, -0.1, 0.5), Vector6::new(1.0, 0.1, 0.0, 0.0, 0.05, 0.1));
    /// let eps = Epsilon::new(Vector3::from(p.eps_p_mid), 0.5);
    /// let t = model_terms(&*p, ModelForm::Corrected, &eta, &nu, &eps).unwrap();
    /// let c = t.coriolis();
    /// assert!((c + c.transpose()).norm() < 1e-13); // both parts skew-symmetric in the corrected form
    /// ```
    pub fn coriolis(&self) -> Matrix6<T> {
        self.rigid.c_rb + self.c_a
    }

    /// Checks that every term is finite (an extreme state or parameter set can overflow
    /// $C(\nu)\nu$ or $D(\nu)$ even when each input is finite); the error names the term.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Epsilon, ModelForm, ValidParams, model_terms};
    /// use nalgebra::{Vector3, Vector6};
    /// let p = ValidParams::folaga();
    /// let (eta, nu) = (Vector6::new(0.0, 0.0, 5.0, 0.1, -0.1, 0.5), Vector6::new(1.0, 0.1, 0.0, 0.0, 0.05, 0.1));
    /// let eps = Epsilon::new(Vector3::from(p.eps_p_mid), 0.5);
    /// let t = model_terms(&*p, ModelForm::Corrected, &eta, &nu, &eps).unwrap();
    /// assert!(t.check_finite().is_ok());
    /// ```
    pub fn check_finite(&self) -> Result<(), ModelError> {
        let terms: [(&'static str, &[T]); 9] = [
            ("M_RB", self.rigid.m_rb.as_slice()),
            ("C_RB", self.rigid.c_rb.as_slice()),
            ("T", self.rigid.t.as_slice()),
            ("M_A", self.m_a.as_slice()),
            ("C_A", self.c_a.as_slice()),
            ("D", self.d.as_slice()),
            ("g", self.g.as_slice()),
            ("J", self.j.as_slice()),
            ("r_g", self.mass.r_g.as_slice()),
        ];
        for (what, xs) in terms {
            if !xs.iter().all(|x| x.is_finite()) || !self.mass.m.is_finite() {
                return Err(ModelError::NonFinite { what });
            }
        }
        Ok(())
    }
}

/// Evaluates every term of Eq. 6–7 at $(\eta, \nu, \epsilon)$ in the chosen form.
///
/// # Example
/// ```
/// use hauv_model::{model_terms, Epsilon, ModelForm, VehicleParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = VehicleParams::folaga();
/// let eps = Epsilon::new(Vector3::from(p.eps_p_mid), 0.5);
/// let eta = Vector6::new(10.0, 5.0, 20.0, 0.0, 0.1, 0.3);
/// let nu = Vector6::new(1.2, 0.0, 0.05, 0.0, 0.0, 0.01);
/// let terms = model_terms(&p, ModelForm::Corrected, &eta, &nu, &eps).unwrap();
/// assert!(terms.mass_matrix().cholesky().is_some());
/// ```
pub fn model_terms<T: Scalar>(
    p: &impl PhysicalParams<T>,
    form: ModelForm,
    eta: &Vector6<T>,
    nu: &Vector6<T>,
    eps: &Epsilon<T>,
) -> Result<ModelTerms<T>, ModelError> {
    // R(η) with J(η), and the mass distribution, each computed once and shared by the terms
    // that read them (the same values `rigid_body` and `restoring_forces` compute on their own)
    let (r, j) = rotation_and_jacobian(eta)?;
    Ok(terms_at(p, form, &r, j, nu, eps))
}

/// $(\text{terms}, J^{-1}, \frac{d}{dt}J^{-1})$, as returned by [`model_terms_with_rates`].
pub type TermsWithRates<T> = (ModelTerms<T>, Matrix6<T>, Matrix6<T>);

/// [`model_terms`] with $J^{-1}(\eta)$ and $\frac{d}{dt}J^{-1}$ along $\dot\eta = J\nu$, all
/// from one evaluation of the sines and cosines
/// ([`crate::rotation_and_kinematics_with_rates`]): what the backstepping law of Sec. IV reads
/// at every sample. Bit for bit [`model_terms`] and [`crate::kinematics_with_rates`].
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ModelForm, ValidParams, kinematics_with_rates, model_terms, model_terms_with_rates};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let (eta, nu) = (Vector6::new(0.0, 0.0, 5.0, 0.1, -0.1, 0.5), Vector6::new(1.0, 0.1, 0.0, 0.0, 0.05, 0.1));
/// let eps = Epsilon::new(Vector3::from(p.eps_p_mid), 0.5);
/// let (t, j_inv, j_inv_dot) = model_terms_with_rates(&*p, ModelForm::Corrected, &eta, &nu, &eps).unwrap();
/// assert_eq!(t, model_terms(&*p, ModelForm::Corrected, &eta, &nu, &eps).unwrap());
/// assert_eq!((t.j, j_inv, j_inv_dot), kinematics_with_rates(&eta, &nu).unwrap());
/// ```
pub fn model_terms_with_rates<T: Scalar>(
    p: &impl PhysicalParams<T>,
    form: ModelForm,
    eta: &Vector6<T>,
    nu: &Vector6<T>,
    eps: &Epsilon<T>,
) -> Result<TermsWithRates<T>, ModelError> {
    let (r, (j, j_inv, j_inv_dot)) = rotation_and_kinematics_with_rates(eta, nu)?;
    Ok((terms_at(p, form, &r, j, nu, eps), j_inv, j_inv_dot))
}

/// The terms of [`model_terms`] at a given $R_b^n$ and $J(\eta)$.
#[inline(always)]
fn terms_at<T: Scalar>(
    p: &impl PhysicalParams<T>,
    form: ModelForm,
    r: &Matrix3<T>,
    j: Matrix6<T>,
    nu: &Vector6<T>,
    eps: &Epsilon<T>,
) -> ModelTerms<T> {
    let mass = mass_distribution(p, eps);
    let rigid = match form {
        ModelForm::Corrected => {
            let m_rb = corrected::mass_matrix_from(&mass);
            RigidBody {
                m_rb,
                c_rb: coriolis_from_mass(&m_rb, nu),
                t: corrected::actuation(p, nu, eps),
            }
        }
        ModelForm::AsPrinted => rigid_body(p, form, nu, eps),
    };
    let m_a = p.m_a();
    ModelTerms {
        rigid,
        c_a: coriolis_added_mass(&m_a, nu),
        m_a,
        d: damping(p, nu),
        g: restoring_forces_from(p, r, &mass),
        j,
        mass,
    }
}

/// Solves Eq. 6 for $\dot\nu$ by a Cholesky factorisation of $M(\epsilon)$ (no inverse is formed):
///
/// $$ M(\epsilon)\dot\nu = \tau - C\nu - D\nu - g - T\dot\epsilon - d $$
///
/// A result that is not finite (the forces overflowed) is [`ModelError::NonFinite`], never a
/// NaN or ∞ returned as a solution.
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ModelForm, ValidParams, model_terms};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let (eta, nu) = (Vector6::new(0.0, 0.0, 5.0, 0.1, -0.1, 0.5), Vector6::new(1.0, 0.1, 0.0, 0.0, 0.05, 0.1));
/// let eps = Epsilon::new(Vector3::from(p.eps_p_mid), 0.5);
/// let t = model_terms(&*p, ModelForm::Corrected, &eta, &nu, &eps).unwrap();
/// use hauv_model::solve_nu_dot;
/// let tau = Vector6::new(5.0, 0.0, 0.0, 0.0, 0.0, 0.0);
/// let nu_dot = solve_nu_dot(&t, &nu, &eps, &Epsilon::zero(), &tau, &Vector6::zeros()).unwrap();
/// // it satisfies Eq. 6
/// let lhs = t.mass_matrix() * nu_dot + t.coriolis() * nu + t.d * nu + t.g;
/// assert!((lhs - tau).norm() < 1e-12);
/// ```
pub fn solve_nu_dot<T: Scalar>(
    terms: &ModelTerms<T>,
    nu: &Vector6<T>,
    eps: &Epsilon<T>,
    eps_dot: &Epsilon<T>,
    tau: &Vector6<T>,
    d: &Vector6<T>,
) -> Result<Vector6<T>, ModelError> {
    let rhs = tau
        - terms.coriolis() * nu
        - terms.d * nu
        - terms.g
        - terms.rigid.t * eps_dot.stacked()
        - d;
    if !rhs.iter().all(|x| x.is_finite()) {
        return Err(ModelError::NonFinite {
            what: "the forces of Eq. 6 (overflow)",
        });
    }
    let chol = Cholesky::new(terms.mass_matrix()).ok_or_else(|| not_positive_definite(eps))?;
    let nu_dot = chol.solve(&rhs);
    if !nu_dot.iter().all(|x| x.is_finite()) {
        return Err(ModelError::NonFinite {
            what: "ν̇ of Eq. 6 (overflow)",
        });
    }
    Ok(nu_dot)
}

pub(crate) fn not_positive_definite<T: Scalar>(eps: &Epsilon<T>) -> ModelError {
    let f = |x: T| nalgebra::try_convert(x).unwrap_or(f64::NAN);
    ModelError::MassMatrixNotPositiveDefinite {
        eps_p: [f(eps.p.x), f(eps.p.y), f(eps.p.z)],
        eps_b: f(eps.b),
    }
}
