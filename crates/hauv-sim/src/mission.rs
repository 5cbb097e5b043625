//! Missions: the phases of a water-sampling operation, the current, the controller and its
//! parameter estimates, the simulation settings. Loaded from JSON or built in (Sec. V).

use hauv_control::{ControllerSettings, Reference, SigmoidLeg};
use hauv_model::{FieldError, fmt_num};
use hauv_model::{
    MAX_ANGLE, MAX_ANGULAR_RATE, MAX_DEPTH, MAX_HORIZONTAL, MAX_SPEED, SeaCurrent, VehicleParams,
    from_json_file, from_json_str,
};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One phase: move to a point (sigmoid references with bounded speed), then hold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Phase {
    /// Name, used in the metrics (e.g. `transit`, `sampling`, `resurface`).
    pub name: String,
    /// Target `[x north, y east, z down, ψ]` in m and rad (the roll target is 0; the pitch
    /// target is `pitch`).
    #[serde(deserialize_with = "hauv_model::fixed_len::array")]
    pub to: [f64; 4],
    /// Pitch target θ \[rad\], nose up positive (NED/FRD), 0 when absent: a pitched path
    /// — a climb or dive along the hull's axis — instead of a level one. At most
    /// [`MAX_PITCH_TARGET`]; it moves at ≤ `w_max` like the heading.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub pitch: f64,
    /// Speed bound along the path \[m/s\].
    pub v_max: f64,
    /// Bound on the heading rate \[rad/s\].
    pub w_max: f64,
    /// Time to hold the target after the references have arrived \[s\].
    pub hold: f64,
    /// Why these numbers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub why: Option<String>,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// Largest pitch target a phase may ask \[rad\]: 45°, well inside the kinematics' 60° guard
/// (a climb along the hull at 45° already needs W·BG·sin 45° ≈ 4.3 N·m of battery moment, all
/// but the whole ±4.4 N·m of the Fòlaga's travel).
pub const MAX_PITCH_TARGET: f64 = std::f64::consts::FRAC_PI_4;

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
    /// Error of the controller's COG estimate \[m\] (0 = exact): $\hat\Lambda = \Lambda + m\,\delta$.
    #[serde(default, deserialize_with = "hauv_model::fixed_len::array")]
    pub cog_offset: [f64; 3],
    /// Why.
    #[serde(default, skip_serializing_if = "Option::is_none")]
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
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub why: Option<String>,
}

/// A mission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mission {
    /// Name.
    pub name: String,
    /// Initial $\eta$ of the vehicle (at rest, trimmed).
    #[serde(deserialize_with = "hauv_model::fixed_len::array")]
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
    /// How τ reaches the plant (`paper` when absent; `hauv simulate --actuation` overrides).
    #[serde(default)]
    pub actuation: crate::Actuation,
    /// Settings of the allocation QP (`allocation` mode); the defaults when absent.
    #[serde(default)]
    pub allocation: hauv_alloc::AllocSettings,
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

hauv_model::input_error!(
    /// An invalid mission (or limits), or an unreadable mission file.
    MissionError,
    "mission"
);

fn bad(src: &str, field: &str, why: String) -> MissionError {
    MissionError::Invalid {
        source_name: src.into(),
        field: field.into(),
        reason: why,
    }
}

/// The strongest current force accepted \[N\]: the cross-flow drag of a 5 m/s current (twice
/// the fastest ocean currents) on a 2 m × 0.155 m hull, ½ρ·1.2·D·L·v² ≈ 4.8 kN.
pub const MAX_CURRENT_FORCE: f64 = 5000.0;
/// The fastest current accepted \[m/s\], twice the fastest ocean currents.
pub const MAX_CURRENT_SPEED: f64 = 5.0;
/// Smallest controller-to-plant ratio accepted in `controller_params` (m_s, I_s, M_A, D_l,
/// D_q): a model a hundred times off is no estimate, and the controller's terms would leave
/// the range the plant's are checked in.
pub const MIN_MODEL_SCALE: f64 = 0.01;
/// Largest controller-to-plant ratio accepted (see [`MIN_MODEL_SCALE`]).
pub const MAX_MODEL_SCALE: f64 = 100.0;
/// Speeds above this draw a warning: the Fòlaga's published top speed \[m/s\] (Sec. II).
pub const PUBLISHED_TOP_SPEED: f64 = 2.0;

