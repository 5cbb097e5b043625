//! One run's bound constants, measured (see the crate docs for the definitions).

use crate::failure::SampledLoop;
use crate::fit::{Samples, chebyshev_and_least_squares};
use hauv_model::{Epsilon, VehicleParams, model_terms};
use hauv_sim::watch::Flag;
use hauv_sim::{Actuation, Mission, PhaseWindow, Record, Run};
use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// The radii of [`crate::radii`], in the units of $z$ (m, rad, m/s, rad/s mixed), each named
/// for what it is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Radii {
    /// $\varphi/\varrho$ as printed, Eq. 17: $6\max_i\omega_i^*/\min(K_1, K_2)$.
    pub printed: f64,
    /// $\|\omega^*\|_2/\varrho$ (Cauchy–Schwarz on $\sum_i|z_{2i}|\omega_i$).
    pub cauchy_schwarz: f64,
    /// The block-wise radius: $\varrho_1 = \min K_1$ on $z_1$, $\varrho_2 = \min K_2$ on $z_2$.
    pub block: f64,
    /// $\max\|z\|$ over the region where the unrelaxed bound $b(z)$ of Eq. 15 is $\ge 0$.
    pub region: f64,
    /// $\max\|z\|$ on the smallest sublevel set of $V_z$ containing that region, over the
    /// corners of the ε range flown: the ultimate bound the argument gives ($\tilde\beta$ frozen).
    pub level: f64,
}

impl Radii {
    /// The radii by name, loosest first.
    pub fn named(&self) -> [(&'static str, f64); 5] {
        [
            ("printed", self.printed),
            ("cauchy_schwarz", self.cauchy_schwarz),
            ("block", self.block),
            ("region", self.region),
            ("level", self.level),
        ]
    }
}

/// empirical / radius for each radius; `None` is ∞ (a zero radius with $\|z\| > 0$).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunTightness {
    /// Against [`Radii::printed`].
    pub printed: Option<f64>,
    /// Against [`Radii::cauchy_schwarz`].
    pub cauchy_schwarz: Option<f64>,
    /// Against [`Radii::block`].
    pub block: Option<f64>,
    /// Against [`Radii::region`].
    pub region: Option<f64>,
    /// Against [`Radii::level`].
    pub level: Option<f64>,
    /// The scaled variant: $\max_j \sup_t|z_j(t)| / \bar z_j$, each of the 12 components of
    /// $z$ against its own bound on the level set ([`RunStats::level_component`]), so that no
    /// metres, radians and their rates are added.
    #[serde(default)]
    pub scaled: Option<f64>,
}

/// The tightness of one empirical bound against one radius: 0 when nothing was seen, ∞
/// (`None`) when the radius is 0 and something was.
///
/// # Example
/// ```
/// use hauv_campaign::analyse::tightness;
/// assert_eq!(tightness(1.0, 4.0), Some(0.25));
/// assert_eq!(tightness(0.0, 0.0), Some(0.0));
/// assert_eq!(tightness(1e-9, 0.0), None); // ∞, not 0
/// ```
pub fn tightness(empirical: f64, radius: f64) -> Option<f64> {
    if empirical == 0.0 {
        Some(0.0)
    } else if radius > 0.0 {
        Some(empirical / radius)
    } else {
        None
    }
}

/// $\sup\|z\|$ over the final part of the holds: from `after` × τ* after the references
/// arrive to the end of each hold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Window {
    /// Start of the window after arrival, in multiples of τ*.
    pub after: f64,
    /// Controller samples in it.
    pub samples: usize,
    /// $\sup\|z(t)\|_2$ over it (0 when it has no sample).
    pub sup: f64,
}

/// The start of the ultimate window, in multiples of τ* (a transient of the slowest pole is
/// then at $e^{-10} \approx 4.5\cdot10^{-5}$ of its start).
pub const ULTIMATE_AFTER: f64 = 10.0;
/// The sensitivity row: windows starting 1×, 3× (the settling time) and 10× τ* after arrival.
pub const WINDOWS: [f64; 3] = [1.0, 3.0, ULTIMATE_AFTER];

