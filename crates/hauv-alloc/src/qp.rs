//! The allocation QP (see the crate docs for the formulation), solved by clarabel with the
//! solver reused between samples.

use crate::fallback::{clipped_wls, unconstrained_minimiser};
use crate::settings::AllocSettings;
use crate::shortfall::{self, Rate};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use hauv_model::{
    ConfigMatrix, EpsCommand, Epsilon, N_JETS, Service, VehicleParams, configuration_matrix,
    dof_services, reach, restoring_gradient,
};
use nalgebra::{SMatrix, SVector, Vector6};
use thiserror::Error;

/// Decision variables: the jet thrusts and the two ε-rates.
pub const NV: usize = N_JETS + 2;
/// Box constraints: an upper and a lower bound per variable.
const NC: usize = 2 * NV;

/// Why an allocator cannot be built.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum AllocError {
    /// A setting is out of range.
    #[error("allocation settings: {0}")]
    Settings(String),
    /// clarabel refused the problem data.
    #[error("clarabel: {0}")]
    Solver(String),
}

/// What the allocator needs at a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AllocInput {
    /// The controller's demand $\tau_d$.
    pub tau_d: Vector6<f64>,
    /// $\eta$ (attitude for $G$).
    pub eta: Vector6<f64>,
    /// $\epsilon$ (for $G$ and the tank and travel bounds).
    pub eps: Epsilon<f64>,
}

/// How a sample was solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AllocStatus {
    /// No bound active: the objective's unconstrained minimiser lies inside the box, so it is
    /// the solution (KKT with zero multipliers), computed in closed form without clarabel.
    Interior,
    /// clarabel: `Solved`.
    Solved,
    /// clarabel: `AlmostSolved` (reduced accuracy, used, counted).
    AlmostSolved,
    /// clarabel said `Solved` or `AlmostSolved`, but its iterate lay more than
    /// [`CLAMP_FLAG`] outside the box: used, clamped into it, and flagged.
    Clamped,
    /// Clipped weighted least squares, because clarabel returned this status.
    Fallback(SolverStatus),
}

/// Largest distance (in scaled variables, fractions of a limit) of clarabel's iterate outside
/// the box that is taken as the interior-point method's rounding: 10⁻⁶, a hundred times its
/// 10⁻⁸ feasibility tolerance. Beyond it the sample is [`AllocStatus::Clamped`] and flagged.
pub const CLAMP_FLAG: f64 = 1e-6;

impl AllocStatus {
    /// `Interior`, `Solved`, `AlmostSolved` or `Clamped`: not a fallback.
    ///
    /// # Example
    /// ```
    /// # use hauv_alloc::{AllocInput, AllocSettings, Allocator};
    /// # use hauv_model::{Epsilon, VehicleParams};
    /// # use nalgebra::Vector6;
    /// # let (p, mut a, input) = hauv_alloc::doc_fixture::surge_and_yaw_at_5_m();
    /// # let (eta, eps) = (input.eta, input.eps);
    /// let al = a.allocate(&input);
    /// assert!(al.status.is_solved() && !al.status.is_flagged());
    /// ```
    pub fn is_solved(&self) -> bool {
        !matches!(self, AllocStatus::Fallback(_))
    }
    /// A fallback sample (flagged in the run summary).
    ///
    /// # Example
    /// ```
    /// # use hauv_alloc::{AllocInput, AllocSettings, Allocator};
    /// # use hauv_model::{Epsilon, VehicleParams};
    /// # use nalgebra::Vector6;
    /// # let (p, mut a, input) = hauv_alloc::doc_fixture::surge_and_yaw_at_5_m();
    /// # let (eta, eps) = (input.eta, input.eps);
    /// assert_eq!(a.allocate(&input).status.is_flagged(), false);
    /// ```
    pub fn is_flagged(&self) -> bool {
        matches!(self, AllocStatus::Fallback(_) | AllocStatus::Clamped)
    }
    /// The status's name, as records and summaries print it.
    ///
    /// # Example
    /// ```
    /// assert_eq!(hauv_alloc::AllocStatus::AlmostSolved.name(), "almost-solved");
    /// ```
    pub fn name(&self) -> &'static str {
        match self {
            AllocStatus::Interior => "interior",
            AllocStatus::Solved => "solved",
            AllocStatus::AlmostSolved => "almost-solved",
            AllocStatus::Clamped => "clamped",
            AllocStatus::Fallback(_) => "fallback",
        }
    }
}