/// A point of the mission `[x, y, z]` (NED) must be in the water and on a flat-Earth scale.
fn check_point(src: &str, field: &str, p: &[f64]) -> Result<(), MissionError> {
    for (i, &x) in p.iter().enumerate() {
        FieldError::check(x.is_finite(), format!("{field}[{i}]"), "a finite number", x)
            .map_err(|e| MissionError::invalid(src, e))?;
    }
    for (i, x) in p.iter().enumerate().take(2) {
        if x.abs() > MAX_HORIZONTAL {
            return Err(bad(
                src,
                &format!("{field}[{i}]"),
                format!(
                    "|{}| m exceeds {MAX_HORIZONTAL:e} m, where a flat NED frame (Assumption 1) no longer holds",
                    fmt_num(*x)
                ),
            ));
        }
    }
    if !(0.0..=MAX_DEPTH).contains(&p[2]) {
        return Err(bad(
            src,
            &format!("{field}[2]"),
            format!(
                "z = {} m: the vehicle's points are in the water, 0 ≤ z ≤ {MAX_DEPTH} m (NED, z down; z < 0 is above the surface)",
                fmt_num(p[2])
            ),
        ));
    }
    Ok(())
}

fn check_current(src: &str, c: &SeaCurrent) -> Result<(), MissionError> {
    let (name, v, max, unit) = match c {
        SeaCurrent::None => return Ok(()),
        SeaCurrent::Force { f_w, angles_w } => {
            for (i, &a) in angles_w.iter().enumerate() {
                FieldError::check(
                    a.is_finite() && a.abs() <= MAX_ANGLE,
                    format!("current.angles_w[{i}]"),
                    format_args!("an angle within ±{MAX_ANGLE:.0} rad"),
                    a,
                )
                .map_err(|e| MissionError::invalid(src, e))?;
            }
            (
                "current.f_w",
                f_w,
                MAX_CURRENT_FORCE,
                "N (the drag of a 5 m/s current)",
            )
        }
        SeaCurrent::RelativeVelocity { v_n } => (
            "current.v_n",
            v_n,
            MAX_CURRENT_SPEED,
            "m/s (twice the fastest ocean currents)",
        ),
    };
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(norm.is_finite() && norm <= max) {
        return Err(bad(
            src,
            name,
            format!(
                "expected a magnitude ≤ {max} {unit}, found {}",
                fmt_num(norm)
            ),
        ));
    }
    Ok(())
}

impl Mission {
    /// Things that are possible but unlike the vehicle (printed as warnings by `hauv
    /// simulate`): a phase faster than the published top speed.
    ///
    /// # Example
    /// ```
    /// let mut m = hauv_sim::Mission::sampling();
    /// assert!(m.warnings().is_empty());
    /// m.phases[0].v_max = 5.0; // faster than the Fòlaga's published top speed
    /// assert_eq!(m.warnings().len(), 1);
    /// ```
    pub fn warnings(&self) -> Vec<String> {
        self.phases
            .iter()
            .enumerate()
            .filter(|(_, p)| p.v_max > PUBLISHED_TOP_SPEED)
            .map(|(i, p)| {
                format!(
                    "phases[{i}].v_max = {} m/s is beyond the Fòlaga's published 1–2 m/s; the thrusters saturate",
                    p.v_max
                )
            })
            .collect()
    }

    /// The built-in water-sampling mission (Sec. V): transit to a point 361 m away and 30 m
    /// deep at ≤ 1 m/s, hold station for 4 minutes while sampling, resurface vertically.
    ///
    /// # Example
    /// ```
    /// let m = hauv_sim::Mission::sampling();
    /// assert_eq!(m.actuation, hauv_sim::Actuation::Paper);
    /// assert!(m.clone().validated("built-in").is_ok());
    /// ```
    pub fn sampling() -> Self {
        from_json_str(
            include_str!("../missions/sampling.json"),
            "built-in mission",
        )
        .expect("the built-in mission parses")
    }

    /// The built-in mission the real actuators can fly (`missions/sampling-real.json`): a
    /// station 100 m away and 10 m deep reached at 0.4 m/s, four minutes of sampling, a
    /// vertical ascent at ≤ 0.1 m/s, with `actuation: allocation`. Every number's reason is in
    /// the file.
    ///
    /// # Example
    /// ```
    /// let m = hauv_sim::Mission::sampling_real();
    /// assert_eq!(m.actuation, hauv_sim::Actuation::Allocation);
    /// ```
    pub fn sampling_real() -> Self {
        from_json_str(
            include_str!("../missions/sampling-real.json"),
            "built-in mission sampling-real",
        )
        .expect("the built-in mission parses")
    }

