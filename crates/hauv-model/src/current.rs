//! Sea current (Eq. 18), as a force or as a relative velocity.

use crate::kinematics::rotation_body_to_ned;
use crate::scalar::{Scalar, lift};
use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// A uniform sea current.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SeaCurrent {
    /// No current.
    #[default]
    None,
    /// Eq. 18: a force given in a current frame $w$, rotated to the body,
    /// $f_c^b = R_n^b R_w^n f_c^w$, applied at the COG (Eq. 20).
    Force {
        /// $f_c^w$: the force the current exerts on the vehicle, in frame $w$ \[N\].
        #[serde(deserialize_with = "crate::input::fixed_len::array")]
        f_w: [f64; 3],
        /// ZYX Euler angles $(\phi, \theta, \psi)$ of frame $w$ relative to NED \[rad\].
        #[serde(deserialize_with = "crate::input::fixed_len::array")]
        angles_w: [f64; 3],
    },
    /// Fossen's relative-velocity model: added mass, added-mass Coriolis and damping act on
    /// $\nu_r = \nu - (R_n^b v_c^n, 0)$, for a current $v_c^n$ constant in NED.
    RelativeVelocity {
        /// Current velocity in NED \[m/s\].
        #[serde(deserialize_with = "crate::input::fixed_len::array")]
        v_n: [f64; 3],
    },
}

impl SeaCurrent {
    /// The current force in NED, $R_w^n f_c^w$ (zero unless [`SeaCurrent::Force`]).
    ///
    /// # Example
    /// ```
    /// use hauv_model::SeaCurrent;
    /// // 2 N along the current frame's x, the frame turned 90° in yaw: the force points east
    /// let c = SeaCurrent::Force { f_w: [2.0, 0.0, 0.0], angles_w: [0.0, 0.0, std::f64::consts::FRAC_PI_2] };
    /// let f = c.force_ned();
    /// assert!(f.x.abs() < 1e-15 && (f.y - 2.0).abs() < 1e-15);
    /// assert_eq!(SeaCurrent::None.force_ned().norm(), 0.0);
    /// ```
    pub fn force_ned(&self) -> Vector3<f64> {
        match self {
            SeaCurrent::Force { f_w, angles_w } => {
                let w = Vector6::new(0.0, 0.0, 0.0, angles_w[0], angles_w[1], angles_w[2]);
                rotation_body_to_ned(&w) * Vector3::from(*f_w)
            }
            _ => Vector3::zeros(),
        }
    }
    /// The current velocity in NED (zero unless [`SeaCurrent::RelativeVelocity`]).
    ///
    /// # Example
    /// ```
    /// use hauv_model::SeaCurrent;
    /// let c = SeaCurrent::RelativeVelocity { v_n: [0.2, -0.1, 0.0] };
    /// assert_eq!(c.velocity_ned().x, 0.2);
    /// assert_eq!(c.force_ned().norm(), 0.0); // a velocity model exerts no given force
    /// ```
    pub fn velocity_ned(&self) -> Vector3<f64> {
        match self {
            SeaCurrent::RelativeVelocity { v_n } => Vector3::from(*v_n),
            _ => Vector3::zeros(),
        }
    }
}

/// The current force of Eq. 18 in the body frame: $f_c^b = R_n^b R_w^n f_c^w$.
///
/// # Example
/// ```
/// use hauv_model::{SeaCurrent, current_force_body};
/// use nalgebra::Vector6;
/// let c = SeaCurrent::Force { f_w: [0.0, 1.0, 0.0], angles_w: [0.0; 3] }; // 1 N towards east
/// // the vehicle heading east sees it straight ahead
/// let eta = Vector6::new(0.0, 0.0, 5.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2);
/// let f = current_force_body(&c, &eta);
/// assert!((f.x - 1.0).abs() < 1e-15 && f.y.abs() < 1e-15);
/// ```
pub fn current_force_body<T: Scalar>(current: &SeaCurrent, eta: &Vector6<T>) -> Vector3<T> {
    rotation_body_to_ned(eta).transpose() * current.force_ned().map(lift::<T>)
}

/// The wrench $F_c = (f, r_g \wedge f)$ of Eq. 20 for a body-frame force $f$.
///
/// # Example
/// ```
/// use hauv_model::wrench_at;
/// use nalgebra::Vector3;
/// // 1 N forward applied 2 cm below the origin pitches the nose up: moment +0.02 N·m about y
/// let w = wrench_at(&Vector3::new(1.0, 0.0, 0.0), &Vector3::new(0.0, 0.0, 0.02));
/// assert_eq!((w[0], w[4]), (1.0, 0.02));
/// ```
pub fn wrench_at<T: Scalar>(f: &Vector3<T>, r_g: &Vector3<T>) -> Vector6<T> {
    let m = r_g.cross(f);
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// The generalised force $F_c = (f_c^b,\ r_g^b\wedge f_c^b)$ of Eq. 20, as a force *acting on*
/// the vehicle (right-hand side of Eq. 6).
///
/// Eq. 20 writes $d = F_c + F_m$ with $d$ on the left of Eq. 6; the paper never gives $f_c^w$,
/// so its sign is a convention. We take $f_c^w$ as the physical force of the current, which
/// enters the left-hand side as $-F_c$: $d = F_m - F_c$.
///
/// # Example
/// ```
/// use hauv_model::{SeaCurrent, current_wrench};
/// use nalgebra::{Vector3, Vector6};
/// let c = SeaCurrent::Force { f_w: [0.5, 0.0, 0.0], angles_w: [0.0; 3] };
/// let f = current_wrench(&c, &Vector6::zeros(), &Vector3::new(0.0, 0.0, 0.02));
/// assert_eq!(f, Vector6::new(0.5, 0.0, 0.0, 0.0, 0.01, 0.0));
/// ```
pub fn current_wrench<T: Scalar>(
    current: &SeaCurrent,
    eta: &Vector6<T>,
    r_g: &Vector3<T>,
) -> Vector6<T> {
    wrench_at(&current_force_body(current, eta), r_g)
}

/// The current's linear velocity in body coordinates, $R_n^b v_c^n$ (zero unless the
/// relative-velocity model is chosen).
///
/// # Example
/// ```
/// use hauv_model::{SeaCurrent, current_velocity_body};
/// use nalgebra::Vector6;
/// let c = SeaCurrent::RelativeVelocity { v_n: [0.3, 0.0, 0.0] }; // 0.3 m/s towards north
/// // heading south, the current comes from behind: +0.3 m/s... along −x of the body
/// let eta = Vector6::new(0.0, 0.0, 5.0, 0.0, 0.0, std::f64::consts::PI);
/// assert!((current_velocity_body(&c, &eta).x + 0.3).abs() < 1e-15);
/// ```
pub fn current_velocity_body<T: Scalar>(current: &SeaCurrent, eta: &Vector6<T>) -> Vector3<T> {
    rotation_body_to_ned(eta).transpose() * current.velocity_ned().map(lift::<T>)
}
