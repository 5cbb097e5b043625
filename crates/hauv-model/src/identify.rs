//! System identification: fit physical parameters to a measured trajectory by Gauss–Newton
//! on the exact forward sensitivities ([`crate::sensitivity::trajectory`]), with the linear
//! least-squares steps and the covariance from faer's SVD.
//!
//! The measurement model is $y_k = \nu(t_k;\theta) + e_k$, $e_k \sim N(0, \mathrm{diag}(\sigma^2))$
//! with known per-channel scales $\sigma$ (the weights); the fit minimises
//! $\sum_k \|(\,y_k - \nu(t_k;\theta))/\sigma\|^2$. The reported standard errors are the
//! square roots of the diagonal of $\hat s^2 (J^TJ)^{-1}$ at the optimum, $J$ the weighted
//! Jacobian and $\hat s^2 = \mathrm{RSS}/(N - n_\theta)$ (so a misjudged $\sigma$ scales out).

use crate::params::{Parameter, ValidParams};
use crate::plant::{Plant, PlantInput, PlantState};
use crate::sensitivity::{self, SensitivityError};
use nalgebra::Vector6;

/// Most Gauss–Newton iterations accepted in [`FitOptions`].
pub const MAX_ITERATIONS: usize = 1000;

/// A recorded experiment: the initial state, the inputs (one per step of `dt`) and the
/// measured $\nu$ after each step.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// State at $t_0$ (known).
    pub x0: PlantState,
    /// Inputs, piecewise constant over each step.
    pub inputs: Vec<PlantInput>,
    /// Step \[s\].
    pub dt: f64,
    /// Measured $\nu(t_k)$, $k = 1..n$.
    pub nu_measured: Vec<Vector6<f64>>,
    /// Noise scale of each channel of $\nu$ (the weights), all positive.
    pub nu_sigma: Vector6<f64>,
}

/// Options of [`fit`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct FitOptions {
    /// Most Gauss–Newton iterations (≤ [`MAX_ITERATIONS`]).
    pub max_iterations: usize,
    /// Stop when every step is below this fraction of the parameter's magnitude.
    pub tolerance: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            max_iterations: 30,
            tolerance: 1e-9,
        }
    }
}

/// The result of a fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The fitted parameters, in the order given.
    pub params: Vec<Parameter>,
    /// Their estimates.
    pub estimate: Vec<f64>,
    /// Their standard errors.
    pub std_error: Vec<f64>,
    /// Correlation matrix of the estimates (row-major, $n_\theta \times n_\theta$).
    pub correlation: Vec<f64>,
    /// $\hat s$, the RMS of the weighted residuals at the optimum (≈ 1 when the $\sigma$ are right).
    pub residual_scale: f64,
    /// Condition number of the weighted, column-scaled Jacobian.
    pub condition: f64,
    /// Iterations taken.
    pub iterations: usize,
    /// The vehicle parameters with the estimates written in (validated).
    pub vehicle: ValidParams,
}

/// Why a fit failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IdentifyError {
    /// The experiment is malformed (sizes, steps, weights).
    #[error("experiment: {0}")]
    Experiment(String),
    /// The options are out of range.
    #[error("options: {0}")]
    Options(String),
    /// The sensitivities could not be computed.
    #[error(transparent)]
    Sensitivity(#[from] SensitivityError),
    /// The data do not determine the parameters (rank of the Jacobian below their number).
    #[error("the data do not identify the parameters: Jacobian rank {rank} < {n}")]
    NotIdentifiable {
        /// Numerical rank.
        rank: usize,
        /// Number of parameters.
        n: usize,
    },
    /// No step decreased the cost (the estimates left the admissible set, or the fit stalled
    /// far from a minimum) within the iteration budget.
    #[error("no convergence after {iterations} iterations (last relative step {step:e})")]
    NoConvergence {
        /// Iterations taken.
        iterations: usize,
        /// Largest relative step of the last iteration.
        step: f64,
    },
}

fn check(exp: &Experiment, opts: &FitOptions) -> Result<(), IdentifyError> {
    if exp.inputs.len() != exp.nu_measured.len() || exp.inputs.is_empty() {
        return Err(IdentifyError::Experiment(format!(
            "expected one measurement per input (≥ 1), found {} inputs and {} measurements",
            exp.inputs.len(),
            exp.nu_measured.len()
        )));
    }
    if !exp.nu_sigma.iter().all(|s| s.is_finite() && *s > 0.0) {
        return Err(IdentifyError::Experiment(
            "nu_sigma: expected positive, finite noise scales".into(),
        ));
    }
    if !exp
        .nu_measured
        .iter()
        .all(|y| y.iter().all(|v| v.is_finite()))
    {
        return Err(IdentifyError::Experiment(
            "nu_measured: expected finite values".into(),
        ));
    }
    if opts.max_iterations == 0 || opts.max_iterations > MAX_ITERATIONS {
        return Err(IdentifyError::Options(format!(
            "max_iterations: expected 1 to {MAX_ITERATIONS}, found {}",
            opts.max_iterations
        )));
    }
    if !(opts.tolerance.is_finite() && opts.tolerance > 0.0) {
        return Err(IdentifyError::Options(
            "tolerance: expected a positive number".into(),
        ));
    }
    Ok(())
}

