//! Exact parameter sensitivities of the plant: $\partial\dot x/\partial\theta$ at a state, and
//! the forward sensitivities $\partial x(t_k)/\partial\theta$ of a simulated trajectory.
//!
//! Both run the plant's own generic code ([`Plant::state_derivative_with_params`]) on dual
//! numbers seeded in the chosen physical [`Parameter`]s — no finite differences, no second
//! implementation of the physics. Parameters are taken [`CHUNK`] at a time (a fixed-width dual
//! keeps the hot path on the stack), so any number of them costs
//! $\lceil n_\theta/8\rceil$ dual evaluations.
//!
//! The trajectory is integrated with the classical Runge–Kutta scheme at a fixed step; its
//! sensitivities are the exact derivatives of that discrete trajectory (what a fit of the same
//! discretisation to data needs), which converge to the continuous ones at order 4.

use crate::error::ModelError;
use crate::linearize::gradient;
use crate::params::{LiftedParams, Parameter};
use crate::plant::{Plant, PlantInput, PlantState, STATE_DIM};
use crate::scalar::lift;
use nalgebra::{Const, DMatrix, SVector, Vector6};
use num_dual::{Derivative, DualSVec64};

/// Parameters per dual evaluation.
pub const CHUNK: usize = 8;
/// Most parameters one call accepts.
pub const MAX_PARAMETERS: usize = 256;
/// Most integration steps of one trajectory.
pub const MAX_STEPS: usize = 1_000_000;
/// Most numbers one trajectory with its sensitivities may hold, $(n+1)\cdot 20\cdot(n_\theta+1)$:
/// 5·10⁷ (400 MB).
pub const MAX_VALUES: usize = 50_000_000;

type D = DualSVec64<CHUNK>;

/// Why a sensitivity could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SensitivityError {
    /// A parameter's index is out of range.
    #[error("parameter {0}: index out of range")]
    Parameter(Parameter),
    /// More parameters, or steps, than the bounds allow; or no parameter, or a bad step.
    #[error("{0}")]
    Bounds(String),
    /// The model failed (state, pitch singularity, M not positive definite), at step `step`.
    #[error("at step {step} (t = {t} s): {source}")]
    Model {
        /// Step index (0 for a single state).
        step: usize,
        /// Time \[s\].
        t: f64,
        /// The model's error.
        source: ModelError,
    },
}

fn check(params: &[Parameter]) -> Result<(), SensitivityError> {
    if params.is_empty() || params.len() > MAX_PARAMETERS {
        return Err(SensitivityError::Bounds(format!(
            "expected 1 to {MAX_PARAMETERS} parameters, found {}",
            params.len()
        )));
    }
    match params.iter().find(|q| !q.is_valid()) {
        Some(q) => Err(SensitivityError::Parameter(*q)),
        None => Ok(()),
    }
}

/// The plant's parameters lifted to duals, parameter `chunk[k]` seeded in direction `k`.
fn seeded(plant: &Plant, chunk: &[Parameter]) -> LiftedParams<D> {
    let p = plant.params();
    let mut lp = LiftedParams::<D>::lift(p);
    for (k, q) in chunk.iter().enumerate() {
        let v = D::new(
            q.value(p),
            Derivative::derivative_generic(Const::<CHUNK>, Const::<1>, k),
        );
        lp.seed(*q, v);
    }
    lp
}

fn inputs_of(u: &PlantInput) -> (Vector6<D>, D, D) {
    (
        u.tau.map(D::from_re),
        D::from_re(u.eps_cmd.p_rate),
        D::from_re(u.eps_cmd.b_rate),
    )
}

/// $\partial\dot x/\partial\theta$ at one state: a $20 \times n_\theta$ matrix, rows in the
/// order of [`crate::STATE_NAMES`], columns in the order of `params`.
///
/// # Example
/// ```
/// use hauv_model::{Parameter, Plant, PlantInput, PlantState, VehicleParams, sensitivity};
/// let p = hauv_model::ValidParams::folaga();
/// let plant = Plant::new(p.clone());
/// let mut x = PlantState::at_rest(&p);
/// x.nu[0] = 1.0; // 1 m/s surge
/// let s = sensitivity::state_derivative(&plant, &x, &PlantInput::default(),
///                                       &[Parameter::DL(0), Parameter::DQ(0)]).unwrap();
/// // the surge drag (D_l + d_q|u|)u: ∂ν̇/∂D_l = −M⁻¹e₀·u and ∂ν̇/∂d_q = −M⁻¹e₀·u|u|,
/// // equal at u = 1 m/s, and less surge acceleration with more of either
/// for r in 6..12 {
///     assert!((s[(r, 0)] - s[(r, 1)]).abs() < 1e-15);
/// }
/// assert!(s[(6, 0)] < 0.0);
/// ```
pub fn state_derivative(
    plant: &Plant,
    x: &PlantState,
    u: &PlantInput,
    params: &[Parameter],
) -> Result<DMatrix<f64>, SensitivityError> {
    check(params)?;
    let xd: SVector<D, STATE_DIM> = x.to_vector().map(D::from_re);
    let (tau, pr, br) = inputs_of(u);
    let mut out = DMatrix::zeros(STATE_DIM, params.len());
    for (ci, chunk) in params.chunks(CHUNK).enumerate() {
        let lp = seeded(plant, chunk);
        let dx = plant
            .state_derivative_with_params(&lp, &xd, &tau, pr, br)
            .map_err(|source| SensitivityError::Model {
                step: 0,
                t: 0.0,
                source,
            })?;
        for (r, v) in dx.iter().enumerate() {
            let g = gradient(v);
            for k in 0..chunk.len() {
                out[(r, ci * CHUNK + k)] = g[k];
            }
        }
    }
    Ok(out)
}

