//! The reference and measurement the doctests of [`crate::Controller`] start from, in one
//! place (issue 28: the same setup was copied into seven examples). Not part of the crate's
//! API.

use crate::{Measurement, RefPoint};
use hauv_model::{Epsilon, VehicleParams};
use nalgebra::Vector6;

/// A station hold at 5 m depth: the reference at rest there, and a measurement equal to it
/// (at rest, level, the battery at mid-travel, the ballast neutral). An example moves the
/// measurement away (`m.eta[0] = -1.0`: a metre behind).
pub fn hold_at_5_m(p: &VehicleParams) -> (RefPoint, Measurement) {
    let mut eta = Vector6::zeros();
    eta[2] = 5.0;
    let r = RefPoint {
        eta,
        eta_dot: Vector6::zeros(),
        eta_ddot: Vector6::zeros(),
    };
    let m = Measurement {
        eta,
        nu: Vector6::zeros(),
        eps: Epsilon::new(p.eps_p_mid.into(), p.eps_b_neutral()),
        eps_dot: Epsilon::zero(),
    };
    (r, m)
}
