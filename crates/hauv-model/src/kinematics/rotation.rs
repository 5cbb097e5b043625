//! Frames: the rotation $R_b^n$ (ZYX Euler angles) and the kinematic map $J(\eta)$ of Eq. 7.

use crate::error::ModelError;
use crate::scalar::{Scalar, lift};
use nalgebra::{Matrix3, Matrix6, Vector6};

/// Smallest $|\cos\theta|$ accepted by [`jacobian`] and [`jacobian_inverse`].
///
/// $J(\eta)$ contains $\tan\theta$ and $1/\cos\theta$; Assumption 3 asks $\det J(\eta) \ne 0$, which
/// fails at $\theta = \pm 90°$. Below this margin ($|\theta| > 89.94°$) the entries exceed $10^3$ and
/// a step of an integrator is meaningless, so the functions return
/// [`ModelError::PitchSingularity`] instead of huge numbers or NaN.
pub const MIN_COS_PITCH: f64 = 1e-3;

/// Rotation from body to NED, $R_b^n = R_z(\psi) R_y(\theta) R_x(\phi)$, with
/// $\eta = (x, y, z, \phi, \theta, \psi)$, so that $v^n = R_b^n v^b$ (Section II).
///
/// # Example
/// ```
/// use hauv_model::rotation_body_to_ned;
/// use nalgebra::Vector6;
/// let r = rotation_body_to_ned(&Vector6::new(0.0, 0.0, 0.0, 0.1, -0.2, 2.0));
/// assert!((r.transpose() * r - nalgebra::Matrix3::identity()).norm() < 1e-15);
/// ```
pub fn rotation_body_to_ned<T: Scalar>(eta: &Vector6<T>) -> Matrix3<T> {
    let (sphi, cphi) = eta[3].sin_cos();
    let (sth, cth) = eta[4].sin_cos();
    let (spsi, cpsi) = eta[5].sin_cos();
    rotation_from_trig(sphi, cphi, sth, cth, spsi, cpsi)
}

/// $R_z(\psi)R_y(\theta)R_x(\phi)$ from the sines and cosines of the three angles.
fn rotation_from_trig<T: Scalar>(sphi: T, cphi: T, sth: T, cth: T, spsi: T, cpsi: T) -> Matrix3<T> {
    Matrix3::new(
        cpsi * cth,
        -spsi * cphi + cpsi * sth * sphi,
        spsi * sphi + cpsi * cphi * sth,
        spsi * cth,
        cpsi * cphi + sphi * sth * spsi,
        -cpsi * sphi + sth * spsi * cphi,
        -sth,
        cth * sphi,
        cth * cphi,
    )
}

fn check_pitch<T: Scalar>(eta: &Vector6<T>) -> Result<T, ModelError> {
    let cth = eta[4].cos();
    // The margin is a floating-point concern: a scalar without a real value (hauv-verify's
    // exact mode, over a finite field) has none to check, and a zero cos θ shows there as a
    // division by zero.
    let near_zero = nalgebra::try_convert::<T, f64>(cth).is_some_and(|x| x.abs() < MIN_COS_PITCH);
    if near_zero || !cth.is_finite() {
        let theta: f64 = nalgebra::try_convert(eta[4]).unwrap_or(f64::NAN);
        return Err(ModelError::PitchSingularity { theta });
    }
    Ok(cth)
}

/// $R_b^n$ and $J(\eta)$ from one evaluation of the six sines and cosines (the plant's hot
/// path needs both).
///
/// # Example
/// ```
/// use hauv_model::{jacobian, rotation_and_jacobian, rotation_body_to_ned};
/// use nalgebra::Vector6;
/// let eta = Vector6::new(0.0, 0.0, 5.0, 0.1, -0.2, 1.0);
/// let (r, j) = rotation_and_jacobian(&eta).unwrap();
/// assert_eq!(r, rotation_body_to_ned(&eta));
/// assert_eq!(j, jacobian(&eta).unwrap());
/// ```
pub fn rotation_and_jacobian<T: Scalar>(
    eta: &Vector6<T>,
) -> Result<(Matrix3<T>, Matrix6<T>), ModelError> {
    let cth = check_pitch(eta)?;
    let (sphi, cphi) = eta[3].sin_cos();
    let sth = eta[4].sin();
    let (spsi, cpsi) = eta[5].sin_cos();
    let r = rotation_from_trig(sphi, cphi, sth, cth, spsi, cpsi);
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    j.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&euler_rate_map(sphi, cphi, sth / cth, cth));
    Ok((r, j))
}

