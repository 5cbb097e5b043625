//! Marine frames (NED world, FRD body; the paper's Sec. II) and ROS frames (ENU world, FLU
//! body; REP-103, REP-105), and the maps between them.
//!
//! Both maps are fixed rotations by 180°, so each is its own inverse and preserves norms and
//! cross products:
//!
//! $$T_{ne} = \begin{pmatrix}0&1&0\\1&0&0\\0&0&-1\end{pmatrix}\ (\text{NED}\leftrightarrow\text{ENU}),
//! \qquad T_{bf} = \operatorname{diag}(1,-1,-1)\ (\text{FRD}\leftrightarrow\text{FLU}).$$
//!
//! A world vector (position, NED velocity, a current) maps with $T_{ne}$, a body vector
//! (linear or angular velocity, force, torque: the blocks of $\nu$ and $\tau$) with $T_{bf}$,
//! and an attitude $R_b^n$ (body FRD to NED) to $R_{FLU}^{ENU} = T_{ne} R_b^n T_{bf}$. In ZYX
//! Euler angles that is $(\phi', \theta', \psi') = (\phi, -\theta, \pi/2 - \psi)$, the yaw
//! wrapped to $(-\pi, \pi]$. A covariance maps as $C' = T C T^\top$ with the block-diagonal $T$
//! of its vector.
//!
//! # Example
//! ```
//! use hauv_model::frames;
//! use nalgebra::Vector6;
//! // 10 m deep, heading north (ψ = 0), nose 0.1 rad up (θ = 0.1 in NED)
//! let eta = Vector6::new(3.0, 4.0, 10.0, 0.0, 0.1, 0.0);
//! let ros = frames::eta_ned_to_enu(&eta);
//! // ENU: x east = 4, y north = 3, z up = −10; the nose is up (pitch −0.1 about FLU's y,
//! // which points left) and the yaw is +90° (facing north, counter-clockwise from east)
//! assert_eq!([ros[0], ros[1], ros[2]], [4.0, 3.0, -10.0]);
//! assert!((ros[4] + 0.1).abs() < 1e-15 && (ros[5] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
//! ```

use crate::kinematics::rotation_body_to_ned;
use nalgebra::{Matrix3, Matrix6, Rotation3, UnitQuaternion, Vector3, Vector6};
use std::f64::consts::{FRAC_PI_2, PI};

/// $T_{ne}$: NED ↔ ENU for a world-frame vector (its own inverse).
///
/// # Example
/// ```
/// let t = hauv_model::frames::ned_enu();
/// assert_eq!(t * t, nalgebra::Matrix3::identity());
/// ```
pub fn ned_enu() -> Matrix3<f64> {
    Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0)
}

/// $T_{bf}$: FRD ↔ FLU for a body-frame vector (its own inverse).
///
/// # Example
/// ```
/// let t = hauv_model::frames::frd_flu();
/// assert_eq!(t * t, nalgebra::Matrix3::identity());
/// ```
pub fn frd_flu() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0))
}

/// A world vector (position, velocity, force in NED) in ENU, or back: $T_{ne} v$.
///
/// # Example
/// ```
/// let v = hauv_model::frames::world_ned_to_enu(&nalgebra::Vector3::new(1.0, 2.0, 3.0));
/// assert_eq!(v, nalgebra::Vector3::new(2.0, 1.0, -3.0));
/// ```
pub fn world_ned_to_enu(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v[1], v[0], -v[2])
}

/// A body vector (linear or angular velocity, force, torque in FRD) in FLU, or back:
/// $T_{bf} v$.
///
/// # Example
/// ```
/// let v = hauv_model::frames::body_frd_to_flu(&nalgebra::Vector3::new(1.0, 2.0, 3.0));
/// assert_eq!(v, nalgebra::Vector3::new(1.0, -2.0, -3.0));
/// ```
pub fn body_frd_to_flu(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v[0], -v[1], -v[2])
}