/// A trajectory and its forward sensitivities.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectorySensitivity {
    /// The parameters, in column order.
    pub params: Vec<Parameter>,
    /// Step \[s\].
    pub dt: f64,
    /// $x(t_k)$, $k = 0..n$ ($n$ = number of inputs).
    pub states: Vec<SVector<f64, STATE_DIM>>,
    /// $\partial x(t_k)/\partial\theta$ ($20 \times n_\theta$ each; zero at $k = 0$).
    pub sensitivities: Vec<DMatrix<f64>>,
}

/// Simulates from `x0` under the piecewise-constant `inputs` (one per step of `dt`) with
/// classical RK4, and returns the states and their exact derivatives with respect to
/// `params`.
///
/// # Example
/// ```
/// use hauv_model::{Parameter, Plant, PlantInput, PlantState, VehicleParams, sensitivity};
/// let p = hauv_model::ValidParams::folaga();
/// let plant = Plant::new(p.clone());
/// let mut push = PlantInput::default();
/// push.tau[0] = 5.0;
/// let tr = sensitivity::trajectory(&plant, &PlantState::at_rest(&p), &vec![push; 100], 0.1,
///                                  &[Parameter::MA(0, 0)]).unwrap();
/// // more added mass, slower acceleration: ∂u(10 s)/∂X_u̇ < 0
/// assert!(tr.sensitivities[100][(6, 0)] < 0.0);
/// ```
pub fn trajectory(
    plant: &Plant,
    x0: &PlantState,
    inputs: &[PlantInput],
    dt: f64,
    params: &[Parameter],
) -> Result<TrajectorySensitivity, SensitivityError> {
    check(params)?;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(SensitivityError::Bounds(format!(
            "dt: expected a positive step, found {}",
            crate::fmt_num(dt)
        )));
    }
    if inputs.len() > MAX_STEPS {
        return Err(SensitivityError::Bounds(format!(
            "at most {MAX_STEPS} steps, found {}",
            inputs.len()
        )));
    }
    let n = inputs.len();
    let values = (n + 1) * STATE_DIM * (params.len() + 1);
    if values > MAX_VALUES {
        return Err(SensitivityError::Bounds(format!(
            "{} steps × {} parameters would hold {values} numbers; at most {MAX_VALUES} \
             (fewer steps or parameters per call)",
            n,
            params.len()
        )));
    }
    // grown step by step by the first chunk: a run that fails early allocates little
    let mut states = Vec::with_capacity((n + 1).min(4096));
    states.push(x0.to_vector());
    let mut sens: Vec<DMatrix<f64>> = Vec::with_capacity((n + 1).min(4096));
    sens.push(DMatrix::zeros(STATE_DIM, params.len()));
    let (h, half, sixth) = (lift::<D>(dt), lift::<D>(dt / 2.0), lift::<D>(dt / 6.0));
    for (ci, chunk) in params.chunks(CHUNK).enumerate() {
        let lp = seeded(plant, chunk);
        let mut x: SVector<D, STATE_DIM> = x0.to_vector().map(D::from_re);
        for (k, u) in inputs.iter().enumerate() {
            let (tau, pr, br) = inputs_of(u);
            let f = |x: &SVector<D, STATE_DIM>| {
                plant
                    .state_derivative_with_params(&lp, x, &tau, pr, br)
                    .map_err(|source| SensitivityError::Model {
                        step: k,
                        t: k as f64 * dt,
                        source,
                    })
            };
            let k1 = f(&x)?;
            let k2 = f(&(x + k1 * half))?;
            let k3 = f(&(x + k2 * half))?;
            let k4 = f(&(x + k3 * h))?;
            x += (k1 + (k2 + k3) * lift::<D>(2.0) + k4) * sixth;
            if ci == 0 {
                states.push(x.map(|v| v.re));
                sens.push(DMatrix::zeros(STATE_DIM, params.len()));
            }
            for (r, v) in x.iter().enumerate() {
                let e = gradient(v);
                for q in 0..chunk.len() {
                    sens[k + 1][(r, ci * CHUNK + q)] = e[q];
                }
            }
        }
    }
    Ok(TrajectorySensitivity {
        params: params.to_vec(),
        dt,
        states,
        sensitivities: sens,
    })
}
