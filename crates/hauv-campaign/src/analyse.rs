//! One run's bound constants, measured (see the crate docs for the definitions).

use crate::fit::{Samples, chebyshev, least_squares};
use hauv_model::{Epsilon, ModelForm, VehicleParams, model_terms};
use hauv_sim::{Actuation, Mission, Run};
use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// The measured constants and bounds of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunStats {
    /// Logged samples in the settled windows (the ones every number below uses).
    pub settled_samples: usize,
    /// $\omega_i^*$: the best error the rule base could achieve on this run (Chebyshev LP).
    pub omega_star: [f64; 6],
    /// The least-squares fit's max error per DOF (≥ ω*, a cross-check).
    pub omega_ls: [f64; 6],
    /// The adapted β(t)'s error $\max_t|\mathcal F_i - d_i|$ per DOF.
    pub omega_adapted: [f64; 6],
    /// $\varrho = \min_i \lambda_i(\mathrm{diag}(K_1, K_2))$.
    pub rho: f64,
    /// $\varphi = 6\max_i\omega_i^*$ (as printed).
    pub phi_printed: f64,
    /// $\varphi = \sqrt6\max_i\omega_i^*$ (Cauchy–Schwarz with the max).
    pub phi_sqrt6: f64,
    /// $\varphi = \|\omega^*\|_2$ (Cauchy–Schwarz: $\sum|z_{2i}|\omega_i \le \|z_2\|\|\omega\|$), the tightest.
    pub phi_l2: f64,
    /// $\varphi_{printed}/\varrho$: the paper's radius, Eq. 17.
    pub radius_printed: f64,
    /// $\|\omega^*\|_2/\varrho$.
    pub radius_l2: f64,
    /// $\sqrt{\max(1,\lambda_{max}(\hat M))/\min(1,\lambda_{min}(\hat M))}$: the factor the level-set
    /// argument adds, because $V$ weights $z_2$ by $M$.
    pub level_factor: f64,
    /// `level_factor · radius_l2`: the bound on ‖z‖ the argument really gives (β̃ frozen).
    pub radius_level: f64,
    /// $\sup\|z(t)\|_2$ over the settled windows.
    pub empirical: f64,
    /// The same per phase (settled part of each phase; absent when it has none).
    pub empirical_per_phase: Vec<(String, f64)>,
    /// empirical / radius_printed.
    pub tightness_printed: f64,
    /// empirical / radius_l2.
    pub tightness_l2: f64,
    /// empirical / radius_level.
    pub tightness_level: f64,
    /// Consecutive settled sample pairs where Eq. 16 integrated fails: $V(t_{k+1}) - V(t_k) >
    /// \int \|z\|(\varphi - \varrho\|z\|)\,dt$ (trapezoid, printed φ, β* of the LP in V).
    pub eq16_violations: usize,
    /// Pairs checked.
    pub eq16_pairs: usize,
    /// Fraction of settled samples with ‖z‖ > radius_printed.
    pub outside_fraction: f64,
    /// Largest ‖β‖ over the run.
    pub beta_norm_max: f64,
}

/// One run of a campaign: what was drawn and what was measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Run index.
    pub index: u64,
    /// Actuation mode.
    pub actuation: Actuation,
    /// Whether the controller used −½Ṁz₂ (the corrected proof's law).
    pub mdot_compensation: bool,
    /// Current force magnitude \[N\].
    pub current_force: f64,
    /// Simulated time \[s\].
    pub simulated: f64,
    /// Why the run stopped early, if it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// The measurements (absent when the run failed before any settled sample, or when they
    /// could not be computed: see `analysis_error`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stats: Option<RunStats>,
    /// Why a run that did not fail has no measurements (fewer than two settled samples, an
    /// LP or SVD failure, a model-term error, a statistic that is not finite). Such a run is
    /// counted apart (`unanalysable` in campaign.json), never dropped.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis_error: Option<String>,
}