/// A body twist $\nu = (v, \omega)$ or wrench $\tau = (f, m)$ (FRD) in FLU, or back: each
/// 3-block by $T_{bf}$.
///
/// # Example
/// ```
/// let nu = nalgebra::Vector6::new(1.0, 0.1, 0.2, 0.01, 0.02, 0.03);
/// let flu = hauv_model::frames::twist_frd_to_flu(&nu);
/// assert_eq!(flu, nalgebra::Vector6::new(1.0, -0.1, -0.2, 0.01, -0.02, -0.03));
/// ```
pub fn twist_frd_to_flu(nu: &Vector6<f64>) -> Vector6<f64> {
    Vector6::new(nu[0], -nu[1], -nu[2], nu[3], -nu[4], -nu[5])
}

/// `a` wrapped to $(-\pi, \pi]$.
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI); // [0, 2π)
    if w > PI { w - 2.0 * PI } else { w }
}

/// $\eta = (x, y, z, \phi, \theta, \psi)$ of the paper (NED position, ZYX Euler angles of the
/// FRD body) as ROS's (ENU position, roll–pitch–yaw of the FLU body): $(T_{ne}p,\ \phi,\
/// -\theta,\ \pi/2 - \psi)$, yaw wrapped to $(-\pi, \pi]$. [`eta_enu_to_ned`] is its inverse
/// (up to a whole turn of heading).
///
/// # Example
/// ```
/// use hauv_model::frames::{eta_enu_to_ned, eta_ned_to_enu};
/// let eta = nalgebra::Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3);
/// assert!((eta_enu_to_ned(&eta_ned_to_enu(&eta)) - eta).norm() < 1e-15);
/// ```
pub fn eta_ned_to_enu(eta: &Vector6<f64>) -> Vector6<f64> {
    Vector6::new(
        eta[1],
        eta[0],
        -eta[2],
        eta[3],
        -eta[4],
        wrap(FRAC_PI_2 - eta[5]),
    )
}

/// ROS's pose (ENU position, roll–pitch–yaw of the FLU body) as the paper's $\eta$ (NED, ZYX
/// Euler angles of FRD): the inverse of [`eta_ned_to_enu`], heading wrapped to $(-\pi, \pi]$.
///
/// # Example
/// ```
/// let ros = nalgebra::Vector6::new(4.0, 3.0, -10.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2);
/// let eta = hauv_model::frames::eta_enu_to_ned(&ros);
/// assert_eq!([eta[0], eta[1], eta[2], eta[5]], [3.0, 4.0, 10.0, 0.0]); // 10 m deep, north
/// ```
pub fn eta_enu_to_ned(pose: &Vector6<f64>) -> Vector6<f64> {
    Vector6::new(
        pose[1],
        pose[0],
        -pose[2],
        pose[3],
        -pose[4],
        wrap(FRAC_PI_2 - pose[5]),
    )
}

/// The attitude of $\eta$ as ROS's orientation quaternion of the FLU body in ENU,
/// $R_{FLU}^{ENU} = T_{ne} R_b^n(\eta) T_{bf}$, scalar part non-negative.
///
/// # Example
/// ```
/// use hauv_model::frames::attitude_ned_to_enu;
/// let q = attitude_ned_to_enu(&nalgebra::Vector6::zeros()); // heading north, level
/// // facing north in ENU is a +90° yaw about z (up)
/// let (r, p, y) = q.euler_angles();
/// assert!(r.abs() < 1e-15 && p.abs() < 1e-15 && (y - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// ```
pub fn attitude_ned_to_enu(eta: &Vector6<f64>) -> UnitQuaternion<f64> {
    let r = ned_enu() * rotation_body_to_ned(eta) * frd_flu();
    // closed form (no iteration): r is a rotation by construction
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    if q.w < 0.0 {
        UnitQuaternion::new_unchecked(-q.into_inner())
    } else {
        q
    }
}

