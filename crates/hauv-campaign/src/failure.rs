//! Why a run failed, and what the sampled velocity loops were doing: the cause of a stop,
//! the early flags that preceded it, and each DOF's margin to the stability limit of its
//! 20 Hz (or whatever rate) zero-order-hold loop.
//!
//! **The sampled velocity loop.** The law's τ depends on ν with the gain
//! $\partial\tau_i/\partial\nu_i \approx -k_{\mathrm{eff}}$, $k_{\mathrm{eff}} = k_2 + \hat m(k_1 + \kappa) + g_F$:
//! the law's $-K_2z_2$, the $\hat M\dot\alpha$ term's $-\hat m(k_1 + \kappa)\nu$ (as
//! $\dot\alpha \ni -J^{-1}(K_1 + \kappa)J\nu$), and the gain the fuzzy term adds once β has
//! adapted, $g_F = -\partial\mathcal F_i/\partial z_{2i} = -Q'(0)^T\beta_i$. Held over a sample
//! $h$ on an inertia $m$, the velocity loop is $\nu^+ \approx (1 - h k_{\mathrm{eff}}/m)\,\nu$: it
//! alternates in sign every sample once $k_{\mathrm{eff}} > m/h$ and is unstable beyond
//! $2m/h$. With the controller's own estimate $\hat m$ (what a designer can compute), the
//! largest fuzzy gain the loop tolerates is $g_{lim} = 2\hat m/h - k_2 - \hat m(k_1 + \kappa)$;
//! with the plant's $m$ in $2m/h$ it is what the simulated loop tolerates. For the Fòlaga's
//! roll at 20 Hz ($\hat m \approx 0.089$ kg·m², $m \approx 0.074$, $k_1 = k_2 = 0.5$):
//! $g_{lim} \approx 3.0$ (2.4 on the plant's inertia). In continuous time ($h \to 0$) there is
//! no such limit: a failure of this kind is about the sampled implementation, not the
//! paper's law.

use crate::summary::DOF;
use hauv_model::{Epsilon, VehicleParams, model_terms};
use hauv_sim::watch::Flag;
use hauv_sim::{Mission, Record, SimError};
use nalgebra::{Vector3, Vector6};
use num_dual::Dual64;
use serde::{Deserialize, Serialize};

/// Why a run stopped early, by cause. Only a divergence is evidence against ultimate
/// boundedness; the others say the run could not be carried out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FailureClass {
    /// The state left the plausible range (a speed or angular rate beyond 20 m/s, rad/s, or a
    /// non-finite state).
    Divergence,
    /// The model failed (the pitch singularity of J(η), M not positive definite, NaN).
    ModelError,
    /// A resource limit (simulated time, steps, log rows) refused or stopped the run.
    ResourceLimit,
    /// The adaptive integrator's step fell below its minimum.
    StepTooSmall,
    /// Stopped from outside.
    Interrupted,
}

impl FailureClass {
    /// The class of a simulator error.
    ///
    /// # Example
    /// ```
    /// use hauv_campaign::failure::FailureClass;
    /// let e = hauv_sim::SimError::LimitExceeded("too long".into());
    /// assert_eq!(FailureClass::of(&e), FailureClass::ResourceLimit);
    /// ```
    pub fn of(e: &SimError) -> Self {
        match e {
            SimError::Diverged { .. } => FailureClass::Divergence,
            SimError::Model { .. } => FailureClass::ModelError,
            SimError::LimitExceeded(_) => FailureClass::ResourceLimit,
            SimError::StepTooSmall { .. } => FailureClass::StepTooSmall,
            SimError::Interrupted { .. } => FailureClass::Interrupted,
        }
    }

    /// The name used in campaign.json and the report.
    pub fn name(&self) -> &'static str {
        match self {
            FailureClass::Divergence => "divergence",
            FailureClass::ModelError => "model error",
            FailureClass::ResourceLimit => "resource limit",
            FailureClass::StepTooSmall => "integrator step too small",
            FailureClass::Interrupted => "interrupted",
        }
    }
}