/// The settling time after a reference change: three times the slowest position-loop time
/// constant $1/K_{1,i}$ (a first-order transient is then within 5 %).
///
/// # Example
/// ```
/// let m = hauv_sim::Mission::sampling();
/// let slowest = m.controller.k1.iter().cloned().fold(f64::INFINITY, f64::min);
/// assert_eq!(hauv_campaign::settling_time(&m), 3.0 / slowest);
/// ```
pub fn settling_time(mission: &Mission) -> f64 {
    3.0 * mission
        .controller
        .k1
        .iter()
        .map(|k| 1.0 / k)
        .fold(0.0, f64::max)
}

/// Measures one simulated run.
///
/// # Example
/// ```
/// use hauv_campaign::analyse;
/// use hauv_sim::{Limits, Mission, simulate_with};
/// use std::sync::atomic::AtomicBool;
/// let (m, p) = (Mission::sampling(), hauv_model::ValidParams::folaga());
/// // a run refused by a limit: recorded as a failure, with no statistics
/// let run = simulate_with(&m, &p, &Limits::new(100.0, 2e7, 2e5), &AtomicBool::new(false), &mut |_| {});
/// let r = analyse(7, &run, &m, &p);
/// assert_eq!(r.index, 7);
/// assert!(r.failure.is_some() && r.stats.is_none());
/// ```
pub fn analyse(index: u64, run: &Run, mission: &Mission, params: &VehicleParams) -> RunResult {
    let current_force = match mission.current {
        hauv_model::SeaCurrent::Force { f_w, .. } => Vector3::from(f_w).norm(),
        _ => 0.0,
    };
    let mut out = RunResult {
        index,
        actuation: mission.actuation,
        mdot_compensation: mission.controller.mdot_compensation,
        current_force,
        simulated: run.t_end,
        failure: run.failure.as_ref().map(|e| e.to_string()),
        stats: None,
        analysis_error: None,
    };
    match stats(run, mission, params).and_then(finite_stats) {
        Ok(s) => out.stats = Some(s),
        // a failed run without statistics is explained by its failure
        Err(why) if out.failure.is_none() || why.contains("not finite") => {
            out.analysis_error = Some(why)
        }
        Err(_) => {}
    }
    out
}

/// The statistics if every number in them is finite (runs.jsonl cannot hold another: JSON
/// writes NaN and ±∞ as `null`, which no reader takes for a number); else which one is not.
fn finite_stats(s: RunStats) -> Result<RunStats, String> {
    let v = serde_json::to_value(&s).map_err(|e| e.to_string())?;
    match first_null_path(&v, "stats") {
        Some(field) => Err(format!("`{field}` is not finite")),
        None => Ok(s),
    }
}

fn first_null_path(v: &serde_json::Value, at: &str) -> Option<String> {
    match v {
        serde_json::Value::Null => Some(at.to_string()),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| first_null_path(x, &format!("{at}[{i}]"))),
        serde_json::Value::Object(m) => m
            .iter()
            .find_map(|(k, x)| first_null_path(x, &format!("{at}.{k}"))),
        _ => None,
    }
}

