//! The closed loop of Sec. V: reference → controller (at its sample time, zero-order hold) →
//! [`Actuator`] (ideal, or the real actuators) → complete plant with current and $F_m$ → log.

use crate::actuation::Actuation;
use crate::actuator::Actuator;
use crate::integrators::{StepError, Tolerances, dopri, rk4_step_from};
use crate::limits::Limits;
use crate::log::{Log, Record};
use crate::mission::{Integrator, Mission, PhaseWindow};
use hauv_alloc::{AllocStatus, Allocation};
use hauv_control::{ControlOutput, Controller, Measurement, ModelForce, RefPoint, Reference};
use hauv_model::{
    ModelError, Plant, PlantDerivative, PlantInput, PlantState, STATE_DIM, ValidParams,
};
use nalgebra::SVector;
use std::sync::atomic::{AtomicBool, Ordering};
use thiserror::Error;

/// Why a run stopped early. The log up to that time is kept in [`Run::log`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// The model failed (NaN, pitch singularity, M not positive definite).
    #[error("t = {t:.3} s: {source} (state: {state})")]
    Model {
        /// Simulated time.
        t: f64,
        /// The state, printed.
        state: String,
        /// The model's error.
        source: ModelError,
    },
    /// The state left any plausible range. `state` is the last finite state, at `t`.
    #[error("t = {t:.3} s: diverged: {what} (last finite state, at t = {t:.3} s: {state})")]
    Diverged {
        /// Simulated time.
        t: f64,
        /// Which bound was crossed.
        what: String,
        /// The state, printed.
        state: String,
    },
    /// Stopped from outside (SIGINT/SIGTERM in `hauv simulate`): the run up to `t` is kept.
    #[error("t = {t:.3} s: interrupted (last state: {state})")]
    Interrupted {
        /// Simulated time when the stop was noticed.
        t: f64,
        /// The state, printed.
        state: String,
    },
    /// The mission exceeds a resource limit ([`crate::Limits`]); nothing was simulated.
    #[error("{0}")]
    LimitExceeded(String),
    /// The adaptive integrator could not meet its tolerance.
    #[error("t = {t:.3} s: the adaptive step fell below its minimum (state: {state})")]
    StepTooSmall {
        /// Simulated time.
        t: f64,
        /// The state, printed.
        state: String,
    },
}

/// A finished (or failed) run.
#[derive(Debug, Clone)]
pub struct Run {
    /// The log (decimated).
    pub log: Log,
    /// The phase windows of the reference.
    pub phases: Vec<PhaseWindow>,
    /// The final plant state.
    pub final_state: PlantState,
    /// Why it stopped early, if it did.
    pub failure: Option<SimError>,
    /// Plant steps taken.
    pub steps: usize,
    /// Simulated time reached \[s\] (the end of the last completed controller sample).
    pub t_end: f64,
    /// How τ reached the plant.
    pub actuation: Actuation,
    /// Allocation samples that fell back to clipped least squares (flagged).
    pub flagged_samples: usize,
    /// Allocation samples solved at reduced accuracy.
    pub almost_solved_samples: usize,
    /// Allocation samples with no bound active, solved in closed form
    /// ([`AllocStatus::Interior`]).
    pub interior_samples: usize,
    /// Early signs of trouble seen at the controller rate ([`crate::watch`]): chatter of a
    /// velocity error, a lost heading.
    pub flags: Vec<crate::watch::Flag>,
    /// How the actuators served each DOF ([`hauv_control::Controller::services`]).
    pub services: [hauv_model::Service; 6],
}

fn show(x: &PlantState) -> String {
    format!(
        "η = {:?}, ν = {:?}, ε_p = {:?}, ε_b = {}",
        x.eta.as_slice(),
        x.nu.as_slice(),
        x.eps.p.as_slice(),
        x.eps.b
    )
}

