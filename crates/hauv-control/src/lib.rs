//! # hauv-control — the controller of Section IV
//!
//! Sigmoid references, adaptive backstepping with integral action and Gaussian fuzzy
//! compensation (Eq. 8–16), its Lyapunov bookkeeping, and the ε-subsystem PI loops the paper
//! uses in its simulation (Sec. V). The controller evaluates the control-oriented model
//! (Eq. 6) with its *own* parameter set.
#![warn(missing_docs)]

mod backstepping;
#[doc(hidden)]
pub mod doc_fixture;
mod eps_loops;
mod fuzzy;
mod model_force;
mod reference;
pub mod windup;

pub use backstepping::{
    ControlOutput, Controller, ControllerSettings, ControllerState, Law, LawInput, MAX_GAIN,
    MAX_RULES, MIN_GAIN, Measurement,
};
pub use eps_loops::{EpsLoopSettings, PiLoop};
pub use fuzzy::FuzzySettings;
pub use model_force::ModelForce;
pub use reference::{RefPoint, Reference, SigmoidLeg, TAIL};
pub use windup::{Held, adaptation_allowed, integral_increment};
