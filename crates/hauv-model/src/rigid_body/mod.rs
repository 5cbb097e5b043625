//! The rigid body with time-varying mass and COG (Eq. 2–5), in two forms.

pub mod corrected;
pub mod printed;

use crate::mass::{Epsilon, cog_acceleration, cog_rate, mass_distribution};
use crate::params::PhysicalParams;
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
    p: &impl PhysicalParams<T>,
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
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// use hauv_model::neglected_dynamics_as_printed;
/// let still = Epsilon::zero();
/// assert_eq!(neglected_dynamics_as_printed(&*p, &nu, &eps, &still, &still).norm(), 0.0);
/// ```
pub fn neglected_dynamics_as_printed<T: Scalar>(
    p: &impl PhysicalParams<T>,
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
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams};
/// use nalgebra::{Vector3, Vector6};
/// let p = ValidParams::folaga();
/// let eps = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.6);
/// let nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.1, -0.2);
/// use hauv_model::{ModelForm, corrected, neglected_dynamics};
/// let (d, a) = (Epsilon::new(Vector3::new(1e-3, 0.0, 0.0), 0.01), Epsilon::new(Vector3::new(1e-4, 0.0, 0.0), 0.0));
/// let f = neglected_dynamics(&*p, ModelForm::Corrected, &nu, &eps, &d, &a);
/// assert_eq!(f, corrected::neglected_dynamics(&*p, &eps, &a));
/// ```
pub fn neglected_dynamics<T: Scalar>(
    p: &impl PhysicalParams<T>,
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

/// $\dot M_{RB} = \frac{\partial M_{RB}}{\partial\epsilon}\dot\epsilon$ in closed form, for
/// either form — the term the Lyapunov argument of Sec. IV keeps as
/// $\tfrac12 z_2^T\dot M z_2$ (claim `eq11` of `hauv verify`).
///
/// Corrected: $M_{RB}$ is linear in $(m, c, I_o)$ with $c = m r_g$, so
/// $\dot M_{RB} = M_{RB}(\dot m, \dot c, \dot I_o)$ with $\dot m = \dot\epsilon_b$,
/// $\dot c = \Upsilon(\dot\epsilon)$ and
/// $\dot I_o = -m_p(S(\dot\epsilon_p)S(\epsilon_p) + S(\epsilon_p)S(\dot\epsilon_p)) - \dot\epsilon_b S(r_b)^2$.
/// As printed: the lower-right block $-S(c)^2/m$ gives
/// $-(S(\dot c)S(c) + S(c)S(\dot c))/m + \dot m\,S(c)^2/m^2$.
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ModelForm, VehicleParams, mass_matrix_rate};
/// use nalgebra::Vector3;
/// let p = VehicleParams::folaga();
/// let eps = Epsilon::new(Vector3::from(p.eps_p_mid), 0.5);
/// let still = mass_matrix_rate(&p, ModelForm::Corrected, &eps, &Epsilon::zero());
/// assert_eq!(still.norm(), 0.0);
/// let pumping = Epsilon::new(Vector3::zeros(), 0.02);
/// let m_dot = mass_matrix_rate(&p, ModelForm::Corrected, &eps, &pumping);
/// assert!((m_dot[(0, 0)] - 0.02).abs() < 1e-15); // ṁ = ε̇_b
/// ```
pub fn mass_matrix_rate<T: Scalar>(
    p: &impl PhysicalParams<T>,
    form: ModelForm,
    eps: &Epsilon<T>,
    eps_dot: &Epsilon<T>,
) -> Matrix6<T> {
    use crate::kinematics::skew;
    use crate::mass::upsilon;
    let m_dot = eps_dot.b;
    let c_dot = upsilon(p, eps_dot);
    match form {
        ModelForm::Corrected => {
            let sp = skew(&eps.p);
            let spd = skew(&eps_dot.p);
            let sb = skew(&p.r_b());
            let i_dot = -(spd * sp + sp * spd) * p.m_p() - sb * sb * m_dot;
            corrected::mass_matrix_from(&crate::mass::MassDistribution {
                m: m_dot,
                first_moment: c_dot,
                r_g: Vector3::zeros(),
                i_o: i_dot,
            })
        }
        ModelForm::AsPrinted => {
            let md = mass_distribution(p, eps);
            let s = skew(&md.first_moment);
            let sd = skew(&c_dot);
            let lower = -(sd * s + s * sd) / md.m + s * s * (m_dot / (md.m * md.m));
            let mut out = Matrix6::zeros();
            out.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&(nalgebra::Matrix3::identity() * m_dot));
            out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-sd));
            out.fixed_view_mut::<3, 3>(3, 0).copy_from(&sd);
            out.fixed_view_mut::<3, 3>(3, 3).copy_from(&lower);
            out
        }
    }
}
