//! Missions: the phases of a water-sampling operation, the current, the controller and its
//! parameter estimates, the simulation settings. Loaded from JSON or built in (Sec. V).

use hauv_control::{ControllerSettings, Reference, SigmoidLeg};
use hauv_model::{ParamError, SeaCurrent, VehicleParams, from_json_file, from_json_str};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One phase: move to a point (sigmoid references with bounded speed), then hold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Phase {
    /// Name, used in the metrics (e.g. `transit`, `sampling`, `resurface`).
    pub name: String,
    /// Target `[x north, y east, z down, ψ]` in m and rad (roll and pitch targets are 0).
    pub to: [f64; 4],
    /// Speed bound along the path \[m/s\].
    pub v_max: f64,
    /// Bound on the heading rate \[rad/s\].
    pub w_max: f64,
    /// Time to hold the target after the references have arrived \[s\].
    pub hold: f64,
    /// Why these numbers.
    #[serde(default)]
    pub why: Option<String>,
}

/// Multiplicative errors of the controller's parameter estimates (1 = exact).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamScale {
    /// Scale of $m_s$.
    pub m_s: f64,
    /// Scale of $I_s$.
    #[serde(rename = "I_s")]
    pub i_s: f64,
    /// Scale of $M_A$.
    #[serde(rename = "M_A")]
    pub m_a: f64,
    /// Scale of $D_l$.
    #[serde(rename = "D_l")]
    pub d_l: f64,
    /// Scale of $D_q$.
    #[serde(rename = "D_q")]
    pub d_q: f64,
    /// Why.
    #[serde(default)]
    pub why: Option<String>,
}

/// Integrator choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Integrator {
    /// Fixed-step RK4 with step `dt`.
    Rk4,
    /// Adaptive Dormand–Prince 5(4), tolerances `rtol`/`atol`.
    Dopri,
}

/// Simulation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimSettings {
    /// Plant step \[s\] (RK4); must divide the controller's sample time.
    pub dt: f64,
    /// Integrator.
    pub integrator: Integrator,
    /// Tolerances of the adaptive integrator.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Time between logged samples \[s\].
    pub log_every: f64,
    /// Simulated time after the last phase \[s\].
    pub tail: f64,
    /// Why.
    #[serde(default)]
    pub why: Option<String>,
}

/// A mission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mission {
    /// Name.
    pub name: String,
    /// Initial $\eta$ of the vehicle (at rest, trimmed).
    pub start: [f64; 6],
    /// Phases in order.
    pub phases: Vec<Phase>,
    /// The sea current of the plant (unknown to the controller).
    pub current: SeaCurrent,
    /// Include the neglected dynamics $F_m$ in the plant.
    pub neglected_dynamics: bool,
    /// The controller.
    pub controller: ControllerSettings,
    /// The controller's parameter errors.
    pub controller_params: ParamScale,
    /// Simulation settings.
    pub sim: SimSettings,
    /// One-line reasons for the numbers (field → reason).
    #[serde(default)]
    pub notes: BTreeMap<String, String>,
}

/// The time window of a phase in the reference.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseWindow {
    /// Phase name.
    pub name: String,
    /// Start of the move \[s\].
    pub start: f64,
    /// When the references arrive \[s\].
    pub arrive: f64,
    /// End of the hold \[s\].
    pub end: f64,
}

fn bad(src: &str, field: &str, why: String) -> ParamError {
    ParamError::Invalid {
        source_name: src.into(),
        field: field.into(),
        reason: why,
    }
}

impl Mission {
    /// The built-in water-sampling mission (Sec. V): transit to a point 361 m away and 30 m
    /// deep at ≤ 1 m/s, hold station for 4 minutes while sampling, resurface vertically.
    pub fn sampling() -> Self {
        from_json_str(
            include_str!("../missions/sampling.json"),
            "built-in mission",
        )
        .expect("the built-in mission parses")
    }

