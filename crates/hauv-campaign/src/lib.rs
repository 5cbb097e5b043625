//! # hauv-campaign — how tight is the ultimate bound φ/ϱ?
//!
//! Section IV claims uniform ultimate boundedness: $\dot V \le \|z\|(\varphi - \varrho\|z\|)$,
//! so $\|z\|$ ends inside the ball of radius $\varphi/\varrho$ (Eq. 16–17), with
//! $\varphi = 6\max_i\omega_i$, $\omega_i \ge |\mathcal F_i^* - d_i|$ the fuzzy approximation error
//! and $\varrho = \min_i\lambda_i(\mathrm{diag}(K_1, K_2))$. A campaign measures every constant on
//! many simulated missions and compares the radius with what the trajectories do.
//!
//! **Per run** (seeded by (campaign seed, run index), [`draw::draw_mission`]): current magnitude
//! and direction, start and station offsets, station depth, the controller's model error
//! (mass, inertia, added mass, damping, COG), optionally the gains, the actuation mode
//! (`paper` on the paper's mission, `allocation` on `sampling-real`) and the control law (the
//! paper's, or with the $-\tfrac12\dot M z_2$ term the corrected proof needs).
//!
//! **Measured** ([`analyse()`]), over the *settled* part of each phase — from
//! $T_s = 3\max_i 1/K_{1,i}$ after the phase's reference starts to move (a first-order
//! transient of the slowest position loop is then within 5 %) to the phase's end:
//!
//! - $\omega_i^* = \min_\beta\max_t|Q(z_{2i}(t))^T\beta - d_i(t)|$, with $d_i(t)$ the disturbance
//!   the controller's model sees (the simulator knows it exactly: model mismatch, $F_m$,
//!   current): a Chebyshev fit, solved as a linear program by clarabel ([`fit::chebyshev`]);
//!   the least-squares fit by faer ([`fit::least_squares`]) bounds it from above; and the
//!   error of the adapted $\beta(t)$;
//! - $\varphi$ as printed ($6\max\omega^*$), $\sqrt6\max\omega^*$, and the tightest the same
//!   argument allows, $\|\omega^*\|_2$ (Cauchy–Schwarz on $\sum_i|z_{2i}|\omega_i$); $\varrho$;
//! - the bound the level-set argument really gives: $V$ weights $z_2$ by $M$, so with
//!   $c_1 = \tfrac12\min(1,\lambda_{min}(M))$, $c_2 = \tfrac12\max(1,\lambda_{max}(M))$,
//!   $c_1\|z\|^2 \le V_z \le c_2\|z\|^2$, and $\dot V < 0$ outside the ball $r$ leaves the
//!   sublevel set $\{V_z \le c_2 r^2\}$ attracting: $\|z\| \le r\sqrt{c_2/c_1}$ ultimately (with
//!   $\tilde\beta$ frozen; its term in $V$ only makes the argument weaker);
//! - the empirical bound $\sup\|z(t)\|_2$ ($z = (z_1, z_2) \in \mathbb R^{12}$), the tightness
//!   (empirical / theoretical) for each radius, Eq. 16 integrated between consecutive samples,
//!   and the fraction of samples outside the printed ball.
//!
//! The campaign also flies three long station keepings ([`campaign::drift_runs`]) to show
//! whether $\beta$ drifts without the robust modifications.
#![warn(missing_docs)]

pub mod analyse;
pub mod campaign;
pub mod draw;
pub mod failure;
pub mod fit;
pub mod radii;
pub mod runs;
pub mod settling;
pub mod spec;
pub mod summary;

pub use analyse::{RunResult, RunStats, analyse, settling_time};
pub use campaign::{DriftSeries, Shard, drift_runs, run_indices, run_one};
pub use runs::{LineError, Owner, RunsRead, RunsWriter, read_runs, read_runs_of};
pub use spec::{CampaignSpec, Range, SpecError};
pub use summary::{CampaignSummary, Distribution, summarise};
