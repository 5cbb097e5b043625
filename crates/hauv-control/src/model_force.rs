//! The controller's model of Eq. 6 at one sample, kept from the law for the disturbance the
//! controller sees.

use hauv_model::Scalar;
use nalgebra::{Matrix6, Vector6};

/// The terms of Eq. 6 on the controller's model at one measurement, everything but the
/// acceleration: $M$, $C\nu$, $D\nu$, $g$ and $T\dot\epsilon$. The law evaluates them
/// ([`crate::Controller::law`], [`crate::Controller::compute_with_model`]); with the plant's
/// actual $\dot\nu$, [`ModelForce::at`] gives
/// $M\dot\nu + C\nu + D\nu + g + T\dot\epsilon$, and $\tau$ minus it is the disturbance $d$ the
/// controller sees: the simulation's log computes it so at every sample, without evaluating
/// the model a second time. [`crate::Controller::model_force`] is the same sum from the
/// measurement alone.
///
/// # Example
/// ```
/// # let p = hauv_model::ValidParams::folaga();
/// # let (r, mut m) = hauv_control::doc_fixture::hold_at_5_m(&p);
/// use hauv_control::{Controller, ControllerSettings};
/// use nalgebra::Vector6;
/// let ctl = Controller::new(ControllerSettings::default(), (*p).clone());
/// m.nu[0] = 0.5; // moving: C ν and D ν are not zero
/// let (_, model) = ctl.compute_with_model(&r, &m).unwrap();
/// let nu_dot = Vector6::new(0.01, 0.0, 0.0, 0.0, 0.002, 0.0);
/// // the law's terms give the model force bit for bit
/// assert_eq!(model.at(&nu_dot), ctl.model_force(&m, &nu_dot).unwrap());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelForce<T: Scalar = f64> {
    /// $M = M_{RB}(\epsilon) + M_A$.
    pub mass: Matrix6<T>,
    /// $C(\nu)\nu$.
    pub c_nu: Vector6<T>,
    /// $D(\nu)\nu$.
    pub d_nu: Vector6<T>,
    /// $g(\eta, \epsilon)$.
    pub g: Vector6<T>,
    /// $T(\nu, \epsilon)\dot\epsilon$.
    pub t_eps_dot: Vector6<T>,
}

impl<T: Scalar> ModelForce<T> {
    /// $M\dot\nu + C\nu + D\nu + g + T\dot\epsilon$, summed left to right.
    pub fn at(&self, nu_dot: &Vector6<T>) -> Vector6<T> {
        self.mass * nu_dot + self.c_nu + self.d_nu + self.g + self.t_eps_dot
    }
}
