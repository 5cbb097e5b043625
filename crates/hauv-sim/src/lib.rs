//! # hauv-sim — the closed-loop laboratory
//!
//! Integrators (fixed-step RK4, adaptive Dormand–Prince 5(4)), missions (the water-sampling
//! operation of Sec. V built in, or JSON), the closed loop with the controller at its own
//! sample time (zero-order hold) over the complete plant, the time series and its metrics.
#![warn(missing_docs)]
#![allow(confusable_idents)]

mod actuation;
mod actuator;
mod closed_loop;
#[doc(hidden)]
pub mod doc_fixture;
pub mod integrators;
mod limits;
mod log;
mod metrics;
mod mission;
pub mod watch;

pub use actuation::Actuation;
pub use actuator::Actuator;
pub use closed_loop::{ClosedLoop, Run, SimError, simulate, simulate_into, simulate_with};
pub use limits::Limits;
pub use log::{Log, Record};
pub use metrics::{Metrics, PhaseMetrics, PhaseNotReached, metrics};
pub use mission::{
    Integrator, MAX_CURRENT_FORCE, MAX_CURRENT_SPEED, MAX_MODEL_SCALE, MAX_PITCH_TARGET,
    MIN_MODEL_SCALE, Mission, MissionError, PUBLISHED_TOP_SPEED, ParamScale, Phase, PhaseWindow,
    SimSettings,
};