/// The result of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocation {
    /// Jet thrusts $u$ \[N\].
    pub thrust: [f64; N_JETS],
    /// ε-rate commands (battery along $x$, ballast).
    pub eps_rate: EpsCommand,
    /// What the jets produce now, $B u$: the only generalised force the plant receives.
    pub achieved: Vector6<f64>,
    /// $\tau_d - B u$ per DOF.
    pub unmet: Vector6<f64>,
    /// The reference the QP matched, $\tau_{ref}$ (filtered in the slow DOF).
    pub reference: Vector6<f64>,
    /// $B u - G H r$: the force the allocation plans, the ε part at the horizon.
    pub planned: Vector6<f64>,
    /// The part of $\tau_d$ the actuators cannot deliver *now or at their limits*, per DOF —
    /// what the controller's anti-windup reads: in a fast DOF the unmet part when it exceeds
    /// [`FAST_SHORT_FRACTION`](crate::FAST_SHORT_FRACTION) (1 %) of the jets' reach there (the thrust penalty leaves ≈ 10⁻³ of a demand unmet by
    /// design); in a slow DOF the gap $\tau_{ref} - (Bu - GHr)$ when the ε-rate that serves it
    /// is pinned at a bound of its box (rate limit, or tank or travel at the horizon) on the
    /// side the gap needs — a rate inside its box is the loop's lag, not a shortfall; in a
    /// passive DOF all of $\tau_d$. Zero elsewhere.
    pub shortfall: Vector6<f64>,
    /// Distance of clarabel's raw iterate outside the box before it was clamped into it
    /// (scaled variables; 0 for the fallback, whose solution is clipped by construction).
    pub box_excess: f64,
    /// Solver outcome.
    pub status: AllocStatus,
    /// clarabel iterations (0 when it was not called).
    pub iterations: u32,
}

/// One solve ([`Allocator::solve_raw`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solve {
    /// The scaled solution, inside the box.
    pub x: SVector<f64, NV>,
    /// How far clarabel's iterate lay outside the box before the clamp (0 for the fallback).
    pub box_excess: f64,
    /// The outcome.
    pub status: AllocStatus,
    /// clarabel iterations (0 when it was not called).
    pub iterations: u32,
}

/// The allocator: problem data, the clarabel solver (built once), the last thrust and the
/// filter state.
pub struct Allocator {
    params: VehicleParams,
    settings: AllocSettings,
    ts: f64,
    b: ConfigMatrix,
    /// Variable scales: $\bar u_j$, $\bar r_p$, $\bar r_b$.
    scale: SVector<f64, NV>,
    solver: DefaultSolver<f64>,
    u_prev: [f64; N_JETS],
    tau_filtered: Option<Vector6<f64>>,
    /// How each DOF is served ([`dof_services`]).
    services: [Service; 6],
    /// The jets' reach per DOF (sum over the jets) \[N, N·m\].
    jet_reach: [f64; 6],
    /// The penalty $\lambda_{r,k}$ of each ε-rate (battery, ballast).
    eps_penalties: [f64; 2],
    /// The box slacks $s = b - A\tilde x$ of the last solve when it was [`AllocStatus::Interior`]
    /// (its multipliers are zero); `None` when clarabel solved it.
    interior_slacks: Option<[f64; NC]>,
    /// Reused buffers of the data updates (no allocation per sample).
    buf_p: Vec<f64>,
    buf_q: Vec<f64>,
    buf_b: Vec<f64>,
}

/// The upper triangle of a symmetric NV×NV matrix in clarabel's CSC order (column by column,
/// rows 0..=col), every entry kept even when zero so that the sparsity pattern never changes.
fn upper_values(h: &SMatrix<f64, NV, NV>) -> Vec<f64> {
    let mut v = Vec::with_capacity(NV * (NV + 1) / 2);
    fill_upper(h, &mut v);
    v
}