/// Weighted residuals and Jacobian (rows: step-major, the six channels of ν).
fn residuals(
    plant: &Plant,
    exp: &Experiment,
    params: &[Parameter],
) -> Result<(Vec<f64>, faer::Mat<f64>), IdentifyError> {
    let tr = sensitivity::trajectory(plant, &exp.x0, &exp.inputs, exp.dt, params)?;
    let n = exp.nu_measured.len();
    let mut r = vec![0.0; 6 * n];
    let mut j = faer::Mat::<f64>::zeros(6 * n, params.len());
    for (k, y) in exp.nu_measured.iter().enumerate() {
        for ch in 0..6 {
            let row = 6 * k + ch;
            let w = 1.0 / exp.nu_sigma[ch];
            r[row] = (y[ch] - tr.states[k + 1][6 + ch]) * w;
            for q in 0..params.len() {
                j[(row, q)] = tr.sensitivities[k + 1][(6 + ch, q)] * w;
            }
        }
    }
    Ok((r, j))
}

/// What one thin SVD of the column-scaled Jacobian gives: the Gauss–Newton step, the
/// rank, the condition number and $(J^TJ)^{-1}$ in the parameters' own units.
struct Solve {
    step: Vec<f64>,
    rank: usize,
    condition: f64,
    inverse_normal: Vec<f64>,
}

fn solve(j: &faer::Mat<f64>, r: &[f64], scale: &[f64]) -> Option<Solve> {
    let n = j.ncols();
    let js = faer::Mat::<f64>::from_fn(j.nrows(), n, |i, k| j[(i, k)] * scale[k]);
    let svd = js.thin_svd().ok()?;
    let (u, s, v) = (svd.U(), svd.S().column_vector(), svd.V());
    let smax = (0..n).map(|i| s[i]).fold(0.0, f64::max);
    let smin = (0..n).map(|i| s[i]).fold(f64::INFINITY, f64::min);
    // rank threshold: 1e-10 of the largest singular value (the sensitivities are exact to
    // rounding, ~1e-15 relative; a direction below 1e-10 is not seen by the data)
    let rank = (0..n).filter(|&i| s[i] > 1e-10 * smax).count();
    let mut step = vec![0.0; n];
    let mut inverse_normal = vec![0.0; n * n];
    for k in 0..rank {
        let coef = (0..j.nrows()).map(|i| u[(i, k)] * r[i]).sum::<f64>() / s[k];
        for q in 0..n {
            step[q] += coef * v[(q, k)] * scale[q];
            for p in 0..n {
                inverse_normal[q * n + p] +=
                    v[(q, k)] * v[(p, k)] / (s[k] * s[k]) * scale[q] * scale[p];
            }
        }
    }
    Some(Solve {
        step,
        rank,
        condition: smax / smin,
        inverse_normal,
    })
}

/// [`solve`], and an error unless the Jacobian has full column rank (`iterations` and `step`
/// for the report of a failed SVD).
fn full_rank_solve(
    j: &faer::Mat<f64>,
    r: &[f64],
    scale: &[f64],
    iterations: usize,
    step: f64,
) -> Result<Solve, IdentifyError> {
    let s = solve(j, r, scale).ok_or(IdentifyError::NoConvergence { iterations, step })?;
    let n = j.ncols();
    if s.rank < n {
        return Err(IdentifyError::NotIdentifiable { rank: s.rank, n });
    }
    Ok(s)
}

fn cost(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum()
}

