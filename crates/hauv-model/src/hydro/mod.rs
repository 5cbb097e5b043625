//! Hydrodynamics: added mass and damping.

mod added_mass;
mod damping;

pub use added_mass::{coriolis_added_mass, coriolis_force, coriolis_from_mass, lamb_k_factors};
pub use damping::{damping, damping_force};
