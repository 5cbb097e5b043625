//! Summary metrics of a run.

use crate::closed_loop::Run;
use serde::Serialize;

/// Metrics of one phase.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseMetrics {
    /// Phase name.
    pub name: String,
    /// Window \[s\].
    pub start: f64,
    /// End \[s\].
    pub end: f64,
    /// RMS of the position error $\|\tilde\eta_{1..3}\|$ \[m\].
    pub rms_position_error: f64,
    /// Largest position error \[m\].
    pub max_position_error: f64,
    /// Position error at the end of the phase \[m\].
    pub final_position_error: f64,
    /// Largest $|z_1|$.
    pub max_z1: f64,
    /// Largest $|z_2|$.
    pub max_z2: f64,
    /// RMS of the attitude errors $\tilde\phi, \tilde\theta, \tilde\psi$ \[rad\].
    pub rms_attitude_error: [f64; 3],
    /// Largest $|\tilde\phi|, |\tilde\theta|, |\tilde\psi|$ \[rad\].
    pub max_attitude_error: [f64; 3],
    /// Largest $|\theta|$, the pitch itself \[rad\].
    pub max_pitch: f64,
    /// Largest $\|z\|$ over the actuated DOF, the $z$ the Lyapunov argument covers.
    pub max_z_actuated: f64,
    /// Largest $\|z\|$ over the passive DOF (internal dynamics; 0 when all are actuated).
    pub max_z_internal: f64,
    /// Largest $V_1 + V_2$ over the actuated DOF.
    pub max_v_actuated: f64,
    /// Largest share of the passive DOF ([`crate::Record::v_internal`]).
    pub max_v_internal: f64,
    /// Logged samples inside the window.
    pub samples: usize,
    /// Whether the run covered the whole window (false when it stopped inside the phase).
    pub complete: bool,
}

/// A phase the run never reached (it stopped earlier): no metrics, only the window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseNotReached {
    /// Phase name.
    pub name: String,
    /// Window \[s\].
    pub start: f64,
    /// End \[s\].
    pub end: f64,
}

/// Metrics of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// Per phase the run reached (at least one logged sample inside its window).
    pub phases: Vec<PhaseMetrics>,
    /// Phases the run never reached (it stopped early); empty for a complete run.
    pub phases_not_reached: Vec<PhaseNotReached>,
    /// Largest $|z_1|$ overall.
    pub max_z1: f64,
    /// Largest $|z_2|$ overall.
    pub max_z2: f64,
    /// How the actuators serve each DOF in this run (all `fast` in the `paper` and `ideal`
    /// modes: the idealisation).
    pub services: [hauv_model::Service; 6],
    /// Time any thruster-actuated DOF asked for more than its limit \[s\] (τ is still applied
    /// ideally, as in the paper).
    pub thruster_saturation_time: f64,
    /// Time the ballast / battery loops were saturated at their rate limits \[s\].
    pub ballast_saturation_time: f64,
    /// Battery loop saturation time \[s\].
    pub battery_saturation_time: f64,
    /// Mechanical energy of the thrusters on the actuated DOFs, $\int \sum_i |\tau_i\nu_i|\,dt$
    /// with the τ the plant received \[J\].
    pub thruster_energy: f64,
    /// Water pumped, $\int|\dot\epsilon_b|\,dt$ \[kg\].
    pub ballast_pumped: f64,
    /// Ideal pump work against the ambient pressure, $\int g\,\max(z, 0)\,|\dot\epsilon_b|\,dt$
    /// \[J\] ($p\,|Q|$ with $p = \rho g z$, $Q = \dot\epsilon_b/\rho$; losses not modelled).
    pub ballast_energy: f64,
    /// Battery travel, $\int|\dot\epsilon_p|\,dt$ \[m\].
    pub battery_travel: f64,
    /// Range of ε_b over the run (logged samples and the final state).
    pub eps_b_range: [f64; 2],
    /// Range of the battery position.
    pub eps_p_range: [f64; 2],
    /// Simulated time reached \[s\].
    pub simulated: f64,
    /// The actuation mode.
    pub actuation: crate::Actuation,
    /// RMS over the logged samples of the unmet part of the demand, $\tau_d - Bu$, per DOF
    /// (zero outside the `allocation` mode) \[N, N·m\].
    pub unmet_rms: [f64; 6],
    /// Largest $|\tau_d - Bu|$ per DOF.
    pub unmet_max: [f64; 6],
    /// Allocation samples (every control sample, not only logged ones) that fell back to
    /// clipped least squares.
    pub flagged_samples: usize,
    /// Allocation samples clarabel solved at reduced accuracy.
    pub almost_solved_samples: usize,
    /// Allocation samples with no bound active, solved in closed form without clarabel.
    pub interior_samples: usize,
    /// Jet energy $\int \sum_j |u_j|\,|v_j|\,dt$ with $v_j$ the body velocity along jet $j$
    /// (`allocation` only; the useful mechanical work, pump losses not modelled) \[J\].
    pub jet_energy: f64,
    /// Early signs of trouble seen at the controller rate: chatter of a velocity error
    /// (a sampled loop at or near its stability limit), a lost heading ([`crate::watch`]).
    pub flags: Vec<crate::watch::Flag>,
}

