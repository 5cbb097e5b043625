//! Mass distribution (Sec. III-C): $m(\epsilon)$, $\Upsilon(\epsilon)$, $r_g(\epsilon)$, the
//! inertia $I_o(\epsilon)$ and the map of Eq. 4.

use crate::kinematics::skew;
use crate::params::PhysicalParams;
use crate::scalar::{Scalar, lift};
use nalgebra::{Matrix3, Matrix4, Vector3};

/// The internal-mass state $\epsilon = (\epsilon_p^b, \epsilon_b)$, or its rate
/// $\dot\epsilon$, or its second rate $\ddot\epsilon$.
///
/// $\epsilon_p$ is the battery position in the body frame \[m\], $\epsilon_b$ the water mass in
/// the ballast tank \[kg\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Epsilon<T: Scalar> {
    /// Battery position $\epsilon_p^b$ (or its rate).
    pub p: Vector3<T>,
    /// Ballast water mass $\epsilon_b$ (or its rate).
    pub b: T,
}

impl<T: Scalar> Epsilon<T> {
    /// Builds $\epsilon$ from its parts.
    ///
    /// # Example
    /// ```
    /// use hauv_model::Epsilon;
    /// use nalgebra::Vector3;
    /// let e = Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.5);
    /// assert_eq!(e.stacked(), nalgebra::Vector4::new(0.01, 0.0, 0.02, 0.5));
    /// ```
    pub fn new(p: Vector3<T>, b: T) -> Self {
        Epsilon { p, b }
    }
    /// $\epsilon = 0$.
    ///
    /// # Example
    /// ```
    /// let z = hauv_model::Epsilon::<f64>::zero();
    /// assert_eq!((z.p.norm(), z.b), (0.0, 0.0));
    /// ```
    pub fn zero() -> Self {
        Epsilon {
            p: Vector3::zeros(),
            b: lift(0.0),
        }
    }
    /// Stacked as the 4-vector $(\epsilon_p, \epsilon_b)$ that $T(\nu,\epsilon)$ multiplies.
    ///
    /// # Example
    /// ```
    /// use hauv_model::Epsilon;
    /// let e = Epsilon::new(nalgebra::Vector3::new(1.0, 2.0, 3.0), 4.0);
    /// assert_eq!(e.stacked().as_slice(), &[1.0, 2.0, 3.0, 4.0]);
    /// ```
    pub fn stacked(&self) -> nalgebra::Vector4<T> {
        nalgebra::Vector4::new(self.p.x, self.p.y, self.p.z, self.b)
    }
}

/// Mass, first moment, COG and inertia about the COB at one $\epsilon$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassDistribution<T: Scalar> {
    /// $m = m_s + \epsilon_b$.
    pub m: T,
    /// First moment $m\,r_g = \Lambda + \Upsilon$, with $\Upsilon = \epsilon_b r_b + m_p\epsilon_p$.
    pub first_moment: Vector3<T>,
    /// Centre of gravity $r_g^b = (\Lambda + \Upsilon)/m$.
    pub r_g: Vector3<T>,
    /// Inertia about the COB of hull, battery and water:
    /// $I_o(\epsilon) = I_s - m_p S(\epsilon_p)^2 - \epsilon_b S(r_b)^2$.
    pub i_o: Matrix3<T>,
}

/// $\Upsilon = \epsilon_b r_b^b + m_p \epsilon_p^b$, the dynamic part of the first moment.
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams, upsilon};
/// use nalgebra::Vector3;
/// let p = ValidParams::folaga();
/// // 1 kg of water in the tank at r_b, the battery at the origin
/// let u = upsilon(&*p, &Epsilon::new(Vector3::zeros(), 1.0));
/// assert_eq!(u, Vector3::from(p.r_b));
/// ```
pub fn upsilon<T: Scalar>(p: &impl PhysicalParams<T>, eps: &Epsilon<T>) -> Vector3<T> {
    p.r_b() * eps.b + eps.p * p.m_p()
}

/// The mass distribution at $\epsilon$ (Sec. III and III-C).
///
/// $$ m = m_s + \epsilon_b,\qquad r_g^b = \frac{\Lambda + \Upsilon}{m},\qquad
///    I_o = I_s - m_p S(\epsilon_p)^2 - \epsilon_b S(r_b)^2 $$
///
/// # Example
/// ```
/// use hauv_model::{mass_distribution, Epsilon, VehicleParams};
/// let p = VehicleParams::folaga();
/// let eps = Epsilon::new(nalgebra::Vector3::from(p.eps_p_mid), p.eps_b_neutral());
/// let md = mass_distribution(&p, &eps);
/// assert!((md.m - 31.0).abs() < 1e-12);
/// assert!((md.r_g - nalgebra::Vector3::new(0.0, 0.0, 0.02)).norm() < 1e-12);
/// ```
pub fn mass_distribution<T: Scalar>(
    p: &impl PhysicalParams<T>,
    eps: &Epsilon<T>,
) -> MassDistribution<T> {
    let m = p.m_s() + eps.b;
    let first_moment = p.lambda() + upsilon(p, eps);
    let sp = skew(&eps.p);
    let i_s = p.i_s();
    let i_o = i_s - sp * sp * p.m_p() - p.skew_r_b_squared() * eps.b;
    MassDistribution {
        m,
        first_moment,
        r_g: first_moment / m,
        i_o,
    }
}