    /// Parses and validates a mission file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ParamError> {
        let m: Mission = from_json_file(path)?;
        m.validated(&path.display().to_string())
    }

    /// Checks the numbers; errors name the field.
    pub fn validated(self, src: &str) -> Result<Self, ParamError> {
        if self.phases.is_empty() {
            return Err(bad(src, "phases", "expected at least one phase".into()));
        }
        for (i, p) in self.phases.iter().enumerate() {
            let f = |n: &str| format!("phases[{i}].{n}");
            if !p.to.iter().all(|x| x.is_finite()) {
                return Err(bad(src, &f("to"), "expected finite numbers".into()));
            }
            if !(p.v_max.is_finite() && p.v_max > 0.0) {
                return Err(bad(
                    src,
                    &f("v_max"),
                    format!("expected > 0, found {}", p.v_max),
                ));
            }
            if !(p.w_max.is_finite() && p.w_max > 0.0) {
                return Err(bad(
                    src,
                    &f("w_max"),
                    format!("expected > 0, found {}", p.w_max),
                ));
            }
            if !(p.hold.is_finite() && p.hold >= 0.0) {
                return Err(bad(
                    src,
                    &f("hold"),
                    format!("expected ≥ 0, found {}", p.hold),
                ));
            }
        }
        if self.start[4].cos() < 0.5 {
            return Err(bad(src, "start", "pitch must be within ±60°".into()));
        }
        self.controller.validate().map_err(|e| {
            let (field, why) = e.split_once(": ").unwrap_or(("controller", &e));
            bad(src, &format!("controller.{field}"), why.into())
        })?;
        let s = &self.sim;
        let ts = self.controller.sample_time;
        if !(s.dt.is_finite() && s.dt > 0.0 && s.dt <= ts) {
            return Err(bad(
                src,
                "sim.dt",
                format!(
                    "expected 0 < dt ≤ controller.sample_time = {ts}, found {}",
                    s.dt
                ),
            ));
        }
        let n = ts / s.dt;
        if (n - n.round()).abs() > 1e-9 * n {
            return Err(bad(
                src,
                "sim.dt",
                format!(
                    "expected a divisor of controller.sample_time = {ts}, found {}",
                    s.dt
                ),
            ));
        }
        for (name, v) in [
            ("sim.rtol", s.rtol),
            ("sim.atol", s.atol),
            ("sim.log_every", s.log_every),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(src, name, format!("expected > 0, found {v}")));
            }
        }
        if !(s.tail.is_finite() && s.tail >= 0.0) {
            return Err(bad(
                src,
                "sim.tail",
                format!("expected ≥ 0, found {}", s.tail),
            ));
        }
        let c = &self.controller_params;
        for (name, v) in [
            ("m_s", c.m_s),
            ("I_s", c.i_s),
            ("M_A", c.m_a),
            ("D_l", c.d_l),
            ("D_q", c.d_q),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(
                    src,
                    &format!("controller_params.{name}"),
                    format!("expected a positive scale, found {v}"),
                ));
            }
        }
        Ok(self)
    }

    /// The reference and the phase windows.
    pub fn reference(&self) -> (Reference, Vec<PhaseWindow>) {
        let mut from = self.start;
        let mut t = 0.0;
        let mut legs = Vec::new();
        let mut windows = Vec::new();
        for p in &self.phases {
            let to = [p.to[0], p.to[1], p.to[2], 0.0, 0.0, p.to[3]];
            let leg = SigmoidLeg::between(&from, &to, t, p.v_max, p.w_max);
            let arrive = leg.t_end();
            windows.push(PhaseWindow {
                name: p.name.clone(),
                start: t,
                arrive,
                end: arrive + p.hold,
            });
            t = arrive + p.hold;
            from = to;
            legs.push(leg);
        }
        (
            Reference {
                start: self.start,
                legs,
            },
            windows,
        )
    }

    /// Total simulated time: the last phase's end plus the tail.
    pub fn duration(&self) -> f64 {
        self.reference().1.last().map(|w| w.end).unwrap_or(0.0) + self.sim.tail
    }

    /// The controller's parameter estimates: the plant's, scaled.
    pub fn controller_estimates(&self, plant: &VehicleParams) -> VehicleParams {
        let s = &self.controller_params;
        let mut p = plant.clone();
        let dm = p.m_s * (s.m_s - 1.0);
        p.m_s *= s.m_s;
        p.volume += dm / p.rho; // the estimate stays trimmed: a heavier guess displaces more
        for r in p.i_s.iter_mut() {
            for x in r.iter_mut() {
                *x *= s.i_s;
            }
        }
        for r in p.m_a.iter_mut() {
            for x in r.iter_mut() {
                *x *= s.m_a;
            }
        }
        p.d_l = p.d_l.map(|x| x * s.d_l);
        p.d_q = p.d_q.map(|x| x * s.d_q);
        p
    }
}