/// Everything a closed-loop run needs, built from a mission and the plant's parameters.
pub struct ClosedLoop {
    /// The complete plant.
    pub plant: Plant,
    /// The controller (with its own parameter estimates).
    pub controller: Controller,
    /// The reference.
    pub reference: Reference,
    /// The phase windows.
    pub phases: Vec<PhaseWindow>,
    /// The mission.
    pub mission: Mission,
    /// Current plant state.
    pub state: PlantState,
    /// Current time.
    pub t: f64,
    /// Step attempts of the adaptive integrator so far (RK4 steps are counted up front by
    /// [`Limits::check`]).
    pub adaptive_steps: usize,
    /// Most adaptive step attempts allowed over the run ([`Limits::max_steps`]).
    pub max_adaptive_steps: usize,
    /// How τ reaches the plant, with the allocator in `allocation` mode.
    pub actuator: Actuator,
    /// Allocation samples that fell back to clipped least squares (flagged).
    pub flagged_samples: usize,
    /// Allocation samples clarabel solved at reduced accuracy (`AlmostSolved`).
    pub almost_solved_samples: usize,
    /// Allocation samples with no bound active, solved in closed form (`Interior`).
    pub interior_samples: usize,
    /// Watches every sample for chatter and heading loss.
    pub watch: crate::watch::Watch,
}

impl ClosedLoop {
    /// Builds the loop: plant (corrected form) with the mission's current, the controller with
    /// the mission's parameter errors, the vehicle trimmed and at rest at $\eta_d(0)$, and the
    /// allocator when the mission's actuation is `allocation`.
    ///
    /// # Example
    /// ```
    /// use hauv_sim::{ClosedLoop, Mission};
    /// let m = Mission::sampling();
    /// let cl = ClosedLoop::new(&m, &hauv_model::ValidParams::folaga());
    /// assert_eq!(cl.t, 0.0);
    /// assert_eq!(cl.state.eta, cl.reference.at(0.0).eta); // starts on the reference
    /// ```
    pub fn new(mission: &Mission, params: &ValidParams) -> Self {
        let plant = Plant::new(params.clone())
            .with_current(mission.current)
            .with_neglected_dynamics(mission.neglected_dynamics);
        let actuator = Actuator::new(mission, params);
        // the controller knows which DOF the vehicle can push: all six in the paper's
        // idealisation, the rows of [B | G] with the real actuators
        let mut controller = Controller::new(
            mission.controller.clone(),
            mission.controller_estimates(params),
        );
        if let Some(services) = actuator.services() {
            controller = controller.with_services(services);
        }
        let (reference, phases) = mission.reference();
        let mut state = PlantState::at_rest(params);
        // start on the reference: η_d(0) is within 0.25 % of each leg from `start` (TAIL)
        state.eta = reference.at(0.0).eta;
        ClosedLoop {
            plant,
            controller,
            reference,
            phases,
            mission: mission.clone(),
            state,
            t: 0.0,
            adaptive_steps: 0,
            max_adaptive_steps: Limits::default().max_steps as usize,
            actuator,
            flagged_samples: 0,
            almost_solved_samples: 0,
            interior_samples: 0,
            watch: crate::watch::Watch::default(),
        }
    }

    fn measurement(&self) -> Measurement {
        Measurement {
            eta: self.state.eta,
            nu: self.state.nu,
            eps: self.state.eps,
            eps_dot: self.state.eps_dot,
        }
    }

    /// Counts an allocation sample by its status: a fallback, a solve at reduced accuracy, or
    /// one in closed form.
    fn tally(&mut self, status: AllocStatus) {
        if status.is_flagged() {
            self.flagged_samples += 1;
        } else if status == AllocStatus::AlmostSolved {
            self.almost_solved_samples += 1;
        } else if status == AllocStatus::Interior {
            self.interior_samples += 1;
        }
    }

