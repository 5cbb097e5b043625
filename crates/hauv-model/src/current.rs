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
        /// $f_c^w$: the force the current exerts on the vehicle, in frame $w$ [N].
        f_w: [f64; 3],
        /// ZYX Euler angles $(\phi, \theta, \psi)$ of frame $w$ relative to NED [rad].
        angles_w: [f64; 3],
    },
    /// Fossen's relative-velocity model: added mass, added-mass Coriolis and damping act on
    /// $\nu_r = \nu - (R_n^b v_c^n, 0)$, for a current $v_c^n$ constant in NED.
    RelativeVelocity {
        /// Current velocity in NED [m/s].
        v_n: [f64; 3],
    },
}

/// The current force of Eq. 18 in the body frame: $f_c^b = R_n^b R_w^n f_c^w$.
pub fn current_force_body<T: Scalar>(
    eta: &Vector6<T>,
    f_w: &[f64; 3],
    angles_w: &[f64; 3],
) -> Vector3<T> {
    let z = c::<T>(0.0);
    let w = Vector6::new(
        z,
        z,
        z,
        c(angles_w[0]),
        c(angles_w[1]),
        c(angles_w[2]),
    );
    let r_wn = rotation_body_to_ned(&w);
    rotation_body_to_ned(eta).transpose() * (r_wn * Vector3::from(*f_w).map(c::<T>))
}

/// The generalised force $F_c = (f_c^b,\ r_g^b\wedge f_c^b)$ of Eq. 20, as a force *acting on*
/// the vehicle (right-hand side of Eq. 6).
///
/// Eq. 20 writes $d = F_c + F_m$ with $d$ on the left of Eq. 6; the paper never gives $f_c^w$,
/// so its sign is a convention. We take $f_c^w$ as the physical force of the current, which
/// enters the left-hand side as $-F_c$: $d = F_m - F_c$.
pub fn current_wrench<T: Scalar>(current: &SeaCurrent, eta: &Vector6<T>, r_g: &Vector3<T>) -> Vector6<T> {
    match current {
        SeaCurrent::Force { f_w, angles_w } => {
            let f = current_force_body(eta, f_w, angles_w);
            let m = r_g.cross(&f);
            Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
        }
        _ => Vector6::zeros(),
    }
}

/// The current's linear velocity in body coordinates, $R_n^b v_c^n$ (zero unless the
/// relative-velocity model is chosen).
pub fn current_velocity_body<T: Scalar>(current: &SeaCurrent, eta: &Vector6<T>) -> Vector3<T> {
    match current {
        SeaCurrent::RelativeVelocity { v_n } => {
            rotation_body_to_ned(eta).transpose() * Vector3::from(*v_n).map(c::<T>)
        }
        _ => Vector3::zeros(),
    }
}