/// Euler-angle rate map $T_\Theta$ with $\dot\Theta = T_\Theta(\Theta)\,\omega^b$.
fn euler_rate_map<T: Scalar>(sphi: T, cphi: T, tth: T, cth: T) -> Matrix3<T> {
    let (z, o) = (lift::<T>(0.0), lift::<T>(1.0));
    Matrix3::new(
        o,
        sphi * tth,
        cphi * tth,
        z,
        cphi,
        -sphi,
        z,
        sphi / cth,
        cphi / cth,
    )
}

/// The kinematic transformation of Eq. 7, $\dot\eta = J(\eta)\,\nu$:
///
/// $$ J(\eta) = \begin{pmatrix} R_b^n(\Theta) & 0 \\ 0 & T_\Theta(\Theta) \end{pmatrix},\qquad
///    T_\Theta = \begin{pmatrix} 1 & s_\phi t_\theta & c_\phi t_\theta \\ 0 & c_\phi & -s_\phi \\
///    0 & s_\phi / c_\theta & c_\phi / c_\theta \end{pmatrix} $$
///
/// as in Fossen \[7\]. Returns [`ModelError::PitchSingularity`] when $|\cos\theta| <$
/// [`MIN_COS_PITCH`] (Assumption 3 violated).
///
/// # Example
/// ```
/// use hauv_model::{ModelError, jacobian};
/// use nalgebra::Vector6;
/// // heading east at 1 m/s surge: the position moves east
/// let eta = Vector6::new(0.0, 0.0, 5.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2);
/// let eta_dot = jacobian(&eta).unwrap() * Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
/// assert!(eta_dot[0].abs() < 1e-15 && (eta_dot[1] - 1.0).abs() < 1e-15);
/// // straight down is the Euler singularity: an error, not NaN
/// let down = Vector6::new(0.0, 0.0, 5.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0);
/// assert!(matches!(jacobian(&down), Err(ModelError::PitchSingularity { .. })));
/// ```
pub fn jacobian<T: Scalar>(eta: &Vector6<T>) -> Result<Matrix6<T>, ModelError> {
    Ok(rotation_and_jacobian(eta)?.1)
}

/// The closed-form inverse $J^{-1}(\eta) = \mathrm{diag}\big((R_b^n)^T,\ T_\Theta^{-1}\big)$ with
///
/// $$ T_\Theta^{-1} = \begin{pmatrix} 1 & 0 & -s_\theta \\ 0 & c_\phi & s_\phi c_\theta \\
///    0 & -s_\phi & c_\phi c_\theta \end{pmatrix}. $$
///
/// $T_\Theta^{-1}$ itself is regular everywhere, but its inverse is not, so the same
/// [`ModelError::PitchSingularity`] guard applies: near $\theta = \pm 90°$ a velocity computed
/// through $J^{-1}$ cannot be mapped back.
///
/// # Example
/// ```
/// use hauv_model::{jacobian, jacobian_inverse};
/// use nalgebra::{Matrix6, Vector6};
/// let eta = Vector6::new(1.0, 2.0, 5.0, 0.3, -0.4, 2.0);
/// let j = jacobian(&eta).unwrap();
/// assert!((jacobian_inverse(&eta).unwrap() * j - Matrix6::identity()).norm() < 1e-14);
/// ```
pub fn jacobian_inverse<T: Scalar>(eta: &Vector6<T>) -> Result<Matrix6<T>, ModelError> {
    let cth = check_pitch(eta)?;
    let (sphi, cphi) = eta[3].sin_cos();
    let sth = eta[4].sin();
    let (z, o) = (lift::<T>(0.0), lift::<T>(1.0));
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&rotation_body_to_ned(eta).transpose());
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&Matrix3::new(
        o,
        z,
        -sth,
        z,
        cphi,
        sphi * cth,
        z,
        -sphi,
        cphi * cth,
    ));
    Ok(j)
}