    /// The paper's job done with the real actuators (`missions/sampling-pitched.json`): the
    /// paper's station (361 m away, 30 m deep) reached at the fastest transit the closed loop
    /// holds with margin, the same four minutes of sampling, and the paper's 0.25 m/s ascent
    /// flown as a powered climb along the hull's axis at 30° of pitch instead of a level,
    /// broadside one the ballast cannot give; `actuation: allocation`.
    ///
    /// # Example
    /// ```
    /// let m = hauv_sim::Mission::sampling_pitched();
    /// assert_eq!(m.actuation, hauv_sim::Actuation::Allocation);
    /// assert!(m.phases.iter().any(|p| p.pitch > 0.0)); // a pitched climb
    /// ```
    pub fn sampling_pitched() -> Self {
        from_json_str(
            include_str!("../missions/sampling-pitched.json"),
            "built-in mission sampling-pitched",
        )
        .expect("the built-in mission parses")
    }

    /// A built-in mission by name: `sampling` (Sec. V, the paper's), `sampling-real` or
    /// `sampling-pitched`.
    ///
    /// # Example
    /// ```
    /// assert!(hauv_sim::Mission::builtin("sampling").is_some());
    /// assert!(hauv_sim::Mission::builtin("nonesuch").is_none());
    /// ```
    pub fn builtin(name: &str) -> Option<Self> {
        match name {
            "sampling" => Some(Self::sampling()),
            "sampling-real" => Some(Self::sampling_real()),
            "sampling-pitched" => Some(Self::sampling_pitched()),
            _ => None,
        }
    }

    /// Parses and validates a mission file.
    ///
    /// # Example
    /// ```
    /// let e = hauv_sim::Mission::from_file(std::path::Path::new("/no/mission.json")).unwrap_err();
    /// assert!(matches!(e, hauv_sim::MissionError::Input(_)));
    /// ```
    pub fn from_file(path: &std::path::Path) -> Result<Self, MissionError> {
        let m: Mission = from_json_file(path)?;
        m.validated(&path.display().to_string())
    }

