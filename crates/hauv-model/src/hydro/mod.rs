//! Hydrodynamics: added mass and damping.

mod added_mass;
mod damping;

pub use added_mass::{
    coriolis_added_mass, coriolis_force, coriolis_from_mass, coriolis_jacobian, lamb_k_factors,
};
pub use damping::{damping, damping_force, damping_jacobian};