/// The measured constants and bounds of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunStats {
    /// The slowest closed-loop time constant τ* \[s\] ([`crate::settling`]) and its DOF.
    pub tau_star: f64,
    /// The DOF τ* belongs to.
    pub tau_dof: String,
    /// The settling time $T_s = 3\tau^*$ \[s\]: a phase is settled from $T_s$ after its
    /// reference starts to move.
    pub settling_time: f64,
    /// Controller samples in the settled windows (ω*, the fits and Eq. 15–16 use them all).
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
    /// $\varphi = \|\omega^*\|_2$.
    pub phi_l2: f64,
    /// The radii, printed to level set.
    pub radii: Radii,
    /// The level set's bound on each component of $z = (z_1, z_2)$: $\max|z_j|$ on it
    /// (m, m, m, rad, rad, rad, then m/s … rad/s).
    pub level_component: [f64; 12],
    /// $\sup|z_j(t)|$ over the ultimate window, per component.
    pub empirical_component: [f64; 12],
    /// The ε range flown, `[[x_p min, max], [ε_b min, max]]` (the level set's corners).
    pub eps_range: [[f64; 2]; 2],
    /// The empirical ultimate bound: $\sup\|z(t)\|_2$ over the final part of the holds,
    /// from 10 τ* after arrival ([`ULTIMATE_AFTER`]); for a failed run, over what it reached
    /// of them (0 if nothing).
    pub empirical: f64,
    /// The sensitivity row: the sup over windows from 1×, 3×, 10× τ* after arrival.
    pub windows: Vec<Window>,
    /// $\sup\|z(t)\|_2$ over every settled sample (moving references included).
    pub empirical_settled: f64,
    /// The same per phase (settled part of each phase; absent when it has none).
    pub empirical_per_phase: Vec<(String, f64)>,
    /// The ultimate bound against each radius.
    pub tightness: RunTightness,
    /// Consecutive settled sample pairs where Eq. 15 integrated fails: $V(t_{k+1}) - V(t_k) >
    /// \int b(z)\,dt$, $b$ the unrelaxed bound with ω* (trapezoid, at the controller rate).
    pub eq15_violations: usize,
    /// The same for Eq. 16, $\int\|z\|(\varphi - \varrho\|z\|)\,dt$ with printed φ.
    pub eq16_violations: usize,
    /// Pairs checked (both).
    pub eq16_pairs: usize,
    /// Fraction of settled samples with ‖z‖ > the printed radius.
    pub outside_fraction: f64,
    /// Largest ‖β‖ over the run.
    pub beta_norm_max: f64,
}

pub use crate::failure::FailureClass;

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
    /// The failure's cause.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure_class: Option<FailureClass>,
    /// For a divergence: the DOF whose velocity was largest at the last finite state.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diverged_dof: Option<String>,
    /// The failure's cause in words ([`crate::failure::cause`]): a sampled-data instability
    /// of a named DOF (chatter came first), a heading loss, a divergence of a named DOF, or
    /// the class of a stop that was no divergence.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cause: Option<String>,
    /// What the simulator flagged at the controller rate, in order: chatter, heading loss.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub flags: Vec<Flag>,
    /// Each DOF's sampled velocity loop: the fuzzy gain it tolerates and the largest it saw.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sampled_loop: Option<SampledLoop>,
    /// Every value the run drew from its generator, by name, in drawing order (so a run can
    /// be read without replaying the draw).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub drawn: Vec<(String, f64)>,
    /// The measurements (absent when the run failed before any settled sample, or when they
    /// could not be computed: see `analysis_error`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stats: Option<RunStats>,
    /// Why a run that did not fail has no measurements (fewer than two settled samples, no
    /// hold long enough for the ultimate window, an LP or SVD failure, a model-term error, a
    /// statistic that is not finite). Such a run is counted apart (`unanalysable` in
    /// campaign.json), never dropped.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis_error: Option<String>,
}

