//! Sea current (Eq. 18), as a force or as a relative velocity.

use crate::kinematics::rotation_body_to_ned;
use crate::scalar::{Scalar, c};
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
        #[serde(deserialize_with = "crate::input::exact::array")]
        f_w: [f64; 3],
        /// ZYX Euler angles $(\phi, \theta, \psi)$ of frame $w$ relative to NED \[rad\].
        #[serde(deserialize_with = "crate::input::exact::array")]
        angles_w: [f64; 3],
    },
    /// Fossen's relative-velocity model: added mass, added-mass Coriolis and damping act on
    /// $\nu_r = \nu - (R_n^b v_c^n, 0)$, for a current $v_c^n$ constant in NED.
    RelativeVelocity {
        /// Current velocity in NED \[m/s\].
        #[serde(deserialize_with = "crate::input::exact::array")]
        v_n: [f64; 3],
    },
}

impl SeaCurrent {
    /// The current force in NED, $R_w^n f_c^w$ (zero unless [`SeaCurrent::Force`]).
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
    pub fn velocity_ned(&self) -> Vector3<f64> {
        match self {
            SeaCurrent::RelativeVelocity { v_n } => Vector3::from(*v_n),
            _ => Vector3::zeros(),
        }
    }
}

/// The current force of Eq. 18 in the body frame: $f_c^b = R_n^b R_w^n f_c^w$.
pub fn current_force_body<T: Scalar>(current: &SeaCurrent, eta: &Vector6<T>) -> Vector3<T> {
    rotation_body_to_ned(eta).transpose() * current.force_ned().map(c::<T>)
}

/// The wrench $F_c = (f, r_g \wedge f)$ of Eq. 20 for a body-frame force $f$.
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
pub fn current_wrench<T: Scalar>(
    current: &SeaCurrent,
    eta: &Vector6<T>,
    r_g: &Vector3<T>,
) -> Vector6<T> {
    wrench_at(&current_force_body(current, eta), r_g)
}

/// The current's linear velocity in body coordinates, $R_n^b v_c^n$ (zero unless the
/// relative-velocity model is chosen).
pub fn current_velocity_body<T: Scalar>(current: &SeaCurrent, eta: &Vector6<T>) -> Vector3<T> {
    rotation_body_to_ned(eta).transpose() * current.velocity_ned().map(c::<T>)
}
