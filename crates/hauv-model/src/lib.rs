//! # hauv-model — reference model of a hybrid AUV
//!
//! The vehicle model of Caiti & Calabrò, *Control-oriented modelling of a hybrid AUV*: a 6-DOF
//! rigid body whose mass and centre of gravity change with a ballast tank ($\epsilon_b$, water
//! mass) and a moving battery pack ($\epsilon_p$, position), with added mass, damping,
//! restoring forces, sea current and the neglected dynamics of the paper's simulation:
//!
//! $$ M(\epsilon)\dot\nu + C(\nu,\epsilon)\nu + D(\nu)\nu + g(\eta,\epsilon) +
//!    T(\nu,\epsilon)\dot\epsilon + d = \tau \quad (6), \qquad \dot\eta = J(\eta)\nu \quad (7) $$
//!
//! The rigid body comes in two forms ([`ModelForm`]): `AsPrinted` transcribes Eq. 2–5 as the
//! paper prints them, so they can be checked; `Corrected` is derived from the momentum of the
//! hull and its moving internal masses ([`corrected`]) and is what simulations use.
//!
//! Every model function is generic over the scalar ([`Scalar`]): it runs on `f64` and on
//! `num_dual` dual numbers, which give exact derivatives ($\dot M$, $\dot J$, $\partial/\partial\epsilon$).
//! The physical parameters are read through [`PhysicalParams`], so they can be dual numbers
//! too: [`sensitivity`] gives $\partial\dot x/\partial\theta$ and the forward sensitivities of a
//! trajectory, and [`identify`] fits parameters to measured motion (Gauss–Newton, standard
//! errors).
//!
//! # Example
//! ```
//! use hauv_model::{Plant, PlantInput, PlantState, VehicleParams};
//! use nalgebra::Vector6;
//! let params = hauv_model::ValidParams::folaga();
//! let plant = Plant::new(params.clone());
//! let mut x = PlantState::at_rest(&params);
//! x.nu[0] = 1.0; // 1 m/s surge
//! let u = PlantInput { tau: Vector6::new(8.0, 0.0, 0.0, 0.0, 0.0, 0.0), ..Default::default() };
//! let dx = plant.derivative(&x, &u).unwrap();
//! assert!(dx.eta_dot[0] > 0.99); // moving north
//! assert!(dx.nu_dot[0] > 0.0);   // 8 N beats the 5.4 N of drag at 1 m/s
//! ```
#![warn(missing_docs)]
#![allow(confusable_idents, mixed_script_confusables)]

mod actuator;
mod admissible;
pub mod cpu;
mod current;
mod envelope;
mod error;
pub mod frames;
mod hydro;
pub mod identify;
mod input;
mod jets;
mod kinematics;
mod linalg;
mod linearize;
mod mass;
mod model;
mod modes;
mod params;
mod plant;
mod restoring;
mod rigid_body;
mod scalar;
pub mod sensitivity;
mod service;
mod trim;

pub use actuator::{EpsCommand, servo_acceleration, servo_acceleration_of, servo_axis};
pub use admissible::{
    MAX_ANGLE, MAX_ANGULAR_RATE, MAX_DEPTH, MAX_HORIZONTAL, MAX_SPEED, check_state, min_z,
};
pub use current::{
    SeaCurrent, current_force_body, current_velocity_body, current_wrench, wrench_at,
};
pub use envelope::{broadside_ascent_limit, heave_pitch_boundary, heave_pitch_growth};
pub use error::{FieldError, InputError, ModelError, ParamError, StateError};
pub use hydro::{
    coriolis_added_mass, coriolis_force, coriolis_from_mass, coriolis_jacobian, damping,
    damping_force, damping_jacobian, lamb_k_factors,
};
pub use input::{
    FixedLen, MAX_INPUT_BYTES, fixed_len, fmt_num, from_json_file, from_json_str, read_text_bounded,
};
pub use jets::{ConfigMatrix, JetPump, N_JETS, configuration_matrix, folaga_jets};
pub use kinematics::{
    KinematicsWithRates, MIN_COS_PITCH, block_diagonal_mul, jacobian, jacobian_inverse,
    jacobian_inverse_rate, kinematics_with_rates, rotation_and_jacobian,
    rotation_and_kinematics_with_rates, rotation_body_to_ned, skew, skew_as_printed,
};
pub use linalg::spd_solve6;
pub use linearize::{InputSet, Linearization, STATE_NAMES, linearize, state_derivative_with};
pub use mass::{
    Epsilon, MassDistribution, cog_acceleration, cog_rate, cog_rate_map, mass_distribution, upsilon,
};
pub use model::{ModelTerms, TermsWithRates, model_terms, model_terms_with_rates, solve_nu_dot};
pub use modes::{Mode, Modes, ModesError, modes};
pub use params::{
    FIELD_NAMES, LiftedParams, MAX_HULL_LENGTH, MAX_JET_THRUST, Parameter, PhysicalParams,
    Provenance, ValidParams, VehicleParams,
};
pub use plant::{Motion, Plant, PlantDerivative, PlantInput, PlantState, STATE_DIM};
pub use restoring::{restoring_forces, restoring_forces_from};
pub use rigid_body::{
    ModelForm, RigidBody, corrected, mass_matrix_rate, neglected_dynamics,
    neglected_dynamics_as_printed, printed, rigid_body,
};
pub use scalar::{Scalar, lift};
pub use service::{
    DOF_NAMES, IDEAL_SERVICES, Reach, SERVICE_THRESHOLD, Service, dof_services, reach,
    restoring_gradient,
};
pub use trim::{LimitUse, Trim, TrimError, TrimSpec, trim};