impl RunResult {
    /// The value the run drew under `name` ([`RunResult::drawn`]), if it drew one.
    ///
    /// # Example
    /// ```
    /// let (r, _) = hauv_campaign::run_one(&hauv_campaign::CampaignSpec::default(), 1, 0,
    ///     &hauv_model::ValidParams::folaga(), &std::sync::atomic::AtomicBool::new(true));
    /// assert!(r.drawn_value("controller_rate").is_some() && r.drawn_value("no such").is_none());
    /// ```
    pub fn drawn_value(&self, name: &str) -> Option<f64> {
        self.drawn.iter().find(|(n, _)| n == name).map(|x| x.1)
    }
}

/// The settling time after a reference change, $T_s = 3\tau^*$ with τ* the slowest
/// closed-loop time constant of the mission's controller on this plant
/// ([`crate::settling::slowest`]): the slowest mode is then within 5 %.
///
/// # Example
/// ```
/// let (m, p) = (hauv_sim::Mission::sampling(), hauv_model::VehicleParams::folaga());
/// let (tau, _) = hauv_campaign::settling::slowest(&m, &p).unwrap();
/// assert_eq!(hauv_campaign::settling_time(&m, &p).unwrap(), 3.0 * tau);
/// ```
pub fn settling_time(mission: &Mission, plant: &VehicleParams) -> Result<f64, String> {
    Ok(3.0 * crate::settling::slowest(mission, plant)?.0)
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
/// assert_eq!(r.failure_class, Some(hauv_campaign::analyse::FailureClass::ResourceLimit));
/// ```
pub fn analyse(index: u64, run: &Run, mission: &Mission, params: &VehicleParams) -> RunResult {
    let current_force = match mission.current {
        hauv_model::SeaCurrent::Force { f_w, .. } => Vector3::from(f_w).norm(),
        _ => 0.0,
    };
    let class = run.failure.as_ref().map(FailureClass::of);
    let diverged_dof = (class == Some(FailureClass::Divergence)).then(|| {
        let nu = run.final_state.nu;
        let i = (0..6).fold(0, |k, i| if nu[i].abs() > nu[k].abs() { i } else { k });
        crate::summary::DOF[i].to_string()
    });
    let cause = class.map(|c| crate::failure::cause(c, diverged_dof.as_deref(), &run.flags));
    let mut out = RunResult {
        index,
        actuation: mission.actuation,
        mdot_compensation: mission.controller.mdot_compensation,
        current_force,
        simulated: run.t_end,
        failure: run.failure.as_ref().map(|e| e.to_string()),
        failure_class: class,
        diverged_dof,
        cause,
        flags: run.flags.clone(),
        sampled_loop: crate::failure::sampled_loop(&run.log.records, &run.flags, mission, params)
            .ok(),
        drawn: Vec::new(),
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
/// A tightness of ∞ is stored as an absent value, which is not a number written as null.
fn finite_stats(s: RunStats) -> Result<RunStats, String> {
    let mut v = serde_json::to_value(&s).map_err(|e| e.to_string())?;
    if let Some(t) = v.get_mut("tightness").and_then(|t| t.as_object_mut()) {
        t.retain(|_, x| !x.is_null());
    }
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

/// $\|z\|$ over the DOF the Lyapunov argument covers: the actuated ones (all six in the
/// `paper` and `ideal` modes; the passive roll of the Fòlaga's real actuators is internal
/// dynamics, outside the claim).
fn znorm(r: &Record) -> f64 {
    r.z_actuated().norm()
}

/// Whether a record is in the settled part of a phase: from $T_s$ after the phase's
/// reference starts to move to its end (the last phase's to the end of the run: the tail
/// after it is flown at rest on the last reference).
fn in_settled(r: &Record, phases: &[PhaseWindow], ts: f64, t_end: f64) -> Option<usize> {
    let n = phases.len();
    phases.iter().enumerate().position(|(k, w)| {
        let end = if k + 1 == n { w.end.max(t_end) } else { w.end };
        r.t >= w.start + ts && r.t <= end
    })
}

/// Whether a record is in a hold's final part: from `after` · τ* after the references arrive
/// to the hold's end (the last hold's to the end of the run).
fn in_hold_after(r: &Record, phases: &[PhaseWindow], from: f64, t_end: f64) -> bool {
    let n = phases.len();
    phases.iter().enumerate().any(|(k, w)| {
        let end = if k + 1 == n { w.end.max(t_end) } else { w.end };
        r.t >= w.arrive + from && r.t <= end
    })
}

fn stats(run: &Run, mission: &Mission, params: &VehicleParams) -> Result<RunStats, String> {
    let (tau_star, tau_dof) = crate::settling::slowest(mission, params)?;
    let ts = 3.0 * tau_star;
    let recs = &run.log.records;
    let t_end = recs.last().map_or(0.0, |r| r.t);
    // ‖z‖ of every record, once (the windows, the sups and Eq. 16 read it)
    let zn: Vec<f64> = recs.iter().map(znorm).collect();
    // (phase, record index) of the settled samples
    let settled: Vec<(usize, usize)> = recs
        .iter()
        .enumerate()
        .filter_map(|(x, r)| in_settled(r, &run.phases, ts, t_end).map(|k| (k, x)))
        .collect();
    if settled.len() < 2 {
        return Err(format!(
            "{} settled sample(s) (T_s = 3 τ* = {:.1} s): at least 2 are needed",
            settled.len(),
            ts
        ));
    }
    let windows: Vec<Window> = WINDOWS
        .iter()
        .map(|&after| {
            let z: Vec<f64> = recs
                .iter()
                .zip(&zn)
                .filter(|(r, _)| in_hold_after(r, &run.phases, after * tau_star, t_end))
                .map(|(_, z)| *z)
                .collect();
            Window {
                after,
                samples: z.len(),
                sup: z.iter().copied().fold(0.0, f64::max),
            }
        })
        .collect();
    let ultimate = windows.last().expect("three windows");
    // a failed run is measured up to where it stopped (ω*, Eq. 15–16), its ultimate window
    // being what it reached of it; a completed one must have reached it
    if ultimate.samples < 2 && run.failure.is_none() {
        return Err(format!(
            "no hold lasts {ULTIMATE_AFTER} τ* = {:.1} s after arrival: no ultimate regime to measure",
            ULTIMATE_AFTER * tau_star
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
    let act: [bool; 6] = std::array::from_fn(|i| run.services[i].is_actuated());
    let n_act = act.iter().filter(|a| **a).count();
    for i in (0..6).filter(|i| act[*i]) {
        for (k, &(_, x)) in settled.iter().enumerate() {
            let r = &recs[x];
            fz.q(r.z2[i], &mut q[k * l..(k + 1) * l]);
            d[k] = r.d[i];
            omega_adapted[i] = f64::max(omega_adapted[i], (r.fuzzy[i] - r.d[i]).abs());
        }
        let s = Samples { q: &q, d: &d, l };
        // both fits from one SVD of Q
        let (cheb, ls) = chebyshev_and_least_squares(&s);
        let cheb = cheb.map_err(|e| format!("the ω* LP of DOF {}: {e}", i + 1))?;
        let ls = ls.map_err(|e| format!("the least-squares fit of DOF {}: {e}", i + 1))?;
        omega_star[i] = cheb.omega;
        omega_ls[i] = ls.omega;
        beta_star[i * l..(i + 1) * l].copy_from_slice(&cheb.beta);
    }
    let c = &mission.controller;
    // ϱ and φ over the actuated DOF (ω* = 0 in the passive ones, whose gains are not part of
    // the argument): with all six actuated, Eq. 16's ϱ = min λ(K₁, K₂) and φ = 6 max ωᵢ
    let over_act = |k: &[f64; 6]| {
        (0..6)
            .filter(|i| act[*i])
            .map(|i| k[i])
            .fold(f64::INFINITY, f64::min)
    };
    let rho1 = over_act(&c.k1);
    let rho2 = over_act(&c.k2);
    let rho = rho1.min(rho2);
    let wmax = omega_star.iter().copied().fold(0.0, f64::max);
    let phi_printed = n_act as f64 * wmax;
    let phi_sqrt6 = (n_act as f64).sqrt() * wmax;
    let phi_l2 = omega_star.iter().map(|w| w * w).sum::<f64>().sqrt();
    // the controller's M̂ (V₂ = ½z₂ᵀM̂z₂) at the corners of the ε range flown
    let est = mission.controller_estimates(params);
    let span = |f: fn(&Record) -> f64| {
        recs.iter()
            .map(f)
            .fold([f64::INFINITY, f64::NEG_INFINITY], |[a, b], x| {
                [a.min(x), b.max(x)]
            })
    };
    let eps_range = [span(|r| r.eps_p), span(|r| r.eps_b)];
    let mut masses = Vec::with_capacity(4);
    for xp in eps_range[0] {
        for eb in eps_range[1] {
            let eps = Epsilon::new(Vector3::new(xp, est.eps_p_mid[1], est.eps_p_mid[2]), eb);
            let t = model_terms(&est, c.form, &Vector6::zeros(), &Vector6::zeros(), &eps)
                .map_err(|e| format!("the controller's model terms: {e}"))?;
            masses.push(t.mass_matrix());
        }
    }
    let level = crate::radii::level_set(&c.k1, &c.k2, &omega_star, &masses);
    let radii = Radii {
        printed: phi_printed / rho,
        cauchy_schwarz: phi_l2 / rho,
        block: crate::radii::block_radius(phi_l2, rho1, rho2),
        region: crate::radii::region_radius(&c.k1, &c.k2, &omega_star),
        level: level.radius,
    };
    let mut empirical_component = [0.0f64; 12];
    for r in recs
        .iter()
        .filter(|r| in_hold_after(r, &run.phases, ULTIMATE_AFTER * tau_star, t_end))
    {
        let z = r.z_actuated();
        for (j, e) in empirical_component.iter_mut().enumerate() {
            *e = e.max(z[j].abs());
        }
    }
    let scaled = (0..12)
        .map(|j| tightness(empirical_component[j], level.component[j]))
        .try_fold(0.0f64, |m, t| t.map(|t| m.max(t)));
    let empirical = ultimate.sup;
    let empirical_settled = settled.iter().map(|(_, x)| zn[*x]).fold(0.0, f64::max);
    // the sup of each phase's settled samples (NaN: none), in one pass
    let mut per_phase = vec![f64::NAN; run.phases.len()];
    for &(k, x) in &settled {
        per_phase[k] = f64::max(per_phase[k], zn[x]);
    }
    let empirical_per_phase = run
        .phases
        .iter()
        .zip(per_phase)
        .filter(|(_, v)| v.is_finite())
        .map(|(w, v)| (w.name.clone(), v))
        .collect();
    // Eq. 15 (unrelaxed, ω*) and Eq. 16 (printed φ) integrated between consecutive settled
    // samples, V = V₁ + V₂ + ½ β̃ᵀΓ⁻¹β̃ with β* the LP's minimiser
    let gamma = fz.gamma;
    let v_of = |r: &Record| {
        let bt: f64 = (0..6 * l)
            .filter(|n| gamma[n / l] > 0.0)
            .map(|n| (r.beta[n] - beta_star[n]).powi(2) / gamma[n / l])
            .sum();
        r.v1 + r.v2 + 0.5 * bt
    };
    let rhs16 = |z: f64| z * (phi_printed - rho * z);
    let rhs15 = |r: &Record| {
        (0..6)
            .filter(|i| act[*i])
            .map(|i| {
                -c.k1[i] * r.z1[i] * r.z1[i] - c.k2[i] * r.z2[i] * r.z2[i]
                    + omega_star[i] * r.z2[i].abs()
            })
            .sum::<f64>()
    };
    let dt_log = mission.sim.log_every.max(c.sample_time);
    let mut pairs = 0;
    let (mut v15, mut v16) = (0, 0);
    // (t, V, Eq. 15's right side, Eq. 16's) of each settled sample, once
    let at: Vec<[f64; 4]> = settled
        .iter()
        .map(|&(_, x)| {
            let r = &recs[x];
            [r.t, v_of(r), rhs15(r), rhs16(zn[x])]
        })
        .collect();
    for w in at.windows(2) {
        let ([ta, va, a15, a16], [tb, vb, b15, b16]) = (w[0], w[1]);
        let dt = tb - ta;
        if dt > 1.5 * dt_log {
            continue; // a gap between windows
        }
        pairs += 1;
        let dv = vb - va;
        // rounding of V (sums of ~20 terms): 1e-12 of its size
        let tol = 1e-12 * (va.abs() + vb.abs());
        if dv > 0.5 * (a15 + b15) * dt + tol {
            v15 += 1;
        }
        if dv > 0.5 * (a16 + b16) * dt + tol {
            v16 += 1;
        }
    }
    let outside = settled
        .iter()
        .filter(|(_, x)| zn[*x] > radii.printed)
        .count();
    let beta_norm_max = recs
        .iter()
        .map(|r| r.beta.iter().map(|b| b * b).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let tight = RunTightness {
        printed: tightness(empirical, radii.printed),
        cauchy_schwarz: tightness(empirical, radii.cauchy_schwarz),
        block: tightness(empirical, radii.block),
        region: tightness(empirical, radii.region),
        level: tightness(empirical, radii.level),
        scaled,
    };
    Ok(RunStats {
        tau_star,
        tau_dof: crate::summary::DOF[tau_dof].to_string(),
        settling_time: ts,
        settled_samples: n,
        omega_star,
        omega_ls,
        omega_adapted,
        rho,
        phi_printed,
        phi_sqrt6,
        phi_l2,
        radii,
        level_component: level.component,
        empirical_component,
        eps_range,
        empirical,
        windows,
        empirical_settled,
        empirical_per_phase,
        tightness: tight,
        eq15_violations: v15,
        eq16_violations: v16,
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
            tau_star: 96.0,
            tau_dof: "sway".into(),
            settling_time: 288.0,
            settled_samples: 2,
            omega_star: [0.1; 6],
            omega_ls: [0.2; 6],
            omega_adapted: [0.3; 6],
            rho: 0.1,
            phi_printed: 3.6,
            phi_sqrt6: 1.5,
            phi_l2: 0.25,
            radii: Radii {
                printed: 36.0,
                cauchy_schwarz: 2.5,
                block: 0.6,
                region: 0.1,
                level: 2.0,
            },
            level_component: [1.0; 12],
            empirical_component: [0.01; 12],
            eps_range: [[0.0, 0.01], [0.5, 0.6]],
            empirical: 0.05,
            windows: vec![Window {
                after: 10.0,
                samples: 2,
                sup: 0.05,
            }],
            empirical_settled: 0.5,
            empirical_per_phase: vec![("transit".into(), 0.5)],
            tightness: RunTightness {
                printed: Some(0.05 / 36.0),
                cauchy_schwarz: Some(0.02),
                block: Some(0.05 / 0.6),
                region: None,
                level: Some(0.025),
                scaled: Some(0.1),
            },
            eq15_violations: 0,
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
        s.radii.printed = f64::INFINITY;
        assert_eq!(
            finite_stats(s),
            Err("`stats.radii.printed` is not finite".into())
        );
        // an infinite tightness is an absent one, not a number written as null
        let mut s = stats();
        s.tightness.level = None;
        assert_eq!(finite_stats(s.clone()), Ok(s));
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
            m.duration() < settling_time(&m, &p).unwrap(),
            "the run must end before settling"
        );
        let run = hauv_sim::simulate(&m, &p, &mut |_| {});
        assert!(run.failure.is_none());
        let r = analyse(4, &run, &m, &p);
        assert!(r.stats.is_none() && r.failure.is_none());
        let why = r.analysis_error.clone().expect("an analysis error");
        assert!(
            why.contains("settled sample(s) (T_s = 3 τ* = ")
                && why.ends_with("at least 2 are needed"),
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