    /// One controller sample: compute τ and the ε-commands, integrate the plant over the sample
    /// period with them held, advance the controller. With `record`, also returns the record of
    /// the sample's start (it costs a plant derivative and a model evaluation, so it is only
    /// built for the samples that are logged).
    ///
    /// # Example
    /// ```
    /// use hauv_sim::{ClosedLoop, Mission};
    /// let m = Mission::sampling();
    /// let mut cl = ClosedLoop::new(&m, &hauv_model::ValidParams::folaga());
    /// let rec = cl.step(true).unwrap().unwrap(); // one controller sample, logged
    /// assert_eq!(rec.t, 0.0);
    /// assert!((cl.t - m.controller.sample_time).abs() < 1e-15);
    /// ```
    pub fn step(&mut self, record: bool) -> Result<Option<Record>, SimError> {
        let t = self.t;
        let r = self.reference.at(t);
        let m = self.measurement();
        // a logged sample also keeps the controller's model at m, for the disturbance it sees
        let mut model = None;
        let out = if record {
            let (out, mf) = self
                .controller
                .compute_with_model(&r, &m)
                .map_err(|e| self.fail(e))?;
            model = Some(mf);
            out
        } else {
            self.controller.compute(&r, &m).map_err(|e| self.fail(e))?
        };
        self.watch.observe(t, &out.z2, out.eta_tilde[5]);
        let (u, alloc) = self.actuator.actuate(&out, &m);
        if let Some(al) = &alloc {
            self.tally(al.status);
        }
        // a logged sample evaluates the plant at its start for the record: that is also the
        // first stage of the integration, which then need not evaluate it again
        let (mut record, k1) = if let Some(model) = &model {
            let dx = self
                .plant
                .derivative(&self.state, &u)
                .map_err(|e| self.fail(e))?;
            let rec = self.record(&r, &out, model, &u, &dx, alloc.as_ref());
            (Some(rec), Some(dx.to_vector()))
        } else {
            (None, None)
        };
        let x1 = self.integrate(&u, k1)?;
        match &alloc {
            Some(al) => self.controller.advance_with(&out, &r, &m, &al.shortfall),
            None => self.controller.advance(&out, &r, &m),
        }
        if let Some(rec) = &mut record {
            rec.held_integral = self.controller.state.held.integral;
            rec.held_beta = self.controller.state.held.beta;
        }
        self.check_divergence(&x1, record.as_ref())?;
        self.state = PlantState::from_vector(&x1);
        self.t = t + self.controller.settings.sample_time;
        Ok(record)
    }

    /// A model failure at the current time and state.
    fn fail(&self, e: ModelError) -> SimError {
        SimError::Model {
            t: self.t,
            state: show(&self.state),
            source: e,
        }
    }

    /// The record of the sample's start from the plant's derivative `dx` there under the
    /// input and the controller's `model` at the measurement: the disturbance the controller's
    /// model sees, and what the allocation did.
    fn record(
        &self,
        r: &RefPoint,
        out: &ControlOutput,
        model: &ModelForce,
        u: &PlantInput,
        dx: &PlantDerivative,
        alloc: Option<&Allocation>,
    ) -> Record {
        // the controller's model force from the terms its law evaluated at this measurement
        // (Controller::model_force would evaluate them again)
        let d_seen = out.tau - model.at(&dx.nu_dot);
        let mut rec = Record::new(
            self.t,
            r,
            &self.state,
            out,
            &self.controller.state.beta,
            &d_seen,
            &self.plant.params().tau_max,
        );
        rec.tau_applied = u.tau;
        rec.eps_cmd = [u.eps_cmd.p_rate, u.eps_cmd.b_rate];
        if let Some(al) = alloc {
            rec.thrust = al.thrust;
            rec.unmet = al.unmet;
            rec.shortfall = al.shortfall;
            rec.flagged = al.status.is_flagged();
            rec.almost_solved = al.status == AllocStatus::AlmostSolved;
            rec.box_excess = al.box_excess;
        }
        rec
    }