/// The time derivative of $J^{-1}(\eta)$ along $\dot\eta = J(\eta)\nu$:
///
/// $$ \tfrac{d}{dt}J^{-1} = \mathrm{diag}\Big(-S(\omega)(R_b^n)^T,\ \tfrac{d}{dt}T_\Theta^{-1}\Big),\quad
///    \tfrac{d}{dt}T_\Theta^{-1} = \begin{pmatrix} 0 & 0 & -c_\theta\dot\theta \\
///    0 & -s_\phi\dot\phi & c_\phi c_\theta\dot\phi - s_\phi s_\theta\dot\theta \\
///    0 & -c_\phi\dot\phi & -s_\phi c_\theta\dot\phi - c_\phi s_\theta\dot\theta \end{pmatrix} $$
///
/// with $\dot\Theta = T_\Theta\omega$. Needed by $\dot\alpha$ of the backstepping controller
/// (Sec. IV); checked against dual numbers in the tests.
///
/// # Example
/// ```
/// use hauv_model::{jacobian, jacobian_inverse, jacobian_inverse_rate};
/// use nalgebra::Vector6;
/// use num_dual::Dual64;
/// // against the exact derivative of J⁻¹(η(t)) along η̇ = Jν, by dual numbers
/// let (eta, nu) = (Vector6::new(0.0, 0.0, 5.0, 0.3, -0.4, 2.0), Vector6::new(1.0, 0.1, 0.0, 0.05, -0.1, 0.2));
/// let eta_dot = jacobian(&eta).unwrap() * nu;
/// let eta_d = Vector6::from_fn(|i, _| Dual64::new(eta[i], eta_dot[i]));
/// let exact = jacobian_inverse(&eta_d).unwrap().map(|x| x.eps);
/// assert!((jacobian_inverse_rate(&eta, &nu).unwrap() - exact).norm() < 1e-14);
/// ```
pub fn jacobian_inverse_rate<T: Scalar>(
    eta: &Vector6<T>,
    nu: &Vector6<T>,
) -> Result<Matrix6<T>, ModelError> {
    Ok(kinematics_with_rates(eta, nu)?.2)
}

/// $(J, J^{-1}, \frac{d}{dt}J^{-1})$, as returned by [`kinematics_with_rates`].
pub type KinematicsWithRates<T> = (Matrix6<T>, Matrix6<T>, Matrix6<T>);

/// $J(\eta)$, $J^{-1}(\eta)$ and $\frac{d}{dt}J^{-1}$ from one evaluation of the sines and
/// cosines (the controller needs all three at every sample).
///
/// # Example
/// ```
/// use hauv_model::{jacobian, jacobian_inverse, jacobian_inverse_rate, kinematics_with_rates};
/// use nalgebra::Vector6;
/// let (eta, nu) = (Vector6::new(0.0, 0.0, 5.0, 0.3, -0.4, 2.0), Vector6::new(1.0, 0.0, 0.0, 0.0, 0.1, 0.0));
/// let (j, j_inv, j_inv_dot) = kinematics_with_rates(&eta, &nu).unwrap();
/// assert_eq!(j, jacobian(&eta).unwrap());
/// assert!((j_inv - jacobian_inverse(&eta).unwrap()).norm() < 1e-15);
/// assert!((j_inv_dot - jacobian_inverse_rate(&eta, &nu).unwrap()).norm() < 1e-15);
/// ```
pub fn kinematics_with_rates<T: Scalar>(
    eta: &Vector6<T>,
    nu: &Vector6<T>,
) -> Result<KinematicsWithRates<T>, ModelError> {
    Ok(rotation_and_kinematics_with_rates(eta, nu)?.1)
}