/// A 6×6 covariance of a vector made of two 3-blocks, each mapped by `a` and `b`:
/// $C' = T C T^\top$ with $T = \operatorname{diag}(a, b)$.
fn congruence(c: &Matrix6<f64>, a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix6<f64> {
    let mut t = Matrix6::zeros();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
    t.fixed_view_mut::<3, 3>(3, 3).copy_from(b);
    t * c * t.transpose()
}

/// The covariance of $\eta$ (position NED, Euler angles $\phi, \theta, \psi$) as the covariance
/// of ROS's pose (position ENU, roll, pitch, yaw): $T = \operatorname{diag}(T_{ne},
/// \operatorname{diag}(1, -1, -1))$, the linear part of [`eta_ned_to_enu`]. Its own inverse.
///
/// # Example
/// ```
/// let mut c = nalgebra::Matrix6::<f64>::identity();
/// c[(0, 2)] = 0.5; // north–depth correlation
/// c[(2, 0)] = 0.5;
/// let ros = hauv_model::frames::pose_covariance_ned_to_enu(&c);
/// assert_eq!(ros[(1, 2)], -0.5); // north–up: the sign of z flips
/// ```
pub fn pose_covariance_ned_to_enu(c: &Matrix6<f64>) -> Matrix6<f64> {
    congruence(c, &ned_enu(), &frd_flu())
}

/// The covariance of a body twist or wrench (FRD) in FLU: $T = \operatorname{diag}(T_{bf},
/// T_{bf})$. Its own inverse.
///
/// # Example
/// ```
/// let c = nalgebra::Matrix6::<f64>::identity() * 0.01;
/// assert_eq!(hauv_model::frames::twist_covariance_frd_to_flu(&c), c); // isotropic stays so
/// ```
pub fn twist_covariance_frd_to_flu(c: &Matrix6<f64>) -> Matrix6<f64> {
    congruence(c, &frd_flu(), &frd_flu())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v3() -> impl Strategy<Value = Vector3<f64>> {
        prop::array::uniform3(-100.0..100.0f64).prop_map(Vector3::from)
    }

    fn angles() -> impl Strategy<Value = Vector6<f64>> {
        (v3(), -3.1..3.1f64, -1.5..1.5f64, -3.1..3.1f64)
            .prop_map(|(p, a, b, c)| Vector6::new(p[0], p[1], p[2], a, b, c))
    }

    /// ZYX rotation from roll, pitch, yaw (a second construction, nalgebra's own).
    fn rpy(r: f64, p: f64, y: f64) -> Matrix3<f64> {
        *nalgebra::Rotation3::from_euler_angles(r, p, y).matrix()
    }

    proptest! {
        // exact: every map only permutes and negates components
        #[test]
        fn the_maps_are_involutions_preserving_norm_and_cross(a in v3(), b in v3()) {
            for f in [world_ned_to_enu, body_frd_to_flu] {
                prop_assert_eq!(f(&f(&a)), a);
                prop_assert_eq!(f(&a).norm(), a.norm());
                // proper rotations: T(a × b) = Ta × Tb
                prop_assert_eq!(f(&a.cross(&b)), f(&a).cross(&f(&b)));
            }
            prop_assert_eq!(world_ned_to_enu(&a), ned_enu() * a);
            prop_assert_eq!(body_frd_to_flu(&a), frd_flu() * a);
            prop_assert_eq!(ned_enu().determinant(), 1.0);
            prop_assert_eq!(frd_flu().determinant(), 1.0);
        }

        // tolerance: a dozen rounded trig products, each within 4 ulp of magnitude ≤ 1
        #[test]
        fn euler_angles_quaternion_and_matrix_agree(eta in angles()) {
            let ros = eta_ned_to_enu(&eta);
            let want = ned_enu() * rotation_body_to_ned(&eta) * frd_flu();
            // ROS's roll–pitch–yaw, rebuilt by nalgebra's ZYX convention, is the rotated attitude
            prop_assert!((rpy(ros[3], ros[4], ros[5]) - want).norm() < 1e-14);
            let q = attitude_ned_to_enu(&eta);
            prop_assert!((q.to_rotation_matrix().matrix() - want).norm() < 1e-14);
            prop_assert!(q.w >= 0.0);
            // the inverse, up to a whole turn of heading
            let back = eta_enu_to_ned(&ros);
            prop_assert!((back.fixed_rows::<5>(0) - eta.fixed_rows::<5>(0)).norm() < 1e-13);
            prop_assert!(wrap(back[5] - eta[5]).abs() < 1e-13);
            prop_assert!(ros[5] > -PI && ros[5] <= PI);
        }

        // tolerance: a 6×6 congruence by a signed permutation is exact
        #[test]
        fn covariances_are_congruences_and_involutions(
            l in prop::collection::vec(-1.0..1.0f64, 36)
        ) {
            let l = Matrix6::from_vec(l);
            let c = l * l.transpose();
            for f in [pose_covariance_ned_to_enu, twist_covariance_frd_to_flu] {
                let d = f(&c);
                prop_assert_eq!(f(&d), c);
                prop_assert_eq!(d.trace(), c.trace());
                prop_assert_eq!(d, d.transpose());
            }
            // the variance of ENU's x (east) is NED's y variance
            prop_assert_eq!(pose_covariance_ned_to_enu(&c)[(0, 0)], c[(1, 1)]);
        }
    }

    proptest! {
        // exact: a twist maps block by block as two body vectors
        #[test]
        fn a_twist_maps_as_two_body_vectors(a in v3(), b in v3()) {
            let nu = Vector6::new(a[0], a[1], a[2], b[0], b[1], b[2]);
            let t = twist_frd_to_flu(&nu);
            prop_assert_eq!(t.fixed_rows::<3>(0).into_owned(), body_frd_to_flu(&a));
            prop_assert_eq!(t.fixed_rows::<3>(3).into_owned(), body_frd_to_flu(&b));
            prop_assert_eq!(twist_frd_to_flu(&t), nu);
            let eta = Vector6::new(a[0], a[1], a[2], 0.1, 0.2, 0.3);
            let p = eta_ned_to_enu(&eta);
            prop_assert_eq!(p.fixed_rows::<3>(0).into_owned(), world_ned_to_enu(&a));
            prop_assert_eq!(eta_enu_to_ned(&p).fixed_rows::<3>(0).into_owned(), a);
        }
    }

    #[test]
    fn wrap_is_into_the_half_open_turn() {
        assert_eq!(wrap(PI), PI);
        assert_eq!(wrap(-PI), PI);
        assert!((wrap(3.0 * PI) - PI).abs() < 1e-15);
        assert_eq!(wrap(0.5), 0.5);
        assert!((wrap(-0.5 - 2.0 * PI) + 0.5).abs() < 1e-15);
    }

    #[test]
    fn a_dive_to_the_east_reads_as_ros_expects() {
        // heading east (ψ = 90°) and 0.2 rad nose down (θ = −0.2): in ENU, yaw 0, pitch +0.2
        // (FLU's y points left; a positive pitch about it lowers the nose)
        let eta = Vector6::new(0.0, 0.0, 5.0, 0.0, -0.2, FRAC_PI_2);
        let ros = eta_ned_to_enu(&eta);
        assert!(ros[5].abs() < 1e-15 && (ros[4] - 0.2).abs() < 1e-15);
        // the nose (body x) points east and down: ENU (cos 0.2, 0, −sin 0.2)
        let nose = attitude_ned_to_enu(&eta) * Vector3::x();
        assert!((nose - Vector3::new(0.2f64.cos(), 0.0, -(0.2f64.sin()))).norm() < 1e-15);
    }
}