/// Computes the metrics from the (decimated) log by the trapezoid/left-point rule.
///
/// # Example
/// ```
/// use hauv_sim::{Limits, Mission, metrics, simulate_with};
/// use std::sync::atomic::AtomicBool;
/// let p = hauv_model::ValidParams::folaga();
/// let run = simulate_with(&Mission::sampling(), &p, &Limits::new(100.0, 2e7, 2e5),
///                         &AtomicBool::new(false), &mut |_| {});
/// let m = metrics(&run, &p); // a run that never started reached no phase
/// assert!(m.phases.is_empty() && !m.phases_not_reached.is_empty());
/// # let (mission, p, run) = hauv_sim::doc_fixture::short_run(); // the sampling mission, 76 s
/// let m = metrics(&run, &p); // a completed run: each phase, in order
/// let names: Vec<&str> = m.phases.iter().map(|ph| ph.name.as_str()).collect();
/// assert_eq!(names, ["transit", "sampling", "resurface"]);
/// assert!(m.phases.iter().all(|ph| ph.max_position_error >= ph.rms_position_error));
/// ```
pub fn metrics(run: &Run, params: &hauv_model::VehicleParams) -> Metrics {
    let (tau_max, g) = (&params.tau_max, params.g);
    let recs = &run.log.records;
    let dt = if recs.len() > 1 {
        recs[1].t - recs[0].t
    } else {
        0.0
    };
    let pos = |r: &crate::log::Record| r.eta_tilde.fixed_rows::<3>(0).norm();
    let last_t = recs.last().map(|r| r.t);
    let mut phases = Vec::new();
    let mut phases_not_reached = Vec::new();
    for w in &run.phases {
        let inside: Vec<_> = recs
            .iter()
            .filter(|r| r.t >= w.start && r.t <= w.end)
            .collect();
        let (Some(last), Some(t_end)) = (inside.last(), last_t) else {
            phases_not_reached.push(PhaseNotReached {
                name: w.name.clone(),
                start: w.start,
                end: w.end,
            });
            continue;
        };
        let n = inside.len() as f64;
        phases.push(PhaseMetrics {
            name: w.name.clone(),
            start: w.start,
            end: w.end,
            rms_position_error: (inside.iter().map(|r| pos(r).powi(2)).sum::<f64>() / n).sqrt(),
            max_position_error: inside.iter().map(|r| pos(r)).fold(0.0, f64::max),
            final_position_error: pos(last),
            max_z1: inside.iter().map(|r| r.z1.amax()).fold(0.0, f64::max),
            max_z2: inside.iter().map(|r| r.z2.amax()).fold(0.0, f64::max),
            rms_attitude_error: std::array::from_fn(|k| {
                (inside
                    .iter()
                    .map(|r| r.eta_tilde[3 + k].powi(2))
                    .sum::<f64>()
                    / n)
                    .sqrt()
            }),
            max_attitude_error: std::array::from_fn(|k| {
                inside
                    .iter()
                    .map(|r| r.eta_tilde[3 + k].abs())
                    .fold(0.0, f64::max)
            }),
            max_pitch: inside.iter().map(|r| r.eta[4].abs()).fold(0.0, f64::max),
            max_z_actuated: inside
                .iter()
                .map(|r| r.z_actuated().norm())
                .fold(0.0, f64::max),
            max_z_internal: inside
                .iter()
                .map(|r| r.z_internal().norm())
                .fold(0.0, f64::max),
            max_v_actuated: inside.iter().map(|r| r.v1 + r.v2).fold(0.0, f64::max),
            max_v_internal: inside.iter().map(|r| r.v_internal).fold(0.0, f64::max),
            samples: inside.len(),
            complete: run.failure.is_none() || t_end + dt > w.end,
        });
    }
    let fold = |f: &dyn Fn(&crate::log::Record) -> f64| recs.iter().map(f).fold(0.0, f64::max);
    let sum = |f: &dyn Fn(&crate::log::Record) -> f64| recs.iter().map(f).sum::<f64>() * dt;
    let actuated: Vec<usize> = (0..6).filter(|i| tau_max[*i] > 0.0).collect();
    // seeded with the final (last finite) state, so that the range is defined for any log
    let range = |f: &dyn Fn(&crate::log::Record) -> f64, last: f64| {
        [
            recs.iter().map(f).fold(last, f64::min),
            recs.iter().map(f).fold(last, f64::max),
        ]
    };
    Metrics {
        phases,
        phases_not_reached,
        max_z1: fold(&|r| r.z1.amax()),
        max_z2: fold(&|r| r.z2.amax()),
        services: run.services,
        thruster_saturation_time: sum(&|r| if r.saturated { 1.0 } else { 0.0 }),
        ballast_saturation_time: sum(&|r| if r.eps_saturated.0 { 1.0 } else { 0.0 }),
        battery_saturation_time: sum(&|r| if r.eps_saturated.1 { 1.0 } else { 0.0 }),
        thruster_energy: sum(&|r| {
            actuated
                .iter()
                .map(|i| (r.tau_applied[*i] * r.nu[*i]).abs())
                .sum()
        }),
        ballast_pumped: sum(&|r| r.eps_b_dot.abs()),
        ballast_energy: sum(&|r| g * r.eta[2].max(0.0) * r.eps_b_dot.abs()),
        battery_travel: sum(&|r| r.eps_p_dot.abs()),
        eps_b_range: range(&|r| r.eps_b, run.final_state.eps.b),
        eps_p_range: range(&|r| r.eps_p, run.final_state.eps.p.x),
        simulated: run.t_end,
        actuation: run.actuation,
        unmet_rms: std::array::from_fn(|i| {
            let n = recs.len().max(1) as f64;
            (recs.iter().map(|r| r.unmet[i].powi(2)).sum::<f64>() / n).sqrt()
        }),
        unmet_max: std::array::from_fn(|i| {
            recs.iter().map(|r| r.unmet[i].abs()).fold(0.0, f64::max)
        }),
        flagged_samples: run.flagged_samples,
        almost_solved_samples: run.almost_solved_samples,
        interior_samples: run.interior_samples,
        // each jet's thrust times the speed of its nozzle along its direction, d·(v + ω ∧ r)
        jet_energy: sum(&|r| {
            let v = nalgebra::Vector3::new(r.nu[0], r.nu[1], r.nu[2]);
            let w = nalgebra::Vector3::new(r.nu[3], r.nu[4], r.nu[5]);
            params
                .jets
                .iter()
                .zip(r.thrust)
                .map(|(j, u)| {
                    let vel = v + w.cross(&nalgebra::Vector3::from(j.position));
                    (u * nalgebra::Vector3::from(j.direction).dot(&vel)).abs()
                })
                .sum()
        }),
        flags: run.flags.clone(),
    }
}

#[cfg(test)]
#[path = "metrics_tests.rs"]
mod tests;