/// $R_b^n$ with [`kinematics_with_rates`]' $(J, J^{-1}, \frac{d}{dt}J^{-1})$, from the same one
/// evaluation of the sines and cosines: what the backstepping law reads (its model's restoring
/// forces need $R_b^n$), bit for bit what [`rotation_body_to_ned`] and
/// [`kinematics_with_rates`] return.
///
/// # Example
/// ```
/// use hauv_model::{jacobian, rotation_and_kinematics_with_rates, rotation_body_to_ned};
/// use nalgebra::Vector6;
/// let (eta, nu) = (Vector6::new(0.0, 0.0, 5.0, 0.3, -0.4, 2.0), Vector6::new(1.0, 0.0, 0.0, 0.0, 0.1, 0.0));
/// let (r, (j, _, _)) = rotation_and_kinematics_with_rates(&eta, &nu).unwrap();
/// // each against a function that evaluates its own sines and cosines
/// assert_eq!(r, rotation_body_to_ned(&eta));
/// assert_eq!(j, jacobian(&eta).unwrap());
/// ```
pub fn rotation_and_kinematics_with_rates<T: Scalar>(
    eta: &Vector6<T>,
    nu: &Vector6<T>,
) -> Result<(Matrix3<T>, KinematicsWithRates<T>), ModelError> {
    let cth = check_pitch(eta)?;
    let (sphi, cphi) = eta[3].sin_cos();
    let sth = eta[4].sin();
    let (spsi, cpsi) = eta[5].sin_cos();
    let r = rotation_from_trig(sphi, cphi, sth, cth, spsi, cpsi);
    let t_theta = euler_rate_map(sphi, cphi, sth / cth, cth);
    let (z, o) = (lift::<T>(0.0), lift::<T>(1.0));
    let t_inv = Matrix3::new(o, z, -sth, z, cphi, sphi * cth, z, -sphi, cphi * cth);
    let w = nalgebra::Vector3::new(nu[3], nu[4], nu[5]);
    let theta_dot = t_theta * w;
    let (pd, td) = (theta_dot[0], theta_dot[1]);
    let t_inv_dot = Matrix3::new(
        z,
        z,
        -cth * td,
        z,
        -sphi * pd,
        cphi * cth * pd - sphi * sth * td,
        z,
        -cphi * pd,
        -sphi * cth * pd - cphi * sth * td,
    );
    let rt = r.transpose();
    let block = |a: &Matrix3<T>, b: &Matrix3<T>| {
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(b);
        m
    };
    let kinematics = (
        block(&r, &t_theta),
        block(&rt, &t_inv),
        block(&(-crate::kinematics::skew(&w) * rt), &t_inv_dot),
    );
    Ok((r, kinematics))
}

/// $Mv$ for a block-diagonal $M = \mathrm{diag}(A, B)$ ($3\times3$ blocks: $J$, $J^{-1}$,
/// $\frac{d}{dt}J^{-1}$, $J^T$): the two $3\times3$ products, half the multiplications of
/// the $6\times6$ one. Each entry is the same sum in the same order as nalgebra's `M * v`
/// without the terms of the zero blocks, so for finite $M$ and $v$ it is that product's value
/// (an exact zero added changes no nonzero sum; it can only turn a $-0$ entry into $+0$).
/// The off-diagonal blocks are not read.
///
/// # Example
/// ```
/// use hauv_model::{block_diagonal_mul, jacobian};
/// use nalgebra::Vector6;
/// let j = jacobian(&Vector6::new(0.0, 0.0, 5.0, 0.3, -0.4, 2.0)).unwrap();
/// let nu = Vector6::new(1.0, 0.1, -0.2, 0.05, 0.1, -0.3);
/// assert_eq!(block_diagonal_mul(&j, &nu), j * nu);
/// ```
#[inline(always)]
pub fn block_diagonal_mul<T: Scalar>(m: &Matrix6<T>, v: &Vector6<T>) -> Vector6<T> {
    let a = m.fixed_view::<3, 3>(0, 0) * v.fixed_rows::<3>(0);
    let b = m.fixed_view::<3, 3>(3, 3) * v.fixed_rows::<3>(3);
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}
