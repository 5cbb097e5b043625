//! The allocation the doctests of [`crate::Allocator`] read, in one place (issue 28: the same
//! nine lines of setup were copied into ten examples). Not part of the crate's API.
//!
//! The Fòlaga with the default settings and a 0.05-s horizon, at 5 m depth, level, the
//! battery at mid-travel and the ballast neutral, asked for 4 N of surge and 0.5 N·m of yaw.

use crate::{AllocInput, AllocSettings, Allocator};
use hauv_model::{Epsilon, VehicleParams};
use nalgebra::Vector6;

/// The vehicle, its allocator and the demand described above.
pub fn surge_and_yaw_at_5_m() -> (VehicleParams, Allocator, AllocInput) {
    let p = VehicleParams::folaga();
    let a = Allocator::new(&p, AllocSettings::default(), 0.05).expect("the defaults are valid");
    let mut eta = Vector6::zeros();
    eta[2] = 5.0;
    let eps = Epsilon::new(p.eps_p_mid.into(), p.eps_b_neutral());
    let input = AllocInput {
        tau_d: Vector6::new(4.0, 0.0, 0.0, 0.0, 0.0, 0.5),
        eta,
        eps,
    };
    (p, a, input)
}