    /// Checks the numbers; errors name the field.
    ///
    /// # Example
    /// ```
    /// let mut m = hauv_sim::Mission::sampling();
    /// m.phases[1].v_max = -1.0;
    /// let e = m.validated("mine.json").unwrap_err();
    /// assert_eq!(e.field(), Some("phases[1].v_max"), "{e}");
    /// ```
    pub fn validated(self, src: &str) -> Result<Self, MissionError> {
        let check = |r: Result<(), FieldError>| r.map_err(|e| MissionError::invalid(src, e));
        if self.phases.is_empty() {
            return Err(bad(src, "phases", "expected at least one phase".into()));
        }
        check_point(src, "start", &[self.start[0], self.start[1], self.start[2]])?;
        for (k, &a) in self.start[3..].iter().enumerate() {
            check(FieldError::check(
                a.is_finite() && a.abs() <= MAX_ANGLE,
                format!("start[{}]", k + 3),
                format_args!("an angle within ±{MAX_ANGLE:.0} rad"),
                a,
            ))?;
        }
        for (i, p) in self.phases.iter().enumerate() {
            let f = |n: &str| format!("phases[{i}].{n}");
            check_point(src, &f("to"), &p.to[..3])?;
            let heading = p.to[3];
            check(FieldError::check(
                heading.is_finite() && heading.abs() <= MAX_ANGLE,
                f("to[3]"),
                format_args!("a heading within ±{MAX_ANGLE:.0} rad"),
                heading,
            ))?;
            check(FieldError::check(
                p.pitch.is_finite() && p.pitch.abs() <= MAX_PITCH_TARGET,
                f("pitch"),
                format_args!(
                    "a pitch target within ±{} rad (45°)",
                    fmt_num(MAX_PITCH_TARGET)
                ),
                p.pitch,
            ))?;
            check(FieldError::check(
                p.v_max.is_finite() && p.v_max > 0.0 && p.v_max <= MAX_SPEED,
                f("v_max"),
                format_args!("0 < v_max ≤ {MAX_SPEED} m/s (ten times the Fòlaga's top speed)"),
                p.v_max,
            ))?;
            check(FieldError::check(
                p.w_max.is_finite() && p.w_max > 0.0 && p.w_max <= MAX_ANGULAR_RATE,
                f("w_max"),
                format_args!("0 < w_max ≤ {MAX_ANGULAR_RATE} rad/s"),
                p.w_max,
            ))?;
            let hold = p.hold;
            check(FieldError::check(
                hold.is_finite() && hold >= 0.0,
                f("hold"),
                "≥ 0",
                hold,
            ))?;
        }
        check_current(src, &self.current)?;
        self.allocation
            .validate()
            .map_err(|e| MissionError::invalid(src, e.within("allocation")))?;
        if self.start[4].cos() < 0.5 {
            return Err(bad(src, "start", "pitch must be within ±60°".into()));
        }
        self.controller
            .validate()
            .map_err(|e| MissionError::invalid(src, e.within("controller")))?;
        let s = &self.sim;
        let ts = self.controller.sample_time;
        check(FieldError::check(
            s.dt.is_finite() && s.dt > 0.0 && s.dt <= ts,
            "sim.dt",
            format_args!("0 < dt ≤ controller.sample_time = {ts}"),
            s.dt,
        ))?;
        let n = ts / s.dt;
        check(FieldError::check(
            (n - n.round()).abs() <= 1e-9 * n,
            "sim.dt",
            format_args!("a divisor of controller.sample_time = {ts}"),
            s.dt,
        ))?;
        check(FieldError::check(
            s.rtol >= 1e-14,
            "sim.rtol",
            "≥ 1e-14 (a relative tolerance below f64's precision cannot be met)",
            s.rtol,
        ))?;
        for (name, v) in [
            ("sim.rtol", s.rtol),
            ("sim.atol", s.atol),
            ("sim.log_every", s.log_every),
        ] {
            check(FieldError::check(v.is_finite() && v > 0.0, name, "> 0", v))?;
        }
        let tail = s.tail;
        check(FieldError::check(
            tail.is_finite() && tail >= 0.0,
            "sim.tail",
            "≥ 0",
            tail,
        ))?;
        let c = &self.controller_params;
        for (name, v) in [
            ("m_s", c.m_s),
            ("I_s", c.i_s),
            ("M_A", c.m_a),
            ("D_l", c.d_l),
            ("D_q", c.d_q),
        ] {
            let field = format!("controller_params.{name}");
            check(FieldError::check(
                v.is_finite() && v > 0.0,
                field.as_str(),
                "a positive scale",
                v,
            ))?;
            check(FieldError::check(
                (MIN_MODEL_SCALE..=MAX_MODEL_SCALE).contains(&v),
                field,
                format_args!(
                    "a scale within [{MIN_MODEL_SCALE}, {MAX_MODEL_SCALE}] (a model a hundred times off is no estimate)"
                ),
                v,
            ))?;
        }
        for (i, &x) in c.cog_offset.iter().enumerate() {
            check(FieldError::check(
                x.is_finite() && x.abs() <= 0.05,
                format!("controller_params.cog_offset[{i}]"),
                "|δ| ≤ 0.05 m (larger than the hull's BG of 0.02 m)",
                x,
            ))?;
        }
        Ok(self)
    }

    /// The reference and the phase windows.
    ///
    /// # Example
    /// ```
    /// let m = hauv_sim::Mission::sampling();
    /// let (r, phases) = m.reference();
    /// assert_eq!(phases.len(), m.phases.len());
    /// assert!((r.at(phases[0].arrive).eta[0] - m.phases[0].to[0]).abs() < 0.01 * m.phases[0].to[0].abs().max(1.0));
    /// ```
    pub fn reference(&self) -> (Reference, Vec<PhaseWindow>) {
        let mut from = self.start;
        let mut t = 0.0;
        let mut legs = Vec::new();
        let mut windows = Vec::new();
        for p in &self.phases {
            let to = [p.to[0], p.to[1], p.to[2], 0.0, p.pitch, p.to[3]];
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
    ///
    /// # Example
    /// ```
    /// let m = hauv_sim::Mission::sampling();
    /// assert_eq!(m.duration(), m.reference().1.last().unwrap().end + m.sim.tail);
    /// ```
    pub fn duration(&self) -> f64 {
        self.reference().1.last().map(|w| w.end).unwrap_or(0.0) + self.sim.tail
    }

    /// The controller's parameter estimates: the plant's, scaled.
    ///
    /// # Example
    /// ```
    /// let m = hauv_sim::Mission::sampling();
    /// let plant = hauv_model::VehicleParams::folaga();
    /// let est = m.controller_estimates(&plant);
    /// assert_ne!(est, plant); // the controller's model is deliberately wrong
    /// ```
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
        let m = p.m_s + p.eps_b_neutral();
        for (l, d) in p.lambda.iter_mut().zip(s.cog_offset) {
            *l += m * d;
        }
        p
    }
}

#[cfg(test)]
#[path = "mission_tests.rs"]
mod tests;
