//! # hauv-alloc — the real actuators and the constrained allocation
//!
//! The paper's controller (Sec. IV) asks for a generalised force $\tau_d \in \mathbb R^6$ and its
//! simulation applies it ideally in all six DOF. The Fòlaga has three jet pumps (surge, and a
//! lateral pair for sway and yaw: [`hauv_model::folaga_jets`]), a ballast pump and a battery
//! drive — nothing pushes in heave, rolls or pitches directly. This crate maps $\tau_d$ onto what
//! the vehicle has, the "τ-dependent control allocation" the paper names and does not build.
//!
//! ## Formulation (multi-rate, after Johansen & Fossen, *Control allocation — a survey*, 2013)
//!
//! The jets act at once through the configuration matrix $B$ ($\tau = B u$); the ε-actuators
//! act only through the restoring force $g(\eta, \epsilon)$ and slowly ($\le 0.020$ kg/s,
//! $\le 0.0007$ m/s: the heave force changes by at most $\approx 0.2$ N/s). Moving $\epsilon$ by
//! $\delta$ changes what the vehicle gets, relative to the $g(\eta,\epsilon)$ the controller
//! already compensates, by $-G\,\delta$ with $G = \partial g/\partial(x_p, \epsilon_b)$ (exact, dual
//! numbers). A rate $r$ held over a horizon $H$ gives $\delta = r H$. At every control sample
//! the allocator solves, for the jet thrusts $u \in \mathbb R^3$ and the ε-rates
//! $r = (\dot x_p, \dot\epsilon_b)$,
//!
//! $$ \min_{u, r}\ \big\|W^{1/2}\big(B u - G H r - \tau_{ref}\big)\big\|^2
//!    + \lambda_u \sum_j (u_j/\bar u_j)^2 + \sum_k \lambda_{r,k} (r_k/\bar r_k)^2 $$
//!
//! subject to
//!
//! $$ \max(u_j^{min},\ u_j^{prev} - \dot u_j^{max} T_s) \le u_j \le
//!    \min(u_j^{max},\ u_j^{prev} + \dot u_j^{max} T_s), $$
//! $$ \max\!\big(-\bar r_k,\ (\epsilon_k^{lo} - \epsilon_k)/H\big) \le r_k \le
//!    \min\!\big(\bar r_k,\ (\epsilon_k^{hi} - \epsilon_k)/H\big), $$
//!
//! where $\tau_{ref}$ is $\tau_d$ in the DOF the jets serve and its low-pass filtered value
//! $\bar\tau_d$ (time constant $T_f$) in the slow ones (heave, roll, pitch by default): the
//! ε-subsystem follows the low-frequency part of $\tau_3, \tau_5$ and closes the force gap
//! with time constant $H$ (a proportional servo on the force), the jets take the fast part of
//! surge, sway and yaw. The weights $W$ are per DOF; the penalties are on normalised effort, each
//! ε-rate's scaled to its own authority, $\lambda_{r,k} = \lambda_r \max_i w_i(|G_{ik}|\bar r_k H)^2$
//! ([`Allocator::eps_penalties`]), so that the ballast's heave channel and the battery's pitch
//! channel both close a force step in $H(1 + \lambda_r) \approx 3.8$ s (`tests/step_response.rs`;
//! one absolute penalty gave 11 s and 269 s). [`Allocation::shortfall`] tells the controller
//! which DOF are short of actuation, for its anti-windup.
//! The bounds keep the thrust within its range and slew rate and ε within tank and travel at
//! the horizon. Variables are scaled by $\bar u_j$, $\bar r_k$ so the QP is well conditioned.
//!
//! The QP has 5 variables and 10 box constraints. When its unconstrained minimiser
//! $-P^{-1}q$ (one 5 × 5 Cholesky solve) lies inside the box it is the solution — the KKT
//! conditions hold with zero multipliers — and no solver is called
//! ([`AllocStatus::Interior`]); on the built-in `sampling-real` mission that is every sample.
//! Otherwise it is solved by **clarabel** with the solver
//! built once and its data updated every sample (`update_P`, `update_q`, `update_b`; presolve
//! and structural-zero dropping off so that updates are allowed), with an iteration and time
//! cap. `Solved` is used as is; `AlmostSolved` is used and counted; any other status
//! (infeasible, iteration or time limit, numerical error) falls back to the clipped weighted
//! least-squares solution ([`fallback`]) and flags the sample.
//!
//! What the plant receives is $B u$ and the ε-rate commands, nothing else: the unmet part
//! $\tau_d - B u$ is reported per DOF, and in heave, roll and pitch it is all of $\tau_d$ at that
//! instant — the ballast and battery work on it through $g(\eta,\epsilon)$ over time.
//!
//! # Example
//! ```
//! use hauv_alloc::{AllocSettings, Allocator, AllocInput};
//! use hauv_model::{PlantState, VehicleParams};
//! use nalgebra::Vector6;
//! let p = VehicleParams::folaga();
//! let mut alloc = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
//! let x = PlantState::at_rest(&p);
//! let tau_d = Vector6::new(10.0, 2.0, 1.0, 0.0, 0.0, 0.5);
//! let a = alloc.allocate(&AllocInput { tau_d, eta: x.eta, eps: x.eps });
//! assert!(a.status.is_solved());
//! assert!((a.achieved[0] - 1.0).abs() < 0.6);   // the stern jet slews 20 N/s: 1 N in 50 ms
//! assert_eq!(a.achieved[2], 0.0);               // no jet pushes in heave …
//! assert!(a.eps_rate.b_rate > 0.0);             // … the pump fills the tank to sink (τ₃ > 0 pushes down)
//! ```
#![warn(missing_docs)]

#[doc(hidden)]
pub mod doc_fixture;
pub mod fallback;
mod qp;
mod settings;
mod shortfall;

pub use qp::{
    AllocError, AllocInput, AllocStatus, Allocation, Allocator, CLAMP_FLAG, NV, Problem, Solve,
};
pub use settings::{AllocSettings, MAX_TIME, MAX_WEIGHT, MIN_PENALTY};
pub use shortfall::FAST_SHORT_FRACTION;