fn stats(run: &Run, mission: &Mission, params: &VehicleParams) -> Result<RunStats, String> {
    let ts = settling_time(mission);
    let settled: Vec<&hauv_sim::Record> = run
        .log
        .records
        .iter()
        .filter(|r| {
            run.phases
                .iter()
                .any(|w| r.t >= w.start + ts && r.t <= w.end)
        })
        .collect();
    if settled.len() < 2 {
        return Err(format!(
            "{} settled sample(s): at least 2 are needed",
            settled.len()
        ));
    }
    let fz = &mission.controller.fuzzy;
    let l = fz.rules();
    let n = settled.len();
    let mut omega_star = [0.0; 6];
    let mut omega_ls = [0.0; 6];
    let mut omega_adapted = [0.0; 6];
    let mut beta_star = vec![0.0; 6 * l];
    let mut q = vec![0.0; n * l];
    let mut d = vec![0.0; n];
    for i in 0..6 {
        for (k, r) in settled.iter().enumerate() {
            fz.q(r.z2[i], &mut q[k * l..(k + 1) * l]);
            d[k] = r.d[i];
            omega_adapted[i] = f64::max(omega_adapted[i], (r.fuzzy[i] - r.d[i]).abs());
        }
        let s = Samples { q: &q, d: &d, l };
        let cheb = chebyshev(&s).map_err(|e| format!("the ω* LP of DOF {}: {e}", i + 1))?;
        let ls = least_squares(&s)
            .map_err(|e| format!("the least-squares fit of DOF {}: {e}", i + 1))?;
        omega_star[i] = cheb.omega;
        omega_ls[i] = ls.omega;
        beta_star[i * l..(i + 1) * l].copy_from_slice(&cheb.beta);
    }
    let c = &mission.controller;
    let rho =
        c.k1.iter()
            .chain(&c.k2)
            .copied()
            .fold(f64::INFINITY, f64::min);
    let wmax = omega_star.iter().copied().fold(0.0, f64::max);
    let phi_printed = 6.0 * wmax;
    let phi_sqrt6 = 6f64.sqrt() * wmax;
    let phi_l2 = omega_star.iter().map(|w| w * w).sum::<f64>().sqrt();
    // the controller's M̂ at neutral ε (the ε range changes its spectrum by < 2 %)
    let est = mission.controller_estimates(params);
    let eps = Epsilon::new(
        Vector3::from(est.eps_p_mid),
        est.eps_b_neutral().clamp(0.0, est.eps_b_max),
    );
    let terms = model_terms(
        &est,
        ModelForm::Corrected,
        &Vector6::zeros(),
        &Vector6::zeros(),
        &eps,
    )
    .map_err(|e| format!("the controller's model terms: {e}"))?;
    let ev = terms.mass_matrix().symmetric_eigenvalues();
    let level_factor = (ev.max().max(1.0) / ev.min().min(1.0)).sqrt();
    let znorm = |r: &hauv_sim::Record| (r.z1.norm_squared() + r.z2.norm_squared()).sqrt();
    let empirical = settled.iter().map(|r| znorm(r)).fold(0.0, f64::max);
    let empirical_per_phase = run
        .phases
        .iter()
        .filter_map(|w| {
            let v = settled
                .iter()
                .filter(|r| r.t >= w.start + ts && r.t <= w.end)
                .map(|r| znorm(r))
                .fold(f64::NAN, f64::max);
            v.is_finite().then(|| (w.name.clone(), v))
        })
        .collect();
    let radius_printed = phi_printed / rho;
    let radius_l2 = phi_l2 / rho;
    let radius_level = level_factor * radius_l2;
    // Eq. 16 integrated between consecutive settled samples of one window
    let v_of = |r: &hauv_sim::Record| {
        let bt: f64 = r
            .beta
            .iter()
            .zip(&beta_star)
            .map(|(b, s)| (b - s).powi(2))
            .sum();
        r.v1 + r.v2 + 0.5 * bt
    };
    let rhs = |r: &hauv_sim::Record| {
        let z = znorm(r);
        z * (phi_printed - rho * z)
    };
    let dt_log = mission.sim.log_every.max(c.sample_time);
    let mut pairs = 0;
    let mut violations = 0;
    for w in settled.windows(2) {
        let dt = w[1].t - w[0].t;
        if dt > 1.5 * dt_log {
            continue; // a gap between windows
        }
        pairs += 1;
        let dv = v_of(w[1]) - v_of(w[0]);
        let bound = 0.5 * (rhs(w[0]) + rhs(w[1])) * dt;
        // rounding of V (sums of ~20 terms): 1e-12 of its size
        if dv > bound + 1e-12 * (v_of(w[0]).abs() + v_of(w[1]).abs()) {
            violations += 1;
        }
    }
    let outside = settled.iter().filter(|r| znorm(r) > radius_printed).count();
    let beta_norm_max = run
        .log
        .records
        .iter()
        .map(|r| r.beta.iter().map(|b| b * b).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { 0.0 };
    Ok(RunStats {
        settled_samples: n,
        omega_star,
        omega_ls,
        omega_adapted,
        rho,
        phi_printed,
        phi_sqrt6,
        phi_l2,
        radius_printed,
        radius_l2,
        level_factor,
        radius_level,
        empirical,
        empirical_per_phase,
        tightness_printed: ratio(empirical, radius_printed),
        tightness_l2: ratio(empirical, radius_l2),
        tightness_level: ratio(empirical, radius_level),
        eq16_violations: violations,
        eq16_pairs: pairs,
        outside_fraction: outside as f64 / n as f64,
        beta_norm_max,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats() -> RunStats {
        RunStats {
            settled_samples: 2,
            omega_star: [0.1; 6],
            omega_ls: [0.2; 6],
            omega_adapted: [0.3; 6],
            rho: 0.1,
            phi_printed: 3.6,
            phi_sqrt6: 1.5,
            phi_l2: 0.25,
            radius_printed: 36.0,
            radius_l2: 2.5,
            level_factor: 30.0,
            radius_level: 75.0,
            empirical: 0.5,
            empirical_per_phase: vec![("transit".into(), 0.5)],
            tightness_printed: 0.5 / 36.0,
            tightness_l2: 0.2,
            tightness_level: 0.5 / 75.0,
            eq16_violations: 0,
            eq16_pairs: 1,
            outside_fraction: 0.0,
            beta_norm_max: 1.0,
        }
    }

    /// A statistic that is not finite (φ/ϱ = ∞ when ϱ underflows) is named, scalar, array
    /// entry or inside a pair; finite statistics pass unchanged.
    #[test]
    fn a_non_finite_statistic_is_named() {
        assert_eq!(finite_stats(stats()), Ok(stats()));
        let mut s = stats();
        s.radius_printed = f64::INFINITY;
        assert_eq!(
            finite_stats(s),
            Err("`stats.radius_printed` is not finite".into())
        );
        let mut s = stats();
        s.omega_star[4] = f64::NAN;
        assert_eq!(
            finite_stats(s),
            Err("`stats.omega_star[4]` is not finite".into())
        );
        let mut s = stats();
        s.empirical_per_phase[0].1 = f64::NEG_INFINITY;
        assert_eq!(
            finite_stats(s),
            Err("`stats.empirical_per_phase[0][1]` is not finite".into())
        );
    }

    /// A run that completes before anything settles has no statistics and no failure: it gets
    /// an `analysis_error` (it was in no count before), and the summary lists it apart.
    #[test]
    fn a_completed_run_without_settled_samples_is_unanalysable() {
        let mut m = Mission::sampling();
        m.phases.truncate(1);
        m.phases[0].to = [m.start[0] + 1.0, m.start[1], m.start[2], m.start[5]];
        m.phases[0].hold = 0.0;
        m.sim.tail = 0.0;
        let p = hauv_model::ValidParams::folaga();
        assert!(
            m.duration() < settling_time(&m),
            "the run must end before settling"
        );
        let run = hauv_sim::simulate(&m, &p, &mut |_| {});
        assert!(run.failure.is_none());
        let r = analyse(4, &run, &m, &p);
        assert!(r.stats.is_none() && r.failure.is_none());
        let why = r.analysis_error.clone().expect("an analysis error");
        assert!(
            why.contains("settled sample(s): at least 2 are needed"),
            "{why}"
        );
        let s = crate::summarise(&[r], vec![]);
        assert_eq!(
            (s.unanalysable.clone(), s.measured, s.failed.len()),
            (vec![4], 0, 0)
        );
        // a run that failed before anything settled is explained by its failure alone
        let limits = hauv_sim::Limits::new(1.0, 2e7, 2e5);
        let stop = std::sync::atomic::AtomicBool::new(false);
        let failed = hauv_sim::simulate_with(&m, &p, &limits, &stop, &mut |_| {});
        let r = analyse(5, &failed, &m, &p);
        assert!(r.failure.is_some() && r.stats.is_none());
        assert_eq!(r.analysis_error, None);
        let s = crate::summarise(&[r], vec![]);
        assert_eq!((s.unanalysable.len(), s.failed.clone()), (0, vec![5]));
    }
}
