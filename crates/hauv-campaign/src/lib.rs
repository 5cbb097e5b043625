//! # hauv-campaign — how tight is the ultimate bound φ/ϱ?
//!
//! Section IV claims uniform ultimate boundedness: $\dot V \le \|z\|(\varphi - \varrho\|z\|)$,
//! so $\|z\|$ ends inside the ball of radius $\varphi/\varrho$ (Eq. 16–17), with
//! $\varphi = 6\max_i\omega_i$, $\omega_i \ge |\mathcal F_i^* - d_i|$ the fuzzy approximation error
//! and $\varrho = \min_i\lambda_i(\mathrm{diag}(K_1, K_2))$. A campaign measures every constant on
//! many simulated missions and compares the radius with what the trajectories do.
//!
//! **Per run** (seeded by (campaign seed, run index), [`draw::draw_mission`]; every drawn value
//! recorded in [`RunResult::drawn`]): current magnitude and direction, start and station
//! offsets, station depth, the controller's model error (mass, inertia, added mass, damping,
//! COG), optionally the gains, Γ and σ-modification, the actuation mode (`paper` on the
//! paper's mission, `allocation` on `sampling-real`), the control law (the paper's, or with
//! the $-\tfrac12\dot M z_2$ term the corrected proof needs) and the controller rate.
//!
//! **Measured** ([`analyse()`]) at every controller sample:
//!
//! - when the start is forgotten: τ*, the slowest time constant of the linearised
//!   $z_1$–$z_2$–$\tilde\beta$ loop per DOF ([`settling`]); a phase is settled from
//!   $T_s = 3\tau^*$ after its reference starts to move, and the **ultimate bound** is
//!   $\sup\|z(t)\|_2$ over the holds from $10\tau^*$ after arrival (the station hold is
//!   lengthened so that such a part exists, [`draw::resolved_mission`]), with the sup from
//!   $\tau^*$ and $3\tau^*$ beside it;
//! - $\omega_i^* = \min_\beta\max_t|Q(z_{2i}(t))^T\beta - d_i(t)|$ over the settled samples,
//!   with $d_i(t)$ the disturbance the controller's model sees (the simulator knows it
//!   exactly: model mismatch, $F_m$, current): a Chebyshev fit, solved as a linear program by
//!   clarabel ([`fit::chebyshev`]); the least-squares fit by faer ([`fit::least_squares`])
//!   bounds it from above; and the error of the adapted $\beta(t)$;
//! - five radii, printed to the argument's own level set ([`radii`]), the tightness of the
//!   ultimate bound against each (and component by component), Eq. 15 and Eq. 16 integrated
//!   between consecutive samples, the fraction of samples outside the printed ball;
//! - why a run failed, by cause, with each DOF's sampled-loop limit ([`failure`]).
//!
//! The campaign also flies three long station keepings ([`campaign::drift_runs`]) to show
//! whether $\beta$ drifts without the robust modifications.
//!
//! **On disk** ([`store`]): a campaign directory's `spec.json`, `runs.jsonl` ([`runs`]) and
//! `drift.json`; resuming one and merging the shards of a Slurm array are library calls
//! ([`store::resume`], [`store::merge_shards`]), so a driver does not need the `hauv` binary.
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
pub mod store;
pub mod summary;

pub use analyse::{RunResult, RunStats, analyse, settling_time};
pub use campaign::{DriftSeries, Shard, drift_runs, run_indices, run_one, run_one_reusing};
pub use runs::{LineError, Owner, RunsRead, RunsWriter, read_runs, read_runs_of};
pub use spec::{CampaignSpec, Range, SpecError};
pub use summary::{CampaignSummary, Distribution, summarise};