/// Fits `params` of `plant` (its parameters are the starting point; its form, current and
/// neglected dynamics are kept) to the experiment by Gauss–Newton with step halving.
///
/// Steps that leave the admissible parameter set ([`crate::VehicleParams::validated`]) are
/// halved like steps that raise the cost, so a start whose iterates press against a bound
/// (a damping coefficient driven towards 0) can stall there: that is
/// [`IdentifyError::NoConvergence`], never an estimate outside the set.
///
/// # Example
/// ```
/// use hauv_model::identify::{Experiment, FitOptions, fit};
/// use hauv_model::{Parameter, Plant, PlantInput, PlantState, VehicleParams, sensitivity};
/// let truth = hauv_model::ValidParams::folaga();
/// let plant = Plant::new(truth.clone());
/// let mut push = PlantInput::default();
/// push.tau[0] = 6.0;
/// let inputs = vec![push; 100];
/// let x0 = PlantState::at_rest(&truth);
/// let tr = sensitivity::trajectory(&plant, &x0, &inputs, 0.2, &[Parameter::DL(0)]).unwrap();
/// let nu_measured = tr.states[1..].iter().map(|x| x.fixed_rows::<6>(6).into_owned()).collect();
/// let exp = Experiment { x0, inputs, dt: 0.2, nu_measured,
///                        nu_sigma: nalgebra::Vector6::from_element(0.01) };
/// // start 30 % off in the surge damping
/// let mut start = truth.clone().into_inner();
/// start.d_l[0] *= 1.3;
/// let start = start.validated("start").unwrap();
/// let fit = fit(&plant.with_params(start), &exp, &[Parameter::DL(0)], &FitOptions::default())
///     .unwrap();
/// assert!((fit.estimate[0] - truth.d_l[0]).abs() < 1e-6 * truth.d_l[0]);
/// ```
pub fn fit(
    plant: &Plant,
    exp: &Experiment,
    params: &[Parameter],
    opts: &FitOptions,
) -> Result<Fit, IdentifyError> {
    check(exp, opts)?;
    let mut vehicle = plant.params().clone();
    let mut theta: Vec<f64> = params.iter().map(|q| q.value(&vehicle)).collect();
    let (mut r, mut j) = residuals(plant, exp, params)?;
    let mut last_step = f64::INFINITY;
    for it in 1..=opts.max_iterations {
        let scale: Vec<f64> = theta.iter().map(|t| t.abs().max(1e-6)).collect();
        let s = full_rank_solve(&j, &r, &scale, it, last_step)?;
        let c0 = cost(&r);
        let mut lambda = 1.0;
        let mut accepted = None;
        // step halving: at most 30 halvings (a factor 1e-9 of the Gauss–Newton step)
        for _ in 0..30 {
            let trial: Vec<f64> = theta
                .iter()
                .zip(&s.step)
                .map(|(t, d)| t + lambda * d)
                .collect();
            let mut v = vehicle.clone().into_inner();
            for (q, t) in params.iter().zip(&trial) {
                q.set(&mut v, *t);
            }
            if let Ok(v) = v.validated("estimate") {
                let cand = plant.with_params(v.clone());
                if let Ok((rt, jt)) = residuals(&cand, exp, params)
                    && cost(&rt) <= c0
                {
                    accepted = Some((trial, v, rt, jt));
                    break;
                }
            }
            lambda *= 0.5;
        }
        let Some((trial, v, rt, jt)) = accepted else {
            return Err(IdentifyError::NoConvergence {
                iterations: it,
                step: last_step,
            });
        };
        last_step = trial
            .iter()
            .zip(&theta)
            .map(|(a, b)| (a - b).abs() / b.abs().max(1e-300))
            .fold(0.0, f64::max);
        (theta, vehicle, r, j) = (trial, v, rt, jt);
        if last_step <= opts.tolerance {
            return finish(params, theta, vehicle, &r, &j, it);
        }
    }
    Err(IdentifyError::NoConvergence {
        iterations: opts.max_iterations,
        step: last_step,
    })
}

fn finish(
    params: &[Parameter],
    estimate: Vec<f64>,
    vehicle: ValidParams,
    r: &[f64],
    j: &faer::Mat<f64>,
    iterations: usize,
) -> Result<Fit, IdentifyError> {
    let n = params.len();
    let scale: Vec<f64> = estimate.iter().map(|t| t.abs().max(1e-6)).collect();
    // the covariance at the optimum needs its own full-rank Jacobian: a rank lost there would
    // make the pseudo-inverse's errors too small, so it is reported, not used
    let s = full_rank_solve(j, r, &scale, iterations, 0.0)?;
    let dof = (r.len().saturating_sub(n)).max(1) as f64;
    let s2 = cost(r) / dof;
    let std_error: Vec<f64> = (0..n)
        .map(|q| (s2 * s.inverse_normal[q * n + q]).sqrt())
        .collect();
    let correlation = (0..n * n)
        .map(|k| {
            let (a, b) = (k / n, k % n);
            s.inverse_normal[k] / (s.inverse_normal[a * n + a] * s.inverse_normal[b * n + b]).sqrt()
        })
        .collect();
    let condition = s.condition;
    Ok(Fit {
        params: params.to_vec(),
        estimate,
        std_error,
        correlation,
        residual_scale: s2.sqrt(),
        condition,
        iterations,
        vehicle,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rank counts singular values above 1e-10 of the largest: a direction 1e-13 as strong
    /// as the main one is not seen, whatever the Jacobian's overall scale.
    #[test]
    fn rank_is_relative_to_the_largest_singular_value() {
        for scale in [1e-6, 1.0, 1e6] {
            let j = faer::Mat::<f64>::from_fn(3, 2, |i, k| match (i, k) {
                (0, _) => scale,
                (1, 1) => scale * 1e-13,
                _ => 0.0,
            });
            let s = solve(&j, &[1.0, 0.0, 0.0], &[1.0, 1.0]).unwrap();
            assert_eq!(s.rank, 1, "scale {scale}");
            let j2 = faer::Mat::<f64>::from_fn(3, 2, |i, k| match (i, k) {
                (0, _) => scale,
                (1, 1) => scale * 1e-8,
                _ => 0.0,
            });
            assert_eq!(solve(&j2, &[1.0, 0.0, 0.0], &[1.0, 1.0]).unwrap().rank, 2);
        }
    }
}
