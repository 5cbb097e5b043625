//! Kinematics: the cross-product operator and the NED/body frames.

mod rotation;
mod skew;

pub use rotation::{
    KinematicsWithRates, MIN_COS_PITCH, block_diagonal_mul, jacobian, jacobian_inverse,
    jacobian_inverse_rate, kinematics_with_rates, rotation_and_jacobian,
    rotation_and_kinematics_with_rates, rotation_body_to_ned,
};
pub use skew::{skew, skew_as_printed};
