//! The rigid body with time-varying mass and COG (Eq. 2–5), in two forms.

pub mod corrected;
pub mod printed;

use crate::mass::{Epsilon, cog_acceleration, cog_rate, mass_distribution};
use crate::params::VehicleParams;
use crate::scalar::Scalar;
use nalgebra::{Matrix6, SMatrix, Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// Which rigid-body model to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum ModelForm {
    /// Eq. 2, 3, 4, 5 exactly as printed (point-mass $I_o$, quasi-static $T$), and the neglected
    /// dynamics of Eq. 19–20 as printed. Exists to be checked.
    #[serde(rename = "printed")]
    AsPrinted,
    /// The physically consistent model of [`corrected`], used for simulation.
    #[default]
    #[serde(rename = "corrected")]
    Corrected,
}

impl std::str::FromStr for ModelForm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "printed" => Ok(ModelForm::AsPrinted),
            "corrected" => Ok(ModelForm::Corrected),
            _ => Err(format!("expected `printed` or `corrected`, found `{s}`")),
        }
    }
}

/// The rigid-body terms of Eq. 5: $M_{RB}(\epsilon)\dot\nu + C_{RB}(\nu,\epsilon)\nu +
/// T(\nu,\epsilon)\dot\epsilon = \tau$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody<T: Scalar> {
    /// $M_{RB}(\epsilon)$.
    pub m_rb: Matrix6<T>,
    /// $C_{RB}(\nu,\epsilon)$.
    pub c_rb: Matrix6<T>,
    /// $T(\nu,\epsilon)$, multiplying $(\dot\epsilon_p, \dot\epsilon_b)$.
    pub t: SMatrix<T, 6, 4>,
}

/// Evaluates the rigid-body terms of Eq. 5 in the chosen form.
///
/// # Example
/// ```
/// use hauv_model::{rigid_body, Epsilon, ModelForm, VehicleParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = VehicleParams::folaga();
/// let eps = Epsilon::new(Vector3::from(p.eps_p_mid), 0.5);
/// let nu = Vector6::new(1.0, 0.0, 0.1, 0.0, 0.02, 0.05);
/// let rb = rigid_body(&p, ModelForm::Corrected, &nu, &eps);
/// // Kirchhoff form: C_RB is skew-symmetric.
/// assert!((rb.c_rb + rb.c_rb.transpose()).norm() < 1e-12);
/// ```
pub fn rigid_body<T: Scalar>(
    p: &VehicleParams,
    form: ModelForm,
    nu: &Vector6<T>,
    eps: &Epsilon<T>,
) -> RigidBody<T> {
    match form {
        ModelForm::AsPrinted => RigidBody {
            m_rb: printed::mass_matrix_as_printed(p, eps),
            c_rb: printed::coriolis_as_printed(p, nu, eps),
            t: printed::actuation_as_printed(p, nu, eps),
        },
        ModelForm::Corrected => RigidBody {
            m_rb: corrected::mass_matrix(p, eps),
            c_rb: corrected::coriolis(p, nu, eps),
            t: corrected::actuation(p, nu, eps),
        },
    }
}

/// The paper's neglected dynamics, Eq. 19–20 as printed:
///
/// $$ f_m = m(\omega\wedge\dot r_g + \ddot r_g) + \dot m\,\dot r_g,\qquad
///    F_m = \begin{pmatrix} f_m \\ r_g^b\wedge f_m\end{pmatrix}. $$
///
/// $\dot r_g$, $\dot m$ come from Eq. 4 and $\ddot r_g$ from differentiating it again.
pub fn neglected_dynamics_as_printed<T: Scalar>(
    p: &VehicleParams,
    nu: &Vector6<T>,
    eps: &Epsilon<T>,
    eps_dot: &Epsilon<T>,
    eps_ddot: &Epsilon<T>,
) -> Vector6<T> {
    let md = mass_distribution(p, eps);
    let (rg_dot, m_dot) = cog_rate(p, eps, eps_dot);
    let rg_ddot = cog_acceleration(p, eps, eps_dot, eps_ddot);
    let w = Vector3::new(nu[3], nu[4], nu[5]);
    let f = (w.cross(&rg_dot) + rg_ddot) * md.m + rg_dot * m_dot;
    let mom = md.r_g.cross(&f);
    Vector6::new(f.x, f.y, f.z, mom.x, mom.y, mom.z)
}

/// The neglected dynamics $F_m$ of the chosen form: Eq. 19–20 as printed
/// ([`neglected_dynamics_as_printed`]) or the exact battery-acceleration term
/// ([`corrected::neglected_dynamics`]).
pub fn neglected_dynamics<T: Scalar>(
    p: &VehicleParams,
    form: ModelForm,
    nu: &Vector6<T>,
    eps: &Epsilon<T>,
    eps_dot: &Epsilon<T>,
    eps_ddot: &Epsilon<T>,
) -> Vector6<T> {
    match form {
        ModelForm::AsPrinted => neglected_dynamics_as_printed(p, nu, eps, eps_dot, eps_ddot),
        ModelForm::Corrected => corrected::neglected_dynamics(p, eps, eps_ddot),
    }
}