    /// The plant's state at the end of the sample, the input held: `n` RK4 steps of at most
    /// `sim.dt`, or the adaptive Dormand–Prince within the run's step budget.
    /// `k1`, when known, is the plant's derivative at the sample's start (the first RK4 stage).
    fn integrate(
        &mut self,
        u: &PlantInput,
        k1: Option<SVector<f64, STATE_DIM>>,
    ) -> Result<SVector<f64, STATE_DIM>, SimError> {
        let (t, ts) = (self.t, self.controller.settings.sample_time);
        let plant = &self.plant;
        let f = |x: &SVector<f64, STATE_DIM>| plant.rhs(x, u);
        let x0 = self.state.to_vector();
        match self.mission.sim.integrator {
            Integrator::Rk4 => {
                let n = (ts / self.mission.sim.dt).round() as usize;
                let h = ts / n as f64;
                let mut x = x0;
                let mut known = k1;
                for _ in 0..n {
                    let k1 = match known.take() {
                        Some(k1) => k1,
                        None => f(&x).map_err(|e| self.fail(e))?,
                    };
                    x = rk4_step_from(&f, &x, &k1, h).map_err(|e| self.fail(e))?;
                }
                Ok(x)
            }
            Integrator::Dopri => {
                let tol = Tolerances {
                    rtol: self.mission.sim.rtol,
                    atol: self.mission.sim.atol,
                    max_steps: self.max_adaptive_steps.saturating_sub(self.adaptive_steps),
                };
                let mut h = ts / 4.0;
                match dopri(&f, &x0, t, t + ts, tol, &mut h) {
                    Ok((x, n)) => {
                        self.adaptive_steps += n;
                        Ok(x)
                    }
                    Err(StepError::TooManySteps { t }) => Err(SimError::LimitExceeded(format!(
                        "t = {t:.3} s: the adaptive integrator needs more than {} steps (--max-steps); loosen sim.rtol / sim.atol",
                        self.max_adaptive_steps
                    ))),
                    Err(StepError::Rhs(e)) => Err(self.fail(e)),
                    Err(StepError::StepTooSmall { t }) => Err(SimError::StepTooSmall {
                        t,
                        state: show(&self.state),
                    }),
                }
            }
        }
    }

    /// Divergence at the end of the sample (a non-finite state, a speed or angular rate
    /// beyond 20 m/s or rad/s) or a non-finite logged quantity: the error names the sample
    /// and keeps the last finite state, the one at its start.
    fn check_divergence(
        &self,
        x1: &SVector<f64, STATE_DIM>,
        record: Option<&Record>,
    ) -> Result<(), SimError> {
        let (t, ts) = (self.t, self.controller.settings.sample_time);
        let next = PlantState::from_vector(x1);
        let diverged = if !x1.iter().all(|v| v.is_finite()) {
            Some("non-finite state".to_string())
        } else if next.nu.fixed_rows::<3>(0).norm() > 20.0 {
            Some(format!(
                "speed {:.1} m/s > 20 m/s",
                next.nu.fixed_rows::<3>(0).norm()
            ))
        } else if next.nu.fixed_rows::<3>(3).norm() > 20.0 {
            Some(format!(
                "angular rate {:.1} rad/s > 20 rad/s",
                next.nu.fixed_rows::<3>(3).norm()
            ))
        } else {
            None
        };
        if let Some(what) = diverged {
            return Err(SimError::Diverged {
                t,
                what: format!("{what} within the sample [{t:.3}, {:.3}] s", t + ts),
                state: show(&self.state),
            });
        }
        if let Some(rec) = record
            && !rec.is_finite()
        {
            return Err(SimError::Diverged {
                t,
                what: "a logged quantity (τ, z, V or a Lyapunov rate) is not finite".into(),
                state: show(&self.state),
            });
        }
        Ok(())
    }
}