/// The cause of a failed run, in words, from its class, the DOF that diverged and the
/// flags raised before it: a divergence that chatter preceded is a *sampled-data
/// instability* of the chattering DOF; one that a heading loss preceded is a *heading
/// loss*; else a divergence of the named DOF.
///
/// # Example
/// ```
/// use hauv_campaign::failure::{FailureClass, cause};
/// use hauv_sim::watch::Flag;
/// let chatter = [Flag::Chatter { t: 38.0, dof: 3 }];
/// assert_eq!(cause(FailureClass::Divergence, Some("roll"), &chatter), "sampled-data instability (roll)");
/// assert_eq!(cause(FailureClass::Divergence, Some("pitch"), &[]), "divergence (pitch)");
/// assert_eq!(cause(FailureClass::ModelError, None, &chatter), "model error");
/// ```
pub fn cause(class: FailureClass, diverged: Option<&str>, flags: &[Flag]) -> String {
    if class != FailureClass::Divergence {
        return class.name().to_string();
    }
    match flags.first() {
        Some(Flag::Chatter { dof, .. }) => format!("sampled-data instability ({})", DOF[*dof]),
        Some(Flag::HeadingLoss { .. }) => "heading loss, then divergence".to_string(),
        None => format!("divergence ({})", diverged.unwrap_or("unknown DOF")),
    }
}

/// Each DOF's sampled velocity loop over a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampledLoop {
    /// The controller's sample time $h$ \[s\].
    pub sample_time: f64,
    /// Per DOF, the largest fuzzy gain the sampled loop tolerates,
    /// $g_{lim} = 2\hat m/h - k_2 - \hat m(k_1 + \kappa)$ (the controller's $\hat m = \hat M_{ii}$ at
    /// neutral ε).
    pub slope_limit: [f64; 6],
    /// The same with the plant's $m$ in $2m/h$: the limit of the simulated loop.
    pub slope_limit_plant: [f64; 6],
    /// Per DOF, the largest fuzzy gain $g_F(t) = -Q'(0)^T\beta_i(t)$ over the logged samples.
    pub slope_max: [f64; 6],
    /// The chattering DOF's $g_F$ at the chatter onset, if chatter was flagged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slope_at_chatter: Option<f64>,
}

/// $Q'(0)$, the slope of each rule's normalised firing strength at $z_2 = 0$ (dual numbers).
fn q_slope(f: &hauv_control::FuzzySettings) -> Vec<f64> {
    let mut q = vec![Dual64::from(0.0); f.rules()];
    f.q(Dual64::from(0.0).derivative(), &mut q);
    q.iter().map(|x| x.eps).collect()
}