/// The map of Eq. 4 from $(\dot\epsilon_p, \dot\epsilon_b)$ to $(\dot r_g, \dot m)$:
///
/// $$ \begin{pmatrix}\dot r_g^b \\ \dot m\end{pmatrix} =
///    \begin{pmatrix} \frac{m_p}{m} I & \frac{1}{m}(r_b - r_g) \\ 0^T & 1 \end{pmatrix}
///    \begin{pmatrix}\dot\epsilon_p^b \\ \dot\epsilon_b\end{pmatrix} $$
///
/// It is the exact derivative of $r_g = (\Lambda + \Upsilon)/m$ (the test `eq4_is_exact`
/// checks it against dual numbers).
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams, cog_rate_map, mass_distribution};
/// use nalgebra::Vector3;
/// use num_dual::Dual64;
/// // Eq. 4 is the exact derivative of r_g(ε(t)): compare with dual numbers
/// let p = ValidParams::folaga();
/// let (e, e_dot) = (Epsilon::new(Vector3::new(0.01, 0.0, 0.02), 0.4), [0.003, 0.0, 0.0, 0.02]);
/// let ed = Epsilon::new(Vector3::from_fn(|i, _| Dual64::new(e.p[i], e_dot[i])), Dual64::new(e.b, e_dot[3]));
/// let exact = mass_distribution(&*p, &ed).r_g.map(|x| x.eps);
/// let rate = cog_rate_map(&*p, &e) * nalgebra::Vector4::from(e_dot);
/// assert!((rate.fixed_rows::<3>(0) - exact).norm() < 1e-15 && rate[3] == 0.02);
/// ```
pub fn cog_rate_map<T: Scalar>(p: &impl PhysicalParams<T>, eps: &Epsilon<T>) -> Matrix4<T> {
    let md = mass_distribution(p, eps);
    let k = p.m_p() / md.m;
    let d = (p.r_b() - md.r_g) / md.m;
    let (z, o) = (lift::<T>(0.0), lift::<T>(1.0));
    Matrix4::new(k, z, z, d.x, z, k, z, d.y, z, z, k, d.z, z, z, z, o)
}

/// $(\dot r_g, \dot m)$ from Eq. 4.
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams, cog_rate};
/// use nalgebra::Vector3;
/// let p = ValidParams::folaga();
/// let e = Epsilon::new(Vector3::from(p.eps_p_mid), p.eps_b_neutral());
/// // the battery forward at 1 mm/s moves the COG forward by m_p/m of that
/// let (rg_dot, m_dot) = cog_rate(&*p, &e, &Epsilon::new(Vector3::new(1e-3, 0.0, 0.0), 0.0));
/// assert!((rg_dot.x - 1e-3 * p.m_p / 31.0).abs() < 1e-15 && m_dot == 0.0);
/// ```
pub fn cog_rate<T: Scalar>(
    p: &impl PhysicalParams<T>,
    eps: &Epsilon<T>,
    eps_dot: &Epsilon<T>,
) -> (Vector3<T>, T) {
    let v = cog_rate_map(p, eps) * eps_dot.stacked();
    (Vector3::new(v.x, v.y, v.z), v.w)
}

/// $\ddot r_g$, differentiating $m\,r_g = \Lambda + \Upsilon$ twice:
/// $\ddot r_g = (\ddot\Upsilon - \ddot m\, r_g - 2\dot m\,\dot r_g)/m$.
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, ValidParams, cog_acceleration};
/// use nalgebra::Vector3;
/// let p = ValidParams::folaga();
/// let e = Epsilon::new(Vector3::from(p.eps_p_mid), p.eps_b_neutral());
/// let zero = Epsilon::zero();
/// // battery accelerating forward, nothing else moving: r̈_g = (m_p/m) ε̈_p
/// let a = cog_acceleration(&*p, &e, &zero, &Epsilon::new(Vector3::new(1e-4, 0.0, 0.0), 0.0));
/// assert!((a.x - 1e-4 * p.m_p / 31.0).abs() < 1e-17);
/// ```
pub fn cog_acceleration<T: Scalar>(
    p: &impl PhysicalParams<T>,
    eps: &Epsilon<T>,
    eps_dot: &Epsilon<T>,
    eps_ddot: &Epsilon<T>,
) -> Vector3<T> {
    let md = mass_distribution(p, eps);
    let (rg_dot, m_dot) = cog_rate(p, eps, eps_dot);
    let ups_ddot = upsilon(p, eps_ddot);
    (ups_ddot - md.r_g * eps_ddot.b - rg_dot * (m_dot + m_dot)) / md.m
}