/// Runs a mission to its end (or to the first failure), logging every `log_every` seconds.
/// `progress` is called with the fraction done.
///
/// # Example
/// ```no_run
/// let mission = hauv_sim::Mission::sampling();
/// let run = hauv_sim::simulate(&mission, &hauv_model::ValidParams::folaga(), &mut |_| {});
/// assert!(run.failure.is_none());
/// ```
pub fn simulate(mission: &Mission, params: &ValidParams, progress: &mut dyn FnMut(f64)) -> Run {
    let never = AtomicBool::new(false);
    simulate_with(mission, params, &Limits::default(), &never, progress)
}

/// [`simulate`] with explicit resource limits and a stop flag: when `stop` becomes true (a
/// signal handler sets it) the run ends at the next controller sample with
/// [`SimError::Interrupted`], keeping everything simulated so far. A mission beyond `limits`
/// is not started: the run comes back empty with [`SimError::LimitExceeded`].
///
/// # Example
/// ```
/// use hauv_sim::{Limits, Mission, SimError, simulate_with};
/// use std::sync::atomic::AtomicBool;
/// // a cap on simulated time shorter than the mission: refused before it starts, with the field
/// let short = Limits::new(100.0, 2.0e7, 2.0e5);
/// let run = simulate_with(&Mission::sampling(), &hauv_model::ValidParams::folaga(), &short,
///                         &AtomicBool::new(false), &mut |_| {});
/// assert!(matches!(run.failure, Some(SimError::LimitExceeded(_))));
/// assert!(run.log.records.is_empty());
/// ```
pub fn simulate_with(
    mission: &Mission,
    params: &ValidParams,
    limits: &Limits,
    stop: &AtomicBool,
    progress: &mut dyn FnMut(f64),
) -> Run {
    simulate_into(mission, params, limits, stop, progress, Vec::new())
}

/// [`simulate_with`] logging into `buffer`, which is cleared first and whose capacity the
/// run's [`Log`] keeps: a caller that flies many runs one after another (a campaign's worker)
/// hands each run's records back as the next run's buffer. A campaign run logs every
/// controller sample (≈ 10⁵ records, ≈ 0.1 GB): allocated afresh, the allocator maps it from
/// the kernel and returns it at every run, and the page faults of touching it again cost
/// ≈ 10 % of a campaign's time. The run is the same whatever the buffer held.
///
/// # Example
/// ```
/// use hauv_sim::{Limits, simulate_into};
/// use std::sync::atomic::AtomicBool;
/// let (m, p, first) = hauv_sim::doc_fixture::short_run();
/// let (fresh, cap) = (first.log.records.clone(), first.log.records.capacity());
/// let never = AtomicBool::new(false);
/// let again = simulate_into(&m, &p, &Limits::default(), &never, &mut |_| {}, first.log.records);
/// assert_eq!(again.log.records.capacity(), cap); // the buffer was reused, not reallocated
/// assert_eq!(again.log.records, fresh); // and the run is the same
/// ```
pub fn simulate_into(
    mission: &Mission,
    params: &ValidParams,
    limits: &Limits,
    stop: &AtomicBool,
    progress: &mut dyn FnMut(f64),
    mut buffer: Vec<Record>,
) -> Run {
    buffer.clear();
    let mut cl = ClosedLoop::new(mission, params);
    cl.max_adaptive_steps = limits.max_steps.min(usize::MAX as f64) as usize;
    if let Err(e) = limits.check(mission, "mission") {
        return Run {
            log: Log { records: buffer },
            phases: cl.phases.clone(),
            final_state: cl.state,
            failure: Some(SimError::LimitExceeded(e.to_string())),
            steps: 0,
            t_end: 0.0,
            actuation: mission.actuation,
            flagged_samples: 0,
            almost_solved_samples: 0,
            interior_samples: 0,
            flags: Vec::new(),
            services: cl.controller.services,
        };
    }
    let ts = mission.controller.sample_time;
    let t_end = mission.duration();
    let n = (t_end / ts).ceil() as usize;
    let every = ((mission.sim.log_every / ts).round() as usize).max(1);
    let mut log = Log { records: buffer };
    let mut failure = None;
    let mut last_pct = -1i64;
    for k in 0..n {
        if stop.load(Ordering::Relaxed) {
            failure = Some(SimError::Interrupted {
                t: cl.t,
                state: show(&cl.state),
            });
            break;
        }
        match cl.step(k % every == 0) {
            Ok(rec) => log.records.extend(rec),
            Err(e) => {
                failure = Some(e);
                break;
            }
        }
        let pct = (k * 100 / n) as i64;
        if pct != last_pct {
            progress(k as f64 / n as f64);
            last_pct = pct;
        }
    }
    progress(1.0);
    let steps = ((cl.t / ts).round() as usize) * ((ts / mission.sim.dt).round() as usize);
    Run {
        log,
        phases: cl.phases.clone(),
        final_state: cl.state,
        failure,
        steps,
        t_end: cl.t,
        actuation: mission.actuation,
        flagged_samples: cl.flagged_samples,
        almost_solved_samples: cl.almost_solved_samples,
        interior_samples: cl.interior_samples,
        flags: cl.watch.flags,
        services: cl.controller.services,
    }
}