/// The sampled loops of a run: limits from the mission's gains, sample time and the
/// controller's inertia estimate; slopes from the logged β.
///
/// # Example
/// ```
/// use hauv_campaign::failure::sampled_loop;
/// let (mut m, p) = (hauv_sim::Mission::sampling(), hauv_model::VehicleParams::folaga());
/// m.controller.sample_time = 0.05; // 20 Hz (the built-in missions run at 50 Hz)
/// let s = sampled_loop(&[], &[], &m, &p).unwrap();
/// // roll, at 20 Hz: 2 m̂/h − k₂ − m̂ (k₁ + κ), m̂ ≈ 0.089 kg·m² (the estimate's +20 % inertia)
/// assert!(s.slope_limit[3] > 2.9 && s.slope_limit[3] < 3.1, "{}", s.slope_limit[3]);
/// assert!(s.slope_limit_plant[3] < s.slope_limit[3]); // the plant is lighter than its estimate
/// assert_eq!(s.slope_max, [0.0; 6]); // no samples: no slope
/// ```
pub fn sampled_loop(
    records: &[Record],
    flags: &[Flag],
    mission: &Mission,
    plant: &VehicleParams,
) -> Result<SampledLoop, String> {
    let c = &mission.controller;
    let h = c.sample_time;
    let est = mission.controller_estimates(plant);
    let eps = Epsilon::new(
        Vector3::from(est.eps_p_mid),
        est.eps_b_neutral().clamp(0.0, est.eps_b_max),
    );
    let t = model_terms(&est, c.form, &Vector6::zeros(), &Vector6::zeros(), &eps)
        .map_err(|e| format!("the controller's model terms: {e}"))?;
    let mm = t.mass_matrix();
    let plant_m = crate::settling::plant_inertia(plant)?;
    let limit =
        |two_m_over_h: f64, i: usize| two_m_over_h - c.k2[i] - mm[(i, i)] * (c.k1[i] + c.kappa[i]);
    let slope_limit = std::array::from_fn(|i| limit(2.0 * mm[(i, i)] / h, i));
    let slope_limit_plant = std::array::from_fn(|i| limit(2.0 * plant_m[i] / h, i));
    let l = c.fuzzy.rules();
    let dq = q_slope(&c.fuzzy);
    let slope =
        |r: &Record, i: usize| -> f64 { -(0..l).map(|j| dq[j] * r.beta[i * l + j]).sum::<f64>() };
    let mut slope_max = [0.0f64; 6];
    for r in records {
        for (i, s) in slope_max.iter_mut().enumerate() {
            *s = s.max(slope(r, i));
        }
    }
    let slope_at_chatter = flags.iter().find_map(|f| match f {
        Flag::Chatter { t, dof } => records
            .iter()
            .rev()
            .find(|r| r.t <= *t)
            .map(|r| slope(r, *dof)),
        _ => None,
    });
    Ok(SampledLoop {
        sample_time: h,
        slope_limit,
        slope_limit_plant,
        slope_max,
        slope_at_chatter,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The limits are 2m/h less the law's own gains on ν, term by term (gains chosen so that
    /// every term shows), on the controller's estimate and on the plant; the fuzzy gain is
    /// −∂F/∂z₂ at 0, here against a central difference of F (not the dual numbers), and the
    /// largest over the records is kept, as is the chattering DOF's at the onset.
    #[test]
    fn sampled_limits_and_fuzzy_gains_are_what_they_say() {
        let mut m = Mission::sampling();
        let c = &mut m.controller;
        c.sample_time = 0.05;
        c.k1 = [0.1, 0.2, 0.3, 0.5, 0.6, 0.7];
        c.kappa = [0.01, 0.02, 0.03, 0.04, 0.05, 0.06];
        c.k2 = [20.0, 30.0, 31.0, 0.5, 10.0, 11.0];
        let p = hauv_model::VehicleParams::folaga();
        let est = crate::settling::plant_inertia(&m.controller_estimates(&p)).unwrap();
        let plant = crate::settling::plant_inertia(&p).unwrap();
        let c = &m.controller;
        // one real record as the template; its β and time are set here
        let mut cl = hauv_sim::ClosedLoop::new(&m, &hauv_model::ValidParams::folaga());
        let rec = cl.step(true).unwrap().unwrap();
        let l = c.fuzzy.rules();
        let at = |t: f64, roll: [f64; 3]| {
            let mut r = rec.clone();
            r.t = t;
            r.beta = vec![0.0; 6 * l];
            r.beta[3 * l..4 * l].copy_from_slice(&roll);
            r
        };
        // F_roll(z) = Q(z)ᵀβ with β tilted (large for z < 0): a positive gain g_F
        let (b1, b2) = ([2.0, 0.0, -2.0], [5.0, 1.0, -4.0]);
        let records = [at(1.0, b1), at(2.0, b2), at(3.0, b1)];
        let flags = [Flag::Chatter { t: 3.5, dof: 3 }];
        let s = sampled_loop(&records, &flags, &m, &p).unwrap();
        for i in 0..6 {
            let tail = c.k2[i] + est[i] * (c.k1[i] + c.kappa[i]);
            let want = 2.0 * est[i] / 0.05 - tail;
            assert!((s.slope_limit[i] - want).abs() <= 1e-12 * want.abs(), "{i}");
            let want = 2.0 * plant[i] / 0.05 - tail;
            assert!(
                (s.slope_limit_plant[i] - want).abs() <= 1e-12 * want.abs(),
                "{i}"
            );
        }
        let gain = |beta: [f64; 3]| {
            let f = |z: f64| {
                let mut q = [0.0; 3];
                c.fuzzy.q(z, &mut q);
                q.iter().zip(beta).map(|(a, b)| a * b).sum::<f64>()
            };
            let h = 1e-5;
            -(f(h) - f(-h)) / (2.0 * h)
        };
        // central difference: O(h²) ≈ 1e-10 of the slope, rounding ≈ 1e-16/1e-5
        assert!(
            (s.slope_max[3] - gain(b2)).abs() < 1e-8,
            "{:?}",
            s.slope_max
        );
        assert!(gain(b2) > gain(b1) && gain(b1) > 0.0);
        assert_eq!(s.slope_max[0], 0.0); // β = 0 elsewhere
        // the onset's record is the last at or before 3.5 s: t = 3, β = b1
        assert!((s.slope_at_chatter.unwrap() - gain(b1)).abs() < 1e-8);
        assert_eq!(s.sample_time, 0.05);
    }
}