fn fill_upper(h: &SMatrix<f64, NV, NV>, v: &mut Vec<f64>) {
    v.clear();
    for c in 0..NV {
        for r in 0..=c {
            v.push(h[(r, c)]);
        }
    }
}

fn upper_csc(h: &SMatrix<f64, NV, NV>) -> CscMatrix<f64> {
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    for c in 0..NV {
        for r in 0..=c {
            rowval.push(r);
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(NV, NV, colptr, rowval, upper_values(h))
}

/// Box constraints $[I; -I]\,x + s = [hi; -lo]$, $s \ge 0$.
fn box_csc() -> CscMatrix<f64> {
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for c in 0..NV {
        rowval.extend([c, NV + c]);
        nzval.extend([1.0, -1.0]);
        colptr.push(rowval.len());
    }
    CscMatrix::new(NC, NV, colptr, rowval, nzval)
}

/// The QP of one sample in scaled variables $\tilde x = x / \text{scale}$: Hessian and linear
/// term of $\tfrac12 \tilde x^T P \tilde x + q^T \tilde x$, and the box bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Problem {
    /// $P$ (symmetric, positive definite).
    pub p: SMatrix<f64, NV, NV>,
    /// $q$.
    pub q: SVector<f64, NV>,
    /// Lower bounds of $\tilde x$.
    pub lo: SVector<f64, NV>,
    /// Upper bounds of $\tilde x$.
    pub hi: SVector<f64, NV>,
    /// The map from $\tilde x$ to the planned force, $A = [B \mid -G H]\,\mathrm{diag}(\text{scale})$.
    pub a: SMatrix<f64, 6, NV>,
    /// $\tau_{ref}$.
    pub reference: Vector6<f64>,
}

impl Problem {
    /// The objective at a scaled point.
    ///
    /// # Example
    /// ```
    /// # use hauv_alloc::{AllocInput, AllocSettings, Allocator};
    /// # use hauv_model::{Epsilon, VehicleParams};
    /// # use nalgebra::Vector6;
    /// # let (p, mut a, input) = hauv_alloc::doc_fixture::surge_and_yaw_at_5_m();
    /// # let (eta, eps) = (input.eta, input.eps);
    /// let pr = a.problem(&input);
    /// let (x, _, _) = a.solve(&pr);
    /// let zero = nalgebra::SVector::<f64, { hauv_alloc::NV }>::zeros();
    /// assert!(pr.objective(&x) <= pr.objective(&zero)); // the optimum beats doing nothing
    /// ```
    pub fn objective(&self, x: &SVector<f64, NV>) -> f64 {
        0.5 * (x.transpose() * self.p * x)[0] + self.q.dot(x)
    }
}

impl Allocator {
    /// Builds the allocator for a vehicle, with control sample time `ts` \[s\].
    ///
    /// # Example
    /// ```
    /// use hauv_alloc::{AllocError, AllocSettings, Allocator};
    /// let p = hauv_model::VehicleParams::folaga();
    /// assert!(Allocator::new(&p, AllocSettings::default(), 0.05).is_ok());
    /// assert!(matches!(Allocator::new(&p, AllocSettings::default(), 0.0), Err(AllocError::Settings(_))));
    /// ```
    pub fn new(
        params: &VehicleParams,
        settings: AllocSettings,
        ts: f64,
    ) -> Result<Self, AllocError> {
        settings
            .validate()
            .map_err(|e| AllocError::Settings(e.to_string()))?;
        if !(ts.is_finite() && ts > 0.0) {
            return Err(AllocError::Settings(format!(
                "sample time: expected > 0, found {ts}"
            )));
        }
        let b = configuration_matrix(&params.jets);
        let mut scale = SVector::<f64, NV>::zeros();
        for (j, jet) in params.jets.iter().enumerate() {
            scale[j] = jet.thrust_max.abs().max(jet.thrust_min.abs());
        }
        scale[N_JETS] = params.eps_p_rate_max;
        scale[N_JETS + 1] = params.eps_b_rate_max;
        let p0 = SMatrix::<f64, NV, NV>::identity();
        let q0 = vec![0.0; NV];
        let b0 = vec![1.0; NC];
        let cones = [NonnegativeConeT(NC)];
        let st = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .max_iter(settings.max_iter)
            // no time limit (clarabel's default is none; said explicitly): results must not
            // depend on the machine's load
            .time_limit(f64::INFINITY)
            .build()
            .map_err(|e| AllocError::Solver(format!("{e:?}")))?;
        let solver = DefaultSolver::new(&upper_csc(&p0), &q0, &box_csc(), &b0, &cones, st)
            .map_err(|e| AllocError::Solver(format!("{e:?}")))?;
        let r = reach(params);
        let jet_reach = std::array::from_fn(|i| r.jets.row(i).sum());
        // λ_r,k = eps_penalty × the largest weighted authority of rate k at the horizon,
        // max_i w_i (|G_ik| r̄_k H)²: each rate is penalised against what it can do
        let eps_penalties = std::array::from_fn(|k| {
            let a = (0..6)
                .map(|i| settings.weights[i] * (r.eps[(i, k)] * settings.horizon).powi(2))
                .fold(0.0, f64::max);
            let l = if a > 0.0 {
                settings.eps_penalty * a
            } else {
                settings.eps_penalty
            };
            l.clamp(crate::MIN_PENALTY, crate::MAX_WEIGHT)
        });
        Ok(Allocator {
            params: params.clone(),
            settings,
            ts,
            b,
            scale,
            solver,
            u_prev: [0.0; N_JETS],
            tau_filtered: None,
            interior_slacks: None,
            services: dof_services(params),
            jet_reach,
            eps_penalties,
            buf_p: Vec::with_capacity(NV * (NV + 1) / 2),
            buf_q: vec![0.0; NV],
            buf_b: vec![0.0; NC],
        })
    }

    /// How the actuators serve each DOF ([`hauv_model::dof_services`]): the controller reads it.
    ///
    /// # Example
    /// ```
    /// use hauv_alloc::{AllocSettings, Allocator};
    /// use hauv_model::Service;
    /// let a = Allocator::new(&hauv_model::VehicleParams::folaga(), AllocSettings::default(), 0.05).unwrap();
    /// assert_eq!(a.services()[3], Service::Passive); // roll
    /// ```
    pub fn services(&self) -> [Service; 6] {
        self.services
    }

    /// The penalty $\lambda_{r,k}$ of each ε-rate (battery, ballast): `eps_penalty` times the
    /// rate's largest weighted authority at the horizon, $\max_i w_i(|G_{ik}|\bar r_k H)^2$ at
    /// the level, neutral attitude — so that each rate closes its force gap at the same fraction
    /// per horizon, whatever its reach.
    ///
    /// # Example
    /// ```
    /// use hauv_alloc::{AllocSettings, Allocator};
    /// let p = hauv_model::VehicleParams::folaga();
    /// let s = AllocSettings::default();
    /// let a = Allocator::new(&p, s, 0.05).unwrap();
    /// let [battery, ballast] = a.eps_penalties();
    /// // the ballast against its heave reach (w₃ = 1): g·ṁ_max·H = 1.96 N
    /// let heave = (p.g * p.eps_b_rate_max * s.horizon).powi(2);
    /// assert!((ballast - s.eps_penalty * heave).abs() < 1e-12);
    /// assert!(battery < ballast / 20.0); // the battery's pitch reach is far smaller
    /// ```
    pub fn eps_penalties(&self) -> [f64; 2] {
        self.eps_penalties
    }

    /// The configuration matrix $B$.
    ///
    /// # Example
    /// ```
    /// # use hauv_alloc::{AllocInput, AllocSettings, Allocator};
    /// # use hauv_model::{Epsilon, VehicleParams};
    /// # use nalgebra::Vector6;
    /// # let (p, mut a, input) = hauv_alloc::doc_fixture::surge_and_yaw_at_5_m();
    /// # let (eta, eps) = (input.eta, input.eps);
    /// let b = a.config_matrix();
    /// assert_eq!((b.nrows(), b.ncols()), (6, 3)); // three jets
    /// ```
    pub fn config_matrix(&self) -> &ConfigMatrix {
        &self.b
    }

    /// The thrust of the last sample (the slew constraint starts from it).
    ///
    /// # Example
    /// ```
    /// # use hauv_alloc::{AllocInput, AllocSettings, Allocator};
    /// # use hauv_model::{Epsilon, VehicleParams};
    /// # use nalgebra::Vector6;
    /// # let (p, mut a, input) = hauv_alloc::doc_fixture::surge_and_yaw_at_5_m();
    /// # let (eta, eps) = (input.eta, input.eps);
    /// let al = a.allocate(&input);
    /// assert_eq!(a.last_thrust(), al.thrust);
    /// ```
    pub fn last_thrust(&self) -> [f64; N_JETS] {
        self.u_prev
    }

    /// $G = \partial g(\eta,\epsilon)/\partial(x_p, \epsilon_b)$, exactly (dual numbers).
    ///
    /// # Example
    /// ```
    /// # use hauv_alloc::{AllocInput, AllocSettings, Allocator};
    /// # use hauv_model::{Epsilon, VehicleParams};
    /// # use nalgebra::Vector6;
    /// # let (p, mut a, input) = hauv_alloc::doc_fixture::surge_and_yaw_at_5_m();
    /// # let (eta, eps) = (input.eta, input.eps);
    /// let g = a.restoring_gradient(&eta, &eps);
    /// // more water makes the vehicle heavier: g sits on the left of Eq. 6, so its heave
    /// // entry falls by the weight per kg, −g
    /// assert!((g[(2, 1)] + p.g).abs() < 1e-12);
    /// ```
    pub fn restoring_gradient(&self, eta: &Vector6<f64>, eps: &Epsilon<f64>) -> SMatrix<f64, 6, 2> {
        restoring_gradient(&self.params, eta, eps)
    }

    /// The QP of this sample (advances the low-pass filter of the slow demand).
    ///
    /// # Example
    /// ```
    /// # use hauv_alloc::{AllocInput, AllocSettings, Allocator};
    /// # use hauv_model::{Epsilon, VehicleParams};
    /// # use nalgebra::Vector6;
    /// # let (p, mut a, input) = hauv_alloc::doc_fixture::surge_and_yaw_at_5_m();
    /// # let (eta, eps) = (input.eta, input.eps);
    /// let pr = a.problem(&input);
    /// assert!(pr.p.cholesky().is_some()); // a strictly convex QP
    /// assert!((0..hauv_alloc::NV).all(|i| pr.lo[i] <= pr.hi[i]));
    /// ```
    pub fn problem(&mut self, input: &AllocInput) -> Problem {
        let s = &self.settings;
        let alpha = (self.ts / s.filter_time).min(1.0);
        let filtered = match self.tau_filtered {
            None => input.tau_d,
            Some(f) => f + (input.tau_d - f) * alpha,
        };
        self.tau_filtered = Some(filtered);
        let reference = Vector6::from_fn(|i, _| {
            if s.slow[i] {
                filtered[i]
            } else {
                input.tau_d[i]
            }
        });
        let g = self.restoring_gradient(&input.eta, &input.eps);
        let mut a = SMatrix::<f64, 6, NV>::zeros();
        a.fixed_view_mut::<6, N_JETS>(0, 0).copy_from(&self.b);
        a.fixed_view_mut::<6, 2>(0, N_JETS)
            .copy_from(&(-g * s.horizon));
        for c in 0..NV {
            let k = self.scale[c];
            for r in 0..6 {
                a[(r, c)] *= k;
            }
        }
        let w = SMatrix::<f64, 6, 6>::from_diagonal(&Vector6::from(s.weights));
        let mut reg = SVector::<f64, NV>::zeros();
        for j in 0..NV {
            reg[j] = if j < N_JETS {
                s.thrust_penalty
            } else {
                self.eps_penalties[j - N_JETS]
            };
        }
        let at_w = a.transpose() * w;
        let p = (at_w * a + SMatrix::<f64, NV, NV>::from_diagonal(&reg)) * 2.0;
        let q = -(at_w * reference) * 2.0;
        // bounds
        let mut lo = SVector::<f64, NV>::zeros();
        let mut hi = SVector::<f64, NV>::zeros();
        for (j, jet) in self.params.jets.iter().enumerate() {
            let slew = jet.slew_rate * self.ts;
            let l = jet.thrust_min.max(self.u_prev[j] - slew);
            let h = jet.thrust_max.min(self.u_prev[j] + slew);
            lo[j] = l / self.scale[j];
            hi[j] = h.max(l) / self.scale[j];
        }
        let (x_lo, x_hi) = self.params.eps_p_x_range();
        let hz = s.horizon;
        let bounds = [
            (x_lo, x_hi, input.eps.p.x, self.params.eps_p_rate_max),
            (
                0.0,
                self.params.eps_b_max,
                input.eps.b,
                self.params.eps_b_rate_max,
            ),
        ];
        for (k, (l, h, x, rmax)) in bounds.into_iter().enumerate() {
            let i = N_JETS + k;
            let rl = (-rmax).max(((l - x) / hz).min(0.0));
            let rh = rmax.min(((h - x) / hz).max(0.0));
            lo[i] = rl / self.scale[i];
            hi[i] = rh / self.scale[i];
        }
        Problem {
            p,
            q,
            lo,
            hi,
            a,
            reference,
        }
    }

    /// Solves a problem: in closed form when no bound is active ([`AllocStatus::Interior`]),
    /// else with the reused clarabel solver. Returns the scaled solution, the status and
    /// clarabel's iterations (the fallback's solution when clarabel does not solve it).
    ///
    /// # Example
    /// ```
    /// # use hauv_alloc::{AllocInput, AllocSettings, Allocator};
    /// # use hauv_model::{Epsilon, VehicleParams};
    /// # use nalgebra::Vector6;
    /// # let (p, mut a, input) = hauv_alloc::doc_fixture::surge_and_yaw_at_5_m();
    /// # let (eta, eps) = (input.eta, input.eps);
    /// let pr = a.problem(&input);
    /// let (x, status, iters) = a.solve(&pr);
    /// assert!(status.is_solved() && iters > 0);
    /// assert!((0..hauv_alloc::NV).all(|i| x[i] >= pr.lo[i] - 1e-8 && x[i] <= pr.hi[i] + 1e-8));
    /// ```
    pub fn solve(&mut self, pr: &Problem) -> (SVector<f64, NV>, AllocStatus, u32) {
        let s = self.solve_raw(pr);
        (s.x, s.status, s.iterations)
    }

    /// [`Allocator::solve`], with the distance of clarabel's raw iterate outside the box
    /// before the clamp ([`Solve::box_excess`]); a solve whose iterate lay more than
    /// [`CLAMP_FLAG`] outside is [`AllocStatus::Clamped`].
    ///
    /// # Example
    /// ```
    /// use hauv_alloc::{AllocInput, AllocSettings, Allocator};
    /// use hauv_model::{Epsilon, VehicleParams};
    /// use nalgebra::Vector6;
    /// let p = VehicleParams::folaga();
    /// let mut a = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
    /// let mut eta = Vector6::zeros();
    /// eta[2] = 5.0;
    /// let eps = Epsilon::new(p.eps_p_mid.into(), p.eps_b_neutral());
    /// // 500 N of surge: the stern jet's slew bound is active
    /// let pr = a.problem(&AllocInput { tau_d: Vector6::new(500.0, 0.0, 0.0, 0.0, 0.0, 0.0), eta, eps });
    /// let s = a.solve_raw(&pr);
    /// assert!(s.status.is_solved() && s.box_excess <= 1e-7);
    /// ```
    pub fn solve_raw(&mut self, pr: &Problem) -> Solve {
        if let Some(x) = unconstrained_minimiser(pr)
            && (0..NV).all(|i| pr.lo[i] <= x[i] && x[i] <= pr.hi[i])
        {
            let mut s = [0.0; NC];
            for i in 0..NV {
                s[i] = pr.hi[i] - x[i];
                s[NV + i] = x[i] - pr.lo[i];
            }
            self.interior_slacks = Some(s);
            return Solve {
                x,
                box_excess: 0.0,
                status: AllocStatus::Interior,
                iterations: 0,
            };
        }
        self.solve_clarabel(pr)
    }

    /// [`Allocator::solve_raw`] without the closed-form shortcut: always clarabel (for
    /// comparisons and benchmarks).
    ///
    /// # Example
    /// ```
    /// use hauv_alloc::{AllocInput, AllocSettings, AllocStatus, Allocator};
    /// use hauv_model::{Epsilon, VehicleParams};
    /// use nalgebra::Vector6;
    /// let p = VehicleParams::folaga();
    /// let mut a = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
    /// let mut eta = Vector6::zeros();
    /// eta[2] = 5.0;
    /// let eps = Epsilon::new(p.eps_p_mid.into(), p.eps_b_neutral());
    /// // a small demand: no bound is active, and both paths give the minimiser
    /// let pr = a.problem(&AllocInput { tau_d: Vector6::new(0.5, 0.0, 0.0, 0.0, 0.0, 0.1), eta, eps });
    /// let closed = a.solve_raw(&pr);
    /// let ipm = a.solve_clarabel(&pr);
    /// assert_eq!((closed.status, ipm.status), (AllocStatus::Interior, AllocStatus::Solved));
    /// assert!((closed.x - ipm.x).amax() < 1e-6);
    /// ```
    pub fn solve_clarabel(&mut self, pr: &Problem) -> Solve {
        self.interior_slacks = None;
        for i in 0..NV {
            self.buf_b[i] = pr.hi[i];
            self.buf_b[NV + i] = -pr.lo[i];
            self.buf_q[i] = pr.q[i];
        }
        fill_upper(&pr.p, &mut self.buf_p);
        let ok = self.solver.update_P(&self.buf_p).is_ok()
            && self.solver.update_q(&self.buf_q).is_ok()
            && self.solver.update_b(&self.buf_b).is_ok();
        if !ok {
            return Solve {
                x: clipped_wls(pr),
                box_excess: 0.0,
                status: AllocStatus::Fallback(SolverStatus::NumericalError),
                iterations: 0,
            };
        }
        self.solver.solve();
        let sol = &self.solver.solution;
        let x = SVector::<f64, NV>::from_iterator(sol.x.iter().copied());
        let finite = x.iter().all(|v| v.is_finite());
        let status = match sol.status {
            SolverStatus::Solved if finite => AllocStatus::Solved,
            SolverStatus::AlmostSolved if finite => AllocStatus::AlmostSolved,
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                AllocStatus::Fallback(SolverStatus::NumericalError)
            }
            other => AllocStatus::Fallback(other),
        };
        if !status.is_solved() {
            return Solve {
                x: clipped_wls(pr),
                box_excess: 0.0,
                status,
                iterations: sol.iterations,
            };
        }
        let box_excess = (0..NV)
            .map(|i| (pr.lo[i] - x[i]).max(x[i] - pr.hi[i]).max(0.0))
            .fold(0.0, f64::max);
        let status = if box_excess > CLAMP_FLAG {
            AllocStatus::Clamped
        } else {
            status
        };
        Solve {
            // interior-point iterates sit inside the box up to the tolerance: clamp the last ulps
            x: x.zip_zip_map(&pr.lo, &pr.hi, |v, l, h| v.clamp(l, h)),
            box_excess,
            status,
            iterations: sol.iterations,
        }
    }

    /// The KKT data of the last solve: duals $z$ and slacks $s$ of the box rows (upper bounds
    /// first, then lower) — clarabel's, or for an [`AllocStatus::Interior`] solve zero
    /// multipliers and the distances to the bounds.
    ///
    /// # Example
    /// ```
    /// # use hauv_alloc::{AllocInput, AllocSettings, Allocator};
    /// # use hauv_model::{Epsilon, VehicleParams};
    /// # use nalgebra::Vector6;
    /// # let (p, mut a, input) = hauv_alloc::doc_fixture::surge_and_yaw_at_5_m();
    /// # let (eta, eps) = (input.eta, input.eps);
    /// let pr = a.problem(&input);
    /// a.solve(&pr);
    /// let (y, s) = a.last_duals();
    /// assert_eq!(y.len(), s.len());
    /// ```
    pub fn last_duals(&self) -> (Vec<f64>, Vec<f64>) {
        if let Some(s) = self.interior_slacks {
            return (vec![0.0; NC], s.to_vec());
        }
        (
            self.solver.solution.z.clone(),
            self.solver.solution.s.clone(),
        )
    }

    /// One control sample: build the QP, solve it, and return what the actuators are told.
    ///
    /// # Example
    /// ```
    /// use hauv_alloc::{AllocInput, AllocSettings, Allocator};
    /// use hauv_model::{Epsilon, VehicleParams};
    /// use nalgebra::Vector6;
    /// let p = VehicleParams::folaga();
    /// let mut a = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
    /// let mut eta = Vector6::zeros();
    /// eta[2] = 5.0;
    /// let eps = Epsilon::new(p.eps_p_mid.into(), p.eps_b_neutral());
    /// let input = AllocInput { tau_d: Vector6::new(4.0, 0.0, 0.0, 0.0, 0.0, 0.5), eta, eps };
    /// let al = a.allocate(&input);
    /// // the surge demand is met by the stern jet, within its slew from rest in one sample
    /// assert!(al.thrust[0] > 0.0 && al.achieved[0] > 0.0);
    /// assert!((al.achieved + al.unmet - input.tau_d).norm() < 1e-9);
    /// ```
    pub fn allocate(&mut self, input: &AllocInput) -> Allocation {
        let pr = self.problem(input);
        let Solve {
            x,
            box_excess,
            status,
            iterations,
        } = self.solve_raw(&pr);
        let mut thrust = [0.0; N_JETS];
        for (j, t) in thrust.iter_mut().enumerate() {
            *t = x[j] * self.scale[j];
        }
        self.u_prev = thrust;
        let achieved = self.b * SVector::<f64, N_JETS>::from(thrust);
        let unmet = input.tau_d - achieved;
        let planned = pr.a * x;
        let shortfall = self.shortfall(&pr, &x, &unmet, &planned);
        Allocation {
            thrust,
            eps_rate: EpsCommand {
                p_rate: x[N_JETS] * self.scale[N_JETS],
                b_rate: x[N_JETS + 1] * self.scale[N_JETS + 1],
            },
            achieved,
            unmet,
            reference: pr.reference,
            planned,
            shortfall,
            box_excess,
            status,
            iterations,
        }
    }

    /// [`Allocation::shortfall`] of a solved sample.
    fn shortfall(
        &self,
        pr: &Problem,
        x: &SVector<f64, NV>,
        unmet: &Vector6<f64>,
        planned: &Vector6<f64>,
    ) -> Vector6<f64> {
        Vector6::from_fn(|i, _| match self.services[i] {
            Service::Passive => unmet[i],
            Service::Fast => shortfall::fast(unmet[i], self.jet_reach[i]),
            Service::Slow => {
                let rates: [Rate; NV - N_JETS] = std::array::from_fn(|r| {
                    let k = N_JETS + r;
                    Rate {
                        a: pr.a[(i, k)],
                        x: x[k],
                        lo: pr.lo[k],
                        hi: pr.hi[k],
                    }
                });
                shortfall::slow(pr.reference[i] - planned[i], &rates)
            }
        })
    }

    /// Restarts the slew and filter states (e.g. at the start of a run).
    ///
    /// # Example
    /// ```
    /// # use hauv_alloc::{AllocInput, AllocSettings, Allocator};
    /// # use hauv_model::{Epsilon, VehicleParams};
    /// # use nalgebra::Vector6;
    /// # let (p, mut a, input) = hauv_alloc::doc_fixture::surge_and_yaw_at_5_m();
    /// # let (eta, eps) = (input.eta, input.eps);
    /// a.allocate(&input);
    /// a.reset();
    /// assert_eq!(a.last_thrust(), [0.0; 3]);
    /// ```
    pub fn reset(&mut self) {
        self.u_prev = [0.0; N_JETS];
        self.tau_filtered = None;
    }
}