#[cfg(test)]
mod tests {
    use super::{AllocStatus, ClosedLoop};
    use crate::Mission;
    use clarabel::solver::SolverStatus;

    /// Each allocation status lands in its own count, once: clarabel's reduced-accuracy
    /// `AlmostSolved` cannot be produced on demand by a run, so the tally is tested directly.
    #[test]
    fn each_allocation_status_is_counted_in_its_own_tally() {
        let mut cl = ClosedLoop::new(
            &Mission::sampling_real(),
            &hauv_model::ValidParams::folaga(),
        );
        for s in [
            AllocStatus::Solved,
            AllocStatus::Interior,
            AllocStatus::AlmostSolved,
            AllocStatus::Clamped,
            AllocStatus::Fallback(SolverStatus::MaxIterations),
            AllocStatus::AlmostSolved,
            AllocStatus::Fallback(SolverStatus::NumericalError),
            AllocStatus::Fallback(SolverStatus::PrimalInfeasible),
        ] {
            cl.tally(s);
        }
        assert_eq!(
            (
                cl.flagged_samples,
                cl.almost_solved_samples,
                cl.interior_samples
            ),
            (4, 2, 1)
        );
    }

    /// A logged sample reuses its record's plant derivative as the first RK4 stage and its
    /// law's model terms for the disturbance: both must be what recomputing them gives, bit
    /// for bit (the built-in missions' outputs were byte-identical before and after).
    #[test]
    fn a_logged_sample_advances_and_records_as_if_recomputed() {
        let params = hauv_model::ValidParams::folaga();
        for mission in [Mission::sampling(), Mission::sampling_real()] {
            let (mut logged, mut quiet) = (
                ClosedLoop::new(&mission, &params),
                ClosedLoop::new(&mission, &params),
            );
            // 600 samples: through the dive's start, thrusters and ε-servos all moving
            for k in 0..600 {
                let (x, m) = (logged.state, logged.measurement());
                let rec = logged.step(true).unwrap().expect("logged");
                assert!(quiet.step(false).unwrap().is_none());
                assert_eq!(logged.state, quiet.state, "sample {k}");
                // the disturbance as Controller::model_force computes it from scratch
                let dx = logged
                    .plant
                    .derivative(
                        &x,
                        &hauv_model::PlantInput {
                            tau: rec.tau_applied,
                            eps_cmd: hauv_model::EpsCommand {
                                p_rate: rec.eps_cmd[0],
                                b_rate: rec.eps_cmd[1],
                            },
                        },
                    )
                    .unwrap();
                let model = logged.controller.model_force(&m, &dx.nu_dot).unwrap();
                assert_eq!(rec.d, rec.tau - model, "sample {k}");
            }
            assert!(logged.state.nu.norm() > 0.0, "the vehicle moved");
        }
    }
}
